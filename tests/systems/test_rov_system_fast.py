"""The compiled multirate path of the assembled ROV against the reference code.

``RovPlant(implementation="fast")`` steps through :mod:`seamanip.vehicles.coupled_kernels`
(the block kernels composed; each kernel has its own differential tests against its
reference function, e.g. ``tests/vehicles/test_coupled_kernels.py``); here whole runs:
case 2 compiled equals reference to rounding (1e-9) and both agree with a tight run (same
method, 2.5 ms macro step) within the fixed-step error measured for 10 ms; stretches of
macro steps per compiled call equal single steps; the platform driven by held voltages
from a controller in the loop (no servo) equals the reference; a tether blow-up inside
a stretch is reported by the run loop, naming the tether.
"""

import numpy as np
import pytest

from seamanip.systems import rov_system as rs


def _rel(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


@pytest.fixture(scope="module")
def case2():
    s = rs.paper000_system(tether=True, lock_roll_trim=False, tether_segments=20, winch=True)
    x0 = rs.initial_state(s, position=[40.0, 0.0, 60.0], qd=[np.pi / 12, 0.0, 0.0])
    return s, rs.paper000_commands(), x0


def test_case2_fast_equals_reference_and_tight_run(case2):
    """Case 2, 2 s: fast = reference to rounding; both near the 2.5 ms run.

    Tolerances: fast vs reference 1e-9 m / rad (rounding only, measured ~1e-13); vs the
    tight run at 10 ms: hull position 2e-4 m, attitude 5e-5 rad, joints 5e-5 rad
    (measured 3.2e-5 m, 2.0e-6 rad, 5.8e-6 rad).
    """
    s, cmd, x0 = case2
    L = s.layout
    kw = dict(dt_out=0.05, method="multirate")
    fast = rs.simulate(s, x0, cmd, 2.0, macro_step=0.01, implementation="fast", **kw)
    ref = rs.simulate(s, x0, cmd, 2.0, macro_step=0.01, implementation="reference", **kw)
    tight = rs.simulate(s, x0, cmd, 2.0, macro_step=0.0025, **kw)
    assert fast.n_rhs == ref.n_rhs and fast.n_tether_steps == ref.n_tether_steps
    assert np.max(np.abs(fast.x[:, :L.tether.start] - ref.x[:, :L.tether.start])) < 1e-9
    assert _rel(fast.x[:, L.tether], ref.x[:, L.tether]) < 1e-9
    rpy = rs.fr.quat_to_rpy
    assert np.max(np.abs(fast.x[:, L.pos] - tight.x[:, L.pos])) < 2e-4
    assert np.max(np.abs(rpy(fast.x[:, L.quat]) - rpy(tight.x[:, L.quat]))) < 5e-5
    assert np.max(np.abs(fast.x[:, L.q] - tight.x[:, L.q])) < 5e-5
    # and the hull did move under the tether (the comparison is not of a state at rest)
    assert np.max(np.abs(fast.x[:, L.nu])) > 1e-2


def test_winch_subcycle_keeps_15_ms_stable(case2):
    """The winch drum mode (|lambda| ~ 230 1/s) bounds the plain scheme to H <~ 12 ms.

    The run loop refuses 15 ms before running, naming the winch mode (the bound is computed
    from the model: 2.785 / |lambda|_max of the macro-stepped part). Stepped by hand past
    that refusal, at 15 ms the plain multirate step lets the drum speed grow (measured 0.19 rad/s within
    1.2 s against 3.0e-3 in the 2.5 ms run); integrated in the tether's sub-cycle it
    follows the tight run (bounds: drum speed within 1e-5 rad/s, hull position 3e-4 m;
    measured 6.2e-7 rad/s and 2.1e-4 m over 1.2 s). At 10 ms both variants agree to 1e-6 m
    (measured 1.2e-8 m).
    """
    s, cmd, x0 = case2
    L = s.layout
    kw = dict(dt_out=0.15, method="multirate")
    tight = rs.simulate(s, x0, cmd, 1.2, macro_step=0.0025, **kw)
    from seamanip.sim.loop import StepTooLargeError
    from seamanip.systems.rov_plant import RovPlant

    with pytest.raises(StepTooLargeError, match=r"winch mode, \|lambda\| = 2[0-9]{2} 1/s"):
        rs.simulate(s, x0, cmd, 1.2, macro_step=0.015, **kw)
    plant = RovPlant(s, cmd.q_ref, cmd.u_pmp(0.0), x_ref=x0)
    assert 0.011 < plant.max_stable_step() < 0.0135
    u = {"u": np.asarray(cmd.u_pmp(0.0), float)}
    xs, x = [x0], x0.copy()
    for k in range(80):
        x = plant.normalise(plant.advance(0.015 * k, x, u, 0.015))
        if (k + 1) % 10 == 0:
            xs.append(x)
    plain_x = np.array(xs)
    sub = rs.simulate(s, x0, cmd, 1.2, macro_step=0.015, winch_subcycle=True, **kw)
    w = L.winch.start
    assert np.max(np.abs(plain_x[:, w])) > 10 * np.max(np.abs(tight.x[:, w]))
    assert np.max(np.abs(sub.x[:, w] - tight.x[:, w])) < 1e-5
    assert np.max(np.abs(sub.x[:, L.pos] - tight.x[:, L.pos])) < 3e-4
    a = rs.simulate(s, x0, cmd, 0.6, macro_step=0.01, **kw)
    b = rs.simulate(s, x0, cmd, 0.6, macro_step=0.01, winch_subcycle=True, **kw)
    assert np.max(np.abs(a.x[:, L.pos] - b.x[:, L.pos])) < 1e-6
    with pytest.raises(ValueError, match="winch_subcycle"):
        rs.simulate(s, x0, cmd, 0.3, macro_step=0.01, winch_subcycle=True,
                    implementation="reference", **kw)


def test_stretches_equal_single_steps_with_a_controller(case2):
    """A controller at 20 Hz and output every 0.1 s: stretches of 5 steps per compiled call
    give the states of stepping one macro step per call (``advance``) to rounding."""
    from seamanip.sim.loop import simulate
    from seamanip.systems.rov_plant import RovPlant

    s, cmd, x0 = case2

    from seamanip.control.interface import FunctionController

    def surge(t, y):
        return {"u": np.array([0.2 + 0.1 * np.sin(t), -0.2, 0.05 * np.cos(2 * t)])}

    plant = RovPlant(s, cmd.q_ref, cmd.u_pmp(0.0), x_ref=x0)
    a = simulate(plant, x0, 1.0, dt_out=0.1, method="fixed", step=0.01,
                 controllers=[FunctionController(surge, 20.0, "surge")])

    one = RovPlant(s, cmd.q_ref, cmd.u_pmp(0.0), x_ref=x0)
    one.advance_span = None  # the loop then calls advance() once per macro step
    b = simulate(one, x0, 1.0, dt_out=0.1,
                 method="fixed", step=0.01, controllers=[FunctionController(surge, 20.0, "surge")])
    assert a.x.shape == b.x.shape == (11, x0.size)
    assert np.max(np.abs(a.x - b.x)) < 1e-11
    assert a.info["tether_substeps"] == b.info["tether_substeps"] > 0
    assert not np.allclose(a.inputs["u"][0], a.inputs["u"][-1])  # the controller acted


def test_held_voltages_compiled_equal_reference(case2):
    """No servo: a controller in the loop writes joint voltages (``V_joint``); the compiled
    path (held voltages in the kernel) equals the reference path to 1e-9."""
    from dataclasses import replace

    from seamanip.sim.loop import simulate
    from seamanip.systems.rov_plant import RovPlant

    s = replace(case2[0], controller=None)
    x0 = rs.initial_state(s, position=[40.0, 0.0, 60.0])

    from seamanip.control.interface import FunctionController

    def volts(t, y):
        return {"V_joint": np.array([3.0 * np.sin(2 * t), -1.0, 0.5])}

    runs = [simulate(RovPlant(s, None, [0.2, -0.2, 0.0], implementation=impl, x_ref=x0),
                     x0, 1.0, dt_out=0.1, method="fixed", step=0.01, controllers=[FunctionController(volts, 50.0, "volts")])
            for impl in ("fast", "reference")]
    L = s.layout
    assert np.max(np.abs(runs[0].x - runs[1].x)) < 1e-9
    assert np.ptp(runs[0].x[:, L.q][:, 0]) > 1e-3  # the joint moved under the voltages


def test_tether_blow_up_in_a_stretch_names_the_tether(case2):
    """A tether sub-step beyond its RK4 bound (courant 3): the state turns non-finite inside
    a compiled stretch; the loop stops with the samples before and names the tether."""
    from dataclasses import replace

    from seamanip.sim.loop import SimulationDivergedError, simulate
    from seamanip.systems.rov_plant import RovPlant

    s, cmd, x0 = case2
    tm = s.tether
    s = replace(s, tether=replace(tm, line=replace(tm.line, EA=tm.line.EA * 100.0)))
    plant = RovPlant(s, cmd.q_ref, cmd.u_pmp(0.0), x_ref=x0)
    plant.courant = 3.0  # past the constructor's check, as a bad model would
    with pytest.raises(SimulationDivergedError, match="tether") as e:
        simulate(plant, x0, 5.0, dt_out=0.1, method="fixed", step=0.01)
    part = e.value.partial
    assert part is not None and part.t.size >= 1 and np.all(np.isfinite(part.x))


def test_decompose_many_compiled_equals_reference(case2):
    """The RMP-law split of a record through the kernels equals decompose() per sample."""
    from seamanip.systems.rov_outputs import decompose_many

    s, cmd, x0 = case2
    r = rs.simulate(s, x0, cmd, 1.0, dt_out=0.1, macro_step=0.01, method="multirate")
    a = decompose_many(s, r.t, r.x, cmd)
    b = decompose_many(s, r.t, r.x, cmd, compiled=False)
    assert set(a) == set(b)
    for k in a:
        assert a[k].shape == b[k].shape
        scale = max(float(np.max(np.abs(b[k].astype(float)))), 1e-300)
        assert np.max(np.abs(a[k].astype(float) - b[k].astype(float))) <= 1e-10 * scale, k
    assert np.max(np.abs(a["T_G"])) > 1.0 and np.max(a["tether_tension_bottom"]) > 1.0


def test_compiled_signals_equal_the_reference():
    from seamanip import frames as fr
    from seamanip.systems import rov_system as rs
    from seamanip.systems.rov_plant import rov_outputs, rov_outputs_reference

    s = rs.paper000_system(tether=True, lock_roll_trim=False, winch=True)
    rng = np.random.default_rng(11)
    x = rs.initial_state(s, (1.0, 2.0, 30.0), (0.1, -0.2, 2.5))
    L = s.layout
    cases = 0
    for k in range(40):
        xx = x + rng.normal(scale=0.5, size=x.size)
        if k % 4 == 0:  # a negative scalar part, an unnormalised quaternion
            xx[L.quat] = -2.0 * fr.rpy_to_quat(rng.uniform(-3, 3, 3))
        if k == 5:  # gimbal lock of the hull
            xx[L.quat] = fr.rpy_to_quat([0.3, np.pi / 2, 0.2])
        a, b = rov_outputs(s, xx), rov_outputs_reference(s, xx)
        assert set(a) == set(b)
        for name in b:
            np.testing.assert_allclose(a[name], b[name], rtol=0, atol=1e-13, err_msg=name)
        cases += 1
    assert cases == 40
