"""The contract between scenario kinds and the scenario layer.

A scenario file is TOML with a top-level ``kind = "<name>"``. Each kind lives in
``seamanip.scenarios.kinds.<module>`` (registered in :mod:`seamanip.scenarios.registry`)
and provides

* ``Config``: a :class:`ScenarioModel` subclass (pydantic, unknown keys forbidden) with a
  field ``kind: Literal["<name>"]``; every physical field has its unit in its name or its
  description and a range check where physics sets one;
* ``run(cfg: Config, ctx: RunContext) -> RunResult``: does the work, reports progress
  through ``ctx.progress`` and returns the data. It never writes files itself: the scenario
  layer writes ``results.nc``, ``summary.json`` and the figures, so that outputs are atomic
  and uniform.

Long runs save progress through ``ctx.checkpoint``: call it from time to time (e.g. every
few hundred steps) with the dataset computed so far, or with a zero-argument callable that
builds it. The layer writes it to ``DIR.partial/results.nc`` (the first call at once, then at
most every ``checkpoint_interval_s`` seconds, atomically), so a crash or ``kill`` at 90 %
keeps what the last checkpoint held (about the first 90 %). On Ctrl-C ``ctx.should_stop()``
turns True: return the part computed with ``RunResult(..., complete=False)``. A long
computation before the first result (a ship's Cummins motion over its lead-in) polls it
too; stopped there, a kind has nothing to return and raises ``KeyboardInterrupt``, as a
second Ctrl-C does: the run ends at once (exit code 130) and keeps nothing.

Failures: a problem of the inputs found while running raises :class:`ScenarioInputError`;
a physics failure the settings cause (non-finite state, a solve that does not converge)
raises its subclass :class:`SimulationError`. Both name the scenario field to change and
may carry the results computed so far (``partial=``), which the layer keeps in
``DIR.partial``; the user gets one line and exit code 2.

Strict values: :class:`ScenarioModel` rejects a string or a boolean where a number is
expected (``"1.5"`` or ``true`` for a float), a number where a string or boolean is
expected, and NaN, even though pydantic's lax mode would coerce them. Field types with
range checks and their messages live in :mod:`seamanip.scenarios.schema`.

Physics modules never import this package (data flows one way).
"""

from __future__ import annotations

import math
import types
import typing
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, ValidationInfo, field_validator
from pydantic_core import PydanticCustomError


def _type_problem(annotation: Any, value: Any) -> str | None:
    """Return what was expected if ``value`` would only pass ``annotation`` by coercion."""
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        return _type_problem(typing.get_args(annotation)[0], value)
    if origin is typing.Union or origin is types.UnionType:
        problems = [_type_problem(a, value) for a in typing.get_args(annotation)]
        if any(p is None for p in problems):
            return None
        return " or ".join(dict.fromkeys(p for p in problems if p))
    if annotation is type(None):
        return None if value is None else "nothing (omit the key)"
    if annotation is bool:
        return None if isinstance(value, bool) else "true or false"
    if annotation is int:
        ok = isinstance(value, int) and not isinstance(value, bool)
        return None if ok else "an integer"
    if annotation is float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            return "a number"
        if isinstance(value, float) and math.isnan(value):
            return "a number (not nan)"
        return None
    if annotation is str:
        return None if isinstance(value, str) else "a string"
    if origin is dict and isinstance(value, dict):
        args = typing.get_args(annotation)
        for v in value.values():
            p = _type_problem(args[1], v) if len(args) == 2 else None
            if p is not None:
                return f"a table of {p.removeprefix('a ').removeprefix('an ')}s"
        return None
    if origin in (list, tuple, set, frozenset) and isinstance(value, list | tuple):
        raw = typing.get_args(annotation)
        args = [a for a in raw if a is not Ellipsis]
        if not args:
            return None
        if origin is tuple and Ellipsis not in raw and len(args) != len(value):
            return f"an array of {len(args)} items (got {len(value)})"
        if origin is tuple and len(args) > 1 and len(args) == len(value):
            items = zip(args, value, strict=True)
        else:
            items = ((args[0], v) for v in value)
        for a, v in items:
            p = _type_problem(a, v)
            if p is not None:
                return f"an array of {p.removeprefix('a ').removeprefix('an ')}s"
        return None
    return None


_NO_VALUE = object()


class ScenarioInputError(Exception):
    """A problem of the user's input that a kind's ``run`` finds only while running.

    For example a data file the scenario names is missing, or a solve the inputs make
    impossible.

    The scenario layer reports it like a validation error: one line naming the scenario
    file and ``field``, exit code 2. A missing file (``FileNotFoundError``) raised by
    ``run`` is treated the same way. Prefer checking in the Config's validators where
    possible, so that ``seamanip check`` catches it too.

    What was computed before the problem is not lost: pass it as ``partial`` (an
    ``xarray.Dataset``, or a zero-argument callable returning one) and the layer writes it
    to ``DIR.partial/results.nc`` (attributes ``complete = 0`` and ``failure`` = the
    message), as it does with checkpoints; without ``partial`` the last checkpoint, if
    any, is kept there.

    Parameters
    ----------
    message : str
        What is wrong and what to do.
    field : str, optional
        Dotted path of the scenario field to change (``simulation.coupling_dt_s``).
    value : Any, optional
        The value of that field, shown as ``got ...``.
    allowed : str, optional
        What is allowed instead (``"coupling_dt_s <= 0.018 s"``).
    partial : xarray.Dataset or callable, optional
        The results computed before the problem.
    """

    NO_VALUE = _NO_VALUE

    def __init__(
        self,
        message: str,
        field: str | None = None,
        *,
        value: Any = _NO_VALUE,
        allowed: str | None = None,
        partial: Any = None,
    ) -> None:
        super().__init__(message)
        self.message = message
        self.field = field
        self.value = value
        self.allowed = allowed
        self.partial = partial


class SimulationError(ScenarioInputError):
    """The simulation cannot go on with the scenario's settings (a physics failure).

    Raised by a kind (or the run loop) when the state becomes non-finite, a solve does not
    converge, a physical bound is crossed: a consequence of what the scenario asks for, so
    reported as a user error (one line naming the scenario file and the field to change,
    exit code 2), never as "internal error". Give the results up to the failure as
    ``partial`` so that they are kept in ``DIR.partial``.

    Example::

        raise SimulationError(
            f"tether state became non-finite at t = {t:.3f} s",
            field="simulation.coupling_dt_s", value=cfg.simulation.coupling_dt_s,
            allowed="coupling_dt_s < 0.018 s (tether axial mode)",
            partial=lambda: dataset_so_far(), time_s=t)

    Parameters
    ----------
    message : str
        What happened (the time, the block and state concerned).
    field : str, optional
        Dotted path of the scenario field to change.
    value : Any, optional
        Its value.
    allowed : str, optional
        What would work instead.
    partial : xarray.Dataset or callable, optional
        Results up to the failure.
    time_s : float, optional
        Simulated time of the failure [s] (recorded as ``failure_time_s``).
    """

    def __init__(
        self,
        message: str,
        field: str | None = None,
        *,
        value: Any = _NO_VALUE,
        allowed: str | None = None,
        partial: Any = None,
        time_s: float | None = None,
    ) -> None:
        super().__init__(message, field, value=value, allowed=allowed, partial=partial)
        self.time_s = time_s


class ScenarioModel(BaseModel):
    """Base of every scenario section: strict, immutable, unknown keys are errors."""

    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True)

    @field_validator("*", mode="before", check_fields=False)
    @classmethod
    def _no_coercion(cls, value: Any, info: ValidationInfo) -> Any:
        """Reject values pydantic's lax mode would silently coerce (``"1.5"``, ``true``)."""
        f = cls.model_fields.get(info.field_name or "")
        if f is None or isinstance(value, BaseModel):
            return value
        problem = _type_problem(f.annotation, value)
        if problem is not None:
            raise PydanticCustomError(
                "seamanip", "{message}", {"message": "wrong type", "allowed": problem}
            )
        return value


def _no_progress(fraction: float, message: str = "") -> None:
    return None


def _no_checkpoint(dataset: Any) -> None:
    return None


def _no_log(message: str) -> None:
    return None


@dataclass
class RunContext:
    """What a kind's ``run`` receives besides its config.

    Attributes
    ----------
    scenario_path : Path or None
        The file the config came from (for messages).
    progress : callable
        ``progress(fraction_done, message)``, fraction in [0, 1].
    quick : bool
        True for the demo's shortened runs (a kind may shorten durations).
    should_stop : callable
        Returns True once the user pressed Ctrl-C; long loops check it and return what
        they have computed so far (with ``RunResult.complete = False``).
    checkpoint : callable
        ``checkpoint(dataset_so_far)``: an ``xarray.Dataset`` or a zero-argument callable
        returning one (built only when the layer actually writes). Written to
        ``DIR.partial/results.nc`` at most every ``checkpoint_interval_s`` seconds, so call
        it as often as convenient. No-op outside the CLI.
    log : callable
        ``log(message)``: a note for the user (printed above the progress bar, suppressed
        by ``--quiet``).
    checkpoint_interval_s : float
        Minimum wall time between two checkpoint writes.
    loop_runs : list
        Timing of each run of the run loop (``{"simulated_s", "wall_s", "cpu_s"}``),
        appended by the kind's helper ``scenarios.kinds._common.run_loop``; reported as
        the real-time factor in ``summary.json`` and by ``seamanip run``.
    """

    scenario_path: Path | None = None
    progress: Callable[[float, str], None] = _no_progress
    quick: bool = False
    should_stop: Callable[[], bool] = lambda: False
    checkpoint: Callable[[Any], None] = _no_checkpoint
    log: Callable[[str], None] = _no_log
    checkpoint_interval_s: float = 2.0
    loop_runs: list[dict[str, float]] = field(default_factory=list)


@dataclass
class RunResult:
    """What a kind's ``run`` returns.

    Attributes
    ----------
    dataset : xarray.Dataset
        Time series and other arrays; every variable carries ``units`` and ``long_name``
        attributes.
    summary : dict
        JSON-serialisable headline numbers (units in key names, e.g. ``max_abs_torque_Nm``).
    figures : dict
        ``name -> matplotlib.figure.Figure``; written as ``<name>.png``.
    complete : bool
        False when the run was interrupted and holds only the part computed.
    loop_runs : list
        The context's run-loop timings (:attr:`RunContext.loop_runs`), filled in by the
        scenario layer.
    """

    dataset: Any
    summary: dict[str, Any]
    figures: dict[str, Any] = field(default_factory=dict)
    complete: bool = True
    loop_runs: list[dict[str, float]] = field(default_factory=list)
