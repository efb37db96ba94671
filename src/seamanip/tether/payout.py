"""Payout and haul-in: the tether coupled to its winch (paper 000, blocks T and TW).

Cable leaves and enters the span **at the drum**: the model uses ``payout="winch"``
(:class:`~seamanip.tether.lumped_mass.TetherModel`), all segments have the rest length
``l_ref`` except the winch-end one, ``l_0 = L - (N - 1) l_ref``, which takes the whole
``dL/dt``. The drum feels ``F_1`` = the force of the cable on the winch-end node (the
first segment's tension plus its half segment's weight and drag, paper 000's tension at the
inboard end). The work ``F_1 dL`` it receives then equals what the cable gives up: the
elastic release of the first segment plus the potential energy of the new material, which
the lumped model places half at node 1 (exact to O(strain); the tests close the energy
balance to 0.13-0.14 %). Scaling all rest lengths instead (MoorDyn's way) makes the cable
release ``mean(T) dL`` while the drum receives ``F_1 dL``, a mismatch of the order of the
cable's own weight times the payout.

For long payouts the winch-end segment is split or merged (OrcaFlex does the same):

* **split** when ``l_0 > 1.6 l_ref``: a node is inserted on segment 0 so that the new
  winch-end segment has ``l_0 - l_ref`` and the next one ``l_ref``. It is placed on the
  chord at the rest-length fraction (both pieces keep the strain, so the **elastic
  tension is continuous**); its transverse velocity is interpolated and its axial
  velocity chosen so that both pieces keep the old strain rate (so the **damping force is
  continuous** too, although the payout rate now acts on the shorter piece);
* **merge** when ``l_0 < 0.4 l_ref``: node 1 is removed and its two segments joined with
  the sum of their rest lengths (the free length is kept exactly; the tension changes by
  ``EA * (kink deficit) / l``, measured in the tests, small because the cable leaves a
  drum under tension nearly straight).

The hysteresis (1.6 / 0.4) prevents splitting and merging back and forth.

:func:`simulate_payout` integrates cable and winch (and a body carrying the running end)
and remeshes between steps, in one of two ways:

* **single rate** (``coupling_dt=None``): one RK4 for tether, winch and body at the
  tether's stable step (:func:`payout_dt`, the shortest winch-end segment); every stage
  sees the others' current state. The reference.
* **multirate** (``coupling_dt=H``): body and winch drum take RK4 steps of ``H`` (e.g.
  10 ms, set by *their* dynamics: paper 000's vehicle has a thruster-motor mode at
  -154 1/s, RK4 needs ``H`` < 18 ms), the tether is sub-stepped inside each by the compiled
  loop (:func:`seamanip.tether.kernels.integrate_rk4_fixed`) at its stable step. Scheme
  (explicit, sequential "body first" co-simulation):

  1. the body and the drum advance over ``[t, t + H]`` with the tether's end force and
     drum tension taken as the linear extrapolation of the tether's **average** forces over
     the two previous coupling steps (``F(t') = F_{n-1} + (F_{n-1} - F_{n-2})
     (t' - t_{n-1/2}) / H``); at the start both are the instantaneous forces;
  2. the attachment point's position and velocity, and the free length and its rate, at
     ``t`` and ``t + H`` define cubic Hermite paths (O(H^4) position error, continuous
     position and velocity from one coupling step to the next, so the stiff end segment is
     not rung by velocity jumps); the top end follows ``ends_fn`` the same way;
  3. the tether runs its sub-steps along these paths and returns the RK4-quadrature
     average of its end forces over the step (the impulse it gave the body and the drum,
     consistent with its own momentum update); that average is ``F_n``.

  The impulse the body receives in step ``n`` is ``H (1.5 F_{n-1} - 0.5 F_{n-2})`` against
  the tether's ``H F_n``: the difference telescopes over the run (no drift of the
  exchanged momentum). Order: the extrapolated force is second order in ``H``, body and
  tether RK4 are fourth order in their own steps, so the coupling is **second order in
  H** (tests, paper 000's vehicle on 10 segments, length held: RMS difference of the
  vehicle-end tension to the single-rate run 1.4e-4 at 10 ms, 8e-6 at 5 ms). Remeshing
  happens between coupling steps (with payout the runs then differ by ~1 % RMS in
  tension, the snapping slack near a spinning-up drum amplifying the different event
  instants); the tether step allows for the winch-end segment shrinking by one coupling
  step's payout below ``0.4 l_ref``. Energy bookkeeping: the drum's terms by the RK4
  quadrature of its stages, the tether's by the compiled loop's (tests: closes as the
  single-rate one).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seamanip.actuators.winch import Winch, WinchCommand, winch_limits, winch_power, winch_rhs
from seamanip.tether import kernels as kn
from seamanip.tether.integrate import _f
from seamanip.tether.lumped_mass import (
    TetherInputs,
    TetherModel,
    dissipation_rates,
    energy,
    node_forces,
    node_state,
)

Array = NDArray[np.float64]

__all__ = ["SPLIT_AT", "MERGE_AT", "winch_model", "remesh_winch_end", "payout_dt",
           "AttachedBody", "LIMIT_NAMES", "PayoutDivergedError", "PayoutRun", "simulate_payout"]
_BACKENDS = ("numba", "numpy")

SPLIT_AT = 1.6
MERGE_AT = 0.4
_ACC_KEYS = ("drive", "friction", "load", "drag", "damping", "material", "remesh")


def winch_model(model: TetherModel) -> TetherModel:
    """The same tether with ``payout="winch"`` and ``l_ref`` fixed to its current value.

    Parameters
    ----------
    model : TetherModel
        A tether model.

    Returns
    -------
    TetherModel
        Copy in winch payout mode with ``segment_length = model.l_ref``.
    """
    return replace(model, payout="winch", segment_length=model.l_ref)


def remesh_winch_end(model: TetherModel, y: Array, inputs: TetherInputs
                     ) -> tuple[TetherModel, Array, int]:
    """Split or merge the winch-end segment if its rest length left [0.4, 1.6] l_ref.

    Parameters
    ----------
    model : TetherModel
        With ``payout="winch"``.
    y : ndarray
        Tether state.
    inputs : TetherInputs
        Current ends, free length ``L`` and rate.

    Returns
    -------
    model, y : the (possibly) new model (``n_segments`` changed) and state
    event : int
        +1 split, -1 merge, 0 nothing.
    """
    if model.payout != "winch":
        raise ValueError(f"remesh_winch_end: model.payout = {model.payout!r}; allowed 'winch'.")
    lr = model.l_ref
    L = float(inputs.length)
    Ld = float(inputs.length_rate)
    l, _ = model.rest_lengths(L, Ld)
    l0 = l[0]
    N, m = model.n_segments, model.n_free
    r, v = node_state(model, y, inputs)
    if l0 > SPLIT_AT * lr:
        la = l0 - lr
        frac = la / l0
        d = r[1] - r[0]
        lstr = float(np.linalg.norm(d))
        e = d / lstr
        eps = lstr / l0 - 1.0
        eps_dot = float(e @ (v[1] - v[0])) / l0 - lstr * Ld / l0**2
        # piece tensions follow the along-cable weight gradient about the old mid value:
        # T_a = T_0 + w_e l_ref / 2 at the new winch-end piece's middle (their stretched
        # lengths still add up to the old one), so the drum force stays continuous
        w_e = model.wet_weight_per_length * float(e[2])
        if eps > 0:
            fa = la * (1.0 + eps + 0.5 * w_e * lr / model.line.EA) / lstr
            frac = float(np.clip(fa, 0.05, 0.95))
        r_new = r[0] + frac * d
        v_int = v[0] + frac * (v[1] - v[0])
        ax = float(e @ v[0]) + eps_dot * la + (1.0 + eps) * Ld
        v_new = v_int + (ax - float(e @ v_int)) * e
        X = y[:3 * m].reshape(m, 3)
        V = y[3 * m:].reshape(m, 3)
        X2 = np.vstack([r_new, X])
        V2 = np.vstack([v_new, V])
        new = replace(model, n_segments=N + 1, segment_length=lr)
        return new, np.concatenate([X2.ravel(), V2.ravel()]), 1
    if l0 < MERGE_AT * lr and N > 2:
        X = y[:3 * m].reshape(m, 3)[1:]
        V = y[3 * m:].reshape(m, 3)[1:]
        new = replace(model, n_segments=N - 1, segment_length=lr)
        return new, np.concatenate([X.ravel(), V.ravel()]), -1
    return model, y, 0


def payout_dt(model: TetherModel, shortest: float | None = None) -> float:
    """RK4 step for a winch-end tether: Gershgorin bound with the shortest ``l_0``.

    ``omega_max^2 <= max_i 2 (k_{i-1} + k_i) / m_i`` with ``k = EA/l`` and node mass
    ``m_i = w (l_{i-1} + l_i)/2``; the worst node is next to a winch-end segment of
    ``0.4 l_ref``: ``omega_max^2 = 10 EA / (w l_ref^2)``. ``dt = 0.9 * 2.6 / omega_max``.

    Parameters
    ----------
    model : TetherModel
    shortest : float, optional
        Shortest winch-end rest length [m] (default ``0.4 l_ref``, the merge threshold).

    Returns
    -------
    float
    """
    ln = model.line
    w = ln.mass_per_length + model.rho_water * ln.Ca_t * ln.area
    lr = model.l_ref
    la = MERGE_AT * lr if shortest is None else float(shortest)
    if not la > 0:
        raise ValueError(f"payout_dt: shortest = {shortest!r} m; allowed > 0.")
    om2 = 2.0 * (ln.EA / la + ln.EA / lr) / (w * 0.5 * (la + lr))
    return float(0.9 * 2.6 / np.sqrt(om2))


@dataclass(frozen=True)
class AttachedBody:
    """A body carrying the running end (e.g. the ROV), integrated with the tether.

    The coupling is the paper's: the body's attachment-point motion is the tether's
    boundary condition, and the tether's end force ``F_T = -F_n`` (NED, at that point)
    enters the body's equations.

    Attributes
    ----------
    x0 : ndarray
        Initial body state.
    rhs : callable
        ``rhs(t, x, force_ned) -> dx/dt`` with the tether force at the attachment point.
    attach : callable
        ``attach(x) -> (position_ned (3,), velocity_ned (3,))`` of the attachment point.

    Notes
    -----
    The end node's own mass (half a segment with its added mass, ``EndLoads.bottom_mass``)
    is not added to the body here: it is below 1 % of an ROV's mass for the tethers
    considered; a coupled system that needs it adds it to the body's mass matrix.
    """

    x0: Array
    rhs: Callable[[float, Array, Array], Array]
    attach: Callable[[Array], tuple[Array, Array]]


class PayoutDivergedError(RuntimeError):
    """The tether (or winch, or body) state became non-finite during :func:`simulate_payout`.

    Parameters
    ----------
    message : str
        What happened.
    t : float
        End of the output interval in which the state became non-finite [s].
    partial : callable
        Zero-argument callable returning the :class:`PayoutRun` of the samples before.
    """

    def __init__(self, message: str, t: float, partial: Callable[[], PayoutRun]) -> None:
        super().__init__(message)
        self.t = float(t)
        self.partial = partial


@dataclass
class PayoutRun:
    """Output of :func:`simulate_payout` (sampled at ``t``).

    Attributes
    ----------
    t : ndarray (K,)
    nodes : ndarray (K, N_max + 1, 3)
        Node positions, NaN-padded past the current node count (node 0 at the winch).
    n_segments : ndarray (K,)
    length : ndarray (K,)
        Free length L [m].
    omega : ndarray (K,)
        Drum speed [rad/s].
    top_tension : ndarray (K,)
        Tension at the drum ``F_1`` (force of the cable on the winch-end node) [N].
    bottom_tension : ndarray (K,)
        Axial force in the last segment [N].
    bottom_force : ndarray (K, 3)
        Force of the tether on the running-end attachment (NED) [N].
    payout_integral : ndarray (K,)
        ``int R omega dt`` by the trapezoidal rule over every step [m].
    energy : dict of ndarray (K,)
        Energy terms accumulated up to each output time [J] (see :func:`simulate_payout`).
    events : list of (float, int, float, float)
        ``(t, +1 split / -1 merge, top tension before, after)``.
    model : TetherModel
        The final model.
    y, xw : ndarray
        Final tether and winch states.
    dt : float
    body : ndarray (K, n_body), optional
        States of the attached body.
    limits : dict of ndarray (K,) bool
        The winch drive's limits acting at each sample (``voltage_saturated``,
        ``current_limited``, ``bridge_saturated``, ``speed_limited``:
        :func:`~seamanip.actuators.winch.winch_limits`).
    """

    t: Array
    nodes: Array
    n_segments: Array
    length: Array
    omega: Array
    top_tension: Array
    bottom_tension: Array
    bottom_force: Array
    payout_integral: Array
    energy: dict
    events: list
    model: TetherModel
    y: Array
    xw: Array
    dt: float
    body: Array | None = None
    limits: dict = field(default_factory=dict)


#: The winch drive's limits recorded per sample in :attr:`PayoutRun.limits`.
LIMIT_NAMES = ("voltage_saturated", "current_limited", "bridge_saturated", "speed_limited")


def _tension0(nf: object) -> float:
    """Tension at the drum: magnitude of the cable's force on the winch-end node.

    This support reaction (first-segment tension plus the half segment's weight and drag)
    is the force the drum feels; unlike the first segment's own (mid-segment) tension it
    does not move when the winch-end segment is split or merged.
    """
    f0 = nf.force[0]  # type: ignore[attr-defined]
    return float(np.sqrt(f0 @ f0))


def simulate_payout(model: TetherModel, winch: Winch, y0: ArrayLike, xw0: ArrayLike,
                    t_out: ArrayLike, ends_fn: Callable[[float], TetherInputs],
                    command_fn: Callable[[float], WinchCommand], dt: float | None = None,
                    n_max: int | None = None, bookkeeping: bool = False,
                    should_stop: Callable[[], bool] | None = None,
                    body: AttachedBody | None = None, coupling_dt: float | None = None,
                    backend: str = "numba",
                    on_sample: Callable[[Callable[[], PayoutRun]], None] | None = None
                    ) -> PayoutRun:
    """Integrate a tether paid out by a winch.

    Parameters
    ----------
    model : TetherModel
        Normally ``payout="winch"`` (see :func:`winch_model`); with ``"uniform"`` the rest
        lengths are scaled and no remeshing happens (then pass ``dt`` for the shortest
        length).
    winch : Winch
    y0 : array_like
        Tether state at ``t_out[0]``.
    xw0 : array_like (3,)
        Winch state ``[omega, L, z]``; ``L`` must match the tether's free length.
    t_out : array_like
        Output times [s].
    ends_fn : callable
        ``ends_fn(t) -> TetherInputs`` with the end kinematics and current (its
        ``length``/``length_rate`` are replaced by the winch's).
    command_fn : callable
        ``command_fn(t) -> WinchCommand``.
    dt : float, optional
        Step (default :func:`payout_dt`).
    n_max : int, optional
        Node-array padding (default: enough for the run at the winch's top speed).
    bookkeeping : bool
        Accumulate energy terms (costs extra evaluations per step).
    should_stop : callable, optional
        Checked once per output interval; True ends the run early (outputs truncated).
    body : AttachedBody, optional
        A body carrying the running end (its kinematics replace ``ends_fn``'s
        ``bottom_pos/bottom_vel``); integrated with the same RK4 steps, or at
        ``coupling_dt``.
    coupling_dt : float, optional
        Multirate coupling step ``H`` [s] for the body and the winch drum (module
        docstring); the tether is sub-stepped inside it at ``dt``. None: single rate.
        Each output interval is split into equal coupling steps no longer than this.
    backend : {"numba", "numpy"}
        Tether right-hand side: compiled kernels (default) or the numpy reference
        (single rate only; the multirate path always uses the compiled loop).
    on_sample : callable, optional
        Called after every output sample with a zero-argument callable that builds the
        :class:`PayoutRun` of the samples so far (the returned run's first samples, value
        for value): a caller's checkpoint.

    Returns
    -------
    PayoutRun

    Raises
    ------
    PayoutDivergedError
        A non-finite state; its ``partial`` builds the run of the samples before.
        ``energy`` holds (if ``bookkeeping``) at each output time the integrals since the
        start of ``drive``, ``friction``, ``load`` (winch), ``drag``, ``damping`` (tether
        dissipation), ``material`` (potential energy of the cable entering the span at the
        drum, ``int -w_wet z_0 dL``), ``remesh`` (energy change at split/merge events),
        and the stored energies ``E_drum`` (``J omega^2 / 2``) and ``E_tether``.
    """
    if backend not in _BACKENDS:
        raise ValueError(f"simulate_payout: backend = {backend!r}; allowed: {_BACKENDS}.")
    if coupling_dt is not None:
        if not (np.isfinite(coupling_dt) and coupling_dt > 0):
            raise ValueError(f"simulate_payout: coupling_dt = {coupling_dt!r}; allowed "
                             "finite and > 0 (or None: single rate).")
        if backend != "numba":
            raise ValueError("simulate_payout: the multirate path (coupling_dt) runs the "
                             f"compiled tether loop; backend = {backend!r} not allowed.")
    t_out = np.asarray(t_out, dtype=float)
    y = np.asarray(y0, dtype=float).copy()
    xw = np.asarray(xw0, dtype=float).copy()
    R = winch.drum_radius
    if dt is not None:
        h_max = float(dt)
    elif coupling_dt is not None and model.payout == "winch":
        # remeshing only between coupling steps: l_0 may undershoot 0.4 l_ref by one step
        short = MERGE_AT * model.l_ref - coupling_dt * winch.drum_radius * max(
            winch.omega_max, winch.max_line_speed / winch.drum_radius)
        h_max = payout_dt(model, max(short, 0.2 * model.l_ref))
    else:
        h_max = payout_dt(model)
    if n_max is None:
        extra = winch.max_line_speed * (t_out[-1] - t_out[0]) / model.l_ref
        n_max = model.n_segments + int(np.ceil(extra)) + 2

    xb = None if body is None else np.asarray(body.x0, dtype=float).copy()

    def full_inputs(t: float, x: Array, b: Array | None = None) -> TetherInputs:
        e = ends_fn(t)
        bp, bv = e.bottom_pos, e.bottom_vel
        if body is not None:
            bp, bv = body.attach(xb if b is None else b)
        return TetherInputs(top_pos=e.top_pos, top_vel=e.top_vel, bottom_pos=bp,
                            bottom_vel=bv, current=e.current, length=float(x[1]),
                            length_rate=R * float(x[0]))

    def f(mdl: TetherModel, t: float, yy: Array, x: Array, b: Array | None
          ) -> tuple[Array, Array, Array | None]:
        inp = full_inputs(t, x, b)
        if backend == "numba":
            dy, ends = kn._eval(mdl, yy, inp)
            f_end, f0 = ends[3:6], ends[0:3]
        else:
            dy, nf = _f(mdl, yy, inp)
            f_end, f0 = nf.force[-1], nf.force[0]
        db = None if body is None else body.rhs(t, b, f_end)
        return dy, winch_rhs(winch, x, command_fn(t), float(np.sqrt(f0 @ f0))), db

    K = len(t_out)
    out_nodes = np.full((K, n_max + 1, 3), np.nan)
    out_nseg = np.zeros(K, dtype=int)
    out_L, out_w = np.zeros(K), np.zeros(K)
    out_Tt, out_Tb = np.zeros(K), np.zeros(K)
    out_Fb = np.zeros((K, 3))
    out_int = np.zeros(K)
    out_b = None if body is None else np.zeros((K, np.size(body.x0)))
    out_lim = {k: np.zeros(K, dtype=bool) for k in LIMIT_NAMES}
    acc = {k: 0.0 for k in _ACC_KEYS}
    out_E = {k: np.zeros(K) for k in (*_ACC_KEYS, "E_drum", "E_tether")}
    events: list = []
    w_wet = model.wet_weight_per_length

    def record(k: int, t: float) -> None:
        inp = full_inputs(t, xw)
        nf = node_forces(model, y, inp)
        n = model.n_segments + 1
        if n > n_max + 1:
            raise RuntimeError(f"simulate_payout: n_max = {n_max} too small for {n} nodes.")
        out_nodes[k, :n] = nf.r
        out_nseg[k] = model.n_segments
        out_L[k], out_w[k] = xw[1], xw[0]
        out_Tt[k], out_Tb[k] = _tension0(nf), nf.tension[-1]
        lim = winch_limits(winch, xw, command_fn(t), out_Tt[k])
        for key in LIMIT_NAMES:
            out_lim[key][k] = lim[key]
        if bookkeeping:
            for key in _ACC_KEYS:
                out_E[key][k] = acc[key]
            out_E["E_drum"][k] = 0.5 * winch.inertia * xw[0] ** 2
            out_E["E_tether"][k] = e_tether(t)
        out_Fb[k] = nf.force[-1] if model.end_body is None else 0.0
        out_int[k] = integral
        if out_b is not None:
            out_b[k] = xb

    def powers(t: float) -> dict:
        inp = full_inputs(t, xw)
        nf = node_forces(model, y, inp)
        T0 = _tension0(nf)
        p = winch_power(winch, xw, command_fn(t), T0)
        d = dissipation_rates(model, y, inp)
        p.update(drag=d["drag"], damping=d["damping"],
                 material=-w_wet * float(nf.r[0, 2]) * R * float(xw[0]))
        return p

    def e_tether(t: float) -> float:
        return energy(model, y, full_inputs(t, xw)).total

    def prefix(n: int) -> PayoutRun:
        s = slice(0, n)
        energy_t = {k: v[s].copy() for k, v in out_E.items()} if bookkeeping else {}
        return PayoutRun(t_out[s].copy(), out_nodes[s].copy(), out_nseg[s].copy(),
                         out_L[s].copy(), out_w[s].copy(), out_Tt[s].copy(), out_Tb[s].copy(),
                         out_Fb[s].copy(), out_int[s].copy(), energy_t, list(events), model,
                         y, xw, h_max, None if out_b is None else out_b[s].copy(),
                         {k: v[s].copy() for k, v in out_lim.items()})

    def sampled(k: int) -> None:  # sample k recorded
        if on_sample is not None:
            on_sample(lambda n=k + 1: prefix(n))

    def diverged(n: int, t1: float, where: str) -> PayoutDivergedError:  # n samples before
        return PayoutDivergedError(f"simulate_payout: non-finite state by t = {t1:.6g} s"
                                   f"{where}", t1, lambda: prefix(n))

    integral = 0.0
    record(0, t_out[0])
    sampled(0)
    if bookkeeping:
        p_prev = powers(t_out[0])
    n_done = K
    if coupling_dt is not None:
        nf0 = node_forces(model, y, full_inputs(t_out[0], xw))
        f_hist = [np.concatenate([nf0.force[-1] if model.end_body is None else np.zeros(3),
                                  [_tension0(nf0)]])] * 2
    for k in range(K - 1):
        if should_stop is not None and should_stop():
            n_done = k + 1
            break
        t0, t1 = t_out[k], t_out[k + 1]
        if coupling_dt is not None:
            nc = max(1, int(np.ceil((t1 - t0) / coupling_dt - 1e-9)))
            Hc = (t1 - t0) / nc
            for i in range(nc):
                tc = t0 + i * Hc
                model, y, xw, xb, f_hist, dI, ev = _multirate_step(
                    model, winch, y, xw, xb, tc, Hc, h_max, f_hist, ends_fn, command_fn,
                    body, full_inputs, acc if bookkeeping else None)
                integral += dI
                if ev is not None:
                    events.append(ev)
            if not (np.all(np.isfinite(y)) and np.all(np.isfinite(xw))
                    and (xb is None or np.all(np.isfinite(xb)))):
                raise diverged(k + 1, t1, ".")
            record(k + 1, t1)
            sampled(k + 1)
            continue
        nsub = max(1, int(np.ceil((t1 - t0) / h_max - 1e-9)))
        h = (t1 - t0) / nsub
        for i in range(nsub):
            t = t0 + i * h
            w_before = float(xw[0])
            if body is None:
                dy1, dx1, _ = f(model, t, y, xw, None)
                dy2, dx2, _ = f(model, t + h / 2, y + h / 2 * dy1, xw + h / 2 * dx1, None)
                dy3, dx3, _ = f(model, t + h / 2, y + h / 2 * dy2, xw + h / 2 * dx2, None)
                dy4, dx4, _ = f(model, t + h, y + h * dy3, xw + h * dx3, None)
            else:
                dy1, dx1, db1 = f(model, t, y, xw, xb)
                dy2, dx2, db2 = f(model, t + h / 2, y + h / 2 * dy1, xw + h / 2 * dx1,
                                  xb + h / 2 * db1)
                dy3, dx3, db3 = f(model, t + h / 2, y + h / 2 * dy2, xw + h / 2 * dx2,
                                  xb + h / 2 * db2)
                dy4, dx4, db4 = f(model, t + h, y + h * dy3, xw + h * dx3, xb + h * db3)
                xb = xb + h / 6 * (db1 + 2 * db2 + 2 * db3 + db4)
            y = y + h / 6 * (dy1 + 2 * dy2 + 2 * dy3 + dy4)
            xw = xw + h / 6 * (dx1 + 2 * dx2 + 2 * dx3 + dx4)
            integral += 0.5 * h * R * (w_before + float(xw[0]))
            if bookkeeping:
                p_now = powers(t + h)
                for key in ("drive", "friction", "load", "drag", "damping", "material"):
                    acc[key] += 0.5 * h * (p_prev[key] + p_now[key])
            inp = full_inputs(t + h, xw)
            new_model, y_new, ev = (remesh_winch_end(model, y, inp)
                                    if model.payout == "winch" else (model, y, 0))
            if ev:
                T_before = _tension0(node_forces(model, y, inp))
                E_before = e_tether(t + h) if bookkeeping else 0.0
                model, y = new_model, y_new
                T_after = _tension0(node_forces(model, y, inp))
                events.append((t + h, ev, T_before, T_after))
                if bookkeeping:
                    acc["remesh"] += e_tether(t + h) - E_before
                    p_now = powers(t + h)
            if bookkeeping:
                p_prev = p_now
        if not (np.all(np.isfinite(y)) and np.all(np.isfinite(xw))
                and (xb is None or np.all(np.isfinite(xb)))):
            raise diverged(k + 1, t1, f" (dt = {h:.4g} s).")
        record(k + 1, t1)
        sampled(k + 1)
    return prefix(n_done)


def _extrapolated(f_hist: list, tc: float, Hc: float) -> Callable[[float], Array]:
    """Linear extrapolation of the last two coupling-step averages (at their midpoints)."""
    f1, f2 = f_hist[-1], f_hist[-2]
    t_mid = tc - 0.5 * Hc

    def F(t: float) -> Array:
        return f1 + (f1 - f2) * ((t - t_mid) / Hc)
    return F


def _multirate_step(model: TetherModel, winch: Winch, y: Array, xw: Array,
                    xb: Array | None, tc: float, Hc: float, h_max: float, f_hist: list,
                    ends_fn: Callable, command_fn: Callable, body: AttachedBody | None,
                    full_inputs: Callable, acc: dict | None = None) -> tuple:
    """One coupling step of :func:`simulate_payout`'s multirate path (module docstring).

    With ``acc`` the energy terms are accumulated: the drum's ``drive``, ``friction`` and
    ``load`` by the RK4 quadrature of its own stages (with the tension it was given), the
    tether's ``drag``, ``damping`` and ``material`` by the compiled loop's quadrature.
    """
    F = _extrapolated(f_hist, tc, Hc)
    R = winch.drum_radius
    i0 = full_inputs(tc, xw, xb)
    h2 = 0.5 * Hc

    def g(t: float, x: Array, b: Array | None, wq: float) -> tuple[Array, Array | None]:
        Ft = F(t)
        cmd = command_fn(t)
        T1 = max(float(Ft[3]), 0.0)
        dx = winch_rhs(winch, x, cmd, T1)
        if acc is not None:
            pw = winch_power(winch, x, cmd, T1)
            for key in ("drive", "friction", "load"):
                acc[key] += wq * pw[key]
        return dx, (None if body is None else body.rhs(t, b, Ft[:3]))

    # 1. body and drum over [tc, tc + Hc] with the extrapolated tether forces (RK4)
    w_before = float(xw[0])
    dx1, db1 = g(tc, xw, xb, Hc / 6)
    dx2, db2 = g(tc + h2, xw + h2 * dx1, None if xb is None else xb + h2 * db1, Hc / 3)
    dx3, db3 = g(tc + h2, xw + h2 * dx2, None if xb is None else xb + h2 * db2, Hc / 3)
    dx4, db4 = g(tc + Hc, xw + Hc * dx3, None if xb is None else xb + Hc * db3, Hc / 6)
    xw_new = xw + Hc / 6 * (dx1 + 2 * dx2 + 2 * dx3 + dx4)
    xb_new = None if xb is None else xb + Hc / 6 * (db1 + 2 * db2 + 2 * db3 + db4)
    # 2. cubic Hermite paths of the ends and the free length over the step
    i1 = full_inputs(tc + Hc, xw_new, xb_new)
    her = kn.hermite_coefficients
    top = her(i0.top_pos, i0.top_vel, i1.top_pos, i1.top_vel, Hc)
    bot = her(i0.bottom_pos, i0.bottom_vel, i1.bottom_pos, i1.bottom_vel, Hc)
    length = her(xw[1], R * xw[0], xw_new[1], R * xw_new[0], Hc)
    # 3. tether sub-steps; averages of its end forces over the step
    nsub = max(1, int(np.ceil(Hc / h_max - 1e-9)))
    run = kn.integrate_rk4_fixed(model, y, nsub, Hc / nsub, top=top, bottom=bot,
                                 length=length, current=i0.current)
    f_new = np.concatenate([run.mean_bottom_force, [run.mean_top_tension]])
    y = run.y
    if acc is not None:
        for key in ("drag", "damping", "material"):
            acc[key] += run.work[key]
    dI = 0.5 * Hc * R * (w_before + float(xw_new[0]))
    ev = None
    if model.payout == "winch":
        new_model, y_new, e = remesh_winch_end(model, y, i1)
        if e:
            T_before = _tension0(node_forces(model, y, i1))
            E_before = energy(model, y, i1).total
            model, y = new_model, y_new
            ev = (tc + Hc, e, T_before, _tension0(node_forces(model, y, i1)))
            if acc is not None:
                acc["remesh"] += energy(model, y, i1).total - E_before
    return model, y, xw_new, xb_new, [f_hist[-1], f_new], dI, ev
