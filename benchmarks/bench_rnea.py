"""Benchmark: inverse dynamics of a 6-joint arm on a moving base, 30 s at 1 kHz.

Same inputs, one process:

* ours: ``seamanip.dynamics.rnea.rnea`` -- one call for all 30 001 samples. The headline
  is its default path, which for this many samples (``COMPILED_MIN_SAMPLES`` and more) is
  the compiled kernel ``dynamics.kernels.rnea_batch`` (a numba loop over the samples in
  z-axis joint frames); the vectorised numpy recursion (``implementation="numpy"``, the
  reference) is timed beside it;
* Pinocchio 4: ``pin.rnea`` looped from Python over the samples, free-flyer root joint
  (zero base inertia) carrying the prescribed base pose, twist and acceleration;
* Robotics Toolbox (``roboticstoolbox-python``) ``DHRobot.rne`` over the whole trajectory:
  it has no moving base, so it is compared on the fixed-base sub-problem (base at rest,
  gravity in base axes), against ours on the same sub-problem.

The arm is a PUMA 560-like standard-DH chain (Corke's ``Puma560`` kinematics, rounded
masses and inertias); the base follows a ship-like 6-DoF motion (periods 6-14 s). Results
are checked against each other before timing. Median of ``--repeats`` runs (default 7);
``OPENBLAS_NUM_THREADS=1`` is set before numpy is imported so that one BLAS thread is used,
as Pinocchio uses one core.

Run: ``python benchmarks/bench_rnea.py``
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

from seamanip import frames as fr  # noqa: E402
from seamanip.dynamics.model import dh_chain, make_link  # noqa: E402
from seamanip.dynamics.rnea import COMPILED_MIN_SAMPLES, base_motion_from_world, rnea  # noqa: E402

# PUMA 560 standard DH (Corke, Robotics Toolbox Puma560): (a, alpha, d, theta)
ROWS = [
    (0.0, np.pi / 2, 0.6718, 0.0),
    (0.4318, 0.0, 0.0, 0.0),
    (0.0203, -np.pi / 2, 0.15005, 0.0),
    (0.0, np.pi / 2, 0.4318, 0.0),
    (0.0, -np.pi / 2, 0.0, 0.0),
    (0.0, 0.0, 0.0, 0.0),
]
# masses [kg], COMs [m], principal inertias [kg m^2] (after Armstrong et al. 1986, rounded;
# link 3's I_zz raised from 0.0125 to 0.025 so that the triangle inequality holds)
MASS = [20.0, 17.4, 4.8, 0.82, 0.34, 0.09]
COM = [(0, 0, 0), (-0.3638, 0.006, 0.2275), (-0.0203, -0.0141, 0.070),
       (0, 0.019, 0), (0, 0, 0), (0, 0, 0.032)]
INERT = [(0.35, 0.35, 0.35), (0.13, 0.524, 0.539), (0.066, 0.086, 0.025),
         (1.8e-3, 1.3e-3, 1.8e-3), (0.3e-3, 0.4e-3, 0.3e-3), (0.15e-3, 0.15e-3, 0.04e-3)]


def build_chain():
    """The benchmark arm."""
    links = [make_link(m, c, ixx=i[0], iyy=i[1], izz=i[2]) for m, c, i in zip(MASS, COM, INERT,
                                                                             strict=True)]
    return dh_chain(ROWS, links, "standard", name="puma560-like")


def trajectory(T: int):
    """Joint trajectory and ship-like base motion sampled at 1 kHz."""
    t = np.linspace(0.0, 30.0, T)
    w = 2 * np.pi / np.array([7.0, 9.0, 11.0, 5.0, 6.0, 8.0])
    amp = np.array([1.0, 0.6, 0.8, 1.2, 0.9, 1.5])
    ph = np.arange(6)
    q = amp * np.sin(w * t[:, None] + ph)
    qd = amp * w * np.cos(w * t[:, None] + ph)
    qdd = -amp * w**2 * np.sin(w * t[:, None] + ph)
    # base: surge/sway/heave, roll/pitch/yaw sinusoids (ship in waves)
    wb = 2 * np.pi / np.array([12.0, 14.0, 9.0, 10.0, 8.0, 13.0])
    ab = np.array([0.5, 0.4, 1.0, 0.12, 0.06, 0.05])
    pos = ab[:3] * np.sin(wb[:3] * t[:, None])
    vel = ab[:3] * wb[:3] * np.cos(wb[:3] * t[:, None])
    acc = -ab[:3] * wb[:3] ** 2 * np.sin(wb[:3] * t[:, None])
    rpy = ab[3:] * np.sin(wb[3:] * t[:, None])
    drpy = ab[3:] * wb[3:] * np.cos(wb[3:] * t[:, None])
    ddrpy = -ab[3:] * wb[3:] ** 2 * np.sin(wb[3:] * t[:, None])
    bm = base_motion_from_world(rpy, vel, drpy, acc, ddrpy)
    return t, q, qd, qdd, pos, bm


def pinocchio_model(chain):
    """Free-flyer Pinocchio model of the chain (standard DH, revolute z joints)."""
    import pinocchio as pin

    model = pin.Model()
    ff = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "base")
    parent, prev = ff, pin.SE3.Identity()
    for i, (j, lk) in enumerate(zip(chain.joints, chain.links, strict=True)):
        # standard DH: Rz(theta + q) Tz(d) Tx(a) Rx(alpha)
        post = pin.SE3(fr.rot_x(j.alpha), np.array([j.a, 0.0, 0.0]))
        post = pin.SE3(np.eye(3), np.array([0.0, 0.0, j.d])) * post
        jid = model.addJoint(parent, pin.JointModelRZ(), prev, f"j{i + 1}")
        model.appendBodyToJoint(jid, post.act(pin.Inertia(lk.mass, lk.com, lk.inertia)),
                                pin.SE3.Identity())
        parent, prev = jid, post
    return model


def median_time(fn, repeats: int) -> float:
    """Median CPU time of ``fn()`` over ``repeats`` runs [s] (one thread: the fair measure
    on a shared machine)."""
    ts = []
    for _ in range(repeats):
        t0 = time.process_time()
        fn()
        ts.append(time.process_time() - t0)
    return float(np.median(ts))


#: headline ratio of the last ``main()`` (read by ``benchmarks/run_all.py``)
RESULT: dict[str, float] = {}


def main() -> None:
    """Run the benchmark and print medians and ratios."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    args = ap.parse_args()
    # the peers are optional extras: say what is missing before any work is done
    try:
        import pinocchio as pin
    except ImportError:
        raise SystemExit("bench_rnea.py: Pinocchio is not installed; install the test extra "
                         "first: python -m pip install -e \".[test]\"") from None
    try:
        import roboticstoolbox as rtb
    except ImportError:
        rtb = None
        print("bench_rnea.py: Robotics Toolbox not installed, the fixed-base comparison is "
              "skipped (install the bench extra: python -m pip install -e \".[bench]\")",
              flush=True)

    chain = build_chain()
    T = 30001
    t, q, qd, qdd, pos, bm = trajectory(T)
    g = np.array([0.0, 0.0, 9.81])  # NED

    # the default path ("auto"): the compiled kernel from COMPILED_MIN_SAMPLES samples on
    path = "compiled kernel" if T >= COMPILED_MIN_SAMPLES else "vectorised numpy"

    def ours():
        return rnea(chain, q, qd, qdd, base_twist=bm.twist, base_accel=bm.accel, gravity=g,
                    base_rotation=bm.rotation)

    def ours_numpy():  # the reference: the recursion vectorised over the samples
        return rnea(chain, q, qd, qdd, base_twist=bm.twist, base_accel=bm.accel, gravity=g,
                    base_rotation=bm.rotation, implementation="numpy")

    model = pinocchio_model(chain)
    data = model.createData()
    model.gravity = pin.Motion(np.r_[g, 0.0, 0.0, 0.0])
    quat = fr.matrix_to_quat(bm.rotation)  # w, x, y, z
    Qp = np.ascontiguousarray(np.c_[pos, quat[:, 1:], quat[:, :1], q])
    Vp = np.ascontiguousarray(np.c_[bm.twist, qd])
    Ap = np.ascontiguousarray(np.c_[bm.accel, qdd])
    out = np.empty((T, 12))

    def pin_loop():
        for k in range(T):
            out[k] = pin.rnea(model, data, Qp[k], Vp[k], Ap[k])
        return out

    # correctness first (the first default call compiles or loads numba's cache, untimed)
    ref = pin_loop().copy()

    def errors(res):
        err_tau = np.max(np.abs(res.tau - ref[:, 6:])) / np.max(np.abs(ref[:, 6:]))
        err_w = np.max(np.abs(res.base_wrench + ref[:, :6])) / np.max(np.abs(ref[:, :6]))
        return err_tau, err_w

    err_tau, err_w = errors(ours())
    err_tau_np, err_w_np = errors(ours_numpy())

    t_ours = median_time(ours, args.repeats)
    t_np = median_time(ours_numpy, args.repeats)
    t_pin = median_time(pin_loop, max(5, args.repeats // 2 + 1))

    print(f"inverse dynamics, 6-joint arm, {T} samples (30 s at 1 kHz), one process")
    print(f"agreement with Pinocchio (relative): ours ({path}) tau {err_tau:.1e}, base "
          f"wrench {err_w:.1e}; vectorised numpy tau {err_tau_np:.1e}, {err_w_np:.1e}")
    print("moving base (6-DoF twist + acceleration + attitude + gravity):")
    for label, tm in ((f"ours, default ({path})", t_ours),
                      ("ours, vectorised numpy (reference)", t_np), ("Pinocchio rnea loop", t_pin)):
        print(f"  {label:36s} median {tm * 1e3:8.1f} ms")
    print(f"  headline: pinocchio/ours ({path}) = {t_pin / t_ours:5.2f}   "
          f"(vectorised numpy: {t_pin / t_np:5.2f})")
    RESULT["rnea_pinocchio_over_ours"] = t_pin / t_ours
    if rtb is None:
        return

    # Robotics Toolbox: fixed base only
    links = [rtb.RevoluteDH(d=j.d, a=j.a, alpha=j.alpha, offset=j.theta, m=lk.mass,
                            r=lk.com, I=lk.inertia, Jm=0.0, B=0.0, Tc=[0.0, 0.0], G=1.0)
             for j, lk in zip(chain.joints, chain.links, strict=True)]
    robot = rtb.DHRobot(links, name="puma560-like")
    g_rtb = g  # RTB takes the gravity vector itself (in base axes)

    def rtb_rne():
        return robot.rne(q, qd, qdd, gravity=g_rtb)

    def ours_fixed():
        return rnea(chain, q, qd, qdd, gravity_base=g)

    tau_rtb = np.asarray(rtb_rne())
    tau_fix = ours_fixed().tau
    err_rtb = np.max(np.abs(tau_rtb - tau_fix)) / np.max(np.abs(tau_fix))
    t_rtb = median_time(rtb_rne, max(5, args.repeats // 2 + 1))
    t_fix = median_time(ours_fixed, args.repeats)

    print(f"agreement: ours vs RTB (fixed base) tau {err_rtb:.1e}")
    print("fixed base (RTB has no moving base):")
    print(f"  ours ({path})  median {t_fix * 1e3:8.1f} ms")
    print(f"  RTB DHRobot.rne       median {t_rtb * 1e3:8.1f} ms   rtb/ours = {t_rtb / t_fix:5.2f}")


if __name__ == "__main__":
    main()
