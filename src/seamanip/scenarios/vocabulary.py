"""One vocabulary for every scenario kind: shared sections and the keys they replaced.

The same thing has the same name, place, unit and sign in every kind:

=========================  ==================================================================
key                        meaning
=========================  ==================================================================
``environment.rho_kg_m3``  water density [kg m-3] (vehicle kinds; default: the vehicle's
                           design water)
``initial.position_ned_m`` start position of the vehicle's origin, NED [m] (z = depth)
``initial.rpy_deg``        start attitude: ZYX roll, pitch, yaw [deg] (NED / FRD)
``vehicle.locked_dofs``    hull DOFs held at zero
``tether.segments``        number of lumped-mass segments of a tether
``tether.length_m``        free length of a tether [m]
``tether.top_ned_m``       the tether's top (a fixed point or the winch), NED [m]
``control.thruster_signals``  one signal per thruster in [-1, 1], the vehicle's thruster
                           order (the assembly kind: ``thruster_signals`` of each vehicle
                           in ``[[bodies]]``); sign convention below
``sea.hs_m``               significant wave height Hs [m]
``sea.peak_frequency_rad_s``  JONSWAP peak frequency [rad s-1]
``sea.lead_in_s``          ship time discarded before the analysed run [s]
``*depth_change_m``        change of depth over the run [m], positive = deeper
``simulation.duration_s``  simulated time [s]
``simulation.step_s``      integration (or macro / coupling) step [s]
``simulation.method``      integration method (the choices depend on the kind)
``simulation.rtol/atol``   tolerances of the adaptive methods
``outputs.dt_s``           output sample interval [s]
``outputs.figures``        write the PNG figures
``outputs.csv``            also export the time series as CSV (as ``seamanip run --csv``)
=========================  ==================================================================

Thruster signals (every vehicle, :mod:`seamanip.actuators.thruster`): ``u_i`` is the
thruster's drive voltage as a fraction of its supply, ``u_i V_supply``, dimensionless in
[-1, 1]; ``u_i > 0`` turns the motor positively (right-handed) about the thruster's
``direction`` (body FRD), and the thruster pushes *along* its direction (ahead, its
stronger quadrant) when ``handedness_i u_i > 0``. Paper 000's vehicle: ``[left, right,
vertical]``, directions forward, forward, up, handedness +1, -1, +1 (counter-rotating
pair): ``[a, -a, 0]`` pushes forward (paper 000's ``u_PMP = [0.2, -0.2, 0]``), a positive
vertical signal pushes up. BlueROV2 Heavy: the order and table of
:mod:`seamanip.vehicles.catalogue` (``front_right_horizontal``, ...); forward at half
signal is ``[0.5, -0.5, -0.5, 0.5, 0, 0, 0, 0]``.

A kind lists the keys it renamed in its module attribute ``RENAMED`` (old dotted path ->
:class:`Renamed`); ``[]`` in a path stands for every table of an array of tables
(``cases[].significant_wave_height_m``). An old key in a scenario file is an error of one
line naming the file, the old key and the new one (:func:`check_renamed`), never accepted
silently nor reported as a generic unknown key. A kind whose shipped files still use the
old keys lists them in ``RENAMED_ACCEPTED`` instead: they are translated to the new ones
(:func:`translate_renamed`) until those files are updated.
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from typing import Any

from seamanip.scenarios.base import ScenarioModel
from seamanip.scenarios.schema import TimeStep, param

__all__ = ["THRUSTER_SIGNALS", "THRUSTER_SIGNALS_PAPER000", "Outputs", "Renamed",
           "check_renamed", "check_thruster_signals", "find_renamed", "translate_renamed"]

#: Field description of ``thruster_signals`` for any catalogue vehicle.
THRUSTER_SIGNALS = (
    "one signal per thruster in [-1, 1], the vehicle's thruster order (paper000: [left, "
    "right, vertical]; bluerov2_heavy: front_right, front_left, rear_right, rear_left "
    "horizontal, then the same four vertical): the drive voltage over the supply voltage; "
    "the thrust is ahead along the thruster's direction when handedness x signal > 0 "
    "(paper000: [a, -a, 0] pushes forward, vertical > 0 up; bluerov2_heavy forward: "
    "[a, -a, -a, a, 0, 0, 0, 0]; user guide, 'Thruster signals')")
#: Field description of ``thruster_signals`` for paper 000's three-thruster vehicle.
THRUSTER_SIGNALS_PAPER000 = (
    "thruster signals [left, right, vertical] in [-1, 1]: the drive voltage over the "
    "supply voltage; the thrust is ahead along the thruster's direction (forward, forward, "
    "up) when handedness (+1, -1, +1) x signal > 0: [a, -a, 0] pushes forward, vertical > 0 "
    "up (user guide, 'Thruster signals')")


@dataclass(frozen=True)
class Renamed:
    """Where a key moved, and how its value reads in the new place.

    Parameters
    ----------
    new : str
        Dotted path of the new key (``[]`` as in the old path).
    how : str
        How to write the new value when it is not the old one unchanged, e.g.
        ``"[0.0, 0.0, yaw_deg]"``; shown in the error.
    convert : callable, optional
        ``convert(old_value) -> new_value`` (for :func:`translate_renamed`); default:
        the value unchanged.
    sign : bool
        The new key has the opposite sign convention (the message says so).
    """

    new: str
    how: str = ""
    convert: Callable[[Any], Any] | None = None
    sign: bool = False


class Outputs(ScenarioModel):
    """What a run writes, and how often (the same section in every kind).

    Parameters
    ----------
    dt_s : float
        Output sample interval [s].
    figures : bool
        Write the kind's PNG figures.
    csv : bool
        Also export the time series as CSV files (as ``seamanip run --csv``).
    """

    dt_s: TimeStep = param(0.1, unit="s", description="output sample interval")
    figures: bool = param(True, description="write the PNG figures")
    csv: bool = param(False, description="also export the time series as CSV "
                      "(as seamanip run --csv)")


def check_thruster_signals(values: Any, n: int | None = None,
                           field: str = "control.thruster_signals") -> None:
    """Refuse thruster signals outside [-1, 1] or of the wrong count (one-line errors).

    Parameters
    ----------
    values : sequence of float
        The signals.
    n : int, optional
        Number of thrusters of the vehicle (not checked if None).
    field : str
        Dotted path of the field, for the message.

    Raises
    ------
    pydantic_core.PydanticCustomError
        From a validator: naming ``field`` (or ``field[i]``), the value and the range.
    """
    from seamanip.scenarios.schema import scenario_error

    if n is not None and len(values) != n:
        raise scenario_error(f"{len(values)} signals for {n} thrusters",
                             f"{n} values in [-1, 1] (one per thruster)", field, list(values))
    for i, u in enumerate(values):
        if abs(u) > 1.0:
            raise scenario_error("thruster signal out of range", "-1 <= signal <= 1",
                                 f"{field}[{i}]", u)


def _split(path: str) -> list[str]:
    return path.split(".")


def _walk(table: Any, parts: list[str], where: str) -> Iterator[tuple[str, Any, Any, str]]:
    """Yield ``(concrete path, parent table, value, key)`` of every match of ``parts``."""
    if not isinstance(table, Mapping) or not parts:
        return
    head, rest = parts[0], parts[1:]
    many = head.endswith("[]")
    key = head[:-2] if many else head
    if key not in table:
        return
    here = f"{where}.{key}" if where else key
    value = table[key]
    if not rest:
        yield here, table, value, key
        return
    if many:
        if isinstance(value, list):
            for i, item in enumerate(value):
                yield from _walk(item, rest, f"{here}[{i}]")
    else:
        yield from _walk(value, rest, here)


def find_renamed(table: Mapping[str, Any],
                 renames: Mapping[str, Renamed]) -> tuple[str, str, Renamed] | None:
    """The first old key present in ``table``.

    Parameters
    ----------
    table : mapping
        A scenario table (layer keys removed or not).
    renames : mapping
        Old dotted path -> :class:`Renamed`.

    Returns
    -------
    (old path, new path, Renamed) or None
        Concrete paths (array indices filled in, ``cases[1].hs_m``).
    """
    for old, r in renames.items():
        for here, _parent, _value, _key in _walk(table, _split(old), ""):
            new = r.new
            # fill the indices of the old path's arrays into the new path's
            idx = [s[s.index("[") :] for s in here.split(".") if "[" in s]
            for i in idx:
                new = new.replace("[]", i, 1)
            return here, new, r
    return None


def check_renamed(table: Mapping[str, Any], renames: Mapping[str, Renamed],
                  file: Any = None, prefix: str = "") -> None:
    """Refuse a key that was renamed: one line naming the file, the old and the new key.

    Parameters
    ----------
    table : mapping
        A scenario table.
    renames : mapping
        Old dotted path -> :class:`Renamed` (a kind's ``RENAMED``).
    file : str or Path, optional
        For the message.
    prefix : str
        Prepended to the field path (sweep cases).

    Raises
    ------
    seamanip.scenarios.load.ScenarioError
        ``file: old.key: old key, renamed to new.key (...)[; allowed: new.key = ...]``.
    """
    from seamanip.scenarios.load import ScenarioError

    hit = find_renamed(table, renames)
    if hit is None:
        return
    old, new, r = hit
    note = " (opposite sign: positive = deeper)" if r.sign else ""
    raise ScenarioError(
        f"old key, renamed to {new}{note} (one vocabulary in every kind)",
        file=file, field=".".join(p for p in (prefix, old) if p),
        allowed=f"{new} = {r.how}" if r.how else None)


def translate_renamed(table: Mapping[str, Any],
                      renames: Mapping[str, Renamed]) -> dict[str, Any]:
    """A copy of ``table`` with old keys moved to their new places (values converted).

    A new key already present wins over the old one.

    Parameters
    ----------
    table : mapping
        A scenario table.
    renames : mapping
        Old dotted path -> :class:`Renamed` (a kind's ``RENAMED_ACCEPTED``).

    Returns
    -------
    dict
        The translated copy.
    """
    out = copy.deepcopy(dict(table))
    while True:
        hit = find_renamed(out, renames)
        if hit is None:
            return out
        old, new, r = hit
        # remove the old key
        parent_path, _, key = old.rpartition(".")
        parent = _resolve(out, parent_path)
        value = parent.pop(key)
        if r.convert is not None:
            value = r.convert(value)
        npath, _, nkey = new.rpartition(".")
        target = _resolve(out, npath, create=True)
        if isinstance(target, dict):
            target.setdefault(nkey, value)


def _resolve(table: dict[str, Any], path: str, create: bool = False) -> Any:
    cur: Any = table
    if not path:
        return cur
    for part in path.split("."):
        name, _, idx = part.partition("[")
        if create and isinstance(cur, dict) and name not in cur:
            cur[name] = {}
        cur = cur[name]
        if idx:
            cur = cur[int(idx.rstrip("]"))]
    return cur
