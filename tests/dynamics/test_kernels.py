"""Differential tests: compiled chain-dynamics kernels vs the numpy references.

Random chains (revolute and prismatic joints, the three DH conventions, random base
transforms, with and without added mass; seeded numpy) and paper 000's platform: the
free-floating mass matrix and bias against :func:`seamanip.dynamics.crba.
floating_mass_matrix` and :func:`seamanip.dynamics.forward.floating_bias`, the RNEA
(torques and base wrench) against :func:`seamanip.dynamics.rnea.rnea`, the fixed-base mass
matrix against :func:`seamanip.dynamics.crba.mass_matrix`, and the stick-slip / lock
solve against :func:`seamanip.systems.rmp.stick_slip_accelerations`; relative tolerance
1e-12 to the largest entry.
"""

import numpy as np
import pytest

from seamanip import frames as fr
from seamanip.dynamics import kernels as dk
from seamanip.dynamics.crba import floating_mass_matrix, mass_matrix
from seamanip.dynamics.forward import floating_bias
from seamanip.dynamics.model import Link
from seamanip.dynamics.rnea import rnea

from ._helpers import load_pinmodel

REL = 1e-12
G = np.array([0.0, 0.0, 9.80665])


def _rel(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


def _chains():
    pm = load_pinmodel()
    out = []
    rng = np.random.default_rng(20)
    for conv in ("standard", "modified", "paper000"):
        for am in (False, True):
            for k in range(3):
                out.append(pytest.param(pm.random_chain(rng, conv, added_mass=am),
                                        id=f"{conv}-{'am' if am else 'rigid'}-{k}"))
    from seamanip.systems.rmp import paper000_rmp

    out.append(pytest.param(paper000_rmp().chain, id="paper000_rmp"))
    return out


def _rot(rng):
    return fr.rpy_to_matrix(rng.uniform(-np.pi, np.pi, 3))


def _base(rng):
    B = rng.normal(size=(6, 6))
    IB = B @ B.T + np.diag([100.0, 100, 100, 5, 5, 5])
    lk = Link(float(rng.uniform(5, 50)), rng.normal(scale=0.2, size=3),
              np.diag(rng.uniform(1.0, 2.0, 3)))
    return IB, lk


@pytest.mark.parametrize("chain", _chains())
def test_floating_terms_rnea_crba(chain):
    rng = np.random.default_rng(chain.n * 7 + 1)
    cp = dk.pack_chain(chain)
    n = chain.n
    M = np.empty((6 + n, 6 + n))
    h = np.empty(6 + n)
    Mq = np.empty((n, n))
    tau, wr = np.empty(n), np.empty(6)
    work = dk.work_buffer(n)
    for k in range(25):
        q = rng.uniform(-np.pi, np.pi, n)
        qd = rng.normal(size=n)
        qdd = rng.normal(size=n)
        nu, nud = rng.normal(size=6), rng.normal(size=6)
        R = _rot(rng)
        IB, lk = _base(rng)
        # a bare 6x6 base inertia without weight, and a Link base (rigid part under gravity)
        g = G if k % 3 else np.zeros(3)
        gref = G if k % 3 else None
        for base in (IB, lk, np.zeros((6, 6))):
            IBm = base.spatial_inertia() if isinstance(base, Link) else base
            IBr = base.rigid_inertia() if isinstance(base, Link) else np.zeros((6, 6))
            dk.floating_terms(cp, q, qd, nu, IBm, IBr, R, g, M, h, work)
            assert _rel(M, floating_mass_matrix(chain, q, base)) < REL
            href = floating_bias(chain, q, qd, nu, base, gravity=gref, base_rotation=R)
            assert _rel(h, href) < REL
        dk.rnea(cp, q, qd, qdd, nu, nud, R, g, tau, wr)
        ref = rnea(chain, q, qd, qdd, base_twist=nu, base_accel=nud, gravity=gref,
                   base_rotation=R)
        assert _rel(tau, ref.tau) < REL
        assert _rel(wr, ref.base_wrench) < REL
        dk.mass_matrix(cp, q, Mq)
        assert _rel(Mq, mass_matrix(chain, q)) < REL


def test_lu_solve_random():
    rng = np.random.default_rng(21)
    for m in range(1, 16):
        for _ in range(20):
            A = rng.normal(size=(m, m)) + (m * 0.1) * np.eye(m)
            b = rng.normal(size=m)
            x = np.empty(m)
            assert dk.lu_solve(A, b, x) == 0
            assert _rel(A @ x, b) < 1e-11
            assert _rel(x, np.linalg.solve(A, b)) < 1e-10 * np.linalg.cond(A) / 10
    assert dk.lu_solve(np.zeros((3, 3)), np.ones(3), np.empty(3)) == 1


def _ss_case(rng, n_joints, m, nl):
    B = rng.normal(size=(m, m))
    M = B @ B.T + m * np.eye(m)
    f = rng.normal(scale=5.0, size=m)
    v = rng.normal(size=m)
    jidx = np.sort(rng.choice(m, n_joints, replace=False)).astype(np.int64)
    free_rows = [i for i in range(m) if i not in jidx]
    locked = np.sort(rng.choice(free_rows, nl, replace=False)).astype(np.int64)
    from seamanip.systems.rmp import JointFriction

    fz = []
    for k in range(n_joints):
        tc = float(rng.uniform(0.1, 3.0))
        fz.append(JointFriction(tc, tc * float(rng.uniform(1.0, 2.0)),
                                float(rng.uniform(0, 0.5)), v_tol=1e-3))
        r = rng.random()
        if r < 0.5:  # inside the stick band
            v[jidx[k]] = rng.uniform(-1e-3, 1e-3)
        elif r < 0.6:
            v[jidx[k]] = 0.0
    return M, f, v, jidx, tuple(fz), locked


def test_stick_slip_solve_random():
    from seamanip.systems.rmp import stick_slip_accelerations

    rng = np.random.default_rng(22)
    seen_release = seen_hold = 0
    for trial in range(400):
        n_j = int(rng.integers(1, 5))
        m = 6 + n_j
        nl = int(rng.integers(0, 4))
        M, f, v, jidx, fz, locked = _ss_case(rng, n_j, m, nl)
        f *= rng.choice([0.1, 1.0, 10.0])  # torques below and above breakaway
        a_lock = rng.normal(size=nl) if trial % 4 == 0 else np.zeros(nl)
        ref = stick_slip_accelerations(M, f, v, jidx, fz, locked, a_lock)
        a, tf, stuck, lam = np.empty(m), np.empty(n_j), np.empty(n_j, bool), np.empty(nl)
        work = np.empty(dk.solve_work_size(m, n_j, nl))
        assert dk.stick_slip_solve(M, f, v, jidx, dk.pack_frictions(fz), locked, a_lock,
                                   True, a, tf, stuck, lam, work) == 0
        assert _rel(a, ref[0]) < REL
        assert np.array_equal(stuck, ref[2])
        if n_j:
            assert np.max(np.abs(tf - ref[1])) <= REL * max(np.max(np.abs(ref[1])), 1.0)
        if nl:
            assert _rel(lam, ref[3]) < REL
        cand = np.abs(v[jidx]) <= 1e-3
        seen_hold += int(np.any(stuck))
        seen_release += int(np.any(cand & ~stuck))
    assert seen_hold > 50 and seen_release > 20  # both branches exercised


def test_locked_solve_without_friction():
    rng = np.random.default_rng(23)
    for _ in range(100):
        m = int(rng.integers(6, 12))
        B = rng.normal(size=(m, m))
        M = B @ B.T + m * np.eye(m)
        f = rng.normal(size=m)
        locked = np.sort(rng.choice(m, int(rng.integers(0, 4)), replace=False)).astype(np.int64)
        nl = locked.size
        a, lam = np.empty(m), np.empty(nl)
        dk.stick_slip_solve(M, f, np.zeros(m), np.zeros(0, np.int64), np.zeros((0, 7)), locked,
                            np.zeros(nl), False, a, np.empty(0), np.empty(0, bool), lam,
                            np.empty(dk.solve_work_size(m, 0, nl)))
        free = np.setdiff1d(np.arange(m), locked)
        a_ref = np.zeros(m)
        a_ref[free] = np.linalg.solve(M[np.ix_(free, free)], f[free])
        assert _rel(a, a_ref) < 1e-12
        if nl:  # the multipliers are the constraint forces: M a - f = E lambda
            assert _rel(lam, (M @ a - f)[locked]) < 1e-10


def _general_chain(rng, added_mass):
    """URDF-like chain: joints about / along x, -y, -x and random axes (the kernel's axis
    permutation), revolute and prismatic, random origins and base transform."""
    from seamanip.multibody.joints import GeneralJoint
    from seamanip.multibody.model import Chain

    axes = [[1.0, 0, 0], [0, -1.0, 0], [-1.0, 0, 0], [0, 0, 1.0]]
    joints, links = [], []
    for i in range(6):
        u = axes[i] if i < 4 else rng.normal(size=3)
        Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        Q *= np.sign(np.linalg.det(Q))
        T = fr.homogeneous(Q, rng.normal(scale=0.4, size=3))
        jt = "prismatic" if i in (1, 4) else "revolute"
        joints.append(GeneralJoint(T, u, jt, float(rng.uniform(-1, 1)), f"j{i}"))
        MA = None
        if added_mass:
            B = rng.normal(size=(6, 6))
            MA = B @ B.T
        links.append(Link(float(rng.uniform(0.5, 5.0)), rng.normal(scale=0.3, size=3),
                          np.diag(rng.uniform(0.2, 0.3, 3)), MA))
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    Q *= np.sign(np.linalg.det(Q))
    return Chain(tuple(joints), tuple(links), fr.homogeneous(Q, rng.normal(size=3)))


def _batch_chains():
    out = list(_chains())
    rng = np.random.default_rng(24)
    for am in (False, True):
        out.append(pytest.param(_general_chain(rng, am),
                                id=f"general-axes-{'am' if am else 'rigid'}"))
    return out


#: the input combinations of the compiled path: (name, keyword builder)
_BATCH_CASES = ("moving", "moving-gravity-base", "moving-no-gravity", "fixed-gravity",
                "fixed-gravity-base-series", "q-only", "world-gravity-series",
                "constant-base-attitude")


def _batch_inputs(case, rng, N, n):
    q, qd, qdd = (rng.normal(size=(N, n)) for _ in range(3))
    nu, nud = rng.normal(size=(N, 6)), rng.normal(size=(N, 6))
    R = fr.rpy_to_matrix(rng.uniform(-0.4, 0.4, size=(N, 3)))
    gb = rng.normal(scale=5.0, size=(N, 3))
    if case == "moving":
        return (q, qd, qdd), dict(base_twist=nu, base_accel=nud, gravity=G, base_rotation=R)
    if case == "moving-gravity-base":
        return (q, qd, qdd), dict(base_twist=nu, base_accel=nud, gravity_base=G,
                                  base_rotation=R)  # gravity_base wins over the rotation
    if case == "moving-no-gravity":
        return (q, qd, qdd), dict(base_twist=nu, base_accel=nud, gravity=None,
                                  base_rotation=R)
    if case == "fixed-gravity":
        return (q, qd, qdd), {}
    if case == "fixed-gravity-base-series":
        return (q, qd, None), dict(gravity_base=gb)
    if case == "q-only":
        return (q, None, None), dict(base_rotation=R)
    if case == "world-gravity-series":  # time-varying world gravity and attitude
        return (q, qd, qdd), dict(base_twist=nu, gravity=gb, base_rotation=R)
    if case == "constant-base-attitude":  # one rotation for all samples, base at rest
        return (q, None, qdd), dict(base_accel=nud, base_rotation=R[0])
    raise AssertionError(case)


@pytest.mark.parametrize("chain", _batch_chains())
def test_rnea_batch_equals_numpy_recursion(chain):
    """``rnea(implementation="compiled")`` (:func:`kernels.rnea_batch`, z-axis joint
    frames) = the numpy recursion on 300 random samples, to 1e-12 relative, for every
    input combination: moving base with world gravity and attitude, gravity in base axes
    (constant and per sample), no gravity, fixed base, ``qd = qdd = 0``, a time-varying
    world gravity, one constant attitude."""
    rng = np.random.default_rng(chain.n)
    N, n = 300, chain.n
    for case in _BATCH_CASES:
        args, kw = _batch_inputs(case, rng, N, n)
        a = rnea(chain, *args, implementation="compiled", **kw)
        b = rnea(chain, *args, implementation="numpy", **kw)
        assert a.tau.shape == b.tau.shape and a.base_wrench.shape == b.base_wrench.shape
        assert _rel(a.tau, b.tau) < REL, case
        assert _rel(a.base_wrench, b.base_wrench) < REL, case
    with pytest.raises(ValueError, match="f_ext"):
        rnea(chain, args[0], implementation="compiled", f_ext=np.zeros((N, n, 6)))


def test_rnea_auto_dispatch_and_shapes():
    """The default ``implementation="auto"``: the compiled kernel from
    ``COMPILED_MIN_SAMPLES`` samples on (equal to the reference to 1e-12), the reference
    below it and with ``f_ext`` (bit for bit); leading shapes broadcast as in the
    reference."""
    from seamanip.dynamics import rnea as rn

    chain = _chains()[3].values[0]
    rng = np.random.default_rng(25)
    n = chain.n
    calls = []
    real = dk.rnea_batch

    def spy(*a):
        calls.append(a[2].shape[0])
        return real(*a)

    dk.rnea_batch = spy
    try:
        for N in (1, rn.COMPILED_MIN_SAMPLES - 1, rn.COMPILED_MIN_SAMPLES, 500):
            args, kw = _batch_inputs("moving", rng, N, n)
            a = rnea(chain, *args, **kw)
            b = rnea(chain, *args, implementation="numpy", **kw)
            if N < rn.COMPILED_MIN_SAMPLES:
                assert not calls
                assert np.array_equal(a.tau, b.tau)
                assert np.array_equal(a.base_wrench, b.base_wrench)
            else:
                assert calls.pop() == N
                assert _rel(a.tau, b.tau) < REL and _rel(a.base_wrench, b.base_wrench) < REL
        args, kw = _batch_inputs("moving", rng, 200, n)
        fe = rng.normal(size=(200, n, 6))
        a = rnea(chain, *args, f_ext=fe, **kw)  # f_ext: the reference
        assert not calls
        assert np.array_equal(a.tau, rnea(chain, *args, f_ext=fe, implementation="numpy",
                                          **kw).tau)
        # (10, 20) samples: a constant q against a time-varying base, one base attitude
        q = rng.normal(size=n)
        nu = rng.normal(size=(10, 20, 6))
        kw = dict(base_twist=nu, base_accel=nu[::-1], base_rotation=_rot(rng))
        qd = rng.normal(size=(20, n))
        a = rnea(chain, q, qd, None, **kw)
        assert calls.pop() == 200
        b = rnea(chain, q, qd, None, implementation="numpy", **kw)
        assert a.tau.shape == (10, 20, n) and a.base_wrench.shape == (10, 20, 6)
        assert _rel(a.tau, b.tau) < REL and _rel(a.base_wrench, b.base_wrench) < REL
    finally:
        dk.rnea_batch = real
    with pytest.raises(ValueError, match="implementation"):
        rnea(chain, np.zeros(n), implementation="fast")


def test_stick_slip_solve_falls_back_to_the_bordered_system():
    """A matrix without a Cholesky factor (symmetric indefinite) takes the LU path."""
    from seamanip.systems.rmp import stick_slip_accelerations

    rng = np.random.default_rng(24)
    for _ in range(50):
        n_j, nl = 2, 1
        m = 6 + n_j
        M, f, v, jidx, fz, locked = _ss_case(rng, n_j, m, nl)
        M[0, 0] = -M[0, 0]  # indefinite, still symmetric and (almost surely) regular
        ref = stick_slip_accelerations(M, f, v, jidx, fz, locked, np.zeros(nl))
        a, tf, stuck, lam = np.empty(m), np.empty(n_j), np.empty(n_j, bool), np.empty(nl)
        assert dk.stick_slip_solve(M, f, v, jidx, dk.pack_frictions(fz), locked,
                                   np.zeros(nl), True, a, tf, stuck, lam,
                                   np.empty(dk.solve_work_size(m, n_j, nl))) == 0
        assert _rel(a, ref[0]) < REL
        assert np.array_equal(stuck, ref[2])
    sing = np.zeros((m, m))
    st = dk.stick_slip_solve(sing, f, v, jidx, dk.pack_frictions(fz), locked, np.zeros(nl),
                             True, a, tf, stuck, lam, np.empty(dk.solve_work_size(m, n_j, nl)))
    assert st == 1


def test_floating_terms_leaves_no_state_in_its_work_buffer():
    """The work buffer is scratch only: a dirty buffer gives the same result bit for bit."""
    from seamanip.systems.rmp import paper000_rmp

    chain = paper000_rmp().chain
    cp = dk.pack_chain(chain)
    rng = np.random.default_rng(25)
    q, qd, nu = rng.normal(size=3), rng.normal(size=3), rng.normal(size=6)
    R, (IB, _) = _rot(rng), _base(rng)
    out = []
    for work in (dk.work_buffer(3), np.full((4, dk.WORK_COLS), 1e30)):
        M, h = np.empty((9, 9)), np.empty(9)
        dk.floating_terms(cp, q, qd, nu, IB, IB, R, G, M, h, work)
        out.append((M, h))
    assert np.array_equal(out[0][0], out[1][0]) and np.array_equal(out[0][1], out[1][1])
    assert np.array_equal(out[0][0], out[0][0].T)  # symmetric by construction
