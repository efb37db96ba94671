"""Scaling of a 16-case sweep on a local Dask cluster: 1 worker vs 2 workers.

Each case is the oscillator reference kind with random forcing (64 harmonics) integrated
by RK4 for ``DURATION_S`` simulated seconds (about 1-2 s of CPU per case). The same plan
runs twice into fresh directories, with 1 and with 2 worker processes; the script prints
the wall times (cluster start-up included, and separately the time from the first to the
last stored case), the median case time and the speed-up. With ``--rov`` the cases are
paper 000 case 2 (hull + platform + 100 m tether through the compiled kernels, loaded from
numba's on-disk cache once per worker process, not per case). Run:

    python benchmarks/bench_sweep.py [--duration 30] [--repeat 1] [--rov]

The peer here is the serial run (1 worker) of the same work; an ideal 2-core speed-up is 2.
"""

import argparse
import shutil
import statistics
import tempfile
import time
from pathlib import Path

SCENARIO = """\
kind = "oscillator"
[system]
damping_ratio = 0.05
[forcing]
type = "random"
n_components = 64
[simulation]
duration_s = {duration}

[sweep.grid]
"system.damping_ratio" = [0.02, 0.05, 0.1, 0.2]
[sweep.random]
samples = 4
seed = 3
"forcing.seed" = {{ integers = [0, 1000000] }}
"""


#: paper 000 case 2 (compiled kernels in every worker, loaded from numba's cache once per
#: worker process) swept over the thruster command and the start distance; ``--rov``
ROV_SCENARIO = """\
extends = "{base}"
[simulation]
duration_s = {duration}

[sweep.grid]
"control.thruster_signals" = [[0.1, -0.1, 0.0], [0.15, -0.15, 0.0], [0.2, -0.2, 0.0],
                              [0.25, -0.25, 0.0]]
"initial.position_ned_m" = [[30.0, 0.0, 60.0], [35.0, 0.0, 60.0], [40.0, 0.0, 60.0],
                            [45.0, 0.0, 60.0]]
"""


def one(plan, workers, root):
    import json

    from seamanip.studies.sweep import run_sweep

    out = root / f"w{workers}"
    shutil.rmtree(out, ignore_errors=True)
    stamps = []
    t0 = time.perf_counter()
    rep = run_sweep(plan, out, n_workers=workers,
                    progress=lambda f, m="": stamps.append(time.perf_counter()))
    wall = time.perf_counter() - t0
    assert rep["n_computed"] == 16 and rep["n_failed"] == 0, rep
    case_times = [json.loads(p.read_text())["wall_time_s"]
                  for p in (out / "cases").glob("*/summary.json")]
    # stamps[0] is the call before submission; stamps[1] the first case stored
    return wall, stamps[-1] - stamps[1], statistics.median(case_times)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=30.0, help="simulated s per case")
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--rov", action="store_true",
                    help="16 cases of paper 000 case 2 (compiled kernels) instead")
    a = ap.parse_args()
    from seamanip.scenarios.load import load_scenario
    from seamanip.studies.sweep import plan_sweep

    root = Path(tempfile.mkdtemp(prefix="bench_sweep_"))
    f = root / "sweep.toml"
    if a.rov:
        base = Path(__file__).resolve().parents[1] / "scenarios" / "rov_camera_pan_tether.toml"
        f.write_text(ROV_SCENARIO.format(base=base.as_posix(), duration=a.duration))
    else:
        f.write_text(SCENARIO.format(duration=a.duration))
    plan = plan_sweep(load_scenario(f, allow_outside=a.rov))
    import os

    load0 = os.getloadavg()[0]
    res = {1: [], 2: []}
    for _ in range(a.repeat):
        for w in (1, 2):
            res[w].append(one(plan, w, root))
    import os

    what = ("paper 000 case 2 cases (compiled kernels)" if a.rov
            else "oscillator cases (RK4, dt 1 ms, 64 harmonics)")
    print(f"16 {what}, {a.duration:g} s simulated each; "
          f"{os.cpu_count()} cores, load average before/after: {load0:.1f}/{os.getloadavg()[0]:.1f}"
          " (speed-up needs idle cores)")
    print(f"{'workers':>8} {'wall [s]':>10} {'1st->last case [s]':>19} {'median case [s]':>16}")
    for w in (1, 2):
        wall = statistics.median(r[0] for r in res[w])
        span = statistics.median(r[1] for r in res[w])
        case = statistics.median(r[2] for r in res[w])
        print(f"{w:>8} {wall:>10.2f} {span:>19.2f} {case:>16.2f}")
    s_wall = statistics.median(r[0] for r in res[1]) / statistics.median(r[0] for r in res[2])
    print(f"speed-up 2 vs 1 workers (wall, incl. cluster start): {s_wall:.2f}x")
    shutil.rmtree(root, ignore_errors=True)
    return {"speedup": s_wall}


if __name__ == "__main__":
    main()
