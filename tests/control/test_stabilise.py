"""Camera stabilisation on assembled paper-000 system (hull + platform + camera).

Checks: the platform's inverse kinematics against its forward kinematics; the look-at
attitude; the closed loop with the hull free and disturbed (no tether here, to stay in the
time budget: the thrusters are driven with oscillating signals that roll, heave and yaw
the hull; the tethered case is the scenario ``rov_camera_stabilised.toml``) — camera
attitude error RMS at least 10x smaller than with the platform locked; pointing at a world
target; the scenario kind end to end on a short run.
"""

from __future__ import annotations

import numpy as np
import pytest

from seamanip import frames as fr
from seamanip.control.interface import FunctionController
from seamanip.control.sensors import Sensor
from seamanip.control.stabilise import (
    CameraStabiliser,
    look_at_rotation,
    platform_ik,
    rotation_error,
    simulate_rov_system,
)
from seamanip.kinematics.chain import forward_kinematics
from seamanip.systems import rov_system as rs


@pytest.fixture(scope="module")
def system():
    return rs.paper000_system(tether=False, lock_roll_trim=False)


def test_platform_ik_inverts_forward_kinematics(system):
    rng = np.random.default_rng(3)
    chain = system.rmp.chain
    for _ in range(20):
        q_true = rng.uniform([-np.pi, -0.8, -0.8], [np.pi, 0.8, 0.8])
        R = forward_kinematics(chain, q_true).tool[:3, :3]
        q, ok = platform_ik(chain, R, q_true + rng.normal(0, 0.2, 3))
        assert ok
        assert np.linalg.norm(rotation_error(R, forward_kinematics(chain, q).tool[:3, :3])) \
            < 1e-12
        assert np.allclose(np.angle(np.exp(1j * (q - q_true))), 0, atol=1e-9)


def test_rotation_error_and_look_at():
    R = fr.rpy_to_matrix([0.1, -0.2, 0.3])
    e = np.array([0.01, -0.02, 0.015])
    assert np.allclose(rotation_error(fr.axis_angle_matrix(e, np.linalg.norm(e)) @ R, R), e,
                       atol=1e-15)
    # accurate at tiny angles (arccos would lose 8 digits) and near pi (axis from the
    # symmetric part)
    ax = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    for ang in (1e-10, 1e-5, 2.0, np.pi - 1e-4, np.pi - 1e-9):
        v = rotation_error(fr.axis_angle_matrix(ax, ang), np.eye(3))
        assert np.allclose(v, ax * ang, rtol=1e-9, atol=1e-15)
    Rl = look_at_rotation([0, 0, 10.0], [10.0, 0, 20.0])
    assert np.allclose(Rl[:, 0], np.array([1, 0, 1]) / np.sqrt(2))  # optical axis at target
    assert Rl[2, 1] < 0 and abs(Rl[:, 1] @ Rl[:, 0]) < 1e-15  # camera Y up, orthogonal
    assert fr.is_rotation(Rl)
    with pytest.raises(ValueError, match="parallel"):
        look_at_rotation([0, 0, 0], [0, 0, 5.0])


def _excite(t, m):
    # the hull is disturbed by oscillating thruster signals (roll and heave from the
    # off-centre vertical EMD, yaw from the differential)
    s = 0.06 * np.sin(0.9 * t)
    return {"u": np.array([0.15 + s, -0.15 + s, 0.6 * np.sin(1.7 * t)])}


SENSORS = [Sensor("hull_quat", noise_std=5e-4), Sensor("hull_rate", noise_std=2e-3),
           Sensor("q", resolution=2 * np.pi / 2**14), Sensor("qd", noise_std=2e-3),
           Sensor("camera_position")]


def _run(system, stab, T=4.0):
    x0 = rs.initial_state(system, position=[0.0, 0.0, 30.0])
    return simulate_rov_system(system, x0, [FunctionController(_excite, 10.0, "excite"), stab],
                               T, SENSORS, macro_step=0.01, dt_out=0.05, seed=2)


def _errors(res, R_target):
    Rc = fr.quat_to_matrix(res.outputs["camera_quat"])
    return np.linalg.norm(rotation_error(Rc, np.broadcast_to(R_target, Rc.shape)), axis=1)


def test_hold_attitude_10x_better_than_locked(system):
    locked = _run(system, CameraStabiliser(system, lock=True))
    stab = _run(system, CameraStabiliser(system))
    R0 = fr.quat_to_matrix(locked.outputs["camera_quat"][0])
    e_l, e_s = _errors(locked, R0), _errors(stab, R0)
    hull = np.rad2deg(np.ptp(np.unwrap(stab.outputs["hull_rpy"], axis=0), axis=0))
    assert hull[0] > 5.0 and hull[2] > 5.0  # the hull really rolls and yaws (deg)
    rms_l, rms_s = np.sqrt(np.mean(e_l**2)), np.sqrt(np.mean(e_s**2))
    assert rms_l / rms_s > 10.0  # measured 286 (36 deg vs 0.13 deg RMS)
    # the joints did the work: q1 (about the hull's vertical) turns against the yaw
    q = stab.outputs["q"]
    rpy = np.unwrap(stab.outputs["hull_rpy"], axis=0)
    assert np.corrcoef(q[:, 0], rpy[:, 2] - rpy[0, 2])[0, 1] < -0.95


def test_point_at_world_target(system):
    target = np.array([20.0, 5.0, 35.0])
    stab = _run(system, CameraStabiliser(system, mode="point", target_point=target), T=3.0)
    Rc = fr.quat_to_matrix(stab.outputs["camera_quat"])
    los = target - stab.outputs["camera_position"]
    los /= np.linalg.norm(los, axis=1)[:, None]
    ang = np.arccos(np.clip(np.einsum("ni,ni->n", Rc[:, :, 0], los), -1, 1))
    # from q = 0 (looking ahead) it slews onto the target, then tracks it
    assert np.rad2deg(ang[0]) > 10.0
    assert np.rad2deg(ang[stab.t > 1.5]).max() < 0.5


def test_kind_runs_end_to_end_without_tether():
    from seamanip.scenarios.base import RunContext
    from seamanip.scenarios.kinds import rov_camera_stabilised as k

    cfg = k.Config(tether=k.Tether(enabled=False), initial=k.Initial(position_ned_m=(0, 0, 30)),
                   simulation=k.Simulation(duration_s=2.0))
    r = k.run(cfg, RunContext())
    s = r.summary
    assert set(r.figures) == {"stabilisation"}
    assert s["rms_ratio_locked_over_stabilised"] == pytest.approx(
        s["locked"]["camera_error_rms_deg"] / s["stabilised"]["camera_error_rms_deg"])
    assert "camera_error_angle_locked" in r.dataset and r.dataset["time"].size == 21
    with pytest.raises(ValueError, match="macro"):
        k.Config(simulation=k.Simulation(step_s=0.02))
