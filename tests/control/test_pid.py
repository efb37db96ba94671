"""PID: exact discrete closed loop (python-control), continuous analytic limits, anti-windup.

References: (1) the closed loop of the ZOH-discretised plant with the PID's own discrete
transfer functions, computed by python-control (independent of the scheduler and of the
PID's state update); (2) analytic continuous closed-loop responses, which the sampled
loop approaches as O(h); (3) the fixed point of the back-calculation integrator.
"""

from __future__ import annotations

import control
import numpy as np
import pytest

from seamanip.control.interface import Plant, simulate_closed_loop
from seamanip.control.pid import PID, PIDGains, PIDLoop
from seamanip.control.sensors import Sensor


def lti_plant(A, B, C):
    A, B, C = (np.atleast_2d(np.asarray(M, float)) for M in (A, B, C))
    return Plant(rhs=lambda t, x, c: A @ x + B[:, 0] * c["u"][0],
                 outputs=lambda t, x, c: {"y": C @ x}, commands0={"u": [0.0]})


def run_loop(plant, nx, pid, r, t_end, dt_out=None, adaptive=False):
    """Adaptive DOP853 (1e-12) or RK4 at the sampling period (exact to ~h^5 for LTI)."""
    loop = PIDLoop(pid, "y", "u", setpoint=r, name="pid", initial=(0.0, 0.0, 0.0))
    return simulate_closed_loop(plant, np.zeros(nx), [loop], t_end, [Sensor("y")],
                                dt_out=dt_out or pid.dt, method="DOP853", rtol=1e-12,
                                atol=1e-14, fixed_dt=None if adaptive else pid.dt,
                                record_outputs=False)


@pytest.mark.parametrize("rule", ["forward", "backward", "tustin"])
def test_matches_exact_discrete_closed_loop(rule):
    # second-order plant 1 / (s^2 + 0.4 s + 1), PID with filter and set-point weights
    A, B, C = [[0, 1], [-1, -0.4]], [[0], [1]], [[1, 0]]
    h = 0.05
    pid = PID(PIDGains(kp=3.0, ki=1.5, kd=1.2, tf=0.1, b=0.6, c=0.3), h, integral_rule=rule)
    res = run_loop(lti_plant(A, B, C), 2, pid, 1.0, 8.0, adaptive=True)
    Gd = control.c2d(control.ss(A, B, C, 0), h, "zoh")
    C_r, C_y = pid.transfer_functions()
    T = control.feedback(Gd, C_y) * C_r
    k = np.arange(res.t.size)
    ref = control.forced_response(T, k * h, np.ones(k.size)).outputs
    assert np.max(np.abs(res.x[:, 0] - ref)) < 1e-9


def test_first_order_pi_pole_cancellation_continuous_limit():
    # G = K/(tau s + 1), PI with Ti = tau:  y = 1 - exp(-t K Kp / tau)
    K, tau, Kp = 2.0, 1.5, 1.2
    h = 1e-3
    pid = PID(PIDGains(kp=Kp, ki=Kp / tau), h, integral_rule="tustin")
    res = run_loop(lti_plant([[-1 / tau]], [[K / tau]], [[1.0]]), 1, pid, 1.0, 5.0, 0.01)
    exact = 1 - np.exp(-res.t * K * Kp / tau)
    assert np.max(np.abs(res.x[:, 0] - exact)) < 3e-3  # O(h) sampling effect: 2.9e-4 measured


def test_pd_on_double_integrator_overshoot_and_peak_time():
    # 1/(m s^2) with u = Kp (r - y) - Kd dy/dt: y/r = Kp / (m s^2 + Kd s + Kp)
    m, wn, zeta = 2.0, 2.0, 0.5
    Kp, Kd = m * wn**2, 2 * zeta * wn * m
    pid = PID(PIDGains(kp=Kp, kd=Kd, tf=1e-3), 1e-3)
    res = run_loop(lti_plant([[0, 1], [0, 0]], [[0], [1 / m]], [[1, 0]]), 2, pid, 1.0, 6.0,
                   0.002)
    y = res.x[:, 0]
    Mp = np.exp(-np.pi * zeta / np.sqrt(1 - zeta**2))  # 16.3 %
    tp = np.pi / (wn * np.sqrt(1 - zeta**2))
    assert y.max() - 1 == pytest.approx(Mp, rel=0.02)
    assert res.t[np.argmax(y)] == pytest.approx(tp, rel=0.02)


def test_setpoint_weight_sets_the_kick():
    pid = PID(PIDGains(kp=2.0, ki=0.0, kd=0.5, tf=0.1, b=0.25), 0.1)
    pid.reset()
    u0 = pid.step(0.0, 0.0)
    u1 = pid.step(4.0, 0.0)  # set-point step, derivative on measurement: no D kick
    assert u0 == 0.0 and u1 == pytest.approx(2.0 * 0.25 * 4.0)


def test_derivative_filter_backward_euler_ramp():
    # y = a t  ->  D_k = -Kd a (1 - (Tf/(Tf+h))^k)   (backward-Euler filter, exact)
    kd, tf, h, a = 0.7, 0.2, 0.01, 3.0
    pid = PID(PIDGains(kd=kd, tf=tf), h)
    pid.reset()
    D = [pid.step(0.0, a * h * k) for k in range(200)]
    k = np.arange(200)
    assert np.allclose(D, -kd * a * (1 - (tf / (tf + h)) ** k), atol=1e-12)


def test_back_calculation_fixed_point_and_clamping():
    # constant error e, output saturated: I* = u_max - Kp e + Ki e Tt
    kp, ki, tt, e = 2.0, 1.0, 0.5, 3.0
    pid = PID(PIDGains(kp=kp, ki=ki), 0.01, u_min=-1.0, u_max=1.0, tt=tt)
    pid.reset()
    for _ in range(2000):
        pid.step(e, 0.0)
    assert pid.I == pytest.approx(1.0 - kp * e + ki * e * tt, abs=1e-9)
    clamp = PID(PIDGains(kp=kp, ki=ki), 0.01, u_min=-1.0, u_max=1.0, anti_windup="clamping")
    clamp.reset()
    for _ in range(100):
        clamp.step(e, 0.0)
    assert clamp.I == 0.0  # saturated from the first sample: nothing integrated
    free = PID(PIDGains(kp=kp, ki=ki), 0.01, u_min=-1.0, u_max=1.0, anti_windup="none")
    free.reset()
    for _ in range(100):
        free.step(e, 0.0)
    assert free.I == pytest.approx(ki * e * 1.0)


def test_anti_windup_reduces_overshoot_under_saturation():
    # integrator plant y' = u with |u| <= 0.5, PI, step of 5 (deep saturation)
    def ovs(aw):
        pid = PID(PIDGains(kp=2.0, ki=1.0), 0.01, u_min=-0.5, u_max=0.5, anti_windup=aw)
        res = run_loop(lti_plant([[0.0]], [[1.0]], [[1.0]]), 1, pid, 5.0, 40.0, 0.05)
        return res.x[:, 0].max() - 5.0

    o_none, o_bc, o_cl = ovs("none"), ovs("back_calculation"), ovs("clamping")
    assert o_none > 2.0  # wound-up integrator: 82 % overshoot measured (bc 3.7 %, clamp 0.7 %)
    assert o_bc < 0.1 * o_none and o_cl < 0.1 * o_none


def test_bumpless_transfer_and_gain_change():
    pid = PID(PIDGains(kp=1.0, ki=0.5, kd=0.2, tf=0.05), 0.1)
    pid.reset(u0=3.0, r0=1.0, y0=0.4)
    assert pid.step(1.0, 0.4) == pytest.approx(3.0)  # first auto output = manual value
    # gain change (no integral/derivative action so the comparison is exact)
    pd = PID(PIDGains(kp=1.0, b=0.5), 0.1)
    pd.reset(u0=2.0, r0=1.0, y0=0.5)
    u_before = pd.step(1.0, 0.5)
    I_before = pd.I
    pd.set_gains(PIDGains(kp=4.0, b=0.8), 1.0, 0.5)
    assert pd.step(1.0, 0.5) == pytest.approx(u_before, abs=1e-12)
    naive = PID(PIDGains(kp=4.0, b=0.8), 0.1)
    naive.I = I_before  # without the correction: jump of 4*(0.8-0.5) - 1*(0.5-0.5) = 1.2
    assert naive.output(1.0, 0.5) - u_before == pytest.approx(1.2)


def test_wrapped_heading_error():
    pid = PID(PIDGains(kp=1.0), 0.1, wrap=True)
    pid.reset()
    assert pid.step(np.deg2rad(179.0), np.deg2rad(-179.0)) == pytest.approx(np.deg2rad(-2.0))


def test_bad_parameters():
    with pytest.raises(ValueError, match="dt"):
        PID(PIDGains(kp=1.0), 0.0)
    with pytest.raises(ValueError, match="anti_windup"):
        PID(PIDGains(kp=1.0), 0.1, anti_windup="magic")
    with pytest.raises(ValueError, match="tf"):
        PIDGains(kp=1.0, tf=-1.0)


def test_scalar_wrap_and_sign_equal_numpy_bit_for_bit():
    # PID's per-sample error wrap and clamping sign are float code; they must give
    # wrap_angle's and np.sign's values exactly (closed-loop fixtures depend on the last bit)
    from seamanip.control.pid import _sign, wrap_angle

    rng = np.random.default_rng(4)
    a = np.concatenate([rng.uniform(-50, 50, 2000), [np.pi, -np.pi, 0.0, -0.0, 3 * np.pi,
                                                     1e-300, 2 * np.pi, -2 * np.pi]])
    pid = PID(PIDGains(kp=1.0), 0.1, wrap=True)
    got = np.array([pid._err(float(x)) for x in a])
    assert np.array_equal(got, wrap_angle(a))
    s = np.concatenate([a, [np.nan, np.inf, -np.inf]])
    assert np.array_equal(np.array([_sign(float(x)) for x in s]), np.sign(s), equal_nan=True)
