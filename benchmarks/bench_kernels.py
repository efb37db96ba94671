"""Benchmark: compiled block kernels vs their numpy references.

Per-call medians (CPU time of the calling process, one sample per call, arguments
prepared outside the timed loop) of, for each block of paper 000's case 2 (hull with 3
thrusters, 3-joint platform, winch): the numpy reference (the public functions of
``actuators``, ``vehicles.rov``, ``dynamics``, ``systems.rmp``, ``rov_system.evaluate``) and
the numba kernels (``actuators.kernels``, ``vehicles.kernels``, ``dynamics.kernels``,
``vehicles.coupled_kernels``) called from Python. Then whole runs of case 2 (hull +
platform + winch + 100 m / 20-segment tether, 10 ms macro step): the reference multirate
path, the run loop with the compiled plant (``rov_system.simulate``, the default), and the
compiled loop alone (``vehicles.coupled_kernels.simulate_multirate``), as real-time
factors (simulated / CPU seconds) and their agreement. With ``--compile``: cold
compilation and cached load of all kernels, each in a fresh interpreter with an empty /
the same ``NUMBA_CACHE_DIR``.

Usage: python benchmarks/bench_kernels.py [--duration 20] [--number 2000] [--compile]
"""

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

WARM = """
import time
t0 = time.perf_counter()
import numpy as np
from seamanip.systems import rov_system as rs
from seamanip.vehicles import coupled_kernels as ck
s = rs.paper000_system(tether=True, lock_roll_trim=False, tether_segments=20, winch=True)
x0 = rs.initial_state(s, position=[40.0, 0.0, 60.0], qd=[np.pi / 12, 0.0, 0.0])
t1 = time.perf_counter()
ck.simulate_multirate(s, x0, rs.paper000_commands(), 0.02, dt_out=0.01)
print(t1 - t0, time.perf_counter() - t1)
"""


def per_call(fn, number, repeat=7):
    """Median CPU seconds per call of ``fn()``."""
    fn()
    out = []
    for _ in range(repeat):
        c = time.process_time()
        for _ in range(number):
            fn()
        out.append((time.process_time() - c) / number)
    return statistics.median(out)


def compile_times():
    with tempfile.TemporaryDirectory() as d:
        env = dict(os.environ, NUMBA_CACHE_DIR=d)
        rows = []
        for label in ("cold (empty cache)", "cached"):
            r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            c = time.perf_counter()
            out = subprocess.run([sys.executable, "-c", WARM], env=env, capture_output=True,
                                 text=True, check=True).stdout.split()
            r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu = (r1.ru_utime + r1.ru_stime) - (r0.ru_utime + r0.ru_stime)
            rows.append((label, time.perf_counter() - c, cpu, float(out[0]), float(out[1])))
    print("\ncompile / load of all kernels of the coupled ROV incl. the tether's (fresh "
          "interpreter each; wall times inflated by the machine's load)")
    print(f"{'':20s} {'process wall [s]':>17s} {'process CPU [s]':>16s} "
          f"{'imports+model [s]':>18s} {'first run [s]':>14s}")
    for label, w, cpu, imp, first in rows:
        print(f"{label:20s} {w:17.2f} {cpu:16.2f} {imp:18.2f} {first:14.2f}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--number", type=int, default=2000)
    ap.add_argument("--compile", action="store_true")
    a = ap.parse_args()
    print(f"load average: {os.getloadavg()} (2 shared cores; CPU-time medians)")

    from seamanip.actuators import dc_motor as dcm
    from seamanip.actuators import kernels as ak
    from seamanip.actuators.winch import winch_rhs
    from seamanip.dynamics import kernels as dk
    from seamanip.dynamics.crba import floating_mass_matrix
    from seamanip.dynamics.forward import floating_bias
    from seamanip.dynamics.rnea import rnea
    from seamanip.systems import rov_system as rs
    from seamanip.systems.rmp import stick_slip_accelerations
    from seamanip.vehicles import coupled_kernels as ck
    from seamanip.vehicles import kernels as vk
    from seamanip.vehicles import rov as rv

    s = rs.paper000_system(tether=True, lock_roll_trim=False, tether_segments=20, winch=True)
    cmd = rs.paper000_commands()
    L = s._layout
    x0 = rs.initial_state(s, position=[40.0, 0.0, 60.0], qd=[np.pi / 12, 0.0, 0.0])
    rng = np.random.default_rng(0)
    x = x0.copy()
    x[L.nu] = rng.normal(size=6) * 0.3
    x[L.thr] = [120.0, -110.0, 30.0]
    x[L.q] = [0.3, -0.1, 0.2]
    x[L.qd] = [0.2, 0.0, 1e-5]
    nm = L.mech.stop
    xm = x[:nm].copy()
    t = 1.3
    u = np.asarray(cmd.u_pmp(t), float)
    qref = np.array(cmd.q_ref(t), float)
    F, Mend, T0 = np.array([3.0, -1.0, 12.0]), np.diag([0.4, 0.4, 0.3]), 12.5
    TF = (F, Mend, T0)
    V = np.array([5.0, -1.0, 0.5])
    pk = ck.pack_rov_system(s)
    hm = s.hull
    hp, hc, tp = vk.pack_hull(hm)
    rows = []

    def add(name, ref, kern):
        rows.append((name, per_call(ref, a.number), per_call(kern, a.number)))

    # DC motor
    mot = s.rmp.drives[0].motor
    mp = ak.pack_motor(mot)
    add("DC motor i_qs (1 motor)",
        lambda: dcm.quasi_static_current(mot, 7.0, 300.0),
        lambda: ak.qs_current(mp, 7.0, 300.0))
    # winch
    wcmd = rs._winch_cmd(s)
    xw = np.array([0.1, 99.0, 0.05])
    ow = np.empty(3)
    add("winch rhs", lambda: winch_rhs(s.winch, xw, wcmd, T0),
        lambda: ak.winch_rhs(pk.wp, xw, T0, ow))
    # hull terms (thrusters, restoring, damping, Coriolis, tether point load)
    rT = s.hull.rov.tether_point
    inp = rv.RovInputs(u=u, load_points=rT[None, :], load_forces_ned=F[None, :])
    f6, md, parts, thr = np.empty(6), np.empty(3), np.empty((5, 6)), np.empty((3, 7))
    pts, frc, z6 = rT[None, :].copy(), F[None, :].copy(), np.zeros(6)
    add("hull terms (3 thrusters)", lambda: rv.hull_terms(hm, t, xm[:16], inp),
        lambda: vk.hull_terms(hp, hc, tp, xm, u, z6, pts, frc, f6, md, parts, thr))
    # vehicle alone
    z3 = np.zeros((0, 3))
    hv = rv.RovModel(s.hull.rov)
    hpv, hcv, tpv = vk.pack_hull(hv)
    xv = xm[:16].copy()
    dxv = np.empty(16)
    inpv = rv.RovInputs(u=u)
    add("vehicle rhs (rov.rhs)", lambda: rv.rhs(hv, t, xv, inpv),
        lambda: vk.vehicle_rhs(hpv, hcv, tpv, xv, u, z6, z3, z3, dxv, f6, parts, thr))
    # platform: M_fb and h_fb
    chain = s.rmp.chain
    R = rs.fr.quat_to_matrix(x[L.quat])
    q, qd, nu = x[L.q], x[L.qd], x[L.nu]
    g = np.array([0.0, 0.0, s.gravity])
    Z66 = np.zeros((6, 6))
    M9, h9 = np.empty((9, 9)), np.empty(9)
    ftw = dk.work_buffer(3)
    IB = s.hull.rov.M
    add("M_fb + h_fb (CRBA + RNEA)",
        lambda: (floating_mass_matrix(chain, q, IB),
                 floating_bias(chain, q, qd, nu, Z66, gravity=g, base_rotation=R,
                               gravity_on_base=False)),
        lambda: dk.floating_terms(pk.chain, q, qd, nu, IB, Z66, R, g, M9, h9, ftw))
    qdd, nud = np.array([0.1, -0.2, 0.3]), rng.normal(size=6)
    tau3, w6 = np.empty(3), np.empty(6)
    add("RNEA (tau + base wrench)",
        lambda: rnea(chain, q, qd, qdd, base_twist=nu, base_accel=nud, gravity=g,
                     base_rotation=R),
        lambda: dk.rnea(pk.chain, q, qd, qdd, nu, nud, R, g, tau3, w6))
    # stick-slip solve (joint 3 in its stick band)
    dk.floating_terms(pk.chain, q, qd, nu, IB, Z66, R, g, M9, h9, ftw)
    M = M9.copy()
    f9 = rng.normal(size=9) * 10.0
    v9 = np.concatenate([nu, qd])
    fz = tuple(d.friction for d in s.rmp.drives)
    fzp = dk.pack_frictions(fz)
    jidx = np.arange(6, 9)
    locked = np.zeros(0, np.int64)
    a9, tf3, st3, lam0 = np.empty(9), np.empty(3), np.empty(3, bool), np.empty(0)
    ssw = np.empty(dk.solve_work_size(9, 3, 0))
    add("stick-slip solve (9 + 1)",
        lambda: stick_slip_accelerations(M, f9, v9, jidx, fz, ()),
        lambda: dk.stick_slip_solve(M, f9, v9, jidx, fzp, locked, np.zeros(0), True, a9, tf3,
                                    st3, lam0, ssw))
    # the coupled right-hand side (one RK4 stage, held voltage)
    dx, aux = np.empty(nm), np.empty(30)
    add("coupled rhs (evaluate)", lambda: rs.evaluate(s, t, x, cmd, voltage=V, tether_force=TF),
        lambda: ck.coupled_rhs(*pk.rhs_args, xm, u, qref, V, False, F, Mend, T0, True, dx,
                               aux))
    Vc = V.copy()
    add("coupled rhs + controller",
        lambda: rs.evaluate(s, t, x, cmd, tether_force=TF),
        lambda: ck.coupled_rhs(*pk.rhs_args, xm, u, qref, Vc, True, F, Mend, T0, True, dx,
                               aux))

    print(f"\nper-call CPU medians [us], {a.number} calls x 7 repeats (kernels called from "
          "Python: ~0.3-1 us of it is numba's dispatch)")
    print(f"{'block':28s} {'reference':>10s} {'kernel':>9s} {'ref/kernel':>11s}")
    for name, tr, tk in rows:
        print(f"{name:28s} {tr * 1e6:10.2f} {tk * 1e6:9.2f} {tr / tk:11.1f}")

    # whole runs
    D = a.duration
    print("\nwhole runs, real-time factor = simulated s / CPU s (compiled loop: median of 3, "
          "after a warm-up call)")
    print(f"{'case, path':52s} {'sim [s]':>8s} {'CPU [s]':>8s} {'x real time':>12s}")

    def timed(fn):
        c = time.process_time()
        out = fn()
        return time.process_time() - c, out

    def compiled(sys_, x0_, H, wsub):
        ck.simulate_multirate(sys_, x0_, cmd, 2 * H, dt_out=H, macro_step=H,
                              winch_subcycle=wsub)
        outs = [timed(lambda: ck.simulate_multirate(sys_, x0_, cmd, D, dt_out=3 * H,
                                                    macro_step=H, winch_subcycle=wsub))
                for _ in range(3)]
        cpu = statistics.median(o[0] for o in outs)
        return cpu, outs[0][1]

    def row(label, sim, cpu):
        print(f"{label:52s} {sim:8.1f} {cpu:8.2f} {sim / cpu:12.1f}")

    kw = dict(method="multirate")
    Dr = min(D, 5.0)
    cpu, _ = timed(lambda: rs.simulate(s, x0, cmd, Dr, dt_out=0.03, macro_step=0.01,
                                       implementation="reference", **kw))
    row("case 2, 10 ms, rov_system reference", Dr, cpu)
    cpu, fast = timed(lambda: rs.simulate(s, x0, cmd, D, dt_out=0.03, macro_step=0.01,
                                          implementation="fast", **kw))
    row("case 2, 10 ms, run loop + compiled plant (default)", D, cpu)
    cpu, (tc, Xc, _, _) = compiled(s, x0, 0.01, False)
    row("case 2, 10 ms, compiled loop (coupled_kernels)", D, cpu)
    dm = np.max(np.abs(Xc[:, :nm] - fast.x[:, :nm]))
    dt_ = np.max(np.abs(Xc[:, nm:] - fast.x[:, nm:]))
    print(f"    max |compiled loop - run loop| over the run: mech state {dm:.2e}, "
          f"tether {dt_:.2e}")
    cpu, fast15 = timed(lambda: rs.simulate(s, x0, cmd, D, dt_out=0.045, macro_step=0.015,
                                            implementation="fast", winch_subcycle=True, **kw))
    row("case 2, 15 ms, winch sub-cycled, run loop + compiled plant", D, cpu)
    cpu, (_, X15, _, _) = compiled(s, x0, 0.015, True)
    row("case 2, 15 ms, winch sub-cycled, compiled loop", D, cpu)
    d15 = np.max(np.abs(X15[:, :nm] - fast15.x[:, :nm]))
    print(f"    max |compiled loop - run loop| over the run: mech state {d15:.2e}")
    s1 = rs.paper000_system(lock_roll_trim=True)
    x1 = rs.initial_state(s1, position=[0.0, 0.0, 50.0])
    cpu, _ = timed(lambda: rs.simulate(s1, x1, cmd, D, dt_out=0.03, macro_step=0.01,
                                       implementation="fast", **kw))
    row("case 1 (locks, no tether), 10 ms, run loop + compiled plant", D, cpu)
    cpu, _ = compiled(s1, x1, 0.01, False)
    row("case 1 (locks, no tether), 10 ms, compiled loop", D, cpu)
    if a.compile:
        compile_times()


if __name__ == "__main__":
    main()
