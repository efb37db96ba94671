"""Compiled (numba) kernels of chain dynamics on a free-floating base, and the KKT solver.

The same algorithms as the numpy references (Featherstone 2008, *Rigid Body Dynamics
Algorithms*: CRBA Table 6.2, RNEA Table 5.1):

* :func:`floating_terms`: the ``(6 + n)``-square mass matrix ``M_fb(q)`` of a base body
  carrying the chain and the bias ``h_fb(q, qd, nu, R)`` in one pass, as
  :func:`seamanip.dynamics.crba.floating_mass_matrix` and
  :func:`seamanip.dynamics.forward.floating_bias` give them
  (``M_fb [nu_dot; qdd] + h_fb = [w_B; tau]``), for any serial chain of revolute and
  prismatic joints in the three DH conventions, each link's inertia the general symmetric
  6x6 ``I_rigid + M_A`` (gravity acting on the rigid part only);
* :func:`rnea`: inverse dynamics on a moving base (``tau`` and the wrench the chain exerts
  on the base), as :func:`seamanip.dynamics.rnea.rnea`; with it the paper's RNEA split of
  the joint torques (velocity products, gravity, base-acceleration parts) is one call per
  part; :func:`mass_matrix`: the fixed-base ``M(q)``;
* :func:`rnea_batch`: the same inverse dynamics over many samples in one call, on its own
  table (:func:`pack_rnea`: the reference recursion's joint frames turned so that every
  joint moves about / along z, a constant rotation and translation between them); the
  default of :func:`seamanip.dynamics.rnea.rnea` from ``COMPILED_MIN_SAMPLES`` samples;
* :func:`lu_solve`, :func:`kkt_solve`, :func:`stick_slip_solve`: a small dense solver
  (Gaussian elimination with partial pivoting, what LAPACK's ``dgesv`` does), the
  equality-constrained solve of ``M a = f + E lambda``, ``E^T a = target``, and the
  stick-slip / DOF-lock iteration of
  :func:`seamanip.systems.rmp.stick_slip_accelerations` (friction off: the plain locked
  solve of ``rov_system._solve``), the latter on one Cholesky factor of the mass matrix
  per call (the bordered LU system as its fallback).

The single-sample kernels (:func:`floating_terms`, :func:`rnea`, :func:`mass_matrix`) work
on 3x3 rotations, origins and 3x3 inertia blocks with scalar locals: the pose of each link
in its parent from the table, the composite inertia carried to the parent as rotated
blocks plus the shift terms (:func:`_congruence`), the RNEA's twist, acceleration and
gravity as scalars; :func:`floating_terms` and :func:`stick_slip_solve` allocate nothing
(work buffers from :func:`work_buffer` and :func:`solve_work_size`).

Written by hand as ``numba.njit(cache=True)`` loops on float64 arrays: the numpy
recursions are vectorised over time and pay ~40 us of call overhead per single sample
(an ODE right-hand side); Pinocchio has no 6x6 added-mass inertia (DESIGN.md). The numpy
functions stay the reference; ``tests/dynamics/test_kernels.py`` checks these kernels
against them on random chains (revolute and prismatic, all three conventions, added mass,
base transforms) and on paper 000's platform (relative 1e-12).

Calling convention
------------------
``cp = pack_chain(chain)`` once per :class:`~seamanip.dynamics.model.Chain` (cached on
it): a float64 table of shape ``(n, 117)``, one row per joint (indices ``C_*``):
revolute flag, joint axis ``k``, joint-variable offset, then the constant coefficients of
the pose of link ``i`` in link ``i-1`` (link 0's parent: the base, ``chain.base`` folded
in) ``R = C0 + cos(qv) C1 + sin(qv) C2``, ``p = p0 + cos(qv) p1 + sin(qv) p2``
(prismatic: ``R = C0``, ``p = p0 + qv p1``) with ``qv = q + offset``, built from the
public factors ``JointFactors(pre, axis, post)`` of :mod:`seamanip.kinematics.dh`; the
motion subspace ``S`` in link axes; the total and the rigid 6x6 inertia. Spatial vectors
are ``[linear; angular]``; base quantities in base (body) axes about the base origin;
``R`` is the base's body-to-world rotation and ``gravity`` the world gravity vector (NED:
``[0, 0, 9.81]``). Outputs go to caller-owned arrays; functions return an int status
where a solve can fail (0 = ok).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from numpy.typing import NDArray

from seamanip.dynamics.model import Chain

Array = NDArray[np.float64]

__all__ = [
    "pack_chain",
    "pack_frictions",
    "joint_poses",
    "mass_matrix",
    "floating_terms",
    "rnea",
    "pack_rnea",
    "rnea_batch",
    "lu_solve",
    "kkt_solve",
    "stick_slip_solve",
    "solve_work_size",
    "work_buffer",
]

# chain table columns
C_REV, C_AXIS, C_OFF, C_C0, C_C1, C_C2, C_P0, C_P1, C_P2, C_S, C_I, C_IR = (
    0, 1, 2, 3, 12, 21, 30, 33, 36, 39, 45, 81)
_NC = 117
# friction table columns
F_TC, F_TS, F_B, F_VS, F_VTOL, F_RELAX, F_BREAK = range(7)


def _skew(w: Array) -> Array:
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def pack_chain(chain: Chain) -> Array:
    """Constants of a chain for the kernels (cached on the chain; layout ``C_*``).

    Parameters
    ----------
    chain : Chain
        Joints (any DH convention, revolute or prismatic), links (rigid + added mass),
        base transform.

    Returns
    -------
    ndarray, shape (n, 117)
        One row per joint (see the module docstring).
    """
    cached = chain.__dict__.get("_nb_chain")
    if cached is not None:
        return cached
    cp = np.zeros((chain.n, _NC))
    for i, (jt, lk) in enumerate(zip(chain.joints, chain.links, strict=True)):
        f = jt.factors
        pre = np.asarray(f.pre, float)
        if i == 0:
            pre = np.asarray(chain.base, float) @ pre
        post = np.asarray(f.post, float)
        Rpre, ppre = pre[:3, :3], pre[:3, 3]
        Rpost, ppost = post[:3, :3], post[:3, 3]
        e = np.zeros(3)
        e[f.axis] = 1.0
        if jt.is_revolute:
            P = np.outer(e, e)
            Q = np.eye(3) - P
            W = _skew(e)
            C = [Rpre @ X @ Rpost for X in (P, Q, W)]
            p = [ppre + Rpre @ P @ ppost, Rpre @ Q @ ppost, Rpre @ W @ ppost]
        else:
            C = [Rpre @ Rpost, np.zeros((3, 3)), np.zeros((3, 3))]
            p = [ppre + Rpre @ ppost, Rpre @ e, np.zeros(3)]
        row = cp[i]
        row[C_REV] = 1.0 if jt.is_revolute else 0.0
        row[C_AXIS] = f.axis
        row[C_OFF] = jt.offset
        for o, X in zip((C_C0, C_C1, C_C2), C, strict=True):
            row[o:o + 9] = X.ravel()
        for o, v in zip((C_P0, C_P1, C_P2), p, strict=True):
            row[o:o + 3] = v
        row[C_S:C_S + 6] = jt.motion_subspace
        row[C_I:C_I + 36] = lk.spatial_inertia().ravel()
        row[C_IR:C_IR + 36] = lk.rigid_inertia().ravel()
    cp.flags.writeable = False
    object.__setattr__(chain, "_nb_chain", cp)
    return cp


def pack_frictions(frictions: tuple[object, ...]) -> Array:
    """Stick-slip friction table (layout ``F_*``) from joint friction models.

    Parameters
    ----------
    frictions : tuple
        Objects with ``tau_c, tau_s, b, v_stribeck, v_tol, tau_relax, breakaway``
        (:class:`seamanip.systems.rmp.JointFriction`).

    Returns
    -------
    ndarray, shape (n, 7)
        ``tau_c, tau_s, b, v_stribeck, v_tol, tau_relax, breakaway`` per joint.
    """
    return np.array([[fz.tau_c, fz.tau_s, fz.b, fz.v_stribeck, fz.v_tol,  # type: ignore[attr-defined]
                      fz.tau_relax, fz.breakaway] for fz in frictions],  # type: ignore[attr-defined]
                    dtype=float).reshape(-1, 7)


# --------------------------------------------------------------------------- kinematics
@nb.njit(cache=True)
def joint_poses(cp: Array, q: Array, Rs: Array, ps: Array) -> None:
    """Pose of each link in its parent (link 0: in the base) at joint positions ``q``.

    Parameters
    ----------
    cp : ndarray (n, 117)
        Chain table (:func:`pack_chain`).
    q : ndarray (n,)
        Joint positions [rad or m].
    Rs : ndarray (n, 3, 3)
        Filled with the rotations (link axes to parent axes).
    ps : ndarray (n, 3)
        Filled with the link origins in the parent frame [m].

    Returns
    -------
    None
    """
    for i in range(cp.shape[0]):
        row = cp[i]
        qv = q[i] + row[C_OFF]
        if row[C_REV] > 0.5:
            c = math.cos(qv)
            s = math.sin(qv)
            for a in range(3):
                for b in range(3):
                    k = 3 * a + b
                    Rs[i, a, b] = row[C_C0 + k] + c * row[C_C1 + k] + s * row[C_C2 + k]
                ps[i, a] = row[C_P0 + a] + c * row[C_P1 + a] + s * row[C_P2 + a]
        else:
            for a in range(3):
                for b in range(3):
                    Rs[i, a, b] = row[C_C0 + 3 * a + b]
                ps[i, a] = row[C_P0 + a] + qv * row[C_P1 + a]


# work-buffer columns of the single-sample kernels (one row per joint, one more row)
W_E, W_P, W_IC, W_F, W_S = 0, 9, 12, 48, 54
WORK_COLS = 120


def work_buffer(n: int) -> Array:
    """Work buffer of :func:`floating_terms` for a chain of ``n`` joints.

    Parameters
    ----------
    n : int
        Number of joints.

    Returns
    -------
    ndarray (n + 1, WORK_COLS)
        Per joint (columns ``W_*``): its pose in the parent (rotation row-major, origin),
        the composite inertia (6x6 row-major), the link force of the RNEA, scratch; the
        last row is scratch for the base.
    """
    return np.zeros((n + 1, WORK_COLS))


@nb.njit(cache=True)
def _poses(cp, q, work):  # noqa: ANN001, ANN202
    """Pose of each link in its parent into ``work[i, W_E:W_E + 12]`` (``joint_poses``)."""
    for i in range(cp.shape[0]):
        row = cp[i]
        qv = q[i] + row[C_OFF]
        if row[C_REV] > 0.5:
            c = math.cos(qv)
            s = math.sin(qv)
            for k in range(9):
                work[i, W_E + k] = row[C_C0 + k] + c * row[C_C1 + k] + s * row[C_C2 + k]
            for a in range(3):
                work[i, W_P + a] = row[C_P0 + a] + c * row[C_P1 + a] + s * row[C_P2 + a]
        else:
            for k in range(9):
                work[i, W_E + k] = row[C_C0 + k]
            for a in range(3):
                work[i, W_P + a] = row[C_P0 + a] + qv * row[C_P1 + a]


@nb.njit(cache=True)
def _congruence(work, i, d, do):  # noqa: ANN001, ANN202
    """``d[do:do + 36] += X_i^T Ic_i X_i``: link ``i``'s composite inertia in its parent.

    With ``Ic = [[A, B], [B^T, C]]``, the pose ``(E, p)`` of row ``i`` and the rotated
    blocks ``A1 = E A E^T`` (``B1``, ``C1`` alike): ``[[A1, B1 - A1 p^], [., C1 + K + K^T -
    p^ A1 p^]]`` with ``K = p^ B1`` (3x3 blocks, row ``i``'s scratch); symmetric by
    construction (the upper triangles are mirrored).
    """
    w = work[i]
    px, py, pz = w[W_P], w[W_P + 1], w[W_P + 2]
    T = W_S + 27
    for blk in range(3):
        r0 = 0 if blk < 2 else 3
        c0 = 0 if blk == 0 else 3
        # T = X E^T, then X1 = E T
        for r in range(3):
            o = W_IC + 6 * (r0 + r) + c0
            x0, x1, x2 = w[o], w[o + 1], w[o + 2]
            for c in range(3):
                w[T + 3 * r + c] = (x0 * w[W_E + 3 * c] + x1 * w[W_E + 3 * c + 1]
                                    + x2 * w[W_E + 3 * c + 2])
        o1 = W_S + 9 * blk
        for r in range(3):
            e0, e1, e2 = w[W_E + 3 * r], w[W_E + 3 * r + 1], w[W_E + 3 * r + 2]
            for c in range(3):
                w[o1 + 3 * r + c] = e0 * w[T + c] + e1 * w[T + 3 + c] + e2 * w[T + 6 + c]
    A1, B1, C1 = W_S, W_S + 9, W_S + 18
    # N = A1 p^ (into T), K = p^ B1 (into T + 9), P = p^ N (into T + 18)
    N, K, P = T, T + 9, T + 18
    for r in range(3):
        a0, a1, a2 = w[A1 + 3 * r], w[A1 + 3 * r + 1], w[A1 + 3 * r + 2]
        w[N + 3 * r] = pz * a1 - py * a2
        w[N + 3 * r + 1] = px * a2 - pz * a0
        w[N + 3 * r + 2] = py * a0 - px * a1
    for c in range(3):
        b0, b1, b2 = w[B1 + c], w[B1 + 3 + c], w[B1 + 6 + c]
        w[K + c] = py * b2 - pz * b1
        w[K + 3 + c] = pz * b0 - px * b2
        w[K + 6 + c] = px * b1 - py * b0
        n0, n1, n2 = w[N + c], w[N + 3 + c], w[N + 6 + c]
        w[P + c] = py * n2 - pz * n1
        w[P + 3 + c] = pz * n0 - px * n2
        w[P + 6 + c] = px * n1 - py * n0
    for r in range(3):
        for c in range(r, 3):
            s = w[A1 + 3 * r + c]
            d[do + 6 * r + c] += s
            if c != r:
                d[do + 6 * c + r] += s
            s = w[C1 + 3 * r + c] + w[K + 3 * r + c] + w[K + 3 * c + r] - w[P + 3 * r + c]
            d[do + 6 * (3 + r) + 3 + c] += s
            if c != r:
                d[do + 6 * (3 + c) + 3 + r] += s
        for c in range(3):
            s = w[B1 + 3 * r + c] - w[N + 3 * r + c]
            d[do + 6 * r + 3 + c] += s
            d[do + 6 * (3 + c) + r] += s


@nb.njit(cache=True)
def _crba(cp, work, M, off, IcB):  # noqa: ANN001, ANN202
    """CRBA on the poses in ``work``: joint block into ``M[off:, off:]``.

    With ``off`` 6 the base blocks too, ``M[:6, 6:]`` and ``M[6:, :6]`` (the composite
    inertia of the whole chain in base axes is added to ``IcB``, a flat 36-vector).
    """
    n = cp.shape[0]
    for i in range(n):
        for k in range(36):
            work[i, W_IC + k] = cp[i, C_I + k]
    for i in range(n - 1, 0, -1):
        _congruence(work, i, work[i - 1], W_IC)
    for i in range(n):
        w = work[i]
        # F = Ic_i S_i
        s0, s1, s2 = cp[i, C_S], cp[i, C_S + 1], cp[i, C_S + 2]
        s3, s4, s5 = cp[i, C_S + 3], cp[i, C_S + 4], cp[i, C_S + 5]
        o = W_IC
        fx = (w[o] * s0 + w[o + 1] * s1 + w[o + 2] * s2
              + w[o + 3] * s3 + w[o + 4] * s4 + w[o + 5] * s5)
        o += 6
        fy = (w[o] * s0 + w[o + 1] * s1 + w[o + 2] * s2
              + w[o + 3] * s3 + w[o + 4] * s4 + w[o + 5] * s5)
        o += 6
        fz = (w[o] * s0 + w[o + 1] * s1 + w[o + 2] * s2
              + w[o + 3] * s3 + w[o + 4] * s4 + w[o + 5] * s5)
        o += 6
        nx = (w[o] * s0 + w[o + 1] * s1 + w[o + 2] * s2
              + w[o + 3] * s3 + w[o + 4] * s4 + w[o + 5] * s5)
        o += 6
        ny = (w[o] * s0 + w[o + 1] * s1 + w[o + 2] * s2
              + w[o + 3] * s3 + w[o + 4] * s4 + w[o + 5] * s5)
        o += 6
        nz = (w[o] * s0 + w[o + 1] * s1 + w[o + 2] * s2
              + w[o + 3] * s3 + w[o + 4] * s4 + w[o + 5] * s5)
        M[off + i, off + i] = s0 * fx + s1 * fy + s2 * fz + s3 * nx + s4 * ny + s5 * nz
        for j in range(i, -1, -1):
            # to joint j's parent: f' = E f, n' = E n + p x f'
            wj = work[j]
            e = W_E
            tx = wj[e] * fx + wj[e + 1] * fy + wj[e + 2] * fz
            ty = wj[e + 3] * fx + wj[e + 4] * fy + wj[e + 5] * fz
            tz = wj[e + 6] * fx + wj[e + 7] * fy + wj[e + 8] * fz
            fx, fy, fz = tx, ty, tz
            tx = wj[e] * nx + wj[e + 1] * ny + wj[e + 2] * nz
            ty = wj[e + 3] * nx + wj[e + 4] * ny + wj[e + 5] * nz
            tz = wj[e + 6] * nx + wj[e + 7] * ny + wj[e + 8] * nz
            px, py, pz = wj[W_P], wj[W_P + 1], wj[W_P + 2]
            nx = tx + (py * fz - pz * fy)
            ny = ty + (pz * fx - px * fz)
            nz = tz + (px * fy - py * fx)
            if j > 0:
                k = j - 1
                s = (cp[k, C_S] * fx + cp[k, C_S + 1] * fy + cp[k, C_S + 2] * fz
                     + cp[k, C_S + 3] * nx + cp[k, C_S + 4] * ny + cp[k, C_S + 5] * nz)
                M[off + i, off + k] = s
                M[off + k, off + i] = s
        if off == 6:
            M[0, 6 + i] = fx
            M[1, 6 + i] = fy
            M[2, 6 + i] = fz
            M[3, 6 + i] = nx
            M[4, 6 + i] = ny
            M[5, 6 + i] = nz
            M[6 + i, 0] = fx
            M[6 + i, 1] = fy
            M[6 + i, 2] = fz
            M[6 + i, 3] = nx
            M[6 + i, 4] = ny
            M[6 + i, 5] = nz
    if off == 6:
        _congruence(work, 0, IcB, 0)


@nb.njit(cache=True)
def _rnea(cp, work, qd, qdd, use_qdd, vx, vy, vz, wx, wy, wz, ax, ay, az, bx, by, bz,
          gx, gy, gz, tau, to):  # noqa: ANN001, ANN202
    """RNEA on the poses in ``work``; returns the base's wrench on link 1.

    Base twist ``v``, acceleration ``a`` and gravity ``g`` in base axes (scalars; ``qdd``
    read only with ``use_qdd``), ``tau`` into ``tau[to:to + n]``; the wrench is in base
    axes about the base origin.
    """
    n = cp.shape[0]
    for i in range(n):
        w = work[i]
        row = cp[i]
        e00, e01, e02 = w[W_E], w[W_E + 1], w[W_E + 2]
        e10, e11, e12 = w[W_E + 3], w[W_E + 4], w[W_E + 5]
        e20, e21, e22 = w[W_E + 6], w[W_E + 7], w[W_E + 8]
        px, py, pz = w[W_P], w[W_P + 1], w[W_P + 2]
        # to the link frame: v_lin' = E^T (v_lin + w x p), w' = E^T w (a alike), g' = E^T g
        tx = vx + (wy * pz - wz * py)
        ty = vy + (wz * px - wx * pz)
        tz = vz + (wx * py - wy * px)
        vx = e00 * tx + e10 * ty + e20 * tz
        vy = e01 * tx + e11 * ty + e21 * tz
        vz = e02 * tx + e12 * ty + e22 * tz
        tx, ty, tz = wx, wy, wz
        wx = e00 * tx + e10 * ty + e20 * tz
        wy = e01 * tx + e11 * ty + e21 * tz
        wz = e02 * tx + e12 * ty + e22 * tz
        tx = ax + (by * pz - bz * py)
        ty = ay + (bz * px - bx * pz)
        tz = az + (bx * py - by * px)
        ax = e00 * tx + e10 * ty + e20 * tz
        ay = e01 * tx + e11 * ty + e21 * tz
        az = e02 * tx + e12 * ty + e22 * tz
        tx, ty, tz = bx, by, bz
        bx = e00 * tx + e10 * ty + e20 * tz
        by = e01 * tx + e11 * ty + e21 * tz
        bz = e02 * tx + e12 * ty + e22 * tz
        tx, ty, tz = gx, gy, gz
        gx = e00 * tx + e10 * ty + e20 * tz
        gy = e01 * tx + e11 * ty + e21 * tz
        gz = e02 * tx + e12 * ty + e22 * tz
        # v += S qd; a += v x (S qd) + S qdd
        qdi = qd[i]
        qddi = qdd[i] if use_qdd else 0.0
        s0, s1, s2 = row[C_S], row[C_S + 1], row[C_S + 2]
        s3, s4, s5 = row[C_S + 3], row[C_S + 4], row[C_S + 5]
        vx += s0 * qdi
        vy += s1 * qdi
        vz += s2 * qdi
        wx += s3 * qdi
        wy += s4 * qdi
        wz += s5 * qdi
        m0, m1, m2 = s0 * qdi, s1 * qdi, s2 * qdi
        m3, m4, m5 = s3 * qdi, s4 * qdi, s5 * qdi
        ax += (wy * m2 - wz * m1) + (vy * m5 - vz * m4) + s0 * qddi
        ay += (wz * m0 - wx * m2) + (vz * m3 - vx * m5) + s1 * qddi
        az += (wx * m1 - wy * m0) + (vx * m4 - vy * m3) + s2 * qddi
        bx += (wy * m5 - wz * m4) + s3 * qddi
        by += (wz * m3 - wx * m5) + s4 * qddi
        bz += (wx * m4 - wy * m3) + s5 * qddi
        # f = I a + v x* (I v) - I_rigid [g; 0]
        for r in range(6):
            o = C_I + 6 * r
            orr = C_IR + 6 * r
            w[W_F + r] = (row[o] * ax + row[o + 1] * ay + row[o + 2] * az
                          + row[o + 3] * bx + row[o + 4] * by + row[o + 5] * bz
                          - (row[orr] * gx + row[orr + 1] * gy + row[orr + 2] * gz))
        o = C_I
        h0 = (row[o] * vx + row[o + 1] * vy + row[o + 2] * vz
              + row[o + 3] * wx + row[o + 4] * wy + row[o + 5] * wz)
        o += 6
        h1 = (row[o] * vx + row[o + 1] * vy + row[o + 2] * vz
              + row[o + 3] * wx + row[o + 4] * wy + row[o + 5] * wz)
        o += 6
        h2 = (row[o] * vx + row[o + 1] * vy + row[o + 2] * vz
              + row[o + 3] * wx + row[o + 4] * wy + row[o + 5] * wz)
        o += 6
        h3 = (row[o] * vx + row[o + 1] * vy + row[o + 2] * vz
              + row[o + 3] * wx + row[o + 4] * wy + row[o + 5] * wz)
        o += 6
        h4 = (row[o] * vx + row[o + 1] * vy + row[o + 2] * vz
              + row[o + 3] * wx + row[o + 4] * wy + row[o + 5] * wz)
        o += 6
        h5 = (row[o] * vx + row[o + 1] * vy + row[o + 2] * vz
              + row[o + 3] * wx + row[o + 4] * wy + row[o + 5] * wz)
        w[W_F] += wy * h2 - wz * h1
        w[W_F + 1] += wz * h0 - wx * h2
        w[W_F + 2] += wx * h1 - wy * h0
        w[W_F + 3] += (wy * h5 - wz * h4) + (vy * h2 - vz * h1)
        w[W_F + 4] += (wz * h3 - wx * h5) + (vz * h0 - vx * h2)
        w[W_F + 5] += (wx * h4 - wy * h3) + (vx * h1 - vy * h0)
    # backward: f_i += child's force, tau_i = S^T f_i, then to the parent frame
    fx = fy = fz = nx = ny = nz = 0.0
    for i in range(n - 1, -1, -1):
        w = work[i]
        row = cp[i]
        fx += w[W_F]
        fy += w[W_F + 1]
        fz += w[W_F + 2]
        nx += w[W_F + 3]
        ny += w[W_F + 4]
        nz += w[W_F + 5]
        tau[to + i] = (row[C_S] * fx + row[C_S + 1] * fy + row[C_S + 2] * fz
                       + row[C_S + 3] * nx + row[C_S + 4] * ny + row[C_S + 5] * nz)
        e = W_E
        tx = w[e] * fx + w[e + 1] * fy + w[e + 2] * fz
        ty = w[e + 3] * fx + w[e + 4] * fy + w[e + 5] * fz
        tz = w[e + 6] * fx + w[e + 7] * fy + w[e + 8] * fz
        fx, fy, fz = tx, ty, tz
        tx = w[e] * nx + w[e + 1] * ny + w[e + 2] * nz
        ty = w[e + 3] * nx + w[e + 4] * ny + w[e + 5] * nz
        tz = w[e + 6] * nx + w[e + 7] * ny + w[e + 8] * nz
        px, py, pz = w[W_P], w[W_P + 1], w[W_P + 2]
        nx = tx + (py * fz - pz * fy)
        ny = ty + (pz * fx - px * fz)
        nz = tz + (px * fy - py * fx)
    return fx, fy, fz, nx, ny, nz


@nb.njit(cache=True)
def mass_matrix(cp: Array, q: Array, M: Array) -> None:
    """Joint-space mass matrix ``M(q)`` of the chain on a fixed base (``crba.mass_matrix``).

    Parameters
    ----------
    cp : ndarray (n, 117)
        Chain table.
    q : ndarray (n,)
        Joint positions.
    M : ndarray (n, n)
        Filled with ``M(q)``.

    Returns
    -------
    None
    """
    n = cp.shape[0]
    work = np.empty((n + 1, WORK_COLS))
    _poses(cp, q, work)
    _crba(cp, work, M, 0, work[n])


@nb.njit(cache=True)
def rnea(cp: Array, q: Array, qd: Array, qdd: Array, v0: Array, a0: Array, R: Array,
         gravity: Array, tau: Array, base_wrench: Array) -> None:
    """Inverse dynamics on a moving base (``dynamics.rnea.rnea``, one sample).

    Parameters
    ----------
    cp : ndarray (n, 117)
        Chain table.
    q, qd, qdd : ndarray (n,)
        Joint positions, velocities, accelerations (pass zeros for none).
    v0, a0 : ndarray (6,)
        Base twist ``nu`` and ``nu_dot`` (body axes).
    R : ndarray (3, 3)
        Base body-to-world rotation.
    gravity : ndarray (3,)
        World gravity [m/s^2] (zeros: none).
    tau : ndarray (n,)
        Filled with the joint torques / forces.
    base_wrench : ndarray (6,)
        Filled with the wrench the chain exerts on the base (base axes, about its origin).

    Returns
    -------
    None
    """
    n = cp.shape[0]
    work = np.empty((n, WORK_COLS))
    _poses(cp, q, work)
    gx = R[0, 0] * gravity[0] + R[1, 0] * gravity[1] + R[2, 0] * gravity[2]
    gy = R[0, 1] * gravity[0] + R[1, 1] * gravity[1] + R[2, 1] * gravity[2]
    gz = R[0, 2] * gravity[0] + R[1, 2] * gravity[1] + R[2, 2] * gravity[2]
    fB = _rnea(cp, work, qd, qdd, True, v0[0], v0[1], v0[2], v0[3], v0[4], v0[5],
               a0[0], a0[1], a0[2], a0[3], a0[4], a0[5], gx, gy, gz, tau, 0)
    for b in range(6):
        base_wrench[b] = -fB[b]


@nb.njit(cache=True)
def floating_terms(cp: Array, q: Array, qd: Array, nu: Array, IB: Array, IB_rigid: Array,
                   R: Array, gravity: Array, M: Array, h: Array, work: Array) -> None:
    """Mass matrix and bias of a free-floating base with the chain, in one pass.

    ``M`` = :func:`seamanip.dynamics.crba.floating_mass_matrix` with ``base_body = IB``
    and ``h`` = :func:`seamanip.dynamics.forward.floating_bias`: ``h_B = f_chain +
    nu x* IB nu - IB_rigid [g_B; 0]``, ``h_q`` the joint bias at ``nu_dot = 0``. CRBA and
    RNEA on 3x3 rotations, origins and 3x3 inertia blocks (:func:`_congruence`) in the
    caller's work buffer: no allocation.

    Parameters
    ----------
    cp : ndarray (n, 117)
        Chain table.
    q, qd : ndarray (n,)
        Joint positions and velocities.
    nu : ndarray (6,)
        Base twist (body axes).
    IB : ndarray (6, 6)
        Base inertia about its origin (zeros: the base's own terms are elsewhere).
    IB_rigid : ndarray (6, 6)
        Rigid part of the base inertia that gravity acts on (zeros: ``gravity_on_base =
        False`` or a bare inertia matrix).
    R : ndarray (3, 3)
        Base body-to-world rotation.
    gravity : ndarray (3,)
        World gravity [m/s^2] (zeros: none).
    M : ndarray (6 + n, 6 + n)
        Filled with ``M_fb``.
    h : ndarray (6 + n,)
        Filled with ``h_fb``.
    work : ndarray (n + 1, WORK_COLS)
        Work space (:func:`work_buffer`).

    Returns
    -------
    None
    """
    n = cp.shape[0]
    _poses(cp, q, work)
    IcB = work[n]
    for k in range(36):
        IcB[k] = 0.0
    _crba(cp, work, M, 6, IcB)
    for a in range(6):
        for b in range(6):
            M[a, b] = IB[a, b] + IcB[6 * a + b]
    gx = R[0, 0] * gravity[0] + R[1, 0] * gravity[1] + R[2, 0] * gravity[2]
    gy = R[0, 1] * gravity[0] + R[1, 1] * gravity[1] + R[2, 1] * gravity[2]
    gz = R[0, 2] * gravity[0] + R[1, 2] * gravity[1] + R[2, 2] * gravity[2]
    vx, vy, vz, wx, wy, wz = nu[0], nu[1], nu[2], nu[3], nu[4], nu[5]
    fB = _rnea(cp, work, qd, qd, False, vx, vy, vz, wx, wy, wz, 0.0, 0.0, 0.0, 0.0, 0.0,
               0.0, gx, gy, gz, h, 6)
    # nu x* (IB nu) - IB_rigid [g; 0]
    p0 = (IB[0, 0] * vx + IB[0, 1] * vy + IB[0, 2] * vz
          + IB[0, 3] * wx + IB[0, 4] * wy + IB[0, 5] * wz)
    p1 = (IB[1, 0] * vx + IB[1, 1] * vy + IB[1, 2] * vz
          + IB[1, 3] * wx + IB[1, 4] * wy + IB[1, 5] * wz)
    p2 = (IB[2, 0] * vx + IB[2, 1] * vy + IB[2, 2] * vz
          + IB[2, 3] * wx + IB[2, 4] * wy + IB[2, 5] * wz)
    p3 = (IB[3, 0] * vx + IB[3, 1] * vy + IB[3, 2] * vz
          + IB[3, 3] * wx + IB[3, 4] * wy + IB[3, 5] * wz)
    p4 = (IB[4, 0] * vx + IB[4, 1] * vy + IB[4, 2] * vz
          + IB[4, 3] * wx + IB[4, 4] * wy + IB[4, 5] * wz)
    p5 = (IB[5, 0] * vx + IB[5, 1] * vy + IB[5, 2] * vz
          + IB[5, 3] * wx + IB[5, 4] * wy + IB[5, 5] * wz)
    h[0] = fB[0] + (wy * p2 - wz * p1)
    h[1] = fB[1] + (wz * p0 - wx * p2)
    h[2] = fB[2] + (wx * p1 - wy * p0)
    h[3] = fB[3] + ((wy * p5 - wz * p4) + (vy * p2 - vz * p1))
    h[4] = fB[4] + ((wz * p3 - wx * p5) + (vz * p0 - vx * p2))
    h[5] = fB[5] + ((wx * p4 - wy * p3) + (vx * p1 - vy * p0))
    for r in range(6):
        h[r] -= IB_rigid[r, 0] * gx + IB_rigid[r, 1] * gy + IB_rigid[r, 2] * gz


# ----------------------------------------------------------------- RNEA over many samples
# joint-frame table of rnea_batch (pack_rnea), one row per joint
Z_REV, Z_OFF, Z_RC, Z_PC, Z_I, Z_IG = 0, 1, 2, 11, 14, 50
_NZ = 68


def _axis_frame(k: int) -> Array:
    """Rotation whose columns are ``e_{k+1}, e_{k+2}, e_k``: a frame with z along ``e_k``."""
    P = np.zeros((3, 3))
    for col, row in enumerate(((k + 1) % 3, (k + 2) % 3, k)):
        P[row, col] = 1.0
    return P


def pack_rnea(chain: Chain) -> Array:
    """Constants of a chain for :func:`rnea_batch` (cached on the chain; layout ``Z_*``).

    The frames of :func:`seamanip.dynamics.rnea._rnea_chunk` (joint ``i``'s frame before
    and after its motion), each turned by a cyclic permutation of its axes so that the
    joint axis is z: every joint is then a rotation about (or translation along) z, and the
    pose of each joint frame in the previous one is a constant rotation and translation.

    Parameters
    ----------
    chain : Chain
        Any serial chain of revolute and prismatic joints (rigid + added mass links).

    Returns
    -------
    ndarray, shape (n, 68)
        Per joint: revolute flag, joint-variable offset, the rotation ``Rc`` (row-major)
        and position ``pc`` of the joint frame in the previous joint's moved frame (joint
        1: in the base), the total 6x6 inertia and the rigid inertia's first three columns
        (acted on by gravity, 6x3 row-major), both in the moved joint frame.
    """
    cached = chain.__dict__.get("_nb_rnea")
    if cached is not None:
        return cached
    from seamanip.dynamics.rnea import _chain_data

    cd = _chain_data(chain)
    zt = np.zeros((chain.n, _NZ))
    P_prev = np.eye(3)
    for i, jd in enumerate(cd.joints):
        P = _axis_frame(jd.axis)
        B = np.kron(np.eye(2), P)
        Rc, pc = jd.Tc[:3, :3], jd.Tc[:3, 3]
        row = zt[i]
        row[Z_REV] = 1.0 if jd.revolute else 0.0
        row[Z_OFF] = jd.qoff
        row[Z_RC:Z_RC + 9] = (P_prev.T @ Rc @ P).ravel()
        row[Z_PC:Z_PC + 3] = P_prev.T @ pc
        row[Z_I:Z_I + 36] = (B.T @ jd.IJ @ B).ravel()  # a permutation: exact
        row[Z_IG:Z_IG + 18] = (B.T @ jd.IrgJ @ P).ravel()
        P_prev = P
    zt.flags.writeable = False
    object.__setattr__(chain, "_nb_rnea", zt)
    return zt


@nb.njit(cache=True)
def rnea_batch(zt: Array, added_mass: bool, Q: Array, QD: Array, QDD: Array, V0: Array,
               A0: Array, G: Array, RB: Array, TAU: Array, W: Array) -> None:
    """Inverse dynamics on a moving base over ``N`` samples (``dynamics.rnea.rnea``).

    The recursion of :func:`seamanip.dynamics.rnea._rnea_chunk` one sample at a time, in
    joint frames with the joint axis along z (:func:`pack_rnea`): between frames a
    constant 3x3 rotation and translation, then a rotation about z (two rows) or a
    translation along z; scalar locals, no allocation inside the sample loop. Without
    added mass gravity is the fictitious base acceleration ``-[g; 0]``, with it gravity is
    carried as its own vector and acts on the rigid inertia only (as the reference does).

    Parameters
    ----------
    zt : ndarray (n, 68)
        Joint-frame table (:func:`pack_rnea`).
    added_mass : bool
        Whether any link has added mass (``chain.has_added_mass``).
    Q : ndarray (N, n)
        Joint positions.
    QD, QDD : ndarray (N, n) or (0, n)
        Joint velocities and accelerations; zero rows: zero.
    V0, A0 : ndarray (N, 6) or (0, 6)
        Base twist ``nu`` and ``nu_dot`` (body axes); zero rows: zero.
    G : ndarray (N, 3), (1, 3) or (0, 3)
        Gravity [m/s^2]: in base axes if ``RB`` has no rows, else in world axes; one row:
        the same for all samples; zero rows: none.
    RB : ndarray (N, 3, 3) or (0, 3, 3)
        Base body-to-world rotations that turn ``G`` into base axes (``R^T g``).
    TAU : ndarray (N, n)
        Filled with the joint torques / forces.
    W : ndarray (N, 6)
        Filled with the wrench the chain exerts on the base (base axes, about its origin).

    Returns
    -------
    None
    """
    n = zt.shape[0]
    N = Q.shape[0]
    F = np.empty((n, 6))
    CS = np.empty((n, 2))
    has_qd = QD.shape[0] > 0
    has_qdd = QDD.shape[0] > 0
    has_v = V0.shape[0] > 0
    has_a = A0.shape[0] > 0
    has_g = G.shape[0] > 0
    g_rows = G.shape[0] > 1
    rotate_g = RB.shape[0] > 0
    for k in range(N):
        # base state: v = [vx vy vz | wx wy wz], a = [ax ay az | bx by bz], gravity g
        vx = vy = vz = wx = wy = wz = 0.0
        ax = ay = az = bx = by = bz = 0.0
        gx = gy = gz = 0.0
        if has_v:
            vx, vy, vz = V0[k, 0], V0[k, 1], V0[k, 2]
            wx, wy, wz = V0[k, 3], V0[k, 4], V0[k, 5]
        if has_a:
            ax, ay, az = A0[k, 0], A0[k, 1], A0[k, 2]
            bx, by, bz = A0[k, 3], A0[k, 4], A0[k, 5]
        if has_g:
            kg = k if g_rows else 0
            gx, gy, gz = G[kg, 0], G[kg, 1], G[kg, 2]
            if rotate_g:
                R = RB[k]
                tx = R[0, 0] * gx + R[1, 0] * gy + R[2, 0] * gz
                ty = R[0, 1] * gx + R[1, 1] * gy + R[2, 1] * gz
                gz = R[0, 2] * gx + R[1, 2] * gy + R[2, 2] * gz
                gx, gy = tx, ty
            if not added_mass:
                ax -= gx
                ay -= gy
                az -= gz
        for i in range(n):
            row = zt[i]
            qv = Q[k, i] + row[Z_OFF]
            # to the joint frame: v_lin' = Rc^T (v_lin + w x pc), w' = Rc^T w
            r00, r01, r02 = row[Z_RC], row[Z_RC + 1], row[Z_RC + 2]
            r10, r11, r12 = row[Z_RC + 3], row[Z_RC + 4], row[Z_RC + 5]
            r20, r21, r22 = row[Z_RC + 6], row[Z_RC + 7], row[Z_RC + 8]
            px, py, pz = row[Z_PC], row[Z_PC + 1], row[Z_PC + 2]
            tx = vx + (wy * pz - wz * py)
            ty = vy + (wz * px - wx * pz)
            tz = vz + (wx * py - wy * px)
            vx = r00 * tx + r10 * ty + r20 * tz
            vy = r01 * tx + r11 * ty + r21 * tz
            vz = r02 * tx + r12 * ty + r22 * tz
            tx, ty, tz = wx, wy, wz
            wx = r00 * tx + r10 * ty + r20 * tz
            wy = r01 * tx + r11 * ty + r21 * tz
            wz = r02 * tx + r12 * ty + r22 * tz
            tx = ax + (by * pz - bz * py)
            ty = ay + (bz * px - bx * pz)
            tz = az + (bx * py - by * px)
            ax = r00 * tx + r10 * ty + r20 * tz
            ay = r01 * tx + r11 * ty + r21 * tz
            az = r02 * tx + r12 * ty + r22 * tz
            tx, ty, tz = bx, by, bz
            bx = r00 * tx + r10 * ty + r20 * tz
            by = r01 * tx + r11 * ty + r21 * tz
            bz = r02 * tx + r12 * ty + r22 * tz
            if added_mass:
                tx, ty, tz = gx, gy, gz
                gx = r00 * tx + r10 * ty + r20 * tz
                gy = r01 * tx + r11 * ty + r21 * tz
                gz = r02 * tx + r12 * ty + r22 * tz
            qdi = QD[k, i] if has_qd else 0.0
            qddi = QDD[k, i] if has_qdd else 0.0
            if row[Z_REV] > 0.5:
                c = math.cos(qv)
                s = math.sin(qv)
                CS[i, 0] = c
                CS[i, 1] = s
                # Rz(qv)^T on every vector: x' = c x + s y, y' = c y - s x
                tx = c * vx + s * vy
                vy = c * vy - s * vx
                vx = tx
                tx = c * wx + s * wy
                wy = c * wy - s * wx
                wx = tx
                tx = c * ax + s * ay
                ay = c * ay - s * ax
                ax = tx
                tx = c * bx + s * by
                by = c * by - s * bx
                bx = tx
                if added_mass:
                    tx = c * gx + s * gy
                    gy = c * gy - s * gx
                    gx = tx
                # v += S qd, a += v x (S qd) + S qdd with S = [0; e_z]
                wz += qdi
                ax += qdi * vy
                ay -= qdi * vx
                bx += qdi * wy
                by -= qdi * wx
                bz += qddi
            else:
                CS[i, 0] = qv
                # translation by qv e_z: v_lin' = v_lin - qv e_z x w
                vx += qv * wy
                vy -= qv * wx
                ax += qv * by
                ay -= qv * bx
                # v += S qd, a += v x (S qd) + S qdd with S = [e_z; 0]
                vz += qdi
                ax += qdi * wy
                ay -= qdi * wx
                az += qddi
            # f = I a + v x* (I v) (- I_rigid [g; 0])
            for r in range(6):
                o = Z_I + 6 * r
                F[i, r] = (row[o] * ax + row[o + 1] * ay + row[o + 2] * az
                           + row[o + 3] * bx + row[o + 4] * by + row[o + 5] * bz)
            o = Z_I
            h0 = (row[o] * vx + row[o + 1] * vy + row[o + 2] * vz
                  + row[o + 3] * wx + row[o + 4] * wy + row[o + 5] * wz)
            o += 6
            h1 = (row[o] * vx + row[o + 1] * vy + row[o + 2] * vz
                  + row[o + 3] * wx + row[o + 4] * wy + row[o + 5] * wz)
            o += 6
            h2 = (row[o] * vx + row[o + 1] * vy + row[o + 2] * vz
                  + row[o + 3] * wx + row[o + 4] * wy + row[o + 5] * wz)
            o += 6
            h3 = (row[o] * vx + row[o + 1] * vy + row[o + 2] * vz
                  + row[o + 3] * wx + row[o + 4] * wy + row[o + 5] * wz)
            o += 6
            h4 = (row[o] * vx + row[o + 1] * vy + row[o + 2] * vz
                  + row[o + 3] * wx + row[o + 4] * wy + row[o + 5] * wz)
            o += 6
            h5 = (row[o] * vx + row[o + 1] * vy + row[o + 2] * vz
                  + row[o + 3] * wx + row[o + 4] * wy + row[o + 5] * wz)
            F[i, 0] += wy * h2 - wz * h1
            F[i, 1] += wz * h0 - wx * h2
            F[i, 2] += wx * h1 - wy * h0
            F[i, 3] += (wy * h5 - wz * h4) + (vy * h2 - vz * h1)
            F[i, 4] += (wz * h3 - wx * h5) + (vz * h0 - vx * h2)
            F[i, 5] += (wx * h4 - wy * h3) + (vx * h1 - vy * h0)
            if added_mass:
                for r in range(6):
                    o = Z_IG + 3 * r
                    F[i, r] -= row[o] * gx + row[o + 1] * gy + row[o + 2] * gz
        # backward: f_i += child's force, tau_i = S^T f_i, then to the parent frame
        fx = fy = fz = nx = ny = nz = 0.0
        for i in range(n - 1, -1, -1):
            row = zt[i]
            fx += F[i, 0]
            fy += F[i, 1]
            fz += F[i, 2]
            nx += F[i, 3]
            ny += F[i, 4]
            nz += F[i, 5]
            if row[Z_REV] > 0.5:
                TAU[k, i] = nz
                c = CS[i, 0]
                s = CS[i, 1]
                # Rz(qv): x' = c x - s y, y' = s x + c y
                tx = c * fx - s * fy
                fy = s * fx + c * fy
                fx = tx
                tx = c * nx - s * ny
                ny = s * nx + c * ny
                nx = tx
            else:
                TAU[k, i] = fz
                qv = CS[i, 0]
                # n += qv e_z x f_lin
                nx -= qv * fy
                ny += qv * fx
            # force transform to the previous frame: f' = Rc f, n' = Rc n + pc x f'
            r00, r01, r02 = row[Z_RC], row[Z_RC + 1], row[Z_RC + 2]
            r10, r11, r12 = row[Z_RC + 3], row[Z_RC + 4], row[Z_RC + 5]
            r20, r21, r22 = row[Z_RC + 6], row[Z_RC + 7], row[Z_RC + 8]
            px, py, pz = row[Z_PC], row[Z_PC + 1], row[Z_PC + 2]
            tx = r00 * fx + r01 * fy + r02 * fz
            ty = r10 * fx + r11 * fy + r12 * fz
            tz = r20 * fx + r21 * fy + r22 * fz
            fx, fy, fz = tx, ty, tz
            tx = r00 * nx + r01 * ny + r02 * nz
            ty = r10 * nx + r11 * ny + r12 * nz
            tz = r20 * nx + r21 * ny + r22 * nz
            nx = tx + (py * fz - pz * fy)
            ny = ty + (pz * fx - px * fz)
            nz = tz + (px * fy - py * fx)
        W[k, 0] = -fx
        W[k, 1] = -fy
        W[k, 2] = -fz
        W[k, 3] = -nx
        W[k, 4] = -ny
        W[k, 5] = -nz


# --------------------------------------------------------------------------- solvers
@nb.njit(cache=True)
def lu_solve(A: Array, b: Array, x: Array) -> int:
    """Solve ``A x = b`` by Gaussian elimination with partial pivoting (small, dense).

    Parameters
    ----------
    A : ndarray (m, m)
        Matrix (not modified).
    b : ndarray (m,)
        Right-hand side (not modified).
    x : ndarray (m,)
        Filled with the solution.

    Returns
    -------
    int
        0, or 1 if a zero pivot was met (singular matrix).
    """
    m = b.size
    U = A.copy()
    for r in range(m):
        x[r] = b[r]
    for k in range(m):
        p = k
        big = abs(U[k, k])
        for r in range(k + 1, m):
            if abs(U[r, k]) > big:
                big = abs(U[r, k])
                p = r
        if big == 0.0:
            return 1
        if p != k:
            for c in range(k, m):
                t = U[k, c]
                U[k, c] = U[p, c]
                U[p, c] = t
            t = x[k]
            x[k] = x[p]
            x[p] = t
        piv = U[k, k]
        for r in range(k + 1, m):
            l = U[r, k] / piv
            if l != 0.0:
                for c in range(k + 1, m):
                    U[r, c] -= l * U[k, c]
                x[r] -= l * x[k]
    for k in range(m - 1, -1, -1):
        s = x[k]
        for c in range(k + 1, m):
            s -= U[k, c] * x[c]
        x[k] = s / U[k, k]
    return 0


@nb.njit(cache=True)
def kkt_solve(M: Array, f: Array, rows: Array, target: Array, a: Array, lam: Array) -> int:
    """Accelerations with equality constraints on coordinates ``rows``.

    Solves ``M a = f + E lambda``, ``a[rows] = target`` (``E`` the unit columns of
    ``rows``) through the bordered system ``[[M, -E], [E^T, 0]]`` as
    :func:`seamanip.systems.rmp.stick_slip_accelerations` builds it.

    Parameters
    ----------
    M : ndarray (m, m)
        Mass matrix.
    f : ndarray (m,)
        Generalised force.
    rows : ndarray of int64 (c,)
        Constrained coordinates (may be empty).
    target : ndarray (c,)
        Their prescribed accelerations.
    a : ndarray (m,)
        Filled with the accelerations.
    lam : ndarray (>= c,)
        First ``c`` entries filled with the constraint forces.

    Returns
    -------
    int
        Status of :func:`lu_solve`.
    """
    m = f.size
    c = rows.size
    if c == 0:
        return lu_solve(M, f, a)
    K = np.zeros((m + c, m + c))
    rhs = np.empty(m + c)
    for r in range(m):
        for s in range(m):
            K[r, s] = M[r, s]
        rhs[r] = f[r]
    for j in range(c):
        K[rows[j], m + j] = -1.0
        K[m + j, rows[j]] = 1.0
        rhs[m + j] = target[j]
    sol = np.empty(m + c)
    st = lu_solve(K, rhs, sol)
    for r in range(m):
        a[r] = sol[r]
    for j in range(c):
        lam[j] = sol[m + j]
    return st


@nb.njit(cache=True)
def _stick_slip_bordered(M, f, v, jidx, fric, locked, a_lock, friction, a,  # noqa: ANN001, ANN202
                         tau_f, stuck, lam):
    """The stick-slip iteration on the bordered system ``[[M, -E], [E^T, 0]]``.

    Through :func:`kkt_solve` (, LU with partial pivoting, as the reference); arguments as
    :func:`stick_slip_solve`, whose fallback it is.
    """
    n = jidx.size
    nl = locked.size
    m = f.size
    for k in range(n):
        tau_f[k] = 0.0
        stuck[k] = False
    if not friction:
        lam_all = np.empty(nl)
        st = kkt_solve(M, f, locked, a_lock, a, lam_all)
        for j in range(nl):
            lam[j] = lam_all[j]
        return st
    cand = np.empty(n, dtype=np.bool_)
    released = np.zeros(n, dtype=np.bool_)
    for k in range(n):
        qk = v[jidx[k]]
        cand[k] = abs(qk) <= fric[k, F_VTOL]
        if not cand[k]:
            sg = 1.0 if qk > 0.0 else (-1.0 if qk < 0.0 else 0.0)
            dry = fric[k, F_TC] + (fric[k, F_TS] - fric[k, F_TC]) * math.exp(
                -((qk / fric[k, F_VS]) ** 2))
            tau_f[k] = dry * sg + fric[k, F_B] * qk
    rows = np.empty(nl + n, dtype=np.int64)
    target = np.empty(nl + n)
    lam_all = np.empty(nl + n)
    sidx = np.empty(n, dtype=np.int64)
    rhs_f = np.empty(m)
    st = 0
    while True:
        ns = 0
        for k in range(n):
            if cand[k] and not released[k]:
                sidx[ns] = k
                ns += 1
        for j in range(nl):
            rows[j] = locked[j]
            target[j] = a_lock[j]
        for j in range(ns):
            rows[nl + j] = jidx[sidx[j]]
            target[nl + j] = -v[jidx[sidx[j]]] / fric[sidx[j], F_RELAX]
        for r in range(m):
            rhs_f[r] = f[r]
        for k in range(n):
            rhs_f[jidx[k]] -= tau_f[k]
        st = kkt_solve(M, rhs_f, rows[:nl + ns], target[:nl + ns], a, lam_all)
        if ns == 0:
            break
        worst = -1
        big = 0.0
        for j in range(ns):
            ex = abs(-lam_all[nl + j]) - fric[sidx[j], F_BREAK]
            if worst < 0 or ex > big:
                big = ex
                worst = j
        if big <= 0.0:
            for j in range(ns):
                tau_f[sidx[j]] = -lam_all[nl + j]
            break
        k = sidx[worst]
        released[k] = True
        need = -lam_all[nl + worst]
        sg = 1.0 if need > 0.0 else (-1.0 if need < 0.0 else 0.0)
        tau_f[k] = sg * fric[k, F_BREAK]
    for j in range(nl):
        lam[j] = lam_all[j]
    for k in range(n):
        stuck[k] = cand[k] and not released[k]
    return st


def solve_work_size(m: int, n: int, nl: int) -> int:
    """Size of the work vector of :func:`stick_slip_solve`.

    Parameters
    ----------
    m : int
        Coordinates.
    n : int
        Friction joints.
    nl : int
        Locked coordinates.

    Returns
    -------
    int
        ``m (m + c + 1) + c (c + 4) + 3 n`` with ``c = nl + n``.
    """
    c = nl + n
    return m * (m + c + 1) + c * (c + 4) + 3 * n


@nb.njit(cache=True)
def _cholesky(A, L, o, m, stride):  # noqa: ANN001, ANN202
    """Lower Cholesky factor of ``A`` (m x m) into ``L[o + stride r + c]``.

    Returns 1 if ``A`` is not positive definite.
    """
    for j in range(m):
        s = A[j, j]
        for k in range(j):
            s -= L[o + stride * j + k] * L[o + stride * j + k]
        if not s > 0.0:
            return 1
        d = math.sqrt(s)
        L[o + stride * j + j] = d
        for r in range(j + 1, m):
            t = A[r, j]
            for k in range(j):
                t -= L[o + stride * r + k] * L[o + stride * j + k]
            L[o + stride * r + j] = t / d
    return 0


@nb.njit(cache=True)
def _cholesky_inplace(L, o, m):  # noqa: ANN001, ANN202
    """Lower Cholesky factor of the m x m matrix at ``L[o:o + m m]`` (row-major), in place.

    Returns 1 if it is not positive definite.
    """
    for j in range(m):
        s = L[o + m * j + j]
        for k in range(j):
            s -= L[o + m * j + k] * L[o + m * j + k]
        if not s > 0.0:
            return 1
        d = math.sqrt(s)
        L[o + m * j + j] = d
        for r in range(j + 1, m):
            t = L[o + m * r + j]
            for k in range(j):
                t -= L[o + m * r + k] * L[o + m * j + k]
            L[o + m * r + j] = t / d
    return 0


@nb.njit(cache=True)
def _chol_solve(L, o, m, stride, x, xo):  # noqa: ANN001, ANN202
    """``x[xo:xo + m] <- (L L^T)^{-1} x[xo:xo + m]`` in place."""
    for r in range(m):
        s = x[xo + r]
        for k in range(r):
            s -= L[o + stride * r + k] * x[xo + k]
        x[xo + r] = s / L[o + stride * r + r]
    for r in range(m - 1, -1, -1):
        s = x[xo + r]
        for k in range(r + 1, m):
            s -= L[o + stride * k + r] * x[xo + k]
        x[xo + r] = s / L[o + stride * r + r]


@nb.njit(cache=True)
def stick_slip_solve(M: Array, f: Array, v: Array, jidx: Array, fric: Array, locked: Array,
                     a_lock: Array, friction: bool, a: Array, tau_f: Array, stuck: Array,
                     lam: Array, work: Array) -> int:
    """Accelerations with stick-slip joints and locked coordinates.

    The iteration of :func:`seamanip.systems.rmp.stick_slip_accelerations`: joints
    outside their stick band get the slip friction, joints inside it are first held
    (``a_j = -v_j / tau_relax``), a held joint needing more than its breakaway torque is
    released (largest excess first) with the breakaway torque, and the solve repeated.
    With ``friction`` False: the locked solve only (``rov_system._solve``).

    Each solve of ``M a = f + E lambda``, ``E^T a = target`` goes through one Cholesky
    factor ``M = L L^T`` per call (``M`` is a mass matrix: symmetric positive definite):
    ``a = y + Z lambda`` with ``y = M^-1 f``, ``Z = M^-1 E`` (computed once for every
    coordinate that may be constrained) and ``(E^T Z) lambda = target - E^T y``, a
    Cholesky solve of the held set's size; without held joints or locks, ``a = y``. The
    same solution as the bordered system of the reference (to rounding). Should a pivot
    not be positive, the call falls back to that bordered system (:func:`kkt_solve`).

    Parameters
    ----------
    M : ndarray (m, m)
        Mass matrix (symmetric; only its lower triangle is read by the Cholesky path).
    f : ndarray (m,)
        Generalised force without joint friction.
    v : ndarray (m,)
        Generalised velocity.
    jidx : ndarray of int64 (n,)
        Coordinates of the friction joints (distinct from ``locked``).
    fric : ndarray (n, 7)
        Friction table (:func:`pack_frictions`).
    locked : ndarray of int64 (l,)
        Locked coordinates.
    a_lock : ndarray (l,)
        Their prescribed accelerations.
    friction : bool
        Joint friction on.
    a : ndarray (m,)
        Filled with the accelerations.
    tau_f : ndarray (n,)
        Filled with the friction torques (subtracted from the drives).
    stuck : ndarray of bool (n,)
        Filled with the sticking flags.
    lam : ndarray (l,)
        Filled with the constraint forces of the locked coordinates.
    work : ndarray (>= solve_work_size(m, n, l),)
        Work space.

    Returns
    -------
    int
        0, or 1 if the (fallback) solve met a zero pivot (singular matrix).
    """
    n = jidx.size
    nl = locked.size
    m = f.size
    c = nl + n
    # work layout: L (m m), Z (m c), y (m), E^T Z factored in place (c c), t (c), lam (c),
    # rows (c), col (c), flags cand / released (n), held index (n)
    oL = 0
    oZ = m * m
    oy = oZ + m * c
    oLS = oy + m
    ot = oLS + c * c
    olam = ot + c
    orow = olam + c
    ocol = orow + c
    ocand = ocol + c
    orel = ocand + n
    osid = orel + n
    if _cholesky(M, work, oL, m, m) != 0:
        return _stick_slip_bordered(M, f, v, jidx, fric, locked, a_lock, friction, a,
                                    tau_f, stuck, lam)
    nz = 0  # Z columns: locked coordinates, then the candidate joints
    for j in range(nl):
        work[ocol + j] = nz
        nz += 1
    for k in range(n):
        tau_f[k] = 0.0
        stuck[k] = False
        work[orel + k] = 0.0
        cand = False
        if friction:
            qk = v[jidx[k]]
            cand = abs(qk) <= fric[k, F_VTOL]
            if not cand:
                sg = 1.0 if qk > 0.0 else (-1.0 if qk < 0.0 else 0.0)
                dry = fric[k, F_TC] + (fric[k, F_TS] - fric[k, F_TC]) * math.exp(
                    -((qk / fric[k, F_VS]) ** 2))
                tau_f[k] = dry * sg + fric[k, F_B] * qk
        work[ocand + k] = 1.0 if cand else 0.0
        if cand:
            work[ocol + nl + k] = nz
            nz += 1
    # Z = M^-1 E for those coordinates
    for j in range(nz):
        o = oZ + m * j
        for r in range(m):
            work[o + r] = 0.0
    for j in range(nl):
        work[oZ + m * int(work[ocol + j]) + locked[j]] = 1.0
    for k in range(n):
        if work[ocand + k] > 0.5:
            work[oZ + m * int(work[ocol + nl + k]) + jidx[k]] = 1.0
    for j in range(nz):
        _chol_solve(work, oL, m, m, work, oZ + m * j)
    while True:
        # y = M^-1 (f - friction torques)
        for r in range(m):
            work[oy + r] = f[r]
        for k in range(n):
            work[oy + jidx[k]] -= tau_f[k]
        _chol_solve(work, oL, m, m, work, oy)
        # the constrained set: locks, then the held joints
        cs = 0
        for j in range(nl):
            work[orow + cs] = j  # index into the Z columns' list
            work[ot + cs] = a_lock[j]
            cs += 1
        ns = 0
        for k in range(n):
            if work[ocand + k] > 0.5 and work[orel + k] < 0.5:
                work[osid + ns] = k
                ns += 1
                work[orow + cs] = nl + k
                work[ot + cs] = -v[jidx[k]] / fric[k, F_RELAX]
                cs += 1
        for r in range(m):
            a[r] = work[oy + r]
        if cs > 0:
            # S = E^T Z (c x c), t -= E^T y, S lambda = t, a += Z lambda
            for p in range(cs):
                ip = int(work[orow + p])
                rp = locked[ip] if ip < nl else jidx[ip - nl]
                work[ot + p] -= work[oy + rp]
                for s in range(p + 1):
                    iq = int(work[orow + s])
                    work[oLS + cs * p + s] = work[oZ + m * int(work[ocol + iq]) + rp]
            if _cholesky_inplace(work, oLS, cs) != 0:
                return _stick_slip_bordered(M, f, v, jidx, fric, locked, a_lock, friction,
                                            a, tau_f, stuck, lam)
            for p in range(cs):
                work[olam + p] = work[ot + p]
            _chol_solve(work, oLS, cs, cs, work, olam)
            for s in range(cs):
                o = oZ + m * int(work[ocol + int(work[orow + s])])
                ls = work[olam + s]
                for r in range(m):
                    a[r] += work[o + r] * ls
        if ns == 0:
            break
        worst = -1
        big = 0.0
        for j in range(ns):
            ex = abs(-work[olam + nl + j]) - fric[int(work[osid + j]), F_BREAK]
            if worst < 0 or ex > big:
                big = ex
                worst = j
        if big <= 0.0:
            for j in range(ns):
                tau_f[int(work[osid + j])] = -work[olam + nl + j]
            break
        k = int(work[osid + worst])
        work[orel + k] = 1.0
        need = -work[olam + nl + worst]
        sg = 1.0 if need > 0.0 else (-1.0 if need < 0.0 else 0.0)
        tau_f[k] = sg * fric[k, F_BREAK]
    for j in range(nl):
        lam[j] = work[olam + j]
    for k in range(n):
        stuck[k] = work[ocand + k] > 0.5 and work[orel + k] < 0.5
    return 0
