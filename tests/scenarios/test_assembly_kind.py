"""The assembly kind: wiring checks, paper 000 case 2 through it, an outside controller."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from seamanip.scenarios.load import ScenarioError, load_scenario, set_path, validate_table
from seamanip.scenarios.run import execute

ROOT = Path(__file__).resolve().parents[2]
CASE2 = ROOT / "scenarios" / "assembly_paper000_case2.toml"


def _table():
    return dict(load_scenario(CASE2).table)


def _bad(table, field_part):
    with pytest.raises(ScenarioError) as e:
        validate_table(table, CASE2)
    msg = str(e.value)
    assert field_part in msg, msg
    assert "\n" not in msg
    return msg


def test_wiring_errors_name_the_field():
    t = _table()
    t["chains"] = [dict(t["chains"][0], mount="hull")]
    assert "no body named 'hull'" in _bad(t, "chains[0].mount")
    t = _table()
    t["tethers"] = [dict(t["tethers"][0], bottom="ship")]
    _bad(t, "tethers[0].bottom")
    t = _table()
    t["tethers"] = [dict(t["tethers"][0], top="rov")]
    assert "loop" in _bad(t, "tethers[0].top")
    t = _table()
    t["controllers"] = [{"name": "ap", "type": "heading_depth", "body": "boat"}]
    _bad(t, "controllers[0].body")
    t = _table()
    t["chains"] = [dict(t["chains"][0], name="rov")]
    assert "already used" in _bad(t, "chains[0].name")
    t = _table()
    t["chains"] = [dict(t["chains"][0], mount="umbilical")]
    assert "not a body" in _bad(t, "chains[0].mount")


def _shortened(path, T):
    sc = load_scenario(path)
    table = set_path(dict(sc.table), "simulation.duration_s", T)
    _, cfg = validate_table(table, sc.path)
    return dataclasses.replace(sc, config=cfg, table=table)


def test_case2_through_the_assembly_equals_rov_camera():
    a = execute(_shortened(ROOT / "scenarios" / "rov_camera_pan_tether.toml", 2.0),
                figures=False)
    b = execute(_shortened(CASE2, 2.0), figures=False)
    assert set(a.dataset.data_vars) <= set(b.dataset.data_vars)
    for v in a.dataset.data_vars:
        x, y = a.dataset[v].values.astype(float), b.dataset[v].values.astype(float)
        assert np.max(np.abs(x - y)) <= 1e-9 * max(np.max(np.abs(x)), 1e-300), v
    assert b.summary["max_tether_tension_N"] == pytest.approx(
        a.summary["max_tether_tension_N"], rel=1e-12)


class OutsidePD:
    """A controller a user writes: joint PD in volts on the platform, 100 Hz."""

    rate_hz = 100.0
    name = "outside_pd"

    def __init__(self, target):
        self.target = np.asarray(target, float)

    def reset(self):
        self.ticks = 0

    def step(self, t, m):
        self.ticks += 1
        e = self.target - m["q"]
        return {"V_joint": 40.0 * e - 2.0 * m["qd"]}


def test_an_outside_controller_drives_the_joints_through_the_public_loop():
    from seamanip.control.sensors import Sensor
    from seamanip.control.stabilise import voltage_driven
    from seamanip.scenarios.kinds.assembly import build_vehicle
    from seamanip.sim.loop import simulate
    from seamanip.systems.rov_plant import RovPlant

    _, cfg = validate_table(_table(), CASE2)
    plant, x0, _, _ = build_vehicle(cfg)
    bare, x = voltage_driven(plant.model, x0)
    p = RovPlant(bare, None, plant.inputs[0].initial(), x_ref=x)
    ctrl = OutsidePD([0.3, 0.0, 0.0])
    run = simulate(p, x, 3.0, dt_out=0.1, method="fixed", step=0.01, controllers=[ctrl],
                   sensors=[Sensor("q"), Sensor("qd")])
    q1 = run.state("joints.q")[:, 0]
    assert ctrl.ticks == 301
    assert abs(q1[-1] - 0.3) < 0.02 and abs(q1[0]) < 1e-12
    assert run.logs["outside_pd"].t.size == 301
    assert run.inputs["V_joint"].shape == (31, 3)


def test_ship_platform_follows_its_reference_while_the_ship_moves():
    r = execute(_shortened(ROOT / "scenarios" / "assembly_ship_platform.toml", 3.0),
                figures=False)
    s = r.summary
    assert s["max_abs_tracking_error_rad"][0] < 5e-3
    assert s["max_abs_ship_roll_deg"] > 0.1
    # the camera's attitude follows the ship (no stabiliser in this scenario)
    assert s["max_abs_tool_pitch_change_deg"] > 0.05
    assert np.all(np.isfinite(r.dataset["q"].values))


def test_init_writes_an_assembly_template(tmp_path):
    import subprocess
    import sys

    out = tmp_path / "a.toml"
    subprocess.run([sys.executable, "-m", "seamanip", "init", "assembly", "--out", str(out)],
                   check=True, capture_output=True, text=True)
    text = out.read_text()
    assert "[[bodies]]" in text and "[[chains]]" in text
    load_scenario(out)


def test_a_urdf_arm_on_the_bluerov2(tmp_path):
    """The shipped 4-function subsea arm read from its URDF, mounted under the BlueROV2."""
    text = """
kind = "assembly"
[[bodies]]
name = "rov"
type = "vehicle"
catalogue = "bluerov2_heavy"
position_ned_m = [0.0, 0.0, 10.0]
[[chains]]
name = "arm"
mount = "rov"
urdf = "example:subsea_arm_4dof"
added_mass = "geometry"
mount_position_m = [0.2, 0.0, 0.1]
mount_rpy_deg = [180.0, 0.0, 0.0]
[chains.drives]
motor_power_W = 20.0
motor_voltage_V = 12.0
motor_rpm = 4000.0
gear_ratio = 100.0
[chains.servo.reference]
offset_rad = [0.0, 0.3, 0.3, 0.0]
[simulation]
method = "adaptive"
duration_s = 0.5
[outputs]
dt_s = 0.05
"""
    f = tmp_path / "urdf_arm.toml"
    f.write_text(text)
    r = execute(load_scenario(f), figures=False)
    q = r.dataset["q"].values
    assert q.shape == (11, 4) and np.all(np.isfinite(q))
    # the servo pulls joints 2 and 3 toward their 0.3 rad offsets
    assert q[-1, 1] > 0.05 and q[-1, 2] > 0.05
    t = dict(load_scenario(f).table)
    t["chains"] = [dict(t["chains"][0], catalogue="paper000_platform")]
    _bad(t, "chains[0]")


def test_a_vehicle_from_a_uuv_simulator_file(tmp_path):
    """Hydrodynamics from a UUV Simulator file (written from the catalogue BlueROV2)."""
    from seamanip.vehicles.catalogue import bluerov2_heavy
    from seamanip.vehicles.uuv_simulator import rov_to_uuv_simulator

    ref = bluerov2_heavy()
    rov_to_uuv_simulator(ref, tmp_path / "blue.urdf", fluid_density=ref.rho_design)
    text = """
kind = "assembly"
[[bodies]]
name = "rov"
type = "vehicle"
catalogue = "bluerov2_heavy"
file = "blue.urdf"
position_ned_m = [0.0, 0.0, 10.0]
[[chains]]
name = "arm"
mount = "rov"
[[chains.dh]]
a_m = 0.0
mass_kg = 0.5
com_m = [0.1, 0.0, 0.0]
inertia_kg_m2 = [1e-4, 2e-3, 2e-3]
[chains.drives]
motor_power_W = 20.0
motor_voltage_V = 12.0
motor_rpm = 4000.0
gear_ratio = 100.0
[simulation]
method = "adaptive"
duration_s = 0.3
[outputs]
dt_s = 0.1
"""
    f = tmp_path / "uuv.toml"
    f.write_text(text)
    from seamanip.scenarios.kinds.assembly import build_vehicle

    _, cfg = validate_table(dict(load_scenario(f).table), f)
    plant, _, _, _ = build_vehicle(cfg, tmp_path)
    np.testing.assert_allclose(plant.model.hull.rov.M, ref.M, rtol=1e-9, atol=1e-9)
    r = execute(load_scenario(f), figures=False)
    assert np.all(np.isfinite(r.dataset["position_ned"].values))


@pytest.mark.parametrize("base, edit, field", [
    ("assembly_ship_platform", lambda t: t["bodies"][0].update(database="nowhere.nc"),
     "bodies[0].database"),
    ("assembly_bluerov2_arm", lambda t: t["bodies"][0].update(file="no_vehicle.urdf"),
     "bodies[0].file"),
    ("assembly_bluerov2_arm", lambda t: (t["chains"][0].pop("dh"),
                                         t["chains"][0].update(urdf="no_arm.urdf")),
     "chains[0].urdf"),
])
def test_check_refuses_a_missing_model_file_naming_its_field(tmp_path, base, edit, field):
    """``check`` passing means ``run`` will not reject the input (issue 13 finding 3)."""
    import tomllib

    import tomli_w

    from seamanip.scenarios.load import ScenarioError, load_scenario

    t = tomllib.loads((ROOT / "scenarios" / f"{base}.toml").read_text())
    edit(t)
    f = tmp_path / "s.toml"
    f.write_text(tomli_w.dumps(t))
    with pytest.raises(ScenarioError) as e:
        load_scenario(f)
    msg = e.value.format()
    assert field in msg and "file not found" in msg and "\n" not in msg, msg
