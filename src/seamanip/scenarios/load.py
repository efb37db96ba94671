"""Reading and validating scenario files (TOML).

A scenario file is TOML with a top-level ``kind``. The layer reads these top-level keys
itself and removes them before the kind's ``Config`` sees the table:

``extends = "base.toml"``
    Start from another scenario file (path relative to this file); this file's keys win.
    Tables are merged recursively, arrays and values replaced. Bases may extend further
    bases; a cycle is an error.
``include = ["fragment.toml", ...]``
    Merge fragments (partial tables, e.g. a tether definition) before this file's own keys,
    after ``extends``. Fragments may themselves include or extend.

Which paths ``extends``/``include`` may name: a path relative to the file that names it
(an absolute path is read as it is), which -- after symbolic links are resolved -- lies
in the directory of the scenario file given to the command, or below it. Anything else
(``../shared/base.toml``, ``/etc/...``, a link leading out of that tree) is refused unless
the command is given ``--allow-outside-includes`` (``allow_outside=True``), because what
these files hold is embedded in the results (``scenario_resolved``).

Bounds on every file read (not overridable; they are far above any real scenario):
a regular file (a FIFO, a device such as ``/dev/zero``, a directory or a symbolic-link loop
is refused without reading it) of at most :data:`MAX_FILE_BYTES`; tables and arrays nested
at most :data:`MAX_DEPTH` deep; strings without control characters (tab and newline allowed
in values); integers within 64 bits; numbers of magnitude at most :data:`MAX_MAGNITUDE`
(no physical input of these models comes near it, and squares and products of such numbers
stay finite). Resource bounds that a user may lift (``--allow-large``) live in
:mod:`seamanip.scenarios.limits`.
``[sweep]``
    The parameter study (see :mod:`seamanip.studies.sweep`); ignored by ``seamanip run``.
``description``
    Free text recorded in the results (unless the kind's Config declares it itself).

Everything else is validated by the kind's ``Config`` (pydantic). Any problem -- missing or
unreadable file, TOML syntax, unknown kind, unknown key, a key renamed (the kind's
``RENAMED``, :mod:`seamanip.scenarios.vocabulary`: the old and the new key named), wrong
type, value out of range, bad catalogue name -- raises one :class:`ScenarioError` naming
the file, the field path, the bad value and what is allowed.
"""

from __future__ import annotations

import copy
import difflib
import math
import os
import re
import stat
import tomllib
import types
import typing
import unicodedata
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import Any

from pydantic import BaseModel, ValidationError

from seamanip.scenarios.catalogue import deep_merge
from seamanip.scenarios.registry import KINDS, kind_module

__all__ = [
    "LAYER_KEYS",
    "Scenario",
    "ScenarioError",
    "get_path",
    "load_scenario",
    "read_scenario_table",
    "set_path",
    "validate_table",
]

#: Top-level keys the scenario layer consumes before the kind's Config sees the table.
LAYER_KEYS = ("extends", "include", "sweep", "description")

#: Largest scenario file read [bytes].
MAX_FILE_BYTES = 1024 * 1024
#: Deepest nesting of tables and arrays in a scenario.
MAX_DEPTH = 32
#: Largest magnitude of a number in a scenario.
MAX_MAGNITUDE = 1e15
_INT64 = 2**63

_MISSING = object()


class ScenarioError(Exception):
    """A user error in a scenario file (or a command's arguments), reported in one line.

    Attributes
    ----------
    file : str or None
        The scenario file concerned.
    field : str or None
        Dotted path of the offending field (``tether.EA_N``, ``thrusters[1].position_m``).
    value : Any
        The bad value (``ScenarioError.NO_VALUE`` when there is none, e.g. a missing key).
    allowed : str or None
        What is allowed instead.
    message : str
        What is wrong.
    line, column : int or None
        Position in the file (TOML syntax errors).
    """

    NO_VALUE = _MISSING

    def __init__(
        self,
        message: str,
        *,
        file: str | Path | None = None,
        field: str | None = None,
        value: Any = _MISSING,
        allowed: str | None = None,
        line: int | None = None,
        column: int | None = None,
    ) -> None:
        self.message = message
        self.file = str(file) if file is not None else None
        self.field = field
        self.value = value
        self.allowed = allowed
        self.line = line
        self.column = column
        super().__init__(self.format())

    def format(self) -> str:
        """Return the one-line message: ``file[:line:col]: field: what; got X; allowed: Y``.

        Returns
        -------
        str
        """
        parts = []
        where = self.file or ""
        if self.line is not None:
            where += f":{self.line}" + (f":{self.column}" if self.column is not None else "")
        if where:
            parts.append(where)
        if self.field:
            parts.append(self.field)
        text = self.message
        if self.value is not _MISSING:
            text += f"; got {_show(self.value)}"
        if self.allowed:
            text += f"; allowed: {self.allowed}"
        parts.append(text)
        return escape(": ".join(parts))


def escape(text: str) -> str:
    r"""Escape control and invisible formatting characters so that a message stays one line.

    Newlines, tabs, escape sequences, NUL, bidirectional overrides and line separators
    become ``\n``, ``\x1b``, ``\u202e``... (as Python writes them), so that a file
    name or key cannot move the cursor, recolour the terminal or add a line.

    Parameters
    ----------
    text : str
        Any text.

    Returns
    -------
    str
        The text with those characters escaped.
    """
    if text.isprintable():
        return text
    out = []
    for ch in text:
        if ch.isprintable() or ch == " ":
            out.append(ch)
        elif ch in "\n\t\r":
            out.append({"\n": "\\n", "\t": "\\t", "\r": "\\r"}[ch])
        elif ord(ch) < 0x100:
            out.append(f"\\x{ord(ch):02x}")
        elif ord(ch) < 0x10000:
            out.append(f"\\u{ord(ch):04x}")
        else:
            out.append(f"\\U{ord(ch):08x}")
    return "".join(out)


def _show(value: Any, limit: int = 60) -> str:
    if isinstance(value, str):
        s = repr(value)
    elif isinstance(value, bool):
        s = "true" if value else "false"
    elif isinstance(value, Mapping):
        s = "a table {" + ", ".join(map(str, value)) + "}"
    else:
        s = repr(value)
    s = s.replace("\n", " ")
    return s if len(s) <= limit else s[: limit - 3] + "..."


# --- reading -------------------------------------------------------------------------------

_POS = re.compile(r"\(at line (\d+), column (\d+)\)")


def read_text_bounded(path: Path, what: str = "scenario file") -> str:
    """Read a UTF-8 text file that must be a regular file of at most MAX_FILE_BYTES.

    The file is checked with ``stat`` before it is opened, so that a FIFO (which would
    block), a device (``/dev/zero`` reads forever) or a directory is refused without
    reading, and opened non-blocking and checked again (it may have been swapped).

    Parameters
    ----------
    path : Path
        The file.
    what : str
        What the file is, for messages.

    Returns
    -------
    str
        Its text.

    Raises
    ------
    ScenarioError
        Missing, not a regular file, too large, unreadable, not UTF-8.
    """
    allowed = f"a UTF-8 TOML file (a regular file of at most {MAX_FILE_BYTES} bytes)"
    try:
        st = os.stat(path)
    except FileNotFoundError:
        if os.path.islink(path):
            raise ScenarioError("dangling symbolic link", file=path, allowed=allowed) from None
        raise ScenarioError("file not found", file=path) from None
    except OSError as e:  # ELOOP (a symbolic-link loop), EACCES on a parent, ENAMETOOLONG
        raise ScenarioError(f"cannot read: {e.strerror}", file=path, allowed=allowed) from None
    if stat.S_ISDIR(st.st_mode):
        raise ScenarioError(f"is a directory, not a {what}", file=path, allowed=allowed)
    if not stat.S_ISREG(st.st_mode):
        kind = ("a FIFO" if stat.S_ISFIFO(st.st_mode) else "a socket" if stat.S_ISSOCK(
            st.st_mode) else "a device" if stat.S_ISCHR(st.st_mode) or stat.S_ISBLK(
            st.st_mode) else "not a regular file")
        raise ScenarioError(f"not a regular file ({kind})", file=path, allowed=allowed)
    if st.st_size > MAX_FILE_BYTES:
        raise ScenarioError(f"file too large ({st.st_size} bytes)", file=path, allowed=allowed)
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0)
                     | getattr(os, "O_CLOEXEC", 0))
        try:
            if not stat.S_ISREG(os.fstat(fd).st_mode):
                raise ScenarioError("not a regular file", file=path, allowed=allowed)
            with os.fdopen(fd, "rb", closefd=False) as f:
                data = f.read(MAX_FILE_BYTES + 1)
        finally:
            os.close(fd)
    except OSError as e:
        raise ScenarioError(f"cannot read: {e.strerror}", file=path) from None
    if len(data) > MAX_FILE_BYTES:
        raise ScenarioError("file too large", file=path, allowed=allowed)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise ScenarioError(
            f"not UTF-8 text (byte {e.start})", file=path, allowed="a UTF-8 TOML file"
        ) from None


def check_values(table: Mapping[str, Any], file: str | Path | None, prefix: str = "") -> None:
    """Check the bounds every scenario value obeys (module docstring), walking iteratively.

    Parameters
    ----------
    table : mapping
        A scenario table (as read from TOML, or a sweep case).
    file : str or Path, optional
        For messages.
    prefix : str
        Dotted path of ``table``.

    Raises
    ------
    ScenarioError
        Naming the field: nested too deeply, a control character, an integer beyond 64
        bits, a number beyond :data:`MAX_MAGNITUDE`.
    """
    stack: list[tuple[str, Any, int]] = [(prefix, table, 0)]
    while stack:
        where, v, depth = stack.pop()
        if depth > MAX_DEPTH:
            raise ScenarioError("nested too deeply", file=file, field=where[:200] or None,
                                allowed=f"tables and arrays nested at most {MAX_DEPTH} deep")
        if isinstance(v, Mapping):
            for k, x in v.items():
                if not isinstance(k, str) or not k.isprintable():
                    raise ScenarioError("control character in a key", file=file,
                                        field=(where + "." if where else "") + str(k),
                                        allowed="keys of printable characters")
                stack.append(((where + "." if where else "") + k, x, depth + 1))
        elif isinstance(v, list | tuple):
            for i, x in enumerate(v):
                stack.append((f"{where}[{i}]", x, depth + 1))
        elif isinstance(v, str):
            bad = [c for c in v if c not in "\t\n\r"
                   and unicodedata.category(c) in ("Cc", "Cf", "Cs", "Zl", "Zp")]
            if bad:
                raise ScenarioError(
                    f"control character {escape(bad[0])} in a string", file=file,
                    field=where or None, value=v,
                    allowed="printable text (tab and newline allowed)")
        elif isinstance(v, bool):
            continue
        elif isinstance(v, int):
            if not -_INT64 <= v < _INT64:
                raise ScenarioError("integer beyond 64 bits", file=file, field=where or None,
                                    value=v, allowed="an integer in [-2**63, 2**63)")
        elif isinstance(v, float):
            if math.isfinite(v) and abs(v) > MAX_MAGNITUDE:
                raise ScenarioError(
                    "number too large for any physical input", file=file,
                    field=where or None, value=v,
                    allowed=f"a magnitude of at most {MAX_MAGNITUDE:g} (SI units)")


def _read_toml(path: Path) -> tuple[dict[str, Any], str]:
    text = read_text_bounded(path)
    try:
        data = tomllib.loads(text)
    except RecursionError:
        raise ScenarioError("nested too deeply", file=path,
                            allowed=f"tables and arrays nested at most {MAX_DEPTH} deep"
                            ) from None
    except tomllib.TOMLDecodeError as e:
        msg = str(e)
        m = _POS.search(msg)
        line = int(m.group(1)) if m else None
        col = int(m.group(2)) if m else None
        msg = _POS.sub("", msg).strip()
        if msg.startswith("Expected '=' after a key") or msg.startswith("Invalid statement"):
            hint = "key = value lines and [table] headers"
        else:
            hint = "TOML syntax (https://toml.io)"
        raise ScenarioError(
            f"TOML syntax error: {msg}", file=path, line=line, column=col, allowed=hint
        ) from None
    check_values(data, path)
    return data, text


def _as_path_list(value: Any, key: str, file: Path) -> list[str]:
    if isinstance(value, str):
        return [value]
    if isinstance(value, list) and all(isinstance(v, str) for v in value):
        return list(value)
    raise ScenarioError(
        "must name scenario files",
        file=file,
        field=key,
        value=value,
        allowed="a relative path string or an array of them",
    )


def read_scenario_table(
    path: str | Path, _chain: tuple[Path, ...] = (), *, allow_outside: bool = False,
    _root: Path | None = None,
) -> tuple[dict[str, Any], list[Path]]:
    """Read a scenario file with its ``extends`` and ``include`` resolved.

    Parameters
    ----------
    path : str or Path
        The scenario file.
    allow_outside : bool
        Let ``extends``/``include`` name files outside the directory tree of ``path``
        (``--allow-outside-includes``); see the module docstring.

    Returns
    -------
    table : dict
        The merged table; ``extends`` and ``include`` removed, everything else kept.
    sources : list of Path
        Every file read, the given one first.

    Raises
    ------
    ScenarioError
        On a missing file, a TOML syntax error, a bad ``extends``/``include``, a path
        outside the allowed tree, or a cycle.
    """
    path = Path(path)
    real = Path(os.path.realpath(path))
    root = _root if _root is not None else real.parent
    if real in _chain:
        cycle = " -> ".join(p.name for p in (*_chain, real))
        raise ScenarioError(
            f"extends/include cycle: {cycle}",
            file=_chain[0] if _chain else path,
            field="extends",
            allowed="a chain of files without loops",
        )
    if len(_chain) > MAX_DEPTH:
        raise ScenarioError("extends/include chain too long", file=path, field="extends",
                            allowed=f"at most {MAX_DEPTH} files deep")
    data, _ = _read_toml(path)
    sources = [path]
    merged: dict[str, Any] = {}
    for key in ("extends", "include"):
        if key not in data:
            continue
        names = _as_path_list(data.pop(key), key, path)
        if key == "extends" and len(names) != 1:
            raise ScenarioError(
                "extends names one base file",
                file=path,
                field="extends",
                value=names,
                allowed="one relative path (use include for several fragments)",
            )
        for name in names:
            target = (path.parent / name) if not Path(name).is_absolute() else Path(name)
            inside = f"a path relative to {path.parent or Path('.')} inside {root}"
            if not allow_outside:
                resolved = Path(os.path.realpath(target))
                if resolved != root and root not in resolved.parents:
                    raise ScenarioError(
                        "names a file outside the scenario's directory tree",
                        file=path, field=key, value=name,
                        allowed=inside + ", or --allow-outside-includes",
                    )
            if not target.exists() and not target.is_symlink():
                raise ScenarioError(
                    "file not found",
                    file=path,
                    field=key,
                    value=name,
                    allowed=inside,
                )
            sub, sub_sources = read_scenario_table(target, (*_chain, real),
                                                   allow_outside=allow_outside, _root=root)
            merged = deep_merge(merged, sub)
            sources += sub_sources
    merged = deep_merge(merged, data)
    return merged, sources


# --- paths in nested tables ----------------------------------------------------------------


def get_path(table: Mapping[str, Any], dotted: str, default: Any = _MISSING) -> Any:
    """Return ``table[a][b][c]`` for ``dotted = "a.b.c"`` (``default`` if absent).

    Parameters
    ----------
    table : mapping
        Nested tables.
    dotted : str
        Key path ``"a.b.c"``.
    default : any, optional
        Returned when a key is absent; without it a ``KeyError`` is raised.

    Returns
    -------
    any
        The value found.
    """
    cur: Any = table
    for part in dotted.split("."):
        if not isinstance(cur, Mapping) or part not in cur:
            if default is _MISSING:
                raise KeyError(dotted)
            return default
        cur = cur[part]
    return cur


def set_path(table: dict[str, Any], dotted: str, value: Any) -> dict[str, Any]:
    """Return a deep copy of ``table`` with ``a.b.c`` set to ``value`` (tables created).

    A string met on the way (a catalogue name such as ``vehicle = "paper000"``) is turned
    into ``{from = "paper000"}`` so that one parameter of a catalogue entry can be varied.

    Parameters
    ----------
    table : dict
        Nested tables (not modified).
    dotted : str
        Key path ``"a.b.c"``.
    value : any
        New value.

    Returns
    -------
    dict
        The modified copy.
    """
    out = copy.deepcopy(table)
    parts = dotted.split(".")
    cur = out
    for part in parts[:-1]:
        nxt = cur.get(part)
        if isinstance(nxt, str):
            nxt = {"from": nxt}
        elif not isinstance(nxt, dict):
            nxt = {}
        cur[part] = nxt
        cur = nxt
    cur[parts[-1]] = copy.deepcopy(value)
    return out


# --- validation ----------------------------------------------------------------------------


def model_classes(annotation: Any) -> list[type[BaseModel]]:
    """BaseModel classes reachable through Annotated/Optional/Union/list/dict wrappers.

    Parameters
    ----------
    annotation : any
        A field annotation.

    Returns
    -------
    list of type
        The pydantic model classes found (empty for plain types).
    """
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    out: list[type[BaseModel]] = []
    origin = typing.get_origin(annotation)
    if origin is None and not isinstance(annotation, types.UnionType):
        return out
    args = typing.get_args(annotation)
    if origin is typing.Annotated:
        args = args[:1]
    for a in args:
        out += model_classes(a)
    return out


def _walk(model: type[BaseModel], loc: tuple[Any, ...]) -> tuple[list[str], type[BaseModel] | None]:
    """Clean a pydantic ``loc`` (drop union/validator tags) and find the model at its end."""
    parts: list[str] = []
    cur: type[BaseModel] | None = model
    cands: list[type[BaseModel]] = [model]
    for item in loc:
        if isinstance(item, int):
            if parts:
                parts[-1] += f"[{item}]"
            continue
        named = [c for c in cands if c.__name__ == item]
        if named:  # pydantic names the union member it tried: follow that one
            cur = named[0]
            continue
        if cur is not None and item in cur.model_fields:
            parts.append(item)
            cands = model_classes(cur.model_fields[item].annotation)
            cur = cands[0] if cands else None
            continue
        if cur is None:
            # beyond any model (dict keys, unknown keys of a table): keep plain names
            if re.fullmatch(r"[A-Za-z_][\w\-]*", str(item)) and not _is_tag(str(item)):
                parts.append(str(item))
            continue
        if _is_tag(str(item)):
            continue
        parts.append(str(item))  # unknown key
        cur = None
    return parts, cur


def _model_names() -> set[str]:
    """Names of all pydantic model classes (pydantic puts union members' names in locs)."""
    out: set[str] = set()
    stack = [BaseModel]
    while stack:
        for sub in stack.pop().__subclasses__():
            if sub.__name__ not in out:
                out.add(sub.__name__)
                stack.append(sub)
    return out


def _is_tag(item: str) -> bool:
    """True for the parts of a pydantic ``loc`` that are not keys of the file."""
    return bool(
        re.search(r"[\[\]\(\)]", item)
        or item
        in {"str", "int", "float", "bool", "list", "dict", "tuple", "none", "is-instance", "any"}
        or item in _model_names()
    )


def _allowed_from_error(err: Mapping[str, Any]) -> str | None:
    t = err["type"]
    ctx = err.get("ctx") or {}
    bounds = {
        "greater_than": ("> ", "gt"),
        "greater_than_equal": (">= ", "ge"),
        "less_than": ("< ", "lt"),
        "less_than_equal": ("<= ", "le"),
    }
    if t in bounds:
        sym, key = bounds[t]
        return f"a number {sym}{ctx.get(key)}"
    simple = {
        "float_type": "a number",
        "float_parsing": "a number",
        "int_type": "an integer",
        "int_parsing": "an integer",
        "int_from_float": "an integer",
        "bool_type": "true or false",
        "bool_parsing": "true or false",
        "string_type": "a string",
        "model_type": "a table",
        "model_attributes_type": "a table",
        "dict_type": "a table",
        "list_type": "an array",
        "tuple_type": "an array",
        "finite_number": "a finite number (no inf or nan)",
        "missing": "this key is required",
        "frozen_set_type": "an array",
        "set_type": "an array",
    }
    if t in simple:
        return simple[t]
    if t == "literal_error":
        return f"one of {ctx.get('expected')}"
    if t == "enum":
        return f"one of {ctx.get('expected')}"
    if t in ("too_short", "too_long"):
        lo, hi = ctx.get("min_length"), ctx.get("max_length")
        if t == "too_short":
            return f"at least {lo} items"
        return f"at most {hi} items"
    if t == "seamanip":
        return ctx.get("allowed")
    if t in ("string_too_short", "string_too_long", "string_pattern_mismatch"):
        return err["msg"].removeprefix("String should ").removeprefix("have ")
    if t == "multiple_of":
        return f"a multiple of {ctx.get('multiple_of')}"
    return None


def _message(err: Mapping[str, Any]) -> str:
    t = err["type"]
    if t == "seamanip":
        return (err.get("ctx") or {}).get("message", "invalid value")
    if t == "missing":
        return "missing"
    if t == "extra_forbidden":
        return "unknown key"
    if t in ("value_error", "assertion_error"):
        return err["msg"].removeprefix("Value error, ").removeprefix("Assertion failed, ")
    if t.endswith("_type") or t.endswith("_parsing") or t == "int_from_float":
        return "wrong type"
    if t in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
        return "out of range"
    if t == "finite_number":
        return "not a finite number"
    return "value not allowed"


def error_from_validation(
    exc: ValidationError, model: type[BaseModel], file: str | Path | None, prefix: str = ""
) -> ScenarioError:
    """Turn a pydantic ``ValidationError`` into one :class:`ScenarioError`.

    The first error is reported (with the number of further problems, if any); unknown keys
    get a "did you mean" from the fields of the table they were found in.

    Parameters
    ----------
    exc : pydantic.ValidationError
        The error raised by validating ``model``.
    model : type
        The pydantic model validated.
    file : str or Path, optional
        Scenario file named in the message.
    prefix : str
        Dotted path prepended to the field name (for nested tables, e.g. sweep cases).

    Returns
    -------
    ScenarioError
    """
    errors = exc.errors(include_url=False)
    # With a union of sections pydantic reports the errors against every member; report one
    # against the member with the fewest errors (the one the user most likely meant).
    names = _model_names()
    keys = [tuple(i for i in e["loc"] if isinstance(i, str) and i in names) for e in errors]
    counts = {k: keys.count(k) for k in keys}
    err = errors[min(range(len(errors)), key=lambda i: (
        counts[keys[i]], errors[i]["type"] == "extra_forbidden", i))]
    if any(keys):
        errors = [e for e, k in zip(errors, keys, strict=True) if k == keys[errors.index(err)]]
    parts, cur = _walk(model, tuple(err["loc"]))
    field_path = ".".join(parts)
    if prefix:
        field_path = prefix + ("." + field_path if field_path else "")
    msg = _message(err)
    allowed = _allowed_from_error(err)
    value = err.get("input", _MISSING)
    ctx = err.get("ctx") or {}
    if err["type"] == "seamanip" and ctx.get("field"):
        field_path = ".".join(p for p in (field_path, ctx["field"]) if p)
        value = ctx.get("value", _MISSING)
    if err["type"] == "missing":
        value = _MISSING
        f = _field_at(model, tuple(err["loc"]))
        if f is not None and f.description:
            allowed = f"required: {f.description}"
    if err["type"] == "extra_forbidden":
        parent_parts, parent = _walk(model, tuple(err["loc"])[:-1])
        key = str(err["loc"][-1])
        known = list(parent.model_fields) if parent is not None else []
        close = did_you_mean(key, known)
        if close:
            msg += f" (did you mean {close!r}?)"
        if parent is model:
            known += [k for k in LAYER_KEYS if k not in known]
        allowed = "known keys: " + ", ".join(known) if known else None
        value = _MISSING
    if allowed is None:
        allowed = err["msg"]
    if len(errors) > 1:
        msg += f" (and {len(errors) - 1} more problem{'s' if len(errors) > 2 else ''})"
    return ScenarioError(msg, file=file, field=field_path or None, value=value, allowed=allowed)


def _field_at(model: type[BaseModel], loc: tuple[Any, ...]):
    cur: type[BaseModel] | None = model
    f = None
    for item in loc:
        if cur is None or not isinstance(item, str) or item not in cur.model_fields:
            if isinstance(item, int) or _is_tag(str(item)):
                continue
            return None
        f = cur.model_fields[item]
        cands = model_classes(f.annotation)
        cur = cands[0] if cands else None
    return f


def did_you_mean(word: str, known: list[str]) -> str | None:
    """The known name closest to ``word`` (case-insensitive difflib ratio >= 0.6), or None.

    Parameters
    ----------
    word : str
        The unknown name.
    known : list of str
        Valid names.

    Returns
    -------
    str or None
    """
    lower = {k.lower(): k for k in known}
    close = difflib.get_close_matches(word.lower(), list(lower), n=1, cutoff=0.6)
    return lower[close[0]] if close else None


def _known_kinds() -> str:
    return ", ".join(sorted(KINDS)) or "none registered"


def kind_of(table: Mapping[str, Any], file: str | Path | None) -> tuple[str, ModuleType]:
    """Return the ``kind`` of a scenario table and its module, or raise :class:`ScenarioError`.

    Parameters
    ----------
    table : mapping
        A scenario table.
    file : str or Path, optional
        Its file, for the error message.

    Returns
    -------
    kind : str
    module : module
        The kind's module (with ``Config`` and ``run``).
    """
    if "kind" not in table:
        raise ScenarioError(
            "missing", file=file, field="kind", allowed="one of " + _known_kinds()
        )
    kind = table["kind"]
    if not isinstance(kind, str) or kind not in KINDS:
        hint = ""
        if isinstance(kind, str):
            close = difflib.get_close_matches(kind, list(KINDS), n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise ScenarioError(
            "unknown kind" + hint, file=file, field="kind", value=kind,
            allowed="one of " + _known_kinds(),
        )
    try:
        module = kind_module(kind)
    except ImportError as e:  # a broken kind module is not the user's fault, but say so
        raise ScenarioError(
            f"the module of kind {kind!r} ({KINDS[kind]}) cannot be imported: {e}",
            file=file, field="kind", value=kind,
        ) from None
    return kind, module


def config_table(table: Mapping[str, Any], module: ModuleType) -> dict[str, Any]:
    """The part of a scenario table the kind's Config validates (layer keys removed).

    Parameters
    ----------
    table : mapping
        A whole scenario table.
    module : module
        The kind's module.

    Returns
    -------
    dict
        ``table`` without ``extends``, ``include``, ``sweep``, ``description`` unless the
        kind's ``Config`` has such a field.
    """
    fields = module.Config.model_fields
    return {k: v for k, v in table.items() if not (k in LAYER_KEYS and k not in fields)}


def validate_table(
    table: Mapping[str, Any], file: str | Path | None = None, prefix: str = ""
) -> tuple[ModuleType, BaseModel]:
    """Validate a (merged) scenario table with its kind's Config.

    Parameters
    ----------
    table : mapping
        Scenario table (layer keys such as ``sweep`` are ignored).
    file : str or Path, optional
        For messages.
    prefix : str
        Prepended to field paths in messages (used for sweep cases).

    Returns
    -------
    module, config
        The kind module and the validated ``Config`` instance.

    Raises
    ------
    ScenarioError
    """
    check_values(table, file, prefix)
    kind, module = kind_of(table, file)
    data = config_table(table, module)
    from seamanip.scenarios.vocabulary import check_renamed, translate_renamed

    check_renamed(data, getattr(module, "RENAMED", {}), file, prefix)
    if getattr(module, "RENAMED_ACCEPTED", None):
        data = translate_renamed(data, module.RENAMED_ACCEPTED)
    try:
        cfg = module.Config.model_validate(data)
    except ValidationError as e:
        raise error_from_validation(e, module.Config, file, prefix) from None
    except (ValueError, TypeError) as e:  # a validator raised outside pydantic's protocol
        raise ScenarioError(f"invalid scenario: {e}", file=file) from None
    if "description" in table and "description" not in module.Config.model_fields:
        if not isinstance(table["description"], str):
            raise ScenarioError(
                "wrong type", file=file, field="description", value=table["description"],
                allowed="a string",
            )
    from seamanip.scenarios.limits import check_consistency

    check_consistency(cfg, file, prefix)
    check_inputs = getattr(module, "check_inputs", None)
    if check_inputs is not None:  # files the run would read (databases, ...)
        from seamanip.scenarios.base import ScenarioInputError

        try:
            check_inputs(cfg, Path(file) if file is not None else None)
        except ScenarioInputError as e:
            value = e.value if e.value is not ScenarioInputError.NO_VALUE else \
                ScenarioError.NO_VALUE
            raise ScenarioError(str(e.message), file=file,
                                field=".".join(p for p in (prefix, e.field or "") if p)
                                or None, value=value, allowed=e.allowed) from None
    return module, cfg


@dataclass(frozen=True)
class Scenario:
    """A scenario file read, merged and validated.

    Attributes
    ----------
    path : Path
        The file given.
    text : str
        Its text, as written (embedded in the results).
    table : dict
        The merged table (``extends``/``include`` resolved), including layer keys.
    kind : str
        The scenario kind.
    module : module
        The kind's module (``Config``, ``run``, optional ``plot``).
    config : ScenarioModel
        The validated config.
    sources : list of Path
        Every file read.
    """

    path: Path
    text: str
    table: dict[str, Any]
    kind: str
    module: ModuleType
    config: BaseModel
    sources: list[Path] = field(default_factory=list)

    @property
    def sweep(self) -> dict[str, Any] | None:
        """The ``[sweep]`` table, or None."""
        return self.table.get("sweep")

    @property
    def description(self) -> str:
        """The scenario's free-text description ('' if none)."""
        d = self.table.get("description", "")
        return d if isinstance(d, str) else ""


def load_scenario(
    path: str | Path, *, allow_outside: bool = False, allow_large: bool = False
) -> Scenario:
    """Read, merge and validate a scenario file, resource bounds included.

    Parameters
    ----------
    path : str or Path
        Scenario file.
    allow_outside : bool
        Let ``extends``/``include`` leave the scenario's directory tree
        (``--allow-outside-includes``).
    allow_large : bool
        Lift the resource bounds of :mod:`seamanip.scenarios.limits` (``--allow-large``).

    Returns
    -------
    Scenario

    Raises
    ------
    ScenarioError
        With file, field path, bad value and what is allowed.
    """
    from seamanip.scenarios.limits import check_resources

    path = Path(path)
    table, sources = read_scenario_table(path, allow_outside=allow_outside)
    text = read_text_bounded(path)
    module, cfg = validate_table(table, path)
    check_resources(cfg, path, allow_large=allow_large)
    return Scenario(path, text, table, str(table["kind"]), module, cfg, sources)
