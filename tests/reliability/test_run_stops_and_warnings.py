"""How a run ends: numerical warnings, Ctrl-C while writing, the sampled-servo bound.

* numpy's floating-point warnings while a run blows up must not turn the one-line error
  into a dozen lines (they are gathered into one note when the run completes);
* a Ctrl-C that arrives while the finished results are being written waits for the
  write: the complete results are kept (not only the last checkpoint);
* ``ship_arm_aiming``: a servo bandwidth whose sampled loop is unstable is refused by
  ``check`` (it used to diverge after the ship-motion stage, at run time);
* a real blow-up in the run loop and a static tether solve that fails are one line naming
  the scenario field, exit 2, the samples before the blow-up kept.
"""

from __future__ import annotations

import contextlib
import io
import json
import signal
import warnings

import numpy as np
import pytest

from seamanip.cli import main
from seamanip.scenarios.base import SimulationError
from seamanip.scenarios.kinds import oscillator
from seamanip.scenarios.kinds.ship_arm_aiming import sampled_servo_radius

SHORT = 'kind = "oscillator"\n[simulation]\nduration_s = 0.2\n'


def call(argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(argv)
    return rc, out.getvalue(), err.getvalue()


def _overflow() -> None:
    with np.errstate(over="warn"):
        np.array([1e308]) * np.array([10.0])  # RuntimeWarning: overflow


def test_blow_up_with_numpy_warnings_is_one_line(tmp_path, monkeypatch):
    def run(cfg, ctx):
        _overflow()
        with np.errstate(invalid="warn"):
            np.array([np.inf]) - np.array([np.inf])  # RuntimeWarning: invalid value
        raise SimulationError("state became non-finite at t = 0.1 s", "simulation.step_s",
                              value=cfg.simulation.step_s, allowed="a smaller step")

    monkeypatch.setattr(oscillator, "run", run)
    f = tmp_path / "s.toml"
    f.write_text(SHORT)
    with warnings.catch_warnings():
        warnings.simplefilter("default")  # as a user's interpreter shows them
        rc, so, se = call(["run", str(f), "--out", str(tmp_path / "o"), "--quiet"])
    assert rc == 2 and se.count("\n") == 1, se
    assert "simulation.step_s" in se and "RuntimeWarning" not in se and "overflow" not in se, se


def test_blow_up_in_the_run_loop_stops_saves_and_names_time_block_and_field(tmp_path,
                                                                           monkeypatch):
    """A state that really goes non-finite in the one run loop (dx/dt = x^2 from x = 1:
    infinite at t = 1 s), through the helper every kind uses and the scenario layer: one
    line naming the time, the state block and the scenario field, exit 2, the samples
    before the blow-up kept in DIR.partial (finite, a prefix of the run, complete = 0)."""
    from seamanip.scenarios.kinds._common import run_loop
    from seamanip.sim.results import read_netcdf, time_series_dataset
    from seamanip.sim.system import Block, FunctionSystem

    unstable = FunctionSystem(lambda t, x, u: np.array([x[0] ** 2]), 1,
                              blocks=(Block("growth", 1, "1", "x of dx/dt = x^2"),))

    def run(cfg, ctx):
        return run_loop(unstable, [1.0], 2.0, ctx,
                        lambda r: time_series_dataset(r.t, {"x": (r.x[:, 0], "1", "x")}),
                        step_field="simulation.step_s", step_value=cfg.simulation.step_s,
                        dt_out=0.01, method="fixed", step=cfg.simulation.step_s)

    monkeypatch.setattr(oscillator, "run", run)
    f = tmp_path / "s.toml"
    f.write_text('kind = "oscillator"\n[simulation]\nduration_s = 2.0\nstep_s = 0.01\n')
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        rc, so, se = call(["run", str(f), "--out", str(tmp_path / "o"), "--quiet"])
    assert rc == 2 and se.count("\n") == 1 and "Traceback" not in se, se
    for part in (str(f), "simulation.step_s", "diverged at t = 1.0", "'growth'",
                 "non-finite", "got 0.01", "o.partial"):
        assert part in se, (part, se)
    ds = read_netcdf(tmp_path / "o.partial" / "results.nc")
    x, t = ds["x"].values, ds["time"].values
    assert ds.attrs["complete"] == 0 and 0.9 < ds.attrs["failure_time_s"] < 1.1
    assert np.all(np.isfinite(x)) and 0.9 < t[-1] < 1.1
    early = t <= 0.8  # RK4 at 10 ms is accurate away from the singularity
    np.testing.assert_allclose(x[early], 1.0 / (1.0 - t[early]), rtol=1e-4)
    assert not (tmp_path / "o").exists()


def test_physical_sanity_check_stops_the_run_like_a_blow_up(tmp_path, monkeypatch):
    """A system's ``check_state`` (run at every output sample) fails while the state is
    still finite (x grows as e^t past a 1 m travel at t = ln 10 = 2.30 s): the same one
    line naming the time and what is wrong, and the samples before kept."""
    from seamanip.scenarios.kinds._common import run_loop
    from seamanip.sim.results import read_netcdf, time_series_dataset
    from seamanip.sim.system import Block, FunctionSystem

    class Growing(FunctionSystem):
        def check_state(self, t, x):
            return "spring extension beyond its 1 m travel" if abs(x[0]) > 1.0 else None

    system = Growing(lambda t, x, u: np.array([x[0]]), 1,
                     blocks=(Block("spring", 1, "m", "extension"),))

    def run(cfg, ctx):
        return run_loop(system, [0.1], 5.0, ctx,
                        lambda r: time_series_dataset(r.t, {"x": (r.x[:, 0], "m", "x")}),
                        step_field="simulation.step_s", step_value=cfg.simulation.step_s,
                        dt_out=0.01, method="fixed", step=cfg.simulation.step_s)

    monkeypatch.setattr(oscillator, "run", run)
    f = tmp_path / "s.toml"
    f.write_text('kind = "oscillator"\n[simulation]\nduration_s = 5.0\nstep_s = 0.01\n')
    rc, so, se = call(["run", str(f), "--out", str(tmp_path / "o"), "--quiet"])
    assert rc == 2 and se.count("\n") == 1 and "Traceback" not in se, se
    for part in ("diverged at t = 2.31 s", "spring extension beyond its 1 m travel",
                 "simulation.step_s", "o.partial"):
        assert part in se, (part, se)
    ds = read_netcdf(tmp_path / "o.partial" / "results.nc")
    assert ds["x"].values.max() <= 1.0 and ds["time"].values[-1] == pytest.approx(2.30)
    np.testing.assert_allclose(ds["x"].values, 0.1 * np.exp(ds["time"].values), rtol=1e-8)


def test_static_tether_solve_failure_is_one_line_naming_EA_N(tmp_path):
    """Issue finding 3: EA_N = 1e11 (the static solve does not converge) used to be an
    internal error with a traceback; `check` refuses it too (it solves the static shape,
    as `run` does first)."""
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    text = (root / "scenarios" / "rov_tether_payout.toml").read_text()
    f = tmp_path / "stiff.toml"
    f.write_text(text.replace("EA_N = 5.0e5", "EA_N = 1e11"))
    for argv in (["check", str(f)], ["run", str(f), "--out", str(tmp_path / "o"), "--quiet"]):
        rc, so, se = call(argv)
        assert rc == 2 and se.count("\n") == 1 and "Traceback" not in se, se
        assert "tether.EA_N" in se and "static" in se and "got 100000000000.0" in se, se
    assert sorted(p.name for p in tmp_path.iterdir()) == ["stiff.toml"]


def test_completed_run_with_numpy_warnings_gets_one_note(tmp_path, monkeypatch):
    real = oscillator.run

    def run(cfg, ctx):
        _overflow()
        return real(cfg, ctx)

    monkeypatch.setattr(oscillator, "run", run)
    f = tmp_path / "s.toml"
    f.write_text(SHORT)
    with warnings.catch_warnings():
        warnings.simplefilter("default")
        rc, so, se = call(["run", str(f), "--out", str(tmp_path / "o"), "--quiet"])
    assert rc == 0 and se == "", se
    listed = json.loads((tmp_path / "o" / "summary.json").read_text())["numerical_warnings"]
    assert len(listed) == 1 and "overflow" in listed[0], listed


def test_ctrl_c_while_writing_keeps_the_complete_results(tmp_path, monkeypatch):
    """SIGINT during the write of DIR (after the run finished) waits for the write."""
    from seamanip.scenarios import run as run_mod
    from seamanip.sim.results import read_netcdf

    real_write = run_mod.write_directory

    def write_directory(*a, **k):
        # the user's Ctrl-C arrives now: the run's SIGINT handler is called as the signal
        # would call it (no real signal: the test process may share its group with others)
        handler = signal.getsignal(signal.SIGINT)
        assert callable(handler) and handler is not signal.default_int_handler
        handler(signal.SIGINT, None)
        return real_write(*a, **k)

    monkeypatch.setattr(run_mod, "write_directory", write_directory)
    f = tmp_path / "s.toml"
    f.write_text(SHORT)
    out = tmp_path / "o"
    rc, so, se = call(["run", str(f), "--out", str(out), "--quiet"])
    assert rc == 130, se  # interrupted, as asked ...
    ds = read_netcdf(out / "results.nc")  # ... but the finished run is kept whole
    assert ds.attrs["complete"] == 1 and ds.sizes["time"] == 201
    assert not (tmp_path / "o.partial").exists()


@pytest.mark.parametrize("zeta", [0.3, 0.5, 0.7, 1.0, 1.5])
def test_sampled_servo_bound_is_the_jury_bound(zeta):
    """Spectral radius crosses 1 at omega_n T = min(1 / zeta, 4 zeta) (Jury criterion),
    checked against the recursion itself (its error growth over many periods)."""
    T = 0.02
    bound = min(1.0 / zeta, 4.0 * zeta) / T
    assert sampled_servo_radius(0.98 * bound, zeta, T) < 1.0
    assert sampled_servo_radius(1.02 * bound, zeta, T) > 1.0
    for w, grows in ((0.98 * bound, False), (1.02 * bound, True)):
        kp, kd = w * w, 2 * zeta * w
        e, ed = 1e-3, 0.0
        for _ in range(3000):  # the zero-order-hold recursion of the servo's error
            v = -kp * e - kd * ed
            e, ed = e + T * ed + 0.5 * T * T * v, ed + T * v
        assert (not abs(e) < 1e-3) == grows, (zeta, w, e)  # nan after overflow: grew


def test_rov_camera_saturated_drive_is_reported_as_such_not_as_kilovolts(tmp_path):
    """A pan faster than the drives can follow with kp_V_rad = 1e7: the drives clip the
    demand to their bus voltage (the physics always did); the results now say so: the
    applied voltage stays within the supply and the summary gives the fraction of samples
    at the limit (the servo's demand is kept beside it)."""
    from pathlib import Path

    from seamanip.scenarios.base import RunContext
    from seamanip.scenarios.kinds import rov_camera
    from seamanip.scenarios.load import load_scenario

    root = Path(__file__).resolve().parents[2]
    text = (root / "scenarios" / "rov_camera_pan.toml").read_text()
    f = tmp_path / "gain.toml"
    f.write_text(text.replace("kp_V_rad = 300.0", "kp_V_rad = 1e7")
                 .replace("q_omega_rad_s = [0.5, 0.0, 0.0]", "q_omega_rad_s = [20.0, 0.0, 0.0]")
                 .replace("duration_s = 30.0", "duration_s = 0.5"))
    sc = load_scenario(f)
    r = rov_camera.run(sc.config, RunContext())
    system, _, _ = rov_camera.build(sc.config)
    v_sup = np.array([d.motor.V_supply for d in system.rmp.drives])
    demand, applied = r.dataset["V_joint"].values, r.dataset["V_joint_applied"].values
    assert np.abs(demand).max() > 100 * v_sup.max()  # what the servo asks for
    assert np.all(np.abs(applied) <= v_sup + 1e-12)  # what the motors get
    frac = r.summary["joint_voltage_saturated_fraction"]
    assert frac[0] > 0.5, frac  # joint 1 tracks the pan command at the limit
    np.testing.assert_array_equal(frac, np.mean(np.abs(demand) > v_sup, axis=0))
