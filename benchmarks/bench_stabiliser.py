"""Benchmark: one camera-stabiliser sample, numpy reference vs compiled kernel.

``seamanip.control.stabilise.CameraStabiliser`` (paper 000's rotary platform, 50 Hz in the
ship -> ROV chain and in ``rov_camera_stabilised``) with ``implementation="reference"``
(numpy: ``platform_ik``'s Newton iterations on ``forward_kinematics`` / ``jacobian``, the
rate feed-forward, ``look_at_rotation``, ``rnea``) and ``"fast"`` (one numba call,
``seamanip.control.kernels.stabiliser_step``), on the same sequence of measurements: a hull
turning by small random steps (and a few larger jumps), encoder angles near the last
demand, noisy rates; modes hold, point and locked. Each call is timed alone
(CPU time of the process); the printout is the median per call, the ratio, and the largest
difference between the two implementations' outputs over the sequence. For scale: the
other controllers of the ship -> ROV chain (its station-keeping autopilot, 10 Hz, and the
winch speed controller, 100 Hz) timed the same way.

Run: ``python benchmarks/bench_stabiliser.py [--samples N] [--repeats R]``
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from seamanip import frames as fr
from seamanip.control.stabilise import CameraStabiliser
from seamanip.systems import rov_system as rs

RESULT: dict[str, float] = {}


def measurements(n: int, seed: int = 0) -> list[dict[str, np.ndarray]]:
    """A sequence of stabiliser inputs: a slowly turning hull, joints near the demand."""
    rng = np.random.default_rng(seed)
    R = fr.rpy_to_matrix((0.05, -0.03, 0.2))
    q = np.array([0.1, 0.05, -0.03])
    cam = np.array([1.0, 2.0, 30.0])
    out = []
    for k in range(n):
        ang = rng.normal(0.0, 0.5 if k % 50 == 49 else 0.02)
        R = fr.axis_angle_matrix(rng.normal(size=3), ang) @ R
        q = q + rng.normal(0.0, 0.01, 3)
        cam = cam + rng.normal(0.0, 0.02, 3)
        out.append({"hull_quat": fr.matrix_to_quat(R), "hull_rate": rng.normal(0.0, 0.1, 3),
                    "q": q.copy(), "qd": rng.normal(0.0, 0.05, 3),
                    "camera_position": cam.copy()})
    return out


def per_call(ctrl, ms, repeats: int, dt: float) -> tuple[float, float, list]:
    """Median CPU and wall seconds per ``step`` over ``repeats`` passes of ``ms``.

    CPU time of the process (``time.process_time``) is what other jobs on a shared machine
    inflate least; the wall clock is given beside it. Returns also the last pass's outputs.
    """
    cpu, wall, outs = [], [], []
    for _ in range(repeats):
        ctrl.reset()
        outs = []
        for k, m in enumerate(ms):
            w = time.perf_counter()
            c = time.process_time()
            o = ctrl.step(k * dt, m)
            cpu.append(time.process_time() - c)
            wall.append(time.perf_counter() - w)
            outs.append(o)
    return statistics.median(cpu), statistics.median(wall), outs


def stabiliser(samples: int, repeats: int) -> None:
    system = rs.paper000_system(tether=False, lock_roll_trim=False)
    ms = measurements(samples)
    cases = {"hold": {}, "point": {"mode": "point", "target_point": (20.0, 5.0, 35.0)},
             "locked": {"lock": True}}
    for name, kw in cases.items():
        ref = CameraStabiliser(system, implementation="reference", **kw)
        fast = CameraStabiliser(system, implementation="fast", **kw)  # loads the kernel
        per_call(fast, ms[:5], 1, 0.02)  # first calls outside the timing
        t_ref, w_ref, o_ref = per_call(ref, ms, max(1, repeats // 5), 0.02)
        t_fast, w_fast, o_fast = per_call(fast, ms, repeats, 0.02)
        diff = max(float(np.abs(np.asarray(a[k]) - b[k]).max())
                   for a, b in zip(o_fast, o_ref, strict=True) for k in b)
        ratio = t_ref / t_fast
        RESULT[f"stabiliser_{name}_reference_over_fast"] = ratio
        print(f"stabiliser {name:6s}: reference {t_ref * 1e6:8.1f} us/call CPU "
              f"({w_ref * 1e6:.1f} wall), fast {t_fast * 1e6:6.1f} us/call CPU "
              f"({w_fast * 1e6:.1f} wall), ratio {ratio:6.1f}; max |diff| {diff:.1e} "
              f"(IK failures {ref.n_ik_failures} / {fast.n_ik_failures})")


def other_controllers(repeats: int) -> None:
    from seamanip.actuators.winch import Winch
    from seamanip.control import autopilots as ap
    from seamanip.control.heave_compensation import ActiveHeaveCompensation, WinchSpeedController
    from seamanip.systems.rmp import paper000_rmp

    veh = rs.paper000_vehicle_with_rmp(paper000_rmp(), rho=1025.0)
    Md = veh.M.diagonal()
    w = 0.8
    # the ship_rov kind's station-keeping loops: along-heading position, depth, heading
    loops = [ap.AxisLoop("north", 1.0, ap.pid_from_poles(Md[0], w), ref_omega=w / 2,
                         mass=Md[0]),
             ap.AxisLoop("down", 30.0, ap.pid_from_poles(Md[2], w), ref_omega=w / 2,
                         mass=Md[2]),
             ap.AxisLoop("heading", 0.3, ap.pid_from_poles(Md[5], w), ref_omega=w / 2,
                         mass=Md[5])]
    pilot = ap.Autopilot(veh, 1025.0, loops, ("surge", "heave", "yaw"), rate_hz=10.0,
                         tau_bias={"surge": 1.0, "heave": -20.0, "yaw": 0.1})
    rng = np.random.default_rng(1)
    ms = [{"position_ned": np.array([1.0, 0.0, 30.0]) + rng.normal(0, 0.2, 3),
           "rpy": np.array([0.0, 0.0, 0.3]) + rng.normal(0, 0.05, 3)} for _ in range(200)]
    t_ap, w_ap, _ = per_call(pilot, ms, repeats, 0.1)
    winch = WinchSpeedController(Winch(), ActiveHeaveCompensation(sample_time=0.01), 100.0,
                                 payout_speed=0.2, final_length=120.0)
    mw = [{"tip_velocity_z": np.array([v]), "winch_length": np.array([100.0 + 0.1 * v])}
          for v in rng.normal(0.0, 0.5, 200)]
    t_w, w_w, _ = per_call(winch, mw, repeats, 0.01)
    RESULT["autopilot_us"], RESULT["winch_us"] = t_ap * 1e6, t_w * 1e6
    print(f"station-keeping autopilot (3 loops, 10 Hz): {t_ap * 1e6:.1f} us/call CPU "
          f"({w_ap * 1e6:.1f} wall); winch speed controller (100 Hz): {t_w * 1e6:.1f} us/call "
          f"CPU ({w_w * 1e6:.1f} wall)")


def main() -> None:
    ap_ = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap_.add_argument("--samples", type=int, default=500, help="samples per pass")
    ap_.add_argument("--repeats", type=int, default=10, help="passes of the fast path")
    a = ap_.parse_args()
    stabiliser(a.samples, a.repeats)
    other_controllers(a.repeats)


if __name__ == "__main__":
    main()
