"""Sweeps: planning, per-case storage, resume, worker death and a killed sweep process."""

import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import cloudpickle
import numpy as np
import pytest

from seamanip.scenarios.load import ScenarioError, load_scenario
from seamanip.sim.results import read_netcdf
from seamanip.studies.sweep import case_id, plan_sweep, run_case, run_sweep, units_from_key

SWEEP = """\
kind = "oscillator"
[system]
damping_ratio = 0.05
[forcing]
type = "random"
n_components = 16
[simulation]
duration_s = {duration}

[sweep.grid]
"system.damping_ratio" = [0.05, 0.1, 0.2, 0.4]
[sweep.random]
samples = 4
seed = 11
"forcing.seed" = {{ integers = [0, 1000000] }}
"""


@pytest.fixture(scope="module")
def cluster():
    """One 2-worker local cluster (processes with nannies) shared by the tests below, used
    through run_sweep's `scheduler` address (the --scheduler path)."""
    import logging

    from distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=":0", silence_logs=logging.ERROR) as c:
        yield c.scheduler_address


def scenario(tmp_path, duration=0.5, text=None):
    f = tmp_path / "sweep.toml"
    f.write_text(text or SWEEP.format(duration=duration))
    return load_scenario(f)


def test_plan_grid_times_samples_reproducible(tmp_path):
    plan = plan_sweep(scenario(tmp_path))
    assert len(plan.cases) == 16 and plan.parameters == ["system.damping_ratio", "forcing.seed"]
    assert plan.grid["system.damping_ratio"] == [0.05, 0.1, 0.2, 0.4]
    seeds = plan.random["forcing.seed"]
    assert len(set(seeds)) == 4
    assert plan_sweep(scenario(tmp_path)).random["forcing.seed"] == seeds  # seeded draws
    c = plan.cases[5]
    assert c.params == {"system.damping_ratio": 0.1, "forcing.seed": seeds[1]}
    assert c.table["system"]["damping_ratio"] == 0.1 and c.table["forcing"]["seed"] == seeds[1]
    assert "sweep" not in c.table
    assert c.case_id == case_id(c.params) and len({k.case_id for k in plan.cases}) == 16


def test_plan_linspace_range_nested_keys(tmp_path):
    text = textwrap.dedent("""\
        kind = "oscillator"
        system = "lightly_damped_1Hz"
        [sweep.grid]
        system.mass_kg = { linspace = [1.0, 2.0, 3] }
        forcing.n_components = { range = [2, 8, 3] }
    """)
    plan = plan_sweep(scenario(tmp_path, text=text))
    assert plan.grid == {"system.mass_kg": [1.0, 1.5, 2.0], "forcing.n_components": [2, 5]}
    # a catalogue reference becomes {from = ...} with the swept key
    assert plan.cases[0].table["system"] == {"from": "lightly_damped_1Hz", "mass_kg": 1.0}


@pytest.mark.parametrize("sweep, field, text", [
    ('[sweep.grid]\n"system.mass_kg" = [1.0, -2.0]\n', "system.mass_kg", "sweep case"),
    ('[sweep.grid]\n"system.mas_kg" = [1.0]\n', "system.mas_kg", "did you mean 'mass_kg'"),
    ('[sweep.grid]\n"system.mass_kg" = {linspace = [1, 2]}\n', "sweep.grid.system.mass_kg", "linspace"),
    ('[sweep.random]\n"forcing.seed" = {integers = [0, 9]}\n', "sweep.random.samples", "missing"),
    ('[sweep]\ngird = 1\n', "sweep.gird", "did you mean 'grid'"),
    ('[sweep.grid]\nkind = ["oscillator"]\n', "sweep: kind", "cannot be swept"),
])
def test_plan_errors(tmp_path, sweep, field, text):
    with pytest.raises(ScenarioError) as e:
        plan_sweep(scenario(tmp_path, text='kind = "oscillator"\n' + sweep))
    assert e.value.field == field and text in e.value.format()


def test_bad_scheduler_address_is_a_user_error(tmp_path):
    plan = plan_sweep(scenario(tmp_path))
    with pytest.raises(ScenarioError) as e:
        run_sweep(plan, tmp_path / "o", scheduler="tcp://127.0.0.1:1", connect_timeout_s=1.0)
    assert e.value.field == "--scheduler"
    assert not (tmp_path / "o").exists()


def test_units_from_key():
    assert units_from_key("max_abs_torque_Nm") == "N m"
    assert units_from_key("max_abs_speed_deg_s") == "deg s-1"
    assert units_from_key("max_abs_velocity_m_s") == "m s-1"
    assert units_from_key("max_rel_error") == "1"


def kill_once(table, file, text, marker):
    """Run a case, but the first call anywhere SIGKILLs its own worker process."""
    try:
        fd = os.open(marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
    except FileExistsError:
        return run_case(table, file, text)
    os.write(fd, str(os.getpid()).encode())
    os.close(fd)
    os.kill(os.getpid(), signal.SIGKILL)


# The test module is not importable on the workers: ship kill_once by value. distributed
# tries plain pickle first (by reference), so the task is a lambda, which only cloudpickle takes.
cloudpickle.register_pickle_by_value(sys.modules[__name__])


def test_worker_killed_mid_run_sweep_completes(tmp_path, cluster):
    plan = plan_sweep(scenario(tmp_path))
    out = tmp_path / "out"
    marker = tmp_path / "killed.pid"
    m = str(marker)
    rep = run_sweep(plan, out, scheduler=cluster,
                    case_function=lambda table, file, text: kill_once(table, file, text, m))
    assert rep["n_cases"] == 16 and rep["n_computed"] == 16 and rep["n_failed"] == 0
    dead = int(marker.read_text())
    with pytest.raises(ProcessLookupError):  # the worker really died
        os.kill(dead, 0)
    stored = sorted(p.name for p in (out / "cases").iterdir())
    assert stored == sorted(c.case_id for c in plan.cases)
    ds = read_netcdf(out / "sweep.nc")
    assert ds.attrs["complete"] == 1 and int(ds["stored"].sum()) == 16
    assert ds["max_abs_displacement_m"].dims == ("system.damping_ratio", "sample")
    assert ds["max_abs_displacement_m"].attrs["units"] == "m"
    # each case's numbers are those of a plain run of the same case
    c = plan.cases[7]
    s = json.loads((out / "cases" / c.case_id / "summary.json").read_text())
    assert s["parameters"] == c.params
    direct = run_case(c.table, str(plan.scenario.path), plan.scenario.text)["summary"]
    assert s["results"]["max_abs_displacement_m"] == direct["max_abs_displacement_m"]
    i, j = c.grid_index[0], c.sample
    assert ds["max_abs_displacement_m"].values[i, j] == direct["max_abs_displacement_m"]
    # rerun: nothing left to compute
    rep2 = run_sweep(plan, out, scheduler=cluster)
    assert (rep2["n_reused"], rep2["n_computed"]) == (16, 0)


def test_killed_sweep_process_resumes_only_missing_cases(tmp_path, cluster):
    """Ctrl-C (SIGINT to the process group) stops cleanly with exit 130; SIGKILL of the
    whole sweep keeps what was stored; the rerun computes exactly the missing cases."""
    sc = scenario(tmp_path, duration=3.0)  # ~0.2-0.5 s per case
    out = tmp_path / "out"
    cases = out / "cases"

    def stored():
        return [d for d in cases.iterdir() if not d.name.startswith(".")] if cases.exists() else []

    def start_and_wait(n_min):
        p = subprocess.Popen(
            [sys.executable, "-m", "seamanip", "sweep", str(sc.path), "--out", str(out),
             "--workers", "2", "--quiet"],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
        t0 = time.monotonic()
        while len(stored()) < n_min:
            assert p.poll() is None and time.monotonic() - t0 < 300, p.communicate()
            time.sleep(0.05)
        return p

    p = start_and_wait(2)
    os.killpg(p.pid, signal.SIGINT)  # what a terminal's Ctrl-C does
    so, se = p.communicate(timeout=60)
    assert p.returncode == 130 and "Traceback" not in se and "interrupted" in se, se
    k1 = len(stored())
    assert 2 <= k1 < 16

    p = start_and_wait(k1 + 2)
    os.killpg(p.pid, signal.SIGKILL)  # the sweep process, its cluster and workers
    p.communicate(timeout=30)
    k = len(stored())
    assert k1 + 2 <= k < 16
    for d in stored():  # what was stored is complete
        assert (d / "results.nc").is_file() and (d / "summary.json").is_file()
    rep = run_sweep(plan_sweep(sc), out, scheduler=cluster)
    assert rep["n_reused"] == k and rep["n_computed"] == 16 - k and rep["n_failed"] == 0
    assert len(stored()) == 16
    assert not list(cases.glob(".*"))  # leftovers of the killed run removed


def test_different_base_scenario_refused_without_force(tmp_path, cluster):
    sc = scenario(tmp_path, text='kind = "oscillator"\n[simulation]\nduration_s = 0.2\n'
                  '[sweep.grid]\n"initial.x0_m" = [0.1, 0.2]\n')
    out = tmp_path / "o"
    run_sweep(plan_sweep(sc), out, scheduler=cluster)
    sc2 = scenario(tmp_path, text=sc.text.replace("0.2\n[sweep", "0.3\n[sweep"))
    with pytest.raises(ScenarioError, match="different base scenario"):
        run_sweep(plan_sweep(sc2), out, scheduler=cluster)
    rep = run_sweep(plan_sweep(sc2), out, scheduler=cluster, force=True, time_series=True)
    assert rep["n_computed"] == 2
    ts = read_netcdf(out / "sweep_time_series.nc")
    assert ts.sizes["case"] == 2 and ts.sizes["time"] == 301
    np.testing.assert_array_equal(ts["initial.x0_m"].values, [0.1, 0.2])
    np.testing.assert_allclose(ts["x"].isel(time=0).values, [0.1, 0.2])


def test_cli_check_and_sweep(tmp_path, cluster, capsys):
    from seamanip.cli import main

    sc = scenario(tmp_path, duration=0.2)
    assert main(["check", str(sc.path)]) == 0
    assert "sweep of 16 cases over system.damping_ratio, forcing.seed" in capsys.readouterr().out
    out = tmp_path / "o"
    assert main(["sweep", str(sc.path), "--out", str(out), "--scheduler", cluster, "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert (rep["n_cases"], rep["n_computed"], rep["n_failed"]) == (16, 16, 0)
    assert (out / "sweep.nc").is_file() and (out / "report.json").is_file()
    assert main(["sweep", str(sc.path), "--out", str(out), "--scheduler", cluster]) == 0
    assert "0 computed now, 16 already stored" in capsys.readouterr().out
    plain = tmp_path / "plain.toml"
    plain.write_text('kind = "oscillator"\n')
    assert main(["sweep", str(plain), "--out", str(tmp_path / "p")]) == 2
    assert "no [sweep] table" in capsys.readouterr().err
    assert not (tmp_path / "p").exists()


def test_bad_worker_count_is_a_user_error(tmp_path):
    from seamanip.cli import main

    sc = scenario(tmp_path)
    assert main(["sweep", str(sc.path), "--out", str(tmp_path / "o"), "--workers", "0"]) == 2
    assert not (tmp_path / "o").exists()
