"""A run's summary printed as aligned tables with units (what ``seamanip run`` shows).

``summary.json`` holds nested dicts (units in the key names, e.g. ``max_abs_torque_Nm``).
:func:`summary_lines` lays them out for a terminal:

* scalars (and short lists of scalars) as ``name [unit]  value`` lines;
* a group of tables of scalars with the same keys (``locked`` / ``stabilised``) as one
  table: a row per quantity, a column per table;
* tables of tables of scalars (``case -> joint -> quantity``, paper 001's Table 7) as one
  table: a row per (case, joint), a column per quantity;
* anything deeper is flattened into dotted names.

The unit is read from the key's suffix (:func:`split_unit`); numbers are shown with 6
significant digits, right-aligned. Machine output stays in ``--json`` / ``summary.json``.
"""

from __future__ import annotations

from typing import Any

__all__ = ["format_value", "split_unit", "summary_lines"]

#: key suffix -> unit shown (longest suffixes first)
_UNITS = (
    ("_deg_s2", "deg/s²"), ("_rad_s2", "rad/s²"), ("_m_s2", "m/s²"), ("_deg_s", "deg/s"),
    ("_rad_s", "rad/s"), ("_m_s", "m/s"), ("_kg_m2", "kg m²"), ("_kg_m3", "kg/m³"),
    ("_Nm", "N m"), ("_percent", "%"), ("_pct", "%"), ("_deg", "deg"), ("_rad", "rad"),
    ("_kg", "kg"),
    ("_Hz", "Hz"), ("_N", "N"), ("_V", "V"), ("_A", "A"), ("_W", "W"), ("_m", "m"),
    ("_s", "s"),
)


def split_unit(key: str) -> tuple[str, str]:
    """Split a summary key into its name and the unit its suffix names.

    Parameters
    ----------
    key : str
        E.g. ``"max_abs_torque_Nm"``.

    Returns
    -------
    (name, unit) : tuple of str
        ``("max_abs_torque", "N m")``; ``(key, "")`` without a unit suffix.
    """
    for suffix, unit in _UNITS:
        if key.endswith(suffix) and len(key) > len(suffix):
            return key[: -len(suffix)], unit
    return key, ""


def _label(key: str) -> str:
    name, unit = split_unit(key)
    return f"{name} [{unit}]" if unit else name


def format_value(v: Any) -> str:
    """A value as shown in a table cell.

    Parameters
    ----------
    v : Any
        A summary value.

    Returns
    -------
    str
        Floats with 6 significant digits, short lists in brackets, ``-`` for None.
    """
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, list | tuple):
        return "[" + ", ".join(format_value(x) for x in v) + "]"
    if v is None:
        return "-"
    return str(v)


def _scalar(v: Any) -> bool:
    if isinstance(v, list | tuple):
        return len(v) <= 8 and all(_scalar(x) and not isinstance(x, list | tuple) for x in v)
    return v is None or isinstance(v, bool | int | float | str)


def _flat_scalars(d: dict[str, Any]) -> bool:
    return bool(d) and all(_scalar(v) for v in d.values())


def _two_level(d: dict[str, Any]) -> bool:
    return bool(d) and all(isinstance(v, dict) and _flat_scalars(v) for v in d.values())


def _table(header: list[str], rows: list[list[str]], left: int = 1) -> list[str]:
    """Aligned columns: the first ``left`` columns left-aligned, the others right-aligned."""
    cols = list(zip(header, *rows, strict=True))
    width = [max(len(c) for c in col) for col in cols]

    def line(cells: list[str]) -> str:
        return "  ".join(c.ljust(w) if i < left else c.rjust(w)
                         for i, (c, w) in enumerate(zip(cells, width, strict=True))).rstrip()

    return [line(header), "  ".join("-" * w for w in width)] + [line(r) for r in rows]


def _flatten(d: dict[str, Any], prefix: str) -> list[tuple[str, Any]]:
    out: list[tuple[str, Any]] = []
    for k, v in d.items():
        key = f"{prefix}.{k}" if prefix else str(k)
        if isinstance(v, dict):
            out += _flatten(v, key)
        else:
            out.append((key, v))
    return out


def _inner(d: dict[str, Any]) -> tuple[str, ...]:
    return tuple(dict.fromkeys(q for row in d.values() for q in row))


def _rows_table(title: str | None, labelled: list[tuple[list[str], dict[str, Any]]],
                quantities: tuple[str, ...]) -> list[str]:
    n_lab = len(labelled[0][0])
    rows = [lab + [format_value(row.get(q)) for q in quantities] for lab, row in labelled]
    head = [""] * n_lab + [_label(q) for q in quantities]
    return [""] + ([f"{title}:"] if title else []) + _table(head, rows, left=n_lab)


def summary_lines(results: dict[str, Any], indent: str = "  ",
                  hide: tuple[str, ...] = ()) -> list[str]:
    """The lines that show a run's ``results`` summary as aligned tables.

    Parameters
    ----------
    results : dict
        ``summary.json``'s ``results`` (a kind's ``RunResult.summary``).
    indent : str
        Prefix of every line.
    hide : tuple of str
        Regular expressions of top-level keys not shown (kept in ``summary.json``: a kind's
        ``SUMMARY_HIDE``, e.g. the flat per-joint lists a sweep reads).

    Returns
    -------
    list of str
        Lines without newlines.
    """
    import re

    shown = {k: v for k, v in results.items() if not any(re.fullmatch(h, k) for h in hide)}
    scalars: list[tuple[str, Any]] = []
    groups: dict[tuple[str, ...], list[tuple[str, dict[str, Any]]]] = {}
    layouts: dict[tuple[str, ...], list[tuple[str, dict[str, Any]]]] = {}
    sub: dict[tuple[str, tuple[str, ...]], list[tuple[str, dict[str, Any]]]] = {}
    three: list[str] = []
    deep: list[tuple[str, Any]] = []
    for k, v in shown.items():
        if _scalar(v):
            scalars.append((k, v))
            continue
        if not isinstance(v, dict):
            deep.append((k, v))
            continue
        if v and all(isinstance(x, dict) and _two_level(x) for x in v.values()):
            three.append(k)  # case -> joint -> quantity
            continue
        scal = {q: x for q, x in v.items() if _scalar(x)}
        if scal:
            groups.setdefault(tuple(scal), []).append((k, scal))
        rest = {q: x for q, x in v.items() if not _scalar(x)}
        if rest and _two_level(rest):
            layouts.setdefault(_inner(rest), []).append((k, rest))
            continue
        for q, x in rest.items():
            if isinstance(x, dict) and _two_level(x):
                sub.setdefault((q, _inner(x)), []).append((k, x))
            else:
                deep += _flatten({q: x}, k) if isinstance(x, dict) else [(f"{k}.{q}", x)]
    out: list[str] = []
    if scalars:
        out += _table(["quantity", "value"], [[_label(k), format_value(v)] for k, v in scalars])
    for keys, members in groups.items():
        rows = [[_label(q)] + [format_value(d[q]) for _, d in members] for q in keys]
        out += [""] + _table(["quantity", *(n for n, _ in members)], rows)
    for quantities, members in layouts.items():
        if len(members) == 1:
            name, d = members[0]
            out += _rows_table(name, [([str(r)], row) for r, row in d.items()], quantities)
        else:
            out += _rows_table(None, [([n, str(r)], row) for n, d in members
                                      for r, row in d.items()], quantities)
    for (title, quantities), members in sub.items():
        out += _rows_table(title, [([n, str(r)], row) for n, d in members
                                   for r, row in d.items()], quantities)
    for k in three:
        quantities = tuple(dict.fromkeys(q for d in shown[k].values() for q in _inner(d)))
        out += _rows_table(k, [([str(c), str(r)], row) for c, d in shown[k].items()
                               for r, row in d.items()], quantities)
    if deep:
        out += [""] + _table(["setting", "value"], [[_label(k), format_value(v)]
                                                    for k, v in deep])
    hidden = len(results) - len(shown)
    if hidden:
        out += ["", f"({hidden} more entries in summary.json)"]
    return [indent + line if line else "" for line in out]
