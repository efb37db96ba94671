"""Benchmark: peak resident memory of a 3-hour simulated run of paper 000 case 2.

The shipped ``scenarios/rov_camera_pan_tether.toml`` (hull free, 100 m tether with its
winch, 10 ms macro steps) is copied into a temporary directory beside a scenario file that
extends it with ``[simulation] duration_s = 10800`` and ``[outputs] dt_s = 0.1`` (108 001
output samples). That file is run by ``python -m seamanip run`` (the command line, so the
same code as a user's run: checkpoints every 2 s of wall time, results.nc, summary.json,
figures) in a child process, whose own peak resident set size is read from ``os.wait4``
(the kernel's ``ru_maxrss`` of that child, not of this process or of other children).

Printed: the peak RSS in MB against the 500 MB limit, the wall time, the run loop's
real-time factor (simulated over wall and over CPU seconds, from summary.json), the number
of output samples and the size of results.nc. ``RESULT`` holds the same numbers for
``run_all.py --memory``.

Run: ``python benchmarks/bench_memory.py [--hours 3 | --duration 10800] [--dt 0.1]
[--keep DIR]`` (``--hours 6``: the run twice as long, to see what grows with it).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = ROOT / "scenarios" / "rov_camera_pan_tether.toml"

#: The issue's bound on the peak resident memory of the 3-hour run [MB].
LIMIT_MB = 500.0

RESULT: dict[str, float] = {}

LONG = """\
extends = "{base}"
description = "paper 000 case 2 for {duration:g} s (memory benchmark)"

[simulation]
duration_s = {duration!r}

[outputs]
dt_s = {dt!r}
"""


def run_child(argv: list[str], log: Path) -> tuple[int, float, float]:
    """Run ``argv``, return its exit code, its own peak RSS [MB] and the wall time [s]."""
    t0 = time.perf_counter()
    with open(log, "wb") as f:
        p = subprocess.Popen(argv, stdout=f, stderr=subprocess.STDOUT)
        _, status, usage = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t0
    p.returncode = os.waitstatus_to_exitcode(status)  # reaped here, not by Popen.wait
    return p.returncode, usage.ru_maxrss / 1024.0, wall  # ru_maxrss: KiB on Linux


def main(argv: list[str] | None = None) -> dict[str, float]:
    """Run the benchmark and print its numbers.

    Parameters
    ----------
    argv : list of str, optional
        Command-line arguments (default ``sys.argv[1:]``).

    Returns
    -------
    dict
        :data:`RESULT`.
    """
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=3 * 3600.0, help="simulated s")
    ap.add_argument("--hours", type=float, default=None,
                    help="simulated hours (instead of --duration)")
    ap.add_argument("--dt", type=float, default=0.1, help="output spacing [s]")
    ap.add_argument("--keep", type=Path, default=None,
                    help="write the scenario and results here (kept) instead of a temp dir")
    a = ap.parse_args(argv)
    if a.hours is not None:
        a.duration = 3600.0 * a.hours
    work = Path(tempfile.mkdtemp(prefix="seamanip-memory-")) if a.keep is None else a.keep
    work.mkdir(parents=True, exist_ok=True)
    try:
        shutil.copy(SHIPPED, work / SHIPPED.name)
        scen = work / "case2_long.toml"
        scen.write_text(LONG.format(base=SHIPPED.name, duration=a.duration, dt=a.dt))
        out = work / "out"
        cmd = [sys.executable, "-m", "seamanip", "run", str(scen), "--out", str(out),
               "--quiet", "--force"]
        print(f"paper 000 case 2, {a.duration:g} s simulated, output every {a.dt:g} s: "
              f"{' '.join(cmd[1:4])} ... (child process)", flush=True)
        rc, peak, wall = run_child(cmd, work / "run.log")
        if rc != 0:
            tail = (work / "run.log").read_text(errors="replace")[-2000:]
            raise SystemExit(f"seamanip run failed (exit {rc}):\n{tail}")
        summary = json.loads((out / "summary.json").read_text())
        loop = summary.get("run_loop", {})
        import xarray as xr

        with xr.open_dataset(out / "results.nc", engine="h5netcdf") as ds:
            samples = int(ds.sizes["time"])
            nbytes = int(sum(v.size * v.dtype.itemsize for v in ds.variables.values()))
        size = (out / "results.nc").stat().st_size
        RESULT.update({
            "peak_rss_mb": peak, "limit_mb": LIMIT_MB, "limit_over_peak": LIMIT_MB / peak,
            "wall_s": wall, "simulated_s": float(loop.get("simulated_s", a.duration)),
            "real_time_factor": float(loop.get("real_time_factor", float("nan"))),
            "real_time_factor_cpu": float(loop.get("real_time_factor_cpu", float("nan"))),
            "samples": samples, "results_nc_mb": size / 1e6, "variables_mb": nbytes / 1e6,
        })
        met = "yes" if peak <= LIMIT_MB else "NO"
        print(f"  peak resident memory: {peak:.0f} MB (limit {LIMIT_MB:.0f} MB: {met})")
        print(f"  wall time of the whole command: {wall:.0f} s; run loop "
              f"{RESULT['real_time_factor']:.0f}x real time (wall), "
              f"{RESULT['real_time_factor_cpu']:.0f}x (CPU), "
              f"{loop.get('checkpoints', 0)} checkpoints")
        print(f"  {samples} output samples; results.nc {size / 1e6:.1f} MB on disk, "
              f"{nbytes / 1e6:.1f} MB of variables")
        return RESULT
    finally:
        if a.keep is None:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
