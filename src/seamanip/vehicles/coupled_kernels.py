"""Compiled right-hand side and multirate loop of an ROV hull carrying a serial chain.

Paper 000's Fig. 2 (PMP hull + RMP platform with its joint drives + PSU thrusters + TW
winch + T tether) as the coupled equations of :mod:`seamanip.systems.rov_system` (its
module docstring states them: one solve of ``M_fb [nu_dot; qdd] = [f_hull - h_B; T_J -
h_q]`` with the stick-slip joints and locked hull DOFs as constraints, the tether's end
node added to the hull inertia at the attachment point). This module owns **no physics
of its own**: it only composes the block kernels

* :func:`seamanip.vehicles.kernels.hull_terms` (hull, current, thrusters),
* :func:`seamanip.dynamics.kernels.floating_terms` and
  :func:`~seamanip.dynamics.kernels.stick_slip_solve` (CRBA + RNEA bias on the ``6 + n``
  system, the constrained solve),
* :mod:`seamanip.actuators.kernels` (joint-drive motors, winch drum),
* the tether's compiled RK4 sub-cycle (:mod:`seamanip.tether.kernels`),

plus the joint controller of ``rov_system.JointController`` (model feed-forward + PID in
volts with conditional integration), which is a control law, not plant physics.

Calling convention
------------------
``pk = pack_rov_system(system)`` once (a :class:`CoupledPack` of plain arrays, cached on the
system; ``system`` is an ``rov_system.ROVSystem`` or anything with its attributes
``hull, rmp, controller, locked_dofs, gravity, electrical, friction, winch,
winch_command, tether, tether_top, tether_length``). Then:

* :func:`coupled_rhs` ``(*pk.rhs_args, x, u, qref, V, compute_V, F_world, M_end,
  top_tension, tether_on, dx, aux) -> status`` (its temporaries are views of the pack's
  work vector ``pk.work``: no allocation per call; one call at a time per pack) is
  ``rov_system.evaluate(system, t, x, commands, voltage=V, tether_force=(F_world, M_end,
  top_tension))`` on the non-tether
  ("mech") part of the state: ``x`` the mech state (``rov_system``'s layout, tether part
  absent or ignored), ``u`` the thruster commands at ``t``, ``qref`` (3, n) the joint
  reference ``q_d, qd_d, qdd_d`` at ``t``; with ``compute_V`` the controller runs and
  writes the voltage into ``V`` and the PID rate into ``aux``. ``aux`` (``4 n + 18``):
  PID-integrator rate, ``T_J``, ``T_F``, stuck flags (0/1), lock wrench (6), the hull's
  ``f`` (6), the tether wrench on the hull ``T_T`` (6), at offsets ``aux_offsets(n)``.
* :func:`run_multirate` ``(*pk.loop_args, x0, n_steps, H, per_out, courant,
  winch_subcycle, U, QR, X_out, V_in, hold_V) -> (status, steps_done, n_rhs, n_tether)`` is
  ``rov_system``'s multirate scheme for whole stretches of macro steps in one compiled
  call: RK4 at the macro step ``H`` for the mech state with the controller sampled at
  each step start (zero-order hold, discrete PID integrator), the tether sub-cycled at
  its stable step (re-evaluated for the current free length) with its end following the
  attachment point extrapolated to second order and the end loads at ``H/2`` and ``H``
  feeding RK4 stages 2-3 and 4 (or, with ``winch_subcycle``, the winch integrated with
  the tether in its sub-cycle, which lifts the drum mode's ~12 ms bound on ``H``). The
  open-loop commands are sampled by the caller at the half-steps: ``U`` (2 n_steps + 1,
  k) thruster commands and ``QR`` (2 n_steps + 1, 3, n) joint references at ``t_j = j H
  / 2``; ``X_out`` receives the state every ``per_out`` steps.

``status``: 0 ok; ``1 + i`` thruster command ``i`` out of [-1, 1] or not finite; 100 + k
a singular solve; 200 the tether state became non-finite (step above its stability
limit). The kernels do not raise: the caller turns the status into its one-line error.
Numba's cache is keyed per source file: after editing a block kernel, clear this
module's ``__pycache__/*.nb*`` files too.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numba as nb
import numpy as np
from numpy.typing import NDArray

from seamanip.actuators.kernels import (
    M_K,
    M_R,
    M_VS,
    current_derivative,
    pack_motor,
    pack_winch,
    qs_current,
    winch_rhs,
)
from seamanip.dynamics.kernels import (
    WORK_COLS,
    floating_terms,
    pack_chain,
    pack_frictions,
    solve_work_size,
    stick_slip_solve,
)
from seamanip.tether import kernels as tk
from seamanip.tether.splash_zone import sample_nodes_kernel
from seamanip.vehicles.kernels import (
    H_M,
    H_STILL,
    H_TP,
    current_at,
    hull_terms,
    pack_hull,
    quat_matrix,
)

Array = NDArray[np.float64]

__all__ = ["CoupledPack", "pack_rov_system", "coupled_work_size", "aux_offsets", "coupled_rhs",
           "run_multirate", "pack_commands", "simulate_multirate", "warm_up"]

# system vector
S_G, S_FRIC, S_DYN, S_KP, S_KI, S_KD, S_FF, S_WINCH, S_TETHER = range(9)
S_IQ, S_IQD, S_IIE, S_ICUR, S_IW, S_NM, S_LFIX, S_RD = range(9, 17)
S_TOP = 17  # tether top point (3)
S_TN, S_TAX, S_TSB = 20, 21, 22  # tether segments, sqrt(EA/w), seabed frequency bound
_NS = 23
# drive table columns
D_N, D_MOTOR, D_FRIC, D_REFL = 0, 1, 11, 18
_ND = 19


class CoupledPack(NamedTuple):
    """Packed arrays of one ROV system (:func:`pack_rov_system`).

    Attributes
    ----------
    hp, hc, tp : ndarray
        Hull vector, current profile, thruster table (:func:`~seamanip.vehicles.kernels.
        pack_hull`).
    chain : ndarray (n, 117)
        Chain table (:func:`~seamanip.dynamics.kernels.pack_chain`).
    drives : ndarray (n, 19)
        Per joint: gear ratio, motor vector (10), friction (7), reflected inertia.
    sp : ndarray (23,)
        Gravity, flags, controller gains, state layout, tether constants.
    locked : ndarray of int64
        Locked hull DOFs.
    wp : ndarray (22,)
        Winch vector with its command (zeros without a winch).
    jidx : ndarray of int64 (n,)
        Coordinates of the joints in the ``6 + n`` system (``6 .. 5 + n``).
    work : ndarray (coupled_work_size(n, l, k),)
        Work space of :func:`coupled_rhs` (written by every call; holds no state between
        calls).
    tether : ndarray
        The tether's kernel parameters (:func:`seamanip.tether.kernels.model_params`).
    """

    hp: Array
    hc: Array
    tp: Array
    chain: Array
    drives: Array
    sp: Array
    locked: Array
    wp: Array
    jidx: Array
    work: Array
    tether: Array

    @property
    def rhs_args(self) -> tuple:
        """Leading arguments of :func:`coupled_rhs`."""
        return (self.hp, self.hc, self.tp, self.chain, self.drives, self.sp, self.locked,
                self.wp, self.jidx, self.work)

    @property
    def loop_args(self) -> tuple:
        """Leading arguments of :func:`run_multirate`."""
        return self.rhs_args + (self.tether,)


def pack_rov_system(system: Any) -> CoupledPack:
    """Pack an assembled ROV system for the kernels (cached on the system).

    Parameters
    ----------
    system : seamanip.systems.rov_system.ROVSystem
        Hull model, platform (chain and drives), controller, locks, gravity, electrics,
        friction, optional winch with its command and tether (see the module docstring).

    Returns
    -------
    CoupledPack
    """
    cached = system.__dict__.get("_nb_coupled")
    if cached is not None:
        return cached
    hp, hc, tp = pack_hull(system.hull)
    rmp = system.rmp
    chain = pack_chain(rmp.chain)
    n = rmp.chain.n
    dr = np.zeros((n, _ND))
    fz = pack_frictions(tuple(d.friction for d in rmp.drives))
    for j, d in enumerate(rmp.drives):
        dr[j, D_N] = d.gear_ratio
        dr[j, D_MOTOR:D_MOTOR + 10] = pack_motor(d.motor)
        dr[j, D_FRIC:D_FRIC + 7] = fz[j]
        dr[j, D_REFL] = d.reflected_inertia
    c = system.controller
    sp = np.zeros(_NS)
    sp[S_G] = system.gravity
    sp[S_FRIC] = 1.0 if system.friction else 0.0
    sp[S_DYN] = 1.0 if system.electrical == "dynamic" else 0.0
    if c is not None:  # without a servo the joints take held voltages (run_multirate)
        sp[S_KP], sp[S_KI], sp[S_KD] = c.kp, c.ki, c.kd
        sp[S_FF] = 1.0 if c.feedforward else 0.0
    sp[S_WINCH] = 0.0 if system.winch is None else 1.0
    tm = system.tether
    sp[S_TETHER] = 0.0 if tm is None else 1.0
    # state layout (rov_system.build_layout)
    k = 13 + (2 if system.hull.electrical == "dynamic" else 1) * tp.shape[0]
    iq = k
    iqd = iq + n
    iie = iqd + n
    icur = iie + (n if c is not None else 0)  # no servo, no integrator states
    iw = icur + (n if system.electrical == "dynamic" else 0)
    nm = iw + (3 if system.winch is not None else 0)
    sp[S_IQ:S_NM + 1] = [iq, iqd, iie, icur, iw, nm]
    wp = np.zeros(22)
    tparams = np.zeros(1)
    if tm is not None:
        sp[S_LFIX] = float(system.tether_length or tm.length)
        sp[S_TOP:S_TOP + 3] = system.tether_top
        ln = tm.line
        w = ln.mass_per_length + tm.rho_water * ln.Ca_t * ln.area
        sp[S_TN] = tm.n_segments
        sp[S_TAX] = np.sqrt(ln.EA / w)
        if tm.seabed_depth is not None:
            sp[S_TSB] = max(np.sqrt(tm.seabed_stiffness * ln.diameter / ln.mass_per_length),
                            tm.seabed_damping * ln.diameter / ln.mass_per_length)
        tparams = tk.model_params(tm)
        if system.winch is not None:
            from seamanip.actuators.winch import WinchCommand

            cmd = system.winch_command or WinchCommand("length", sp[S_LFIX])
            wp = pack_winch(system.winch, cmd)
            sp[S_RD] = system.winch.drum_radius
    locked = np.array(system.locked_dofs, dtype=np.int64)
    # every packed array read-only: one compiled specialisation for all systems (numba
    # types read-only and writable arrays differently)
    for a in (dr, sp, wp, tparams, locked):
        if a.flags.writeable:
            a.flags.writeable = False
    jidx = np.arange(6, 6 + n, dtype=np.int64)
    jidx.flags.writeable = False
    work = np.zeros(coupled_work_size(n, locked.size, tp.shape[0]))
    out = CoupledPack(hp, hc, tp, chain, dr, sp, locked, wp, jidx, work, tparams)
    object.__setattr__(system, "_nb_coupled", out)
    return out


def coupled_work_size(n: int, n_locked: int, n_thrusters: int) -> int:
    """Size of the work vector of :func:`coupled_rhs`.

    Parameters
    ----------
    n : int
        Joints.
    n_locked : int
        Locked hull DOFs.
    n_thrusters : int
        Thrusters.

    Returns
    -------
    int
        Floats: the 3x3 rotation, twist, point load, hull force and parts, thruster
        quantities, the ``6 + n`` system (``M``, ``h``, ``f``, ``v``, accelerations), the
        solver outputs, the feed-forward's hull block, and the work of
        :func:`~seamanip.dynamics.kernels.floating_terms` and
        :func:`~seamanip.dynamics.kernels.stick_slip_solve`.
    """
    m = 6 + n
    return (9 + 6 + 3 + 3 + 6 + 6 + 30 + 7 * n_thrusters + 36 + m * m + 4 * m + 3 + 2 * n
            + 2 * n_locked + 6 + 6 + 36 + (n + 1) * WORK_COLS
            + solve_work_size(m, n, n_locked))


def aux_offsets(n: int) -> dict[str, slice]:
    """Slices of the ``aux`` output of :func:`coupled_rhs` for ``n`` joints.

    Parameters
    ----------
    n : int
        Number of joints.

    Returns
    -------
    dict
        ``ie_rate, T_J, T_F, stuck, lock_wrench, hull_f, T_T`` -> slice.
    """
    return {"ie_rate": slice(0, n), "T_J": slice(n, 2 * n), "T_F": slice(2 * n, 3 * n),
            "stuck": slice(3 * n, 4 * n), "lock_wrench": slice(4 * n, 4 * n + 6),
            "hull_f": slice(4 * n + 6, 4 * n + 12), "T_T": slice(4 * n + 12, 4 * n + 18)}


def pack_commands(commands: Any, n_steps: int, H: float, n_joints: int, n_thr: int,
                  t0: float = 0.0) -> tuple[Array, Array]:
    """Sample open-loop commands at the half-steps of a multirate stretch.

    Parameters
    ----------
    commands : seamanip.systems.rov_system.Commands
        ``u_pmp(t)`` and ``q_ref(t)``.
    n_steps : int
        Macro steps.
    H : float
        Macro step [s].
    n_joints, n_thr : int
        Joints and thrusters.
    t0 : float
        Time of the first step [s].

    Returns
    -------
    U : ndarray (2 n_steps + 1, n_thr)
        Thruster commands at ``t0 + j H / 2`` (times formed as ``t0 + i H`` and
        ``t0 + i H + H / 2`` like the Python loop).
    QR : ndarray (2 n_steps + 1, 3, n_joints)
        Joint references ``q_d, qd_d, qdd_d`` at the same times.
    """
    m = 2 * n_steps + 1
    u_pmp, q_ref = commands.u_pmp, commands.q_ref
    T = half_step_times(t0, n_steps, H)
    vec = _vectorised(u_pmp, q_ref, T, n_joints, n_thr)
    if vec is not None:
        return vec
    U = np.empty((m, n_thr))
    QR = np.empty((m, 3, n_joints))
    for j in range(m):
        t = float(T[j])
        U[j] = u_pmp(t)
        q, qd, qdd = q_ref(t)
        QR[j, 0] = q
        QR[j, 1] = qd
        QR[j, 2] = qdd
    return U, QR


def half_step_times(t0: float, n_steps: int, H: float) -> Array:
    """The times ``t0 + j H / 2``, ``j = 0 .. 2 n_steps``, at which the loop reads commands.

    Formed as ``t0 + i H`` and ``t0 + i H + H / 2`` (as a step-by-step loop forms them), so
    that commands sampled here equal the step-by-step samples bit for bit.

    Parameters
    ----------
    t0 : float
        Time of the first step [s].
    n_steps : int
        Macro steps.
    H : float
        Macro step [s].

    Returns
    -------
    ndarray (2 n_steps + 1,)
    """
    idx = np.arange(2 * n_steps + 1)
    T = t0 + (idx // 2) * H
    return np.where(idx % 2 == 1, T + H / 2, T)


def on_times(f: Any, T: Array, shape: tuple[int, ...]) -> Array | None:
    """``f`` evaluated on a column of times in one call, if it broadcasts like scalar calls.

    ``f(T[:, None])`` must give (something broadcastable to) ``(T.size, *shape)`` and
    equal the scalar calls ``f(t)`` (1e-13 relative) at up to nine of the times; otherwise
    None (the caller loops over scalar calls). A function returning a tuple of arrays
    (a joint reference ``(q, qd, qdd)``) is stacked along the second axis.

    Parameters
    ----------
    f : callable
        A command or reference of time.
    T : ndarray (m,)
        Times [s].
    shape : tuple of int
        Shape of one scalar call's value.

    Returns
    -------
    ndarray (m, *shape) or None
    """
    m = T.size
    try:
        with np.errstate(all="ignore"):
            v = f(T[:, None])
            if isinstance(v, tuple):
                out = np.empty((m,) + tuple(shape))
                for r, vr in enumerate(v):
                    out[:, r] = np.broadcast_to(np.asarray(vr, float), (m,) + shape[1:])
            else:
                out = np.array(np.broadcast_to(np.asarray(v, float), (m,) + tuple(shape)))
    except Exception:  # a function written for scalar times only: loop instead
        return None
    for j in np.unique(np.linspace(0, m - 1, 9).astype(int)):
        try:
            ref = np.array(f(float(T[j])), float)
        except (ValueError, TypeError):  # ragged parts: the caller's scalar loop decides
            return None
        if ref.shape != out[j].shape or not np.allclose(out[j], ref, rtol=1e-13,
                                                         atol=1e-300):
            return None
    return out


def _vectorised(u_pmp: Any, q_ref: Any, T: Array, n: int, k: int
                ) -> tuple[Array, Array] | None:
    """Commands evaluated on a column of times in one call each (:func:`on_times`)."""
    U = on_times(u_pmp, T, (k,))
    QR = None if U is None else on_times(q_ref, T, (3, n))
    return None if QR is None else (U, QR)


# --------------------------------------------------------------------------- kernels
@nb.njit(cache=True)
def _sgn(x):  # noqa: ANN001, ANN202
    return 1.0 if x > 0.0 else (-1.0 if x < 0.0 else 0.0)


@nb.njit(cache=True)
def coupled_rhs(hp: Array, hc: Array, tp: Array, chain: Array, drives: Array, sp: Array,
                locked: Array, wp: Array, jidx: Array, work: Array, x: Array, u: Array,
                qref: Array, V: Array,
                compute_V: bool, F_world: Array, M_end: Array, top_tension: float,
                tether_on: bool, dx: Array, aux: Array) -> int:
    """Derivative of the mech state of the hull + chain system (``rov_system.evaluate``).

    Parameters
    ----------
    hp, hc, tp, chain, drives, sp, locked, wp, jidx, work : ndarray
        :attr:`CoupledPack.rhs_args` (``work`` is written: every temporary of the call lives
        there, none is allocated).
    x : ndarray
        Mech state (``rov_system`` layout up to the tether part).
    u : ndarray (k,)
        Thruster commands.
    qref : ndarray (3, n)
        ``q_d, qd_d, qdd_d``.
    V : ndarray (n,)
        Joint voltages: input (held), or output with ``compute_V``.
    compute_V : bool
        Run the joint controller.
    F_world : ndarray (3,)
        Tether force on the attachment point, NED [N].
    M_end : ndarray (3, 3)
        Tether end-node mass matrix, NED [kg].
    top_tension : float
        Tension at the winch [N].
    tether_on : bool
        Use the three tether inputs (else: no tether).
    dx : ndarray (>= mech size,)
        Filled with the mech derivative (PID-integrator entries: the rate with
        ``compute_V``, else 0, as ``evaluate``).
    aux : ndarray (4 n + 18,)
        Filled with the by-products (:func:`aux_offsets`).

    Returns
    -------
    int
        Status (module docstring).
    """
    n = chain.shape[0]
    iq, iqd, iie, icur = int(sp[S_IQ]), int(sp[S_IQD]), int(sp[S_IIE]), int(sp[S_ICUR])
    iw, nm = int(sp[S_IW]), int(sp[S_NM])
    dyn = sp[S_DYN] > 0.5
    fric_on = sp[S_FRIC] > 0.5
    nl = locked.size
    nt = tp.shape[0]
    m = 6 + n
    # views into the work vector (coupled_work_size)
    o = 0
    R = work[o:o + 9].reshape((3, 3))
    o += 9
    nu = work[o:o + 6]
    o += 6
    npt = 1 if tether_on else 0
    pts = work[o:o + 3 * npt].reshape((npt, 3))
    o += 3
    frc = work[o:o + 3 * npt].reshape((npt, 3))
    o += 3
    fh = work[o:o + 6]
    o += 6
    z6 = work[o:o + 6]
    o += 6
    parts = work[o:o + 30].reshape((5, 6))
    o += 30
    thr = work[o:o + 7 * nt].reshape((nt, 7))
    o += 7 * nt
    Z66 = work[o:o + 36].reshape((6, 6))
    o += 36
    M = work[o:o + m * m].reshape((m, m))
    o += m * m
    h = work[o:o + m]
    o += m
    f = work[o:o + m]
    o += m
    v = work[o:o + m]
    o += m
    acc = work[o:o + m]
    o += m
    grav = work[o:o + 3]
    o += 3
    tau_f = work[o:o + n]
    o += n
    stuck = work[o:o + n]
    o += n
    lam = work[o:o + nl]
    o += nl
    zl = work[o:o + nl]
    o += nl
    a_b = work[o:o + 6]
    o += 6
    rhs6 = work[o:o + 6]
    o += 6
    Mbb = work[o:o + 36].reshape((6, 6))
    o += 36
    ftw = work[o:o + (n + 1) * WORK_COLS].reshape((n + 1, WORK_COLS))
    o += (n + 1) * WORK_COLS
    ssw = work[o:]
    for a in range(6):
        z6[a] = 0.0
        for b in range(6):
            Z66[a, b] = 0.0
    for j in range(nl):
        zl[j] = 0.0
    for a in range(nm):
        dx[a] = 0.0
    quat_matrix(x[3:7], R)
    for a in range(6):
        nu[a] = x[7 + a]
    for j in range(nl):
        nu[locked[j]] = 0.0
    if tether_on and sp[S_WINCH] > 0.5:
        winch_rhs(wp, x[iw:iw + 3], top_tension, dx[iw:iw + 3])
    # hull (thrusters, restoring, damping, Coriolis, current, tether point load)
    r0, r1, r2 = hp[H_TP], hp[H_TP + 1], hp[H_TP + 2]
    if tether_on:
        for a in range(3):
            pts[0, a] = hp[H_TP + a]
            frc[0, a] = F_world[a]
    st = hull_terms(hp, hc, tp, x, u, z6, pts, frc, fh, dx[13:iq], parts, thr)
    if st != 0:
        return st
    # platform: M_fb, h_fb with the hull (and the tether end node) as the base; the
    # hull's own velocity terms are in its f: the bias takes a zero base inertia, the
    # base block of M the hull's (and end node's) inertia
    grav[0] = 0.0
    grav[1] = 0.0
    grav[2] = sp[S_G]
    floating_terms(chain, x[iq:iq + n], x[iqd:iqd + n], nu, Z66, Z66, R, grav, M, h, ftw)
    for a in range(6):
        for b in range(6):
            M[a, b] += hp[H_M + 6 * a + b]
    for j in range(n):
        M[6 + j, 6 + j] += drives[j, D_REFL]
    if tether_on:
        # end node: Mb = R^T M_end R at the attachment point r; I6 = J^T Mb J with
        # J = [1, -r^]: [[Mb, -Mb r^], [r^ Mb, -r^ Mb r^]]
        t00 = M_end[0, 0] * R[0, 0] + M_end[0, 1] * R[1, 0] + M_end[0, 2] * R[2, 0]
        t01 = M_end[0, 0] * R[0, 1] + M_end[0, 1] * R[1, 1] + M_end[0, 2] * R[2, 1]
        t02 = M_end[0, 0] * R[0, 2] + M_end[0, 1] * R[1, 2] + M_end[0, 2] * R[2, 2]
        t10 = M_end[1, 0] * R[0, 0] + M_end[1, 1] * R[1, 0] + M_end[1, 2] * R[2, 0]
        t11 = M_end[1, 0] * R[0, 1] + M_end[1, 1] * R[1, 1] + M_end[1, 2] * R[2, 1]
        t12 = M_end[1, 0] * R[0, 2] + M_end[1, 1] * R[1, 2] + M_end[1, 2] * R[2, 2]
        t20 = M_end[2, 0] * R[0, 0] + M_end[2, 1] * R[1, 0] + M_end[2, 2] * R[2, 0]
        t21 = M_end[2, 0] * R[0, 1] + M_end[2, 1] * R[1, 1] + M_end[2, 2] * R[2, 1]
        t22 = M_end[2, 0] * R[0, 2] + M_end[2, 1] * R[1, 2] + M_end[2, 2] * R[2, 2]
        b00 = R[0, 0] * t00 + R[1, 0] * t10 + R[2, 0] * t20
        b01 = R[0, 0] * t01 + R[1, 0] * t11 + R[2, 0] * t21
        b02 = R[0, 0] * t02 + R[1, 0] * t12 + R[2, 0] * t22
        b10 = R[0, 1] * t00 + R[1, 1] * t10 + R[2, 1] * t20
        b11 = R[0, 1] * t01 + R[1, 1] * t11 + R[2, 1] * t21
        b12 = R[0, 1] * t02 + R[1, 1] * t12 + R[2, 1] * t22
        b20 = R[0, 2] * t00 + R[1, 2] * t10 + R[2, 2] * t20
        b21 = R[0, 2] * t01 + R[1, 2] * t11 + R[2, 2] * t21
        b22 = R[0, 2] * t02 + R[1, 2] * t12 + R[2, 2] * t22
        # MS = Mb r^ (columns: Mb (r x e_c)), SM = r^ Mb (columns: r x Mb e_c)
        ms00 = b01 * r2 - b02 * r1
        ms01 = b02 * r0 - b00 * r2
        ms02 = b00 * r1 - b01 * r0
        ms10 = b11 * r2 - b12 * r1
        ms11 = b12 * r0 - b10 * r2
        ms12 = b10 * r1 - b11 * r0
        ms20 = b21 * r2 - b22 * r1
        ms21 = b22 * r0 - b20 * r2
        ms22 = b20 * r1 - b21 * r0
        sm00 = r1 * b20 - r2 * b10
        sm01 = r1 * b21 - r2 * b11
        sm02 = r1 * b22 - r2 * b12
        sm10 = r2 * b00 - r0 * b20
        sm11 = r2 * b01 - r0 * b21
        sm12 = r2 * b02 - r0 * b22
        sm20 = r0 * b10 - r1 * b00
        sm21 = r0 * b11 - r1 * b01
        sm22 = r0 * b12 - r1 * b02
        # r^ Mb r^ = SM r^
        M[0, 0] += b00
        M[0, 1] += b01
        M[0, 2] += b02
        M[1, 0] += b10
        M[1, 1] += b11
        M[1, 2] += b12
        M[2, 0] += b20
        M[2, 1] += b21
        M[2, 2] += b22
        M[0, 3] -= ms00
        M[0, 4] -= ms01
        M[0, 5] -= ms02
        M[1, 3] -= ms10
        M[1, 4] -= ms11
        M[1, 5] -= ms12
        M[2, 3] -= ms20
        M[2, 4] -= ms21
        M[2, 5] -= ms22
        M[3, 0] += sm00
        M[3, 1] += sm01
        M[3, 2] += sm02
        M[4, 0] += sm10
        M[4, 1] += sm11
        M[4, 2] += sm12
        M[5, 0] += sm20
        M[5, 1] += sm21
        M[5, 2] += sm22
        M[3, 3] -= sm01 * r2 - sm02 * r1
        M[3, 4] -= sm02 * r0 - sm00 * r2
        M[3, 5] -= sm00 * r1 - sm01 * r0
        M[4, 3] -= sm11 * r2 - sm12 * r1
        M[4, 4] -= sm12 * r0 - sm10 * r2
        M[4, 5] -= sm10 * r1 - sm11 * r0
        M[5, 3] -= sm21 * r2 - sm22 * r1
        M[5, 4] -= sm22 * r0 - sm20 * r2
        M[5, 5] -= sm20 * r1 - sm21 * r0
        wx, wy, wz = nu[3], nu[4], nu[5]
        vp0 = nu[0] + (wy * r2 - wz * r1)
        vp1 = nu[1] + (wz * r0 - wx * r2)
        vp2 = nu[2] + (wx * r1 - wy * r0)
        c0 = wy * vp2 - wz * vp1
        c1 = wz * vp0 - wx * vp2
        c2 = wx * vp1 - wy * vp0
        fb0 = b00 * c0 + b01 * c1 + b02 * c2
        fb1 = b10 * c0 + b11 * c1 + b12 * c2
        fb2 = b20 * c0 + b21 * c1 + b22 * c2
        h[0] += fb0
        h[1] += fb1
        h[2] += fb2
        h[3] += r1 * fb2 - r2 * fb1
        h[4] += r2 * fb0 - r0 * fb2
        h[5] += r0 * fb1 - r1 * fb0
    for a in range(6):
        f[a] = fh[a] - h[a]
    q = x[iq:iq + n]
    qd = x[iqd:iqd + n]
    # joint controller (rov_system.JointController): feed-forward + PID, in volts
    for a in range(6):
        a_b[a] = 0.0
    if compute_V:
        if sp[S_FF] > 0.5:
            for a in range(6):
                s = f[a]
                for j in range(n):
                    s -= M[a, 6 + j] * qref[2, j]
                rhs6[a] = s
                for b in range(6):
                    Mbb[a, b] = M[a, b]
            # the hull block with the locks (no joint friction): the locked solve
            st = stick_slip_solve(Mbb, rhs6, rhs6, jidx[:0], drives[:0, D_FRIC:D_FRIC + 7],
                                  locked, zl, False, a_b, tau_f[:0], stuck[:0], lam, ssw)
            if st != 0:
                return 100 + st
        for j in range(n):
            e = qref[0, j] - q[j]
            Vj = sp[S_KP] * e + sp[S_KI] * x[iie + j] + sp[S_KD] * (qref[1, j] - qd[j])
            if sp[S_FF] > 0.5:
                tau = 0.0
                for a in range(6):
                    tau += M[6 + j, a] * a_b[a]
                s = 0.0
                for i in range(n):
                    s += M[6 + j, 6 + i] * qref[2, i]
                tau = tau + s + h[6 + j]
                if fric_on:
                    tau = tau + drives[j, D_FRIC + 2] * qref[1, j]
                Nj = drives[j, D_N]
                kj = drives[j, D_MOTOR + M_K]
                Vj += drives[j, D_MOTOR + M_R] * tau / (Nj * kj) + kj * Nj * qref[1, j]
            V[j] = Vj
            sat = abs(Vj) >= drives[j, D_MOTOR + M_VS] and _sgn(Vj) == _sgn(e)
            rate = 0.0 if sat else e
            aux[j] = rate
            dx[iie + j] = rate
    else:
        for j in range(n):
            aux[j] = 0.0
    # joint motors
    for j in range(n):
        Nj = drives[j, D_N]
        mot = drives[j, D_MOTOR:D_MOTOR + 10]
        w = Nj * qd[j]
        if dyn:
            ia = x[icur + j]
            dx[icur + j] = current_derivative(mot, ia, w, V[j])
        else:
            ia = qs_current(mot, V[j], w)
        TJ = Nj * mot[M_K] * ia
        aux[n + j] = TJ
        f[6 + j] = TJ - h[6 + j]
    # the coupled solve with stick-slip joints and locks
    for a in range(6):
        v[a] = nu[a]
    for j in range(n):
        v[6 + j] = qd[j]
    st = stick_slip_solve(M, f, v, jidx, drives[:, D_FRIC:D_FRIC + 7], locked, zl, fric_on,
                          acc, tau_f, stuck, lam, ssw)
    if st != 0:
        return 100 + st
    for j in range(n):
        aux[2 * n + j] = tau_f[j]
        aux[3 * n + j] = stuck[j]
    o = 4 * n
    for a in range(6):
        aux[o + a] = 0.0
        aux[o + 6 + a] = fh[a]
        aux[o + 12 + a] = 0.0
    for j in range(nl):
        aux[o + locked[j]] = lam[j]
    if tether_on:
        Fb0 = R[0, 0] * F_world[0] + R[1, 0] * F_world[1] + R[2, 0] * F_world[2]
        Fb1 = R[0, 1] * F_world[0] + R[1, 1] * F_world[1] + R[2, 1] * F_world[2]
        Fb2 = R[0, 2] * F_world[0] + R[1, 2] * F_world[1] + R[2, 2] * F_world[2]
        aux[o + 12] = Fb0
        aux[o + 13] = Fb1
        aux[o + 14] = Fb2
        aux[o + 15] = r1 * Fb2 - r2 * Fb1
        aux[o + 16] = r2 * Fb0 - r0 * Fb2
        aux[o + 17] = r0 * Fb1 - r1 * Fb0
    # kinematics
    for a in range(3):
        dx[a] = R[a, 0] * nu[0] + R[a, 1] * nu[1] + R[a, 2] * nu[2]
    q0, q1, q2, q3 = x[3], x[4], x[5], x[6]
    wx, wy, wz = nu[3], nu[4], nu[5]
    dx[3] = 0.5 * -(q1 * wx + q2 * wy + q3 * wz)
    dx[4] = 0.5 * (q0 * wx + (q2 * wz - q3 * wy))
    dx[5] = 0.5 * (q0 * wy + (q3 * wx - q1 * wz))
    dx[6] = 0.5 * (q0 * wz + (q1 * wy - q2 * wx))
    for a in range(6):
        dx[7 + a] = acc[a]
    for j in range(n):
        dx[iq + j] = qd[j]
        dx[iqd + j] = acc[6 + j]
    return 0


@nb.njit(cache=True)
def _m_sub(sp, L, H, courant):  # noqa: ANN001, ANN202
    """Even number of tether sub-steps: ``tether.integrate.auto_dt(model, "rk4", L)``."""
    om = 2.0 * sp[S_TN] / L * sp[S_TAX]
    if sp[S_TSB] > om:
        om = sp[S_TSB]
    h_max = 0.9 * 2.6 / om * courant
    m = int(math.ceil(H / h_max))
    if m < 2:
        m = 2
    return m + m % 2


@nb.njit(cache=True)
def _tether_winch_cycle(tpar, N, m, wp, Rd, y0, w0, m_sub, h, top, p0, v0, a0, cur, y, w,
                        Fh, Fe, T):  # noqa: ANN001, ANN202
    """Tether and winch together, ``m_sub`` RK4 steps; end loads at ``H/2`` and ``H``.

    The running end follows ``p0 + v0 s + a0 s^2 / 2``; at every stage the winch state
    sets the free length ``L`` and its rate ``R omega`` and the tether's top tension
    drives the drum (``rov_system``'s winch sub-cycle). ``T`` receives the top tensions.
    """
    n = y0.size
    tv = np.zeros(3)
    bp = np.empty(3)
    bv = np.empty(3)
    ends = np.empty(38)
    ks = np.empty((4, n))
    ds = np.empty((4, 3))
    yt = np.empty(n)
    wt = np.empty(3)
    for a in range(n):
        y[a] = y0[a]
    for a in range(3):
        w[a] = w0[a]
    for j in range(m_sub):
        for st in range(4):
            if st == 0:
                c, sub = 0.0, 2 * j
            elif st == 3:
                c, sub = h, 2 * j + 2
            else:
                c, sub = 0.5 * h, 2 * j + 1
            sv = sub * (0.5 * h)
            for a in range(3):
                bp[a] = p0[a] + sv * v0[a] + (0.5 * sv * sv) * a0[a]
                bv[a] = v0[a] + sv * a0[a]
            if st == 0:
                for a in range(n):
                    yt[a] = y[a]
                for a in range(3):
                    wt[a] = w[a]
            else:
                for a in range(n):
                    yt[a] = y[a] + c * ks[st - 1, a]
                for a in range(3):
                    wt[a] = w[a] + c * ds[st - 1, a]
            tk.rhs_end(tpar, N, m, yt, top, tv, bp, bv, cur, wt[1], Rd * wt[0], ks[st], ends)
            winch_rhs(wp, wt, ends[6], ds[st])
        for a in range(n):
            y[a] = y[a] + h / 6.0 * (ks[0, a] + 2.0 * ks[1, a] + 2.0 * ks[2, a] + ks[3, a])
        for a in range(3):
            w[a] = w[a] + h / 6.0 * (ds[0, a] + 2.0 * ds[1, a] + 2.0 * ds[2, a] + ds[3, a])
        if j + 1 == m_sub // 2 or j + 1 == m_sub:
            sv = (2 * j + 2) * (0.5 * h)
            for a in range(3):
                bp[a] = p0[a] + sv * v0[a] + (0.5 * sv * sv) * a0[a]
                bv[a] = v0[a] + sv * a0[a]
            tk.rhs_end(tpar, N, m, y, top, tv, bp, bv, cur, w[1], Rd * w[0], yt, ends)
            out = Fh if j + 1 == m_sub // 2 else Fe
            for a in range(3):
                out[a] = ends[3 + a]
            T[0 if j + 1 == m_sub // 2 else 1] = ends[6]
        for a in range(n):
            if not np.isfinite(y[a]):
                return False
    return True


#: :func:`run_multirate`'s last five arguments for a fixed top in still water, no log
NO_CHAIN = (np.zeros((0, 4, 3)), np.zeros((0, 6)), np.inf, 0.0, np.zeros((0, 8)))


@nb.njit(cache=True)
def _log_loads(res, row, k):  # noqa: ANN001, ANN202
    """End loads of a tether stretch (``res`` of ``rk4_stretch``) into ``row[k::2]``."""
    row[k] = res[15]
    row[2 + k] = math.sqrt(res[10] * res[10] + res[11] * res[11] + res[12] * res[12])
    row[4 + k] = res[13]
    row[6 + k] = res[14]


@nb.njit(cache=True)
def run_multirate(hp: Array, hc: Array, tp: Array, chain: Array, drives: Array, sp: Array,
                  locked: Array, wp: Array, jidx: Array, work: Array, tpar: Array, x0: Array,
                  n_steps: int, H: float, per_out: int, courant: float, winch_subcycle: bool,
                  U: Array, QR: Array,
                  X_out: Array, V_in: Array, hold_V: bool, TOPC: Array, W: Array,
                  wdepth: float, t_start: float, LOG: Array) -> tuple[int, int, int, int]:
    """``n_steps`` macro steps of the multirate scheme in one compiled call.

    The scheme of ``rov_system.simulate(..., method="multirate")`` (module docstring):
    per macro step the controller sample and RK4 stage 1 (:func:`coupled_rhs`), the
    tether's RK4 sub-cycle (:func:`seamanip.tether.kernels.rk4_stretch`, two stretches
    to ``H/2`` and ``H``) with its running end on the attachment point extrapolated to
    second order from stage 1 and its free length from the winch extrapolated linearly,
    RK4 stages 2-4 with the end loads at ``H/2`` and ``H``, the discrete PID integrator,
    quaternion normalisation.

    Parameters
    ----------
    hp, hc, tp, chain, drives, sp, locked, wp, jidx, work, tpar : ndarray
        :attr:`CoupledPack.loop_args`.
    x0 : ndarray
        Full state at the first step (mech part, then the tether's free nodes).
    n_steps : int
        Macro steps.
    H : float
        Macro step [s].
    per_out : int
        Store the state every ``per_out`` steps.
    courant : float
        Tether sub-step as a fraction of its stable RK4 step (<= 1).
    winch_subcycle : bool
        Integrate the winch with the tether in its sub-cycle (one RK4 on ``[tether;
        winch]`` per sub-step, the top tension driving the drum and the drum setting the
        free length and its rate at every stage: ``rov_system``'s ``winch_subcycle=True``)
        instead of in the macro step; removes the drum mode's bound on ``H``.
    U : ndarray (2 n_steps + 1, k)
        Thruster commands at the half-steps (:func:`pack_commands`).
    QR : ndarray (2 n_steps + 1, 3, n)
        Joint references at the half-steps.
    X_out : ndarray (n_steps // per_out, size)
        Filled with the states after steps ``per_out, 2 per_out, ...``.
    V_in : ndarray (n,)
        Joint voltages held over the stretch when ``hold_V`` (a platform without a servo,
        driven by a controller in the loop); ignored otherwise.
    hold_V : bool
        Hold ``V_in`` instead of running the servo; the servo-integrator entries of the
        state are then integrated by RK4 like the rest (as ``rov_system.evaluate`` with a
        given voltage).
    TOPC : ndarray (n_steps, 4, 3) or (0, 4, 3)
        A moving tether top (a crane tip): per macro step the cubic of its NED position in
        the local time ``s`` (rows ``c0..c3``, :meth:`seamanip.systems.ship_rov_chain.
        TopMotion.coefficients`); no rows: the fixed top of the pack.
    W : ndarray (M, 6)
        Incident waves on the tether (:meth:`seamanip.tether.splash_zone.WaveField.packed`;
        no rows: still water), sampled at the nodes per macro step
        (:class:`~seamanip.tether.splash_zone.SampledWaves`, the chain's scheme).
    wdepth : float
        Water depth of the waves [m].
    t_start : float
        Absolute time of the first step [s] (the waves' clock).
    LOG : ndarray (n_steps, 8) or (0, 8)
        Filled per macro step (if it has rows) with the tether's end loads at ``H/2`` and
        ``H``: ``|F_0|`` (top end load), ``|F_N|`` (vehicle end load), first and last
        segment tensions [N], each pair (half, end).

    Returns
    -------
    status : int
        0, or the first non-zero status (module docstring).
    steps : int
        Macro steps completed.
    n_rhs : int
        Coupled right-hand-side evaluations.
    n_tether : int
        Tether sub-steps.
    """
    n = chain.shape[0]
    nm = int(sp[S_NM])
    iie, iw = int(sp[S_IIE]), int(sp[S_IW])
    tether = sp[S_TETHER] > 0.5
    winch = sp[S_WINCH] > 0.5
    size = x0.size
    x = x0.copy()
    xm = np.empty(nm)
    xs = np.empty(nm)
    k1 = np.empty(nm)
    k2 = np.empty(nm)
    k3 = np.empty(nm)
    k4 = np.empty(nm)
    aux = np.empty(4 * n + 18)
    V = np.zeros(n)
    ie_rate = np.empty(n)
    F0 = np.zeros(3)
    Fh = np.zeros(3)
    Fe = np.zeros(3)
    Mend = np.zeros((3, 3))
    T0 = 0.0
    Th = 0.0
    Te = 0.0
    R = np.empty((3, 3))
    r_T = hp[H_TP:H_TP + 3]
    Nseg = int(sp[S_TN]) if tether else 1
    mfree = (size - nm) // 6
    topc = np.empty((1, 3))
    for a in range(3):
        topc[0, a] = sp[S_TOP + a]
    tv = np.zeros(3)
    botc = np.empty((3, 3))
    lenc = np.empty((2, 1))
    cur = np.zeros((1, 3))
    vc = np.empty(3)
    dvc = np.empty(3)
    still = hp[H_STILL] > 0.5
    ends = np.empty(38)
    dy = np.empty(size - nm)
    res = np.empty(30)
    p_a = np.empty(3)
    v_a = np.empty(3)
    a0 = np.empty(3)
    vp = np.empty(3)
    m_sub = _m_sub(sp, sp[S_LFIX], H, courant) if tether else 0
    yw = np.empty(size - nm)
    xw = np.empty(3)
    the = np.empty(2)
    moving = TOPC.shape[0] > 0
    waves = W.shape[0] > 0
    logging = LOG.shape[0] > 0
    tpos = np.empty(3)
    for a in range(3):
        tpos[a] = sp[S_TOP + a]
    K = np.empty((2 if waves else 0, Nseg + 1, 7))
    rn = np.empty((Nseg + 1, 3))
    vn = np.empty((Nseg + 1, 3))
    tfree = tether and tpar[tk.P_FREE] > 0.5
    tc = topc
    n_rhs = 0
    n_teth = 0
    n_out = 0
    for step in range(n_steps):
        for a in range(nm):
            xm[a] = x[a]
        Lw = sp[S_LFIX]
        Lwd = 0.0
        if tether:
            if winch:
                Lw = x[iw + 1]
                Lwd = sp[S_RD] * x[iw]
                m_sub = _m_sub(sp, Lw, H, courant)
            if not still:
                current_at(hp, hc, x[2], vc, dvc)
                for a in range(3):
                    cur[0, a] = vc[a]
            quat_matrix(x[3:7], R)
            wx, wy, wz = x[10], x[11], x[12]
            vp[0] = x[7] + (wy * r_T[2] - wz * r_T[1])
            vp[1] = x[8] + (wz * r_T[0] - wx * r_T[2])
            vp[2] = x[9] + (wx * r_T[1] - wy * r_T[0])
            for a in range(3):
                p_a[a] = x[a] + (R[a, 0] * r_T[0] + R[a, 1] * r_T[1] + R[a, 2] * r_T[2])
                v_a[a] = R[a, 0] * vp[0] + R[a, 1] * vp[1] + R[a, 2] * vp[2]
            if moving:
                tc = TOPC[step]
                for a in range(3):
                    tpos[a] = tc[0, a]
                    tv[a] = tc[1, a]
            if waves:
                tk.fill_nodes(x[nm:], Nseg, mfree, tfree, tpos, tv, p_a, v_a, rn, vn)
                sample_nodes_kernel(W, wdepth, t_start + step * H, H, rn, vn, K)
                tk.rhs_end_sampled(tpar, Nseg, mfree, x[nm:], tpos, tv, p_a, v_a, cur, Lw,
                                   Lwd, dy, ends, K, 0.0)
            else:
                tk.rhs_end(tpar, Nseg, mfree, x[nm:], tpos, tv, p_a, v_a, cur, Lw, Lwd, dy,
                           ends)
            for a in range(3):
                F0[a] = ends[3 + a]
                for b in range(3):
                    Mend[a, b] = ends[29 + 3 * a + b]
            T0 = ends[6]
        j0 = 2 * step
        if hold_V:
            for j in range(n):
                V[j] = V_in[j]
        st = coupled_rhs(hp, hc, tp, chain, drives, sp, locked, wp, jidx, work, xm, U[j0],
                         QR[j0], V, not hold_V, F0, Mend, T0, tether, k1, aux)
        if st != 0:
            return st, step, n_rhs, n_teth
        for j in range(n):
            ie_rate[j] = aux[j]
        n_rhs += 1
        y_new = x[nm:]
        if tether:
            # attachment-point acceleration from stage 1: R (nu_dot_lin + nu_dot_ang x r +
            # omega x v_p)
            wx, wy, wz = x[10], x[11], x[12]
            ax = k1[7] + (k1[11] * r_T[2] - k1[12] * r_T[1]) + (wy * vp[2] - wz * vp[1])
            ay = k1[8] + (k1[12] * r_T[0] - k1[10] * r_T[2]) + (wz * vp[0] - wx * vp[2])
            az = k1[9] + (k1[10] * r_T[1] - k1[11] * r_T[0]) + (wx * vp[1] - wy * vp[0])
            for a in range(3):
                a0[a] = R[a, 0] * ax + R[a, 1] * ay + R[a, 2] * az
                botc[0, a] = p_a[a]
                botc[1, a] = v_a[a]
                botc[2, a] = 0.5 * a0[a]
            lenc[0, 0] = Lw
            lenc[1, 0] = Lwd
            h = H / m_sub
            half = m_sub // 2
            if winch and winch_subcycle:
                ok = _tether_winch_cycle(tpar, Nseg, mfree, wp, sp[S_RD], x[nm:], x[iw:iw + 3],
                                         m_sub, h, topc[0], p_a, v_a, a0, cur, yw, xw, Fh, Fe,
                                         the)
                if not ok:
                    return 200, step, n_rhs, n_teth
                y_new = yw
                Th = the[0]
                Te = the[1]
                n_teth += m_sub
        if tether and not (winch and winch_subcycle):
            if waves:
                yh, ok = tk.rk4_stretch_sampled(tpar, Nseg, mfree, x[nm:], 0.0, half, h, tc,
                                                botc, lenc, cur, res, K, H)
            else:
                yh, ok = tk.rk4_stretch(tpar, Nseg, mfree, x[nm:], 0.0, half, h, tc, botc,
                                        lenc, cur, res)
            if not ok:
                return 200, step, n_rhs, n_teth
            for a in range(3):
                Fh[a] = res[10 + a]
            Th = res[13]
            if logging:
                _log_loads(res, LOG[step], 0)
            if waves:
                y_new, ok = tk.rk4_stretch_sampled(tpar, Nseg, mfree, yh, half * h,
                                                   m_sub - half, h, tc, botc, lenc, cur, res,
                                                   K, H)
            else:
                y_new, ok = tk.rk4_stretch(tpar, Nseg, mfree, yh, half * h, m_sub - half, h,
                                           tc, botc, lenc, cur, res)
            if not ok:
                return 200, step, n_rhs, n_teth
            for a in range(3):
                Fe[a] = res[10 + a]
            Te = res[13]
            if logging:
                _log_loads(res, LOG[step], 1)
            n_teth += m_sub
        t_half = j0 + 1
        for a in range(nm):
            xs[a] = xm[a] + H / 2 * k1[a]
        st = coupled_rhs(hp, hc, tp, chain, drives, sp, locked, wp, jidx, work, xs,
                         U[t_half], QR[t_half], V, False, Fh, Mend, Th, tether, k2, aux)
        if st != 0:
            return st, step, n_rhs, n_teth
        for a in range(nm):
            xs[a] = xm[a] + H / 2 * k2[a]
        st = coupled_rhs(hp, hc, tp, chain, drives, sp, locked, wp, jidx, work, xs,
                         U[t_half], QR[t_half], V, False, Fh, Mend, Th, tether, k3, aux)
        if st != 0:
            return st, step, n_rhs, n_teth
        for a in range(nm):
            xs[a] = xm[a] + H * k3[a]
        st = coupled_rhs(hp, hc, tp, chain, drives, sp, locked, wp, jidx, work, xs,
                         U[j0 + 2], QR[j0 + 2], V, False, Fe, Mend, Te, tether, k4, aux)
        if st != 0:
            return st, step, n_rhs, n_teth
        n_rhs += 3
        for a in range(nm):
            x[a] = xm[a] + H / 6 * (k1[a] + 2 * k2[a] + 2 * k3[a] + k4[a])
        if not hold_V:
            for j in range(n):
                x[iie + j] = xm[iie + j] + H * ie_rate[j]
        nq = math.sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6])
        for a in range(3, 7):
            x[a] = x[a] / nq
        if tether:
            for a in range(size - nm):
                x[nm + a] = y_new[a]
            if winch and winch_subcycle:
                for a in range(3):
                    x[iw + a] = xw[a]
        if (step + 1) % per_out == 0 and n_out < X_out.shape[0]:
            for a in range(size):
                X_out[n_out, a] = x[a]
            n_out += 1
    return 0, n_steps, n_rhs, n_teth


def simulate_multirate(system: Any, x0: Array, commands: Any, t_end: float, *,
                       dt_out: float = 0.05, macro_step: float = 0.01,
                       tether_courant: float = 1.0, winch_subcycle: bool = False
                       ) -> tuple[Array, Array, int, int]:
    """Run :func:`run_multirate` over ``[0, t_end]`` (Python entry point).

    Parameters
    ----------
    system : seamanip.systems.rov_system.ROVSystem
        The assembled system.
    x0 : ndarray
        Initial state (``rov_system.initial_state``).
    commands : seamanip.systems.rov_system.Commands
        Open-loop joint reference and thruster commands.
    t_end : float
        Duration [s], > 0.
    dt_out : float
        Output interval [s], a multiple of ``macro_step``.
    macro_step : float
        Macro step ``H`` [s].
    tether_courant : float
        Tether sub-step as a fraction of its stable RK4 step, in (0, 1].
    winch_subcycle : bool
        Integrate the winch in the tether's sub-cycle (needs a winch; see
        :func:`run_multirate`).

    Returns
    -------
    t : ndarray (k + 1,)
        Output times [s].
    X : ndarray (k + 1, size)
        States at those times (the first row is ``x0``).
    n_rhs, n_tether : int
        Coupled right-hand-side evaluations and tether sub-steps.
    """
    if not (np.isfinite(t_end) and t_end > 0):
        raise ValueError(f"simulate_multirate: t_end = {t_end!r}; allowed: finite and > 0 s")
    per_out = int(round(dt_out / macro_step))
    if per_out < 1 or abs(per_out * macro_step - dt_out) > 1e-9 * dt_out:
        raise ValueError(f"simulate_multirate: dt_out = {dt_out!r}; allowed: a multiple of "
                         f"macro_step = {macro_step!r}")
    if not 0.0 < tether_courant <= 1.0:
        raise ValueError(f"simulate_multirate: tether_courant = {tether_courant!r}; allowed "
                         "0 < tether_courant <= 1")
    if winch_subcycle and system.winch is None:
        raise ValueError("simulate_multirate: winch_subcycle = True needs a winch "
                         "(system.winch is None)")
    if system.controller is None:
        raise ValueError("simulate_multirate: the platform has no servo "
                         "(system.controller is None); drive its voltages from a controller "
                         "in the run loop (systems.rov_plant.RovPlant)")
    pk = pack_rov_system(system)
    n_out = int(round(t_end / dt_out))
    n_steps = n_out * per_out
    x0 = np.ascontiguousarray(x0, dtype=float)
    U, QR = pack_commands(commands, n_steps, macro_step, system.rmp.n, pk.tp.shape[0])
    X = np.empty((n_out + 1, x0.size))
    X[0] = x0
    st, done, n_rhs, n_teth = run_multirate(*pk.loop_args, x0, n_steps, float(macro_step),
                                            per_out, float(tether_courant),
                                            bool(winch_subcycle), U, QR, X[1:],
                                            np.zeros(system.rmp.n), False, *NO_CHAIN)
    if st != 0:
        t_fail = done * macro_step
        if st < 100:
            j = st - 1
            name = system.hull.rov.thrusters[j].name
            raise ValueError(f"simulate_multirate: thruster '{name}' command u = "
                             f"{U[2 * done, j]!r} at t = {t_fail:.4g} s is out of range; "
                             "allowed: -1 <= u <= 1")
        if st == 200:
            raise RuntimeError(f"simulate_multirate: the tether state became non-finite at "
                               f"t = {t_fail:.4g} s; tether_courant = {tether_courant!r} "
                               "exceeds its stability limit")
        raise RuntimeError(f"simulate_multirate: singular mass matrix at t = {t_fail:.4g} s "
                           f"(status {st})")
    return np.arange(n_out + 1) * dt_out, X, n_rhs, n_teth


_LOADED: set[int] = set()


def ensure_loaded(pk: CoupledPack, size: int, notify: Any = None) -> bool:
    """Load :func:`run_multirate` for ``pk``'s types before a timed run (compile if needed).

    Numba compiles on the first call; this makes that call (zero steps) so that the
    compile, or the load from numba's on-disk cache (about a second), happens outside
    the run loop's timing, and says so first when it will compile.

    Parameters
    ----------
    pk : CoupledPack
        A packed system (:func:`pack_rov_system`).
    size : int
        Its full state size.
    notify : callable, optional
        ``notify(message)`` before a compile; default: a line on stderr.

    Returns
    -------
    bool
        True if it compiled (no valid cache entry).
    """
    key = pk.chain.shape[0] * 100000 + size
    if key in _LOADED:
        return False
    from seamanip.kernel_cache import announce_compile

    compiling = announce_compile(run_multirate, "the coupled ROV kernels", "1-3 minutes",
                                 notify)
    n = pk.chain.shape[0]
    run_multirate(*pk.loop_args, np.zeros(size), 0, 0.01, 1, 1.0, False,
                  np.zeros((1, pk.tp.shape[0])), np.zeros((1, 3, n)), np.zeros((0, size)),
                  np.zeros(n), False, *NO_CHAIN)
    _LOADED.add(key)
    return compiling


def warm_up() -> tuple[float, bool]:
    """Compile (or load from numba's on-disk cache) the coupled ROV kernels.

    For a caller that wants to say when it compiles (e.g. ``seamanip run`` before its
    first compiled run): the first call on a machine compiles (minutes on a loaded
    2-core machine, see ``benchmarks/bench_kernels.py --compile``), later processes load
    the cache (seconds).

    Returns
    -------
    seconds : float
        Wall time of the call.
    compiled : bool
        True if something was compiled (not found in the cache).
    """
    import time

    from seamanip.systems import rov_system as rs

    c = time.perf_counter()
    s = rs.paper000_system(tether=True, lock_roll_trim=False, tether_segments=3, winch=True)
    x0 = rs.initial_state(s, position=[5.0, 0.0, 5.0], static_tether=False)
    cmd = rs.paper000_commands()
    simulate_multirate(s, x0, cmd, 0.02, dt_out=0.01)
    simulate_multirate(s, x0, cmd, 0.02, dt_out=0.01, winch_subcycle=True)
    misses = sum(sum(f.stats.cache_misses.values()) for f in (run_multirate, coupled_rhs))
    return time.perf_counter() - c, misses > 0
