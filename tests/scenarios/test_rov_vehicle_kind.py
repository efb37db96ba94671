"""Scenario kind rov_vehicle: paper 000's straight run, summary physics, validation, overrides."""

from pathlib import Path

import numpy as np
import pytest

from seamanip.scenarios.base import RunContext
from seamanip.scenarios.kinds import rov_vehicle as k
from seamanip.scenarios.load import ScenarioError, load_scenario
from seamanip.sim.results import cf_problems

SCEN = Path(__file__).resolve().parents[2] / "scenarios" / "rov_straight_run.toml"


@pytest.fixture(scope="module")
def result():
    cfg = load_scenario(SCEN).config
    return cfg, k.run(cfg, RunContext())


def test_straight_run_outputs_and_summary(result):
    cfg, r = result
    ds, s = r.dataset, r.summary
    assert r.complete and not cf_problems(ds)
    assert s["simulated_time_s"] == pytest.approx(60.0)
    for key in ("final_speed_m_s", "heading_change_deg", "depth_change_m"):
        assert np.isfinite(s[key])
    pos = ds["position_ned"].values
    assert s["depth_change_m"] == pytest.approx(pos[-1, 2] - pos[0, 2])
    # paper's frames: Y up = -depth; course about Y-up = -yaw
    np.testing.assert_allclose(ds["P_PMP"].values[:, 1], -pos[:, 2])
    # u = [0.2, -0.2, 0]: counter-rotating pair, both thrusts forward and equal at the start
    T = ds["thrust"].values
    assert np.all(T[5:, :2] > 0)
    assert T[5, 0] == pytest.approx(T[5, 1], rel=1e-4)
    # roll and trim locked: exactly zero in both conventions; lock carries the moment
    np.testing.assert_allclose(ds["H_PMP"].values[:, [0, 2]], 0.0, atol=1e-12)
    cw = ds["constraint_wrench"].values
    np.testing.assert_array_equal(cw[:, [0, 1, 2, 5]], 0.0)


def test_rise_rate_is_terminal_velocity_of_net_buoyancy(result):
    """Slightly positive hull (123 kg displaced vs 120 kg): rises at sqrt((B - W - T_z)/D_z)."""
    cfg, r = result
    model = k.build_model(cfg)
    B = model.env.rho * model.env.g * 0.12
    W = 120.0 * model.env.g
    Tz = r.dataset["tau_thrust"].values[-1, 2]  # drag of the idle vertical propeller (down)
    w_term = -np.sqrt((B - W - Tz) / model.rov.drag.quadratic[2])
    assert r.dataset["nu"].values[-1, 2] == pytest.approx(w_term, rel=1e-3)
    assert r.summary["depth_change_m"] < -15.0


def test_quick_run_and_user_defined_vehicle():
    base = load_scenario(SCEN).config
    cfg = base.model_copy(update={"vehicle": k.Vehicle(catalogue="paper000", mass_kg=123.0,
                                                        r_b_m=(0.0, 0.0, -0.1))})
    r = k.run(cfg, RunContext(quick=True))
    assert r.summary["simulated_time_s"] == pytest.approx(10.0)
    # CB above CG, mass = displacement: neutral, no trim moment for the lock to carry
    assert r.summary["max_abs_constraint_moment_Nm"] < 1.0
    assert abs(r.summary["depth_change_m"]) < 0.05


def test_invalid_command_is_rejected(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(SCEN.read_text().replace("thruster_signals = [0.2, -0.2, 0.0]",
                                            "thruster_signals = [0.2, -1.5, 0.0]"))
    with pytest.raises(Exception,
                       match=r"control\.thruster_signals\[1\].*-1.5.*-1 <= signal <= 1"):
        load_scenario(bad)
    with pytest.raises(Exception, match="2 signals for 3 thrusters"):
        k.Config(control=k.Control(thruster_signals=(0.2, -0.2)))


USER_VEHICLE = """
kind = "rov_vehicle"
[vehicle]
catalogue = "paper000"
locked_dofs = []
mass_kg = 50.0
volume_m3 = 0.04878
r_g_m = [0.0, 0.0, 0.02]
r_b_m = [0.0, 0.0, -0.02]
inertia_cg_kg_m2 = [2.0, 3.0, 3.5]
added_mass = [10.0, 30.0, 40.0, 0.5, 1.0, 1.2]
drag_linear = [5.0, 5.0, 5.0, 1.0, 1.0, 1.0]
drag_quadratic = [20.0, 60.0, 80.0, 2.0, 2.0, 2.0]
[[vehicle.thrusters]]
name = "port"
position_m = [-0.4, -0.2, 0.0]
direction = [1.0, 0.0, 0.0]
handedness = 1
power_W = 200.0
voltage_V = 24.0
diameter_m = 0.1
[[vehicle.thrusters]]
name = "stbd"
position_m = [-0.4, 0.2, 0.0]
direction = [1.0, 0.0, 0.0]
handedness = -1
power_W = 200.0
voltage_V = 24.0
diameter_m = 0.1
[control]
thruster_signals = [0.5, -0.5]
[simulation]
duration_s = 20.0
"""


def test_user_defined_vehicle_from_toml(tmp_path):
    f = tmp_path / "user.toml"
    f.write_text(USER_VEHICLE)
    cfg = load_scenario(f).config
    model = k.build_model(cfg)
    assert [t.name for t in model.rov.thrusters] == ["port", "stbd"]
    assert model.rov.mass == 50.0 and model.rov.added_mass[2, 2] == 40.0
    r = k.run(cfg, RunContext(quick=True))
    assert r.complete and r.summary["locked_dofs"] == []
    # symmetric counter-rotating pair on a symmetric hull: straight ahead, no heading change
    assert r.summary["final_surge_m_s"] > 0.1
    assert abs(r.summary["heading_change_deg"]) < 1e-3
    bad = tmp_path / "bad.toml"
    bad.write_text(USER_VEHICLE.replace('name = "stbd"', 'name = "port"'))
    with pytest.raises(Exception, match="thruster names repeat"):
        load_scenario(bad)


BLUEROV2_FILE = SCEN.parent / "rov_bluerov2_forward.toml"
BLUEROV2_FORWARD = BLUEROV2_FILE.read_text()


def test_bluerov2_forward_under_the_heading_depth_autopilot():
    """The shipped BlueROV2 forward run (the user guide's example, 20 s, 20 N forward,
    heading set-point 15 deg off the start): level (roll and trim < 10 deg over the whole
    run) and on its heading (< 2 deg over the last 5 s) on the free vehicle.

    The autopilot is the assembly kind's (control.autopilots.heading_depth_autopilot); it
    writes the same 8 thrusters' signals.
    """
    cfg = load_scenario(BLUEROV2_FILE).config
    assert cfg.vehicle.catalogue == "bluerov2_heavy" and cfg.vehicle.locked_dofs == ()
    r = k.run(cfg, RunContext())
    s = r.summary
    assert r.complete and s["simulated_time_s"] == pytest.approx(20.0)
    assert s["final_surge_m_s"] > 0.15  # it goes forward
    assert s["max_abs_roll_deg"] < 10.0 and s["max_abs_pitch_deg"] < 10.0
    assert s["autopilot_heading_error_last_5s_deg"] < 2.0
    assert s["autopilot_depth_error_last_5s_m"] < 0.1
    rpy_end = np.rad2deg(r.dataset["rpy"].values[-1])
    assert abs(rpy_end[0]) < 10.0 and abs(rpy_end[1]) < 10.0
    err = (rpy_end[2] - cfg.autopilot.heading_deg + 180.0) % 360.0 - 180.0
    assert abs(err) < 2.0, rpy_end  # it turned from 30 to 45 deg and holds it
    u = r.dataset["thruster_signal"].values
    assert np.ptp(u, axis=0).max() > 0.01  # the autopilot wrote the signals
    assert np.all(np.abs(u) <= 1.0)


def test_the_user_guide_example_is_the_shipped_bluerov2_file():
    import re
    import tomllib

    guide = (SCEN.parents[1] / "docs" / "user_guide.md").read_text()
    m = re.search(r"`scenarios/rov_bluerov2_forward\.toml` is this example:\n\n```toml\n"
                  r"(.*?)\n```", guide, flags=re.S)
    assert m, "the user guide no longer shows scenarios/rov_bluerov2_forward.toml"
    assert tomllib.loads(m.group(1)) == tomllib.loads(BLUEROV2_FORWARD)


def test_autopilot_needs_fixed_steps(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text(BLUEROV2_FORWARD.replace('method = "rk4"', 'method = "lsoda"'))
    with pytest.raises(ScenarioError, match=r"simulation\.method.*rk4"):
        load_scenario(f)
    g = tmp_path / "bad2.toml"
    g.write_text(BLUEROV2_FORWARD.replace("step_s = 0.0025", "step_s = 0.003"))
    with pytest.raises(ScenarioError, match=r"autopilot\.rate_hz|outputs\.dt_s"):
        load_scenario(g)
