"""The replay page in a real browser (headless Chromium from a file:// URL)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from viz_runs import open_replay, standard_run

from seamanip.cli import main
from seamanip.sim.results import read_netcdf, write_netcdf
from seamanip.viz import write_replay


def canvas_pixels(driver, step: int = 3) -> np.ndarray:
    """The WebGL frame as read back by gl.readPixels (every step-th pixel), RGB in [0, 1]."""
    p = driver.execute_script(f"return window.seamanipReplay.pixels({step})")
    return np.asarray(p["rgb"], float).reshape(p["height"], p["width"], 3) / 255.0


def severe(logs: list[dict]) -> list[dict]:
    return [e for e in logs if e.get("level") == "SEVERE"]


@pytest.fixture(scope="module")
def std_run(tmp_path_factory) -> Path:
    d = standard_run(tmp_path_factory.mktemp("viz") / "std")
    assert main(["view", str(d), "--quiet"]) == 0
    return d


@pytest.fixture(scope="module")
def std_page(browser, std_run) -> list[dict]:
    """The standard run's page loaded once (console entries of the load)."""
    return open_replay(browser, std_run / "replay.html")


def test_page_loads_without_errors_and_draws(browser, std_page):
    logs = std_page
    assert severe(logs) == [], logs
    assert browser.execute_script("return document.getElementById('status').textContent") == ""
    img = canvas_pixels(browser)
    assert img.shape[0] > 60 and img.shape[1] > 200
    rgb = img[..., :3].reshape(-1, 3)
    assert rgb.std(axis=0).max() > 0.05  # not one flat colour
    assert len(np.unique(np.round(rgb * 255).astype(int), axis=0)) > 200
    assert severe(browser.get_log("browser")) == []


def test_frames_at_start_and_end_differ(browser, std_page):
    times = browser.execute_script("window.seamanipReplay.pause(); "
                                   "return window.seamanipReplay.times")
    browser.execute_script(f"window.seamanipReplay.setTime({times[0]})")
    a = canvas_pixels(browser)
    browser.execute_script(f"window.seamanipReplay.setTime({times[-1]})")
    b = canvas_pixels(browser)
    assert a.shape == b.shape
    changed = np.mean(np.any(np.abs(a - b) > 0.02, axis=-1))
    assert changed > 0.01, changed


def test_body_positions_in_scene_equal_results(browser, std_run, std_page):
    ds = read_netcdf(std_run / "results.nc")
    browser.execute_script("window.seamanipReplay.pause()")
    names = browser.execute_script("return window.seamanipReplay.bodyNames")
    assert names == [str(b) for b in ds["body"].values]
    t = ds["time"].values
    for k in (0, t.size // 2, t.size - 1):
        for i, name in enumerate(names):
            got = browser.execute_script(
                f"return window.seamanipReplay.bodyPosition({json.dumps(name)}, {float(t[k])!r})")
            want = ds["body_position_ned"].values[k, i]
            np.testing.assert_allclose(got, want, rtol=0, atol=1e-6, err_msg=f"{name} t={t[k]}")
            q = browser.execute_script(
                f"return window.seamanipReplay.bodyQuaternion({json.dumps(name)}, {float(t[k])!r})")
            qw = ds["body_quaternion"].values[k, i]
            assert abs(abs(np.dot(q, qw)) - 1.0) < 1e-6


def test_sea_in_the_page_equals_the_wave_model(browser, std_run, std_page):
    """The page's Airy sea (its own dispersion solve) against seamanip.waves (Z-up frame)."""
    from seamanip.waves.sea import WaveComponents, heading_ned_to_zup

    ds = read_netcdf(std_run / "results.nc")
    t0 = float(ds["wave_time_offset_s"])
    w = WaveComponents(ds["wave_omega_rad_s"].values, ds["wave_amplitude_m"].values,
                       ds["wave_phase_rad"].values,
                       heading=float(heading_ned_to_zup(float(ds["wave_heading_ned_rad"]))),
                       depth=float(ds["seabed_depth_m"]))
    for t, x, y in ((0.0, 0.0, 0.0), (1.3, 12.0, -7.5), (4.9, -30.0, 22.0)):
        got = browser.execute_script(f"return window.seamanipSeaElevation({t}, {x}, {y})")
        want = w.elevation(t + t0, x, -y)[0]  # NED east = -y of the Z-up frame
        assert got == pytest.approx(want, abs=1e-9)
    assert abs(want) > 1e-3


def test_play_advances_time(browser, std_page):
    """Playing advances the replay's clock at the wall clock's pace, never faster.

    A loaded machine renders few frames a second in software WebGL, so the test waits for
    the clock to move (up to 60 s) instead of sampling it after a fixed sleep.
    """
    import time

    t = browser.execute_script("const R = window.seamanipReplay; R.pause(); R.setTime(0); "
                               "R.play(); return R.time();")
    w0 = time.monotonic()
    t1 = t
    while t1 <= t + 0.05 and time.monotonic() - w0 < 60.0:
        time.sleep(0.2)
        t1 = browser.execute_script("return window.seamanipReplay.time();")
    t1 = browser.execute_script("const R = window.seamanipReplay; R.pause(); return R.time();")
    wall = time.monotonic() - w0
    assert t1 > t + 0.05, f"replay clock moved {t1 - t:.4f} s in {wall:.1f} s of wall time"
    assert t1 - t <= wall + 0.05  # speed 1: simulated time no faster than the wall clock
    label = browser.execute_script("return document.getElementById('tnow').textContent")
    assert float(label) == pytest.approx(t1, abs=0.01)


def test_sixty_seconds_at_thirty_fps_fits_in_five_megabytes(tmp_path):
    d = standard_run(tmp_path / "long", duration=60.0, fps=30.0, n_nodes=41)
    o = write_replay(d)
    assert o.scene.time.size == 1801
    assert o.size_bytes <= 5_000_000, o.size_bytes
    denser = standard_run(tmp_path / "dense", duration=10.0, fps=100.0, n_nodes=5)
    o2 = write_replay(denser)
    assert np.median(np.diff(o2.scene.time)) == pytest.approx(1 / 25.0)  # every 4th of 100/s
    assert o2.scene.time[-1] == pytest.approx(10.0)


def test_bad_input_is_one_line_exit_2(tmp_path, capsys):
    empty = tmp_path / "empty"
    empty.mkdir()
    assert main(["view", str(empty)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "no results.nc" in err and str(empty) in err
    # a kind with no bodies (a plain time series, as the oscillator kind writes)
    nob = tmp_path / "nobodies"
    ds = xr.Dataset({"x": (("time",), np.zeros(5), {"units": "m", "long_name": "x"})},
                    coords={"time": ("time", np.arange(5.0), {"units": "s"})},
                    attrs={"kind": "oscillator", "complete": 1})
    write_netcdf(ds, nob / "results.nc")
    assert main(["view", str(nob)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "no bodies" in err and "oscillator" in err
    assert not (nob / "replay.html").exists()
    # a partial run: DIR absent, DIR.partial holds what was computed
    part = standard_run(tmp_path / "run.partial", duration=2.0, complete=False)
    assert main(["view", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "partial" in err
    assert (part / "replay.html").is_file()
    html = (part / "replay.html").read_text()
    assert '"partial":true' in html


def test_run_view_of_a_kind_without_bodies(tmp_path, capsys):
    scen = Path(__file__).resolve().parents[2] / "scenarios" / "oscillator.toml"
    out = tmp_path / "osc"
    assert main(["run", str(scen), "--out", str(out), "--quiet", "--view"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "no bodies" in err
    assert (out / "results.nc").is_file() and not (out / "replay.html").exists()

