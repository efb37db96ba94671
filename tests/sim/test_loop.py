"""The one run loop against closed forms and scipy's own drivers."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from seamanip.control.interface import Plant, simulate_closed_loop
from seamanip.sim.loop import SimulationDivergedError, StepTooLargeError, simulate
from seamanip.sim.system import Block, FunctionSystem, Input

W = 3.0  # rad/s
Z = 0.05


def osc_rhs(t, x, u):
    return np.array([x[1], -W * W * x[0] - 2 * Z * W * x[1] + u["F"][0]])


def osc(max_step=np.inf):
    return FunctionSystem(osc_rhs, 2, (Input("F", (1,), "N", -1.0, 1.0),), max_step=max_step,
                          blocks=(Block("position", 1, "m"), Block("velocity", 1, "m s-1")))


def exact(t, x0=1.0):
    wd = W * np.sqrt(1 - Z * Z)
    return np.exp(-Z * W * t) * (x0 * np.cos(wd * t) + Z * W * x0 / wd * np.sin(wd * t))


def test_adaptive_equals_solve_ivp_and_closed_form():
    run = simulate(osc(), [1.0, 0.0], 10.0, dt_out=0.1, rtol=1e-10, atol=1e-12)
    t = np.linspace(0, 10, 101)
    ref = solve_ivp(lambda t, x: osc_rhs(t, x, {"F": np.zeros(1)}), (0, 10), [1.0, 0.0],
                    method="DOP853", t_eval=t, rtol=1e-10, atol=1e-12)
    assert run.complete and run.t.shape == (101,)
    np.testing.assert_array_equal(run.x, ref.y.T)
    np.testing.assert_allclose(run.x[:, 0], exact(t), atol=1e-9)
    assert run.state("position").shape == (101, 1)


def test_events_located_as_solve_ivp():
    def ev(t, x):
        return x[0]
    ev.terminal = True
    ev.direction = -1.0

    class S:
        layout = osc().layout
        inputs = osc().inputs
        rhs = staticmethod(osc().rhs)
        outputs = staticmethod(osc().outputs)
        max_stable_step = staticmethod(lambda: np.inf)
        hits = []

        def events(self):
            return [ev]

        def on_event(self, t, x, i):
            self.hits.append(t)
            x = x.copy()
            x[0] = -1e-12  # past the crossing, as a system restarting from an event must
            return x

    s = S()
    run = simulate(s, [1.0, 0.0], 3.0, dt_out=0.5, rtol=1e-10, atol=1e-12)
    ref = solve_ivp(lambda t, x: osc_rhs(t, x, {"F": np.zeros(1)}), (0, 3), [1.0, 0.0],
                    method="DOP853", events=ev, rtol=1e-10, atol=1e-12)
    assert s.hits[0] == ref.t_events[0][0]
    assert run.n_events >= 1
    wd = W * np.sqrt(1 - Z * Z)
    # first downward zero crossing of the closed form
    from scipy.optimize import brentq
    t1 = brentq(exact, 0.1, np.pi / wd)
    assert abs(s.hits[0] - t1) < 1e-8


def test_controllers_equal_simulate_closed_loop():
    def pd(t, m):
        return {"F": [-2.0 * m["x"][0] - 0.5 * m["x"][1]]}

    plant = Plant(osc_rhs, lambda t, x, c: {"x": x}, {"F": [0.0]}, {"F": ([-1.0], [1.0])})
    from seamanip.control.sensors import Sensor

    sens = [Sensor("x", noise_std=0.01, delay_s=0.1)]
    a = simulate_closed_loop(plant, [1.0, 0.0], [(pd, 20.0)], 5.0, sens, dt_out=0.1,
                             method="RK45", rtol=1e-8, atol=1e-10)
    b = simulate(osc(), [1.0, 0.0], 5.0, dt_out=0.1, controllers=[(pd, 20.0)], sensors=sens,
                 rk_method="RK45", rtol=1e-8, atol=1e-10)
    np.testing.assert_array_equal(a.t, b.t)
    np.testing.assert_array_equal(a.x, b.x)
    # the command saturates at the start (|-2| > 1): the time is reported
    assert b.saturation_s["F"] > 0.0


def test_fixed_rk4_order_and_step_bound():
    errs = []
    for H in (0.02, 0.01):
        run = simulate(osc(0.05), [1.0, 0.0], 2.0, dt_out=0.1, method="fixed", step=H)
        errs.append(np.max(np.abs(run.x[:, 0] - exact(run.t))))
    assert 12 < errs[0] / errs[1] < 20  # fourth order: 2^4
    with pytest.raises(StepTooLargeError, match="allowed: <= 0.05 s"):
        simulate(osc(0.05), [1.0, 0.0], 2.0, dt_out=0.1, method="fixed", step=0.1)


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_blow_up_stops_and_keeps_the_samples_before():
    unstable = FunctionSystem(lambda t, x, u: np.array([x[0] ** 2]), 1,
                              blocks=(Block("growth", 1, "1"),))
    with pytest.raises(SimulationDivergedError, match="'growth' became non-finite") as e:
        simulate(unstable, [1.0], 2.0, dt_out=0.01, method="fixed", step=0.01)
    part = e.value.partial
    assert not part.complete and 0.9 < part.t[-1] < 1.2 and np.all(np.isfinite(part.x))


def test_stop_request_returns_prefix():
    calls = [0]

    def stop():
        calls[0] += 1
        return calls[0] > 250

    run = simulate(osc(), [1.0, 0.0], 1e4, dt_out=0.1, method="fixed", step=0.01,
                   should_stop=stop, poll_every_s=0.0)
    full = simulate(osc(), [1.0, 0.0], run.t[-1], dt_out=0.1, method="fixed", step=0.01)
    assert not run.complete
    np.testing.assert_array_equal(run.x, full.x[: run.x.shape[0]])


def test_checkpoints_are_prefixes():
    seen = []
    simulate(osc(), [1.0, 0.0], 5.0, dt_out=0.1, method="fixed", step=0.01,
             on_checkpoint=lambda r: seen.append(r), checkpoint_every_s=0.0)
    last = seen[-1]
    for r in seen[:-1]:
        np.testing.assert_array_equal(r.x, last.x[: r.x.shape[0]])


@pytest.mark.parametrize("method", ["fixed", "adaptive"])
def test_recording_preallocates_and_checkpoints_are_views(method):
    """Times, states, held inputs and outputs go into buffers sized before the run: every
    checkpoint's Run is views of them (no copies), and the buffers never grew."""
    seen = []

    def pd(t, m):
        return {"F": [-0.5 * m["x"][0]], "setpoint": [0.1 * t]}

    from seamanip.control.sensors import Sensor

    kw = dict(method="fixed", step=0.01) if method == "fixed" else dict(rk_method="RK45")
    run = simulate(osc(), [1.0, 0.0], 3.0, dt_out=0.1, controllers=[(pd, 10.0)],
                   sensors=[Sensor("x")], on_checkpoint=seen.append, checkpoint_every_s=0.0,
                   **kw)
    assert run.t.shape == (31,) and run.x.shape == (31, 2)
    assert set(run.inputs) == {"F", "setpoint"} and run.inputs["setpoint"].shape == (31, 1)
    assert run.outputs and all(v.shape[0] == 31 for v in run.outputs.values())
    np.testing.assert_array_equal(run.inputs["setpoint"][:, 0], 0.1 * run.t)
    for name in ("t", "x"):
        base = getattr(run, name).base
        assert base is not None and base.shape[0] == 31  # exactly the samples: no growth
    assert len(seen) >= 2
    for r in seen:
        n = r.t.size
        assert np.shares_memory(r.x, run.x) and np.shares_memory(r.t, run.t)
        for k, v in r.inputs.items():
            assert np.shares_memory(v, run.inputs[k])
            np.testing.assert_array_equal(v, run.inputs[k][:n])
        for k, v in r.outputs.items():
            assert np.shares_memory(v, run.outputs[k])
        np.testing.assert_array_equal(r.x, run.x[:n])


def test_a_signal_first_held_later_is_nan_before():
    """An internal signal a controller writes from its second tick on is NaN before."""
    def late(t, m):
        return {"F": [0.0]} if t < 0.5 else {"F": [0.0], "mode": [1.0]}

    run = simulate(osc(), [1.0, 0.0], 1.0, dt_out=0.1, method="fixed", step=0.01,
                   controllers=[(late, 10.0)])
    mode = run.inputs["mode"][:, 0]
    assert np.all(np.isnan(mode[run.t < 0.5 - 1e-9])) and np.all(mode[run.t >= 0.5 - 1e-9] == 1)
