"""Controller interface: zero-order hold, multi-rate ticks, cascades, sensors, fixed step."""

from __future__ import annotations

import numpy as np
import pytest

from seamanip.control.interface import (
    FunctionController,
    Plant,
    event_times,
    simulate_closed_loop,
)
from seamanip.control.sensors import Sensor


def integrator_plant() -> Plant:
    """x' = u (scalar): the state is the exact integral of the held command."""
    return Plant(rhs=lambda t, x, c: np.array([c["u"][0]]),
                 outputs=lambda t, x, c: {"x": x.copy(), "t": np.array([t])},
                 commands0={"u": np.zeros(1)}, limits={"u": ([-5.0], [5.0])})


class Counter:
    """A class controller: u = k-th tick index (tests ZOH and reset)."""

    def __init__(self, rate_hz: float) -> None:
        self.rate_hz = rate_hz
        self.name = "counter"
        self.k = 99

    def reset(self) -> None:
        self.k = 0

    def step(self, t, m):
        u = float(self.k)
        self.k += 1
        return {"u": [u]}


def test_zero_order_hold_is_exact():
    # u_k = k on [k h, (k+1) h): x(T) = h * sum_{k<n} k = h n (n-1) / 2, clipped at 5
    h = 0.1
    res = simulate_closed_loop(integrator_plant(), [0.0], [Counter(1 / h)], 0.5, dt_out=h,
                               rtol=1e-12, atol=1e-14)
    n = np.arange(6)
    assert np.allclose(res.x[:, 0], h * n * (n - 1) / 2, atol=1e-12)
    assert np.allclose(res.t, n * h)
    # the commands in force on [t_k, t_k+1)
    assert np.allclose(res.commands["u"][:, 0], n)


def test_limits_clip_and_are_logged():
    res = simulate_closed_loop(integrator_plant(), [0.0], [Counter(10.0)], 1.0, dt_out=0.1)
    lg = res.logs["counter"]
    assert lg.commands["u"].max() == 5.0
    assert np.array_equal(lg.clipped["u"], np.arange(lg.t.size) > 5)


def test_multirate_ticks_and_cascade():
    # outer loop at 2 Hz writes a set-point signal "r"; inner loop at 10 Hz reads it
    outer = FunctionController(lambda t, m: {"r": [1.0 + t]}, 2.0, "outer")
    seen = []

    def inner(t, m):
        seen.append((t, float(m["r"][0]), float(m["x"][0])))
        return {"u": [0.0]}

    res = simulate_closed_loop(integrator_plant(), [0.0], [outer, (inner, 10.0)], 1.0,
                               sensors=[Sensor("x")], dt_out=0.05)
    assert np.allclose(res.logs["outer"].t, [0.0, 0.5, 1.0])
    assert np.allclose(res.logs["inner"].t, np.arange(11) * 0.1)
    for t, r, _ in seen:  # the held outer command (same-instant ticks: outer first)
        assert r == pytest.approx(1.0 + 0.5 * np.floor(t / 0.5 + 1e-9))
    assert np.allclose(res.commands["r"][:, 0], 1.0 + 0.5 * np.floor(res.t / 0.5 + 1e-9))


def test_event_grid_merges_coincident_times():
    t, ticks, out = event_times(0.0, 1.0, [10.0, 4.0], 0.25)
    assert np.allclose(t, np.unique(np.round(np.r_[np.arange(11) / 10, np.arange(5) / 4], 12)))
    assert ticks[:, 0].sum() == 11 and ticks[:, 1].sum() == 5 and out.sum() == 5


def test_sensor_delay_noise_bias_quantisation():
    # x' = cos t  =>  x = sin t; delayed sensor reads sin(t - d)
    plant = Plant(rhs=lambda t, x, c: np.array([np.cos(t)]),
                  outputs=lambda t, x, c: {"x": x.copy()}, commands0={})
    d = 0.237  # not a multiple of anything: interpolated on the 1 ms output grid
    sensors = [Sensor("x", "x_delayed", delay_s=d),
               Sensor("x", "x_noisy", noise_std=0.05, bias=0.3),
               Sensor("x", "x_quant", resolution=0.1)]
    log = []
    ctrl = FunctionController(lambda t, m: log.append((t, dict(m))) or {}, 50.0, "probe")
    res = simulate_closed_loop(plant, [0.0], [ctrl], 8.0, sensors=sensors, dt_out=2e-3,
                               method="DOP853", rtol=1e-12, atol=1e-14, seed=7)
    t = np.array([a for a, _ in log])
    yd = np.array([m["x_delayed"][0] for _, m in log])
    exact = np.where(t - d > 0, np.sin(np.maximum(t - d, 0.0)), 0.0)
    assert np.max(np.abs(yd - exact)) < 6e-7  # linear interpolation error h^2/8 = 5e-7
    noise = np.array([m["x_noisy"][0] for _, m in log]) - np.sin(t) - 0.3
    assert abs(noise.mean()) < 4 * 0.05 / np.sqrt(t.size)  # unbiased after the bias
    assert noise.std() == pytest.approx(0.05, rel=0.11)  # 401 samples: 3 sigma = 10.6 %
    q = np.array([m["x_quant"][0] for _, m in log])
    assert np.allclose(q / 0.1, np.round(q / 0.1)) and np.max(np.abs(q - np.sin(t))) <= 0.05
    # the same seed reproduces the noise exactly; another seed does not
    res2 = simulate_closed_loop(plant, [0.0], [ctrl], 1.0, sensors=sensors, dt_out=1e-2, seed=7)
    res3 = simulate_closed_loop(plant, [0.0], [ctrl], 1.0, sensors=sensors, dt_out=1e-2, seed=8)
    a = res2.logs["probe"].measurements["x_noisy"]
    assert np.allclose(a, res.logs["probe"].measurements["x_noisy"][:a.shape[0]], atol=1e-5)
    assert np.max(np.abs(a - res3.logs["probe"].measurements["x_noisy"])) > 0.02


def test_fixed_step_matches_adaptive():
    # damped oscillator under a sampled P controller: RK4 at 1 ms vs DOP853 at 1e-12
    def rhs(t, x, c):
        return np.array([x[1], -x[0] - 0.2 * x[1] + c["u"][0]])

    plant = Plant(rhs, lambda t, x, c: {"x": x.copy()}, {"u": [0.0]})
    ctrl = FunctionController(lambda t, m: {"u": [2.0 * (1.0 - m["x"][0])]}, 20.0, "p")
    a = simulate_closed_loop(plant, [0.0, 0.0], [ctrl], 5.0, [Sensor("x")], dt_out=0.05,
                             method="DOP853", rtol=1e-12, atol=1e-14)
    b = simulate_closed_loop(plant, [0.0, 0.0], [ctrl], 5.0, [Sensor("x")], dt_out=0.05,
                             fixed_dt=1e-3)
    assert np.max(np.abs(a.x - b.x)) < 1e-9


def test_errors_name_the_problem():
    c1 = FunctionController(lambda t, m: {"u": [0.0]}, 1.0, "a")
    c2 = FunctionController(lambda t, m: {"u": [1.0]}, 1.0, "b")
    with pytest.raises(ValueError, match="written by both"):
        simulate_closed_loop(integrator_plant(), [0.0], [c1, c2], 1.0)
    with pytest.raises(ValueError, match="rate_hz"):
        simulate_closed_loop(integrator_plant(), [0.0], [FunctionController(lambda t, m: {}, 0.0)],
                             1.0)
    with pytest.raises(ValueError, match="shape"):
        simulate_closed_loop(integrator_plant(), [0.0],
                             [FunctionController(lambda t, m: {"u": [0.0, 1.0]}, 1.0)], 1.0)
    with pytest.raises(ValueError, match="noise_std"):
        Sensor("x", noise_std=-1.0)


def test_signal_history_forgets_only_what_no_reading_needs():
    from seamanip.control.sensors import Sensor, SensorBank

    bank = SensorBank([Sensor("x", delay_s=0.05), Sensor("x", name="x_now")], seed=1)
    dt = 0.001
    for k in range(20000):
        t = k * dt
        bank.record(t, {"x": np.array([np.sin(t)])})
        if k % 10 == 0:
            r = bank.read(t)
            want = np.sin(max(t - 0.05, 0.0))
            assert abs(r["x"][0] - want) < 1e-6, (t, r["x"], want)
            assert r["x_now"][0] == pytest.approx(np.sin(t), abs=1e-15)
    h = bank._hist["x"]
    assert len(h.t) < 2100  # not the 20000 samples of the run
