"""One vocabulary across scenario kinds: shared sections, one spelling, old keys refused."""

from __future__ import annotations

import contextlib
import io
import tomllib
from pathlib import Path

import pytest

from seamanip.cli import main
from seamanip.scenarios.load import ScenarioError, load_scenario, validate_table
from seamanip.scenarios.registry import KINDS, kind_module
from seamanip.scenarios.vocabulary import find_renamed, translate_renamed

ROOT = Path(__file__).resolve().parents[2]
SCEN = ROOT / "scenarios"


def call(argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(argv)
    return rc, out.getvalue(), err.getvalue()


def _fields(model_cls, dotted: str):
    """The pydantic field at a dotted path of a Config (None if absent)."""
    from seamanip.scenarios.load import model_classes

    cur = model_cls
    f = None
    for part in dotted.split("."):
        if cur is None or part not in cur.model_fields:
            return None
        f = cur.model_fields[part]
        cands = model_classes(f.annotation)
        cur = cands[0] if cands else None
    return f


def test_every_kind_has_the_shared_simulation_and_outputs_sections():
    for kind in sorted(KINDS):
        cfg = kind_module(kind).Config
        assert _fields(cfg, "simulation.duration_s") is not None, kind
        assert _fields(cfg, "outputs.dt_s") is not None, kind
        assert _fields(cfg, "outputs.figures") is not None, kind
        assert _fields(cfg, "outputs.csv") is not None, kind
        # no kind keeps an output interval or a step under another name
        for old in ("simulation.output_dt_s", "simulation.macro_step_s",
                    "simulation.coupling_dt_s", "simulation.dt_s", "integration"):
            assert _fields(cfg, old) is None, (kind, old)
        # no kind keeps a start attitude, density, tether or sea under another name
        for old in ("vehicle.heading_deg", "initial.heading_deg", "initial.yaw_deg",
                    "vehicle.rho_kg_m3", "rho_kg_m3", "umbilical", "tether.n_segments",
                    "winch.position_ned_m", "sea.tp_s", "sea.significant_wave_height_m",
                    "ship.lead_in_s", "ship.dt_s", "commands.u_pmp", "control.u"):
            assert _fields(cfg, old) is None, (kind, old)


def test_ship_rov_spells_density_attitude_tether_and_sea_as_the_other_kinds():
    cfg = kind_module("ship_rov").Config
    for key in ("environment.rho_kg_m3", "initial.rpy_deg", "tether.segments",
                "tether.length_m", "sea.hs_m", "sea.peak_frequency_rad_s", "sea.lead_in_s",
                "sea.heading_deg", "sea.seed", "sea.n_components", "simulation.step_s",
                "control.thruster_signals"):
        assert _fields(cfg, key) is not None, key
    # the same unit and default as in the other kinds that have the key
    ref = {"environment.rho_kg_m3": "rov_camera", "tether.segments": "rov_camera",
           "initial.rpy_deg": "rov_camera", "sea.peak_frequency_rad_s": "ship_arm_aiming",
           "sea.hs_m": "ship_arm_aiming", "sea.lead_in_s": "ship_arm_aiming"}
    def unit(f):
        return (f.json_schema_extra or {}).get("unit")

    for key, other in ref.items():
        assert unit(_fields(cfg, key)) == unit(_fields(kind_module(other).Config, key)), key


def test_ship_rov_old_spellings_translate_to_the_new_ones():
    """The deployed scenario as it was written before the vocabulary reached ship_rov,
    translated by its RENAMED table, validates to the same config as the shipped file."""
    from seamanip.scenarios.kinds import ship_rov

    old = tomllib.loads((SCEN / "ship_rov_deployed.toml").read_text())
    sea, sim = old["sea"], old["simulation"]
    sea["tp_s"] = 2 * 3.141592653589793 / sea.pop("peak_frequency_rad_s")
    old["ship"]["lead_in_s"] = sea.pop("lead_in_s")
    old["ship"]["dt_s"] = old["ship"].pop("step_s")
    old["umbilical"] = old.pop("tether")
    old["vehicle"]["heading_deg"] = old.pop("initial")["rpy_deg"][2]
    sim["macro_step_s"] = sim.pop("step_s")
    sim["output_dt_s"] = old.pop("outputs")["dt_s"]
    with pytest.raises(ScenarioError, match="renamed to"):
        validate_table(old)
    new = translate_renamed(old, ship_rov.RENAMED)
    assert validate_table(new)[1] == load_scenario(SCEN / "ship_rov_deployed.toml").config


@pytest.mark.parametrize("kind", ["rov_vehicle", "rov_tether_payout", "rov_camera",
                                  "rov_camera_stabilised"])
def test_vehicle_kinds_spell_density_attitude_and_tether_alike(kind):
    cfg = kind_module(kind).Config
    assert _fields(cfg, "environment.rho_kg_m3") is not None
    assert _fields(cfg, "initial.rpy_deg") is not None
    assert _fields(cfg, "initial.position_ned_m") is not None
    if _fields(cfg, "tether") is not None:
        assert _fields(cfg, "tether.segments") is not None
        assert _fields(cfg, "tether.top_ned_m") is not None


def test_sensor_sections_share_their_keys():
    for kind in ("rov_camera_stabilised", "ship_arm_aiming"):
        cfg = kind_module(kind).Config
        for key in ("attitude_noise_deg", "rate_noise_deg_s", "joint_rate_noise_rad_s",
                    "delay_s", "seed"):
            assert _fields(cfg, f"sensors.{key}") is not None, (kind, key)


def test_wave_height_is_hs_m_in_every_kind():
    assert _fields(kind_module("ship_arm_aiming").Config, "sea.hs_m") is not None
    assert _fields(kind_module("ship_rov").Config, "sea.hs_m") is not None
    from seamanip.scenarios.kinds import assembly, ship_arm_depths

    assert "hs_m" in ship_arm_depths.Case.model_fields
    assert "hs_m" in assembly.Sea.model_fields


def _old_keys():
    out = []
    for kind in KINDS:
        for old in getattr(kind_module(kind), "RENAMED", {}):
            out.append((kind, old))
    return out


def _table_with(kind: str, old: str) -> dict:
    """A valid scenario table of ``kind`` with the old key ``old`` added."""
    files = {"oscillator": "oscillator.toml", "rov_vehicle": "rov_straight_run.toml",
             "rov_tether_payout": "rov_tether_payout.toml",
             "rov_camera_stabilised": "rov_camera_stabilised.toml",
             "ship_arm_aiming": "ship_arm_aiming.toml",
             "ship_arm_depths": "ship_arm_depths.toml",
             "assembly": "assembly_paper000_case2.toml",
             "rov_camera": "rov_camera_pan.toml", "ship_rov": "ship_rov_deployed.toml"}
    t = tomllib.loads((SCEN / files[kind]).read_text())
    cur = t
    parts = old.split(".")
    for p in parts[:-1]:
        name = p.removesuffix("[]")
        nxt = cur.setdefault(name, [{}] if p.endswith("[]") else {})
        cur = nxt[0] if isinstance(nxt, list) else nxt
    cur[parts[-1].removesuffix("[]")] = 1.0
    return t


@pytest.mark.parametrize("kind, old", _old_keys())
def test_an_old_key_is_one_line_naming_the_file_old_and_new_key(tmp_path, kind, old):
    import tomli_w

    t = _table_with(kind, old)
    f = tmp_path / "old.toml"
    f.write_text(tomli_w.dumps(t))
    rc, so, se = call(["check", str(f)])
    new = kind_module(kind).RENAMED[old].new
    concrete_old = old.replace("[]", "[0]")
    assert rc == 2 and so == "" and se.count("\n") == 1, se
    assert str(f) in se and f"{concrete_old}:" in se, se
    assert f"renamed to {new.replace('[]', '[0]')}" in se, se
    assert "unknown key" not in se


def test_an_old_key_in_a_sweep_is_refused_with_its_new_name(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text('kind = "oscillator"\n[sweep.grid]\n"integration.duration_s" = [0.1, 0.2]\n')
    rc, _, se = call(["check", str(f)])
    assert rc == 2 and "integration" in se and "renamed to simulation" in se, se


def test_no_shipped_scenario_uses_an_old_key():
    for p in sorted(SCEN.glob("*.toml")):
        sc = load_scenario(p)
        renames = getattr(sc.module, "RENAMED", {})
        assert find_renamed(sc.table, renames) is None, p.name


def test_rov_camera_old_spellings_translate_to_the_new_ones():
    """The renames of the rov_camera kind are what its old files meant (old case-2 file,
    translated, validates to the same config as the new one)."""
    from seamanip.scenarios.kinds import rov_camera

    old = {"kind": "rov_camera", "vehicle": {"rho_kg_m3": 1000.0},
           "initial": {"heading_deg": 30.0},
           "simulation": {"method": "multirate", "macro_step_s": 0.005, "output_dt_s": 0.05,
                          "duration_s": 1.0}}
    new = {"kind": "rov_camera", "vehicle": {}, "environment": {"rho_kg_m3": 1000.0},
           "initial": {"rpy_deg": [0.0, 0.0, 30.0]},
           "simulation": {"method": "multirate", "step_s": 0.005, "duration_s": 1.0},
           "outputs": {"dt_s": 0.05}}
    assert translate_renamed(old, rov_camera.RENAMED) == new
    with pytest.raises(ScenarioError, match="renamed to"):
        validate_table(old)
    validate_table(new)


def test_outputs_section_chooses_figures_and_csv(tmp_path):
    f = tmp_path / "o.toml"
    f.write_text('kind = "oscillator"\n[simulation]\nduration_s = 0.2\n'
                 '[outputs]\ndt_s = 0.01\nfigures = false\ncsv = true\n')
    rc, _, se = call(["run", str(f), "--out", str(tmp_path / "r"), "--quiet"])
    assert rc == 0, se
    names = sorted(p.name for p in (tmp_path / "r").iterdir())
    assert not [n for n in names if n.endswith(".png")], names
    assert [n for n in names if n.endswith(".csv")], names
    import xarray as xr

    ds = xr.open_dataset(tmp_path / "r" / "results.nc", engine="h5netcdf")
    assert ds.sizes["time"] == 21  # 0.2 s at 0.01 s


def test_outputs_interval_longer_than_the_run_names_outputs_dt_s(tmp_path):
    t = {"kind": "rov_vehicle", "simulation": {"duration_s": 1.0}, "outputs": {"dt_s": 2.0}}
    with pytest.raises(ScenarioError, match=r"outputs\.dt_s"):
        validate_table(t, tmp_path / "x.toml")


def test_depth_change_is_positive_deeper_where_a_name_says_depth():
    import numpy as np
    import xarray as xr

    from seamanip.scenarios.kinds.rov_camera import case_summary

    n = 3
    P = np.zeros((n, 3))
    P[:, 1] = [0.0, -1.0, -2.0]  # paper frame Y up: going 2 m deeper
    z = np.zeros((n, 3))
    ds = xr.Dataset({
        "H_TE": (("time", "a"), z), "H_PMP": (("time", "a"), z),
        "P_TE_rel": (("time", "a"), z), "q_RMP": (("time", "a"), z),
        "q_cmd": (("time", "a"), z), "P_PMP": (("time", "a"), P),
        "tether_tension": (("time",), np.zeros(n)), "T_RMP_F": (("time", "a"), z),
        "T_RMP_M": (("time", "a"), z), "V_PMP": (("time", "a"), z)})
    assert case_summary(ds)["depth_change_m"] == 2.0


#: kind -> dotted path of its thruster signals (the assembly kind: per vehicle body)
THRUSTER_SIGNALS = {"rov_vehicle": "control.thruster_signals",
                    "rov_tether_payout": "control.thruster_signals",
                    "rov_camera": "control.thruster_signals",
                    "rov_camera_stabilised": "control.thruster_signals",
                    "ship_rov": "control.thruster_signals"}


def test_the_thruster_signals_have_one_name_and_a_documented_convention():
    from seamanip.scenarios.kinds import assembly

    fields = {k: _fields(kind_module(k).Config, p) for k, p in THRUSTER_SIGNALS.items()}
    fields["assembly"] = assembly.VehicleBody.model_fields["thruster_signals"]
    for kind, f in fields.items():
        assert f is not None, kind
        assert (f.json_schema_extra or {}).get("unit") == "1", kind
        d = f.description
        # units and range, which element is which thruster, what positive means
        for words in ("[-1, 1]", "[left, right, vertical]", "supply voltage",
                      "handedness", "ahead along the thruster's direction", "[a, -a, 0]"):
            assert words in d, (kind, words, d)
    # every kind with a vehicle is listed (a new one must say how it names them)
    vehicle_kinds = {k for k in KINDS if k not in ("oscillator", "ship_arm_aiming",
                                                   "ship_arm_depths")}
    assert vehicle_kinds == set(fields)
    guide = (ROOT / "docs" / "user_guide.md").read_text()
    assert "**Thruster signals.**" in guide and "handedness_i · u_i > 0" in guide


@pytest.mark.parametrize("kind, old", [("rov_camera", "commands.u_pmp"),
                                       ("rov_vehicle", "control.u"),
                                       ("rov_tether_payout", "control.u"),
                                       ("rov_camera_stabilised", "vehicle.surge_command")])
def test_old_thruster_command_names_point_to_thruster_signals(kind, old):
    assert kind_module(kind).RENAMED[old].new == "control.thruster_signals"


def _body_force(rov, u, rho):
    """Bollard force and moment on the hull of signals ``u`` (steady thrust at rest)."""
    import numpy as np

    from seamanip.actuators.thruster import thruster_steady_state

    F, M = np.zeros(3), np.zeros(3)
    for th, ui in zip(rov.thrusters, u, strict=True):
        f = thruster_steady_state(th, float(ui), 0.0, rho)["thrust_N"] * np.asarray(th.direction)
        F += f
        M += np.cross(th.position, f)
    return F, M


def test_the_documented_sign_convention_is_what_the_thrusters_do():
    """The user guide's table: paper000 [a, -a, 0] forward, vertical > 0 up; bluerov2_heavy
    [0.5, -0.5, -0.5, 0.5, 0, 0, 0, 0] forward (body FRD: x forward, z down)."""
    import numpy as np

    from seamanip.vehicles import catalogue as cat

    p = cat.paper000_rov()
    assert [t.name for t in p.thrusters] == ["left", "right", "vertical"]
    F, M = _body_force(p, [0.2, -0.2, 0.0], 1025.0)
    assert F[0] > 1.0 and abs(F[1]) < 1e-9 and abs(M[2]) < 1e-6 * F[0]
    F, _ = _body_force(p, [0.2, 0.2, 0.0], 1025.0)
    assert abs(F[0]) < 0.5 * _body_force(p, [0.2, -0.2, 0.0], 1025.0)[0][0]  # turns instead
    F, _ = _body_force(p, [0.0, 0.0, 0.3], 1025.0)
    assert F[2] < -1.0  # up (FRD z is down)
    b = cat.bluerov2_heavy()
    assert [t.name for t in b.thrusters] == [
        "front_right_horizontal", "front_left_horizontal", "rear_right_horizontal",
        "rear_left_horizontal", "front_right_vertical", "front_left_vertical",
        "rear_right_vertical", "rear_left_vertical"]
    F, M = _body_force(b, [0.5, -0.5, -0.5, 0.5, 0, 0, 0, 0], 1000.0)
    assert F[0] > 10.0 and abs(F[1]) < 1e-6 * F[0] and abs(F[2]) < 1e-9
    assert np.allclose(b.command_for({"front_right_horizontal": 1, "front_left_horizontal": 1,
                                      "rear_right_horizontal": -1, "rear_left_horizontal": -1},
                                     0.5)[:4], [0.5, -0.5, -0.5, 0.5])
