"""The ship -> crane tip -> umbilical -> ROV chain (systems/ship_rov_chain.py, kind ship_rov).

* A calm sea with the ship held still reduces the chain to paper 000's case 2 on a fixed
  top (the assembly kind's case-2 file: same vehicle, tether, winch, commands), on both
  implementations: required 1e-6 m, measured 0.0 (the same operations).
* The fast implementation (compiled tether kernel with the top polynomial and the waves,
  the compiled right-hand side per stage with the compensator) equals the reference
  (numpy tether, ``evaluate``) with a heaving tip, waves on the line, each winch mode.
* The crane tip's vertical motion seen by the assembled chain (the kind's build: ship
  record, Hermite interpolation in the plant) has the frequency-domain standard deviation
  (RAO at the tip with its lever arm) to 2 %.
"""

from pathlib import Path

import numpy as np
import pytest

from seamanip.scenarios.load import load_scenario
from seamanip.sim.loop import simulate
from seamanip.systems.rov_plant import RovPlant
from seamanip.systems.ship_rov_chain import ShipRovChain, TopMotion

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def case2():
    import seamanip.scenarios.kinds.assembly as asm

    cfg = load_scenario(ROOT / "scenarios" / "assembly_paper000_case2.toml").config
    plant, x0, _, _ = asm.build_vehicle(cfg)
    return plant, x0


@pytest.mark.parametrize("impl", ["fast", "reference"])
def test_calm_sea_ship_held_reduces_to_case2(case2, impl):
    plant, x0 = case2
    s = plant.model
    T = 2.0 if impl == "fast" else 1.0
    u0 = plant.inputs[0].initial()
    fixed = RovPlant(s, plant.q_ref, u0, implementation=impl, x_ref=x0)
    chain = ShipRovChain(s, TopMotion.fixed(s.tether_top, T), q_ref=plant.q_ref, u0=u0,
                         implementation=impl, x_ref=x0)
    assert chain.max_stable_step() == fixed.max_stable_step()
    r1 = simulate(fixed, x0, T, dt_out=0.1, method="fixed", step=0.01, record_outputs=False)
    r2 = simulate(chain, chain.initial_state(x0), T, dt_out=0.1, method="fixed", step=0.01,
                  record_outputs=False)
    L = s.layout
    assert np.max(np.abs(r1.x[:, L.pos] - r2.x[:, L.pos])) <= 1e-6
    # nodes of the tether and everything else too
    assert np.max(np.abs(r1.x - r2.x)) <= 1e-6
    print(impl, "max |x_chain - x_case2| =", np.max(np.abs(r1.x - r2.x)))


def _heaving_top(T):
    t = np.arange(0.0, T + 1.0, 0.05)
    w = 2 * np.pi / 8.0
    p = np.column_stack([0.3 * np.sin(0.5 * w * t), 0.2 * np.cos(w * t), -10 + 0.8 * np.sin(w * t)])
    v = np.column_stack([0.15 * w * np.cos(0.5 * w * t), -0.2 * w * np.sin(w * t),
                         0.8 * w * np.cos(w * t)])
    a = np.column_stack([-0.075 * w * w * np.sin(0.5 * w * t), -0.2 * w * w * np.cos(w * t),
                         -0.8 * w * w * np.sin(w * t)])
    return TopMotion(t, p, v, a)


@pytest.mark.parametrize("mode", ["fixed", "passive", "active"])
def test_fast_equals_reference_moving_top_waves(mode):
    import dataclasses

    from seamanip.actuators.heave_compensator import PassiveHeaveCompensator
    from seamanip.actuators.winch import WinchCommand
    from seamanip.systems import rov_system as rs
    from seamanip.tether.splash_zone import WaveField

    T = 0.2
    top = _heaving_top(T)
    base = rs.paper000_system(tether=True, lock_roll_trim=False, winch=True)
    # with the compensator the line's top hangs from its rod, 2 m below the tip
    s = dataclasses.replace(base, tether_top=top.state(0.0)[0] + [0.0, 0.0, 2.0 * (mode ==
                                                                             "passive")],
                            winch_command=WinchCommand("speed", 0.0) if mode == "active"
                            else None)
    x0 = rs.initial_state(s, (0.0, 40.0, 60.0), (0.0, 0.0, np.pi / 2))
    waves = WaveField.regular(1.0, 0.8, direction_ned=0.3, depth=750.0)
    phc = (PassiveHeaveCompensator.from_design(550.0, 80.0, 20.0, 4.0, piston_area=2e-3)
           if mode == "passive" else None)
    runs = []
    for impl in ("fast", "reference"):
        ch = ShipRovChain(s, top, waves=waves, compensator=phc, winch_input=mode == "active",
                          q_ref=lambda t: (np.zeros(3),) * 3, u0=np.zeros(3),
                          implementation=impl, x_ref=x0)
        assert ch.fast == (impl == "fast")
        u0 = {"u": np.array([0.1, -0.1, 0.05])}
        if mode == "active":
            u0["winch_speed"] = np.array([0.5])
        r = simulate(ch, ch.initial_state(x0), T, dt_out=0.05, method="fixed", step=0.01,
                     u0=u0, record_outputs=False)
        runs.append((r.x, np.array(ch.tension_log)))
    (xf, lf), (xr, lr) = runs
    scale = np.maximum(np.abs(xr), 1.0)
    assert np.max(np.abs(xf - xr) / scale) < 1e-9
    if mode == "passive":  # the same sub-cycle on both: the logged loads too
        assert np.allclose(lf, lr, rtol=1e-9)
    if mode == "active":  # the drum followed the speed input: the line paid out
        L = s.layout
        assert xf[-1, L.winch][1] > xf[0, L.winch][1] + 0.005


@pytest.mark.slow
def test_tip_heave_std_through_the_chain_equals_frequency_domain():
    from seamanip.scenarios.kinds import ship_rov
    from seamanip.ship.crane import CraneTip, tip_response_std
    from seamanip.ship.cummins import build_cummins_model
    from seamanip.ship.station_keeping import StationKeeping, station_keeping_matrices
    from seamanip.systems.ship_arm_study import load_databases
    from seamanip.waves.spectra import Jonswap

    db = load_databases([750.0])[750.0]
    w = db.excitation_omega
    w0, w1 = float(w[w > 0].min()), float(w.max())
    n = 200
    period = 2 * np.pi / ((w1 - w0) / n)
    cfg = ship_rov.Config.model_validate({
        "sea": {"hs_m": 2.0, "peak_frequency_rad_s": 2 * np.pi / 8.0, "heading_deg": 135.0,
                "n_components": n, "lead_in_s": 250.0,
                "jitter": False, "seed": 11},
        "ship": {"step_s": 0.1},
        "simulation": {"duration_s": 2 * period + 1.0, "settle_s": 1.0}})
    b = ship_rov.build(cfg)
    plant = b["plant"]
    t = np.arange(0.0, 2 * period - 0.05, 0.1)
    z = np.array([plant.outputs(tt, b["x0"], {})["tip_position"][2] for tt in t])
    K, D = station_keeping_matrices(StationKeeping(), db)
    model = build_cummins_model(db, dt=cfg.ship.step_s, roll_damping_ratio=0.05,
                                stiffness_ext=K, damping_ext=D)
    fd = tip_response_std(db, CraneTip(tuple(cfg.crane.tip_m)), Jonswap(hs=2.0, tp=8.0),
                          np.deg2rad(135.0), damping_ext=model.damping_linear,
                          stiffness_ext=model.stiffness - db.stiffness)
    print(f"tip heave std: chain {np.std(z):.5f} m, frequency domain {fd['position'][2]:.5f} m")
    assert np.std(z) == pytest.approx(fd["position"][2], rel=0.02)


def test_compensator_scalar_rhs_equals_the_vectorised_one():
    from seamanip.actuators.heave_compensator import (
        PassiveHeaveCompensator,
        phc_rhs,
        phc_rhs_scalar,
    )

    phc = PassiveHeaveCompensator.from_design(550.0, 80.0, 20.0, 4.0, piston_area=2e-3)
    rng = np.random.default_rng(3)
    for s, sd, az, T in zip(rng.uniform(-0.05, 4.05, 200), rng.normal(0, 1, 200),
                            rng.normal(0, 2, 200), rng.uniform(0, 200, 200), strict=True):
        ref = phc_rhs(phc, [s, sd], az, T)
        got = phc_rhs_scalar(phc, float(s), float(sd), float(az), float(T))
        assert np.allclose(got, ref, rtol=1e-12, atol=1e-9)


def test_sampled_wave_kinematics_stay_close_to_every_stage():
    """The umbilical's waves sampled per macro step vs the Airy sum at every stage."""
    from seamanip.systems import rov_system as rs
    from seamanip.tether.splash_zone import WaveField

    T = 1.0
    top = _heaving_top(T)
    s = __import__("dataclasses").replace(
        rs.paper000_system(tether=True, lock_roll_trim=False, winch=True),
        tether_top=top.state(0.0)[0])
    x0 = rs.initial_state(s, (0.0, 40.0, 60.0), (0.0, 0.0, np.pi / 2))
    waves = WaveField.regular(1.5, 0.9, direction_ned=0.3, depth=750.0)
    out = {}
    for name, w, kin in (("sampled", waves, "sampled"), ("every", waves, "every_stage"),
                         ("still", None, "sampled")):
        ch = ShipRovChain(s, top, waves=w, q_ref=lambda t: (np.zeros(3),) * 3,
                          u0=np.zeros(3), x_ref=x0, wave_kinematics=kin)
        r = simulate(ch, ch.initial_state(x0), T, dt_out=0.1, method="fixed", step=0.01,
                     u0={"u": np.zeros(3)}, record_outputs=False)
        out[name] = (r.x[:, s.layout.tether], np.array(ch.tension_log)[:, 1])
    d_samp = np.max(np.abs(out["sampled"][0] - out["every"][0]))
    d_wave = np.max(np.abs(out["every"][0] - out["still"][0]))
    assert d_wave > 1e-2  # the waves act on the line
    assert d_samp < 2e-3 * d_wave, (d_samp, d_wave)
    t_samp = np.max(np.abs(out["sampled"][1] - out["every"][1]))
    t_wave = np.max(np.abs(out["every"][1] - out["still"][1]))
    assert t_samp < 2e-3 * t_wave, (t_samp, t_wave)


def test_top_motion_many_steps_equal_the_scalar_calls():
    top = _heaving_top(5.0)
    C = top.coefficients_many(0.37, 0.01, 300)
    for k in (0, 1, 17, 299):
        np.testing.assert_allclose(C[k], top.coefficients(0.37 + k * 0.01, 0.01), rtol=0,
                                   atol=1e-12)
    p, v = top.positions_velocities([0.0, 1.234, 5.0])
    for j, t in enumerate((0.0, 1.234, 5.0)):
        ps, vs, _ = top.state(t)
        np.testing.assert_allclose(p[j], ps, rtol=0, atol=1e-14)
        np.testing.assert_allclose(v[j], vs, rtol=0, atol=1e-14)
    with pytest.raises(ValueError, match="outside the ship record"):
        top.coefficients_many(5.99, 0.01, 10)


def test_top_cubics_of_a_stretch_come_from_the_grid_blocks():
    from seamanip.systems import rov_system as rs

    top = _heaving_top(25.0)
    s = __import__("dataclasses").replace(
        rs.paper000_system(tether=True, lock_roll_trim=False, winch=True),
        tether_top=top.state(0.0)[0])
    ch = ShipRovChain(s, top, q_ref=lambda t: (np.zeros(3),) * 3, u0=np.zeros(3))
    for t, n in ((0.0, 2), (0.02, 2), (9.98, 2), (10.0, 5), (17.3, 3), (0.005, 2),
                 (24.9, 2)):
        a, b = ch._top_coefficients(t, 0.01, n), top.coefficients_many(t, 0.01, n)
        for sv in (0.0, 0.005, 0.01):  # the cubics' values (coefficients: 1/H^3 conditioning)
            pw = np.array([1.0, sv, sv * sv, sv ** 3])
            np.testing.assert_allclose(pw @ a, pw @ b, rtol=0, atol=1e-12)
