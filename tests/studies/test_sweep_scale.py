"""Sweeps at scale: a 1000-case study combines lazily within a bounded memory."""

import json
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from seamanip.scenarios.load import load_scenario
from seamanip.scenarios.output import netcdf_bytes, write_bytes_atomic
from seamanip.sim.results import read_netcdf
from seamanip.studies.sweep import plan_sweep, run_case

N_CASES = 1000
#: Peak resident memory allowed to the combine step of a 1000-case study [MB].
RSS_LIMIT_MB = 300.0

STUDY = """\
kind = "oscillator"
[forcing]
type = "random"
n_components = 16
[simulation]
duration_s = 2.0
[sweep.grid]
"initial.x0_m" = {{ linspace = [0.0, 1.0, {n}] }}
"""

COMBINE = textwrap.dedent("""\
    import json, sys
    from seamanip.scenarios.load import load_scenario

    def hwm_mb():
        # this process's own peak RSS (VmHWM is per address space, reset by exec;
        # getrusage's ru_maxrss keeps the forking parent's, e.g. a large pytest process)
        for line in open("/proc/self/status"):
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024
        raise RuntimeError("no VmHWM in /proc/self/status")

    from seamanip.scenarios.output import write_netcdf
    from seamanip.studies.sweep import combine, plan_sweep, write_time_series

    plan = plan_sweep(load_scenario(sys.argv[1]))
    before = hwm_mb()
    write_netcdf(combine(plan, sys.argv[2]), sys.argv[2] + "/sweep.nc")
    write_time_series(plan, sys.argv[2])
    peak = hwm_mb()
    print(json.dumps({"rss_before_MB": before, "peak_rss_MB": peak}))
""")


def make_study(tmp_path, n=N_CASES):
    """Stored cases of an n-case oscillator study, written directly (one real case run,
    eight distinct variants of its results cycled over the cases) instead of simulated."""
    f = tmp_path / "study.toml"
    f.write_text(STUDY.format(n=n))
    plan = plan_sweep(load_scenario(f))
    payload = run_case(plan.cases[0].table, str(f), plan.scenario.text)
    base = payload["dataset"]
    rng = np.random.default_rng(0)
    variants = []
    for _ in range(8):
        d = base.copy(deep=True)
        for k in d.data_vars:
            d[k] = d[k] + rng.standard_normal(d.sizes["time"])
        variants.append(d)
    blobs = [bytes(netcdf_bytes(d)) for d in variants]
    out = tmp_path / "out"
    (out / "cases").mkdir(parents=True)
    for i, c in enumerate(plan.cases):
        d = out / "cases" / c.case_id
        d.mkdir()
        write_bytes_atomic(d / "results.nc", blobs[i % 8], check_space=False)
        summary = {"case_id": c.case_id, "parameters": c.params, "complete": True,
                   "wall_time_s": 0.0, "results": payload["summary"]}
        (d / "summary.json").write_text(json.dumps(summary))
    return f, plan, out, variants


@pytest.mark.slow
def test_thousand_case_study_combines_under_300_MB(tmp_path):
    f, plan, out, variants = make_study(tmp_path)
    p = subprocess.run([sys.executable, "-c", COMBINE, str(f), str(out)],
                       capture_output=True, text=True, timeout=900)
    assert p.returncode == 0, p.stderr
    rss = json.loads(p.stdout.strip().splitlines()[-1])
    print(f"\n1000-case combine: peak RSS {rss['peak_rss_MB']:.0f} MB "
          f"(after imports and planning {rss['rss_before_MB']:.0f} MB)")
    assert rss["peak_rss_MB"] < RSS_LIMIT_MB, rss
    ts = read_netcdf(out / "sweep_time_series.nc")
    assert ts.sizes == {"case": N_CASES, "time": 2001}
    np.testing.assert_array_equal(ts["case"].values, [c.case_id for c in plan.cases])
    np.testing.assert_array_equal(ts["initial.x0_m"].values, np.linspace(0.0, 1.0, N_CASES))
    for i in (0, 1, 7, 500, 999):  # rows equal the case files bit for bit
        for k in variants[0].data_vars:
            np.testing.assert_array_equal(ts[k].values[i], variants[i % 8][k].values)
    sw = read_netcdf(out / "sweep.nc")
    assert int(sw["stored"].sum()) == N_CASES and sw.attrs["complete"] == 1
