"""The compiled camera-stabiliser sample against its numpy reference.

:mod:`seamanip.control.kernels` repeats :meth:`CameraStabiliser.step` (reference
implementation) in one numba call. Checked here piece by piece against the reference
functions (rotation error with its tiny-angle and near-pi branches, tool rotation and
angular Jacobian against :mod:`seamanip.kinematics.chain` on paper 000's platform and on a
random chain with a prismatic joint and base/tool transforms, the inverse kinematics and its
convergence flag), then whole samples: sequences of random hull attitudes and joint states
in hold and point modes, the locked baseline, gravity on and off, feed-forwards off, with the
IK warm start carried across samples and the IK failure count compared; finally the samples
the kernel hands back to the reference (errors, non-finite readings).
"""

from __future__ import annotations

import dataclasses
import zlib

import numpy as np
import pytest

from seamanip import frames as fr
from seamanip.control import kernels as ck
from seamanip.control.stabilise import CameraStabiliser, platform_ik, rotation_error
from seamanip.dynamics.kernels import pack_chain
from seamanip.kinematics.chain import forward_kinematics, jacobian
from seamanip.multibody.model import dh_chain, make_link
from seamanip.systems import rov_system as rs


@pytest.fixture(scope="module")
def system():
    return rs.paper000_system(tether=False, lock_roll_trim=False)


def _random_rotation(rng):
    q = rng.normal(size=4)
    return fr.quat_to_matrix(q / np.linalg.norm(q))


def _tool_R(chain):
    return np.ascontiguousarray(np.asarray(chain.tool, float)[:3, :3])


def test_rotation_error_kernel_matches_reference_including_near_pi():
    rng = np.random.default_rng(0)
    e = np.empty(3)
    ax = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    cases = [(_random_rotation(rng), _random_rotation(rng)) for _ in range(200)]
    R0 = _random_rotation(rng)
    for ang in (0.0, 1e-12, 1e-6, 0.5, 3.0, np.pi - 1e-4, np.pi - 1e-7, np.pi - 1e-10, np.pi):
        for a in (ax, -ax, np.array([1.0, 0, 0]), np.array([0, 0, 1.0])):
            cases.append((fr.axis_angle_matrix(a, ang) @ R0, R0))
    n_pi = 0
    for Ra, Rb in cases:
        ref = rotation_error(Ra, Rb)
        ck.rotation_error3(np.ascontiguousarray(Ra), np.ascontiguousarray(Rb), e)
        n_pi += np.linalg.norm(ref) > 3.0
        assert np.abs(e - ref).max() <= 1e-12, (ref, e)
    assert n_pi >= 20  # the near-pi branch was exercised


def _random_chain(rng):
    rows = [(rng.uniform(-0.5, 0.5), rng.uniform(-np.pi, np.pi), rng.uniform(-0.5, 0.5),
             rng.uniform(-np.pi, np.pi)) for _ in range(3)]
    links = [make_link(rng.uniform(1, 3), rng.uniform(-0.1, 0.1, 3), ixx=0.1, iyy=0.2,
                       izz=0.15) for _ in range(3)]
    base = fr.homogeneous(_random_rotation(rng), rng.normal(size=3))
    tool = fr.homogeneous(_random_rotation(rng), rng.normal(size=3))
    return dh_chain(rows, links, "standard", ["revolute", "prismatic", "revolute"], base=base,
                    tool=tool, name="random")


def test_tool_rotation_and_angular_jacobian_match_kinematics(system):
    rng = np.random.default_rng(1)
    for chain in (system.rmp.chain, _random_chain(rng)):
        cp = pack_chain(chain)
        Rl, Rt, Jw = np.empty((3, 3, 3)), np.empty((3, 3)), np.empty((3, 3))
        for _ in range(50):
            q = rng.uniform(-np.pi, np.pi, 3)
            ck.tool_rotation(cp, _tool_R(chain), q, Rl, Rt)
            ck.angular_jacobian(cp, Rl, Jw)
            fk = forward_kinematics(chain, q)
            assert np.abs(Rl - fk.links[:, :3, :3]).max() < 1e-14
            assert np.abs(Rt - fk.tool[:3, :3]).max() < 1e-14
            assert np.abs(Jw - jacobian(chain, q, frame="tool")[3:]).max() < 1e-14


def test_platform_ik_kernel_matches_reference_and_its_failures(system):
    chain = system.rmp.chain
    cp, Rtool = pack_chain(chain), _tool_R(chain)
    rng = np.random.default_rng(2)
    q = np.empty(3)
    n_fail = 0
    for k in range(100):
        q_true = rng.uniform(-np.pi, np.pi, 3)
        if k % 4 == 0:  # near the gimbal singularity q_2 = 90 deg: slow convergence
            q_true[1] = np.pi / 2 + rng.normal(0.0, 1e-4)
        R = forward_kinematics(chain, q_true).tool[:3, :3]
        q0 = q_true + rng.normal(0.0, 1.0, 3)
        for iters in (20, 3):
            q_ref, ok_ref = platform_ik(chain, R, q0, iters=iters)
            ok = ck.platform_ik(cp, Rtool, np.ascontiguousarray(R), q0, iters, 1e-12, q)
            assert ok == ok_ref
            n_fail += not ok
            if ok:
                assert np.abs(q - q_ref).max() < 1e-12
            else:  # not converged (ill-conditioned near the singularity): same iterate
                assert np.abs(q - q_ref).max() < 1e-6
    assert n_fail > 10


def _measurements(rng, R_h, q, cam):
    quat = fr.matrix_to_quat(R_h) * rng.choice([-1.0, 1.0]) * rng.uniform(0.5, 2.0)
    return {"hull_quat": quat, "hull_rate": rng.normal(0.0, 0.2, 3), "q": q,
            "qd": rng.normal(0.0, 0.3, 3), "camera_position": cam}


CONFIGS = [
    {},
    {"mode": "point", "target_point": (20.0, 5.0, 35.0)},
    {"lock": True, "q_lock": (0.2, -0.1, 0.05)},
    {"rate_feedforward": False},
    {"torque_feedforward": False},
    {"mode": "point", "target_point": (-3.0, 8.0, 20.0), "kp": 120.0, "kd": 0.5},
    {"target_rotation": fr.rpy_to_matrix((0.1, -0.2, 1.0))},
]


@pytest.mark.parametrize("gravity", [True, False])
@pytest.mark.parametrize("cfg", CONFIGS)
def test_step_matches_reference(system, cfg, gravity):
    sysm = system if gravity else dataclasses.replace(system, gravity=0.0)
    fast = CameraStabiliser(sysm, **cfg)
    ref = CameraStabiliser(sysm, implementation="reference", **cfg)
    rng = np.random.default_rng(zlib.crc32(f"{cfg}{gravity}".encode()))
    worst = 0.0
    for trial in range(3):
        fast.reset()
        ref.reset()
        R_h = _random_rotation(rng) if trial else fr.rpy_to_matrix((0.1, -0.05, 0.3))
        q = rng.uniform(-0.5, 0.5, 3)
        cam = rng.normal(0.0, 2.0, 3) + (0.0, 0.0, 30.0)
        for k in range(25):
            # the hull turns by small random steps, with an occasional jump; the joints
            # follow roughly
            dR = fr.axis_angle_matrix(rng.normal(size=3), rng.normal(0.0, 0.05 if k % 7
                                                                      else 0.8))
            R_h = dR @ R_h
            m = _measurements(rng, R_h, q, cam)
            a, b = fast.step(0.02 * k, m), ref.step(0.02 * k, m)
            assert set(a) == set(b)
            for key in b:
                d = np.abs(np.asarray(a[key]) - b[key]).max()
                scale = max(1.0, np.abs(b[key]).max())
                assert d <= 1e-12 * scale, (key, k, d)
                worst = max(worst, d / scale)
            q = b["q_d"] + rng.normal(0.0, 0.02, 3)
            cam = cam + rng.normal(0.0, 0.05, 3)
        assert fast.n_ik_failures == ref.n_ik_failures
    assert worst < 1e-12


def test_ik_failure_count_matches(system):
    # hull attitudes that ask for q_2 near 90 deg (the gimbal singularity), from a far start
    chain = system.rmp.chain
    fast = CameraStabiliser(system, rate_feedforward=False)
    ref = CameraStabiliser(system, implementation="reference", rate_feedforward=False)
    fast.reset()
    ref.reset()
    rng = np.random.default_rng(5)
    R_d = fr.rpy_to_matrix((0.0, 0.0, 0.0))
    fast._st[ck.S_HAVE_RD] = 1.0
    fast._st[ck.S_RD:ck.S_RD + 9] = R_d.ravel()
    ref._Rd = R_d
    for _ in range(40):
        q_sing = np.array([rng.uniform(-3, 3), np.pi / 2 + rng.normal(0.0, 1e-5),
                           rng.uniform(-3, 3)])
        R_h = R_d @ forward_kinematics(chain, q_sing).tool[:3, :3].T
        m = _measurements(rng, R_h, rng.uniform(-1, 1, 3), np.zeros(3))
        fast.step(0.0, m)
        ref.step(0.0, m)
        # restart both from the same warm start (the failed iterates differ at 1e-9)
        fast._st[ck.S_HAVE_Q] = 0.0
        ref._qd_prev = None
    assert ref.n_ik_failures > 5
    assert fast.n_ik_failures == ref.n_ik_failures


def test_samples_it_cannot_compute_go_to_the_reference(system):
    m = {"hull_quat": np.array([1.0, 0, 0, 0]), "hull_rate": np.zeros(3), "q": np.zeros(3),
         "qd": np.zeros(3), "camera_position": np.array([0.0, 0.0, 30.0])}
    bad = [("point", "coincides", {}),
           ("point", "parallel", {"camera_position": np.array([0.0, 0.0, 40.0])}),
           ("point", "finite", {"camera_position": np.array([0.0, np.nan, 0.0])}),
           ("hold", "finite", {"q": np.array([0.0, np.nan, 0.0])}),
           # a zero quaternion: a NaN attitude, then NaN joint angles in the reference's IK
           ("hold", "finite", {"hull_quat": np.zeros(4)})]
    for mode, match, change in bad:
        kw = {"mode": mode, "target_point": (0.0, 0.0, 30.0)}
        fast = CameraStabiliser(system, **kw)
        ref = CameraStabiliser(system, implementation="reference", **kw)
        fast.reset()
        ref.reset()
        for c in (fast, ref):
            with pytest.raises(ValueError, match=match), np.errstate(invalid="ignore"):
                c.step(0.0, {**m, **change})
        # the next sample continues from the same state: equal results, or (the zero
        # quaternion left a NaN held target in both) the same error
        good = {**m, "camera_position": np.array([1.0, 2.0, 25.0])}
        if change.get("hull_quat") is not None:
            for c in (fast, ref):
                with pytest.raises(ValueError, match="finite"):
                    c.step(0.02, good)
        else:
            a, b = fast.step(0.02, good), ref.step(0.02, good)
            assert np.abs(a["V_joint"] - b["V_joint"]).max() < 1e-12


def test_fast_controller_copies_and_pickles(system):
    # a run can copy or ship its controllers (sweeps, run twice): the copy continues the
    # same sequence
    import copy
    import pickle

    rng = np.random.default_rng(8)
    a = CameraStabiliser(system, mode="point", target_point=(20.0, 5.0, 35.0))
    a.reset()
    ms = [_measurements(rng, _random_rotation(rng), rng.uniform(-0.3, 0.3, 3),
                        np.array([0.0, 1.0, 30.0])) for _ in range(4)]
    a.step(0.0, ms[0])
    copies = [copy.deepcopy(a), pickle.loads(pickle.dumps(a))]
    for m in ms[1:]:
        want = a.step(0.0, m)["V_joint"]
        for b in copies:
            assert np.array_equal(b.step(0.0, m)["V_joint"], want)


def test_gains_changed_before_a_reset_take_effect(system):
    rng = np.random.default_rng(9)
    fast = CameraStabiliser(system)
    ref = CameraStabiliser(system, implementation="reference")
    for c in (fast, ref):
        c.kp, c.kd, c.rate_feedforward = 120.0, 0.7, False
        c.reset()
    m = _measurements(rng, _random_rotation(rng), rng.uniform(-0.3, 0.3, 3), np.zeros(3))
    assert np.abs(fast.step(0.0, m)["V_joint"] - ref.step(0.0, m)["V_joint"]).max() < 1e-10


def test_implementation_is_checked(system):
    with pytest.raises(ValueError, match="implementation"):
        CameraStabiliser(system, implementation="numba")


def test_closed_loop_equals_reference(system):
    # 1 s of the hull disturbed by oscillating thruster signals, with noisy sensors
    from seamanip.control.interface import FunctionController
    from seamanip.control.sensors import Sensor
    from seamanip.control.stabilise import simulate_rov_system

    def excite(t, m):
        s = 0.06 * np.sin(0.9 * t)
        return {"u": np.array([0.15 + s, -0.15 + s, 0.6 * np.sin(1.7 * t)])}

    sensors = [Sensor("hull_quat", noise_std=5e-4), Sensor("hull_rate", noise_std=2e-3),
               Sensor("q", resolution=2 * np.pi / 2**14), Sensor("qd", noise_std=2e-3)]
    x0 = rs.initial_state(system, position=[0.0, 0.0, 30.0])
    runs = [simulate_rov_system(system, x0, [FunctionController(excite, 10.0, "excite"),
                                             CameraStabiliser(system, implementation=impl)],
                                1.0, sensors, macro_step=0.01, dt_out=0.05, seed=2)
            for impl in ("fast", "reference")]
    assert np.abs(runs[0].x - runs[1].x).max() < 1e-9
    assert np.abs(runs[0].commands["V_joint"] - runs[1].commands["V_joint"]).max() < 1e-9
    assert np.ptp(runs[1].commands["V_joint"]) > 1.0  # the controller did act
