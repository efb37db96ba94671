"""Scenario kind rov_tether_payout: coupling consistency, payout, validation."""

from pathlib import Path

import numpy as np
import pytest

from seamanip import frames
from seamanip.scenarios.base import RunContext
from seamanip.scenarios.kinds import rov_tether as k
from seamanip.scenarios.load import load_scenario
from seamanip.scenarios.registry import kind_module
from seamanip.sim.results import cf_problems

SCEN = Path(__file__).resolve().parents[2] / "scenarios" / "rov_tether_payout.toml"


@pytest.fixture(scope="module")
def result():
    cfg = load_scenario(SCEN).config
    assert kind_module(cfg.kind) is k
    # the file's case, shortened and with 10 segments to fit the test budget
    small = cfg.model_copy(update={
        "tether": cfg.tether.model_copy(update={"segments": 10}),
        "simulation": cfg.simulation.model_copy(update={"duration_s": 3.0}),
        "outputs": cfg.outputs.model_copy(update={"dt_s": 0.1}),
    })
    return small, k.run(small, RunContext())


def test_file_defaults_are_the_issue_case():
    cfg = load_scenario(SCEN).config
    assert cfg.tether.length_m == 100.0 and cfg.winch.payout_m == 20.0
    assert cfg.initial.position_ned_m[2] == 50.0
    assert tuple(cfg.control.thruster_signals) == (0.2, -0.2, 0.0)


def test_coupling_boundary_condition_and_wrench(result):
    cfg, r = result
    ds = r.dataset
    assert r.complete and not cf_problems(ds)
    p = ds["vehicle_position_ned"].values
    rpy = ds["vehicle_rpy"].values
    R = frames.rpy_to_matrix(rpy)
    r_T = np.array([-0.25, 0.0, -0.15])  # paper 000 Table 2 {-0.25, 0.15, 0}, Y up -> FRD
    attach = p + np.einsum("kij,j->ki", R, r_T)
    nodes = ds["tether_nodes_ned"].values
    nseg = ds["n_segments"].values
    end = nodes[np.arange(len(nseg)), nseg]
    np.testing.assert_allclose(end, attach, atol=1e-9)  # running end on the vehicle
    np.testing.assert_allclose(nodes[:, 0], 0.0, atol=1e-12)  # top end at the winch
    # T_T = [F_T; r_T x F_T] in body axes with F_T = R^T f_ned (paper 000's formula)
    F_b = np.einsum("kji,kj->ki", R, ds["tether_force_ned"].values)
    np.testing.assert_allclose(ds["T_T"].values[:, :3], F_b, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(ds["T_T"].values[:, 3:], np.cross(r_T, F_b), atol=1e-9)
    # the tether pulls the vehicle back towards the winch (north offset, force southwards)
    assert np.all(ds["tether_force_ned"].values[:, 0] < 0)


def test_payout_and_tensions(result):
    cfg, r = result
    ds, s = r.dataset, r.summary
    L = ds["free_length"].values
    v = ds["payout_speed"].values
    t = ds["time"].values
    assert np.all(np.diff(L) >= -1e-9) and L[-1] > L[0] + 0.5  # paying out
    # after the drum's initial spin-up (faster than the 0.1 s sampling) the free length
    # grows as the sampled trapezoid of R omega (the exact check is in test_winch.py)
    inc = 0.5 * np.diff(t)[2:] * (v[3:] + v[2:-1])
    np.testing.assert_allclose(np.diff(L)[2:], inc, atol=1e-4)
    # a cable heavier than water hanging from the winch: more tension at the top at rest
    assert ds["tension_winch"].values[0] > ds["tension_vehicle"].values[0] > 0
    assert s["final_length_m"] == pytest.approx(L[-1])
    assert s["peak_tension_winch_N"] >= s["final_tension_winch_N"]


def test_validation_names_the_field():
    from pydantic import ValidationError

    for kw, field in ((dict(initial=k.Initial(position_ned_m=(200.0, 0.0, 50.0))),
                       "initial.position_ned_m"),
                      (dict(control=k.Control(thruster_signals=(0.2, 0.2))),
                       "control.thruster_signals"),
                      (dict(winch=k.WinchSection(payout_m=-99.0)), "winch.payout_m")):
        with pytest.raises(ValidationError) as err:
            k.Config(**kw)
        assert err.value.errors()[0]["ctx"]["field"] == field


def _short(cfg, H, payout):
    return cfg.model_copy(update={
        "tether": cfg.tether.model_copy(update={"segments": 10}),
        "winch": cfg.winch.model_copy(update={"payout_m": payout}),
        "outputs": cfg.outputs.model_copy(update={"dt_s": 0.1}),
        "simulation": cfg.simulation.model_copy(update={"duration_s": 3.0, "step_s": H})})


def _rms_rel(a, b):
    return np.sqrt(np.mean((a - b) ** 2)) / np.sqrt(np.mean(b**2))


def test_multirate_agrees_with_single_rate():
    """Vehicle and drum at 10 ms / 5 ms coupling steps, tether sub-stepped, vs everything
    at the tether's step (3 s, 10 segments, winch holding the length). Measured RMS
    differences of the vehicle-end tension: 1.4e-4 (10 ms), 8e-6 (5 ms): second order or
    better."""
    cfg = load_scenario(SCEN).config
    ref = k.run(_short(cfg, 0.0, 0.0), RunContext()).dataset
    errs = []
    for H in (0.01, 0.005):
        ds = k.run(_short(cfg, H, 0.0), RunContext()).dataset
        errs.append(_rms_rel(ds["tension_vehicle"].values, ref["tension_vehicle"].values))
        assert _rms_rel(ds["tension_winch"].values, ref["tension_winch"].values) < 1e-3
        np.testing.assert_allclose(ds["vehicle_position_ned"].values,
                                   ref["vehicle_position_ned"].values, atol=1e-3)  # m
    print("multirate vs single rate, RMS rel. vehicle tension:", errs)
    assert errs[0] < 1e-3
    assert errs[1] < errs[0] / 4  # halving H: at least second order


def test_multirate_payout_agrees_with_single_rate():
    """The same with the winch paying out at full speed (slack snaps near the drum during
    its spin-up, remeshing at coupling-step instants instead of tether steps). Measured at
    10 ms: RMS 0.8 % (vehicle tension), 0.2 % (winch tension), length 0.1 mm."""
    cfg = load_scenario(SCEN).config
    ref = k.run(_short(cfg, 0.0, 20.0), RunContext()).dataset
    ds = k.run(_short(cfg, 0.01, 20.0), RunContext()).dataset
    assert _rms_rel(ds["tension_vehicle"].values, ref["tension_vehicle"].values) < 0.03
    assert _rms_rel(ds["tension_winch"].values, ref["tension_winch"].values) < 0.03
    np.testing.assert_allclose(ds["free_length"].values, ref["free_length"].values,
                               atol=1e-3)  # m
    assert ds["free_length"].values[-1] > ds["free_length"].values[0] + 0.5


def _rk4(f, x, h):
    k1 = f(x)
    k2 = f(x + 0.5 * h * k1)
    k3 = f(x + 0.5 * h * k2)
    return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + f(x + h * k3))


def test_coupling_step_bound_is_where_rk4_goes_unstable():
    """The bound that check refuses above is real: RK4 steps of the drum alone (tension
    held at the static 53 N) 3 % below it let a speed disturbance decay, 3 % above it grow
    to the drive's saturation; with a 25x heavier drum the thruster motors bind (18.1 ms),
    and 3 % above it the motor speeds leave a fine-step reference by > 100x more than 3 %
    below it."""
    from seamanip.actuators.winch import WinchCommand, winch_rhs
    from seamanip.vehicles import rov as rv

    cfg = load_scenario(SCEN).config
    bound, what, lam = k.coupling_step_bound(cfg)
    assert what == "winch drum" and 0.010 < bound < 0.015, (bound, what)
    assert bound * lam == pytest.approx(2.785)
    _, _, winch = k.build(cfg)
    target = cfg.tether.length_m + cfg.winch.payout_m
    late = {}
    for fac in (0.97, 1.03):
        x = np.array([1e-4, target, 0.0])
        om = []
        for _ in range(400):
            x = _rk4(lambda xw: winch_rhs(winch, xw, WinchCommand("length", target), 53.0),
                     x, fac * bound)
            om.append(abs(x[0]))
        late[fac] = max(om[-20:])
    assert late[1.03] > 100 * late[0.97], late

    heavy = cfg.model_copy(update={"winch": cfg.winch.model_copy(
        update={"drum_inertia_kg_m2": 50.0})})
    bound, what, lam = k.coupling_step_bound(heavy)
    assert what == "thruster motors" and 0.017 < bound < 0.019, (bound, what)
    vm, _, _ = k.build(heavy)
    x0 = rv.initial_state(vm, position=heavy.initial.position_ned_m)
    body = k._body(vm, np.array(heavy.control.thruster_signals), x0)

    def g(x):
        return body.rhs(0.0, x, np.zeros(3))

    T = 2.0
    ref = x0.copy()
    for _ in range(500):  # 4 ms steps
        ref = _rk4(g, ref, T / 500)
    err = {}
    for fac in (0.97, 1.03):
        n = int(round(T / (fac * bound)))
        x = x0.copy()
        for _ in range(n):
            x = _rk4(g, x, T / n)
        err[fac] = float(np.max(np.abs(x[13:] - ref[13:])))
    assert err[1.03] > 100 * err[0.97], err


def test_check_and_run_refuse_a_coupling_step_above_the_bound(tmp_path, capsys):
    """`check` refuses it before anything is computed, with the same line as `run`
    (which checks again: a Config built by model_copy skipped the validator)."""
    from pydantic import ValidationError

    from seamanip.cli import main
    from seamanip.scenarios.base import SimulationError

    cfg = load_scenario(SCEN).config
    with pytest.raises(ValidationError) as err:
        k.Config.model_validate({"simulation": {"step_s": 0.05}})
    ctx = err.value.errors()[0]["ctx"]
    assert ctx["field"] == "simulation.step_s" and ctx["value"] == 0.05
    assert ctx["allowed"] == "step_s <= 0.01245 s"
    bad = cfg.model_copy(update={"simulation": cfg.simulation.model_copy(
        update={"step_s": 0.05})})
    with pytest.raises(SimulationError) as e:
        k.run(bad, RunContext())
    assert e.value.message == ctx["message"] and e.value.allowed == ctx["allowed"]
    f = tmp_path / "payout.toml"
    f.write_text(SCEN.read_text().replace("step_s = 0.01 ", "step_s = 0.05 "))
    assert main(["check", str(f)]) == 2
    se = capsys.readouterr().err
    assert se.count("\n") == 1 and str(f) in se and "simulation.step_s" in se, se
    assert "got 0.05" in se and "step_s <= 0.01245 s" in se and "winch drum" in se, se
    # the boundary: the bound itself passes
    b = k.coupling_step_bound(cfg)[0]
    k.Config.model_validate({"simulation": {"step_s": b}})


def test_drive_limits_are_recorded_and_their_time_reported(result):
    """The winch's limits (issue: saturations are reported with how long they acted): the
    length loop's speed reference is cut while k_L (target - L) / R exceeds the drum's
    speed limit, recomputed here from the recorded free length; the drum then runs at that
    limit; the voltage saturates only while the drum spins up."""
    cfg, r = result
    ds = r.dataset
    _, _, winch = k.build(cfg)
    target = cfg.tether.length_m + cfg.winch.payout_m
    L = ds["free_length"].values
    cut = winch.k_length * (target - L) / winch.drum_radius > winch.omega_max
    np.testing.assert_array_equal(ds["winch_speed_limited"].values.astype(bool), cut)
    assert cut.all()  # 20 m to pay out at 0.5 m/s: the whole 3 s
    w = ds["winch_speed"].values
    assert np.all(np.abs(w[cut][5:] - winch.omega_max) < 0.02 * winch.omega_max)
    sat = ds["winch_voltage_saturated"].values.astype(bool)
    assert sat[0] and not sat[5:].any()
    active = r.summary["limit_active_s"]
    t = ds["time"].values
    assert active["winch_speed_limited"] == pytest.approx(t[-1] - t[0])
    assert 0 < active["winch_voltage_saturated"] < 0.5
    assert set(active) >= {"winch_current_limited", "thruster_current_limited_left"}
    assert not ds["thruster_current_limited"].values.any()  # u = +-0.2: far from it
