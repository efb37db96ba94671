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
    bad.write_text(SCEN.read_text().replace("u = [0.2, -0.2, 0.0]", "u = [0.2, -1.5, 0.0]"))
    with pytest.raises(Exception, match=r"control\.u\[1\].*-1.5.*-1 <= u <= 1"):
        load_scenario(bad)
    with pytest.raises(Exception, match="2 commands for 3 thrusters"):
        k.Config(control=k.Control(u=(0.2, -0.2)))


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
u = [0.5, -0.5]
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


BLUEROV2_FORWARD = """
kind = "rov_vehicle"
[vehicle]
catalogue = "bluerov2_heavy"
locked_dofs = []
[initial]
position_ned_m = [0.0, 0.0, 10.0]
rpy_deg = [0.0, 0.0, 45.0]
[control]
u = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
[autopilot]
enabled = true
surge_force_N = 20.0
[simulation]
duration_s = 8.0
method = "rk4"
step_s = 0.0025
"""


def test_bluerov2_forward_under_the_heading_depth_autopilot(tmp_path):
    """20 N forward on the free BlueROV2 Heavy: level (< 10 deg), heading held (< 2 deg).

    The autopilot is the assembly kind's (control.autopilots.heading_depth_autopilot): its
    heading and depth set-points default to the start; the same 8 thrusters' signals.
    """
    f = tmp_path / "blue.toml"
    f.write_text(BLUEROV2_FORWARD)
    cfg = load_scenario(f).config
    r = k.run(cfg, RunContext())
    s = r.summary
    assert r.complete and s["final_surge_m_s"] > 0.15  # it goes forward
    assert s["max_abs_roll_deg"] < 10.0 and s["max_abs_pitch_deg"] < 10.0
    assert s["autopilot_heading_error_last_5s_deg"] < 2.0
    assert s["autopilot_depth_error_last_5s_m"] < 0.1
    u = r.dataset["thruster_signal"].values
    assert np.ptp(u, axis=0).max() > 0.01  # the autopilot wrote the signals
    assert np.all(np.abs(u) <= 1.0)


def test_autopilot_needs_fixed_steps(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text(BLUEROV2_FORWARD.replace('method = "rk4"', 'method = "lsoda"'))
    with pytest.raises(ScenarioError, match=r"simulation\.method.*rk4"):
        load_scenario(f)
    g = tmp_path / "bad2.toml"
    g.write_text(BLUEROV2_FORWARD.replace("step_s = 0.0025", "step_s = 0.003"))
    with pytest.raises(ScenarioError, match=r"autopilot\.rate_hz|outputs\.dt_s"):
        load_scenario(g)
