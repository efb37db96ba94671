"""Scenario kind ship_arm_depths: the shipped scenario file end to end (files, Table 7)."""

import json
import warnings
from pathlib import Path

import numpy as np
import pytest

from seamanip.scenarios.base import RunContext
from seamanip.scenarios.kinds import ship_arm_depths as kind
from seamanip.scenarios.load import ScenarioError, load_scenario
from seamanip.scenarios.run import CFWarning, run_to_directory
from seamanip.sim.results import cf_problems, read_netcdf
from seamanip.systems import ship_arm_study as sas

SCENARIO = Path(__file__).resolve().parents[2] / "scenarios" / "ship_arm_depths.toml"
FIGURES = ("fig6_joint_trajectories", "fig7_ship_motions", "fig8_azimuth_terms",
           "fig9_elevation_terms", "fig10_joint_torques")


@pytest.fixture(scope="module")
def outdir(tmp_path_factory):
    import dataclasses

    from seamanip.scenarios.load import set_path, validate_table

    out = tmp_path_factory.mktemp("ship_arm") / "run"
    sc = load_scenario(SCENARIO)  # 3 sea realisations for the statistics (the file: 5)
    table = set_path(dict(sc.table), "sea.statistics_seeds", 3)
    sc = dataclasses.replace(sc, table=table, config=validate_table(table, SCENARIO)[1])
    with warnings.catch_warnings():
        warnings.simplefilter("error", CFWarning)
        oc = run_to_directory(sc, out)
    assert oc.complete and not oc.interrupted
    return out


def test_run_writes_results_summary_and_figures(outdir):
    for f in ("results.nc", "summary.json") + tuple(f"{n}.png" for n in FIGURES):
        assert (outdir / f).is_file() and (outdir / f).stat().st_size > 0, f
    ds = read_netcdf(outdir / "results.nc")
    assert ds["case"].values.tolist() == list(sas.CASE_NAMES)
    assert cf_problems(ds) == []
    for v in ("wave_elevation", "surge", "sway", "heave", "roll", "pitch", "yaw",
              "joint_angle", "joint_speed", "joint_torque", "torque_term", "torque_group"):
        assert {"units", "long_name"} <= set(ds[v].attrs), v
    assert ds["time"].values[-1] == pytest.approx(30.0)
    np.testing.assert_allclose(ds["water_depth"].values[1:], [50.0, 750.0, 3000.0])
    np.testing.assert_allclose(ds["peak_frequency"].values[1:], [0.50, 0.48, 0.46])


def test_summary_is_table7(outdir):
    s = json.loads((outdir / "summary.json").read_text())["results"]
    ds = read_netcdf(outdir / "results.nc")
    tau = np.abs(ds["joint_torque"].values).max(axis=1)  # (case, joint)
    for i, c in enumerate(sas.CASE_NAMES):
        for j, jn in enumerate(sas.JOINTS):
            r = s[c][jn]
            assert set(r) >= {"max_abs_torque_Nm", "max_abs_speed_deg_s", "increment_Nm",
                              "increment_percent"}
            assert r["max_abs_torque_Nm"] == pytest.approx(tau[i, j], rel=1e-12)
            u = s["undisturbed"][jn]["max_abs_torque_Nm"]
            assert r["increment_Nm"] == pytest.approx(tau[i, j] - u, abs=1e-9)
            assert r["increment_percent"] == pytest.approx(100 * (tau[i, j] - u) / u, abs=1e-9)
            if c != "undisturbed":
                assert r["increment_Nm"] > 0
    assert s["undisturbed"]["azimuth"]["max_abs_torque_Nm"] == pytest.approx(2.895, rel=0.01)
    assert s["undisturbed"]["elevation"]["max_abs_torque_Nm"] == pytest.approx(803.943,
                                                                              rel=0.01)
    assert s["paper_table7"]["shallow"]["azimuth"]["max_abs_torque_Nm"] == 11.166
    # flat per-joint lists for sweeps (joint dimension, envelope over the disturbed cases)
    assert s["joint_names"] == list(sas.JOINTS)
    np.testing.assert_allclose(s["max_abs_torque_Nm"], tau[1:].max(axis=0), rtol=1e-12)
    np.testing.assert_allclose(s["deep_max_abs_torque_Nm"], tau[3], rtol=1e-12)
    assert s["shallow_increment_Nm"] == [s["shallow"][j]["increment_Nm"] for j in sas.JOINTS]
    st = s["settings"]
    assert st["wave_heading_deg"] == 135.0 and st["lead_in_s"] == 400.0
    assert st["mount_zup_m"] == [0.0, 0.0, 2.0]
    for c in ("shallow", "intermediate", "deep"):  # the shipped databases were used
        assert Path(st["databases"][c]).parent.name == "data"


def test_figures_show_every_case_titled_and_inside(outdir, check_figure):
    """Figs. 8-9 draw all four cases, the small terms on their own axes; nothing clipped."""
    import matplotlib.pyplot as plt

    figs = kind.plot(read_netcdf(outdir / "results.nc"))
    for name, fig in figs.items():
        check_figure(fig, name)
    for name in ("fig8_azimuth_terms", "fig9_elevation_terms"):
        titles = [a.get_title() for a in figs[name].axes if a.get_title()]
        assert len([t for t in titles if t.split()[0] in sas.CASE_NAMES]) == 4, titles
        small = [a for a in figs[name].axes if "Coriolis" in a.get_ylabel()]
        assert small  # inertia / Coriolis / centripetal on their own scale
    for fig in figs.values():
        plt.close(fig)


def test_peak_statistics_over_seeds(outdir):
    """Mean and spread of the peaks over 3 realisations; the first is the study's own."""
    s = json.loads((outdir / "summary.json").read_text())["results"]
    assert s["seed_statistics_seeds"] == [20240601, 20240602, 20240603]
    for c in ("shallow", "intermediate", "deep"):
        for jn in sas.JOINTS:
            st = s["seed_statistics"][c][jn]
            p = np.array(s["seed_statistics_peaks_Nm"][c][jn])
            assert st["n_seeds"] == 3 == p.size
            assert p[0] == pytest.approx(s[c][jn]["max_abs_torque_Nm"], rel=1e-12)
            assert st["peak_mean_Nm"] == pytest.approx(p.mean(), rel=1e-12)
            assert st["peak_std_Nm"] == pytest.approx(p.std(ddof=1), rel=1e-12)
            assert st["peak_min_Nm"] <= st["peak_mean_Nm"] <= st["peak_max_Nm"]
            assert 0 <= st["peaks_in_first_second"] <= 3
            assert 0.0 <= st["paper_exceedance_fraction"] <= 1.0
            # other seeds give other peaks: the statistic is not one realisation's
            assert st["peak_std_Nm"] > 0.0


def test_quick_run_matches_full_run(outdir):
    # quick: 200 s lead-in instead of 400 s; the start-up transients are gone by then
    full = read_netcdf(outdir / "results.nc")
    sc = load_scenario(SCENARIO)
    r = kind.run(sc.config, RunContext(scenario_path=SCENARIO, quick=True))
    assert r.dataset.attrs["quick"] == 1 and set(r.figures) == set(FIGURES)
    und = full["joint_torque"].sel(case="undisturbed").values
    for c in ("shallow", "intermediate", "deep"):
        a = r.dataset["joint_torque"].sel(case=c).values
        b = full["joint_torque"].sel(case=c).values
        assert np.all(np.abs(a - b).max(0) / np.abs(b - und).max(0) < 0.01), c
        np.testing.assert_allclose(r.dataset["heave"].sel(case=c).values,
                                   full["heave"].sel(case=c).values,
                                   atol=1e-3 * np.abs(full["heave"].values).max())


def _table(**changes):
    import tomllib

    t = tomllib.loads(SCENARIO.read_text())
    for path, v in changes.items():
        sec, key = path.split(".")
        if sec == "cases0":
            t["cases"][0][key] = v
        else:
            t[sec][key] = v
    return t


@pytest.mark.parametrize("changes, field", [
    ({"arm.elevation_deg": [0.0, 75.0]}, "elevation_deg"),
    ({"sea.lead_in_s": 50.0}, "lead_in_s"),
    ({"sea.lead_in_s": 400.02}, "lead_in_s"),
    ({"cases0.name": "undisturbed"}, "name"),
    ({"cases0.name": "deep"}, "cases"),
    ({"sea.heading_deg": 400.0}, "heading_deg"),
    ({"cases0.peak_frequency_rad_s": -0.5}, "peak_frequency_rad_s"),
])
def test_bad_values_are_rejected_naming_the_field(tmp_path, changes, field):
    import tomli_w

    f = tmp_path / "bad.toml"
    f.write_text(tomli_w.dumps(_table(**changes)))
    with pytest.raises(ScenarioError, match=field):
        load_scenario(f)


def test_missing_database_names_the_case(tmp_path):
    cfg = kind.Config.model_validate(_table(**{"cases0.database": "nowhere.nc"}))
    with pytest.raises(FileNotFoundError, match=r"cases\[shallow\].database"):
        kind.run(cfg, RunContext(scenario_path=tmp_path / "x.toml"))


@pytest.mark.parametrize("case0, words", [
    ({"depth_m": 100.0}, ["cases[0].depth_m", "paper001_ship_h100m.nc", "no such file"]),
    ({"depth_m": 100.0, "database": "paper001_ship_h50m.nc"},
     ["cases[0].depth_m", "computed for 50 m of water", "got 100.0"]),
    ({"database": "nowhere.nc"}, ["cases[0].database", "nowhere.nc", "no such file"]),
])
def test_check_refuses_what_run_would_a_missing_or_mismatched_database(tmp_path, case0,
                                                                       words):
    """Issue 13 finding 3: ``check`` passed a 100 m case and ``run`` then exited 2."""
    import contextlib
    import io

    import tomli_w

    from seamanip.cli import main

    t = _table()
    t["cases"][0].pop("database", None)
    t["cases"][0].update(case0)
    f = tmp_path / "d.toml"
    f.write_text(tomli_w.dumps(t))
    for cmd in ("check", "run"):
        err = io.StringIO()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            rc = main([cmd, str(f), "--out", str(tmp_path / "r")] if cmd == "run"
                      else [cmd, str(f)])
        assert rc == 2 and err.getvalue().count("\n") == 1, err.getvalue()
        for w in words:
            assert w in err.getvalue(), (cmd, w, err.getvalue())
    assert not (tmp_path / "r").exists()


def test_check_refuses_an_aiming_sea_without_a_database(tmp_path):

    text = (SCENARIO.parent / "ship_arm_aiming.toml").read_text()
    assert "depth_m = 50.0" in text
    f = tmp_path / "a.toml"
    f.write_text(text.replace("depth_m = 50.0", "depth_m = 100.0"))
    with pytest.raises(ScenarioError, match=r"sea\.depth_m.*no shipped database"):
        load_scenario(f)
