"""Benchmark: 60 s of paper 000's vehicle alone (scenario rov_straight_run), wall time and RTF.

Peer: no Python package implements this model (Fossen 6-DoF hull + DC-motor/four-quadrant
propeller thrusters + locked DOFs), so there is no external peer to run on the same work.
What is compared instead is the same model under different scipy integrators at the same
tolerances (LSODA = our default, Radau, BDF, DOP853), each against a tight Radau reference
(rtol 1e-11) for accuracy. Prints medians of 3 runs and ratios to LSODA.

Run: python benchmarks/bench_rov.py
"""

import statistics
import time
from pathlib import Path

import numpy as np

from seamanip.scenarios.kinds import rov_vehicle as k
from seamanip.scenarios.load import load_scenario
from seamanip.vehicles import rov as rv

SCEN = Path(__file__).resolve().parents[1] / "scenarios" / "rov_straight_run.toml"
T_END = 60.0
REPEATS = 3


def main() -> None:
    cfg = load_scenario(SCEN).config
    model = k.build_model(cfg)
    inputs = rv.RovInputs(u=np.array(cfg.control.thruster_signals))
    x0 = rv.initial_state(model, position=cfg.initial.position_ned_m)
    t_eval = np.linspace(0, T_END, 601)

    ref = rv.simulate(model, (0, T_END), x0, inputs, t_eval=t_eval, method="Radau",
                      rtol=1e-11, atol=1e-13)
    # rhs cost
    x = ref.y[:, 300]
    n = 2000
    t0 = time.perf_counter()
    for _ in range(n):
        rv.rhs(model, 0.0, x, inputs)
    t_rhs = (time.perf_counter() - t0) / n
    print(f"rhs evaluation: {t_rhs * 1e6:.0f} us (paper000, 3 thrusters, quasi-static electrics)")

    rows = []
    for method in ("LSODA", "Radau", "BDF", "DOP853"):
        walls = []
        for _ in range(REPEATS):
            t0 = time.perf_counter()
            sol = rv.simulate(model, (0, T_END), x0, inputs, t_eval=t_eval, method=method,
                              rtol=cfg.simulation.rtol, atol=cfg.simulation.atol)
            walls.append(time.perf_counter() - t0)
        err_pos = np.max(np.linalg.norm(sol.y[0:3] - ref.y[0:3], axis=0))
        err_vel = np.max(np.abs(sol.y[7:13] - ref.y[7:13]))
        rows.append((method, statistics.median(walls), sol.nfev, err_pos, err_vel))
    base = rows[0][1]
    print(f"\n60 s simulated, rtol={cfg.simulation.rtol:g} atol={cfg.simulation.atol:g}; "
          f"median of {REPEATS}")
    print(f"{'method':8s} {'wall [s]':>9s} {'RTF':>7s} {'ratio/LSODA':>12s} {'nfev':>7s} "
          f"{'max|dpos| [m]':>14s} {'max|dnu|':>10s}")
    for m, w, nf, ep, ev in rows:
        print(f"{m:8s} {w:9.3f} {T_END / w:7.1f} {w / base:12.2f} {nf:7d} {ep:14.2e} {ev:10.2e}")

    # the dynamic-electrics variant (armature current as a state, L/R = 2 ms)
    dyn = rv.RovModel(model.rov, env=model.env, electrical="dynamic",
                      locked_dofs=model.locked_dofs)
    xd = rv.initial_state(dyn, position=cfg.initial.position_ned_m)
    walls = []
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        sol = rv.simulate(dyn, (0, T_END), xd, inputs, t_eval=t_eval, method="LSODA",
                          rtol=cfg.simulation.rtol, atol=cfg.simulation.atol)
        walls.append(time.perf_counter() - t0)
    w = statistics.median(walls)
    print(f"\ndynamic electrics, LSODA: wall {w:.3f} s, RTF {T_END / w:.1f}, "
          f"ratio to quasi-static {w / base:.2f}, nfev {sol.nfev}")


if __name__ == "__main__":
    main()
