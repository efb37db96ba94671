"""--retry-failed, and a sweep on a real `dask scheduler` surviving a SIGKILLed worker."""

import json
import logging
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import cloudpickle
import numpy as np
import pytest

from seamanip.scenarios.load import load_scenario
from seamanip.sim.results import read_netcdf
from seamanip.studies.sweep import plan_sweep, recorded_failures, run_case, run_sweep

ROOT = Path(__file__).resolve().parents[2]
# scenarios/oscillator_random.toml (4 damping ratios x 4 forcing seeds) at a reduced duration
REDUCED = f'extends = "{ROOT / "scenarios" / "oscillator_random.toml"}"\n' \
          "[simulation]\nduration_s = 0.5\n"


@pytest.fixture(scope="module")
def local():
    from distributed import LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                      dashboard_address=":0", silence_logs=logging.ERROR) as c:
        yield c.scheduler_address


def reduced(tmp_path):
    f = tmp_path / "osc.toml"
    f.write_text(REDUCED)
    return plan_sweep(load_scenario(f, allow_outside=True))


def fail_stiff(table, file, text):
    """Run a case, failing those of the largest damping ratio."""
    if table["system"]["damping_ratio"] == 0.2:
        raise RuntimeError("solver diverged")
    return run_case(table, file, text)


cloudpickle.register_pickle_by_value(sys.modules[__name__])


def test_retry_failed_reruns_only_the_failed_cases(tmp_path, local):
    plan = reduced(tmp_path)
    out = tmp_path / "o"
    rep = run_sweep(plan, out, scheduler=local,
                    case_function=lambda t, f, x: fail_stiff(t, f, x))
    assert (rep["n_computed"], rep["n_failed"]) == (12, 4)
    stiff = {c.case_id for c in plan.cases if c.params["system.damping_ratio"] == 0.2}
    assert set(recorded_failures(plan, out)) == stiff == set(rep["failed"])
    rec = json.loads((out / "failed.json").read_text())
    assert all("solver diverged" in v["error"] for v in rec.values())
    ds = read_netcdf(out / "sweep.nc")
    assert int(ds["failed"].sum()) == 4 and int(ds["stored"].sum()) == 12
    np.testing.assert_array_equal(ds["failed"].sel({"system.damping_ratio": 0.2}), 1)
    # two cases never attempted (as after an interrupted run): retry leaves them alone
    gone = [c for c in plan.cases if c.case_id not in stiff][:2]
    for c in gone:
        for p in (out / "cases" / c.case_id).iterdir():
            p.unlink()
        (out / "cases" / c.case_id).rmdir()
    from seamanip.cli import main

    assert main(["sweep", str(plan.scenario.path), "--out", str(out), "--scheduler", local,
                 "--retry-failed", "--dry-run", "--allow-outside-includes"]) == 0
    rep = run_sweep(plan, out, scheduler=local, retry_failed=True)
    assert (rep["n_computed"], rep["n_failed"], rep["n_failed_recorded"]) == (4, 0, 0)
    assert all((out / "cases" / k).is_dir() for k in stiff)
    assert not any((out / "cases" / c.case_id).exists() for c in gone)
    assert json.loads((out / "failed.json").read_text()) == {}
    assert int(read_netcdf(out / "sweep.nc")["failed"].sum()) == 0
    rep = run_sweep(plan, out, scheduler=local)  # a plain rerun computes the missing ones
    assert (rep["n_computed"], rep["n_reused"]) == (2, 14)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def dask_command(*args):
    exe = Path(sys.executable).with_name("dask")
    return [str(exe), *args] if exe.exists() else [sys.executable, "-m", "dask", *args]


def wait_for(cond, timeout, what, procs=()):
    t0 = time.monotonic()
    while not cond():
        for p in procs:
            assert p.poll() is None, f"{what}: a dask process exited ({p.args})"
        assert time.monotonic() - t0 < timeout, f"{what}: not within {timeout} s"
        time.sleep(0.1)


def test_real_scheduler_two_workers_one_sigkilled(tmp_path, local):
    """`dask scheduler` and two `dask worker` processes on loopback; one worker (nanny and
    process) SIGKILLed once two cases are stored: every case still computed, and every
    results.nc variable equal bit for bit to the same sweep on a LocalCluster."""
    from distributed import Client

    plan = reduced(tmp_path)
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = {**os.environ, "DASK_DISTRIBUTED__WORKER__DAEMON": "True"}
    common = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL,
              "start_new_session": True, "env": env}
    procs = []
    try:
        procs.append(subprocess.Popen(dask_command(
            "scheduler", "--host", "127.0.0.1", "--port", str(port),
            "--dashboard-address", "127.0.0.1:0", "--idle-timeout", "120"), **common))
        for name in ("w1", "w2"):
            procs.append(subprocess.Popen(dask_command(
                "worker", address, "--host", "127.0.0.1", "--nthreads", "1", "--nworkers", "1",
                "--name", name, "--no-dashboard", "--death-timeout", "30"), **common))
        with Client(address, timeout="30s") as probe:
            wait_for(lambda: len(probe.scheduler_info()["workers"]) == 2, 40,
                     "two workers", procs)
        killed = []

        def progress(fraction, message):
            stored = list((tmp_path / "real" / "cases").glob("[0-9a-f]*"))
            if not killed and len(stored) >= 2:
                os.killpg(procs[1].pid, signal.SIGKILL)  # worker w1 and its nanny
                killed.append(time.monotonic())

        rep = run_sweep(plan, tmp_path / "real", scheduler=address, progress=progress)
        assert killed, "the worker was not killed during the sweep"
        assert procs[1].wait(timeout=10) == -signal.SIGKILL
        assert (rep["n_computed"], rep["n_failed"]) == (16, 0), rep
    finally:
        for p in procs:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGKILL)
        for p in procs:
            p.wait(timeout=10)
    ref = run_sweep(plan, tmp_path / "ref", scheduler=local)
    assert ref["n_computed"] == 16
    for c in plan.cases:
        a = read_netcdf(tmp_path / "real" / "cases" / c.case_id / "results.nc")
        b = read_netcdf(tmp_path / "ref" / "cases" / c.case_id / "results.nc")
        assert set(a.variables) == set(b.variables)
        for k in a.variables:
            np.testing.assert_array_equal(a[k].values, b[k].values, err_msg=k)


def test_time_series_of_cases_with_different_time_axes(tmp_path, local):
    f = tmp_path / "d.toml"
    f.write_text('kind = "oscillator"\n[sweep.grid]\n"simulation.duration_s" = [0.1, 0.2]\n')
    plan = plan_sweep(load_scenario(f))
    out = tmp_path / "o"
    run_sweep(plan, out, scheduler=local, time_series=True)
    ts = read_netcdf(out / "sweep_time_series.nc")
    assert ts.sizes == {"case": 2, "time": 201}  # the union of the two time axes
    short = read_netcdf(out / "cases" / plan.cases[0].case_id / "results.nc")
    long = read_netcdf(out / "cases" / plan.cases[1].case_id / "results.nc")
    np.testing.assert_array_equal(ts["x"].values[0, :101], short["x"].values)
    assert np.isnan(ts["x"].values[0, 101:]).all()
    np.testing.assert_array_equal(ts["x"].values[1], long["x"].values)
    np.testing.assert_array_equal(ts["simulation.duration_s"].values, [0.1, 0.2])
