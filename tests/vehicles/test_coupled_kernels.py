"""Differential tests: the compiled coupled ROV right-hand side vs ``rov_system.evaluate``.

Random states of paper 000's case 2 (hull + platform + winch + tether force), case 1
(roll and trim locked), friction off, dynamic joint electrics and a sea current: joints
slipping, stuck and breaking away, held and controller-computed voltages; relative
tolerance 1e-12 to the largest entry.
"""

from dataclasses import replace

import numpy as np
import pytest

from seamanip.hydro.current import Current
from seamanip.systems import rov_system as rs
from seamanip.vehicles import coupled_kernels as ck
from seamanip.vehicles import rov as rv

REL = 1e-12


def _rel(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


def _systems():
    case2 = rs.paper000_system(tether=True, lock_roll_trim=False, tether_segments=20,
                               winch=True)
    cur_hull = rv.RovModel(case2.hull.rov, rv.Environment(
        current=Current(depths=(0.0, 100.0), speeds=(0.5, 0.2), direction_deg=60.0)))
    return {
        "case2": case2,
        "case1": rs.paper000_system(lock_roll_trim=True),
        "case1_nofriction": rs.paper000_system(lock_roll_trim=True, friction=False),
        "free_nofriction": rs.paper000_system(lock_roll_trim=False, friction=False),
        "dynamic_current": replace(case2, hull=cur_hull, electrical="dynamic"),
        "current": replace(case2, hull=cur_hull),
        "no_feedforward": replace(case2, controller=rs.JointController(kd=3.0,
                                                                       feedforward=False)),
    }


@pytest.mark.parametrize("name", list(_systems()))
def test_coupled_rhs_equals_evaluate(name):
    s = _systems()[name]
    cmd = rs.paper000_commands()
    L = s._layout
    x0 = rs.initial_state(s, position=[40.0, 0.0, 60.0], static_tether=False)
    pk = ck.pack_rov_system(s)
    n = s.rmp.n
    ao = ck.aux_offsets(n)
    nm = L.mech.stop
    rng = np.random.default_rng(sum(map(ord, name)))
    locked = bool(s.locked_dofs)
    n_stuck = 0
    tether = s.tether is not None
    for k in range(40):
        x = x0.copy()
        x[L.quat] = rs.fr.rpy_to_quat(rng.uniform(-0.5, 0.5, 3) * (not locked))
        x[L.quat] *= rng.uniform(0.95, 1.05)
        x[L.nu] = rng.normal(size=6) * 0.3
        if locked:
            x[L.nu][[3, 4]] = 0.0
        x[L.thr] = rng.normal(size=L.thr.stop - L.thr.start) * 100.0
        x[L.q] = rng.uniform(-0.5, 0.5, 3)
        qd = rng.normal(size=3) * 0.3
        qd[rng.random(3) < 0.4] = rng.uniform(-1e-4, 1e-4)  # inside the stick band
        x[L.qd] = qd
        x[L.ie] = rng.normal(size=3) * 1e-3
        x[L.cur] = rng.normal(size=L.cur.stop - L.cur.start)
        t = rng.uniform(0, 60)
        if k % 3 == 2:  # near the commanded state: the controller holds joints 2, 3 stuck
            x[L.q] = [cmd.q_ref(t)[0][0], 0.0, 0.0]
            x[L.nu] *= 0.01
            x[L.ie] = 0.0
        F, Mend, T0 = np.zeros(3), np.zeros((3, 3)), 0.0
        TF = None
        if tether:
            x[L.winch] = [rng.normal() * 0.1, 100.0 + rng.normal(), rng.normal() * 0.1]
            B = rng.normal(size=(3, 3))
            F, Mend, T0 = rng.normal(size=3) * 20.0, B @ B.T + np.eye(3), abs(rng.normal(12, 3))
            TF = (F, Mend, T0)
        u = np.asarray(cmd.u_pmp(t), float)
        qref = np.array(cmd.q_ref(t), float)
        dx, aux = np.empty(nm), np.empty(4 * n + 18)
        for held in (True, False):
            V = rng.normal(size=3) * (30.0, 3.0, 0.05)[k % 3]
            ev = rs.evaluate(s, t, x, cmd, voltage=V.copy() if held else None,
                             tether_force=TF)
            Vk = V.copy()
            st = ck.coupled_rhs(*pk.rhs_args, x[:nm], u, qref, Vk, not held, F, Mend, T0,
                                tether, dx, aux)
            assert st == 0
            assert _rel(dx, ev.dx[:nm]) < REL
            assert _rel(Vk, ev.voltage) < REL
            assert _rel(aux[ao["T_J"]], ev.T_J) < REL
            assert np.max(np.abs(aux[ao["T_F"]] - ev.T_F)) <= REL * max(
                np.max(np.abs(ev.T_F)), 1.0)
            assert np.array_equal(aux[ao["stuck"]] > 0.5, ev.stuck)
            assert _rel(aux[ao["hull_f"]], ev.hull_f) < REL
            assert np.max(np.abs(aux[ao["lock_wrench"]] - ev.lock_wrench)) <= REL * max(
                np.max(np.abs(ev.lock_wrench)), 1.0)
            assert np.max(np.abs(aux[ao["T_T"]] - ev.T_T)) <= REL * max(np.max(np.abs(ev.T_T)),
                                                                       1.0)
            if not held:
                assert np.array_equal(aux[ao["ie_rate"]], ev.dx[L.ie])
            n_stuck += int(ev.stuck.sum())
    assert n_stuck > 5 or not s.friction  # the stick branch was exercised


def test_status_on_bad_command():
    s = rs.paper000_system()
    pk = ck.pack_rov_system(s)
    L = s._layout
    x = rs.initial_state(s)
    nm = L.mech.stop
    st = ck.coupled_rhs(*pk.rhs_args, x[:nm], np.array([0.1, 2.0, 0.0]), np.zeros((3, 3)),
                        np.zeros(3), True, np.zeros(3), np.zeros((3, 3)), 0.0, False,
                        np.empty(nm), np.empty(30))
    assert st == 2


@pytest.mark.parametrize("name,t_end", [("case2", 2.0), ("case1", 2.0),
                                        ("current", 1.0)])
def test_compiled_multirate_equals_reference(name, t_end):
    """Whole runs: the compiled loop = the reference multirate path to 1e-9 (rounding)."""
    s = _systems()[name]
    cmd = rs.paper000_commands()
    L = s._layout
    x0 = rs.initial_state(s, position=[40.0, 0.0, 60.0], qd=[np.pi / 12, 0.0, 0.0],
                          static_tether=name != "current")  # statics: still water
    ref = rs.simulate(s, x0, cmd, t_end, dt_out=0.05, method="multirate", macro_step=0.01,
                      implementation="reference")
    t, X, n_rhs, n_teth = ck.simulate_multirate(s, x0, cmd, t_end, dt_out=0.05,
                                                macro_step=0.01)
    assert np.allclose(t, ref.t, rtol=0, atol=1e-12)
    assert n_rhs == ref.n_rhs and n_teth == ref.n_tether_steps
    nm = L.mech.stop
    assert np.max(np.abs(X[:, :nm] - ref.x[:, :nm])) < 1e-9
    if s.tether is not None:
        assert _rel(X[:, nm:], ref.x[:, nm:]) < 1e-9
    assert np.max(np.abs(X[:, L.nu])) > 1e-2  # the hull did move


def test_simulate_multirate_errors():
    s = rs.paper000_system()
    x0 = rs.initial_state(s)
    bad = rs.Commands(rs.paper000_commands().q_ref, lambda t: np.array([0.0, 1.0 + t, 0.0]))
    with pytest.raises(ValueError, match="thruster 'right'"):
        ck.simulate_multirate(s, x0, bad, 0.1, dt_out=0.01)
    with pytest.raises(ValueError, match="dt_out"):
        ck.simulate_multirate(s, x0, rs.paper000_commands(), 0.1, dt_out=0.015)


def test_pack_commands_vectorised_equals_scalar_calls():
    cmd = rs.paper000_commands()
    U, QR = ck.pack_commands(cmd, 50, 0.01, 3, 3, t0=2.0)
    for j in range(U.shape[0]):
        t = 2.0 + (j // 2) * 0.01 + (0.005 if j % 2 else 0.0)
        assert _rel(U[j], cmd.u_pmp(t)) < 1e-13
        assert _rel(QR[j], np.array(cmd.q_ref(t))) < 1e-13

    def scalar_only(t):  # an `if` on t: not vectorisable, the scalar loop is used
        q = np.array([0.1 * t if t < 0.2 else 0.02, 0.0, 0.0])
        return q, np.zeros(3), np.zeros(3)

    U2, QR2 = ck.pack_commands(rs.Commands(scalar_only, cmd.u_pmp), 50, 0.01, 3, 3)
    assert QR2[10, 0, 0] == 0.1 * 0.05 and QR2[-1, 0, 0] == 0.02


def test_compiled_winch_subcycle_equals_fast_path():
    """The winch in the tether's sub-cycle at a 15 ms macro step (stable only with it)."""
    s = _systems()["case2"]
    cmd = rs.paper000_commands()
    L = s._layout
    x0 = rs.initial_state(s, position=[40.0, 0.0, 60.0], qd=[np.pi / 12, 0.0, 0.0])
    ref = rs.simulate(s, x0, cmd, 1.5, dt_out=0.075, method="multirate", macro_step=0.015,
                      implementation="fast", winch_subcycle=True)
    t, X, n_rhs, n_teth = ck.simulate_multirate(s, x0, cmd, 1.5, dt_out=0.075,
                                                macro_step=0.015, winch_subcycle=True)
    assert n_rhs == ref.n_rhs and n_teth == ref.n_tether_steps
    nm = L.mech.stop
    assert np.max(np.abs(X[:, :nm] - ref.x[:, :nm])) < 1e-9
    assert _rel(X[:, nm:], ref.x[:, nm:]) < 1e-9
    assert np.max(np.abs(X[:, L.winch][:, 0])) > 1e-4  # the drum did turn
    with pytest.raises(ValueError, match="needs a winch"):
        ck.simulate_multirate(_systems()["case1"], rs.initial_state(_systems()["case1"]), cmd,
                              0.1, winch_subcycle=True)


def test_on_times_accepts_only_what_equals_the_scalar_calls():
    from seamanip.vehicles.coupled_kernels import on_times

    T = np.linspace(0.0, 3.0, 31)
    got = on_times(lambda t: (np.sin(t) * np.ones(2), np.cos(t) * np.ones(2),
                             (0.0 * t + 1.0) * np.ones(2)),
                   T, (3, 2))
    assert got.shape == (31, 3, 2)
    np.testing.assert_allclose(got[:, 0, 1], np.sin(T), rtol=0, atol=1e-15)
    assert on_times(lambda t: float(t), T, (1,)) is None  # scalar times only
    # broadcasts but differs from its scalar calls (a hidden state): refused
    calls = []

    def stateful(t):
        calls.append(1)
        return np.full(np.shape(t), float(len(calls)))

    assert on_times(stateful, T, (1,)) is None
