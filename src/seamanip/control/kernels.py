"""Compiled (numba) kernel of one camera-stabiliser sample.

The same computation as :meth:`seamanip.control.stabilise.CameraStabiliser.step` with
``implementation="reference"`` (the numpy code, which stays the reference), in one
``numba.njit(cache=True)`` call:

1. the hull attitude ``R_h`` from the measured quaternion (normalised);
2. the target: the line of sight of :func:`~seamanip.control.stabilise.look_at_rotation`
   (mode "point") or the held attitude (captured at the first sample as
   ``R_h R_te(q)``);
3. the inverse kinematics of :func:`~seamanip.control.stabilise.platform_ik`: the same
   Newton iteration on ``e = log(R_target R_te(q)^T)``
   (:func:`~seamanip.control.stabilise.rotation_error`, its branch near ``pi`` included),
   the same damped step ``dq = J_w^T (J_w J_w^T + 1e-9 I)^-1 e``, the same iteration count
   (20), tolerance (1e-12) and final check (``|e| < max(tol, 1e-9)``), warm-started from
   the previous solution;
4. the rate feed-forward ``J_w(q_d) qd_d = -w_h``;
5. the gravity torques by the compiled RNEA (:func:`seamanip.dynamics.kernels.rnea`, base
   rotation ``R_h``, zero rates and accelerations), the joint friction at ``qd_d`` and the
   quasi-static drive (volts), then the joint PD.

Kinematics from the packed chain (:func:`seamanip.dynamics.kernels.pack_chain`): its
:func:`~seamanip.dynamics.kernels.joint_poses` gives each link in its parent (link 1 in the
hull frame, ``chain.base`` folded in), so the link rotations in hull axes are the running
products ``R_i = R_{i-1} R_rel,i`` (what :func:`seamanip.kinematics.chain.forward_kinematics`
does), the tool (camera) rotation is ``R_n R_tool`` with ``R_tool = chain.tool[:3, :3]``
(passed separately: the table holds only the joints), and the angular rows of
:func:`seamanip.kinematics.chain.jacobian` are ``R_i s_i`` for a revolute joint (``s_i``
the angular part of its motion subspace, link axes) and zero for a prismatic one. The 3x3
solves are :func:`seamanip.dynamics.kernels.lu_solve` (partial pivoting, as LAPACK's
``dgesv`` that ``numpy.linalg.solve`` calls), so results agree with the reference to
rounding (``tests/control/test_stabiliser_kernel.py``: 1e-12 on random hull attitudes,
joint states, both modes, the locked baseline, gravity on and off).

Why hand-written: one reference sample costs ~3.3 ms of numpy call overhead (about 22
small array functions per Newton iteration, a Jacobian, an RNEA), which at 50 Hz is 16 %
of real time on its own; no library offers the damped IK of a 3-joint gimbal on the
project's chain model as one compiled call.

Calling convention
------------------
``dp = pack_drives(drives)`` once per controller (a ``(n, 6)`` table ``N, k, R, b, tau_c,
v_stribeck``, columns ``D_*``); the controller's constants in a float vector
(:func:`pack_params`, indices ``P_*``); its state (held target and warm start) in a float
vector (``S_*``, :func:`new_state`) that :func:`stabiliser_step` updates in place; the
measurements in one contiguous vector ``hull_quat (4), hull_rate (3), q (n), qd (n),
camera_position (3)`` (:func:`measurement_size`). The first call compiles (or loads from
numba's on-disk cache); :func:`ensure_loaded` makes that call before a timed run
(:class:`~seamanip.control.stabilise.CameraStabiliser` calls it when it is built, so the
first sample of a run is never a compile). Numba keys the cached machine code of
:func:`stabiliser_step` by this file alone (a documented limitation of its cache): the
functions it takes from :mod:`seamanip.dynamics.kernels` are compiled into it, and a change
there is picked up only when this file changes or its ``__pycache__/kernels.*.nb[ic]``
entries are deleted. The differential tests compare against the numpy reference, which
does not use those kernels, so a stale entry would show there.
"""

from __future__ import annotations

import math
from typing import Any

import numba as nb
import numpy as np
from numpy.typing import NDArray

from seamanip.dynamics import kernels as dk
from seamanip.vehicles.kernels import quat_matrix

Array = NDArray[np.float64]

__all__ = [
    "pack_drives",
    "pack_params",
    "new_state",
    "measurement_size",
    "rotation_error3",
    "tool_rotation",
    "angular_jacobian",
    "platform_ik",
    "stabiliser_step",
    "ensure_loaded",
    "IK_FAILED",
    "LOOK_AT_COINCIDENT",
    "LOOK_AT_VERTICAL",
    "RATE_SINGULAR",
    "NOT_FINITE",
]

# drive table columns
D_N, D_K, D_R, D_B, D_TC, D_VS = range(6)
# parameter vector
(P_KP, P_KD, P_G, P_POINT, P_LOCK, P_RATE_FF, P_TORQUE_FF, P_ITERS, P_TOL, P_TARGET,
 P_QLOCK) = (0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 12)
# state vector: held-target flag, warm-start flag, target (9), warm start (n)
S_HAVE_RD, S_HAVE_Q, S_RD, S_Q = 0, 1, 2, 11
# status codes of stabiliser_step (0: ok)
IK_FAILED = 1
LOOK_AT_COINCIDENT = -1
LOOK_AT_VERTICAL = -2
RATE_SINGULAR = -3
NOT_FINITE = -4


def pack_drives(drives: Any) -> Array:
    """Drive constants of the platform's joints (layout ``D_*``).

    Parameters
    ----------
    drives : sequence
        Joint drives with ``gear_ratio``, ``motor.k``, ``motor.R``, ``friction.b``,
        ``friction.tau_c``, ``friction.v_stribeck``
        (:class:`seamanip.systems.rmp.JointDrive`).

    Returns
    -------
    ndarray, shape (n, 6)
        ``N, k, R, b, tau_c, v_stribeck`` per joint.
    """
    return np.array([[d.gear_ratio, d.motor.k, d.motor.R, d.friction.b, d.friction.tau_c,
                      d.friction.v_stribeck] for d in drives], dtype=float).reshape(-1, 6)


def pack_params(n: int, kp: float, kd: float, gravity: float, point: bool, lock: bool,
                rate_feedforward: bool, torque_feedforward: bool, target_point: Any,
                q_lock: Any, iters: int = 20, tol: float = 1e-12) -> Array:
    """The controller's constants as one float vector (layout ``P_*``).

    Parameters
    ----------
    n : int
        Number of joints.
    kp, kd : float
        PD gains [V/rad], [V s/rad].
    gravity : float
        Gravity of the feed-forward [m/s^2] (0: none).
    point, lock, rate_feedforward, torque_feedforward : bool
        Mode flags of :class:`~seamanip.control.stabilise.CameraStabiliser`.
    target_point : array_like (3,) or None
        World point to look at (NED) [m].
    q_lock : array_like (n,)
        Locked joint angles [rad].
    iters : int
        Newton iterations of the inverse kinematics.
    tol : float
        Its convergence tolerance [rad].

    Returns
    -------
    ndarray, shape (12 + n,)
    """
    p = np.zeros(P_QLOCK + n)
    p[P_KP], p[P_KD], p[P_G] = kp, kd, gravity
    p[P_POINT], p[P_LOCK] = float(point), float(lock)
    p[P_RATE_FF], p[P_TORQUE_FF] = float(rate_feedforward), float(torque_feedforward)
    p[P_ITERS], p[P_TOL] = iters, tol
    if target_point is not None:
        p[P_TARGET:P_TARGET + 3] = np.asarray(target_point, float).reshape(3)
    p[P_QLOCK:] = np.asarray(q_lock, float).reshape(n)
    return p


def new_state(n: int, target_rotation: Any = None) -> Array:
    """A fresh controller state (layout ``S_*``): no warm start, the target if given.

    Parameters
    ----------
    n : int
        Number of joints.
    target_rotation : array_like (3, 3), optional
        World attitude to hold (default: captured at the first sample).

    Returns
    -------
    ndarray, shape (11 + n,)
    """
    s = np.zeros(S_Q + n)
    if target_rotation is not None:
        s[S_HAVE_RD] = 1.0
        s[S_RD:S_RD + 9] = np.asarray(target_rotation, float).reshape(9)
    return s


def measurement_size(n: int) -> int:
    """Length of the measurement vector ``hull_quat, hull_rate, q, qd, camera_position``.

    Parameters
    ----------
    n : int
        Number of joints.

    Returns
    -------
    int
    """
    return 10 + 2 * n


# --------------------------------------------------------------------------- kinematics
@nb.njit(cache=True)
def rotation_error3(Ra: Array, Rb: Array, e: Array) -> None:
    """``e = log(Ra Rb^T)`` as :func:`seamanip.control.stabilise.rotation_error` (3x3).

    Parameters
    ----------
    Ra, Rb : ndarray (3, 3)
        Rotations.
    e : ndarray (3,)
        Filled with the rotation vector (angle in [0, pi]); near ``pi`` the axis from the
        symmetric part, signed as the skew part.

    Returns
    -------
    None
    """
    R = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            R[i, j] = Ra[i, 0] * Rb[j, 0] + Ra[i, 1] * Rb[j, 1] + Ra[i, 2] * Rb[j, 2]
    c = (R[0, 0] + R[1, 1] + R[2, 2] - 1.0) / 2.0
    v0 = 0.5 * (R[2, 1] - R[1, 2])
    v1 = 0.5 * (R[0, 2] - R[2, 0])
    v2 = 0.5 * (R[1, 0] - R[0, 1])
    s = math.sqrt(v0 * v0 + v1 * v1 + v2 * v2)
    ang = math.atan2(s, c)
    k = ang / s if s > 1e-300 else 1.0
    e[0] = v0 * k
    e[1] = v1 * k
    e[2] = v2 * k
    if c < -0.999999 and ang > 3.0:
        # S = (R + R^T) / 2 = c I + (1 - c) a a^T
        A = np.empty((3, 3))
        for i in range(3):
            for j in range(3):
                A[i, j] = (0.5 * (R[i, j] + R[j, i]) - (c if i == j else 0.0)) / (1.0 - c)
        jm = 0
        for i in range(1, 3):
            if A[i, i] > A[jm, jm]:
                jm = i
        r = math.sqrt(A[jm, jm])
        a0, a1, a2 = A[jm, 0] / r, A[jm, 1] / r, A[jm, 2] / r
        na = math.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
        a0, a1, a2 = a0 / na, a1 / na, a2 / na
        if a0 * v0 + a1 * v1 + a2 * v2 < 0.0:
            a0, a1, a2 = -a0, -a1, -a2
        e[0] = a0 * ang
        e[1] = a1 * ang
        e[2] = a2 * ang


@nb.njit(cache=True)
def tool_rotation(cp: Array, R_tool: Array, q: Array, Rl: Array, Rt: Array) -> None:
    """Link and tool rotations in hull axes (``forward_kinematics`` rotations).

    Parameters
    ----------
    cp : ndarray (n, 117)
        Chain table (:func:`seamanip.dynamics.kernels.pack_chain`).
    R_tool : ndarray (3, 3)
        Tool rotation in the last link (``chain.tool[:3, :3]``).
    q : ndarray (n,)
        Joint positions.
    Rl : ndarray (n, 3, 3)
        Filled with the link rotations in hull axes.
    Rt : ndarray (3, 3)
        Filled with the tool rotation in hull axes.

    Returns
    -------
    None
    """
    n = cp.shape[0]
    Rs = np.empty((n, 3, 3))
    ps = np.empty((n, 3))
    dk.joint_poses(cp, q, Rs, ps)
    Rl[0] = Rs[0]
    for i in range(1, n):
        for a in range(3):
            for b in range(3):
                Rl[i, a, b] = (Rl[i - 1, a, 0] * Rs[i, 0, b] + Rl[i - 1, a, 1] * Rs[i, 1, b]
                               + Rl[i - 1, a, 2] * Rs[i, 2, b])
    for a in range(3):
        for b in range(3):
            Rt[a, b] = (Rl[n - 1, a, 0] * R_tool[0, b] + Rl[n - 1, a, 1] * R_tool[1, b]
                        + Rl[n - 1, a, 2] * R_tool[2, b])


@nb.njit(cache=True)
def angular_jacobian(cp: Array, Rl: Array, Jw: Array) -> None:
    """Angular rows of the chain's geometric Jacobian (hull axes) from the link rotations.

    Parameters
    ----------
    cp : ndarray (n, 117)
        Chain table.
    Rl : ndarray (n, 3, 3)
        Link rotations in hull axes (:func:`tool_rotation`).
    Jw : ndarray (3, n)
        Filled with ``J[3:]`` of :func:`seamanip.kinematics.chain.jacobian`.

    Returns
    -------
    None
    """
    for i in range(cp.shape[0]):
        rev = cp[i, dk.C_REV] > 0.5
        for a in range(3):
            if rev:
                Jw[a, i] = (Rl[i, a, 0] * cp[i, dk.C_S + 3] + Rl[i, a, 1] * cp[i, dk.C_S + 4]
                            + Rl[i, a, 2] * cp[i, dk.C_S + 5])
            else:
                Jw[a, i] = 0.0


@nb.njit(cache=True)
def _norm3(e):  # noqa: ANN001, ANN202
    return math.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])


@nb.njit(cache=True)
def platform_ik(cp: Array, R_tool: Array, R_target: Array, q0: Array, iters: int,
                tol: float, q: Array) -> bool:
    """:func:`seamanip.control.stabilise.platform_ik` (same iteration, damping, checks).

    Parameters
    ----------
    cp : ndarray (n, 117)
        Chain table.
    R_target : ndarray (3, 3)
        Tool orientation wanted, hull axes.
    R_tool : ndarray (3, 3)
        Tool rotation in the last link.
    q0 : ndarray (n,)
        Start.
    iters : int
        Newton iterations.
    tol : float
        Convergence on ``|e|`` [rad].
    q : ndarray (n,)
        Filled with the solution.

    Returns
    -------
    bool
        Converged.
    """
    n = cp.shape[0]
    for i in range(n):
        q[i] = q0[i]
    Rl = np.empty((n, 3, 3))
    Rt = np.empty((3, 3))
    Jw = np.empty((3, n))
    A = np.empty((3, 3))
    e = np.empty(3)
    y = np.empty(3)
    for _ in range(iters):
        tool_rotation(cp, R_tool, q, Rl, Rt)
        rotation_error3(R_target, Rt, e)
        if _norm3(e) < tol:
            return True
        angular_jacobian(cp, Rl, Jw)
        for a in range(3):
            for b in range(3):
                s = 0.0
                for k in range(n):
                    s += Jw[a, k] * Jw[b, k]
                A[a, b] = s + (1e-9 if a == b else 0.0)
        dk.lu_solve(A, e, y)  # symmetric positive definite: never singular
        for k in range(n):
            q[k] = q[k] + (Jw[0, k] * y[0] + Jw[1, k] * y[1] + Jw[2, k] * y[2])
    tool_rotation(cp, R_tool, q, Rl, Rt)
    rotation_error3(R_target, Rt, e)
    return _norm3(e) < max(tol, 1e-9)


# --------------------------------------------------------------------------- one sample
@nb.njit(cache=True)
def stabiliser_step(cp: Array, R_tool: Array, dp: Array, par: Array, st: Array, m: Array,
                    out: Array) -> int:
    """One sample of :class:`~seamanip.control.stabilise.CameraStabiliser`.

    Parameters
    ----------
    cp : ndarray (n, 117)
        Chain table of the platform (:func:`seamanip.dynamics.kernels.pack_chain`).
    R_tool : ndarray (3, 3)
        Camera rotation in the last link (``chain.tool[:3, :3]``).
    dp : ndarray (n, 6)
        Drive table (:func:`pack_drives`).
    par : ndarray (12 + n,)
        Constants (:func:`pack_params`).
    st : ndarray (11 + n,)
        State (:func:`new_state`), updated: the held target, the warm start.
    m : ndarray (10 + 2 n,)
        Measurements ``hull_quat (4), hull_rate (3, body) [rad/s], q (n), qd (n),
        camera_position (3, NED) [m]``.
    out : ndarray (3, n)
        Filled with ``V_joint`` [V], ``q_d`` [rad], ``qd_d`` [rad/s].

    Returns
    -------
    int
        0; ``IK_FAILED`` when the inverse kinematics did not converge (the sample is
        still computed, as the reference does); negative on an error
        (``LOOK_AT_COINCIDENT``, ``LOOK_AT_VERTICAL``, ``RATE_SINGULAR``; ``NOT_FINITE``:
        a non-finite or zero ``hull_quat``, a non-finite ``q``, line of sight or IK
        solution; ``out``
        then not written, the caller falls back to the reference code).
    """
    n = cp.shape[0]
    q = m[7:7 + n]
    qd = m[7 + n:7 + 2 * n]
    for i in range(4):
        if not math.isfinite(m[i]):
            return NOT_FINITE
    for i in range(n):
        if not math.isfinite(q[i]):
            return NOT_FINITE
    # hull attitude (fr.quat_to_matrix of the normalised quaternion)
    nq = math.sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2] + m[3] * m[3])
    if not nq > 0.0:
        return NOT_FINITE
    Rh = np.empty((3, 3))
    quat_matrix(m[0:4], Rh)
    qdes = np.empty(n)
    qdd = np.zeros(n)
    code = 0
    if par[P_LOCK] > 0.5:
        for i in range(n):
            qdes[i] = par[P_QLOCK + i]
    else:
        Rd = st[S_RD:S_RD + 9].reshape(3, 3)
        Rl = np.empty((n, 3, 3))
        Rt = np.empty((3, 3))
        if par[P_POINT] > 0.5:
            # look_at_rotation(camera_position, target_point), up = (0, 0, -1)
            d0 = par[P_TARGET] - m[7 + 2 * n]
            d1 = par[P_TARGET + 1] - m[8 + 2 * n]
            d2 = par[P_TARGET + 2] - m[9 + 2 * n]
            dn = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
            if not math.isfinite(dn):
                return NOT_FINITE
            if dn < 1e-9:
                return LOOK_AT_COINCIDENT
            x0, x1, x2 = d0 / dn, d1 / dn, d2 / dn
            ux = -x2  # up . x
            y0, y1, y2 = -ux * x0, -ux * x1, -1.0 - ux * x2
            yn = math.sqrt(y0 * y0 + y1 * y1 + y2 * y2)
            if yn < 1e-9:
                return LOOK_AT_VERTICAL
            y0, y1, y2 = y0 / yn, y1 / yn, y2 / yn
            Rd[0, 0], Rd[1, 0], Rd[2, 0] = x0, x1, x2
            Rd[0, 1], Rd[1, 1], Rd[2, 1] = y0, y1, y2
            Rd[0, 2] = x1 * y2 - x2 * y1
            Rd[1, 2] = x2 * y0 - x0 * y2
            Rd[2, 2] = x0 * y1 - x1 * y0
            st[S_HAVE_RD] = 1.0
        elif st[S_HAVE_RD] < 0.5:
            tool_rotation(cp, R_tool, q, Rl, Rt)
            for a in range(3):
                for b in range(3):
                    Rd[a, b] = Rh[a, 0] * Rt[0, b] + Rh[a, 1] * Rt[1, b] + Rh[a, 2] * Rt[2, b]
            st[S_HAVE_RD] = 1.0
        # target in hull axes: R_h^T R_d
        Rtg = np.empty((3, 3))
        for a in range(3):
            for b in range(3):
                Rtg[a, b] = Rh[0, a] * Rd[0, b] + Rh[1, a] * Rd[1, b] + Rh[2, a] * Rd[2, b]
        q0 = q if st[S_HAVE_Q] < 0.5 else st[S_Q:S_Q + n]
        ok = platform_ik(cp, R_tool, Rtg, q0, int(par[P_ITERS]), par[P_TOL], qdes)
        for i in range(n):
            if not math.isfinite(qdes[i]):  # a NaN target (the reference raises)
                return NOT_FINITE
        if not ok:
            code = IK_FAILED
        if par[P_RATE_FF] > 0.5:
            Jw = np.empty((3, n))
            tool_rotation(cp, R_tool, qdes, Rl, Rt)
            angular_jacobian(cp, Rl, Jw)
            rhs = np.empty(3)
            for a in range(3):
                rhs[a] = -m[4 + a]
            if dk.lu_solve(Jw, rhs, qdd) != 0:
                return RATE_SINGULAR
        for i in range(n):
            st[S_Q + i] = qdes[i]
        st[S_HAVE_Q] = 1.0
    kp, kd = par[P_KP], par[P_KD]
    V = out[0]
    for i in range(n):
        V[i] = kp * (qdes[i] - q[i]) + kd * (qdd[i] - qd[i])
    if par[P_TORQUE_FF] > 0.5:
        tau = np.zeros(n)
        if par[P_G] != 0.0:
            z6 = np.zeros(6)
            zn = np.zeros(n)
            grav = np.zeros(3)
            grav[2] = par[P_G]
            dk.rnea(cp, q, zn, zn, z6, z6, Rh, grav, tau, np.empty(6))
        for i in range(n):
            ti = tau[i] + dp[i, D_B] * qdd[i] + dp[i, D_TC] * math.tanh(qdd[i] / dp[i, D_VS])
            V[i] = V[i] + dp[i, D_R] * ti / (dp[i, D_N] * dp[i, D_K]) \
                + dp[i, D_K] * dp[i, D_N] * qdd[i]
    for i in range(n):
        out[1, i] = qdes[i]
        out[2, i] = qdd[i]
    return code


# --------------------------------------------------------------------------- loading
_LOADED: set[int] = set()


def ensure_loaded(cp: Array, notify: Any = None) -> bool:
    """Compile (or load from numba's on-disk cache) :func:`stabiliser_step` for ``cp``.

    Makes one call on a dummy sample so that the compile (tens of seconds, once per
    installed version and machine) or the cache load (well under a second) happens when
    the controller is built, not inside a timed run; says so first when it will compile.

    Parameters
    ----------
    cp : ndarray (n, 117)
        The chain table the controller will use (its array type selects the compiled
        version).
    notify : callable, optional
        ``notify(message)`` before a compile; default: a line on stderr.

    Returns
    -------
    bool
        True if it compiled (no valid cache entry).
    """
    n = cp.shape[0]
    if n in _LOADED:
        return False
    from seamanip.kernel_cache import announce_compile

    compiling = announce_compile(stabiliser_step, "the camera-stabiliser kernel",
                                 "tens of seconds", notify)
    dp = np.ones((n, 6))
    par = pack_params(n, 1.0, 1.0, 9.81, False, False, True, True, None, np.zeros(n))
    m = np.zeros(measurement_size(n))
    m[0] = 1.0
    stabiliser_step(cp, np.eye(3), dp, par, new_state(n), m, np.empty((3, n)))
    _LOADED.add(n)
    return compiling
