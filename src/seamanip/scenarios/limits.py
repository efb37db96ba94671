"""Checks the scenario layer applies to every kind's validated config.

Two kinds of rule, both applied by ``seamanip check`` exactly as by ``run`` and ``sweep``
(before anything is computed):

**Consistency (always).** :func:`check_steps`: in every section that has a
``duration_s``, a time step (``step_s``, ``dt_s``, ``output_dt_s``, ``macro_step_s``,
``coupling_dt_s``) larger than the duration is refused, naming the step field, and so is
an output interval ``outputs.dt_s`` longer than ``simulation.duration_s``: a kind that
rounds ``duration / dt`` up to one step would otherwise simulate ``dt_s = 10`` s when
``duration_s = 0.5`` was asked for. The rule is
:func:`seamanip.scenarios.schema.step_within_duration`, which kinds should also call from
their own validators (with ``require_multiple=True`` where the run length is rounded to a
whole number of steps).

:func:`check_inertias`: a 3x3 matrix (or its diagonal) in a field whose name starts
with ``inertia`` and ends in ``_kg_m2`` must be a possible inertia tensor: its principal
moments obey the triangle inequality
(:func:`seamanip.scenarios.schema.principal_moments_problem`); ``[100, 1, 1]`` is refused.
Kinds should declare such fields as :data:`seamanip.scenarios.schema.InertiaMatrix3`.
:func:`check_consistency` applies both.

**Resources (lifted by ``--allow-large``).** :func:`check_resources`, and the sweep sizes
in :func:`seamanip.studies.sweep.plan_sweep`:

=====================  ===================================================================
bound                  value and meaning
=====================  ===================================================================
:data:`MAX_SAMPLES`    10 000 000 samples per time series (``duration_s`` over the output
                       step: ``outputs.dt_s``, ``output_dt_s``, else ``dt_s`` x
                       ``output_every``); 80 MB per
                       recorded quantity in float64
:data:`MAX_COUNT`      1 000 000 for any integer parameter other than a seed (numbers of
                       wave components, tether segments, output decimation...)
:data:`MAX_CASES`      10 000 sweep cases, and as many values per grid axis or random
                       samples (checked before any value is generated)
=====================  ===================================================================

These bounds keep a typing slip (``output_dt_s = 1e-9``, ``n_components = 4.6e18``, a
sweep of 10**9 samples) from exhausting the machine's memory; a study that really needs
more says so with ``--allow-large``.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

from pydantic import BaseModel

from seamanip.scenarios.load import ScenarioError
from seamanip.scenarios.schema import principal_moments_problem, step_within_duration

__all__ = ["MAX_CASES", "MAX_COUNT", "MAX_SAMPLES", "STEP_FIELDS", "check_consistency",
           "check_inertias", "check_resources", "check_steps", "sections"]

MAX_SAMPLES = 10_000_000
MAX_COUNT = 1_000_000
MAX_CASES = 10_000

#: Field names read as time steps of the section they are in.
STEP_FIELDS = ("dt_s", "step_s", "output_dt_s", "macro_step_s", "coupling_dt_s")

_LIFT = "or --allow-large to lift this bound"


def sections(cfg: BaseModel, prefix: str = "") -> Iterator[tuple[str, BaseModel]]:
    """Every model in a config (itself first) with its dotted path.

    Parameters
    ----------
    cfg : pydantic.BaseModel
        A validated config.
    prefix : str
        Dotted path of ``cfg``.

    Yields
    ------
    path : str
        Dotted path (``""`` for the config itself, ``thrusters[1]`` in lists).
    model : pydantic.BaseModel
        The section.
    """
    stack: list[tuple[str, BaseModel]] = [(prefix, cfg)]
    while stack:
        path, m = stack.pop(0)
        yield path, m
        for name in type(m).model_fields:
            v = getattr(m, name, None)
            p = f"{path}.{name}" if path else name
            if isinstance(v, BaseModel):
                stack.append((p, v))
            elif isinstance(v, list | tuple):
                stack += [(f"{p}[{i}]", x) for i, x in enumerate(v) if isinstance(x, BaseModel)]


def _num(m: BaseModel, name: str) -> float | None:
    v = getattr(m, name, None) if name in type(m).model_fields else None
    if isinstance(v, bool) or not isinstance(v, int | float):
        return None
    return float(v)


def _join(prefix: str, path: str, name: str) -> str:
    return ".".join(p for p in (prefix, path, name) if p)


def check_steps(cfg: BaseModel, file: str | Path | None, prefix: str = "") -> None:
    """Refuse a time step longer than the duration of its section (see the module docstring).

    Parameters
    ----------
    cfg : pydantic.BaseModel
        A validated config.
    file : str or Path, optional
        For messages.
    prefix : str
        Prepended to field paths.

    Raises
    ------
    ScenarioError
        Naming the step field.
    """
    for path, m in sections(cfg):
        duration = _num(m, "duration_s")
        if duration is None:
            continue
        for name in STEP_FIELDS:
            step = _num(m, name)
            if step is None:
                continue
            problem = step_within_duration(step, duration)
            if problem is not None:
                raise ScenarioError(problem[0], file=file, field=_join(prefix, path, name),
                                    value=step, allowed=problem[1])
    shared = _shared_output(cfg)
    if shared is not None:
        # a kind samples ``round(duration / dt)`` outputs: a duration that is not a whole
        # number of output intervals would end the run off the asked duration
        step, duration = shared
        problem = step_within_duration(step, duration, require_multiple=True)
        if problem is not None:
            raise ScenarioError(problem[0], file=file, field=_join(prefix, "", "outputs.dt_s"),
                                value=step, allowed=problem[1])


def _shared_output(cfg: BaseModel) -> tuple[float, float] | None:
    """``(outputs.dt_s, simulation.duration_s)`` of a config with both sections, or None."""
    out, sim = getattr(cfg, "outputs", None), getattr(cfg, "simulation", None)
    if not isinstance(out, BaseModel) or not isinstance(sim, BaseModel):
        return None
    step, duration = _num(out, "dt_s"), _num(sim, "duration_s")
    if step is None:  # an output interval left to default to the step
        step = _num(sim, "step_s")
    if step is None or duration is None:
        return None
    return step, duration


def check_inertias(cfg: BaseModel, file: str | Path | None, prefix: str = "") -> None:
    """Refuse an inertia tensor no body can have (see the module docstring).

    Parameters
    ----------
    cfg : pydantic.BaseModel
        A validated config.
    file : str or Path, optional
        For messages.
    prefix : str
        Prepended to field paths.

    Raises
    ------
    ScenarioError
        Naming the field and the violated inequality.
    """
    import numpy as np

    for path, m in sections(cfg):
        for name in type(m).model_fields:
            if not (name.startswith("inertia") and name.endswith("_kg_m2")):
                continue
            v = getattr(m, name, None)
            try:
                a = np.asarray(v, dtype=float)
            except (TypeError, ValueError):
                continue
            if a.shape == (3,):
                a = np.diag(a)
            if a.shape != (3, 3) or not np.all(np.isfinite(a)):
                continue
            problem = principal_moments_problem(0.5 * (a + a.T))
            if problem is not None:
                raise ScenarioError(problem, file=file, field=_join(prefix, path, name),
                                    value=v, allowed="an inertia tensor whose principal "
                                    "moments satisfy I1 + I2 >= I3 for every ordering")


def check_consistency(cfg: BaseModel, file: str | Path | None, prefix: str = "") -> None:
    """:func:`check_steps` and :func:`check_inertias` (applied to every validated config).

    Parameters
    ----------
    cfg : pydantic.BaseModel
        A validated config.
    file : str or Path, optional
        For messages.
    prefix : str
        Prepended to field paths.
    """
    check_steps(cfg, file, prefix)
    check_inertias(cfg, file, prefix)


def _is_seed(name: str) -> bool:
    return name == "seed" or name.endswith("_seed")


def check_resources(cfg: BaseModel, file: str | Path | None, *, allow_large: bool = False,
                    prefix: str = "") -> None:
    """Refuse configs whose outputs or counts exceed the bounds of the module docstring.

    Parameters
    ----------
    cfg : pydantic.BaseModel
        A validated config.
    file : str or Path, optional
        For messages.
    allow_large : bool
        Skip these checks (``--allow-large``).
    prefix : str
        Prepended to field paths.

    Raises
    ------
    ScenarioError
        Naming the field, the estimate and the bound.
    """
    if allow_large:
        return
    shared = _shared_output(cfg)
    if shared is not None and shared[0] > 0 and shared[1] / shared[0] > MAX_SAMPLES:
        n = shared[1] / shared[0]
        raise ScenarioError(
            f"{n:.3g} output samples per time series ({8 * n / 2**30:.3g} GiB per "
            "recorded quantity)", file=file, field=_join(prefix, "", "outputs.dt_s"),
            value=shared[0],
            allowed=f"at most {MAX_SAMPLES} samples (duration_s / output step), {_LIFT}")
    for path, m in sections(cfg):
        for name in type(m).model_fields:
            v: Any = getattr(m, name, None)
            if isinstance(v, int) and not isinstance(v, bool) and not _is_seed(name) \
                    and abs(v) > MAX_COUNT:
                raise ScenarioError(
                    "count too large for this machine", file=file,
                    field=_join(prefix, path, name), value=v,
                    allowed=f"at most {MAX_COUNT}, {_LIFT}")
        duration = _num(m, "duration_s")
        if duration is None:
            continue
        out_step, field = _num(m, "output_dt_s"), "output_dt_s"
        if out_step is None and _num(m, "dt_s") is not None:
            every = _num(m, "output_every") or 1.0
            out_step, field = _num(m, "dt_s") * every, "dt_s"  # type: ignore[operator]
        if out_step is None or out_step <= 0:
            continue
        n = duration / out_step
        if n > MAX_SAMPLES:
            raise ScenarioError(
                f"{n:.3g} output samples per time series ({8 * n / 2**30:.3g} GiB per "
                "recorded quantity)", file=file, field=_join(prefix, path, field),
                value=getattr(m, field),
                allowed=f"at most {MAX_SAMPLES} samples (duration_s / output step), {_LIFT}")
