"""Scenes from today's kinds' own outputs: short real runs, frames checked by other routes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from seamanip import frames as fr
from seamanip.cli import main
from seamanip.sim.results import read_netcdf
from seamanip.viz import scene_from_dataset, write_replay

SCEN = Path(__file__).resolve().parents[2] / "scenarios"


def run_kind(tmp: Path, base: str, extra: str, view: bool = False) -> Path:
    f = tmp / f"{base}_short.toml"
    f.write_text(f'extends = "{(SCEN / base).as_posix()}.toml"\n{extra}', encoding="utf-8")
    out = tmp / base
    # the shipped scenarios are outside tmp's tree: allowed explicitly
    assert main(["run", str(f), "--out", str(out), "--quiet", "--allow-outside-includes"]
                + (["--view"] if view else [])) == 0
    assert (out / "replay.html").is_file() == view
    return out


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict[str, Path]:
    tmp = tmp_path_factory.mktemp("kinds")
    return {
        "rov_camera": run_kind(tmp, "rov_camera_pan",
                               "[simulation]\nduration_s = 0.3\n[outputs]\ndt_s = 0.1\n"
                               "[initial]\nrpy_deg = [0.0, 0.0, 30.0]\n", view=True),
        "rov_tether_payout": run_kind(tmp, "rov_tether_payout",
                                      "[simulation]\nduration_s = 0.2\n[outputs]\ndt_s = 0.1\n"
                                      "[tether]\nsegments = 10\n[initial]\n"
                                      "rpy_deg = [0.0, 0.0, 40.0]\n"),
        "ship_arm_depths": run_kind(
            tmp, "ship_arm_depths",
            "[sea]\nn_components = 40\nlead_in_s = 12.0\nquick_lead_in_s = 12.0\nramp_s = 5.0\n"
            "[ship]\nmemory_time_s = 10.0\n[simulation]\nduration_s = 2.0\n"),
    }


def test_rov_camera_paper_frames_to_ned(runs):
    """Camera pose from paper 000's P_TE/H_TE equals the platform chain's tip on the hull."""
    ds = read_netcdf(runs["rov_camera"] / "results.nc")
    sc = scene_from_dataset(ds)
    rov, cam = (next(b for b in sc.bodies if b.name == n) for n in ("rov", "camera"))
    # paper RCS: X north, Y up, Z east -> NED (X, Z, -Y)
    P = ds["P_PMP"].values
    np.testing.assert_allclose(rov.position, np.stack([P[:, 0], P[:, 2], -P[:, 1]], 1),
                               atol=1e-12)
    # the hull's yaw in NED is the initial heading (30 deg) at t = 0 (roll, trim locked)
    rpy0 = fr.quat_to_rpy(rov.quaternion[0])
    assert rpy0[2] == pytest.approx(np.deg2rad(30.0), abs=1e-6)
    # camera: P_TE/H_TE (paper frames) vs the last link frame (chain FK from q_RMP)
    last = sc.links[-1]
    np.testing.assert_allclose(cam.position, last.position, atol=1e-9)
    R_cam = fr.quat_to_matrix(cam.quaternion)
    R_link = fr.quat_to_matrix(last.quaternion)
    from seamanip.systems.rmp import paper000_rmp

    # the chain's link and tool frames have paper 000's axes (X fwd, Y up, Z starboard);
    # the camera body has FRD axes: v_paper = C^T v_frd
    mount = paper000_rmp().chain.tool[:3, :3]
    np.testing.assert_allclose(R_cam, R_link @ mount @ fr.C_P000_TO_FRD.T, atol=1e-9)
    assert [lk.name for lk in sc.links] == ["rmp_link1", "rmp_link2", "rmp_link3"]
    # joint 1 is vertical in the hull (paper: -Y_BCS, i.e. +z FRD, down)
    a1 = fr.quat_to_matrix(sc.links[0].quaternion[0]) @ sc.links[0].joint_axis
    R0 = fr.quat_to_matrix(rov.quaternion[0])
    np.testing.assert_allclose(R0.T @ a1, [0.0, 0.0, 1.0], atol=1e-9)


def test_rov_tether_end_node_is_the_attachment_point(runs):
    ds = read_netcdf(runs["rov_tether_payout"] / "results.nc")
    sc = scene_from_dataset(ds)
    (rov,), (te,) = sc.bodies, sc.tethers
    R = fr.quat_to_matrix(rov.quaternion)
    from seamanip.vehicles.catalogue import paper000_rov

    attach = rov.position + np.einsum("tij,j->ti", R, paper000_rov().tether_point)
    last = np.array([n[np.all(np.isfinite(n), axis=1)][-1] for n in te.nodes])
    np.testing.assert_allclose(last, attach, atol=1e-6)
    top = te.tension[:, 0]
    assert np.all(np.isfinite(top))
    assert any("interpolated" in n for n in sc.notes)


def test_ship_arm_depths_sea_matches_recorded_elevation(runs):
    ds = read_netcdf(runs["ship_arm_depths"] / "results.nc")
    sc = scene_from_dataset(ds, case="shallow")
    assert sc.sea is not None and sc.seabed_depth == 50.0
    eta = np.array([sc.sea.elevation(t, 0.0, 0.0) for t in sc.time])
    np.testing.assert_allclose(eta, ds["wave_elevation"].sel(case="shallow").values, atol=1e-9)
    (ship,) = sc.bodies
    # heave of the centre of gravity (Z-up) is minus the NED z displacement from rest
    cog_z = ship.geometry["origin_zup_m"][2]
    np.testing.assert_allclose(-ship.position[:, 2] - cog_z,
                               ds["heave"].sel(case="shallow").values, atol=1e-9)
    assert len(sc.links) == 2
    with pytest.raises(ValueError, match="--case 'nope'"):
        scene_from_dataset(ds, case="nope")


def test_kind_replays_load_in_the_browser(browser, runs):
    from viz_runs import open_replay

    for name, d in runs.items():
        o = write_replay(d)
        logs = open_replay(browser, o.path)
        assert [e for e in logs if e.get("level") == "SEVERE"] == [], (name, logs)
        names = browser.execute_script("return window.seamanipReplay.bodyNames")
        assert names == [b.name for b in o.scene.bodies]
        t = float(o.scene.time[-1])
        got = browser.execute_script(
            f"return window.seamanipReplay.bodyPosition({names[0]!r}, {t!r})")
        np.testing.assert_allclose(got, o.scene.bodies[0].position[-1], atol=1e-6)
