"""Helpers shared by the scenario kinds (not a kind itself: the registry lists kinds by name)."""

from __future__ import annotations

from types import ModuleType
from typing import Any


def headless_pyplot() -> ModuleType:
    """``matplotlib.pyplot`` on the non-interactive Agg backend.

    A kind's ``plot(dataset)`` only builds figures for the caller to save (the scenario layer
    writes them); it must work without a display (CI, batch sweeps), so the backend is fixed to
    Agg before pyplot is first imported. Imported lazily: running a scenario without figures
    does not load matplotlib.

    Returns
    -------
    module
        ``matplotlib.pyplot``.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def step_refusal(bound: float, what: str = "") -> tuple[str, str]:
    """The message and the allowed values of a fixed step above a system's stable step.

    One wording for ``seamanip check`` (a kind's ``check_inputs``) and for the run loop's
    refusal (:func:`run_loop`), so that both print the same line.

    Parameters
    ----------
    bound : float
        ``system.max_stable_step()`` [s].
    what : str
        ``system.stability_limit()``: the mode that sets it.

    Returns
    -------
    message, allowed : str
    """
    why = f" ({what})" if what else ""
    return f"step above the system's stable RK4 step{why}", f"<= {bound:.4g} s"


#: :func:`check_step` bounds by the configuration they depend on
_STEP_BOUNDS: dict[str, tuple[float, str]] = {}


def check_step(step: float, key: str, make_plant: Any) -> None:
    """Refuse a fixed step above the stable step of the plant ``make_plant()`` builds.

    For a kind's ``check_inputs``: the same line as the run loop's refusal. The bound is
    cached by ``key`` (the configuration it depends on), so that a sweep's cases that differ
    elsewhere build the plant once.

    Parameters
    ----------
    step : float
        ``simulation.step_s`` [s].
    key : str
        What the bound depends on (e.g. a JSON dump of the relevant sections).
    make_plant : callable
        ``make_plant() -> system`` (with ``max_stable_step`` and ``stability_limit``), or
        None when the plant cannot be built here (the run reports why).

    Raises
    ------
    ScenarioInputError
        Naming ``simulation.step_s``, the mode and the bound.
    """
    from seamanip.scenarios.base import ScenarioInputError

    if key not in _STEP_BOUNDS:
        plant = make_plant()
        if plant is None:
            return
        _STEP_BOUNDS[key] = (float(plant.max_stable_step()), plant.stability_limit())
    bound, what = _STEP_BOUNDS[key]
    if step > bound * (1 + 1e-12):
        message, allowed = step_refusal(bound, what)
        raise ScenarioInputError(message, "simulation.step_s", value=step, allowed=allowed)


def run_loop(system: Any, x0: Any, t_end: float, ctx: Any, to_dataset: Any, *,
             step_field: str | None = None, step_value: float | None = None,
             **options: Any) -> Any:
    """Run ``system`` through the one run loop with the scenario layer's hooks.

    Progress, Ctrl-C and checkpoints come from ``ctx`` (:class:`RunContext`); a step above
    the system's stable bound and a blow-up become :class:`SimulationError` naming the
    scenario field of the step (``step_field``), with the samples before the blow-up kept
    as the partial result.

    Parameters
    ----------
    system : System
        The model (:mod:`seamanip.sim.system`).
    x0 : array_like
        Initial state.
    t_end : float
        End time [s].
    ctx : RunContext
        The scenario layer's context.
    to_dataset : callable
        ``to_dataset(run) -> xarray.Dataset``: the kind's dataset of a (partial) run.
    step_field : str, optional
        Dotted scenario field that sets the step (named in errors).
    step_value : float, optional
        Its value.
    **options
        Passed to :func:`seamanip.sim.loop.simulate` (``dt_out``, ``method``, ``step``,
        ``controllers``, ``on_block`` to stream the record, ...).

    Returns
    -------
    seamanip.sim.loop.Run
    """
    from seamanip.scenarios.base import SimulationError
    from seamanip.sim.loop import SimulationDivergedError, StepTooLargeError, simulate

    def checkpoint(run: Any) -> None:
        ctx.checkpoint(lambda: to_dataset(run))

    try:
        run = simulate(system, x0, t_end, progress=ctx.progress, should_stop=ctx.should_stop,
                       on_checkpoint=checkpoint,
                       checkpoint_every_s=getattr(ctx, "checkpoint_interval_s", 2.0),
                       **options)
        # the whole run as the last checkpoint, before the kind derives its outputs and
        # draws figures (a kill in those seconds then keeps the computed run; a fast run
        # may have had no checkpoint since its first sample)
        final = getattr(ctx.checkpoint, "write", None)
        if final is not None and run.t.size:
            final(to_dataset(run))
        runs = getattr(ctx, "loop_runs", None)
        if runs is not None and run.t.size:
            runs.append({"simulated_s": float(run.t[-1] - run.t[0]), "wall_s": run.wall_s,
                         "cpu_s": run.cpu_s, "checkpoints": run.n_checkpoints,
                         "checkpoint_wall_s": run.checkpoint_wall_s,
                         "block_wall_s": run.block_wall_s})
        return run
    except StepTooLargeError as e:
        message, allowed = step_refusal(e.bound, e.what)
        raise SimulationError(message, step_field, value=step_value, allowed=allowed) from None
    except SimulationDivergedError as e:
        part = e.partial
        raise SimulationError(
            str(e), step_field, value=step_value,
            allowed="a smaller step or milder settings" if step_field else None,
            partial=(lambda: to_dataset(part)) if part is not None and part.t.size else None,
            time_s=e.t) from None
