"""The ``ship_rov`` kind: one-line errors for bad input, a short run through the scenario
layer with every output the issue asks for, and the operability table of a sweep."""

from pathlib import Path

import numpy as np
import pytest

from seamanip.scenarios.base import ScenarioInputError
from seamanip.scenarios.kinds import ship_rov
from seamanip.scenarios.load import ScenarioError, load_scenario

ROOT = Path(__file__).resolve().parents[2]


def _write(tmp_path, text):
    f = tmp_path / "s.toml"
    f.write_text('kind = "ship_rov"\n' + text)
    return f


@pytest.mark.parametrize("text, field", [
    ("[crane]\ntip_m = [-10.0, 5.75, 0.5]\n", "crane.tip_m"),
    ("[tether]\nlength_m = 70.0\n", "tether.length_m"),
    ("[winch.passive]\nstroke_m = 0.0\n", "winch.passive.stroke_m"),
    ("[phase]\ntype = 'lowering'\ninitial_length_m = 10.0\n", "phase.initial_length_m"),
    ("[sea]\nlead_in_s = 20.0\n", "sea.lead_in_s"),  # shorter than the 30 s sea ramp
])
def test_bad_input_is_one_line_naming_the_field(tmp_path, text, field):
    with pytest.raises(ScenarioError) as e:
        load_scenario(_write(tmp_path, text))
    msg = str(e.value)
    assert "\n" not in msg and field in msg, msg


def test_a_sea_the_database_cannot_represent_names_the_band():
    cfg = ship_rov.Config.model_validate({"sea": {"hs_m": 2.0, "peak_frequency_rad_s": 2 * np.pi / 40.0}})
    with pytest.raises(ScenarioInputError) as e:
        ship_rov.build(cfg)
    assert e.value.field == "sea.peak_frequency_rad_s"
    assert "rad/s" in str(e.value) and "\n" not in str(e.value)


def test_short_run_writes_the_chain_outputs(tmp_path):
    from seamanip.scenarios.run import execute

    f = _write(tmp_path, "[sea]\nhs_m = 2.0\nn_components = 20\n[camera]\nrate_hz = 25.0\n"
               "[winch]\nmode = 'active'\n[simulation]\nduration_s = 3.0\nsettle_s = 1.0\n")
    res = execute(load_scenario(f), figures=True)
    ds, s = res.dataset, res.summary
    for v in ("tension_tip", "tension_tip_max", "tension_vehicle", "tip_segment_tension_min",
              "tip_position", "vehicle_position", "excursion", "camera_error",
              "winch_line_speed", "winch_power", "winch_energy", "winch_speed_command"):
        assert v in ds, v
    for k in ("tension_tip_max_N", "tension_tip_min_N", "tension_vehicle_max_N",
              "slack_events", "snap_load_max_N", "excursion_max_m", "camera_error_max_deg",
              "winch_energy_J", "operable", "check_no_slack"):
        assert k in s, k
    assert s["tip_heave_std_m"] > 0.05  # the ship moves the tip
    assert np.all(np.isfinite(ds["tension_tip"].values))
    assert set(res.figures) == {"tension", "excursion", "camera_error"}
    # the drum follows the AHC's speed command
    assert np.max(np.abs(ds["winch_line_speed"].values)) > 0.05


def test_operability_table_from_a_combined_sweep():
    import xarray as xr

    from seamanip.studies.operability import limiting_hs, markdown_table, polar_figure

    hs = [1.0, 2.0, 3.0]
    hd = [0.0, 90.0]
    modes = ["fixed", "active"]
    op = np.ones((3, 2, 2))
    op[2, 0, 0] = 0  # fixed, following seas: fails at 3 m
    op[1, 1, 0] = 0  # fixed, beam: fails at 2 m (3 m passes but is above a failure)
    chk = np.ones_like(op)
    chk[1, 1, 0] = 0
    ds = xr.Dataset({"operable": (("sea.hs_m", "sea.heading_deg", "winch.mode"), op),
                     "check_no_slack": (("sea.hs_m", "sea.heading_deg", "winch.mode"), chk)},
                    coords={"sea.hs_m": hs, "sea.heading_deg": hd, "winch.mode": modes})
    lim = limiting_hs(ds)
    assert lim["fixed"][0.0][0] == 2.0 and lim["fixed"][90.0] == (1.0, "slack at Hs 2 m")
    assert lim["active"][0.0] == (3.0, "") and lim["active"][90.0][0] == 3.0
    assert "| fixed |" in markdown_table(ds)
    assert polar_figure(ds) is not None


def test_lowering_pays_out_and_the_station_point_follows():
    cfg = ship_rov.Config.model_validate({
        "sea": {"hs_m": 1.0, "n_components": 10}, "camera": {"enabled": False},
        "winch": {"mode": "fixed"}, "phase": {"type": "lowering", "payout_speed_m_s": 0.5},
        "simulation": {"duration_s": 2.0, "settle_s": 0.5}})
    b = ship_rov.build(cfg)
    from seamanip.sim.loop import simulate

    r = simulate(b["plant"], b["x0"], 2.0, dt_out=0.1, method="fixed", step=0.01,
                 controllers=b["controllers"], sensors=b["sensors"], record_outputs=False)
    L = b["plant"].model.layout
    length = r.x[:, L.winch][:, 1]
    assert length[0] == pytest.approx(20.0) and length[-1] > 20.5  # paid out ~0.5 m/s
    st = b["station_at"](np.array([0.0, 2.0]))
    assert st[1, 2] > st[0, 2]  # the depth set-point follows the payout down
