"""The oscillator reference kind: exact solution against the ODE and independent integrators."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from seamanip.scenarios.base import RunContext
from seamanip.scenarios.kinds import oscillator as osc
from seamanip.sim.results import cf_problems


def cfg(zeta=0.05, forcing="none", **kw):
    return osc.Config.model_validate({
        "kind": "oscillator",
        "system": {"mass_kg": 2.0, "stiffness_N_m": 50.0, "damping_ratio": zeta},
        "initial": {"x0_m": 0.1, "v0_m_s": -0.3},
        "forcing": {"type": forcing, "amplitude_N": 1.5, "frequency_rad_s": 3.0,
                    "phase_rad": 0.4, "band_rad_s": [2.0, 8.0], "n_components": 16, "seed": 3},
        "simulation": {"step_s": 1e-3, "duration_s": 4.0, **kw},
    })


CASES = [(z, f) for z in (0.0, 0.3, 1.0, 2.5) for f in ("none", "harmonic", "random")]


@pytest.mark.parametrize("zeta, forcing", CASES)
def test_exact_solution_satisfies_ode_and_initial_conditions(zeta, forcing):
    c = cfg(zeta, forcing)
    t = np.linspace(0.0, 4.0, 40001)
    x, v = osc.exact_solution(c, t)
    assert x[0] == pytest.approx(0.1, abs=1e-14) and v[0] == pytest.approx(-0.3, abs=1e-14)
    h = t[1] - t[0]

    def d(f):  # five-point central difference, error O(h^4) ~ 1e-12 relative here
        return (-f[4:] + 8 * f[3:-1] - 8 * f[1:-3] + f[:-4]) / (12 * h)

    # v = dx/dt and m a + c v + k x = F (forces are O(1) N)
    np.testing.assert_allclose(d(x), v[2:-2], atol=1e-8)
    s = c.system
    resid = (s.mass_kg * d(v) + s.damping_N_s_m * v[2:-2] + s.stiffness_N_m * x[2:-2]
             - osc.force(c, t[2:-2]))
    assert np.max(np.abs(resid)) < 1e-7


def test_undamped_resonance_grows_linearly():
    c = osc.Config.model_validate({
        "kind": "oscillator", "system": {"damping_ratio": 0.0},
        "initial": {"x0_m": 0.0}, "forcing": {"type": "harmonic", "frequency_rad_s": 2 * np.pi},
    })
    t = np.array([10.0, 20.0]) + 0.25  # sin(w t) = 1 at these times
    x, _ = osc.exact_solution(c, t)
    # x = F0/(2 m w) t sin(w t)
    np.testing.assert_allclose(x, 1.0 / (4 * np.pi) * t, rtol=1e-9)


@pytest.mark.parametrize("zeta, forcing", [(0.05, "random"), (2.5, "harmonic"), (1.0, "none")])
@pytest.mark.parametrize("method, tol", [("rk4", 1e-8), ("dop853", 1e-8), ("radau", 1e-7)])
def test_numerical_matches_exact(zeta, forcing, method, tol):
    r = osc.run(cfg(zeta, forcing, method=method), RunContext())
    assert r.complete
    assert cf_problems(r.dataset) == []
    assert r.summary["max_abs_error_m"] < tol
    assert r.dataset.sizes["time"] == 4001


def test_exact_matches_independent_scipy_solution():
    """Oracle: scipy's DOP853 at tight tolerance on the same ODE, written out here."""
    c = cfg(0.2, "random")
    s = c.system
    a, w, phi = c.forcing.components()

    def f(t, y):
        return [y[1], (a @ np.cos(w * t + phi) - s.damping_N_s_m * y[1] - s.stiffness_N_m * y[0]) / s.mass_kg]

    t = np.linspace(0, 4, 401)
    sol = solve_ivp(f, (0, 4), [0.1, -0.3], t_eval=t, method="DOP853", rtol=1e-12, atol=1e-14)
    x, v = osc.exact_solution(c, t)
    np.testing.assert_allclose(sol.y[0], x, atol=1e-11)
    np.testing.assert_allclose(sol.y[1], v, atol=1e-10)


def test_random_forcing_has_requested_variance_and_is_seeded():
    c = cfg(forcing="random")
    amp, w, phi = c.forcing.components()
    assert np.sum(amp**2) / 2 == pytest.approx(1.5**2)  # variance of a sum of harmonics
    assert np.all((w > 2.0) & (w < 8.0))
    _, _, phi2 = cfg(forcing="random").forcing.components()
    np.testing.assert_array_equal(phi, phi2)


def test_rk4_convergence_order():
    errs = []
    for dt in (4e-3, 2e-3):
        r = osc.run(cfg(0.3, "harmonic", step_s=dt), RunContext())
        errs.append(r.summary["max_abs_error_m"])
    order = np.log2(errs[0] / errs[1])
    assert 3.8 < order < 4.2


def test_should_stop_returns_partial_result():
    calls = []

    def stop():
        calls.append(1)
        return len(calls) >= 2

    # long enough (60 000 steps) to outlast two stop polls (0.2 s of wall time apart)
    r = osc.run(cfg(duration_s=60.0), RunContext(should_stop=stop))
    assert not r.complete
    n = r.dataset.sizes["time"]
    full = osc.run(cfg(duration_s=60.0), RunContext())
    # the run loop polls the stop request every 0.2 s of wall time: a prefix, not all
    assert 1 <= n < full.dataset.sizes["time"]
    np.testing.assert_array_equal(r.dataset["x"].values, full.dataset["x"].values[:n])
    assert r.summary["max_abs_error_m"] < 1e-8
