"""Compiled (numba) kernels of the ROV hull: the right-hand side of paper 000's PMP block.

The same model as :func:`seamanip.vehicles.rov.hull_terms` and :func:`~seamanip.vehicles.
rov.rhs` (Fossen 2011 eq. 7.190 with the relative velocity of his §8.3; see
:mod:`seamanip.vehicles.rov`): rigid-body and added-mass Coriolis ``nu x* (M_RB nu) +
nu_r x* (M_A nu_r)``, the current's ``M_A [nu_c_dot; 0]`` term, diagonal linear + quadratic
damping on ``nu_r``, gravity and buoyancy (BGE), the thruster bank
(:func:`seamanip.actuators.kernels.thruster_bank`: DC motors + four-quadrant propellers),
external wrench and point loads given in NED, and locked DOFs (projected to zero; the
vehicle-alone solve :func:`vehicle_rhs` keeps them at zero acceleration). The current
profile (piecewise linear in depth, :mod:`seamanip.hydro.current`) is interpolated inside
the kernel.

Written by hand as ``numba.njit(cache=True)`` loops (no library compiles these terms) so
that a vehicle right-hand side costs about a microsecond instead of the ~60 us of numpy
call overhead of ``hull_terms``; the numpy functions stay the reference and
``tests/vehicles/test_kernels.py`` checks the kernels against them on random states
(paper 000's vehicle and BlueROV2 Heavy, with and without current, locks and dynamic
electrics; relative 1e-12).

Calling convention
------------------
``hp, cp, tp = pack_hull(model)`` once per :class:`~seamanip.vehicles.rov.RovModel`
(cached on the model): ``hp`` a float64 vector (indices ``H_*``: the 6x6 ``M``, ``M_RB``,
``M_A`` and ``Minv`` (inverse of the free-free block, zero rows/columns on locked DOFs)
row-major, ``W, B, rho``, ``r_g``, ``r_b``, damping, lock mask, flags, current direction
and vertical component, tether point), ``cp`` the current profile (2, k) (depths,
speeds), ``tp`` the thruster table of :func:`seamanip.actuators.kernels.pack_thrusters`.
Then

* :func:`hull_terms` ``(hp, cp, tp, x, u, wrench_body, load_points, load_forces_ned, f,
  motor_dot, parts, thr) -> status``: ``f`` (6) the hull's generalised force ``M nu_dot =
  f`` without the rigid inertia (what ``hull_terms(...).f`` is), ``motor_dot`` the motor
  state derivatives, ``parts`` (5, 6) ``tau_thrust, tau_ext, tau_restoring, tau_damping,
  tau_coriolis``, ``thr`` (n, 7) the thruster quantities of ``thruster_bank``;
* :func:`vehicle_rhs` ``(hp, cp, tp, x, u, wrench_body, load_points, load_forces_ned, dx,
  scratch_f, scratch_parts, scratch_thr) -> status``: the whole ``rov.rhs``.

``x`` is the hull state of :func:`seamanip.vehicles.rov.state_layout`. ``status`` is 0, or
``1 + i`` when command ``u[i]`` is not finite or outside [-1, 1] (the kernel does not
raise: the caller names thruster ``i`` in its one-line error).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from numpy.typing import NDArray

from seamanip.actuators.kernels import pack_thrusters, thruster_bank
from seamanip.vehicles.rov import RovModel

Array = NDArray[np.float64]

__all__ = ["pack_hull", "hull_terms", "vehicle_rhs", "rk4_span", "quat_matrix", "current_at"]

# hull vector layout
H_M, H_MRB, H_MA, H_MINV = 0, 36, 72, 108
H_W, H_B, H_RHO = 144, 145, 146
H_RG, H_RB, H_LIN, H_QUAD, H_LOCK = 147, 150, 153, 159, 165
H_DYN, H_QSTAB, H_STILL, H_CDIR, H_CVERT, H_TP = 171, 172, 173, 174, 177, 178
_NH = 181


def pack_hull(model: RovModel) -> tuple[Array, Array, Array]:
    """Parameters of a hull model for the kernels (cached on the model).

    Parameters
    ----------
    model : RovModel
        Vehicle, environment (density, gravity, current), electrics and locks.

    Returns
    -------
    hp : ndarray (181,)
        Hull vector (layout ``H_*``, see the module docstring).
    cp : ndarray (2, k)
        Current profile: depths [m] and speeds [m/s].
    tp : ndarray (n, 22)
        Thruster table (:func:`seamanip.actuators.kernels.pack_thrusters`).
    """
    cached = model.__dict__.get("_nb_hull")
    if cached is not None:
        return cached
    rov, env = model.rov, model.env
    hp = np.zeros(_NH)
    M = rov.M
    hp[H_M:H_M + 36] = M.ravel()
    hp[H_MRB:H_MRB + 36] = rov.M_RB.ravel()
    hp[H_MA:H_MA + 36] = rov.added_mass.ravel()
    locked = [int(k) for k in model.locked_dofs]
    free = [k for k in range(6) if k not in locked]
    Minv = np.zeros((6, 6))
    if free:
        Minv[np.ix_(free, free)] = np.linalg.inv(M[np.ix_(free, free)])
    hp[H_MINV:H_MINV + 36] = Minv.ravel()
    hp[H_W] = rov.mass * env.g
    hp[H_B] = env.rho * env.g * rov.volume
    hp[H_RHO] = env.rho
    hp[H_RG:H_RG + 3] = rov.r_g
    hp[H_RB:H_RB + 3] = rov.r_b
    hp[H_LIN:H_LIN + 6] = rov.drag.linear
    hp[H_QUAD:H_QUAD + 6] = rov.drag.quadratic
    for k in locked:
        hp[H_LOCK + k] = 1.0
    hp[H_DYN] = 1.0 if model.electrical == "dynamic" else 0.0
    hp[H_QSTAB] = model.quat_stabilise
    cur = env.current
    hp[H_STILL] = 1.0 if cur.is_zero else 0.0
    a = np.deg2rad(cur.direction_deg)
    hp[H_CDIR:H_CDIR + 3] = [np.cos(a), np.sin(a), 0.0]
    hp[H_CVERT] = cur.vertical
    hp[H_TP:H_TP + 3] = rov.tether_point
    cp = np.ascontiguousarray(np.array([cur.depths, cur.speeds], dtype=float))
    tp = pack_thrusters(rov.thrusters) if rov.thrusters else np.zeros((0, 22))
    for arr in (hp, cp, tp):
        arr.flags.writeable = False
    out = (hp, cp, tp)
    object.__setattr__(model, "_nb_hull", out)
    return out


@nb.njit(cache=True)
def quat_matrix(qt: Array, R: Array) -> None:
    """Body-to-NED rotation of a quaternion, normalised inside (``frames.quat_to_matrix``).

    Parameters
    ----------
    qt : ndarray (4,)
        Scalar-first quaternion.
    R : ndarray (3, 3)
        Filled with the rotation matrix.

    Returns
    -------
    None
    """
    nq = math.sqrt(qt[0] * qt[0] + qt[1] * qt[1] + qt[2] * qt[2] + qt[3] * qt[3])
    w, x, y, z = qt[0] / nq, qt[1] / nq, qt[2] / nq, qt[3] / nq
    R[0, 0] = 1 - 2 * (y * y + z * z)
    R[0, 1] = 2 * (x * y - w * z)
    R[0, 2] = 2 * (x * z + w * y)
    R[1, 0] = 2 * (x * y + w * z)
    R[1, 1] = 1 - 2 * (x * x + z * z)
    R[1, 2] = 2 * (y * z - w * x)
    R[2, 0] = 2 * (x * z - w * y)
    R[2, 1] = 2 * (y * z + w * x)
    R[2, 2] = 1 - 2 * (x * x + y * y)


@nb.njit(cache=True)
def current_at(hp: Array, cp: Array, z: float, vc: Array, dvc: Array) -> None:
    """Current velocity and its depth gradient in NED at depth ``z``.

    As :func:`seamanip.hydro.current.current_velocity_ned` (linear interpolation, held
    beyond the ends) and :func:`~seamanip.hydro.current.current_velocity_gradient_z`
    (piecewise constant, zero outside the profile).

    Parameters
    ----------
    hp : ndarray
        Hull vector (direction and vertical component of the current).
    cp : ndarray (2, k)
        Depths and speeds.
    z : float
        Depth [m] (NED, down).
    vc, dvc : ndarray (3,)
        Filled with ``V_c`` [m/s] and ``dV_c/dz`` [1/s].

    Returns
    -------
    None
    """
    sp, g = _current(hp, cp, z)
    for a in range(3):
        vc[a] = sp * hp[H_CDIR + a]
        dvc[a] = g * hp[H_CDIR + a]
    vc[2] += hp[H_CVERT]


@nb.njit(cache=True)
def _current(hp, cp, z):  # noqa: ANN001, ANN202
    """Current speed and its depth gradient at depth ``z`` (scalars of :func:`current_at`)."""
    k = cp.shape[1]
    zs = cp[0]
    ss = cp[1]
    if z <= zs[0]:
        sp = ss[0]
    elif z >= zs[k - 1]:
        sp = ss[k - 1]
    else:
        j = 0
        while zs[j + 1] <= z:
            j += 1
        sp = (ss[j + 1] - ss[j]) / (zs[j + 1] - zs[j]) * (z - zs[j]) + ss[j]
    g = 0.0
    if k >= 2 and z >= zs[0] and z < zs[k - 1]:
        j = 0
        while j < k - 2 and zs[j + 1] <= z:
            j += 1
        g = (ss[j + 1] - ss[j]) / (zs[j + 1] - zs[j])
    return sp, g


@nb.njit(cache=True)
def _cross_term(hp, o, u, vv, w, p, q, r, out, sign):  # noqa: ANN001, ANN202
    """``out += sign * v x* (M v)`` with ``M`` the 6x6 at ``hp[o:o+36]``, ``v`` as scalars."""
    ph = (hp[o] * u + hp[o + 1] * vv + hp[o + 2] * w + hp[o + 3] * p + hp[o + 4] * q
          + hp[o + 5] * r)
    o += 6
    py = (hp[o] * u + hp[o + 1] * vv + hp[o + 2] * w + hp[o + 3] * p + hp[o + 4] * q
          + hp[o + 5] * r)
    o += 6
    pz = (hp[o] * u + hp[o + 1] * vv + hp[o + 2] * w + hp[o + 3] * p + hp[o + 4] * q
          + hp[o + 5] * r)
    o += 6
    hx = (hp[o] * u + hp[o + 1] * vv + hp[o + 2] * w + hp[o + 3] * p + hp[o + 4] * q
          + hp[o + 5] * r)
    o += 6
    hy = (hp[o] * u + hp[o + 1] * vv + hp[o + 2] * w + hp[o + 3] * p + hp[o + 4] * q
          + hp[o + 5] * r)
    o += 6
    hz = (hp[o] * u + hp[o + 1] * vv + hp[o + 2] * w + hp[o + 3] * p + hp[o + 4] * q
          + hp[o + 5] * r)
    px = ph
    out[0] += sign * (q * pz - r * py)
    out[1] += sign * (r * px - p * pz)
    out[2] += sign * (p * py - q * px)
    out[3] += sign * ((vv * pz - w * py) + (q * hz - r * hy))
    out[4] += sign * ((w * px - u * pz) + (r * hx - p * hz))
    out[5] += sign * ((u * py - vv * px) + (p * hy - q * hx))


@nb.njit(cache=True)
def hull_terms(hp: Array, cp: Array, tp: Array, x: Array, u: Array, wrench_body: Array,
               load_points: Array, load_forces_ned: Array, f: Array, motor_dot: Array,
               parts: Array, thr: Array) -> int:
    """The hull's generalised force ``f`` and motor derivatives (``rov.hull_terms``).

    Parameters
    ----------
    hp, cp, tp : ndarray
        Packed hull (:func:`pack_hull`).
    x : ndarray
        Hull state ``[p (3), quaternion (4), nu (6), omega (n), current (n, dynamic only)]``
        (longer arrays are fine: only these entries are read).
    u : ndarray (n,)
        Thruster commands in [-1, 1].
    wrench_body : ndarray (6,)
        External wrench about the body origin, body axes.
    load_points : ndarray (k, 3)
        Body points of the point loads [m].
    load_forces_ned : ndarray (k, 3)
        The point forces in NED [N].
    f : ndarray (6,)
        Filled with ``tau_thrust + tau_ext + tau_restoring + tau_damping + tau_coriolis``.
    motor_dot : ndarray (n or 2n,)
        Filled with ``d omega/dt`` (then ``di/dt`` with dynamic electrics).
    parts : ndarray (5, 6)
        Filled with the five parts of ``f`` in that order.
    thr : ndarray (n, 7)
        Filled with the thruster quantities (:func:`~seamanip.actuators.kernels.
        thruster_bank`).

    Returns
    -------
    int
        0, or ``1 + i`` if ``u[i]`` is not finite or outside [-1, 1] (nothing computed).

    Notes
    -----
    Allocates nothing: the rotation, twist, relative velocity and current terms are scalar
    locals; the thruster bank reads ``nu_r`` from ``parts[3]`` before the damping overwrites
    that row.
    """
    n = tp.shape[0]
    for i in range(n):
        if not (abs(u[i]) <= 1.0):
            return 1 + i
    # rotation (quat_matrix) and twist as scalars: no temporaries
    nq = math.sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6])
    qw, qx, qy, qz = x[3] / nq, x[4] / nq, x[5] / nq, x[6] / nq
    R00 = 1 - 2 * (qy * qy + qz * qz)
    R01 = 2 * (qx * qy - qw * qz)
    R02 = 2 * (qx * qz + qw * qy)
    R10 = 2 * (qx * qy + qw * qz)
    R11 = 1 - 2 * (qx * qx + qz * qz)
    R12 = 2 * (qy * qz - qw * qx)
    R20 = 2 * (qx * qz - qw * qy)
    R21 = 2 * (qy * qz + qw * qx)
    R22 = 1 - 2 * (qx * qx + qy * qy)
    n0 = 0.0 if hp[H_LOCK] > 0.5 else x[7]
    n1 = 0.0 if hp[H_LOCK + 1] > 0.5 else x[8]
    n2 = 0.0 if hp[H_LOCK + 2] > 0.5 else x[9]
    n3 = 0.0 if hp[H_LOCK + 3] > 0.5 else x[10]
    n4 = 0.0 if hp[H_LOCK + 4] > 0.5 else x[11]
    n5 = 0.0 if hp[H_LOCK + 5] > 0.5 else x[12]
    r0, r1, r2 = n0, n1, n2  # nu_r = nu - [R^T V_c; 0]
    still = hp[H_STILL] > 0.5
    c0 = c1 = c2 = 0.0  # nu_c_dot
    if not still:
        spd, grd = _current(hp, cp, x[2])
        vx = spd * hp[H_CDIR]
        vy = spd * hp[H_CDIR + 1]
        vz = spd * hp[H_CDIR + 2] + hp[H_CVERT]
        b0 = R00 * vx + R10 * vy + R20 * vz
        b1 = R01 * vx + R11 * vy + R21 * vz
        b2 = R02 * vx + R12 * vy + R22 * vz
        r0 -= b0
        r1 -= b1
        r2 -= b2
        z_dot = R20 * n0 + R21 * n1 + R22 * n2
        dx_ = grd * hp[H_CDIR] * z_dot
        dy_ = grd * hp[H_CDIR + 1] * z_dot
        dz_ = grd * hp[H_CDIR + 2] * z_dot
        c0 = -(n4 * b2 - n5 * b1) + (R00 * dx_ + R10 * dy_ + R20 * dz_)
        c1 = -(n5 * b0 - n3 * b2) + (R01 * dx_ + R11 * dy_ + R21 * dz_)
        c2 = -(n3 * b1 - n4 * b0) + (R02 * dx_ + R12 * dy_ + R22 * dz_)
    for k in range(5):
        for a in range(6):
            parts[k, a] = 0.0
    dyn = hp[H_DYN] > 0.5
    # nu_r into the damping row: the thruster bank's input, then damped in place
    nr = parts[3]
    nr[0], nr[1], nr[2], nr[3], nr[4], nr[5] = r0, r1, r2, n3, n4, n5
    if n:
        thruster_bank(tp, hp[H_RHO], nr, x[13:13 + n], u, x[13 + n:13 + 2 * n] if dyn
                      else x[13:13 + n], dyn, thr, parts[0])
        for i in range(n):
            motor_dot[i] = thr[i, 5]
            if dyn:
                motor_dot[n + i] = thr[i, 6]
    # external loads
    te = parts[1]
    for a in range(6):
        te[a] = wrench_body[a]
    for j in range(load_points.shape[0]):
        Fx, Fy, Fz = load_forces_ned[j, 0], load_forces_ned[j, 1], load_forces_ned[j, 2]
        fb0 = Fx * R00 + Fy * R10 + Fz * R20
        fb1 = Fx * R01 + Fy * R11 + Fz * R21
        fb2 = Fx * R02 + Fy * R12 + Fz * R22
        rx, ry, rz = load_points[j, 0], load_points[j, 1], load_points[j, 2]
        te[0] += fb0
        te[1] += fb1
        te[2] += fb2
        te[3] += ry * fb2 - rz * fb1
        te[4] += rz * fb0 - rx * fb2
        te[5] += rx * fb1 - ry * fb0
    # restoring
    W, B = hp[H_W], hp[H_B]
    if W != 0.0 or B != 0.0:
        d0, d1, d2 = R20, R21, R22
        gx, gy, gz = hp[H_RG], hp[H_RG + 1], hp[H_RG + 2]
        bx, by, bz = hp[H_RB], hp[H_RB + 1], hp[H_RB + 2]
        tg = parts[2]
        tg[0] = (W - B) * d0
        tg[1] = (W - B) * d1
        tg[2] = (W - B) * d2
        tg[3] = W * (gy * d2 - gz * d1) - B * (by * d2 - bz * d1)
        tg[4] = W * (gz * d0 - gx * d2) - B * (bz * d0 - bx * d2)
        tg[5] = W * (gx * d1 - gy * d0) - B * (bx * d1 - by * d0)
    # damping
    for a in range(6):
        ra = nr[a]
        nr[a] = -(hp[H_LIN + a] + hp[H_QUAD + a] * abs(ra)) * ra
    # Coriolis (rigid on nu, added mass on nu_r) and the current's added-mass term
    _cross_term(hp, H_MRB, n0, n1, n2, n3, n4, n5, parts[4], -1.0)
    _cross_term(hp, H_MA, r0, r1, r2, n3, n4, n5, parts[4], -1.0)
    if not still:
        for a in range(6):
            parts[4, a] += (hp[H_MA + 6 * a] * c0 + hp[H_MA + 6 * a + 1] * c1
                            + hp[H_MA + 6 * a + 2] * c2)
    for a in range(6):
        f[a] = parts[0, a] + parts[1, a] + parts[2, a] + parts[3, a] + parts[4, a]
    return 0


@nb.njit(cache=True)
def vehicle_rhs(hp: Array, cp: Array, tp: Array, x: Array, u: Array, wrench_body: Array,
                load_points: Array, load_forces_ned: Array, dx: Array, scratch_f: Array,
                scratch_parts: Array, scratch_thr: Array) -> int:
    """State derivative of the vehicle alone (``rov.rhs``), locked DOFs held.

    Parameters
    ----------
    hp, cp, tp : ndarray
        Packed hull (:func:`pack_hull`).
    x : ndarray
        Hull state.
    u : ndarray (n,)
        Thruster commands.
    wrench_body : ndarray (6,)
        External wrench, body axes about the origin.
    load_points, load_forces_ned : ndarray (k, 3)
        Point loads (body points, NED forces).
    dx : ndarray
        Filled with ``[p_dot, q_dot, nu_dot, motor_dot]`` (size of ``x``).
    scratch_f, scratch_parts, scratch_thr : ndarray (6,), (5, 6), (n, 7)
        Work space (left holding the :func:`hull_terms` outputs).

    Returns
    -------
    int
        Status of :func:`hull_terms`.
    """
    nm = x.size - 13
    st = hull_terms(hp, cp, tp, x, u, wrench_body, load_points, load_forces_ned, scratch_f,
                    dx[13:13 + nm], scratch_parts, scratch_thr)
    if st != 0:
        return st
    nu = np.empty(6)
    for a in range(6):
        nu[a] = 0.0 if hp[H_LOCK + a] > 0.5 else x[7 + a]
    R = np.empty((3, 3))
    quat_matrix(x[3:7], R)
    for a in range(3):
        dx[a] = R[a, 0] * nu[0] + R[a, 1] * nu[1] + R[a, 2] * nu[2]
    q0, q1, q2, q3 = x[3], x[4], x[5], x[6]
    wx, wy, wz = nu[3], nu[4], nu[5]
    dx[3] = 0.5 * -(q1 * wx + q2 * wy + q3 * wz)
    dx[4] = 0.5 * (q0 * wx + (q2 * wz - q3 * wy))
    dx[5] = 0.5 * (q0 * wy + (q3 * wx - q1 * wz))
    dx[6] = 0.5 * (q0 * wz + (q1 * wy - q2 * wx))
    ks = hp[H_QSTAB]
    if ks != 0.0:
        c = ks * (1.0 - (q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3))
        for a in range(4):
            dx[3 + a] += c * x[3 + a]
    for a in range(6):
        s = 0.0
        for b in range(6):
            s += hp[H_MINV + 6 * a + b] * scratch_f[b]
        dx[7 + a] = s
    return 0


@nb.njit(cache=True)
def rk4_span(hp: Array, cp: Array, tp: Array, x0: Array, n_steps: int, H: float,
             per_out: int, u: Array, X_out: Array) -> tuple[int, int]:
    """``n_steps`` classical RK4 steps of :func:`vehicle_rhs` with the commands held.

    The run loop's fixed mode for the vehicle alone (one RK4 step of ``rov.rhs`` per step,
    then the quaternion normalised), in one compiled call.

    Parameters
    ----------
    hp, cp, tp : ndarray
        Packed hull (:func:`pack_hull`).
    x0 : ndarray
        Hull state at the first step.
    n_steps : int
        Steps.
    H : float
        Step [s].
    per_out : int
        Store the state every ``per_out`` steps.
    u : ndarray (n,)
        Thruster commands (held).
    X_out : ndarray (n_steps // per_out, size)
        Filled with the states after steps ``per_out, 2 per_out, ...``.

    Returns
    -------
    status : int
        0, or the first non-zero status of :func:`hull_terms`.
    steps : int
        Steps completed.
    """
    m = x0.size
    x = x0.copy()
    xs = np.empty(m)
    k1, k2, k3, k4 = np.empty(m), np.empty(m), np.empty(m), np.empty(m)
    z6 = np.zeros(6)
    z3 = np.zeros((0, 3))
    sf = np.empty(6)
    sp = np.empty((5, 6))
    st_ = np.empty((tp.shape[0], 7))
    n_out = 0
    for step in range(n_steps):
        st = vehicle_rhs(hp, cp, tp, x, u, z6, z3, z3, k1, sf, sp, st_)
        if st != 0:
            return st, step
        for a in range(m):
            xs[a] = x[a] + 0.5 * H * k1[a]
        st = vehicle_rhs(hp, cp, tp, xs, u, z6, z3, z3, k2, sf, sp, st_)
        if st != 0:
            return st, step
        for a in range(m):
            xs[a] = x[a] + 0.5 * H * k2[a]
        st = vehicle_rhs(hp, cp, tp, xs, u, z6, z3, z3, k3, sf, sp, st_)
        if st != 0:
            return st, step
        for a in range(m):
            xs[a] = x[a] + H * k3[a]
        st = vehicle_rhs(hp, cp, tp, xs, u, z6, z3, z3, k4, sf, sp, st_)
        if st != 0:
            return st, step
        for a in range(m):
            x[a] = x[a] + (H / 6.0) * (k1[a] + 2.0 * k2[a] + 2.0 * k3[a] + k4[a])
        nq = math.sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6])
        for a in range(3, 7):
            x[a] = x[a] / nq
        if (step + 1) % per_out == 0 and n_out < X_out.shape[0]:
            for a in range(m):
                X_out[n_out, a] = x[a]
            n_out += 1
    return 0, n_steps
