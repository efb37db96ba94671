"""The one run loop: a :class:`~seamanip.sim.system.System` with controllers and sensors.

Every scenario runs through :func:`simulate`. The guarantees live here once:

* **controllers at their own rates** (zero-order hold): controller ``i`` ticks at
  ``t0 + k / rate_hz_i``; at a tick it reads the sensors (one noise draw per sensor per
  event, delays from the sensors' histories) and the held internal signals, and its
  commands replace the held ones from then on. Commands for the system's inputs are clipped
  to the inputs' physical limits; the time each limit was active is reported. Command keys
  the system does not know are internal signals (set-points), passed to every controller
  under their own name. Two controllers may not write the same key. A controller earlier in
  the list that ticks at the same instant is seen by later ones (cascades).
* **two integration modes**:

  - ``"adaptive"``: scipy's error-controlled integrators (``DOP853``, ``RK45``, ``LSODA``,
    ``Radau``, ``BDF``: the public ``scipy.integrate`` solver classes, stepped here one step
    at a time so that Ctrl-C, progress and checkpoints act between steps). Without
    controllers one solver runs across the output times (dense output) and restarts only at
    a system event (located as scipy's ``solve_ivp`` does: Brent's method on the dense
    output, ``xtol = rtol = 4 eps``); with controllers it restarts at every event time
    (ticks, outputs), with the last step size as the first guess, since the right-hand side
    is discontinuous at the ticks.
  - ``"fixed"``: macro step ``H``: the system's own ``advance(t, x, u, H)`` (sub-cycled
    parts, see :mod:`seamanip.sim.multirate`) or one classical RK4 step of its ``rhs``;
    a system with ``advance_span`` (compiled stretches) is called once per stretch between
    controller ticks and output samples.
    ``H`` is checked against ``system.max_stable_step()`` before the run: a larger step is
    refused with the bound named (:class:`StepTooLargeError`).

* **blow-up detection**: at every output sample the state and outputs must be finite and
  pass the system's ``check_state``; otherwise the run stops, keeps the samples before, and
  raises :class:`SimulationDivergedError` naming the time, the state block and what to change.
* **recording without copies**: times, states, held inputs and outputs go into buffers
  allocated before the run for its number of output samples (no per-sample objects, no
  growth); every :class:`Run`, a checkpoint's too, is views of them.
* **streaming** (opt-in, ``on_block``): the states, held inputs and outputs go into a
  buffer of ``block_samples`` rows instead; each completed block (and the rows so far,
  before every checkpoint and at the end) is handed to ``on_block(start, t, x, inputs,
  outputs)``, which derives what it keeps, and the rows are then reused. The memory of
  the record is one block, whatever the run's length; only the times (8 bytes per
  sample) and the controller logs grow. A streamed :class:`Run` keeps only its last
  state (``first_row = n - 1``).
* **checkpoints**: ``on_checkpoint(run_so_far)`` is called at most every
  ``checkpoint_every_s`` seconds of wall time (and once at the first output), with a
  :class:`Run` of the samples so far; a kill keeps the last checkpoint. The gap between two
  checkpoints is also at least 9 times the last one's cost, so that writing them takes at
  most ~10 % of a long run (whose checkpoints grow with it).
* **Ctrl-C**: ``should_stop()`` is polled at least every ``poll_every_s`` of wall time (and
  every step of the adaptive solvers); the run returns what it computed with
  ``complete = False``.
* **progress**: ``progress(fraction, message)`` about every 2 % of the simulated span.

Why written here: scipy integrates one ODE; python-control's ``interconnect`` composes LTI
and nonlinear I/O systems but has no multi-rate sampled controllers around an arbitrary
right-hand side with sub-cycled parts, events, sensor delays and noise, checkpoints or
stop requests. The loop keeps the solvers themselves from scipy.
"""

from __future__ import annotations

import time as _time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.integrate as _si
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import brentq

from seamanip.sim.system import Input

Array = NDArray[np.float64]

__all__ = [
    "ControllerLog",
    "Run",
    "SimulationDivergedError",
    "StepTooLargeError",
    "event_times",
    "simulate",
]

_EPS = np.finfo(float).eps

_METHODS = {"RK23": _si.RK23, "RK45": _si.RK45, "DOP853": _si.DOP853, "Radau": _si.Radau,
            "BDF": _si.BDF, "LSODA": _si.LSODA}


class StepTooLargeError(ValueError):
    """A fixed step above the system's stable bound.

    Parameters
    ----------
    step : float
        The step asked for [s].
    bound : float
        ``system.max_stable_step()`` [s].
    what : str
        Which mode of the system sets the bound.
    """

    def __init__(self, step: float, bound: float, what: str = "") -> None:
        self.step = float(step)
        self.bound = float(bound)
        self.what = what
        why = f" ({what})" if what else ""
        super().__init__(f"step {step:.6g} s is above the system's stable step "
                         f"{bound:.6g} s{why}; allowed: <= {bound:.6g} s")


class SimulationDivergedError(RuntimeError):
    """The state (or an output) became non-finite or physically impossible.

    Parameters
    ----------
    message : str
        What went wrong, where.
    t : float
        Time of the first bad sample [s].
    block : str or None
        State block (or output) that went bad.
    partial : Run or None
        The samples before (``complete = False``).
    """

    def __init__(self, message: str, t: float, block: str | None, partial: Run | None) -> None:
        super().__init__(message)
        self.t = float(t)
        self.block = block
        self.partial = partial


@dataclass
class ControllerLog:
    """What one controller read and wrote at its ticks.

    Attributes
    ----------
    t : ndarray (n,)
        Tick times [s].
    measurements : dict of name -> ndarray (n, ...)
    commands : dict of name -> ndarray (n, ...)
        After clipping.
    clipped : dict of name -> ndarray of bool (n,)
        True where a limit clipped the command.
    """

    t: Array
    measurements: dict[str, Array]
    commands: dict[str, Array]
    clipped: dict[str, Array]


@dataclass
class Run:
    """The one result type of a simulation.

    ``t``, ``x``, ``inputs`` and ``outputs`` are views of the run loop's preallocated
    buffers (a checkpoint's run is a prefix of the next one's, no copies): do not write
    into them.

    Attributes
    ----------
    t : ndarray (n,)
        Output times [s].
    x : ndarray (n, nx)
        States at those times.
    inputs : dict of name -> ndarray (n, ...)
        Held inputs and internal signals in force on ``[t_k, t_k+1)``.
    outputs : dict of name -> ndarray (n, ...)
        True system outputs at the output times (if recorded).
    logs : dict of controller name -> ControllerLog
    saturation_s : dict of input name -> float
        Simulated time during which a limit of that input clipped a command [s].
    complete : bool
        False when stopped early (Ctrl-C, divergence).
    n_rhs : int
        Right-hand-side evaluations (or macro steps' stage evaluations).
    n_steps : int
        Integrator steps (adaptive) or macro steps (fixed).
    n_events : int
        System events located (adaptive).
    info : dict
        Further counters a system's ``advance`` reports (e.g. tether sub-steps).
    system : object
        The system that ran (its ``layout`` labels ``x``).
    wall_s, cpu_s : float
        Wall-clock and process CPU time of the run [s] (the loop, from the start checks to
        the last sample; not the model's construction, the system's ``prepare`` or the
        checkpoints' writing).
    n_checkpoints : int
        Checkpoints handed to ``on_checkpoint``.
    checkpoint_wall_s : float
        Wall time spent in ``on_checkpoint`` [s].
    derived : dict
        What a caller derived from this run and wants to keep with it (a kind's dataset,
        built once for the last checkpoint and the result); dropped with the run.
    first_row : int
        Sample index of the first row of ``x``, ``inputs`` and ``outputs``: 0, except in a
        streamed run (``simulate(on_block=...)``), which holds only its last sample
        (``n - 1``; the other rows went to ``on_block``).
    block_wall_s : float
        Wall time spent in ``on_block`` [s] (not in ``wall_s`` and ``cpu_s``).
    """

    t: Array
    x: Array
    inputs: dict[str, Array] = field(default_factory=dict)
    outputs: dict[str, Array] = field(default_factory=dict)
    logs: dict[str, ControllerLog] = field(default_factory=dict)
    saturation_s: dict[str, float] = field(default_factory=dict)
    complete: bool = True
    n_rhs: int = 0
    n_steps: int = 0
    n_events: int = 0
    info: dict[str, Any] = field(default_factory=dict)
    system: Any = None
    wall_s: float = 0.0
    cpu_s: float = 0.0
    n_checkpoints: int = 0
    checkpoint_wall_s: float = 0.0
    derived: dict[str, Any] = field(default_factory=dict, repr=False, compare=False)
    first_row: int = 0
    block_wall_s: float = 0.0

    @property
    def real_time_factor(self) -> float:
        """Simulated span over wall time (``inf`` for a run too short to time).

        Returns
        -------
        float
        """
        span = float(self.t[-1] - self.t[0]) if self.t.size else 0.0
        return span / self.wall_s if self.wall_s > 0 else float("inf")

    def state(self, block: str) -> Array:
        """The samples of one named state block.

        Parameters
        ----------
        block : str
            Block name in ``system.layout``.

        Returns
        -------
        ndarray (n - first_row, size)
        """
        return self.x[:, self.system.layout[block]]

    def to_dataset(self, prefix: str = "") -> Any:
        """States, inputs and outputs as an xarray Dataset with units and long names.

        State blocks become variables named after the block (dots replaced by
        underscores); inputs ``input_<name>``; outputs ``<name>``.

        Parameters
        ----------
        prefix : str
            Added to every variable name.

        Returns
        -------
        xarray.Dataset
        """
        import xarray as xr

        from seamanip.sim.system import describe_inputs

        if self.first_row:
            raise ValueError(f"Run.to_dataset: a streamed run holds its last sample only "
                             f"(first_row = {self.first_row}); allowed: a run recorded "
                             "without on_block (its samples went to on_block)")
        dv: dict[str, Any] = {}
        lay = getattr(self.system, "layout", None)
        if lay is not None and self.x.size:
            for b in lay.blocks:
                if b.size == 0:
                    continue
                nm = prefix + b.name.replace(".", "_")
                dv[nm] = xr.Variable(("time", nm + "_index"), self.x[:, lay[b.name]],
                                     {"units": b.unit, "long_name": b.description or b.name})
        ins = describe_inputs(self.system)
        for k, v in self.inputs.items():
            spec = ins.get(k)
            nm = prefix + "input_" + k
            v = np.asarray(v)
            dims = ("time",) + tuple(f"{nm}_{i}" for i in range(v.ndim - 1))
            dv[nm] = xr.Variable(dims, v, {
                "units": spec.unit if spec else "1",
                "long_name": (spec.description if spec and spec.description else k)})
        return xr.Dataset(dv, coords={"time": ("time", self.t, {"units": "s",
                                                                  "long_name": "time"})})


def event_times(t0: float, t_end: float, rates_hz: Sequence[float], dt_out: float,
                tol: float = 1e-9) -> tuple[Array, NDArray[np.bool_], NDArray[np.bool_]]:
    """Merged event grid of controller ticks and output times.

    Parameters
    ----------
    t0, t_end : float
        Interval [s].
    rates_hz : sequence of float
        Controller rates.
    dt_out : float
        Output spacing [s].
    tol : float
        Times closer than this are one event [s].

    Returns
    -------
    t : ndarray (n,)
        Event times (first ``t0``, last ``t_end``).
    ticks : ndarray of bool (n, n_controllers)
        Which controllers tick at each event.
    out : ndarray of bool (n,)
        Output events.
    """
    span = t_end - t0
    groups: list[tuple[Array, int]] = []
    for i, r in enumerate(rates_hz):
        n = int(np.floor(span * r + 1e-9))
        groups.append((t0 + np.arange(n + 1) / r, i))
    n_out = int(np.floor(span / dt_out + 1e-9))
    to = t0 + np.arange(n_out + 1) * dt_out
    if t_end - to[-1] > tol:
        to = np.append(to, t_end)
    groups.append((to, -1))
    allt = np.concatenate([g for g, _ in groups])
    who = np.concatenate([np.full(g.size, i) for g, i in groups])
    order = np.argsort(allt, kind="stable")
    allt, who = allt[order], who[order]
    new = np.concatenate([[True], np.diff(allt) > tol])
    idx = np.cumsum(new) - 1
    t = allt[new]
    nc = len(rates_hz)
    ticks = np.zeros((t.size, nc), bool)
    out = np.zeros(t.size, bool)
    for j, w in zip(idx, who, strict=True):
        if w < 0:
            out[j] = True
        else:
            ticks[j, w] = True
    return t, ticks, out


def _cname(c: Any, i: int) -> str:
    return str(getattr(c, "name", None) or type(c).__name__ or f"controller{i}")


class _Controllers:
    """Held inputs, controller ticks, clipping and logs (shared by both modes)."""

    def __init__(self, system: Any, controllers: Sequence[Any], sensors: Sequence[Any],
                 u0: Mapping[str, ArrayLike] | None, seed: int | None) -> None:
        from seamanip.control.interface import as_controller
        from seamanip.control.sensors import SensorBank

        self.system = system
        self.specs: dict[str, Input] = {i.name: i for i in getattr(system, "inputs", ())}
        self.ctrls = []
        for c in controllers:
            if isinstance(c, tuple) and len(c) == 2 and callable(c[0]):
                self.ctrls.append(as_controller(c[0], c[1]))
            else:
                self.ctrls.append(as_controller(c))
        self.names: list[str] = []
        for i, c in enumerate(self.ctrls):
            nm = _cname(c, i)
            while nm in self.names:
                nm += "'"
            self.names.append(nm)
        self.held: dict[str, Array] = {k: s.initial() for k, s in self.specs.items()}
        for k, v in (u0 or {}).items():
            if k in self.specs:
                a, _ = self.specs[k].clip(v)
                if a.shape != self.specs[k].shape:
                    raise ValueError(f"initial input {k!r} has shape {a.shape}; the system "
                                     f"expects {self.specs[k].shape}")
                self.held[k] = a
            else:
                self.held[k] = np.array(v, dtype=float)
        self.bank = SensorBank(tuple(sensors), seed=seed)
        self.sensor_keys = {s.key for s in self.bank.sensors}
        self.writer: dict[str, str] = {}
        self.logs = {n: {"t": _Series(), "m": _Series(), "c": _Series(), "clip": _Series()}
                     for n in self.names}
        self.active: dict[str, bool] = {}
        self.sat_s: dict[str, float] = {}
        for c in self.ctrls:
            bind = getattr(c, "bind", None)
            if bind is not None:
                bind(system)
            c.reset()

    @property
    def rates(self) -> list[float]:
        return [float(c.rate_hz) for c in self.ctrls]

    def record(self, t: float, y: Mapping[str, ArrayLike]) -> None:
        if self.bank.sensors:
            self.bank.record(t, {k: np.asarray(v, float) for k, v in y.items()})

    def tick(self, t: float, due: Sequence[int]) -> None:
        meas = self.bank.read(t) if self.bank.sensors else {}
        for i in due:
            c, nm = self.ctrls[i], self.names[i]
            m = dict(meas)
            for k, v in self.held.items():
                if k not in self.specs:
                    m[k] = v
            cmds = c.step(t, m)
            lg = self.logs[nm]
            lg["t"].append("t", t, float)
            for k, v in m.items():
                lg["m"].append(k, v, float)
            for k, v in (cmds or {}).items():
                w = self.writer.setdefault(k, nm)
                if w != nm:
                    raise ValueError(f"command {k!r} is written by both {w!r} and {nm!r}; "
                                     "allowed one writer per key")
                if k in self.sensor_keys:
                    raise ValueError(f"controller {nm!r} writes {k!r}, which is also a "
                                     "sensor name")
                a = np.array(v, dtype=float)
                clipped = np.zeros(a.shape, bool)
                if k in self.specs:
                    if a.shape != self.specs[k].shape:
                        raise ValueError(f"controller {nm!r}: command {k!r} has shape "
                                         f"{a.shape}; the system expects "
                                         f"{self.specs[k].shape}")
                    if not np.all(np.isfinite(a)):
                        raise SimulationDivergedError(
                            f"controller {nm!r}: command {k!r} = {a!r} at t = {t:.6g} s is "
                            "not finite", t, k, None)
                    a, clipped = self.specs[k].clip(a)
                    self.active[k] = bool(np.any(clipped))
                self.held[k] = a
                lg["c"].append(k, a)
                lg["clip"].append(k, bool(np.any(clipped)), bool)

    def account(self, dt: float) -> None:
        for k, on in self.active.items():
            if on:
                self.sat_s[k] = self.sat_s.get(k, 0.0) + dt

    def finish_logs(self) -> dict[str, ControllerLog]:
        """The logs so far: views of their buffers, no copies."""
        return {nm: ControllerLog(lg["t"].view().get("t", np.empty(0)), lg["m"].view(),
                                  lg["c"].view(), lg["clip"].view())
                for nm, lg in self.logs.items()}

    def reserve(self, ticks: Sequence[int]) -> None:
        """Size each controller's log for its number of ticks (before the run)."""
        for nm, n in zip(self.names, ticks, strict=True):
            for series in self.logs[nm].values():
                series.reserve(n)


class _Series:
    """Values appended per name into preallocated buffers, each name with its own count.

    For controller logs: a name may be missing at some ticks (a command written only now
    and then), so its values are those of the ticks it had, as a list would hold them.
    Buffers are allocated for the reserved number of ticks and grow by half if full;
    :meth:`view` returns views of the values so far.
    """

    def __init__(self) -> None:
        self.cap = 64
        self.bufs: dict[str, NDArray[Any]] = {}
        self.ns: dict[str, int] = {}

    def reserve(self, capacity: int) -> None:
        self.cap = max(self.cap, int(capacity))
        for k, b in self.bufs.items():
            if b.shape[0] < self.cap:
                self._grow(k, self.cap)

    def _grow(self, k: str, cap: int) -> None:
        b = self.bufs[k]
        grown = np.empty((cap, *b.shape[1:]), b.dtype)
        grown[:self.ns[k]] = b[:self.ns[k]]
        self.bufs[k] = grown

    def append(self, k: str, v: ArrayLike, dtype: Any = None) -> None:
        a = np.asarray(v, dtype)
        b = self.bufs.get(k)
        if b is None:
            b = self.bufs[k] = np.empty((self.cap, *a.shape), a.dtype)
            self.ns[k] = 0
        elif a.shape != b.shape[1:]:
            raise ValueError(f"simulate: logged {k!r} changed shape from {b.shape[1:]} to "
                             f"{a.shape}; allowed: a fixed shape")
        i = self.ns[k]
        if i == b.shape[0]:
            self._grow(k, b.shape[0] + b.shape[0] // 2)
            b = self.bufs[k]
        b[i] = a
        self.ns[k] = i + 1

    def view(self) -> dict[str, NDArray[Any]]:
        return {k: b[:self.ns[k]] for k, b in self.bufs.items()}


class _Columns:
    """Named sample columns in preallocated buffers: ``name -> (capacity, *shape)``.

    A name first seen at sample ``i`` gets its buffer then, its rows before ``i`` filled
    with NaN (0 for non-float values); a full buffer grows by half (the run loop reserves
    the number of output samples before the run, so it grows only for unforeseen ones).
    :meth:`view` returns views of the rows in use: later samples go to rows not in them.
    """

    def __init__(self, capacity: int = 0) -> None:
        self.cap = max(int(capacity), 1)
        self.bufs: dict[str, NDArray[Any]] = {}
        self.n = 0

    def reserve(self, capacity: int) -> None:
        if capacity > self.cap:
            self._resize(int(capacity))

    def _resize(self, cap: int) -> None:
        for k, b in self.bufs.items():
            grown = np.empty((cap, *b.shape[1:]), b.dtype)
            grown[:self.n] = b[:self.n]
            self.bufs[k] = grown
        self.cap = cap

    def append(self, row: Mapping[str, ArrayLike]) -> None:
        i = self.n
        if i == self.cap:
            self._resize(max(64, self.cap + self.cap // 2))
        for k, v in row.items():
            b = self.bufs.get(k)
            if b is None:
                a = np.asarray(v)
                b = np.empty((self.cap, *a.shape), a.dtype)
                if i:
                    b[:i] = np.nan if b.dtype.kind in "fc" else 0
                self.bufs[k] = b
            elif np.shape(v) != b.shape[1:]:
                raise ValueError(f"simulate: signal {k!r} changed shape from {b.shape[1:]} to "
                                 f"{np.shape(v)} at sample {i}; allowed: a fixed shape")
            b[i] = v
        for k, b in self.bufs.items():
            if k not in row:  # a signal that stopped being reported: NaN from here
                b[i] = np.nan if b.dtype.kind in "fc" else 0
        self.n = i + 1

    def view(self) -> dict[str, NDArray[Any]]:
        return {k: b[:self.n] for k, b in self.bufs.items()}

    def last(self) -> dict[str, NDArray[Any]]:
        """Copies of the last row in use (one row each; none if empty)."""
        a = max(self.n - 1, 0)
        return {k: b[a:self.n].copy() for k, b in self.bufs.items()}

    def clear(self) -> None:
        """Forget the rows in use: the next sample goes to row 0 (buffers kept)."""
        self.n = 0


#: Rows of the block buffer of a streamed run (``simulate(on_block=...)``).
BLOCK_SAMPLES = 4096


class _Recorder:
    """Output samples, finite checks, checkpoints and stop polling.

    Times, states, held inputs and outputs go into preallocated column buffers (sized by
    :meth:`reserve` from the number of output samples), so that recording a sample
    allocates nothing and a :class:`Run` of the samples so far (every checkpoint's) is
    made of views, not copies. With ``on_block`` (streaming) the states, inputs and
    outputs go into buffers of ``block`` rows, handed to ``on_block`` when full and
    before every :class:`Run` is made (:meth:`flush`), then reused; only the times are
    kept for the whole run.
    """

    def __init__(self, system: Any, record_outputs: bool, check_finite: bool,
                 on_checkpoint: Callable[[Run], None] | None, checkpoint_every_s: float,
                 should_stop: Callable[[], bool], poll_every_s: float,
                 field_hint: str | None,
                 on_block: Callable[..., None] | None = None,
                 block: int = BLOCK_SAMPLES) -> None:
        self.system = system
        self.record_outputs = record_outputs
        self.check_finite = check_finite
        self.on_checkpoint = on_checkpoint
        self.every = float(checkpoint_every_s)
        self.stop_fn = should_stop
        self.poll_every = float(poll_every_s)
        self.hint = field_hint
        self.on_block = on_block
        self.block = max(int(block), 1)
        self.ts = _Columns()  # "t": every sample
        self.xs = _Columns()  # "x": every sample, or the current block (streaming)
        self.us = _Columns()
        self.ys = _Columns()
        self.kept: tuple[Array, dict, dict] | None = None  # streaming: the last sample
        self.block_wall = 0.0
        self.block_cpu = 0.0
        self.last_cp: float | None = None
        self.cp_wall = 0.0
        self.cp_last_cost = 0.0
        self.cp_cpu = 0.0
        self.n_cp = 0
        self.last_poll = _time.perf_counter()
        self.stopped = False
        self.check = getattr(system, "check_state", None)

    @property
    def n(self) -> int:
        return self.ts.n

    def reserve(self, n_samples: int) -> None:
        """Size the buffers for ``n_samples`` output samples (before the first)."""
        self.ts.reserve(n_samples)
        rows = n_samples if self.on_block is None else min(n_samples, self.block)
        for c in (self.xs, self.us, self.ys):
            c.reserve(rows)

    def flush(self) -> None:
        """Streaming: hand the rows recorded since the last block to ``on_block``."""
        k = self.xs.n
        if self.on_block is None or k == 0:
            return
        w0, c0 = _time.perf_counter(), _time.process_time()
        start = self.n - k
        self.on_block(start, self.ts.bufs["t"][start:self.n], self.xs.bufs["x"][:k],
                      self.us.view(), self.ys.view())
        self.kept = (self.xs.last()["x"], self.us.last(), self.ys.last())
        for c in (self.xs, self.us, self.ys):
            c.clear()
        self.block_wall += _time.perf_counter() - w0
        self.block_cpu += _time.process_time() - c0

    def record(self) -> tuple[Array, dict[str, Array], dict[str, Array], int]:
        """States, inputs, outputs and the index of their first row, for a :class:`Run`.

        Views of the buffers; streaming: after :meth:`flush`, copies of the last sample.
        """
        if self.on_block is None:
            return self.states(), self.us.view(), self.ys.view(), 0
        self.flush()
        if self.kept is None:
            return np.empty((0, 0)), {}, {}, 0
        x, us, ys = self.kept
        return x, dict(us), dict(ys), self.n - 1

    def sample(self, t: float, x: Array, held: Mapping[str, Array],
               ctl: _Controllers, make_run: Callable[[bool], Run]) -> None:
        y = None
        if self.record_outputs:
            y = {k: np.asarray(v, float) for k, v in self.system.outputs(t, x, held).items()}
        if self.check_finite:
            self._check(t, x, y, make_run)
        self.ts.append({"t": t})
        self.xs.append({"x": x})
        self.us.append(held)
        if y is not None:
            self.ys.append(y)
        if self.on_block is not None and self.xs.n == self.block:
            self.flush()
        if self.on_checkpoint is not None:
            now = _time.perf_counter()
            # at most every `every` s, and at most ~10 % of the wall time: a long run's
            # checkpoints grow with it, so the interval grows with their cost
            gap = max(self.every, 9.0 * self.cp_last_cost)
            if self.last_cp is None or now - self.last_cp >= gap:
                if self.on_block is not None:  # block time, not the checkpoint's
                    self.flush()
                    now = _time.perf_counter()
                c0 = _time.process_time()
                self.on_checkpoint(make_run(False))
                self.last_cp = _time.perf_counter()  # the interval runs between writes
                self.cp_last_cost = self.last_cp - now
                self.cp_wall += self.cp_last_cost
                self.cp_cpu += _time.process_time() - c0
                self.n_cp += 1

    def times(self) -> Array:
        """The sample times so far (a view)."""
        b = self.ts.bufs.get("t")
        return b[:self.n] if b is not None else np.empty(0)

    def states(self) -> Array:
        """The state samples so far (a view: later samples go to rows not yet in it)."""
        b = self.xs.bufs.get("x")
        return b[:self.xs.n] if b is not None else np.empty((0, 0))

    def _check(self, t: float, x: Array, y: dict | None, make_run: Callable[[bool], Run]
               ) -> None:
        bad = None
        if not np.all(np.isfinite(x)):
            i = int(np.flatnonzero(~np.isfinite(x))[0])
            lay = getattr(self.system, "layout", None)
            blk = lay.block_of(i).name if lay is not None else f"x[{i}]"
            bad = (f"state block {blk!r} became non-finite", blk)
        elif y is not None:
            for k, v in y.items():
                if not np.all(np.isfinite(v)):
                    bad = (f"output {k!r} became non-finite", k)
                    break
        if bad is None and self.check is not None:
            why = self.check(t, x)
            if why:
                bad = (why, None)
        if bad is not None:
            hint = f"; {self.hint}" if self.hint else ""
            raise SimulationDivergedError(f"simulation diverged at t = {t:.6g} s: {bad[0]}{hint}",
                                     t, bad[1], make_run(False))

    def poll(self) -> bool:
        now = _time.perf_counter()
        if now - self.last_poll >= self.poll_every:
            self.last_poll = now
            if self.stop_fn():
                self.stopped = True
        return self.stopped


def simulate(
    system: Any,
    x0: ArrayLike,
    t_end: float,
    *,
    dt_out: float,
    method: str = "adaptive",
    step: float | None = None,
    controllers: Sequence[Any] = (),
    sensors: Sequence[Any] = (),
    u0: Mapping[str, ArrayLike] | None = None,
    t0: float = 0.0,
    rk_method: str = "DOP853",
    rtol: float = 1e-8,
    atol: float = 1e-10,
    max_step: float = np.inf,
    seed: int | None = 0,
    record_outputs: bool = True,
    check_finite: bool = True,
    progress: Callable[[float, str], None] | None = None,
    should_stop: Callable[[], bool] | None = None,
    on_checkpoint: Callable[[Run], None] | None = None,
    checkpoint_every_s: float = 2.0,
    poll_every_s: float = 0.2,
    field_hint: str | None = None,
    on_block: Callable[[int, Array, Array, dict[str, Array], dict[str, Array]], None]
    | None = None,
    block_samples: int = BLOCK_SAMPLES,
) -> Run:
    """Run ``system`` from ``x0`` with controllers and sensors (see the module docstring).

    Parameters
    ----------
    system : System
    x0 : array_like (nx,)
        Initial state.
    t_end : float
        End time [s] (> ``t0``).
    dt_out : float
        Output spacing [s] (fixed mode: a multiple of ``step``).
    method : {"adaptive", "fixed"}
        Integration mode.
    step : float, optional
        Fixed mode: macro step ``H`` [s] (required); adaptive mode with controllers: unused.
    controllers : sequence
        Controller objects (``rate_hz``, ``reset()``, ``step(t, measurements)``, optional
        ``bind(system)``) or ``(function, rate_hz)`` pairs. Fixed mode: rates must be
        integer fractions of ``1 / step``.
    sensors : sequence of Sensor
        Measurements the controllers read (of the system's outputs).
    u0 : mapping, optional
        Initial held inputs (default: each input's default).
    t0 : float
        Start time [s].
    rk_method : str
        Adaptive: ``"DOP853"``, ``"RK45"``, ``"RK23"``, ``"LSODA"``, ``"Radau"``, ``"BDF"``.
    rtol, atol, max_step : float
        Adaptive tolerances and largest step [s].
    seed : int or None
        Sensor-noise seed.
    record_outputs : bool
        Evaluate and keep ``system.outputs`` at the output times.
    check_finite : bool
        Blow-up detection at every output sample.
    progress, should_stop : callable, optional
        ``progress(fraction, message)``; ``should_stop()`` ends the run early.
    on_checkpoint : callable, optional
        ``on_checkpoint(run_so_far)``, at most every ``checkpoint_every_s`` of wall time.
    checkpoint_every_s, poll_every_s : float
        Wall-time intervals [s].
    field_hint : str, optional
        What the user should change on a divergence (e.g. the scenario field of the step);
        appended to the :class:`SimulationDivergedError` message.
    on_block : callable, optional
        Streaming: ``on_block(start, t, x, inputs, outputs)`` receives the samples
        ``start, start + 1, ...`` (times ``(k,)``, states ``(k, nx)``, held inputs and
        outputs ``name -> (k, ...)``) in order, each sample once: every ``block_samples``
        samples, and the samples so far before every :class:`Run` is made (checkpoint,
        divergence, stop, end). The arrays are views of a buffer reused for the next
        block: copy what is kept. The loop then keeps no states: every :class:`Run` holds
        its last sample only (:attr:`Run.first_row`). Time spent in it is
        :attr:`Run.block_wall_s`, not loop time.
    block_samples : int
        Samples per block with ``on_block``.

    Returns
    -------
    Run

    Raises
    ------
    StepTooLargeError
        Fixed mode with ``step > system.max_stable_step()``.
    SimulationDivergedError
        The state became non-finite or failed ``system.check_state`` (``.partial`` holds the
        samples before).
    ValueError
        Bad times, rates or controller wiring.
    RuntimeError
        If a scipy solver fails.
    """
    if not (np.isfinite(t_end) and t_end > t0):
        raise ValueError(f"simulate: t_end = {t_end!r}; allowed: finite and > t0 = {t0!r} s")
    if not (np.isfinite(dt_out) and dt_out > 0):
        raise ValueError(f"simulate: dt_out = {dt_out!r}; allowed: > 0 s")
    if method not in ("adaptive", "fixed"):
        raise ValueError(f"simulate: method = {method!r}; allowed 'adaptive' or 'fixed'")
    x = np.array(x0, dtype=float)
    lay = getattr(system, "layout", None)
    if lay is not None and x.shape != (lay.size,):
        raise ValueError(f"simulate: x0 has shape {x.shape}; the system's state has "
                         f"({lay.size},)")
    prog = progress or (lambda f, m="": None)
    stop = should_stop or (lambda: False)
    ctl = _Controllers(system, controllers, sensors, u0, seed)
    if on_block is not None and not (isinstance(block_samples, int | np.integer)
                                     and block_samples >= 1):
        raise ValueError(f"simulate: block_samples = {block_samples!r}; allowed: an "
                         "integer >= 1")
    rec = _Recorder(system, record_outputs, check_finite, on_checkpoint, checkpoint_every_s,
                    stop, poll_every_s, field_hint, on_block, int(block_samples))
    counters = {"n_rhs": 0, "n_steps": 0, "n_events": 0}
    info: dict[str, Any] = {}

    prepare = getattr(system, "prepare", None)
    if prepare is not None:
        prepare(method)
    wall0, cpu0 = _time.perf_counter(), _time.process_time()

    def make_run(complete: bool) -> Run:
        xs, us, ys, first = rec.record()  # streaming: hands the last rows to on_block
        return Run(rec.times(), xs, us, ys,
                   ctl.finish_logs(), dict(ctl.sat_s), complete, counters["n_rhs"],
                   counters["n_steps"], counters["n_events"], dict(info), system,
                   _time.perf_counter() - wall0 - rec.cp_wall - rec.block_wall,
                   _time.process_time() - cpu0 - rec.cp_cpu - rec.block_cpu, rec.n_cp,
                   rec.cp_wall, first_row=first, block_wall_s=rec.block_wall)

    if method == "fixed":
        if step is None or not (np.isfinite(step) and step > 0):
            raise ValueError(f"simulate: method 'fixed' needs step > 0 s; got {step!r}")
        _fixed(system, x, t0, t_end, float(step), dt_out, ctl, rec, counters, info, prog,
               make_run)
    else:
        _adaptive(system, x, t0, t_end, dt_out, ctl, rec, counters, rk_method, rtol, atol,
                  max_step, prog, make_run)
    return make_run(not rec.stopped)


def _normaliser(system: Any) -> Callable[[Array], Array]:
    fn = getattr(system, "normalise", None)
    return fn if fn is not None else (lambda x: x)


def _fixed(system: Any, x: Array, t0: float, t_end: float, H: float, dt_out: float,
           ctl: _Controllers, rec: _Recorder, counters: dict, info: dict,
           prog: Callable, make_run: Callable) -> None:
    bound = float(system.max_stable_step())
    if H > bound * (1 + 1e-12):
        what = getattr(system, "stability_limit", lambda: "")()
        raise StepTooLargeError(H, bound, what)
    per_out = int(round(dt_out / H))
    if per_out < 1 or abs(per_out * H - dt_out) > 1e-9 * dt_out:
        raise ValueError(f"simulate: dt_out = {dt_out!r} s must be a multiple of the step "
                         f"{H!r} s")
    every = []
    for nm, r in zip(ctl.names, ctl.rates, strict=True):
        k = 1.0 / (r * H)
        if abs(k - round(k)) > 1e-9 * max(1.0, k) or round(k) < 1:
            raise ValueError(f"simulate: controller {nm!r} rate {r!r} Hz is not an integer "
                             f"fraction of 1/step = {1 / H:g} Hz")
        every.append(int(round(k)))
    n_steps = int(round((t_end - t0) / H))
    n_steps -= n_steps % per_out
    if n_steps < per_out:
        raise ValueError(f"simulate: t_end - t0 = {t_end - t0!r} s holds no output step of "
                         f"{dt_out!r} s")
    rec.reserve(n_steps // per_out + 1)
    ctl.reserve([n_steps // e + 1 for e in every])
    report = per_out * max(1, (n_steps // per_out) // 50)
    span = getattr(system, "advance_span", None)
    if span is not None:  # compiled stretches: up to ~1 s simulated per call
        cap = per_out * max(1, int(round(1.0 / (H * per_out))))
    else:
        span, cap = _one_step(system), 1
    _fixed_spans(system, span, cap, x, t0, t_end, H, per_out, every, n_steps, report, ctl,
                 rec, counters, info, prog, make_run)


def _one_step(system: Any) -> Callable[..., Array]:
    """The ``advance_span`` of a system without one: a single macro step per call.

    Through the system's ``advance``, or one classical RK4 step of its ``rhs``.
    """
    advance = getattr(system, "advance", None)
    rhs = system.rhs

    def span(t: float, x: Array, held: Mapping[str, Array], H: float, m: int,
             po: int) -> Array:
        if advance is not None:
            return advance(t, x, held, H)[None, :]
        k1 = rhs(t, x, held)
        k2 = rhs(t + 0.5 * H, x + 0.5 * H * k1, held)
        k3 = rhs(t + 0.5 * H, x + 0.5 * H * k2, held)
        k4 = rhs(t + H, x + H * k3, held)
        return (x + (H / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4))[None, :]

    return span


def _fixed_spans(system: Any, span: Callable[..., Array], cap: int, x: Array, t0: float,
                 t_end: float, H: float, per_out: int, every: list[int], n_steps: int,
                 report: int, ctl: _Controllers, rec: _Recorder, counters: dict,
                 info: dict, prog: Callable, make_run: Callable) -> None:
    """The fixed mode: stretches of at most ``cap`` macro steps per ``span`` call.

    A stretch ends at the next controller tick, the next progress report, the end, or
    after ``cap`` steps (so stop requests and checkpoints are polled often); with
    controllers or sensors also at the next output sample, else a stretch of whole output
    intervals returns its output samples itself.
    """
    norm = _normaliser(system)
    held = ctl.held
    has_sensors = bool(ctl.bank.sensors)
    quiet = not every and not has_sensors  # nothing happens between output samples
    k = 0
    while True:
        t = t0 + k * H
        due = [i for i, e in enumerate(every) if k % e == 0]
        is_out = k % per_out == 0
        if due or (has_sensors and is_out):
            if has_sensors:
                ctl.record(t, system.outputs(t, x, held))
            if due:
                ctl.tick(t, due)
        if is_out:
            rec.sample(t, x, held, ctl, make_run)
        if k == n_steps:
            break
        if k and k % report == 0:
            prog((t - t0) / (t_end - t0), f"t = {t:.1f} s")
        if rec.poll():
            return
        stops = [n_steps, (k // report + 1) * report, k + cap]
        stops += [(k // e + 1) * e for e in every]
        if not quiet:
            stops.append((k // per_out + 1) * per_out)
        m = min(stops) - k
        po = per_out if quiet and m % per_out == 0 else m
        X = span(t, x, held, H, m, po)
        got = getattr(system, "last_advance_info", None)
        if got:
            for key, v in got.items():
                info[key] = info.get(key, 0) + v
        counters["n_rhs"] += 4 * m
        counters["n_steps"] += m
        ctl.account(m * H)
        for i in range(X.shape[0] - 1):  # samples inside the stretch (quiet only)
            rec.sample(t + (i + 1) * po * H, norm(X[i]), held, ctl, make_run)
        x = norm(X[-1])
        k += m
        if rec.check_finite and k % per_out and not np.all(np.isfinite(x)):
            rec.sample(t0 + k * H, x, held, ctl, make_run)  # a blow-up between samples


def _adaptive(system: Any, x: Array, t0: float, t_end: float, dt_out: float,
              ctl: _Controllers, rec: _Recorder, counters: dict, rk_method: str,
              rtol: float, atol: float, max_step: float, prog: Callable,
              make_run: Callable) -> None:
    if rk_method not in _METHODS and rk_method != "RK4":
        raise ValueError(f"simulate: rk_method = {rk_method!r}; allowed {sorted(_METHODS)} "
                         "or 'RK4' (classical RK4 between events, steps <= max_step)")
    Solver = _METHODS.get(rk_method)
    held = ctl.held
    norm = _normaliser(system)
    events = list(getattr(system, "events", lambda: [])() or [])
    on_event = getattr(system, "on_event", None)

    def f(t: float, y: Array) -> Array:
        counters["n_rhs"] += 1
        return system.rhs(t, y, held)

    T, TICK, OUT = event_times(t0, t_end, ctl.rates, dt_out)
    rec.reserve(int(np.count_nonzero(OUT)))
    ctl.reserve([int(n) for n in np.count_nonzero(TICK, axis=0)])
    span = t_end - t0
    next_report = [t0 + span / 50]

    def report(t: float) -> None:
        if t >= next_report[0]:
            prog((t - t0) / span, f"t = {t:.1f} s")
            next_report[0] = t + span / 50

    has_sensors = bool(ctl.bank.sensors)
    if not ctl.ctrls:
        # one solver across the output times; restarts only at system events
        t_out = T[OUT]
        rec.sample(float(t_out[0]), x, held, ctl, make_run)
        k = 1
        t = float(t_out[0])
        while k < t_out.size:
            solver = Solver(f, t, x, float(t_out[-1]), rtol=rtol, atol=atol, max_step=max_step)
            g_old = [ev(t, x) for ev in events]
            hit = None
            while solver.status == "running":
                msg = solver.step()
                if solver.status == "failed":
                    raise RuntimeError(f"simulate: {rk_method} failed at t = {solver.t:.6g} s: "
                                       f"{msg}")
                counters["n_steps"] += 1
                t_old, t_new = solver.t_old, solver.t
                sol = None
                if events:
                    g_new = [ev(t_new, solver.y) for ev in events]
                    cands = []
                    for i, ev in enumerate(events):
                        d = getattr(ev, "direction", 0.0)
                        # as scipy's find_active_events
                        up = g_old[i] <= 0 <= g_new[i]
                        down = g_old[i] >= 0 >= g_new[i]
                        if (up and d > 0) or (down and d < 0) or ((up or down) and d == 0):
                            cands.append(i)
                    if cands:
                        sol = solver.dense_output()
                        roots = [brentq(lambda tt, i=i, s=sol: events[i](tt, s(tt)), t_old, t_new,
                                        xtol=4 * _EPS, rtol=4 * _EPS) for i in cands]
                        j = int(np.argmin(roots))
                        hit = (cands[j], roots[j])
                    g_old = g_new
                t_stop = t_new if hit is None else hit[1]
                # output samples in (t_old, t_stop]
                j0 = k
                while k < t_out.size and t_out[k] <= t_stop:
                    k += 1
                if k > j0:
                    if sol is None:
                        sol = solver.dense_output()
                    ys = sol(t_out[j0:k])  # one batched call, as solve_ivp's t_eval
                    for j, tk in enumerate(t_out[j0:k]):
                        rec.sample(float(tk), ys[:, j], held, ctl, make_run)
                report(t_stop)
                if hit is not None:
                    t = hit[1]
                    x = np.array(sol(t))
                    if on_event is not None:
                        x = on_event(t, x, hit[0])
                    counters["n_events"] += 1
                    break
                if rec.poll():
                    return
            else:
                break
            x = norm(x)
            if rec.poll():
                return
        return
    if Solver is None and not ctl.ctrls:
        raise ValueError("simulate: rk_method 'RK4' steps between controller events; use "
                         "method='fixed' without controllers")
    # controllers: restart at every event time, zero-order hold in between
    t_cur = float(T[0])
    h_last: float | None = None
    for e in range(T.size):
        te = float(T[e])
        if te > t_cur and Solver is None:
            # classical RK4 with the largest step <= max_step that divides the interval
            n = max(1, int(np.ceil((te - t_cur) / max_step - 1e-9)))
            h = (te - t_cur) / n
            tt = t_cur
            for _ in range(n):
                k1 = f(tt, x)
                k2 = f(tt + 0.5 * h, x + 0.5 * h * k1)
                k3 = f(tt + 0.5 * h, x + 0.5 * h * k2)
                k4 = f(tt + h, x + h * k3)
                x = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
                tt += h
            counters["n_steps"] += n
            x = norm(x)
            ctl.account(te - t_cur)
            t_cur = te
        elif te > t_cur:
            first = None if h_last is None else min(h_last, te - t_cur)
            solver = Solver(f, t_cur, x, te, rtol=rtol, atol=atol, max_step=max_step,
                            first_step=first)
            ts_ = [t_cur]
            while solver.status == "running":
                msg = solver.step()
                counters["n_steps"] += 1
                if solver.status == "failed":
                    raise RuntimeError(f"simulate: {rk_method} failed between t = {t_cur:.6g} "
                                       f"and {te:.6g} s: {msg}")
                ts_.append(solver.t)
            x = solver.y.copy()
            if len(ts_) >= 2:
                h_last = float(ts_[-1] - ts_[-2])
            x = norm(x)
            ctl.account(te - t_cur)
            t_cur = te
        due = np.flatnonzero(TICK[e])
        if due.size or (has_sensors and OUT[e]):
            if has_sensors:
                ctl.record(te, system.outputs(te, x, held))
            if due.size:
                ctl.tick(te, due)
        if OUT[e]:
            rec.sample(te, x, held, ctl, make_run)
        report(te)
        if rec.poll():
            return
