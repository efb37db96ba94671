"""Recursive Newton-Euler inverse dynamics on a moving base (issue 2, "Dynamics").

Paper 000 (its RMP block) computes the manipulator torques and the wrench on the
vehicle "by the Newton-Euler recursive method"; paper 001's Lagrange-Euler torques
(its Tables 4-5) are the same quantity in closed form. This module is the numeric
recursion both use (Featherstone 2008, "Rigid Body Dynamics Algorithms", Table 5.1, with
the base's motion as the root's velocity and acceleration), vectorised over a leading
time axis: the loop runs over links, every operation acts on all samples at once, so a
30 001-sample trajectory is one call (processed internally in cache-sized chunks).

Definitions (all spatial vectors [linear; angular], SI)
-------------------------------------------------------
``base_twist`` (..., 6)
    Body velocity ``nu = [u, v, w, p, q, r]`` of the base frame ``B`` relative to the
    (inertial) world: the velocity of B's origin and B's angular velocity, both in B axes.
``base_accel`` (..., 6)
    Fossen's ``nu_dot``: the time derivative of the components of ``nu``. This equals
    Featherstone's spatial acceleration expressed in B and Pinocchio's free-flyer
    acceleration ``a``. It is **not** the classical acceleration of B's origin: that is
    ``R^T p_ddot = nu_dot_lin + omega x v`` (see :func:`origin_acceleration`). Use
    :func:`base_motion_from_world` / :func:`base_motion_from_samples` to obtain
    ``(R, nu, nu_dot)`` from world-frame position and ZYX attitude time series (e.g. a
    ship's motion ``X(t)``).
gravity
    Either ``gravity`` (world axes, default NED ``[0, 0, +9.81]``) with the base attitude
    ``base_rotation`` (body-to-world ``R``, identity if omitted), or ``gravity_base``
    directly in B axes. Gravity acts on the rigid inertia of each link only (never on
    added mass): for chains without added mass it is the usual fictitious base
    acceleration ``-[g; 0]``, otherwise it is applied as a body force on the rigid part.
``f_ext`` (..., n, 6)
    Wrench applied **to** link ``i`` by its environment, in link-``i`` axes about the
    link-frame origin.

Added mass enters exactly: the inertia of each link is the general symmetric 6x6
``I = I_rigid + M_A``, so the link equation is
``f_i = I a_i + v_i x* I v_i - I_rigid [g_i; 0] - f_ext_i``. Its added-mass part is the
Kirchhoff wrench ``-(M_A a + v x* M_A v)`` (fluid at rest in the world) reacting on the
link; nothing is lagged or dropped.

Outputs
-------
``tau`` (..., n)
    Joint forces/torques ``S_i^T f_i`` that produce the motion.
``base_wrench`` (..., 6)
    Wrench exerted **by the chain on the base**, in B axes about B's origin: minus the
    wrench the base transmits through joint 1. It contains the actuator reaction, the
    links' weight and inertial loads; add it to the vehicle's equation of motion.

Written by hand (Pinocchio exists, and is the test oracle) because Pinocchio's inertia
type cannot hold a 6x6 added-mass matrix and a Python loop over 30 001 Pinocchio calls
is slower than one vectorised pass (``benchmarks/bench_rnea.py``: about 2.5x). A single
sample (an ODE right-hand side) takes a lighter path with whole 6x6 transforms. This
numpy recursion is the reference; :func:`rnea` by default hands calls of
:data:`COMPILED_MIN_SAMPLES` samples or more to the compiled kernel
:func:`seamanip.dynamics.kernels.rnea_batch` (the same recursion in the same joint frames,
one sample at a time; about 7x Pinocchio's loop on that benchmark).
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seamanip import frames as fr
from seamanip.multibody.joints import transform_coefficients
from seamanip.multibody.model import Chain

Array = NDArray[np.float64]

#: Default world gravity: NED, +9.81 m/s^2 along world z (down).
GRAVITY_NED: Array = np.array([0.0, 0.0, fr.G_PAPERS])
GRAVITY_NED.setflags(write=False)


# ---------------------------------------------------------------------------------------
# Pre-computed per-chain constants
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class _JointData:
    """Constants of joint ``i`` for the recursions (built once per chain, cached).

    Frames: ``J_i`` is joint ``i``'s frame before its motion, ``J'_i`` after it (the joint
    moves about / along the ``axis`` of both), and the link frame is
    ``L_i = J'_i A_post,i``. Joint 1's ``J`` includes the chain's fixed base transform.
    """

    revolute: bool
    axis: int  # k: the joint moves about / along e_k of J_i
    qoff: float  # offset added to q (DH theta folded in for standard revolute joints)
    # parent-to-link pose R = C0 + c C1 + s C2 (c, s of q + qoff), p = p0 + c p1 + s p2
    # (prismatic: R = C0, p = p0 + (q + qoff) p1), used by the CRBA and link_twists
    CT: Array  # (3, 9) [C0 C1 C2]
    p0: Array  # (3,)
    p1: Array
    p2: Array
    S: Array  # (6,) motion subspace in link coordinates
    I: Array  # (6, 6) total (rigid + added) inertia, link coordinates
    # joint-frame form used by the fast RNEA
    Tc: Array  # (4, 4) pose of J_i in J'_{i-1} (joint 1: in the base), constant
    Xc: Array  # (6, 6) motion transform J'_{i-1} (or base) -> J_i, constant
    XcT: Array  # its transpose: force transform J_i -> J'_{i-1}
    IJ: Array  # (6, 6) total inertia in J'_i coordinates
    IrgJ: Array  # (6, 3) rigid-inertia columns acting on gravity, J'_i coordinates
    XfJ: Array  # (6, 6) force transform L_i -> J'_i (external wrenches)
    # single-sample path: X(q) = E0 + c E1 + s E2 (revolute) / E0 + q E1 (prismatic) is the
    # whole motion transform J'_{i-1} -> J'_i; K = -crm(S) gives v x S = K v; Gam the
    # quadratic form v x* I v = Gam (v (x) v)
    E0: Array
    E1: Array
    E2: Array
    K: Array
    Gam: Array


@dataclass(frozen=True, eq=False)
class _ChainData:
    joints: tuple[_JointData, ...]
    has_added_mass: bool
    qoffs: Array  # (n,) joint-variable offsets


_CACHE: weakref.WeakKeyDictionary[Chain, _ChainData] = weakref.WeakKeyDictionary()


def _chain_data(chain: Chain) -> _ChainData:
    cd = _CACHE.get(chain)
    if cd is not None:
        return cd
    out = []
    prev_post = chain.base
    for i, (jt, lk) in enumerate(zip(chain.joints, chain.links, strict=True)):
        # a constant rotation of pre about the joint axis (standard DH's Rz(theta)) comes
        # folded into the angle offset
        f, qoff = jt.recursion_factors
        k = f.axis
        Tpre, Tpost = np.array(f.pre), np.array(f.post)
        if i == 0:  # fold the fixed base transform into joint 1
            Tpre = chain.base @ Tpre
        Rpost, ppost = Tpost[:3, :3], Tpost[:3, 3]
        e = np.zeros(3)
        e[k] = 1.0
        C0, C1, C2, p0, p1, p2 = transform_coefficients(Tpre, k, Tpost, jt.is_revolute)
        # constant transform J'_{i-1} -> J_i and its spatial forms
        Tc = (prev_post if i > 0 else np.eye(4)) @ Tpre
        prev_post = Tpost
        Rc, pc = Tc[:3, :3], Tc[:3, 3]
        Xc = np.zeros((6, 6))
        Xc[:3, :3] = Rc.T
        Xc[:3, 3:] = -Rc.T @ fr.skew(pc)
        Xc[3:, 3:] = Rc.T
        XfJ = fr.force_transform(Rpost, ppost)
        IJ = XfJ @ lk.spatial_inertia() @ XfJ.T
        IJ = 0.5 * (IJ + IJ.T)
        IrJ = XfJ @ lk.rigid_inertia() @ XfJ.T
        if jt.is_revolute:
            P6 = np.kron(np.eye(2), np.outer(e, e))
            W6 = np.kron(np.eye(2), fr.skew(e))
            E0, E1, E2 = P6 @ Xc, (np.eye(6) - P6) @ Xc, -W6 @ Xc  # Rot^T = P + cQ - sW
            Sj = np.r_[np.zeros(3), e]
        else:
            D6 = np.zeros((6, 6))
            D6[:3, 3:] = -fr.skew(e)  # v_lin' = v_lin - q e x w
            E0, E1, E2 = Xc, D6 @ Xc, np.zeros((6, 6))
            Sj = np.r_[e, np.zeros(3)]
        E6 = np.eye(6)
        Gam = np.empty((6, 36))
        for b in range(6):
            for c_ in range(6):
                Gam[:, 6 * b + c_] = fr.force_cross(E6[b]) @ IJ @ E6[c_]
        out.append(
            _JointData(
                revolute=jt.is_revolute,
                axis=k,
                qoff=qoff,
                CT=np.hstack([C0, C1, C2]),
                p0=p0,
                p1=p1,
                p2=p2,
                S=np.array(jt.motion_subspace),
                I=lk.spatial_inertia(),
                Tc=Tc,
                Xc=Xc,
                XcT=np.ascontiguousarray(Xc.T),
                IJ=IJ,
                IrgJ=np.ascontiguousarray(IrJ[:, :3]),
                XfJ=XfJ,
                E0=E0,
                E1=E1,
                E2=E2,
                K=-fr.motion_cross(Sj),
                Gam=Gam,
            )
        )
    cd = _ChainData(tuple(out), chain.has_added_mass, np.array([j.qoff for j in out]))
    _CACHE[chain] = cd
    return cd


def _joint_pose(jd: _JointData, qi: Array) -> tuple[Array, Array]:
    """Parent-to-link rotation (N, 3, 3) and position (N, 3) of one joint."""
    qv = qi + jd.qoff
    CT = jd.CT
    if jd.revolute:
        c = np.cos(qv)[:, None, None]
        s = np.sin(qv)[:, None, None]
        R = CT[:, :3] + c * CT[:, 3:6] + s * CT[:, 6:]
        p = jd.p0 + c[:, 0] * jd.p1 + s[:, 0] * jd.p2
    else:
        R = np.broadcast_to(CT[:, :3], (qi.shape[0], 3, 3))
        p = jd.p0 + qv[:, None] * jd.p1
    return R, p


# ---------------------------------------------------------------------------------------
# Vectorised helpers. Public-facing helpers take rows (..., 3); the recursion itself works
# component-major: a 3-vector series is (3, N), a spatial vector series (6, N), so every
# component is a contiguous length-N array.
# ---------------------------------------------------------------------------------------
def _cross(a: Array, b: Array) -> Array:
    """Cross product of (..., 3) rows."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[..., 0] = a1 * b2 - a2 * b1
    out[..., 1] = a2 * b0 - a0 * b2
    out[..., 2] = a0 * b1 - a1 * b0
    return out


def _ccross(a: Array, b: Array) -> Array:
    """Cross product of component-major (3, N) arrays."""
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    np.multiply(a[1], b[2], out=out[0])
    out[0] -= a[2] * b[1]
    np.multiply(a[2], b[0], out=out[1])
    out[1] -= a[0] * b[2]
    np.multiply(a[0], b[1], out=out[2])
    out[2] -= a[1] * b[0]
    return out


def _ccross3(a: Array, b: Array) -> Array:
    """``a x b_m`` for a (3, N) and stacked b (m, 3, N)."""
    out = np.empty(b.shape)
    np.multiply(a[1], b[:, 2], out=out[:, 0])
    out[:, 0] -= a[2] * b[:, 1]
    np.multiply(a[2], b[:, 0], out=out[:, 1])
    out[:, 1] -= a[0] * b[:, 2]
    np.multiply(a[0], b[:, 1], out=out[:, 2])
    out[:, 2] -= a[1] * b[:, 0]
    return out


def _crf(v: Array, f: Array) -> Array:
    """Spatial force cross product ``v x* f`` for (N, 6) rows."""
    out = np.empty_like(f)
    w = v[:, 3:]
    out[:, :3] = _cross(w, f[:, :3])
    out[:, 3:] = _cross(w, f[:, 3:]) + _cross(v[:, :3], f[:, :3])
    return out


_CHUNK = 4096  # samples per pass: keeps the working set in cache (about 3x faster)


def _rnea_flat(
    cd: _ChainData,
    q: Array,
    qd: Array | None,
    qdd: Array | None,
    v0: Array | None,
    a0: Array | None,
    g0: Array | None,
    fext: Array | None,
) -> tuple[Array, Array]:
    """Core recursion on flattened (N, .) arrays; ``None`` means zero.

    Returns ``tau`` (N, n) and the wrench ``f_B`` (N, 6) the base transmits to link 1,
    in base axes about the base origin. Long series are processed in chunks.
    """
    N = q.shape[0]
    if N == 1:
        return _rnea_one(cd, q, qd, qdd, v0, a0, g0, fext)
    if N <= 2 * _CHUNK:
        return _rnea_chunk(cd, q, qd, qdd, v0, a0, g0, fext)
    tau = np.empty(q.shape)
    fB = np.empty((N, 6))
    for k in range(0, N, _CHUNK):
        sl = slice(k, min(k + _CHUNK, N))

        def cut(x: Array | None, sl: slice = sl) -> Array | None:
            return None if x is None else x[sl]

        tau[sl], fB[sl] = _rnea_chunk(
            cd, q[sl], cut(qd), cut(qdd), cut(v0), cut(a0), cut(g0), cut(fext)
        )
    return tau, fB


def _rnea_one(
    cd: _ChainData,
    q: Array,
    qd: Array | None,
    qdd: Array | None,
    v0: Array | None,
    a0: Array | None,
    g0: Array | None,
    fext: Array | None,
) -> tuple[Array, Array]:
    """The recursion for a single sample (ODE right-hand sides).

    Same frames and formulas as :func:`_rnea_chunk`, with whole 6x6 transforms and the
    quadratic form for ``v x* I v``: fewer Python-level calls.
    """
    n = q.shape[1]
    qv = q[0] + cd.qoffs
    cq, sq = np.cos(qv), np.sin(qv)
    moving = v0 is not None or qd is not None
    g_col = g0 is not None and cd.has_added_mass
    m = 2 + int(g_col)
    VA = np.zeros((6, m))  # columns: v, a, (g)
    if v0 is not None:
        VA[:, 0] = v0[0]
    if a0 is not None:
        VA[:, 1] = a0[0]
    if g0 is not None:
        if g_col:
            VA[:3, 2] = g0[0]
        else:
            VA[:3, 1] -= g0[0]
    Xs = []
    forces = []
    for i, jd in enumerate(cd.joints):
        if jd.revolute:
            X = jd.E0 + cq[i] * jd.E1 + sq[i] * jd.E2
            ax = 3 + jd.axis
        else:
            X = jd.E0 + qv[i] * jd.E1
            ax = jd.axis
        Xs.append(X)
        VA = X @ VA
        if qd is not None:
            VA[ax, 0] += qd[0, i]
            VA[:, 1] += qd[0, i] * (jd.K @ VA[:, 0])
        if qdd is not None:
            VA[ax, 1] += qdd[0, i]
        f = jd.IJ @ VA[:, 1]
        if moving:
            v = VA[:, 0]
            f += jd.Gam @ np.outer(v, v).ravel()
        if g_col:
            f -= jd.IrgJ @ VA[:3, 2]
        if fext is not None:
            f -= jd.XfJ @ fext[0, i]
        forces.append(f)
    tau = np.empty((1, n))
    fc = None
    for i in range(n - 1, -1, -1):
        jd = cd.joints[i]
        f = forces[i] if fc is None else forces[i] + fc
        tau[0, i] = f[3 + jd.axis] if jd.revolute else f[jd.axis]
        fc = Xs[i].T @ f
    assert fc is not None
    return tau, fc[None, :]


def _rnea_chunk(
    cd: _ChainData,
    q: Array,
    qd: Array | None,
    qdd: Array | None,
    v0: Array | None,
    a0: Array | None,
    g0: Array | None,
    fext: Array | None,
) -> tuple[Array, Array]:
    """One pass of the recursion (see :func:`_rnea_flat`), in joint frames.

    Quantities of link ``i`` are kept in frame ``J'_i`` (its joint frame after the joint
    motion), where the motion subspace is a unit vector; the link inertias are transformed
    there once (``_ChainData``). Between frames: one constant 6x6 product (BLAS) on the
    stacked velocity / acceleration / gravity series, then an elementary rotation about
    (or translation along) the joint axis, which touches four rows only.
    """
    N, n = q.shape
    qT = q.T
    moving = v0 is not None or qd is not None
    # Without added mass, gravity is the classical fictitious base acceleration -[g; 0]
    # (exact: every link then sees I (a - [g; 0]) = I a - I_rigid [g; 0]); with added
    # mass it must act on the rigid part only and is carried as its own column.
    g_col = g0 is not None and cd.has_added_mass
    iv = 0 if moving else -1
    ia = 1 if moving else 0
    ig = ia + 1 if g_col else -1
    m = ia + 1 + int(g_col)
    VA = np.zeros((6, m, N))
    if v0 is not None:
        VA[:, iv] = v0.T
    if a0 is not None:
        VA[:, ia] = a0.T
    if g0 is not None:
        if g_col:
            VA[:3, ig] = g0.T
        else:
            VA[:3, ia] -= g0.T
    forces: list[Array] = []
    cs: list[tuple[Array, Array | None]] = []
    QV = qT + cd.qoffs[:, None]
    COS, SIN = np.cos(QV), np.sin(QV)
    for i, jd in enumerate(cd.joints):
        k = jd.axis
        ii, jj = (k + 1) % 3, (k + 2) % 3
        qv = QV[i]
        VA = (jd.Xc @ VA.reshape(6, m * N)).reshape(6, m, N)
        if jd.revolute:
            c, s = COS[i], SIN[i]
            cs.append((c, s))
            # Rot^T on rows (i, j) and (i+3, j+3): x_i' = c x_i + s x_j, x_j' = c x_j - s x_i
            xi, xj = VA[ii::3], VA[jj::3]
            t = c * xi
            t += s * xj
            xj *= c
            xj -= s * xi
            VA[ii::3] = t
            ax = 3 + k
        else:
            cs.append((qv, None))
            # translation by qv e_k: v_lin' = v_lin - qv e_k x w
            VA[ii] += qv * VA[3 + jj]
            VA[jj] -= qv * VA[3 + ii]
            ax = k
        if qd is not None:
            qdi = qd[:, i]
            VA[ax, iv] += qdi
            # a += v x (S qd) with S = e_ax: (u x e_k)_i = u_j, (u x e_k)_j = -u_i
            if jd.revolute:
                VA[ii::3, ia] += qdi * VA[jj::3, iv]
                VA[jj::3, ia] -= qdi * VA[ii::3, iv]
            else:
                VA[ii, ia] += qdi * VA[3 + jj, iv]
                VA[jj, ia] -= qdi * VA[3 + ii, iv]
        if qdd is not None:
            VA[ax, ia] += qdd[:, i]
        if moving:
            H = (jd.IJ @ VA[:, :2].reshape(6, 2 * N)).reshape(6, 2, N)
            f = H[:, ia]
            v, h = VA[:, iv], H[:, iv]
            f += _ccross3(v[3:], h.reshape(2, 3, N)).reshape(6, N)
            f[3:] += _ccross(v[:3], h[:3])
        else:
            f = jd.IJ @ VA[:, ia]
        if ig >= 0:
            f -= jd.IrgJ @ VA[:3, ig]
        if fext is not None:
            f -= jd.XfJ @ fext[:, i, :].T
        forces.append(f)
    tau = np.empty((n, N))
    fc = None
    for i in range(n - 1, -1, -1):
        jd = cd.joints[i]
        k = jd.axis
        ii, jj = (k + 1) % 3, (k + 2) % 3
        f = forces[i]
        if fc is not None:
            f += fc
        c, s = cs[i]
        if jd.revolute:
            tau[i] = f[3 + k]
            # Rot: x_i' = c x_i - s x_j, x_j' = s x_i + c x_j on both 3-vector parts
            xi, xj = f[ii::3], f[jj::3]
            t = c * xi
            t -= s * xj
            xj *= c
            xj += s * xi
            f[ii::3] = t
        else:
            tau[i] = f[k]
            # n += qv e_k x f_lin: (e_k x u)_i = -u_j, (e_k x u)_j = u_i
            f[3 + ii] -= c * f[jj]
            f[3 + jj] += c * f[ii]
        fc = jd.XcT @ f
    assert fc is not None
    return tau.T, fc.T


# ---------------------------------------------------------------------------------------
# Input handling
# ---------------------------------------------------------------------------------------
def _arr(x: ArrayLike | None, last: tuple[int, ...], name: str, fn: str) -> Array | None:
    if x is None:
        return None
    a = np.asarray(x, dtype=float)
    if a.shape[a.ndim - len(last) :] != last or a.ndim < len(last):
        raise ValueError(f"{fn}: {name} must have shape (..., {', '.join(map(str, last))}); "
                         f"got {a.shape}")
    # a sum is finite iff all entries are (up to overflow, re-checked exactly): cheap
    if not np.isfinite(a.sum()) and not np.all(np.isfinite(a)):
        bad = int(np.count_nonzero(~np.isfinite(a)))
        raise ValueError(f"{fn}: {name} must be finite; got {bad} NaN/inf entries")
    return a


def gravity_in_base(
    gravity: ArrayLike | None = GRAVITY_NED,
    base_rotation: ArrayLike | None = None,
    gravity_base: ArrayLike | None = None,
) -> Array | None:
    """Gravity acceleration in base axes from the world vector and the base attitude.

    Parameters
    ----------
    gravity : array_like, shape (..., 3) or None
        Gravity in world axes [m/s^2] (NED default ``[0, 0, 9.81]``); ``None`` = none.
    base_rotation : array_like, shape (..., 3, 3), optional
        Body-to-world rotation of the base; identity if omitted.
    gravity_base : array_like, shape (..., 3), optional
        Gravity directly in base axes; overrides the other two when given.

    Returns
    -------
    ndarray, shape (..., 3), or None when there is no gravity.
    """
    fn = "gravity_in_base"
    if gravity_base is not None:
        return _arr(gravity_base, (3,), "gravity_base", fn)
    g = _arr(gravity, (3,), "gravity", fn)
    if g is None:
        return None
    if base_rotation is None:
        return g
    R = _arr(base_rotation, (3, 3), "base_rotation", fn)
    return (np.swapaxes(R, -1, -2) @ g[..., None])[..., 0]


class _Prepared(NamedTuple):
    batch: tuple[int, ...]
    q: Array
    qd: Array | None
    qdd: Array | None
    v0: Array | None
    a0: Array | None
    g0: Array | None
    fext: Array | None
    rot: Array | None = None  # (N, 3, 3) base attitude, only when asked for


def _prepare(
    chain: Chain,
    fn: str,
    q: ArrayLike,
    qd: ArrayLike | None,
    qdd: ArrayLike | None,
    base_twist: ArrayLike | None,
    base_accel: ArrayLike | None,
    g_base: Array | None,
    f_ext: ArrayLike | None,
    rotation: Array | None = None,
) -> _Prepared:
    if not isinstance(chain, Chain):
        raise TypeError(f"{fn}: chain must be a Chain, got {type(chain).__name__}")
    n = chain.n
    qa = _arr(q, (n,), "q", fn)
    assert qa is not None
    qda = _arr(qd, (n,), "qd", fn)
    qdda = _arr(qdd, (n,), "qdd", fn)
    v0 = _arr(base_twist, (6,), "base_twist", fn)
    a0 = _arr(base_accel, (6,), "base_accel", fn)
    fe = _arr(f_ext, (n, 6), "f_ext", fn)
    shapes = [qa.shape[:-1]]
    shapes += [x.shape[:-1] for x in (qda, qdda, v0, a0, g_base) if x is not None]
    if fe is not None:
        shapes.append(fe.shape[:-2])
    if rotation is not None:
        shapes.append(rotation.shape[:-2])
    try:
        batch = np.broadcast_shapes(*shapes)
    except ValueError as exc:
        raise ValueError(f"{fn}: leading (time) shapes do not broadcast: {shapes}") from exc
    N = int(np.prod(batch, dtype=int))

    def flat(x: Array | None, tail: tuple[int, ...]) -> Array | None:
        if x is None:
            return None
        if x.shape != batch + tail:
            x = np.broadcast_to(x, batch + tail)
        return np.ascontiguousarray(x.reshape((N,) + tail))

    return _Prepared(
        batch,
        flat(qa, (n,)),  # type: ignore[arg-type]
        flat(qda, (n,)),
        flat(qdda, (n,)),
        flat(v0, (6,)),
        flat(a0, (6,)),
        flat(g_base, (3,)),
        flat(fe, (n, 6)),
        flat(rotation, (3, 3)),
    )


class InverseDynamics(NamedTuple):
    """Result of :func:`rnea`.

    Attributes
    ----------
    tau : ndarray, shape (..., n)
        Joint torques [N m] / forces [N].
    base_wrench : ndarray, shape (..., 6)
        Wrench ``[F; M]`` exerted by the chain on the base, base axes, about the base
        origin [N, N m].
    """

    tau: Array
    base_wrench: Array


#: samples from which ``rnea(..., implementation="auto")`` (the default) takes the compiled
#: kernel. On the 6-joint arm of ``benchmarks/bench_rnea.py`` the kernel is the faster at
#: every size measured (wall time per call: 3x at 1 sample, 8x at 64, 2.6x in CPU time at
#: 30 001); shorter calls stay on the reference so that callers stepping an ODE one sample
#: at a time keep their results bit for bit
COMPILED_MIN_SAMPLES = 64

_announced = False


def _batch_size(*shaped: tuple[ArrayLike | None, int]) -> int | None:
    """Sample count of ``(input, trailing ndim)`` pairs; None if they do not broadcast.

    (The reference path then reports the bad shapes.)
    """
    shapes = []
    for x, tail in shaped:
        if x is not None:
            sh = np.shape(x)
            shapes.append(sh[: max(len(sh) - tail, 0)])
    try:
        return int(np.prod(np.broadcast_shapes(*shapes), dtype=int))
    except ValueError:
        return None


def _rnea_compiled(
    chain: Chain,
    q: ArrayLike,
    qd: ArrayLike | None,
    qdd: ArrayLike | None,
    base_twist: ArrayLike | None,
    base_accel: ArrayLike | None,
    gravity: ArrayLike | None,
    base_rotation: ArrayLike | None,
    gravity_base: ArrayLike | None,
) -> InverseDynamics:
    """:func:`rnea` through :func:`seamanip.dynamics.kernels.rnea_batch` (no ``f_ext``).

    The base attitude goes to the kernel, which turns the world gravity into base axes
    per sample; absent inputs are passed as arrays without rows (zero).
    """
    global _announced
    from seamanip.dynamics import kernels as dk

    fn = "rnea"
    rotation = None
    if gravity_base is None and base_rotation is not None and gravity is not None:
        g = _arr(gravity, (3,), "gravity", fn)
        rotation = _arr(base_rotation, (3, 3), "base_rotation", fn)
    else:
        g = gravity_in_base(gravity, base_rotation, gravity_base)
    g_const = g is not None and g.ndim == 1
    P = _prepare(chain, fn, q, qd, qdd, base_twist, base_accel, None if g_const else g, None,
                 rotation)
    N, n = P.q.shape
    if not _announced:
        from seamanip.kernel_cache import announce_compile

        announce_compile(dk.rnea_batch, "the inverse-dynamics kernel", "about 10 s")
        _announced = True

    def rows(x: Array | None, m: int) -> Array:
        return np.empty((0, m)) if x is None else x

    if g is None:
        G = np.empty((0, 3))
    elif g_const:
        G = np.ascontiguousarray(g[None, :])
    else:
        G = P.g0
    R = np.empty((0, 3, 3)) if P.rot is None else P.rot
    tau = np.empty((N, n))
    w = np.empty((N, 6))
    dk.rnea_batch(dk.pack_rnea(chain), chain.has_added_mass, P.q, rows(P.qd, n),
                  rows(P.qdd, n), rows(P.v0, 6), rows(P.a0, 6), G, R, tau, w)
    return InverseDynamics(tau.reshape(P.batch + (n,)), w.reshape(P.batch + (6,)))


def rnea(
    chain: Chain,
    q: ArrayLike,
    qd: ArrayLike | None = None,
    qdd: ArrayLike | None = None,
    *,
    base_twist: ArrayLike | None = None,
    base_accel: ArrayLike | None = None,
    gravity: ArrayLike | None = GRAVITY_NED,
    base_rotation: ArrayLike | None = None,
    gravity_base: ArrayLike | None = None,
    f_ext: ArrayLike | None = None,
    implementation: str = "auto",
) -> InverseDynamics:
    """Inverse dynamics of a chain on a moving base (recursive Newton-Euler).

    Parameters
    ----------
    chain : Chain
        The model.
    q, qd, qdd : array_like, shape (..., n)
        Joint positions, velocities, accelerations (``None`` = zero for the last two).
        All inputs broadcast over their leading (time) axes.
    base_twist : array_like, shape (..., 6), optional
        Base body velocity ``nu`` [m/s, rad/s] (module docstring); zero if omitted.
    base_accel : array_like, shape (..., 6), optional
        Base ``nu_dot`` [m/s^2, rad/s^2] (module docstring); zero if omitted.
    gravity : array_like, shape (..., 3) or None
        Gravity in world axes [m/s^2]; default NED ``[0, 0, 9.81]``; ``None`` for none.
    base_rotation : array_like, shape (..., 3, 3), optional
        Body-to-world attitude of the base, used to rotate ``gravity``; identity if
        omitted.
    gravity_base : array_like, shape (..., 3), optional
        Gravity in base axes (overrides ``gravity`` and ``base_rotation``).
    f_ext : array_like, shape (..., n, 6), optional
        External wrench on each link, link axes, about the link origin [N, N m].
    implementation : {"auto", "numpy", "compiled"}
        ``"numpy"``: this module's recursion vectorised over the samples (the reference);
        ``"compiled"``: :func:`seamanip.dynamics.kernels.rnea_batch` (numba, one loop over
        the samples in z-axis joint frames, no ``f_ext``; tested equal to the reference to
        1e-12 relative). ``"auto"`` (default): the compiled kernel for calls of at least
        :data:`COMPILED_MIN_SAMPLES` (64) samples without ``f_ext``, the reference
        otherwise. On 30 001 samples of a 6-joint arm on a moving base the kernel takes
        0.59 us per sample against 1.56 us for the vectorised recursion and 4.1 us for
        Pinocchio's ``rnea`` looped from Python (``benchmarks/bench_rnea.py``, CPU time).

    Returns
    -------
    InverseDynamics
        ``(tau, base_wrench)``; see the module docstring for the sign convention.
    """
    if implementation not in ("auto", "numpy", "compiled"):
        raise ValueError(f"rnea: implementation = {implementation!r}; allowed 'auto', "
                         "'numpy' or 'compiled'")
    if implementation == "compiled" and f_ext is not None:
        raise ValueError("rnea: implementation 'compiled' takes no f_ext; use 'numpy' "
                         "or 'auto'")
    if implementation == "auto" and f_ext is None:
        N = _batch_size((q, 1), (qd, 1), (qdd, 1), (base_twist, 1), (base_accel, 1),
                        (gravity_base, 1) if gravity_base is not None else (gravity, 1),
                        (base_rotation if gravity_base is None else None, 2))
        if N is not None and N >= COMPILED_MIN_SAMPLES:
            implementation = "compiled"
    if implementation == "compiled":
        return _rnea_compiled(chain, q, qd, qdd, base_twist, base_accel, gravity,
                              base_rotation, gravity_base)
    g_base = gravity_in_base(gravity, base_rotation, gravity_base)
    P = _prepare(chain, "rnea", q, qd, qdd, base_twist, base_accel, g_base, f_ext)
    tau, fB = _rnea_flat(_chain_data(chain), P.q, P.qd, P.qdd, P.v0, P.a0, P.g0, P.fext)
    return InverseDynamics(tau.reshape(P.batch + (chain.n,)), (-fB).reshape(P.batch + (6,)))


def link_twists(
    chain: Chain, q: ArrayLike, qd: ArrayLike | None = None, base_twist: ArrayLike | None = None
) -> Array:
    """Body twist of every link in its own axes (world-relative, base motion included).

    Parameters
    ----------
    chain : Chain
    q, qd : array_like, shape (..., n)
        Joint positions and velocities.
    base_twist : array_like, shape (..., 6), optional
        Base body velocity ``nu``; zero if omitted.

    Returns
    -------
    ndarray, shape (..., n, 6)
        ``[v_i; w_i]``: velocity of link ``i``'s origin and its angular velocity, link axes.
    """
    P = _prepare(chain, "link_twists", q, qd, None, base_twist, None, None, None)
    cd = _chain_data(chain)
    N = P.q.shape[0]
    v = np.zeros((N, 6)) if P.v0 is None else P.v0
    out = np.empty((N, chain.n, 6))
    for i, jd in enumerate(cd.joints):
        R, p = _joint_pose(jd, P.q[:, i])
        # twist at the parent origin -> link origin, link axes: [R^T (v + w x p); R^T w]
        lin = np.einsum("nji,nj->ni", R, v[:, :3] + _cross(v[:, 3:], p))
        ang = np.einsum("nji,nj->ni", R, v[:, 3:])
        v = np.concatenate([lin, ang], axis=1)
        if P.qd is not None:
            v = v + P.qd[:, i : i + 1] * jd.S
        out[:, i] = v
    return out.reshape(P.batch + (chain.n, 6))


# ---------------------------------------------------------------------------------------
# Base-motion conversions
# ---------------------------------------------------------------------------------------
def _rpy_rate_inv_dot(rpy: Array, rpy_rate: Array) -> Array:
    """Time derivative of :func:`seamanip.frames.rpy_rate_matrix_inv`."""
    phi, th = rpy[..., 0], rpy[..., 1]
    dphi, dth = rpy_rate[..., 0], rpy_rate[..., 1]
    sph, cph, sth, cth = np.sin(phi), np.cos(phi), np.sin(th), np.cos(th)
    D = np.zeros(rpy.shape[:-1] + (3, 3))
    D[..., 0, 2] = -cth * dth
    D[..., 1, 1] = -sph * dphi
    D[..., 1, 2] = -sth * sph * dth + cth * cph * dphi
    D[..., 2, 1] = -cph * dphi
    D[..., 2, 2] = -sth * cph * dth - cth * sph * dphi
    return D


class BaseMotion(NamedTuple):
    """Base motion in the form :func:`rnea` takes.

    Attributes
    ----------
    rotation : ndarray, shape (..., 3, 3)
        Body-to-world attitude ``R``.
    twist : ndarray, shape (..., 6)
        Body velocity ``nu = [R^T p_dot; omega_body]``.
    accel : ndarray, shape (..., 6)
        ``nu_dot = [R^T p_ddot - omega x v; omega_body_dot]``.
    """

    rotation: Array
    twist: Array
    accel: Array


def base_motion_from_world(
    rpy: ArrayLike,
    velocity: ArrayLike,
    rpy_rate: ArrayLike,
    acceleration: ArrayLike,
    rpy_acc: ArrayLike,
) -> BaseMotion:
    """Body twist and ``nu_dot`` from world-frame translational and ZYX Euler-angle motion.

    With ``R = Rz(psi) Ry(theta) Rx(phi)`` and ``omega = T^{-1}(Theta) Theta_dot`` (Fossen
    2011, eqs. 2.18, 2.28):
    ``v = R^T p_dot``, ``v_dot = R^T p_ddot - omega x v``,
    ``omega_dot = T^{-1} Theta_ddot + d/dt(T^{-1}) Theta_dot``.

    Parameters
    ----------
    rpy : array_like, shape (..., 3)
        Roll, pitch, yaw [rad] of the base (internal NED/FRD convention; convert paper
        001's Z-up angles with :func:`seamanip.frames.zup_to_frd_rpy`).
    velocity, acceleration : array_like, shape (..., 3)
        World-frame velocity and acceleration of the base origin [m/s, m/s^2].
    rpy_rate, rpy_acc : array_like, shape (..., 3)
        First and second time derivatives of ``rpy``.

    Returns
    -------
    BaseMotion
    """
    rpy = np.asarray(rpy, float)
    vel, acc = np.asarray(velocity, float), np.asarray(acceleration, float)
    dr, ddr = np.asarray(rpy_rate, float), np.asarray(rpy_acc, float)
    R = fr.rpy_to_matrix(rpy)
    Ti = fr.rpy_rate_matrix_inv(rpy)
    v = np.einsum("...ji,...j->...i", R, vel)
    w = np.einsum("...ij,...j->...i", Ti, dr)
    vdot = np.einsum("...ji,...j->...i", R, acc) - _cross(w, v)
    wdot = np.einsum("...ij,...j->...i", Ti, ddr) + np.einsum(
        "...ij,...j->...i", _rpy_rate_inv_dot(rpy, dr), dr
    )
    return BaseMotion(R, np.concatenate([v, w], -1), np.concatenate([vdot, wdot], -1))


def base_motion_from_zup(
    rpy_zup: ArrayLike,
    velocity_zup: ArrayLike,
    rpy_rate_zup: ArrayLike,
    acceleration_zup: ArrayLike,
    rpy_acc_zup: ArrayLike,
) -> BaseMotion:
    """:func:`base_motion_from_world` for motions given in Z-up frames (paper 001, Capytaine).

    World and body frames x forward, y to port, z up, angles measured in those frames
    (paper 001 eq. 3). They are converted to the internal NED/FRD convention first
    (rotation of pi about x: roll kept, pitch and yaw negated, y and z components
    negated), so the result is in FRD body axes, ready for :func:`rnea`.

    Parameters
    ----------
    rpy_zup, rpy_rate_zup, rpy_acc_zup : array_like, shape (..., 3)
        Roll, pitch, yaw [rad] in the Z-up frames and their first two derivatives.
    velocity_zup, acceleration_zup : array_like, shape (..., 3)
        World-frame (Z-up) velocity and acceleration of the base origin.

    Returns
    -------
    BaseMotion
        Attitude (FRD body to NED world), twist and ``nu_dot`` in FRD axes.
    """
    return base_motion_from_world(
        fr.zup_to_frd_rpy(rpy_zup),
        fr.zup_to_frd_vec(velocity_zup),
        fr.zup_to_frd_rpy(rpy_rate_zup),
        fr.zup_to_frd_vec(acceleration_zup),
        fr.zup_to_frd_rpy(rpy_acc_zup),
    )


def base_motion_from_samples(t: ArrayLike, position: ArrayLike, rpy: ArrayLike) -> BaseMotion:
    """Base motion from sampled world position and ZYX attitude, via cubic splines.

    The samples are interpolated by not-a-knot cubic splines (scipy ``CubicSpline``) and
    differentiated analytically; the error is O(h^3) in velocity and O(h^2) in
    acceleration for smooth motion sampled at spacing ``h``. Prefer
    :func:`base_motion_from_world` when analytic derivatives are available (e.g. a
    frequency-domain ship response). Unwrap yaw beforehand if it crosses +-pi.

    Parameters
    ----------
    t : array_like, shape (T,)
        Strictly increasing sample times [s].
    position : array_like, shape (T, 3)
        World-frame position of the base origin [m].
    rpy : array_like, shape (T, 3)
        ZYX roll, pitch, yaw [rad].

    Returns
    -------
    BaseMotion
    """
    from scipy.interpolate import CubicSpline

    t = np.asarray(t, float)
    pos, ang = np.asarray(position, float), np.asarray(rpy, float)
    if t.ndim != 1 or t.size < 4 or np.any(np.diff(t) <= 0):
        raise ValueError("base_motion_from_samples: t must be 1-D, strictly increasing, >= 4 "
                         f"samples; got shape {t.shape}")
    for name, x in (("position", pos), ("rpy", ang)):
        if x.shape != (t.size, 3):
            raise ValueError(f"base_motion_from_samples: {name} must have shape ({t.size}, 3); "
                             f"got {x.shape}")
    sp, sa = CubicSpline(t, pos, axis=0), CubicSpline(t, ang, axis=0)
    return base_motion_from_world(ang, sp(t, 1), sa(t, 1), sp(t, 2), sa(t, 2))


def origin_acceleration(base_twist: ArrayLike, base_accel: ArrayLike) -> Array:
    """Classical acceleration of the base origin in base axes, ``v_dot + omega x v``.

    Parameters
    ----------
    base_twist, base_accel : array_like, shape (..., 6)
        ``nu`` and ``nu_dot``.

    Returns
    -------
    ndarray, shape (..., 3)
        ``R^T p_ddot`` [m/s^2].
    """
    nu, nud = np.asarray(base_twist, float), np.asarray(base_accel, float)
    return nud[..., :3] + _cross(nu[..., 3:], nu[..., :3])


def accel_from_origin_acceleration(base_twist: ArrayLike, origin_acc_body: ArrayLike,
                                   angular_accel: ArrayLike) -> Array:
    """``nu_dot`` from the classical origin acceleration (inverse of :func:`origin_acceleration`).

    Parameters
    ----------
    base_twist : array_like, shape (..., 6)
        ``nu``.
    origin_acc_body : array_like, shape (..., 3)
        ``R^T p_ddot`` [m/s^2].
    angular_accel : array_like, shape (..., 3)
        Body angular acceleration ``omega_dot`` [rad/s^2].

    Returns
    -------
    ndarray, shape (..., 6)
    """
    nu = np.asarray(base_twist, float)
    a = np.asarray(origin_acc_body, float) - _cross(nu[..., 3:], nu[..., :3])
    return np.concatenate([a, np.broadcast_to(angular_accel, a.shape)], -1)
