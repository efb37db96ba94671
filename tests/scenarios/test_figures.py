"""Every kind's figures: titled, every axis labelled with units, nothing outside the figure.

Short runs of each kind whose figures are designed per kind (and a sweep's figure from
a synthetic combined dataset); each figure is drawn and checked: a title on every panel
(or a figure title), a y label on every panel and an x label on every bottom panel (units
in brackets), angles unwrapped where they are drawn, and every artist's extent (titles,
labels, legends, tick labels) inside the figure's canvas.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from seamanip.scenarios.load import load_scenario, set_path, validate_table
from seamanip.scenarios.run import execute

ROOT = Path(__file__).resolve().parents[2]
SCEN = ROOT / "scenarios"


def _short(name: str, changes: dict) -> xr.Dataset:
    import dataclasses

    sc = load_scenario(SCEN / f"{name}.toml")
    table = dict(sc.table)
    for k, v in changes.items():
        table = set_path(table, k, v)
    _, cfg = validate_table(table, sc.path)
    sc = dataclasses.replace(sc, config=cfg, table=table)
    return execute(sc, figures=False).dataset


@pytest.fixture(scope="module")
def datasets():
    return {
        "rov_vehicle": _short("rov_straight_run", {
            "vehicle.catalogue": "bluerov2_heavy", "vehicle.locked_dofs": [],
            "control.thruster_signals": [0.5, -0.5, -0.5, 0.5, 0.0, 0.0, 0.0, 0.0],
            "environment.rho_kg_m3": 1000.0, "simulation.duration_s": 1.0}),
        "rov_tether_payout": _short("rov_tether_payout", {
            "tether.segments": 10, "simulation.duration_s": 0.4, "outputs.dt_s": 0.1}),
        "rov_camera": _short("rov_camera_pan_tether", {"simulation.duration_s": 0.3}),
        "rov_camera_stabilised": _short("rov_camera_stabilised", {
            "simulation.duration_s": 0.2}),
        "oscillator": _short("oscillator", {"simulation.duration_s": 1.0}),
    }


@pytest.mark.parametrize("kind", ["rov_vehicle", "rov_tether_payout", "rov_camera",
                                  "rov_camera_stabilised", "oscillator"])
def test_kind_figures_are_titled_labelled_and_inside(datasets, kind, check_figure):
    import matplotlib.pyplot as plt

    from seamanip.scenarios.registry import kind_module

    figs = kind_module(kind).plot(datasets[kind])
    assert figs
    for name, fig in figs.items():
        check_figure(fig, f"{kind}/{name}")
        plt.close(fig)


def test_figure_names_follow_the_paper_cases(datasets):
    from seamanip.scenarios.kinds import rov_camera

    ds = datasets["rov_camera"]
    assert set(rov_camera.plot(ds)) == {"fig6", "tether", "fig4c"}  # case 2: Fig. 6
    no_tether = ds.assign(tether_tension=ds["tether_tension"] * 0.0)
    no_tether.attrs["tether"] = 0
    assert set(rov_camera.plot(no_tether)) == {"fig4", "motion", "fig4c"}  # case 1: Fig. 4


def test_bluerov2_motion_uses_vehicle_neutral_names(datasets):
    from seamanip.scenarios.kinds import rov_vehicle

    fig = rov_vehicle.plot(datasets["rov_vehicle"])["motion"]
    text = " ".join([a.get_title() + a.get_ylabel() for a in fig.axes]
                    + [t.get_text() for a in fig.axes if a.get_legend()
                       for t in a.get_legend().get_texts()])
    assert "PMP" not in text and "course" not in text and "NED" in text


def test_course_angles_are_unwrapped():
    """A course that turns through 180 deg is drawn continuously (no 360 deg jump)."""
    import matplotlib.pyplot as plt

    from seamanip.scenarios.kinds import rov_vehicle

    t = np.linspace(0.0, 10.0, 101)
    yaw = np.angle(np.exp(1j * 0.8 * t))  # wraps at +-pi
    n = t.size
    ds = xr.Dataset(
        {"position_ned": (("time", "axis"), np.zeros((n, 3))),
         "rpy": (("time", "rpy_angle"), np.c_[np.zeros(n), np.zeros(n), yaw]),
         "thrust": (("time", "thruster"), np.zeros((n, 1))),
         "motor_current": (("time", "thruster"), np.zeros((n, 1)))},
        coords={"time": t, "thruster": ["T"]}, attrs={"vehicle": "bluerov2_heavy"})
    fig = rov_vehicle.plot(ds)["motion"]
    line = next(ln for ln in fig.axes[1].get_lines() if ln.get_label() == "yaw")
    y = line.get_ydata()
    assert np.max(np.abs(np.diff(y))) < 10.0 and y[-1] > 400.0
    plt.close(fig)


def test_sweep_draws_its_figure(tmp_path):
    from seamanip.studies.sweep import sweep_quantities, write_sweep_figure

    z = np.array([0.05, 0.1, 0.2])
    rng = np.random.default_rng(0)
    peak = 1.0 / z[:, None] * (1 + 0.1 * rng.standard_normal((3, 4)))
    ds = xr.Dataset({"max_abs_displacement_m": (("system.damping_ratio", "sample"), peak),
                     "n_rhs_evaluations": (("system.damping_ratio", "sample"),
                                           np.ones((3, 4))),
                     "damping_ratio": (("system.damping_ratio", "sample"),
                                       np.repeat(z[:, None], 4, 1))},
                    coords={"system.damping_ratio": z, "sample": np.arange(4)},
                    attrs={"scenario_file": "s.toml", "n_cases": 12})
    assert sweep_quantities(ds) == ["max_abs_displacement_m"]
    assert write_sweep_figure(ds, tmp_path)
    assert (tmp_path / "sweep.png").stat().st_size > 5000
