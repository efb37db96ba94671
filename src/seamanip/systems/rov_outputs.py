"""Outputs of the assembled ROV: paper 000's output set in its frames, momentum, the RMP-law split.

:func:`paper000_outputs` gives paper 000's Fig. 2 outputs (``P/H/Omega/V_PMP``, ``P/H/Omega_TE``,
``q/qd_RMP``) in the paper's frames (Y up; roll theta, course phi, trim psi) with the RMP-law
terms; :func:`total_momentum_world` the spatial momentum (the conservation test's quantity);
:func:`decompose` one state's terms (reference functions) and :func:`decompose_many` a whole
record's, through the compiled block kernels (the coupled right-hand side, RNEA, the tether's
end loads; equal to :func:`decompose` to 1e-10, tested), which the run loop's checkpoints
and long records need. The model and equations are in :mod:`seamanip.systems.rov_system`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seamanip import frames as fr
from seamanip.dynamics.rnea import rnea
from seamanip.kinematics.chain import forward_kinematics
from seamanip.systems.rov_system import (
    Commands,
    ROVSystem,
    SimulationResult,
    _tether_inputs,
    build_layout,
    evaluate,
)
from seamanip.tether import lumped_mass as tl

Array = NDArray[np.float64]


def total_momentum_world(system: ROVSystem, x: ArrayLike) -> Array:
    """Total spatial momentum of hull + platform (incl. the hull's fluid impulse) in NED.

    Computed body by body from the link poses and velocities (forward kinematics and
    Jacobians, not the mass matrix): for each link ``m v_c`` and ``I_c omega + c x m v_c``
    about the world origin, plus the hull's ``(M_RB + Lambda) nu`` transformed to the
    world. (The reflected rotor inertia of the reduced drive model carries no momentum of
    the hull coordinates.)

    Parameters
    ----------
    system : ROVSystem
    x : array_like
        State.

    Returns
    -------
    ndarray (6,)
        ``[linear; angular about the NED origin]`` [N s, N m s].
    """
    from seamanip.kinematics.chain import jacobian

    x = np.asarray(x, float)
    L = build_layout(system)
    R = fr.quat_to_matrix(x[L.quat])
    p = x[L.pos]
    nu = x[L.nu]
    q, qd = x[L.q], x[L.qd]
    hb = system.hull.rov.M @ nu
    h = fr.force_transform(R, p) @ hb
    chain = system.rmp.chain
    fk = forward_kinematics(chain, q)
    for i, lk in enumerate(chain.links):
        Ti = fk.links[i]
        c_b = Ti[:3, 3] + Ti[:3, :3] @ lk.com  # COM in hull frame
        J = jacobian(chain, q, frame=i + 1, point=lk.com)  # hull axes
        v_rel = J[:3] @ qd
        w_rel = J[3:] @ qd
        v_c = nu[:3] + np.cross(nu[3:], c_b) + v_rel  # hull axes
        w = nu[3:] + w_rel
        Ic = Ti[:3, :3] @ lk.inertia @ Ti[:3, :3].T
        lin_w = R @ (lk.mass * v_c)
        ang_w = R @ (Ic @ w)
        c_w = p + R @ c_b
        h += np.concatenate([lin_w, ang_w + np.cross(c_w, lin_w)])
    return h


def paper000_outputs(system: ROVSystem, res: SimulationResult,
                     commands: Commands | None = None) -> dict[str, Array]:
    """Paper 000's Fig. 2 outputs in its frames (Y up; roll theta, course phi, trim psi).

    Parameters
    ----------
    system : ROVSystem
    res : SimulationResult
    commands : Commands, optional
        If given, the per-sample torques (``T_J``, ``T_F``, ``T_RMP``, ``T_C``, ``T_G``,
        ``T_BE``), the constraint wrench and the tether tension are evaluated too.

    Returns
    -------
    dict of name -> ndarray (n, ...)
        ``P_PMP, H_PMP, V_PMP, Omega_PMP, P_TE, H_TE, H_TE_bare, Omega_TE, q_RMP, qd_RMP``
        (+ the torque series). Positions in the paper's RCS (X north, Y up, Z east),
        velocities in the BCS / TE axes.
    """
    L = res.layout
    X = res.x
    C = fr.C_P000_TO_FRD
    R = fr.quat_to_matrix(X[:, L.quat])
    p = X[:, L.pos]
    nu = X[:, L.nu]
    q, qd = X[:, L.q], X[:, L.qd]
    fk = forward_kinematics(system.rmp.chain, q)
    Tte = fk.tool  # (n, 4, 4) in hull FRD
    K_v = C.T @ R @ C
    out: dict[str, Array] = {}
    out["P_PMP"] = fr.frd_to_paper000_vec(p)
    out["H_PMP"] = fr.paper000_rotmat2euler(K_v)
    out["V_PMP"] = fr.frd_to_paper000_vec(nu[:, :3])
    out["Omega_PMP"] = fr.frd_to_paper000_vec(nu[:, 3:])
    p_te = p + np.einsum("nij,nj->ni", R, Tte[:, :3, 3])
    out["P_TE"] = fr.frd_to_paper000_vec(p_te)
    K_te = C.T @ R @ Tte[:, :3, :3]  # camera axes (paper-style) -> paper RCS
    out["H_TE"] = fr.paper000_rotmat2euler(K_te)
    Rtool = system.rmp.chain.tool[:3, :3]
    out["H_TE_bare"] = fr.paper000_rotmat2euler(K_te @ Rtool.T)
    from seamanip.kinematics.chain import jacobian

    J = jacobian(system.rmp.chain, q, frame="tool")  # hull axes
    w_te_hull = nu[:, 3:] + np.einsum("nij,nj->ni", J[:, 3:], qd)
    out["Omega_TE"] = np.einsum("nji,nj->ni", Tte[:, :3, :3], w_te_hull)
    out["q_RMP"] = q
    out["qd_RMP"] = qd
    out["P_TE_rel_BCS"] = fr.frd_to_paper000_vec(Tte[:, :3, 3])
    if commands is not None:
        for nm, v in decompose_many(system, res.t, X, commands).items():
            out[nm] = v
        # wrenches in the paper's BCS
        for nm in ("T_RMP", "lock_wrench", "T_T"):
            w = out[nm]
            out[nm] = np.concatenate([fr.frd_to_paper000_vec(w[:, :3]),
                                      fr.frd_to_paper000_vec(w[:, 3:])], axis=1)
    return out


_SERIES = ("T_J", "T_F", "T_C", "T_G", "T_BE", "T_RMP", "lock_wrench", "T_T", "voltage",
           "stuck", "tether_tension_bottom")


def decompose_many(system: ROVSystem, t: ArrayLike, X: ArrayLike, commands: Commands,
                   compiled: bool = True) -> dict[str, Array]:
    """:func:`decompose` at every sample of a record, as arrays.

    Parameters
    ----------
    system : ROVSystem
    t : array_like (k,)
        Times [s].
    X : array_like (k, size)
        States.
    commands : Commands
        The joint reference and thruster commands of the run.
    compiled : bool
        Through the compiled kernels (default; a platform with a servo) or
        :func:`decompose` per sample.

    Returns
    -------
    dict of name -> ndarray (k, ...)
        ``T_J, T_F, T_C, T_G, T_BE, T_RMP, lock_wrench, T_T, voltage, stuck,
        tether_tension_bottom`` (as :func:`decompose`).
    """
    t = np.asarray(t, float)
    X = np.asarray(X, float)
    if not compiled or system.controller is None:
        rows = [decompose(system, float(t[k]), X[k], commands) for k in range(t.size)]
        return {nm: np.array([r[nm] for r in rows]) for nm in _SERIES}
    from seamanip.dynamics import kernels as dk
    from seamanip.tether import kernels as tk
    from seamanip.vehicles import coupled_kernels as ck

    pk = ck.pack_rov_system(system)
    L = build_layout(system)
    nm = L.mech.stop
    n = system.rmp.n
    ao = ck.aux_offsets(n)
    tm = system.tether
    g = np.array([0.0, 0.0, system.gravity])
    z3, z6, zn = np.zeros(3), np.zeros(6), np.zeros(n)
    k_n = t.size
    out = {"T_J": np.empty((k_n, n)), "T_F": np.empty((k_n, n)), "T_C": np.empty((k_n, n)),
           "T_G": np.empty((k_n, n)), "T_BE": np.empty((k_n, n)),
           "T_RMP": np.empty((k_n, 6)), "lock_wrench": np.empty((k_n, 6)),
           "T_T": np.empty((k_n, 6)), "voltage": np.empty((k_n, n)),
           "stuck": np.empty((k_n, n), bool), "tether_tension_bottom": np.zeros(k_n)}
    dx = np.empty(nm)
    aux = np.empty(4 * n + 18)
    tau, w = np.empty(n), np.empty(6)
    F, M, T0 = np.zeros(3), np.zeros((3, 3)), 0.0
    for k in range(k_n):
        x = X[k]
        tk_ = float(t[k])
        R = fr.quat_to_matrix(fr.quat_normalize(x[L.quat]))
        nu = x[L.nu].copy()
        q, qd = x[L.q].copy(), x[L.qd].copy()
        if tm is not None:
            el = tk.end_loads_fast(tm, x[L.tether], _tether_inputs(system, x[L.pos], R, nu,
                                                                    x=x))
            F, M, T0 = (np.array(el.bottom_force, float), np.array(el.bottom_mass, float),
                        float(el.top_tension))
            out["tether_tension_bottom"][k] = el.bottom_tension
        V = np.zeros(n)
        st = ck.coupled_rhs(*pk.rhs_args, x[:nm].copy(), np.asarray(commands.u_pmp(tk_), float),
                            np.array(commands.q_ref(tk_), float).reshape(3, n), V, True, F, M,
                            T0, tm is not None, dx, aux)
        if st != 0:
            raise RuntimeError(f"decompose_many: kernel status {st} at t = {tk_:.6g} s")
        nud = dx[L.nu].copy()
        qdd = dx[L.qd].copy()
        out["T_J"][k] = aux[ao["T_J"]]
        out["T_F"][k] = aux[ao["T_F"]]
        out["stuck"][k] = aux[ao["stuck"]] > 0.5
        out["lock_wrench"][k] = aux[ao["lock_wrench"]]
        out["T_T"][k] = aux[ao["T_T"]]
        out["voltage"][k] = V
        dk.rnea(pk.chain, q, qd, zn, nu, z6, R, z3, tau, w)
        out["T_C"][k] = tau
        dk.rnea(pk.chain, q, zn, zn, z6, z6, R, g, tau, w)
        out["T_G"][k] = tau
        dk.rnea(pk.chain, q, zn, zn, z6, nud, R, z3, tau, w)
        out["T_BE"][k] = tau
        dk.rnea(pk.chain, q, qd, qdd, nu, nud, R, g, tau, w)
        out["T_RMP"][k] = w
    return out


def decompose(system: ROVSystem, t: float, x: ArrayLike, commands: Commands) -> dict[str, Any]:
    """The paper's RMP-law terms at one state, from one consistent computation.

    ``T_C`` (velocity products incl. the hull's velocity), ``T_G`` (platform gravity),
    ``T_BE`` (hull-acceleration coupling ``M_qb nu_dot``), ``T_F`` (friction), ``T_J``
    (motors) with ``M_qq qdd = T_J - T_F - T_C - T_G - T_BE``, and ``T_RMP`` the wrench
    of the platform on the hull (FRD body axes; RNEA base wrench at the solved
    accelerations).

    Parameters
    ----------
    system : ROVSystem
    t : float
    x : array_like
    commands : Commands

    Returns
    -------
    dict
    """
    x = np.asarray(x, float)
    ev = evaluate(system, t, x, commands)
    L = build_layout(system)
    R = fr.quat_to_matrix(x[L.quat])
    nu = x[L.nu]
    q, qd = x[L.q], x[L.qd]
    chain = system.rmp.chain
    g = None if system.gravity == 0.0 else np.array([0.0, 0.0, system.gravity])
    T_C = rnea(chain, q, qd, None, base_twist=nu, gravity=None).tau
    T_G = rnea(chain, q, None, None, gravity=g, base_rotation=R).tau if g is not None \
        else np.zeros(3)
    T_BE = rnea(chain, q, None, None, base_accel=ev.nu_dot, gravity=None).tau
    full = rnea(chain, q, qd, ev.qdd, base_twist=nu, base_accel=ev.nu_dot, gravity=g,
                base_rotation=R)
    tension = 0.0
    if system.tether is not None:
        inp = _tether_inputs(system, x[L.pos], R, nu, x=x)
        tension = tl.end_loads(system.tether, x[L.tether], inp).bottom_tension
    return {"T_J": ev.T_J, "T_F": ev.T_F, "T_C": T_C, "T_G": T_G, "T_BE": T_BE,
            "T_RMP": full.base_wrench, "tau_rnea": full.tau, "lock_wrench": ev.lock_wrench,
            "T_T": ev.T_T, "voltage": ev.voltage, "stuck": ev.stuck, "nu_dot": ev.nu_dot,
            "qdd": ev.qdd, "tether_tension_bottom": tension}
