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


#: kinds not yet on the shared sections, with the renames they need (kept here so that the
#: list is visible and shrinks; ship_rov arrived while the vocabulary was unified)
PENDING = {"ship_rov": ("simulation.output_dt_s -> outputs.dt_s",
                        "simulation.macro_step_s -> simulation.step_s",
                        "vehicle.heading_deg -> initial.rpy_deg")}


def test_every_kind_has_the_shared_simulation_and_outputs_sections():
    for kind in sorted(set(KINDS) - set(PENDING)):
        cfg = kind_module(kind).Config
        assert _fields(cfg, "simulation.duration_s") is not None, kind
        assert _fields(cfg, "outputs.dt_s") is not None, kind
        assert _fields(cfg, "outputs.figures") is not None, kind
        assert _fields(cfg, "outputs.csv") is not None, kind
        # no kind keeps an output interval or a step under another name
        for old in ("simulation.output_dt_s", "simulation.macro_step_s",
                    "simulation.coupling_dt_s", "simulation.dt_s", "integration"):
            assert _fields(cfg, old) is None, (kind, old)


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
             "rov_camera": "rov_camera_pan.toml"}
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
