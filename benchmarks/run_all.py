"""Every headline speed ratio of seamanip in one table (medians, one process each).

Each row runs our code and its peer on the same work in this process and prints the ratio
against the target of the "fast enough for Monte Carlo" issue:

* paper 000 case 1 and case 2 (``scenarios/rov_camera_pan.toml``,
  ``rov_camera_pan_tether.toml``) as ``seamanip run`` runs them (the scenario layer, the
  run loop, the compiled plant): real-time factor = simulated s / CPU s of the run loop
  (median of ``--repeats``); the peer is the reference path (numpy blocks, one macro step
  per call) at the same step over a shorter span, and the two must agree to 1e-9;
* the vehicle alone (paper 000's PMP, 10 ms RK4 steps through the compiled kernel, outputs
  not recorded) against the reference RK4 steps of ``rov.rhs``;
* inverse dynamics of 30 001 samples (``bench_rnea.py``) against Pinocchio's ``rnea``
  looped from Python;
* the ship -> umbilical -> ROV chain (``scenarios/ship_rov_deployed.toml``,
  shortened to ``--chain-duration``) as ``seamanip run`` runs it;
* with ``--sweep``: a sweep on 2 workers vs 1 (``bench_sweep.py``);
* with ``--memory``: a 3-hour run of case 2 with output every 0.1 s, peak resident memory
  (``bench_memory.py``: ``seamanip run`` in a child process).

CPU time (``time.process_time``) is the measure: on a shared machine the wall time of a
single-threaded run depends on the other load, its CPU time much less. The machine's load
average is printed with the table; ``docs/performance.md`` keeps the latest table.

Usage: python benchmarks/run_all.py [--repeats 3] [--sweep] [--memory]
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).resolve().parent))

ROWS: list[tuple[str, str, str, float, str, bool]] = []


def row(name: str, ours: str, peer: str, ratio: float, target: float | None) -> None:
    """Record and print one table row."""
    met = True if target is None else ratio >= target
    tgt = "-" if target is None else f">= {target:g}"
    ROWS.append((name, ours, peer, ratio, tgt, met))
    print(f"  {name}: ours {ours}, peer {peer}, ratio {ratio:.3g} (target {tgt})", flush=True)


def scenario(path: Path, duration: float | None = None):
    """Load a scenario (optionally with a shorter ``simulation.duration_s``)."""
    from seamanip.scenarios.load import load_scenario, set_path, validate_table

    sc = load_scenario(path)
    if duration is not None:
        table = set_path(dict(sc.table), "simulation.duration_s", duration)
        _, cfg = validate_table(table, path)
        sc = dataclasses.replace(sc, config=cfg, table=table)
    return sc


def loop_rtf(sc, repeats: int) -> tuple[float, float, object]:
    """Median real-time factor (simulated / CPU s of the run loop) of a scenario run."""
    from seamanip.scenarios.run import execute

    rtf, res = [], None
    for _ in range(repeats):
        res = execute(sc, figures=False)
        sim = sum(r["simulated_s"] for r in res.loop_runs)
        cpu = sum(r["cpu_s"] for r in res.loop_runs)
        rtf.append(sim / cpu)
    return statistics.median(rtf), sim, res


def rov_case(name: str, file: str, repeats: int, ref_span: float) -> None:
    """Paper 000 case through seamanip's scenario layer vs the reference path."""
    from seamanip.scenarios.kinds import rov_camera
    from seamanip.sim.loop import simulate
    from seamanip.systems.rov_plant import RovPlant

    sc = scenario(ROOT / "scenarios" / file)
    rtf, sim, _ = loop_rtf(sc, repeats)
    system, commands, x0 = rov_camera.build(sc.config)
    H = sc.config.simulation.step_s
    kw = dict(dt_out=sc.config.outputs.dt_s, method="fixed", step=H,
              record_outputs=False)
    runs = {}
    for impl in ("fast", "reference"):
        plant = RovPlant(system, commands.q_ref, commands.u_pmp(0.0), implementation=impl,
                         x_ref=x0)
        runs[impl] = simulate(plant, x0, ref_span, **kw)
    diff = float(np.max(np.abs(runs["fast"].x - runs["reference"].x)))
    rtf_ref = ref_span / runs["reference"].cpu_s
    print(f"  {name}: compiled vs reference path over {ref_span:g} s: max |state "
          f"difference| {diff:.2e} (required <= 1e-9)")
    row(f"{name}: real-time factor (CPU), {sim:g} s at {H * 1e3:g} ms",
        f"{rtf:.0f}x", "real time", rtf, 100.0)
    row(f"{name}: compiled / reference path", f"{rtf:.0f}x", f"{rtf_ref:.2g}x",
        rtf / rtf_ref, None)
    if diff > 1e-9:
        raise SystemExit(f"{name}: compiled and reference paths differ by {diff:.2e}")


def vehicle(repeats: int) -> None:
    """The vehicle alone: compiled RK4 stretches vs the reference RK4 steps."""
    from seamanip.sim.loop import simulate
    from seamanip.vehicles import catalogue as cat
    from seamanip.vehicles import rov as rv
    from seamanip.vehicles.plant import VehiclePlant

    m = rv.RovModel(cat.paper000_rov())
    x0 = rv.initial_state(m, (0.0, 0.0, 50.0))
    u0 = [0.2, -0.2, 0.0]
    kw = dict(dt_out=0.1, method="fixed", step=0.01, record_outputs=False)
    fast = VehiclePlant(m, u0)
    simulate(fast, x0, 1.0, **kw)
    rtf = statistics.median(60.0 / simulate(fast, x0, 60.0, **kw).cpu_s
                            for _ in range(repeats))
    ref = simulate(VehiclePlant(m, u0, implementation="reference"), x0, 5.0, **kw)
    rtf_ref = 5.0 / ref.cpu_s
    row("vehicle alone (paper 000 PMP, 60 s at 10 ms): real-time factor (CPU)",
        f"{rtf:.0f}x", "real time", rtf, 500.0)
    row("vehicle alone: compiled / reference steps", f"{rtf:.0f}x", f"{rtf_ref:.2g}x",
        rtf / rtf_ref, None)


def rnea_vs_pinocchio(repeats: int) -> None:
    """``bench_rnea.py``'s comparison (its printout, then the ratio)."""
    import bench_rnea

    argv = sys.argv
    sys.argv = ["bench_rnea.py", "--repeats", str(max(3, repeats))]
    try:
        bench_rnea.main()
    finally:
        sys.argv = argv
    r = bench_rnea.RESULT["rnea_pinocchio_over_ours"]
    row("inverse dynamics, 30 001 samples: Pinocchio rnea loop / ours", "-", "-", r, 3.0)


def chain(repeats: int, duration: float) -> None:
    """The ship -> umbilical -> ROV chain as ``seamanip run`` runs it (shortened)."""
    path = ROOT / "scenarios" / "ship_rov_deployed.toml"
    if not path.is_file():
        print(f"  chain: {path} not found; row left out")
        return
    rtf, sim, _ = loop_rtf(scenario(path, duration), repeats)
    row(f"ship -> umbilical -> ROV chain ({sim:g} s): real-time factor (CPU)", f"{rtf:.1f}x",
        "real time", rtf, 20.0)


def sweep() -> None:
    """``bench_sweep.py``: 2 workers vs 1 on the same 16 cases."""
    import bench_sweep

    argv = sys.argv
    sys.argv = ["bench_sweep.py"]
    try:
        out = bench_sweep.main()
    finally:
        sys.argv = argv
    if isinstance(out, dict) and "speedup" in out:
        row("sweep of 16 cases: 1 worker / 2 workers (wall)", "-", "-", out["speedup"], 1.8)


def memory() -> None:
    """``bench_memory.py``: a 3-hour run of case 2 (output every 0.1 s), peak resident memory.

    Run by ``seamanip run`` in a child process, so that the peak is that run's own.
    """
    import bench_memory

    r = bench_memory.main([])
    row("3-hour case 2, output every 0.1 s: 500 MB / peak resident memory",
        f"{r['peak_rss_mb']:.0f} MB", "500 MB", r["limit_over_peak"], 1.0)


def main() -> None:
    """Run every benchmark and print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--chain-duration", type=float, default=60.0)
    ap.add_argument("--sweep", action="store_true", help="also the 2-vs-1-worker sweep")
    ap.add_argument("--memory", action="store_true", help="also the 3-hour memory run")
    a = ap.parse_args()
    load0 = os.getloadavg()
    t0 = time.perf_counter()
    print(f"seamanip benchmarks, {os.cpu_count()} cores, load average {load0[0]:.1f}",
          flush=True)
    rov_case("paper 000 case 1", "rov_camera_pan.toml", a.repeats, 3.0)
    rov_case("paper 000 case 2", "rov_camera_pan_tether.toml", a.repeats, 2.0)
    vehicle(a.repeats)
    rnea_vs_pinocchio(a.repeats)
    chain(a.repeats, a.chain_duration)
    if a.sweep:
        sweep()
    if a.memory:
        memory()
    load1 = os.getloadavg()
    w = max(len(r[0]) for r in ROWS)
    print(f"\n{'benchmark':<{w}}  {'ours':>9}  {'peer':>9}  {'ratio':>7}  {'target':>7}  met")
    for name, ours, peer, ratio, tgt, met in ROWS:
        print(f"{name:<{w}}  {ours:>9}  {peer:>9}  {ratio:7.3g}  {tgt:>7}  "
              f"{'yes' if met else 'NO'}")
    print(f"load average {load0[0]:.1f} at the start, {load1[0]:.1f} at the end; "
          f"{time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
