"""Discrete-time controllers running at their own rates inside a continuous simulation.

Issue 8, "controllers in the loop". The pieces:

* :class:`Controller` — the protocol a user controller implements: ``rate_hz``,
  ``reset()`` and ``step(t, measurements) -> commands``. A plain function
  ``f(t, measurements) -> commands`` becomes one with :func:`as_controller` /
  :class:`FunctionController`.
* :class:`Plant` — the continuous system: ``rhs(t, x, commands) -> dx/dt`` and
  ``outputs(t, x, commands) -> {name: value}`` (the true signals the sensors see), the
  initial (held) commands and the actuator limits, e.g. thruster signals ``u`` in
  ``[-1, 1]``, joint-motor voltages within the bus voltage, a winch command.
* :class:`~seamanip.control.sensors.Sensor` — noise, bias, transport delay, quantisation.
* :func:`simulate_closed_loop` — the scheduler.

Scheduler semantics (stated once; the loop is :func:`seamanip.sim.loop.simulate`)
--------------------------------------------------------------------------------
Controller ``i`` ticks at ``t0 + k / rate_hz_i``, k = 0, 1, ... (its first sample at the
start). The event times are the union of all ticks and the output grid (times closer than
1e-9 s are merged). At an event ``t_e``:

1. the plant is advanced from the previous event to ``t_e`` with the commands held
   constant (zero-order hold) — by ``scipy.integrate.solve_ivp`` (adaptive error control,
   restarted at every event with the last step size as first guess, since the right-hand
   side is discontinuous at the ticks) or, in fixed-step mode, by classical RK4 steps of
   ``fixed_dt`` (the controllers' periods and the output spacing must be multiples of it);
2. the true outputs at ``t_e`` are computed and recorded (sensor histories for delays);
3. every controller due at ``t_e`` reads the sensors (one noise draw per sensor per event)
   and the held internal signals, in the order given, and its commands replace the held
   ones from ``t_e`` on (clipped to the plant's limits, the clipping is logged). A
   controller sees the commands of a controller earlier in the list that ticked at the
   same instant (a cascade: an outer loop writing a set-point that an inner loop reads).

Command keys that the plant does not know are *internal signals* (set-points, mode
flags): they are held and passed to every controller in its measurements under their own
name. Two controllers may not write the same key.

Outputs at the output grid are recorded after step 3: ``result.commands[k]`` is the
command in force on ``[t_k, t_k+1)``.

:func:`simulate_closed_loop` is the run loop for a :class:`Plant` made of functions
(:class:`PlantSystem` adapts it); it owns no loop of its own.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seamanip.control.sensors import Sensor

Array = NDArray[np.float64]

__all__ = [
    "Controller",
    "FunctionController",
    "as_controller",
    "Plant",
    "ControllerLog",
    "ClosedLoopResult",
    "simulate_closed_loop",
    "event_times",
]

Commands = Mapping[str, ArrayLike]


@runtime_checkable
class Controller(Protocol):
    """What a discrete controller provides.

    Attributes
    ----------
    rate_hz : float
        Sampling rate [Hz], > 0.

    Methods
    -------
    reset()
        Restore the initial internal state (called once before a run).
    step(t, measurements)
        One sample: ``measurements`` maps sensor names (and held internal signals) to
        arrays; returns a mapping of command names to values (held until the next tick).
    """

    rate_hz: float

    def reset(self) -> None:
        """Restore the initial internal state."""
        ...

    def step(self, t: float, measurements: Mapping[str, Array]) -> Commands:
        """Compute the commands at sampling instant ``t``.

        Parameters
        ----------
        t : float
            Sampling instant [s].
        measurements : mapping
            Sensor readings by name (as produced by a
            :class:`~seamanip.control.sensors.SensorBank`).

        Returns
        -------
        Commands
            Mapping of command name to value (held until the next sample).
        """
        ...


@dataclass
class FunctionController:
    """A plain function ``fn(t, measurements) -> commands`` used as a controller.

    Parameters
    ----------
    fn : callable
        ``fn(t, measurements) -> dict``.
    rate_hz : float
        Sampling rate [Hz].
    name : str
        Label for logs.
    """

    fn: Callable[[float, Mapping[str, Array]], Commands]
    rate_hz: float
    name: str = "function"

    def reset(self) -> None:
        """Stateless: nothing to reset."""

    def step(self, t: float, measurements: Mapping[str, Array]) -> Commands:
        """Call the function.

        Parameters
        ----------
        t : float
            Sampling instant [s].
        measurements : mapping
            Sensor readings by name.

        Returns
        -------
        Commands
            ``fn(t, measurements)``.
        """
        return self.fn(t, measurements)


def as_controller(obj: Any, rate_hz: float | None = None, name: str | None = None
                  ) -> Controller:
    """Wrap a function as a :class:`FunctionController`, or check a controller object.

    Parameters
    ----------
    obj : Controller or callable
    rate_hz : float, optional
        Required for a plain function; overrides nothing for an object.
    name : str, optional

    Returns
    -------
    Controller

    Raises
    ------
    TypeError
        If ``obj`` is neither.
    ValueError
        If the rate is missing or not positive.
    """
    if hasattr(obj, "step") and hasattr(obj, "reset") and hasattr(obj, "rate_hz"):
        c = obj
    elif callable(obj):
        if rate_hz is None:
            raise ValueError("as_controller: a plain function needs rate_hz (its sampling "
                             "rate in Hz).")
        c = FunctionController(obj, float(rate_hz), name or getattr(obj, "__name__", "fn"))
    else:
        raise TypeError(f"as_controller: {obj!r} is neither a controller (rate_hz, reset, "
                        "step) nor a function.")
    r = float(c.rate_hz)
    if not (np.isfinite(r) and r > 0):
        raise ValueError(f"controller {_cname(c)}: rate_hz = {c.rate_hz!r}; allowed > 0 Hz.")
    return c


def _cname(c: Any) -> str:
    return str(getattr(c, "name", type(c).__name__))


@dataclass(frozen=True)
class Plant:
    """A continuous plant driven by held commands.

    Parameters
    ----------
    rhs : callable
        ``rhs(t, x, commands) -> dx/dt``; ``commands`` maps names to arrays.
    outputs : callable
        ``outputs(t, x, commands) -> {name: array}``: the true signals sensors can read.
    commands0 : mapping
        Initial command values (held until the first tick); also the set of command names
        the plant accepts.
    limits : mapping
        ``name -> (low, high)`` actuator limits; commands are clipped to them (logged).
    post_step : callable, optional
        ``x -> x`` applied after every integration segment (e.g. quaternion normalisation).
    name : str
    """

    rhs: Callable[[float, Array, Mapping[str, Array]], Array]
    outputs: Callable[[float, Array, Mapping[str, Array]], Mapping[str, ArrayLike]]
    commands0: Mapping[str, ArrayLike]
    limits: Mapping[str, tuple[ArrayLike, ArrayLike]] = field(default_factory=dict)
    post_step: Callable[[Array], Array] | None = None
    name: str = "plant"

    def __post_init__(self) -> None:
        for k in self.limits:
            if k not in self.commands0:
                raise ValueError(f"Plant {self.name}: limit on unknown command {k!r}; "
                                 f"commands are {sorted(self.commands0)}.")


#: what one controller read and wrote (the run loop's record, re-exported here)
from seamanip.sim.loop import ControllerLog  # noqa: E402


@dataclass
class ClosedLoopResult:
    """Output of :func:`simulate_closed_loop`.

    Attributes
    ----------
    t : ndarray (n,)
        Output times [s].
    x : ndarray (n, nx)
        States.
    commands : dict of name -> ndarray (n, ...)
        Commands in force on ``[t_k, t_{k+1})`` (plant commands and internal signals).
    outputs : dict of name -> ndarray (n, ...)
        True plant outputs.
    logs : dict of controller name -> ControllerLog
    n_rhs : int
        Right-hand-side evaluations.
    complete : bool
        False when stopped early.
    """

    t: Array
    x: Array
    commands: dict[str, Array]
    outputs: dict[str, Array]
    logs: dict[str, ControllerLog]
    n_rhs: int
    complete: bool = True


from seamanip.sim.loop import event_times  # noqa: E402  (re-export)


def simulate_closed_loop(
    plant: Plant,
    x0: ArrayLike,
    controllers: Sequence[Any],
    t_end: float,
    sensors: Sequence[Sensor] = (),
    *,
    t0: float = 0.0,
    dt_out: float | None = None,
    method: str = "LSODA",
    rtol: float = 1e-7,
    atol: float = 1e-9,
    max_step: float = np.inf,
    fixed_dt: float | None = None,
    seed: int | None = 0,
    record_outputs: bool = True,
    progress: Callable[[float, str], None] | None = None,
    should_stop: Callable[[], bool] | None = None,
    on_checkpoint: Callable[[ClosedLoopResult], None] | None = None,
    checkpoint_every_s: float = 2.0,
) -> ClosedLoopResult:
    """Run discrete controllers (each at its own rate) around a continuous plant.

    Parameters
    ----------
    plant : Plant
    x0 : array_like
        Initial state.
    controllers : sequence
        Controller objects or ``(function, rate_hz)`` pairs.
    t_end : float
        End time [s] (> ``t0``).
    sensors : sequence of Sensor
        Measurements the controllers read.
    t0 : float
        Start time [s].
    dt_out : float, optional
        Output spacing [s] (default: the fastest controller's period).
    method : str
        ``solve_ivp`` method between events (``"LSODA"``, ``"RK45"``, ``"DOP853"``,
        ``"Radau"``, ``"BDF"``); ignored in fixed-step mode.
    rtol, atol, max_step : float
        ``solve_ivp`` tolerances and largest step [s].
    fixed_dt : float, optional
        If given: fixed-step RK4 with steps ``<= fixed_dt`` [s] instead of ``solve_ivp``.
    seed : int or None
        Seed of the sensor noise.
    record_outputs : bool
        Evaluate and keep the plant outputs at the output times.
    progress, should_stop : callable, optional
        ``progress(fraction, message)``; ``should_stop()`` ends the run early.
    on_checkpoint : callable, optional
        ``on_checkpoint(run_so_far)`` with a :class:`ClosedLoopResult` of the samples so
        far (``complete = False``), at most every ``checkpoint_every_s`` of wall time.
    checkpoint_every_s : float
        Wall time between two checkpoints [s].

    Returns
    -------
    ClosedLoopResult

    Raises
    ------
    ValueError
        Bad times, duplicate writers of a command, a sensor name equal to a signal name.
    RuntimeError
        If the integrator fails.
    seamanip.sim.loop.SimulationDivergedError
        A blow-up (its ``partial`` holds the run loop's samples before).
    """
    from seamanip.sim.loop import simulate

    if not (np.isfinite(t_end) and t_end > t0):
        raise ValueError(f"simulate_closed_loop: t_end = {t_end!r}; allowed > t0 = {t0!r}.")
    ctrls = [as_controller(c[0], c[1]) if isinstance(c, tuple) and len(c) == 2
             and callable(c[0]) else as_controller(c) for c in controllers]
    if dt_out is None:
        dt_out = 1.0 / max((c.rate_hz for c in ctrls), default=1.0)
    if not (np.isfinite(dt_out) and dt_out > 0):
        raise ValueError(f"simulate_closed_loop: dt_out = {dt_out!r}; allowed > 0 s.")
    if fixed_dt is not None and not (np.isfinite(fixed_dt) and fixed_dt > 0):
        raise ValueError(f"simulate_closed_loop: fixed_dt = {fixed_dt!r}; allowed > 0 s.")
    system = PlantSystem(plant)
    def result(run: Any) -> ClosedLoopResult:
        return ClosedLoopResult(run.t, run.x, run.inputs, run.outputs, run.logs, run.n_rhs,
                                run.complete)

    common = dict(dt_out=dt_out, controllers=ctrls, sensors=sensors, t0=t0,
                  u0=plant.commands0, seed=seed, record_outputs=record_outputs,
                  progress=progress, should_stop=should_stop,
                  on_checkpoint=None if on_checkpoint is None
                  else (lambda r: on_checkpoint(result(r))),
                  checkpoint_every_s=checkpoint_every_s)
    if fixed_dt is not None:
        H = float(fixed_dt)
        aligned = all(abs(k - round(k)) <= 1e-9 * max(1.0, k) and round(k) >= 1 for k in
                      [1.0 / (c.rate_hz * H) for c in ctrls] + [dt_out / H])
        if aligned:  # every tick and output on the step grid: fixed macro steps
            run = simulate(system, x0, t_end, method="fixed", step=H, **common)
        else:  # RK4 steps <= fixed_dt dividing each interval between events
            run = simulate(system, x0, t_end, method="adaptive", rk_method="RK4",
                           max_step=H, **common)
    else:
        run = simulate(system, x0, t_end, method="adaptive", rk_method=method, rtol=rtol,
                       atol=atol, max_step=max_step, **common)
    return result(run)


class PlantSystem:
    """A :class:`Plant` seen as a :class:`seamanip.sim.system.System` (for the run loop).

    Parameters
    ----------
    plant : Plant
        The functions, initial commands and limits.
    """

    def __init__(self, plant: Plant) -> None:
        from seamanip.sim.system import Input

        self.plant = plant
        self.layout = None
        ins = []
        for k, v in plant.commands0.items():
            a = np.asarray(v, float)
            lo, hi = plant.limits.get(k, (None, None))
            ins.append(Input(k, a.shape, "1", lo, hi, a, f"command {k!r} of {plant.name}"))
        self.inputs = tuple(ins)

    def rhs(self, t: float, x: Array, u: Mapping[str, Array]) -> Array:
        """The plant's right-hand side.

        Parameters
        ----------
        t : float
            Time [s].
        x : ndarray
            State.
        u : mapping
            Held commands.

        Returns
        -------
        ndarray
        """
        return self.plant.rhs(t, x, u)

    def outputs(self, t: float, x: Array, u: Mapping[str, Array]) -> Mapping[str, ArrayLike]:
        """The plant's true outputs.

        Parameters
        ----------
        t : float
            Time [s].
        x : ndarray
            State.
        u : mapping
            Held commands.

        Returns
        -------
        mapping
        """
        return self.plant.outputs(t, x, u)

    def normalise(self, x: Array) -> Array:
        """The plant's ``post_step``.

        Parameters
        ----------
        x : ndarray
            State after a step.

        Returns
        -------
        ndarray
        """
        return x if self.plant.post_step is None else self.plant.post_step(x)

    def max_stable_step(self) -> float:
        """No bound known for a plain plant.

        Returns
        -------
        float
        """
        return np.inf
