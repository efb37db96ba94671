"""Compiled (numba) kernels of the lumped-mass tether: forces, RK4 loops, end loads.

The same model as :mod:`seamanip.tether.lumped_mass` (paper 000 eq. 5, MoorDyn's lumped-mass
line: tension-only axial springs with internal damping, Morison drag normal/tangential on
the velocity relative to the current, added mass, weight and buoyancy, optional discrete
elastica bending and seabed spring-damper, optional clump on a free running end), written
as ``numba.njit(cache=True)`` loops. The numpy functions stay the reference; the kernels
repeat their floating-point operations in the same order, and
``tests/tether/test_numba_kernel.py`` checks them equal to 1e-12 relative on random states
(slack segments, seabed contact, current, bending, clump) and a 5 s integration to 1e-10.

Why hand-written: the numpy right-hand side costs ~55-70 us per evaluation in array-call
overhead for a 50-segment line (MoorDyn's C++ ~10 us); an explicit scheme at the stable
step (1.65 ms for the 100 m / 50-segment line) needs ~145 000 of them per simulated minute.
A compiled loop does one in ~2 us and runs whole stretches of RK4 steps without returning
to Python.

Fast entry points (for coupled systems, e.g. :mod:`seamanip.systems.rov_system`)
-------------------------------------------------------------------------------
* :func:`rhs_fast` (``model, y, inputs``) and :func:`end_loads_fast` - drop-in for
  :func:`~seamanip.tether.lumped_mass.rhs` / :func:`~seamanip.tether.lumped_mass.end_loads`
  (same arguments and results; CPU per call for 50 segments: 6.8 us vs 49 us for
  ``rhs``, 9.5 us for ``end_loads_fast``; ~3 us of it is the kernel, the rest Python
  call overhead). :func:`rhs_and_end_loads_fast` gives both from one evaluation.
* :func:`integrate_rk4_fixed` (``model, y, n_steps, dt, top=, bottom=, length=, current=,
  s0=``) - ``n_steps`` classical RK4 steps of size ``dt`` in one compiled call. The ends and
  the free length are polynomials in the local time ``s`` (up to cubic: coefficient rows
  ``c_0..c_3``, ``p(s) = sum_k c_k s^k``, velocity the derivative), ``s`` running from
  ``s0`` to ``s0 + n_steps dt``; :func:`hermite_coefficients` builds the cubic through
  positions and velocities at both ends of a coupling step. Returns the final state, the
  end loads at the final time and the **RK4-quadrature averages** of the end forces over
  the stretch (``(1/T) sum h/6 (F_1 + 2 F_2 + 2 F_3 + F_4)``: the impulse the tether gave
  its attachments, consistent with its own momentum update).

Example: a coupled system's sub-cycle over a macro step ``H`` in which the attachment point
follows ``p0 + v0 s + a0 s^2 / 2`` and the free length ``Lw + Lwd s``::

    half = integrate_rk4_fixed(tm, y, m_sub // 2, H / m_sub, top=top,
                               bottom=[p0, v0, 0.5 * a0], length=[Lw, Lwd], current=cur)
    end = integrate_rk4_fixed(tm, half.y, m_sub - m_sub // 2, H / m_sub, top=top,
                              bottom=[p0, v0, 0.5 * a0], length=[Lw, Lwd], current=cur,
                              s0=(m_sub // 2) * H / m_sub)
    # half.loads / end.loads: EndLoads at H/2 and H; end.y: the new tether state

Parameters are packed once per model (:func:`model_params`, cached on the frozen model).
The first call compiles (or loads from numba's on-disk cache: compiled once per machine).
"""

from __future__ import annotations

from dataclasses import dataclass

import numba as nb
import numpy as np
from numpy.typing import ArrayLike, NDArray

from seamanip.tether.lumped_mass import EndLoads, TetherInputs, TetherModel
from seamanip.tether.splash_zone import (
    SampledWaves,
    WaveField,
    sampled_nodes_kernel,
    wave_nodes_kernel,
)

Array = NDArray[np.float64]

__all__ = [
    "model_params",
    "rhs_fast",
    "end_loads_fast",
    "rhs_and_end_loads_fast",
    "hermite_coefficients",
    "poly_coefficients",
    "FixedRun",
    "integrate_rk4_fixed",
    "warm_up",
    "rhs_end",
    "rk4_stretch",
    "rhs_end_waves",
    "rk4_stretch_waves",
]

# indices into the parameter vector
_EA, _BA, _EI, _W, _CAN, _CAT, _CWZ, _CKP, _CKQ, _SLACKD, _BED, _BEDZ, _KB, _CB, _D, \
    _WINCH, _LREF, _FREE, _EBM, _EBA, _EBW, _EBCD, _EBDRAG, _G, _RHOA, _RHOVB, _NP = range(27)


def model_params(model: TetherModel) -> Array:
    """Scalar parameters of ``model`` for the kernels (cached on the model).

    The products are formed in the same order as in
    :func:`seamanip.tether.lumped_mass._length_terms`, so the kernels reproduce the numpy
    reference to rounding.

    Parameters
    ----------
    model : TetherModel

    Returns
    -------
    ndarray (27,)
        (entries 0-22 as before waves; 23-25: ``g``, ``rho A``, ``rho V_body``).
    """
    c = model.__dict__.get("_nb_params")
    if c is not None:
        return c
    ln = model.line
    rho = model.rho_water
    A = ln.area
    P = np.zeros(_NP)
    P[_EA] = ln.EA
    P[_BA] = model.BA
    P[_EI] = ln.EI
    P[_W] = ln.mass_per_length
    P[_CAN] = rho * ln.Ca_n * A
    P[_CAT] = rho * ln.Ca_t * A
    P[_CWZ] = (ln.mass_per_length - rho * A) * model.g
    P[_CKP] = 0.5 * rho * ln.Cd_n * ln.diameter
    P[_CKQ] = 0.5 * rho * ln.Cd_t * np.pi * ln.diameter
    P[_SLACKD] = 1.0 if model.damping_in_slack else 0.0
    P[_BED] = 0.0 if model.seabed_depth is None else 1.0
    P[_BEDZ] = 0.0 if model.seabed_depth is None else float(model.seabed_depth)
    P[_KB] = model.seabed_stiffness
    P[_CB] = model.seabed_damping
    P[_D] = ln.diameter
    P[_WINCH] = 1.0 if model.payout == "winch" else 0.0
    P[_LREF] = model.l_ref
    P[_G] = model.g
    P[_RHOA] = rho * A
    eb = model.end_body
    if eb is not None:
        P[_FREE] = 1.0
        P[_EBM] = eb.mass
        P[_EBA] = rho * eb.Ca * eb.volume
        P[_EBW] = (eb.mass - rho * eb.volume) * model.g
        P[_EBCD] = 0.5 * rho * eb.CdA
        P[_EBDRAG] = 1.0 if eb.CdA > 0 else 0.0
        P[_RHOVB] = rho * eb.volume
    P.flags.writeable = False
    object.__setattr__(model, "_nb_params", P)
    return P


# --------------------------------------------------------------------------- kernels


@nb.njit(cache=True)
def _lengths(P, N, L, Ld, l, ldot, lnode):  # noqa: ANN001, ANN202
    """Rest lengths, their rates and node lengths (as ``TetherModel.rest_lengths``)."""
    if P[_WINCH] > 0.5:
        lr = P[_LREF]
        for j in range(N):
            l[j] = lr
            ldot[j] = 0.0
        l[0] = L - (N - 1) * lr
        ldot[0] = Ld
    else:
        for j in range(N):
            l[j] = L / N
            ldot[j] = Ld / N
    for i in range(N):
        lnode[i] = 0.5 * l[i]
    lnode[N] = 0.0
    for i in range(1, N + 1):
        lnode[i] += 0.5 * l[i - 1]


@nb.njit(cache=True)
def _mass_matrix_into(P, N, i, lnode, q, out, o, wet_i=1.0):  # noqa: ANN001, ANN202
    """``(m + a_n) I + (a_t - a_n) q q^T`` of node ``i`` into ``out[o:o+9]`` (dry: ``m I``)."""
    mass = P[_W] * lnode[i]
    a_n = P[_CAN] * lnode[i]
    a_t = P[_CAT] * lnode[i]
    if P[_FREE] > 0.5 and i == N:
        mass += P[_EBM]
        a_n += P[_EBA]
        a_t += P[_EBA]
    if wet_i < 0.5:
        a_n = 0.0
        a_t = 0.0
    for a in range(3):
        for b in range(3):
            out[o + 3 * a + b] = (a_t - a_n) * (q[i, a] * q[i, b]) \
                + (mass + a_n if a == b else 0.0)


@nb.njit(cache=True)
def _length_terms(P, N, L, Ld, l, ldot, lnode, wzn, inv_mn, d_inv):  # noqa: ANN001, ANN202
    """Per-node constants of a free length (as ``lumped_mass._length_terms``)."""
    _lengths(P, N, L, Ld, l, ldot, lnode)
    w = P[_W]
    can = P[_CAN]
    cat = P[_CAT]
    cwz = P[_CWZ]
    free = P[_FREE] > 0.5
    for i in range(N + 1):
        mass = w * lnode[i]
        a_n = can * lnode[i]
        a_t = cat * lnode[i]
        wz = cwz * lnode[i]
        if free and i == N:
            mass += P[_EBM]
            a_n += P[_EBA]
            a_t += P[_EBA]
            wz += P[_EBW]
        wzn[i] = wz
        imn = 1.0 / (mass + a_n)
        inv_mn[i] = imn
        d_inv[i] = 1.0 / (mass + a_t) - imn


@nb.njit(cache=True)
def _forces(P, N, r, v, cur, F, q, T, inv_mn, d_inv, l, ldot, lnode, wzn, lstr, e, pw,  # noqa: ANN001, ANN202, E501
            W, wdepth, tw, wet, uw, aw, imn_w, dinv_w, K, kf):
    """Net node forces ``F`` (no inertia), tangents ``q``, tensions ``T``, inverse masses.

    Mirrors :func:`seamanip.tether.lumped_mass.node_forces` operation by operation; the
    length terms (``l, ldot, lnode, wzn, inv_mn, d_inv``) come from :func:`_length_terms`.
    ``pw`` receives the power dissipated by drag (``-sum D.v``) and by internal damping
    (``sum (T - T_el) eps' l``), as ``lumped_mass.dissipation_rates``.

    Waves (splash zone, :mod:`seamanip.tether.splash_zone`): ``W`` (M, 6) packed
    components (M = 0: still water, the code path without waves), ``wdepth`` the depth,
    ``tw`` the time; ``wet``, ``uw``, ``aw`` receive the nodes' wetness and fluid
    kinematics and ``imn_w``, ``dinv_w`` the inverse masses with dry nodes' added mass
    removed (use them instead of ``inv_mn``, ``d_inv`` when M > 0). Sampled waves
    (:class:`~seamanip.tether.splash_zone.SampledWaves`): ``K`` (2, N + 1, 7) with
    ``kf`` the fraction of its step (``K`` with no rows: not sampled; then ``W`` is used).
    """
    p_drag = 0.0
    p_damp = 0.0
    EA = P[_EA]
    BA = P[_BA]
    # axial: tension only, internal damping
    for j in range(N):
        dx = r[j + 1, 0] - r[j, 0]
        dy = r[j + 1, 1] - r[j, 1]
        dz = r[j + 1, 2] - r[j, 2]
        ls = np.sqrt(dx * dx + dy * dy + dz * dz)
        lstr[j] = ls
        ex = dx / ls
        ey = dy / ls
        ez = dz / ls
        e[j, 0] = ex
        e[j, 1] = ey
        e[j, 2] = ez
        lsdot = (ex * (v[j + 1, 0] - v[j, 0]) + ey * (v[j + 1, 1] - v[j, 1])
                 + ez * (v[j + 1, 2] - v[j, 2]))
        inv_l = 1.0 / l[j]
        eps = ls * inv_l - 1.0
        eps_dot = lsdot * inv_l - ls * (ldot[j] / (l[j] * l[j]))
        t_el = EA * eps if eps > 0.0 else 0.0
        if P[_SLACKD] > 0.5:
            tt = t_el + BA * eps_dot
        elif eps > 0.0:
            tt = max(t_el + BA * eps_dot, 0.0)
        else:
            tt = 0.0
        T[j] = tt
        p_damp += (tt - t_el) * eps_dot * l[j]
    for k in range(3):
        F[0, k] = T[0] * e[0, k]
        F[N, k] = -(T[N - 1] * e[N - 1, k])
    for i in range(1, N):
        for k in range(3):
            F[i, k] = T[i] * e[i, k] - T[i - 1] * e[i - 1, k]
    # weight and buoyancy
    free = P[_FREE] > 0.5
    waves = W.shape[0] > 0 or K.shape[0] > 0
    if waves:
        if K.shape[0] > 0:
            sampled_nodes_kernel(K, kf, r, wet, uw, aw)
        else:
            wave_nodes_kernel(W, wdepth, tw, r, wet, uw, aw)
        for i in range(N + 1):
            if wet[i] > 0.5:
                F[i, 2] += wzn[i]
                imn_w[i] = inv_mn[i]
                dinv_w[i] = d_inv[i]
            else:  # dry: weight in air, structural mass only
                mass = P[_W] * lnode[i]
                if free and i == N:
                    mass += P[_EBM]
                F[i, 2] += mass * P[_G]
                imn_w[i] = 1.0 / mass
                dinv_w[i] = 0.0
    else:
        for i in range(N + 1):
            F[i, 2] += wzn[i]
    # node tangents
    for k in range(3):
        q[0, k] = e[0, k]
        q[N, k] = e[N - 1, k]
    for i in range(1, N):
        dx = r[i + 1, 0] - r[i - 1, 0]
        dy = r[i + 1, 1] - r[i - 1, 1]
        dz = r[i + 1, 2] - r[i - 1, 2]
        n = np.sqrt(dx * dx + dy * dy + dz * dz)
        q[i, 0] = dx / n
        q[i, 1] = dy / n
        q[i, 2] = dz / n
    # Morison drag on the velocity relative to the current
    ckp = P[_CKP]
    ckq = P[_CKQ]
    d_x = d_y = d_z = 0.0
    ic = 1 if cur.shape[0] > 1 else 0  # uniform current: one row
    for i in range(N + 1):
        ux = cur[ic * i, 0] - v[i, 0]
        uy = cur[ic * i, 1] - v[i, 1]
        uz = cur[ic * i, 2] - v[i, 2]
        if waves:
            ux = ux + uw[i, 0]
            uy = uy + uw[i, 1]
            uz = uz + uw[i, 2]
        uq = ux * q[i, 0] + uy * q[i, 1] + uz * q[i, 2]
        px = ux - uq * q[i, 0]
        py = uy - uq * q[i, 1]
        pz = uz - uq * q[i, 2]
        cp = (ckp * lnode[i]) * np.sqrt(px * px + py * py + pz * pz)
        cq = (ckq * lnode[i]) * abs(uq) * uq
        Dx = cp * px + cq * q[i, 0]
        Dy = cp * py + cq * q[i, 1]
        Dz = cp * pz + cq * q[i, 2]
        if waves:
            if wet[i] < 0.5:
                Dx = 0.0
                Dy = 0.0
                Dz = 0.0
            else:  # Froude-Krylov + added mass on the fluid acceleration (before drag)
                fk = P[_RHOA] * lnode[i]
                a_n = P[_CAN] * lnode[i]
                a_t = P[_CAT] * lnode[i]
                if free and i == N:
                    fk += P[_RHOVB]
                    a_n += P[_EBA]
                    a_t += P[_EBA]
                aq = aw[i, 0] * q[i, 0] + aw[i, 1] * q[i, 1] + aw[i, 2] * q[i, 2]
                cm = fk + a_n
                ct = (a_t - a_n) * aq
                for kk in range(3):
                    F[i, kk] += cm * aw[i, kk] + ct * q[i, kk]
        F[i, 0] += Dx
        F[i, 1] += Dy
        F[i, 2] += Dz
        p_drag -= Dx * v[i, 0] + Dy * v[i, 1] + Dz * v[i, 2]
        if free and i == N and P[_EBDRAG] > 0.5 and (not waves or wet[i] > 0.5):
            # clump drag, added after the seabed below as in the reference
            c = P[_EBCD] * np.sqrt(ux * ux + uy * uy + uz * uz)
            d_x = c * ux
            d_y = c * uy
            d_z = c * uz
    # bending (discrete elastica), three passes in the reference's order
    EI = P[_EI]
    if EI > 0.0:
        for a in range(N - 1):
            c = e[a, 0] * e[a + 1, 0] + e[a, 1] * e[a + 1, 1] + e[a, 2] * e[a + 1, 2]
            k = EI / lnode[a + 1]
            for kk in range(3):
                ga = (e[a + 1, kk] - c * e[a, kk]) / lstr[a]
                F[a, kk] -= k * ga
        for a in range(N - 1):
            c = e[a, 0] * e[a + 1, 0] + e[a, 1] * e[a + 1, 1] + e[a, 2] * e[a + 1, 2]
            k = EI / lnode[a + 1]
            for kk in range(3):
                ga = (e[a + 1, kk] - c * e[a, kk]) / lstr[a]
                gb = (e[a, kk] - c * e[a + 1, kk]) / lstr[a + 1]
                F[a + 1, kk] += k * (ga - gb)
        for a in range(N - 1):
            c = e[a, 0] * e[a + 1, 0] + e[a, 1] * e[a + 1, 1] + e[a, 2] * e[a + 1, 2]
            k = EI / lnode[a + 1]
            for kk in range(3):
                gb = (e[a, kk] - c * e[a + 1, kk]) / lstr[a + 1]
                F[a + 2, kk] += k * gb
    # seabed spring-damper
    if P[_BED] > 0.5:
        zb = P[_BEDZ]
        kb = P[_KB]
        cb = P[_CB]
        d = P[_D]
        for i in range(N + 1):
            pen = r[i, 2] - zb
            if pen > 0.0:
                F[i, 2] -= (kb * pen + cb * v[i, 2]) * d * lnode[i]
    if free and P[_EBDRAG] > 0.5:
        F[N, 0] += d_x
        F[N, 1] += d_y
        F[N, 2] += d_z
        p_drag -= d_x * v[N, 0] + d_y * v[N, 1] + d_z * v[N, 2]
    pw[0] = p_drag
    pw[1] = p_damp


@nb.njit(cache=True)
def _accel_into(y, N, m, F, q, inv_mn, d_inv, out):  # noqa: ANN001, ANN202
    """``out = [v_free; a_free]`` from forces (as ``lumped_mass._accel_lt``)."""
    n3 = 3 * m
    for k in range(n3):
        out[k] = y[n3 + k]
    for a in range(m):
        i = a + 1
        qF = q[i, 0] * F[i, 0] + q[i, 1] * F[i, 1] + q[i, 2] * F[i, 2]
        c = qF * d_inv[i]
        for k in range(3):
            out[n3 + 3 * a + k] = F[i, k] * inv_mn[i] + c * q[i, k]


@nb.njit(cache=True)
def _fill_nodes(y, N, m, free, tp, tv, bp, bv, r, v):  # noqa: ANN001, ANN202
    n3 = 3 * m
    for k in range(3):
        r[0, k] = tp[k]
        v[0, k] = tv[k]
    for a in range(m):
        for k in range(3):
            r[a + 1, k] = y[3 * a + k]
            v[a + 1, k] = y[n3 + 3 * a + k]
    if not free:
        for k in range(3):
            r[N, k] = bp[k]
            v[N, k] = bv[k]


@nb.njit(cache=True)
def _rhs_end_kernel(P, N, m, y, tp, tv, bp, bv, cur, L, Ld, out, ends, W, wdepth, tw, K, kf):  # noqa: ANN001, ANN202, E501
    """One evaluation: state derivative into ``out``, end quantities into ``ends``.

    ``ends`` (38): F_0, F_N, T_0, T_N-1, q_0, q_N, inv_mn0, d_inv0, inv_mnN, d_invN, (2
    unused), M_0 (9), M_N (9). ``W, wdepth, tw``: waves (M = 0 rows: none), ``K, kf``
    sampled waves (no rows: none), as in :func:`_forces`.
    """
    r = np.empty((N + 1, 3))
    v = np.empty((N + 1, 3))
    F = np.empty((N + 1, 3))
    q = np.empty((N + 1, 3))
    T = np.empty(N)
    inv_mn = np.empty(N + 1)
    d_inv = np.empty(N + 1)
    l = np.empty(N)
    ldot = np.empty(N)
    lnode = np.empty(N + 1)
    wzn = np.empty(N + 1)
    lstr = np.empty(N)
    e = np.empty((N, 3))
    free = P[_FREE] > 0.5
    waves = W.shape[0] > 0 or K.shape[0] > 0
    if waves:
        wet = np.ones(N + 1)
        uw = np.zeros((N + 1, 3))
        aw = np.zeros((N + 1, 3))
        imn_w = np.empty(N + 1)
        dinv_w = np.empty(N + 1)
    else:  # never read or written without waves: typed placeholders, no allocation
        wet = lnode
        uw = F
        aw = F
        imn_w = lnode
        dinv_w = lnode
    _fill_nodes(y, N, m, free, tp, tv, bp, bv, r, v)
    _length_terms(P, N, L, Ld, l, ldot, lnode, wzn, inv_mn, d_inv)
    _forces(P, N, r, v, cur, F, q, T, inv_mn, d_inv, l, ldot, lnode, wzn, lstr, e,
            np.empty(2), W, wdepth, tw, wet, uw, aw, imn_w, dinv_w, K, kf)
    if waves:
        inv_mn = imn_w
        d_inv = dinv_w
    _accel_into(y, N, m, F, q, inv_mn, d_inv, out)
    for k in range(3):
        ends[k] = F[0, k]
        ends[3 + k] = F[N, k]
        ends[8 + k] = q[0, k]
        ends[11 + k] = q[N, k]
    ends[6] = T[0]
    ends[7] = T[N - 1]
    ends[14] = inv_mn[0]
    ends[15] = d_inv[0]
    ends[16] = inv_mn[N]
    ends[17] = d_inv[N]
    _mass_matrix_into(P, N, 0, lnode, q, ends, 20, wet[0] if waves else 1.0)
    _mass_matrix_into(P, N, N, lnode, q, ends, 29, wet[N] if waves else 1.0)


@nb.njit(cache=True)
def _poly(c, s, out_p, out_v):  # noqa: ANN001, ANN202
    """Position ``sum c_k s^k`` and velocity (rows of ``c`` are powers, columns axes)."""
    nk = c.shape[0]
    for a in range(c.shape[1]):
        p = c[nk - 1, a]
        for k in range(nk - 2, -1, -1):
            p = p * s + c[k, a]
        dv = 0.0
        for k in range(nk - 1, 0, -1):
            dv = dv * s + k * c[k, a]
        out_p[a] = p
        out_v[a] = dv


@nb.njit(cache=True)
def _rk4_loop(P, N, m, y0, s0, n_steps, h, topc, botc, lenc, cur, res, W, wdepth, t0, K, kt0, kH):  # noqa: ANN001, ANN202, E501
    """``n_steps`` RK4 steps from local time ``s0``; returns ``(y, finite)``.

    Waves (``W`` with M > 0 rows, :func:`_forces`) are evaluated at the absolute time
    ``t0 + s``; sampled waves (``K`` with rows) at the fraction ``(t0 + s - kt0) / kH`` of
    their step.

    ``res`` (26): mean F_0 (3), mean F_N (3), mean abs F_0, final F_0 (3), final F_N (3),
    final T_0, final T_N-1, final abs F_0, final q_0 (3), q_N (3), inv_mn0, d_inv0,
    inv_mnN, d_invN; then (30) the integrals over the stretch of the drag and damping
    dissipation, of the material power ``-w_wet z_0 L'`` and of ``abs F_0 L'``.
    """
    n = y0.size
    y = y0.copy()
    yt = np.empty(n)
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    r = np.empty((N + 1, 3))
    v = np.empty((N + 1, 3))
    F = np.empty((N + 1, 3))
    q = np.empty((N + 1, 3))
    T = np.empty(N)
    inv_mn = np.empty(N + 1)
    d_inv = np.empty(N + 1)
    l = np.empty(N)
    ldot = np.empty(N)
    lnode = np.empty(N + 1)
    wzn = np.empty(N + 1)
    lstr = np.empty(N)
    e = np.empty((N, 3))
    L_last = np.nan
    Ld_last = np.nan
    tp = np.empty(3)
    tv = np.empty(3)
    bp = np.empty(3)
    bv = np.empty(3)
    Lp = np.empty(1)
    Lv = np.empty(1)
    free = P[_FREE] > 0.5
    acc = np.zeros(11)
    pw = np.empty(2)
    wts = (1.0, 2.0, 2.0, 1.0)
    waves = W.shape[0] > 0 or K.shape[0] > 0
    wet = np.ones(N + 1)
    uw = np.zeros((N + 1, 3))
    aw = np.zeros((N + 1, 3))
    imn_w = np.empty(N + 1)
    dinv_w = np.empty(N + 1)
    for it in range(n_steps):
        t = s0 + it * h
        for st in range(4):
            if st == 0:
                ts = t
                for kk in range(n):
                    yt[kk] = y[kk]
                kout = k1
            elif st == 1:
                ts = t + 0.5 * h
                for kk in range(n):
                    yt[kk] = y[kk] + 0.5 * h * k1[kk]
                kout = k2
            elif st == 2:
                ts = t + 0.5 * h
                for kk in range(n):
                    yt[kk] = y[kk] + 0.5 * h * k2[kk]
                kout = k3
            else:
                ts = t + h
                for kk in range(n):
                    yt[kk] = y[kk] + h * k3[kk]
                kout = k4
            _poly(topc, ts, tp, tv)
            _poly(botc, ts, bp, bv)
            _poly(lenc, ts, Lp, Lv)
            _fill_nodes(yt, N, m, free, tp, tv, bp, bv, r, v)
            if Lp[0] != L_last or Lv[0] != Ld_last:  # payout: new length terms
                _length_terms(P, N, Lp[0], Lv[0], l, ldot, lnode, wzn, inv_mn, d_inv)
                L_last = Lp[0]
                Ld_last = Lv[0]
            _forces(P, N, r, v, cur, F, q, T, inv_mn, d_inv, l, ldot, lnode, wzn, lstr, e,
                    pw, W, wdepth, t0 + ts, wet, uw, aw, imn_w, dinv_w, K,
                    (t0 + ts - kt0) / kH)
            if waves:
                _accel_into(yt, N, m, F, q, imn_w, dinv_w, kout)
            else:
                _accel_into(yt, N, m, F, q, inv_mn, d_inv, kout)
            wq = wts[st] * h / 6.0
            for k in range(3):
                acc[k] += wq * F[0, k]
                acc[3 + k] += 0.0 if free else wq * F[N, k]
            f0 = np.sqrt(F[0, 0] ** 2 + F[0, 1] ** 2 + F[0, 2] ** 2)
            acc[6] += wq * f0
            acc[7] += wq * pw[0]
            acc[8] += wq * pw[1]
            acc[9] += wq * (-P[_CWZ] * r[0, 2] * Lv[0])  # material entering at the drum
            acc[10] += wq * f0 * Lv[0]  # work of the cable on the drum
        for kk in range(n):
            y[kk] = y[kk] + h / 6.0 * (k1[kk] + 2 * k2[kk] + 2 * k3[kk] + k4[kk])
    # final end loads
    ts = s0 + n_steps * h
    _poly(topc, ts, tp, tv)
    _poly(botc, ts, bp, bv)
    _poly(lenc, ts, Lp, Lv)
    _fill_nodes(y, N, m, free, tp, tv, bp, bv, r, v)
    _length_terms(P, N, Lp[0], Lv[0], l, ldot, lnode, wzn, inv_mn, d_inv)
    _forces(P, N, r, v, cur, F, q, T, inv_mn, d_inv, l, ldot, lnode, wzn, lstr, e, pw,
            W, wdepth, t0 + ts, wet, uw, aw, imn_w, dinv_w, K, (t0 + ts - kt0) / kH)
    if waves:
        for i in range(N + 1):
            inv_mn[i] = imn_w[i]
            d_inv[i] = dinv_w[i]
    tot = n_steps * h
    for k in range(4):
        res[26 + k] = acc[7 + k]
    for k in range(7):
        res[k] = acc[k] / tot if tot > 0 else 0.0
    for k in range(3):
        res[7 + k] = F[0, k]
        res[10 + k] = 0.0 if free else F[N, k]
    res[13] = T[0]
    res[14] = T[N - 1]
    res[15] = np.sqrt(F[0, 0] ** 2 + F[0, 1] ** 2 + F[0, 2] ** 2)
    for k in range(3):
        res[16 + k] = q[0, k]
        res[19 + k] = q[N, k]
    res[22] = inv_mn[0]
    res[23] = d_inv[0]
    res[24] = inv_mn[N]
    res[25] = d_inv[N]
    ok = True
    for kk in range(n):
        if not np.isfinite(y[kk]):
            ok = False
    return y, ok


#: index of the free-end flag in :func:`model_params`
P_FREE = _FREE


@nb.njit(cache=True)
def fill_nodes(y: Array, N: int, m: int, free: bool, tp: Array, tv: Array, bp: Array,
               bv: Array, r: Array, v: Array) -> None:
    """All node positions and velocities from the state and the end motions (compiled).

    Parameters
    ----------
    y : ndarray (6 m,)
        Tether state (free nodes).
    N, m : int
        Segments and free nodes.
    free : bool
        The running end is free (an end body) rather than attached.
    tp, tv, bp, bv : ndarray (3,)
        Top and bottom end positions [m] and velocities [m/s], NED.
    r, v : ndarray (N + 1, 3)
        Filled with the nodes' positions and velocities.

    Returns
    -------
    None
    """
    _fill_nodes(y, N, m, free, tp, tv, bp, bv, r, v)


@nb.njit(cache=True)
def rhs_end(P: Array, N: int, m: int, y: Array, tp: Array, tv: Array, bp: Array, bv: Array,
            cur: Array, L: float, Ld: float, out: Array, ends: Array) -> None:
    """One compiled evaluation: the state derivative and the end quantities.

    For other compiled code (e.g. :mod:`seamanip.vehicles.coupled_kernels`); from Python
    use :func:`rhs_and_end_loads_fast`.

    Parameters
    ----------
    P : ndarray
        :func:`model_params` of the tether.
    N, m : int
        Segments and free nodes.
    y : ndarray (6 m,)
        Tether state.
    tp, tv, bp, bv : ndarray (3,)
        Top and bottom end positions and velocities, NED.
    cur : ndarray (1, 3) or (N + 1, 3)
        Current [m/s], NED.
    L, Ld : float
        Free length [m] and its rate [m/s].
    out : ndarray (6 m,)
        Filled with ``dy/dt``.
    ends : ndarray (38,)
        Filled with ``F_0 (3), F_N (3), T_0, T_N-1, q_0 (3), q_N (3), inv_mn0, d_inv0,
        inv_mnN, d_invN, (2 unused), M_0 (9), M_N (9)`` (forces of the tether on its
        ends, tensions, end-segment directions, end-node mass matrices).

    Returns
    -------
    None
    """
    _rhs_end_kernel(P, N, m, y, tp, tv, bp, bv, cur, L, Ld, out, ends, np.empty((0, 6)),
                    np.inf, 0.0, np.empty((0, 1, 7)), 0.0)


@nb.njit(cache=True)
def rk4_stretch(P: Array, N: int, m: int, y0: Array, s0: float, n_steps: int, h: float,
                topc: Array, botc: Array, lenc: Array, cur: Array, res: Array
                ) -> tuple[Array, bool]:
    """``n_steps`` compiled RK4 steps (the loop of :func:`integrate_rk4_fixed`).

    For other compiled code (e.g. :mod:`seamanip.vehicles.coupled_kernels`); from Python
    use :func:`integrate_rk4_fixed`.

    Parameters
    ----------
    P : ndarray
        :func:`model_params` of the tether.
    N, m : int
        Segments and free nodes.
    y0 : ndarray (6 m,)
        State at local time ``s0``.
    s0 : float
        Local time of the first step [s].
    n_steps : int
        Steps.
    h : float
        Step [s].
    topc, botc : ndarray (k, 3)
        Polynomial coefficients of the top and bottom end positions in ``s``.
    lenc : ndarray (k, 1)
        Polynomial coefficients of the free length.
    cur : ndarray (1, 3) or (N + 1, 3)
        Current [m/s], NED.
    res : ndarray (30,)
        Filled with the stretch's averages and final end loads: mean F_0 (3), mean F_N
        (3), mean abs F_0, final F_0 (3), final F_N (3), final T_0, final T_N-1, final
        abs F_0, final q_0 (3), q_N (3), inv_mn0, d_inv0, inv_mnN, d_invN, then the work
        integrals (drag, damping, material, top).

    Returns
    -------
    y : ndarray (6 m,)
        Final state.
    finite : bool
        Whether the state stayed finite.
    """
    return _rk4_loop(P, N, m, y0, s0, n_steps, h, topc, botc, lenc, cur, res,
                     np.empty((0, 6)), np.inf, 0.0, np.empty((0, 1, 7)), 0.0, 1.0)


@nb.njit(cache=True)
def rhs_end_waves(P: Array, N: int, m: int, y: Array, tp: Array, tv: Array, bp: Array,
                  bv: Array, cur: Array, L: float, Ld: float, out: Array, ends: Array,
                  W: Array, wdepth: float, t: float) -> None:
    """:func:`rhs_end` with incident waves (splash zone) for other compiled code.

    Parameters
    ----------
    P, N, m, y, tp, tv, bp, bv, cur, L, Ld, out, ends
        As in :func:`rhs_end`.
    W : ndarray (M, 6)
        :meth:`seamanip.tether.splash_zone.WaveField.packed` (M = 0: still water).
    wdepth : float
        Water depth [m] (inf: deep).
    t : float
        Time [s] of the wave field.

    Returns
    -------
    None
    """
    _rhs_end_kernel(P, N, m, y, tp, tv, bp, bv, cur, L, Ld, out, ends, W, wdepth, t,
                    np.empty((0, 1, 7)), 0.0)


@nb.njit(cache=True)
def rk4_stretch_waves(P: Array, N: int, m: int, y0: Array, s0: float, n_steps: int, h: float,
                      topc: Array, botc: Array, lenc: Array, cur: Array, res: Array,
                      W: Array, wdepth: float, t0: float) -> tuple[Array, bool]:
    """:func:`rk4_stretch` with incident waves, evaluated at the absolute time ``t0 + s``.

    Parameters
    ----------
    P, N, m, y0, s0, n_steps, h, topc, botc, lenc, cur, res
        As in :func:`rk4_stretch`.
    W : ndarray (M, 6)
        Packed wave components (M = 0: still water).
    wdepth : float
        Water depth [m] (inf: deep).
    t0 : float
        Absolute time [s] of local time ``s = 0``.

    Returns
    -------
    y : ndarray (6 m,)
        Final state.
    finite : bool
        Whether the state stayed finite.
    """
    return _rk4_loop(P, N, m, y0, s0, n_steps, h, topc, botc, lenc, cur, res, W, wdepth, t0,
                     np.empty((0, 1, 7)), 0.0, 1.0)


@nb.njit(cache=True)
def rhs_end_sampled(P: Array, N: int, m: int, y: Array, tp: Array, tv: Array, bp: Array,
                    bv: Array, cur: Array, L: float, Ld: float, out: Array, ends: Array,
                    K: Array, kf: float) -> None:
    """:func:`rhs_end` with sampled waves (:class:`~seamanip.tether.splash_zone.SampledWaves`).

    Parameters
    ----------
    P, N, m, y, tp, tv, bp, bv, cur, L, Ld, out, ends
        As in :func:`rhs_end`.
    K : ndarray (2, N + 1, 7)
        :attr:`SampledWaves.samples`.
    kf : float
        Fraction of the sampled step.

    Returns
    -------
    None
    """
    _rhs_end_kernel(P, N, m, y, tp, tv, bp, bv, cur, L, Ld, out, ends, np.empty((0, 6)),
                    np.inf, 0.0, K, kf)


@nb.njit(cache=True)
def rk4_stretch_sampled(P: Array, N: int, m: int, y0: Array, s0: float, n_steps: int,
                        h: float, topc: Array, botc: Array, lenc: Array, cur: Array,
                        res: Array, K: Array, kH: float) -> tuple[Array, bool]:
    """:func:`rk4_stretch` with sampled waves over a step of length ``kH`` from ``s = 0``.

    Parameters
    ----------
    P, N, m, y0, s0, n_steps, h, topc, botc, lenc, cur, res
        As in :func:`rk4_stretch`.
    K : ndarray (2, N + 1, 7)
        :attr:`SampledWaves.samples` of the step that starts at local time 0.
    kH : float
        Its length [s].

    Returns
    -------
    y : ndarray (6 m,)
        Final state.
    finite : bool
        Whether the state stayed finite.
    """
    return _rk4_loop(P, N, m, y0, s0, n_steps, h, topc, botc, lenc, cur, res,
                     np.empty((0, 6)), np.inf, 0.0, K, 0.0, kH)


# --------------------------------------------------------------------------- wrappers


def _current(model: TetherModel, current: ArrayLike) -> Array:
    c = np.ascontiguousarray(current, dtype=float)
    N = model.n_segments
    if c.shape == (3,):
        return c.reshape(1, 3)
    if c.shape != (N + 1, 3):
        raise ValueError(f"tether current has shape {c.shape}; allowed (3,) or ({N + 1}, 3).")
    return np.ascontiguousarray(c)


def _length(model: TetherModel, inputs: TetherInputs) -> float:
    L = model.length if inputs.length is None else float(inputs.length)
    if not L > 0:
        raise ValueError(f"TetherInputs.length = {L!r}; allowed > 0.")
    if model.payout == "winch" and not L - (model.n_segments - 1) * model.l_ref > 0:
        model.rest_lengths(L)  # raises with the reference's message
    return L


_NO_WAVES = np.empty((0, 6))
_NO_WAVES.setflags(write=False)


_NO_SAMPLES = np.empty((0, 1, 7))
_NO_SAMPLES.setflags(write=False)


def _waves(field: WaveField | SampledWaves | None
           ) -> tuple[Array, float, Array, float, float]:
    """``(W, depth, K, t0, H)`` of a wave field, its samples over a step, or none."""
    if field is None:
        return _NO_WAVES, np.inf, _NO_SAMPLES, 0.0, 1.0
    if isinstance(field, SampledWaves):
        return _NO_WAVES, np.inf, field.samples, field.t0, field.duration
    return field.packed(), float(field.depth), _NO_SAMPLES, 0.0, 1.0


def _v3(a: ArrayLike) -> Array:
    if type(a) is np.ndarray and a.dtype == np.float64 and a.shape == (3,) \
            and a.flags.c_contiguous:
        return a
    return np.ascontiguousarray(a, dtype=float).reshape(3)


def _eval(model: TetherModel, y: ArrayLike, inputs: TetherInputs) -> tuple[Array, Array]:
    m = model.n_free
    y = np.ascontiguousarray(y, dtype=float)
    if y.shape != (6 * m,):
        raise ValueError(f"tether state y has shape {y.shape}; allowed: ({6 * m},) for "
                         f"{m} free nodes.")
    out = np.empty(6 * m)
    ends = np.empty(38)
    W, wd, K, kt0, kH = _waves(inputs.waves)
    _rhs_end_kernel(model_params(model), model.n_segments, m, y, _v3(inputs.top_pos),
                    _v3(inputs.top_vel), _v3(inputs.bottom_pos), _v3(inputs.bottom_vel),
                    _current(model, inputs.current), _length(model, inputs),
                    float(inputs.length_rate), out, ends, W, wd, float(inputs.time), K,
                    (float(inputs.time) - kt0) / kH)
    return out, ends


def rhs_fast(model: TetherModel, y: ArrayLike, inputs: TetherInputs) -> Array:
    """Compiled :func:`~seamanip.tether.lumped_mass.rhs` (same arguments and result).

    Parameters
    ----------
    model : TetherModel
    y : array_like (6 m,)
    inputs : TetherInputs

    Returns
    -------
    ndarray (6 m,)
    """
    return _eval(model, y, inputs)[0]


def _mass3(inv_mn: float, d_inv: float, q: Array) -> Array:
    # M = mn I + (mt - mn) q q^T from the inverses used by the kernel
    mn = 1.0 / inv_mn
    mt = 1.0 / (d_inv + inv_mn)
    return mn * np.eye(3) + (mt - mn) * np.outer(q, q)


def _end_loads_from(model: TetherModel, ends: Array) -> EndLoads:
    free = model.end_body is not None
    bottom = np.zeros(3) if free else ends[3:6].copy()
    return EndLoads(ends[0:3].copy(), bottom, float(ends[6]), float(ends[7]),
                    ends[20:29].reshape(3, 3).copy(), ends[29:38].reshape(3, 3).copy())


def end_loads_fast(model: TetherModel, y: ArrayLike, inputs: TetherInputs) -> EndLoads:
    """Compiled :func:`~seamanip.tether.lumped_mass.end_loads` (same result).

    Parameters
    ----------
    model : TetherModel
    y : array_like (6 m,)
    inputs : TetherInputs

    Returns
    -------
    EndLoads
    """
    return _end_loads_from(model, _eval(model, y, inputs)[1])


def rhs_and_end_loads_fast(model: TetherModel, y: ArrayLike, inputs: TetherInputs
                           ) -> tuple[Array, EndLoads]:
    """:func:`rhs_fast` and :func:`end_loads_fast` from one evaluation.

    Parameters
    ----------
    model : TetherModel
    y : array_like (6 m,)
    inputs : TetherInputs

    Returns
    -------
    dy : ndarray (6 m,)
    loads : EndLoads
    """
    out, ends = _eval(model, y, inputs)
    return out, _end_loads_from(model, ends)


def poly_coefficients(pos: ArrayLike, vel: ArrayLike = (0.0, 0.0, 0.0)) -> Array:
    """Coefficients of the linear motion ``p(s) = pos + vel s`` (shape (2, 3)).

    Parameters
    ----------
    pos, vel : array_like (3,)

    Returns
    -------
    ndarray (2, 3)
    """
    return np.ascontiguousarray(np.vstack([_v3(pos), _v3(vel)]))


def hermite_coefficients(p0: ArrayLike, v0: ArrayLike, p1: ArrayLike, v1: ArrayLike,
                         H: float) -> Array:
    """Cubic Hermite ``p(s)``, ``0 <= s <= H``, with ``p(0)=p0, p'(0)=v0, p(H)=p1, p'(H)=v1``.

    Interpolates a smooth motion with an O(H^4) position and O(H^3) velocity error; the
    pieces of consecutive intervals join with continuous position and velocity.

    Parameters
    ----------
    p0, v0, p1, v1 : array_like (k,)
        End positions and velocities (``k`` components; a scalar gives ``k = 1``).
    H : float
        Interval length [s], > 0.

    Returns
    -------
    ndarray (4, k)
        Rows ``c_0..c_3`` of ``p(s) = c_0 + c_1 s + c_2 s^2 + c_3 s^3``.
    """
    if not H > 0:
        raise ValueError(f"hermite_coefficients: H = {H!r}; allowed > 0.")
    p0, v0, p1, v1 = (np.atleast_1d(np.asarray(a, dtype=float)) for a in (p0, v0, p1, v1))
    dp = p1 - p0
    c2 = (3.0 * dp / H - 2.0 * v0 - v1) / H
    c3 = (-2.0 * dp / H + v0 + v1) / H**2
    return np.ascontiguousarray(np.vstack([p0, v0, c2, c3]))


def _coeffs(c: ArrayLike, k: int, name: str) -> Array:
    a = np.asarray(c, dtype=float)
    if a.ndim == 0:
        a = a.reshape(1)
    if a.ndim == 1:
        a = a[:, None] if k == 1 else a[None, :]
    if a.ndim != 2 or a.shape[1] != k or not 1 <= a.shape[0] <= 4:
        raise ValueError(f"integrate_rk4_fixed: {name} coefficients have shape "
                         f"{np.shape(c)}; allowed (n, {k}) with 1 <= n <= 4"
                         + (" or (3,)" if k == 3 else " or a scalar"))
    return np.ascontiguousarray(a)


@dataclass(frozen=True)
class FixedRun:
    """Result of :func:`integrate_rk4_fixed`.

    Attributes
    ----------
    y : ndarray (6 m,)
        State after the last step.
    mean_top_force, mean_bottom_force : ndarray (3,)
        RK4-quadrature average over the stretch of the force of the tether on the top and
        on the running-end attachment (NED) [N]: times the stretch duration, the impulse.
    mean_top_end_load : float
        Average of ``|F_0|``, the end load on the drum (not a segment tension) [N].
    loads : EndLoads
        End loads at the final time (as :func:`end_loads_fast` there).
    top_end_load : float
        ``|F_0|`` at the final time [N] (``loads.top_end_load``).
    work : dict
        Integrals over the stretch [J] (RK4 quadrature): ``drag`` and ``damping``
        dissipation, ``material`` (``int -w_wet z_0 L' dt``, potential energy of the
        cable entering at the drum) and ``top`` (``int |F_0| L' dt``, work of the cable on
        the drum), for energy bookkeeping.
    """

    y: Array
    mean_top_force: Array
    mean_bottom_force: Array
    mean_top_end_load: float
    loads: EndLoads
    top_end_load: float
    work: dict

    @property
    def mean_top_tension(self) -> float:
        """Old name of :attr:`mean_top_end_load` (it always was ``mean |F_0|``)."""
        return self.mean_top_end_load

    @property
    def top_tension_magnitude(self) -> float:
        """Old name of :attr:`top_end_load`."""
        return self.top_end_load


def integrate_rk4_fixed(model: TetherModel, y: ArrayLike, n_steps: int, dt: float, *,
                        top: ArrayLike, bottom: ArrayLike = (0.0, 0.0, 0.0),
                        length: ArrayLike | None = None, current: ArrayLike = (0.0, 0.0, 0.0),
                        s0: float = 0.0, waves: WaveField | None = None,
                        t0: float = 0.0) -> FixedRun:
    """``n_steps`` classical RK4 steps of ``dt`` with polynomial end motion, compiled.

    Same scheme as :func:`seamanip.tether.integrate.rk4_step` (stages at ``s``,
    ``s + dt/2``, ``s + dt``), without returning to Python between steps.

    Parameters
    ----------
    model : TetherModel
    y : array_like (6 m,)
        State at local time ``s0``.
    n_steps : int
        Number of steps (>= 0).
    dt : float
        Step [s] (> 0; respect :func:`~seamanip.tether.integrate.auto_dt`).
    top, bottom : array_like, shape (3,) or (n, 3), n <= 4
        Winch-end and running-end position polynomials in ``s`` (rows ``c_0..c_{n-1}``;
        a (3,) array: a fixed point). Velocities are their derivatives. ``bottom`` is
        ignored for a free running end.
    length : array_like, shape () or (n,), optional
        Free-length polynomial ``L(s)`` [m], its derivative the rate (default: constant
        ``model.length``).
    current : array_like, shape (3,) or (N+1, 3)
        Current [m/s], NED, constant over the stretch.
    s0 : float
        Local time of the first step (the polynomials are evaluated at ``s0 + i dt``).
    waves : WaveField, optional
        Incident waves (splash zone, :mod:`seamanip.tether.splash_zone`); None: still
        water (the code path without waves).
    t0 : float
        Absolute time [s] at local time ``s = 0`` (the waves are evaluated at ``t0 + s``).

    Returns
    -------
    FixedRun

    Raises
    ------
    RuntimeError
        If the state became non-finite (step above the stability limit).
    """
    if not (isinstance(n_steps, int | np.integer) and n_steps >= 0):
        raise ValueError(f"integrate_rk4_fixed: n_steps = {n_steps!r}; allowed integer >= 0.")
    if not (np.isfinite(dt) and dt > 0):
        raise ValueError(f"integrate_rk4_fixed: dt = {dt!r}; allowed finite and > 0.")
    m = model.n_free
    y = np.ascontiguousarray(np.asarray(y, dtype=float))
    if y.shape != (6 * m,):
        raise ValueError(f"integrate_rk4_fixed: y has shape {y.shape}; allowed ({6 * m},).")
    tc = _coeffs(top, 3, "top")
    bc = _coeffs(bottom, 3, "bottom")
    lc = _coeffs(model.length if length is None else length, 1, "length")
    res = np.empty(30)
    W, wd, K, kt0, kH = _waves(waves)
    yf, ok = _rk4_loop(model_params(model), model.n_segments, m, y, float(s0), int(n_steps),
                       float(dt), tc, bc, lc, _current(model, current), res, W, wd, float(t0),
                       K, kt0, kH)
    if not ok:
        raise RuntimeError(f"integrate_rk4_fixed: the tether state became non-finite with "
                           f"dt = {dt:.4g} s; the step exceeds the stability limit (auto_dt).")
    loads = EndLoads(res[7:10].copy(), res[10:13].copy(), float(res[13]), float(res[14]),
                     _mass3(res[22], res[23], res[16:19]), _mass3(res[24], res[25], res[19:22]))
    work = {"drag": float(res[26]), "damping": float(res[27]), "material": float(res[28]),
            "top": float(res[29])}
    return FixedRun(yf, res[0:3].copy(), res[3:6].copy(), float(res[6]), loads,
                    float(res[15]), work)


def warm_up() -> float:
    """Compile (or load from numba's cache) every kernel; returns the seconds it took.

    Returns
    -------
    float
    """
    import time

    c = time.perf_counter()
    m = TetherModel(n_segments=3, length=3.0)
    y = np.zeros(m.n_state)
    y[:3 * m.n_free] = np.array([[1.0, 0, 0.1], [2.0, 0, 0.1]]).ravel()
    inp = TetherInputs(top_pos=(0.0, 0, 0), bottom_pos=(3.0, 0, 0))
    rhs_fast(m, y, inp)
    integrate_rk4_fixed(m, y, 1, 1e-4, top=np.zeros(3), bottom=(3.0, 0.0, 0.0))
    return time.perf_counter() - c
