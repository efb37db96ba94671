"""Sweep directories: damaged stored cases are recomputed, one sweep per directory."""

import json
import os

import pytest

from seamanip.scenarios.load import ScenarioError, load_scenario
from seamanip.scenarios.output import DirectoryLock, real_out
from seamanip.sim.results import read_netcdf
from seamanip.studies.sweep import plan_sweep, run_sweep

TEXT = """\
kind = "oscillator"
[simulation]
duration_s = 0.2
[sweep.grid]
"initial.x0_m" = [0.1, 0.2, 0.3]
"""


@pytest.fixture(scope="module")
def cluster():
    import logging

    from distributed import LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                      dashboard_address=":0", silence_logs=logging.ERROR) as c:
        yield c.scheduler_address


def plan(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text(TEXT)
    return plan_sweep(load_scenario(f))


def test_emptied_summary_and_truncated_results_are_recomputed(tmp_path, cluster):
    p = plan(tmp_path)
    out = tmp_path / "o"
    assert run_sweep(p, out, scheduler=cluster)["n_computed"] == 3
    a, b, c = (out / "cases" / k.case_id for k in p.cases)
    good = (b / "summary.json").read_text()
    (a / "summary.json").write_text("")                    # emptied
    nc = (b / "results.nc").read_bytes()
    (b / "results.nc").write_bytes(nc[: len(nc) // 3])     # truncated
    (c / "summary.json").write_text('{"case_id": "x"}')    # not this case's
    logs = []
    rep = run_sweep(p, out, scheduler=cluster, log=logs.append)
    assert (rep["n_reused"], rep["n_computed"], rep["n_failed"]) == (0, 3, 0), rep
    assert sum("recomputing" in m for m in logs) == 3
    assert json.loads((b / "summary.json").read_text())["results"] == json.loads(good)["results"]
    assert read_netcdf(b / "results.nc").sizes["time"] == 201
    assert int(read_netcdf(out / "sweep.nc")["stored"].sum()) == 3
    # a damaged sweep.json is named, not a traceback
    (out / "sweep.json").write_text("{")
    with pytest.raises(ScenarioError, match="sweep.json is damaged"):
        run_sweep(p, out, scheduler=cluster)
    assert run_sweep(p, out, scheduler=cluster, force=True)["n_computed"] == 3


def test_second_sweep_into_the_same_directory_is_refused(tmp_path, cluster):
    p = plan(tmp_path)
    out = tmp_path / "o"
    with DirectoryLock(real_out(out)):
        with pytest.raises(ScenarioError, match=f"another seamanip run \\(pid {os.getpid()}\\)"):
            run_sweep(p, out, scheduler=cluster)
    assert not out.exists()


def test_force_does_not_take_over_a_users_directory(tmp_path, cluster):
    p = plan(tmp_path)
    user = tmp_path / "thesis"
    user.mkdir()
    (user / "thesis.tex").write_text("x")
    for force in (False, True):
        with pytest.raises(ScenarioError, match="not a sweep directory"):
            run_sweep(p, user, scheduler=cluster, force=force)
    assert sorted(q.name for q in user.iterdir()) == ["thesis.tex"]


def test_stored_case_declaring_800_MB_is_recomputed_not_loaded(tmp_path, cluster):
    """A stored case's results.nc of a few KB whose variable declares 800 MB (a file
    crafted or damaged in the sweep directory) is treated as damaged on resume: recomputed
    (it used to count as stored, and was then left out of the combined files on every
    rerun), never loaded."""
    import h5netcdf

    p = plan(tmp_path)
    out = tmp_path / "o"
    assert run_sweep(p, out, scheduler=cluster)["n_computed"] == 3
    b = out / "cases" / p.cases[1].case_id
    (b / "results.nc").unlink()
    with h5netcdf.File(b / "results.nc", "w") as f:
        f.dimensions = {"time": 100_000_000}
        v = f.create_variable("x", ("time",), float, chunks=(1_000_000,), compression="gzip")
        v.attrs.update({"long_name": "x", "units": "m"})
        f.attrs["case_id"] = p.cases[1].case_id
    assert os.path.getsize(b / "results.nc") < 20_000
    logs = []
    rep = run_sweep(p, out, scheduler=cluster, log=logs.append)
    assert (rep["n_reused"], rep["n_computed"], rep["n_failed"]) == (2, 1, 0), rep
    assert sum("recomputing" in m for m in logs) == 1
    assert read_netcdf(b / "results.nc").sizes["time"] == 201
    assert int(read_netcdf(out / "sweep.nc")["stored"].sum()) == 3
