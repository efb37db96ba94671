"""Autopilots on paper 000's vehicle and the BlueROV2 Heavy; allocation and thruster maps.

Stated bounds (issue 8): heading and depth steps on paper 000's vehicle settle within the
2 % band without overshoot beyond 5 % within the times below (with seeded sensor noise:
5 mm position, 0.11 deg attitude); a large
depth step saturates the vertical thruster (commanded u = -1 ... 1 reached, allocation
scaled) and still settles without overshoot beyond 10 %.
"""

from __future__ import annotations

import numpy as np
import pytest

from seamanip.actuators.thruster import thruster_steady_state
from seamanip.control.autopilots import (
    Allocator,
    Autopilot,
    AxisLoop,
    ThrusterMap,
    effective_allocation_matrix,
    paper000_autopilot_model,
    pid_from_poles,
    rov_plant,
    step_metrics,
)
from seamanip.control.interface import simulate_closed_loop
from seamanip.control.sensors import Sensor
from seamanip.hydro.current import Current
from seamanip.vehicles import rov as rv
from seamanip.vehicles.catalogue import bluerov2_heavy


def paper000_run(heading_deg, dz, t_end, current=None):
    model = paper000_autopilot_model()
    if current is not None:
        model = rv.RovModel(model.rov, rv.Environment(current=Current.uniform(current)),
                            locked_dofs=model.locked_dofs)
    M = model.rov.M.diagonal()
    loops = [AxisLoop("heading", np.deg2rad(heading_deg), pid_from_poles(M[5], 2.0, 1.0, 10.0),
                      ref_omega=1.5, mass=M[5]),
             AxisLoop("down", 10.0 + dz, pid_from_poles(M[2], 1.0, 1.0, 10.0), ref_omega=0.5,
                      mass=M[2])]
    if current is not None:
        loops.append(AxisLoop("north", 0.0, pid_from_poles(M[0], 1.0, 1.0, 5.0)))
    ap = Autopilot(model.rov, 1025.0, loops, ("surge", "heave", "yaw"), rate_hz=10.0)
    x0 = rv.initial_state(model, position=(0.0, 0.0, 10.0))
    sensors = [Sensor("position_ned", noise_std=0.005), Sensor("rpy", noise_std=0.002)]
    return simulate_closed_loop(rov_plant(model), x0, [ap], t_end, sensors, dt_out=0.1,
                                fixed_dt=0.02, seed=1)


@pytest.fixture(scope="module")
def small_steps():
    return paper000_run(30.0, 0.5, 30.0)


@pytest.fixture(scope="module")
def large_steps():
    return paper000_run(170.0, 10.0, 34.0)


def test_small_heading_and_depth_steps(small_steps):
    res = small_steps
    yaw = step_metrics(res.t, np.unwrap(res.outputs["rpy"][:, 2]), 0.0, np.deg2rad(30.0))
    z = step_metrics(res.t, res.x[:, 2], 10.0, 10.5)
    assert yaw["overshoot"] < 0.05 and yaw["settling_time_s"] < 8.0  # measured 1.8 %, 4.9 s
    assert z["overshoot"] < 0.05 and z["settling_time_s"] < 15.0  # measured 1.0 %, 12.1 s
    assert np.all(res.commands["allocation_scale"] == 1.0)  # no saturation
    assert np.abs(res.commands["u"]).max() < 1.0


def test_large_steps_saturate_and_still_settle(large_steps):
    res = large_steps
    yaw = step_metrics(res.t, np.unwrap(res.outputs["rpy"][:, 2]), 0.0, np.deg2rad(170.0))
    z = step_metrics(res.t, res.x[:, 2], 10.0, 20.0)
    u_v = res.commands["u"][:, 2]
    sat = res.commands["allocation_scale"][:, 0] < 1.0
    assert sat.mean() > 0.1  # demand beyond the thrusters for > 10 % of the run (35 % measured)
    assert np.isclose(np.abs(u_v).max(), 1.0)  # the vertical EMD at full command
    # the thruster really delivers its reverse bollard limit while descending
    t_v = res.outputs["thrust"][:, 2]
    f_min = thruster_steady_state(paper000_autopilot_model().rov.thrusters[2], -1.0, 0.0)
    assert t_v.min() < 0.9 * f_min["thrust_N"]
    assert z["overshoot"] < 0.10 and z["settling_time_s"] < 35.0  # measured 0 %, 26 s
    assert yaw["overshoot"] < 0.05 and yaw["settling_time_s"] < 8.0  # 0.5 %, 4.1 s
    # saturated descent speed = root of reverse thrust + weight = buoyancy + drag
    # (bollard thrust; the advance speed lowers it, so the measured speed is below)
    rov = paper000_autopilot_model().rov
    net = -f_min["thrust_N"] - (1025 * 9.81 * rov.volume - rov.mass * 9.81)
    w_max = np.sqrt(net / rov.drag.quadratic[2])
    w = np.gradient(res.x[:, 2], res.t)
    assert 0.7 * w_max < w.max() < 1.02 * w_max  # 0.575 vs 0.598 m/s measured


def test_station_keeping_paper000_in_head_current():
    res = paper000_run(0.0, 0.0, 32.0, current=[0.15, 0.0, 0.0])
    tail = res.t > 22.0
    assert np.abs(res.x[tail, 0]).max() < 0.05  # holds x against a 0.15 m/s current
    assert np.abs(res.x[tail, 2] - 10.0).max() < 0.02
    assert np.abs(np.rad2deg(res.outputs["rpy"][tail, 2])).max() < 1.0


def test_station_keeping_bluerov2_heavy_all_dofs():
    veh = bluerov2_heavy()
    model = rv.RovModel(veh, rv.Environment(rho=1000.0, current=Current.uniform([0.2, 0.1, 0.0])))
    M = veh.M.diagonal()
    loops = [AxisLoop("north", 0.0, pid_from_poles(M[0], 1.0, 1.0, 4.0)),
             AxisLoop("east", 0.0, pid_from_poles(M[1], 1.0, 1.0, 4.0)),
             AxisLoop("down", 5.0, pid_from_poles(M[2], 1.0, 1.0, 4.0)),
             AxisLoop("roll", 0.0, pid_from_poles(M[3], 3.0, 1.0, 10.0)),
             AxisLoop("pitch", 0.0, pid_from_poles(M[4], 3.0, 1.0, 10.0)),
             AxisLoop("heading", np.deg2rad(30.0), pid_from_poles(M[5], 2.0, 1.0, 10.0), 1.0,
                      M[5])]
    ap = Autopilot(veh, 1000.0, loops, ("surge", "sway", "heave", "roll", "pitch", "yaw"),
                   rate_hz=20.0, saturation="redistribute")
    x0 = rv.initial_state(model, position=(0.0, 0.0, 5.0))
    res = simulate_closed_loop(rov_plant(model), x0, [ap], 32.0,
                               [Sensor("position_ned", noise_std=0.01),
                                Sensor("rpy", noise_std=0.002)], dt_out=0.1, fixed_dt=0.02)
    tail = res.t > 28.0
    err = res.x[tail, :3] - [0.0, 0.0, 5.0]
    assert np.abs(err).max() < 0.05  # measured 3.8 cm (integral still converging; 1 cm noise)
    assert np.rad2deg(res.outputs["rpy"][-1, 2]) == pytest.approx(30.0, abs=0.5)
    assert np.abs(np.rad2deg(res.outputs["rpy"][tail, :2])).max() < 1.0


def test_thruster_map_inverts_the_steady_state():
    rov = paper000_autopilot_model().rov
    tm = ThrusterMap.from_vehicle(rov, 1025.0, n_grid=81)
    u = np.array([0.37, -0.61, 0.9])
    f = np.array([thruster_steady_state(t, ui, 0.0)["thrust_N"]
                  for t, ui in zip(rov.thrusters, u, strict=True)])
    assert np.allclose(tm.command(f), u, atol=2e-3)  # linear interpolation on 0.025 steps
    # right thruster (mirror pitch): ahead thrust for negative u; asymmetric limits
    assert tm.f_max[1] == pytest.approx(tm.f_max[0]) and tm.f_min[0] > -0.8 * tm.f_max[0]


def test_allocation_scaling_and_redistribution():
    rov = bluerov2_heavy()
    B = effective_allocation_matrix(rov)
    tm = ThrusterMap.from_vehicle(rov, 1000.0, n_grid=41)
    dofs = ("surge", "sway", "heave", "roll", "pitch", "yaw")
    sc = Allocator(B, dofs, tm.f_min, tm.f_max, "scale")
    rd = Allocator(B, dofs, tm.f_min, tm.f_max, "redistribute")
    tau_ok = np.array([20.0, 5.0, -10.0, 0.0, 0.0, 2.0])
    a = sc.allocate(tau_ok)
    assert not a.saturated and np.allclose(a.tau, tau_ok)  # exact when feasible
    tau_big = np.array([150.0, 60.0, 0.0, 0.0, 0.0, 5.0])  # beyond the horizontal thrusters
    a, b = sc.allocate(tau_big), rd.allocate(tau_big)
    for r in (a, b):
        assert r.saturated
        assert np.all(r.f <= tm.f_max + 1e-9) and np.all(r.f >= tm.f_min - 1e-9)
    # scaling keeps the direction of the demand; redistribution gets closer to it
    assert np.allclose(a.tau / np.linalg.norm(a.tau), tau_big / np.linalg.norm(tau_big))
    assert np.linalg.norm(b.tau - tau_big) <= np.linalg.norm(a.tau - tau_big) + 1e-9
    # reaction-torque column: a vertical EMD's yaw moment per newton is h K_Q0 D / K_T0
    p000 = paper000_autopilot_model().rov
    Bp = effective_allocation_matrix(p000)
    pr = p000.thrusters[2].propeller
    assert Bp[5, 2] == pytest.approx(pr.kq0 * pr.D / pr.kt0)  # direction -z, h = +1
    with pytest.raises(ValueError, match="rank"):
        Allocator(Bp, ("surge", "sway", "yaw"), -np.ones(3), np.ones(3))


def test_allocation_scale_and_thruster_command_equal_numpy_bit_for_bit():
    # the per-sample scalar code of Allocator and ThrusterMap against the numpy expressions
    # they replace (np.where / np.min, np.interp on the reversed rows, np.clip)
    model = paper000_autopilot_model()
    tm = ThrusterMap.from_vehicle(model.rov, 1025.0)
    alloc = Allocator(effective_allocation_matrix(model.rov), ("surge", "heave", "yaw"),
                      tm.f_min, tm.f_max)
    rng = np.random.default_rng(6)
    for _ in range(300):
        f = rng.normal(0.0, 1.5, tm.f_min.size) * np.maximum(-tm.f_min, tm.f_max)
        with np.errstate(divide="ignore", invalid="ignore"):
            r = np.where(f > alloc.f_max, alloc.f_max / f,
                         np.where(f < alloc.f_min, alloc.f_min / f, 1.0))
        assert alloc._scale(f) == float(np.min(r))
        want = np.empty_like(f)
        for i, row in enumerate(tm.thrust):
            want[i] = (np.interp(f[i], row, tm.u) if row[-1] >= row[0]
                       else np.interp(f[i], row[::-1], tm.u[::-1]))
        assert np.array_equal(tm.command(f), np.clip(want, -1.0, 1.0))
