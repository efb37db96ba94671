"""Scenario kind ``rov_camera``: config validation, run() outputs, figures, files."""

from pathlib import Path

import numpy as np
import pytest

from seamanip.scenarios.base import RunContext
from seamanip.scenarios.kinds import rov_camera as kind
from seamanip.scenarios.registry import KINDS, kind_module

ROOT = Path(__file__).resolve().parents[2]


def test_registered():
    assert KINDS["rov_camera"] == "seamanip.scenarios.kinds.rov_camera"
    assert kind_module("rov_camera") is kind


@pytest.mark.parametrize("name", ["rov_camera_pan.toml", "rov_camera_pan_tether.toml"])
def test_scenario_files_validate(name):
    from seamanip.scenarios.load import load_scenario

    sc = load_scenario(ROOT / "scenarios" / name)
    cfg = sc.config
    assert cfg.kind == "rov_camera"
    assert cfg.control.thruster_signals == (0.2, -0.2, 0.0)
    assert cfg.commands.q_amplitude_rad[0] == pytest.approx(np.pi / 6)
    assert cfg.tether.enabled == (name == "rov_camera_pan_tether.toml")


def test_bad_values_are_rejected():
    from pydantic import ValidationError

    with pytest.raises(ValidationError) as e:
        kind.Config(control={"thruster_signals": (1.5, 0.0, 0.0)})
    assert e.value.errors()[0]["ctx"]["field"] == "thruster_signals[0]"
    with pytest.raises(ValidationError) as e:
        kind.Config(simulation={"method": "multirate", "step_s": 0.05}, outputs={"dt_s": 0.1})
    ctx = e.value.errors()[0]["ctx"]
    assert ctx["field"] == "simulation.step_s" and ctx["value"] == 0.05


def test_winch_drum_mode_bounds_the_macro_step():
    # the winch drum mode (~230 1/s) makes RK4 unstable above ~12 ms unless the drum is
    # sub-cycled with the tether (tests/systems/test_rov_system_fast.py shows the growth)
    from pydantic import ValidationError

    tether = {"enabled": True, "winch": True}
    sim = {"method": "multirate", "step_s": 0.0125}
    with pytest.raises(ValidationError) as e:
        kind.Config(tether=tether, simulation=sim)
    ctx = e.value.errors()[0]["ctx"]
    assert ctx["field"] == "simulation.step_s" and ctx["value"] == 0.0125
    cfg = kind.Config(tether=tether, simulation={**sim, "winch_subcycle": True})
    assert cfg.simulation.winch_subcycle
    with pytest.raises(ValidationError) as e:
        kind.Config(simulation={"winch_subcycle": True})
    assert e.value.errors()[0]["ctx"]["field"] == "simulation.winch_subcycle"


def test_run_case1_short():
    cfg = kind.Config(simulation={"duration_s": 2.0}, outputs={"dt_s": 0.1})
    res = kind.run(cfg, RunContext())
    ds = res.dataset
    for name in ("P_PMP", "P_TE", "H_PMP", "H_TE", "Omega_PMP", "Omega_TE", "q_RMP",
                 "qd_RMP", "V_PMP", "T_RMP_F", "T_RMP_M", "T_J", "T_F", "T_C", "T_G", "T_BE",
                 "lock_wrench_M"):
        assert name in ds and "units" in ds[name].attrs and "long_name" in ds[name].attrs
    assert ds.sizes["time"] == 21
    assert ds["T_RMP_F"].attrs["units"] == "N" and ds["T_RMP_M"].attrs["units"] == "N m"
    # the lock carries roll and trim moments (paper BCS: about X and Z)
    assert float(abs(ds["lock_wrench_M"]).max()) > 1.0
    assert set(res.figures) == {"fig4", "fig4c", "motion"}  # case 1; fig6 is case 2's
    s = res.summary
    assert s["max_abs_TE_roll_rad"] < 1e-6 and s["max_abs_TE_trim_rad"] < 1e-6
    assert s["TE_vertical_offset_range_m"] < 1e-6
    assert s["max_abs_q1_tracking_error_rad"] < 2e-3
    assert res.complete


def test_outputs_block_by_block_equal_one_call_and_own_their_data():
    """A long record's outputs are derived block by block (bounded temporaries): bit for
    bit those of one call over the record, and the dataset holds no view of the states."""
    from seamanip.scenarios.load import load_scenario
    from seamanip.sim.loop import simulate
    from seamanip.systems import rov_system as rs

    cfg = load_scenario(ROOT / "scenarios" / "rov_camera_pan_tether.toml").config
    system, commands, x0 = kind.build(cfg)
    plant = kind._plant(cfg, system, commands, x0)
    run = simulate(plant, x0, 2.0, dt_out=0.1, method="fixed", step=0.01,
                   record_outputs=False)
    res = rs.SimulationResult(run.t, run.x, system.layout)
    whole = rs.paper000_outputs(system, res, commands)
    for block in (1, 4, 7, 64):
        got = kind._outputs_blocked(system, res, commands, block=block)
        assert set(got) == set(whole)
        for k, v in whole.items():
            assert got[k].dtype == v.dtype and got[k].tobytes() == v.tobytes(), (block, k)
            assert not np.shares_memory(got[k], run.x), k
    grow = kind._GrowingOutputs(system, commands, capacity=5, block=3)
    for n in (1, 4, 9, 9, 21):  # a checkpoint's record is a prefix of the next one's
        got = grow.upto(rs.SimulationResult(run.t[:n], run.x[:n], system.layout))
        for k, v in whole.items():
            assert got[k].shape == v[:n].shape and got[k].tobytes() == v[:n].tobytes(), (n, k)
    ds = kind._dataset(system, res, kind._outputs_blocked(system, res, commands, block=4),
                       cfg)
    ref = kind._dataset(system, res, whole, cfg)
    assert ds.identical(ref)
    for name, v in ds.variables.items():
        assert not np.shares_memory(v.values, run.x), name


def test_long_lines_are_drawn_through_their_envelope():
    """A line of more than PLOT_MAX_POINTS samples keeps, per run of samples, its first,
    last, lowest and highest: the band drawn is that of every sample."""
    rng = np.random.default_rng(1)
    n = 108_001
    y = np.sin(np.arange(n) * 0.05) + 0.1 * rng.normal(size=n)
    assert kind._drawn(kind.PLOT_MAX_POINTS, y[:kind.PLOT_MAX_POINTS]) == slice(None)
    i = kind._drawn(n, y)
    assert i.size <= kind.PLOT_MAX_POINTS and np.all(np.diff(i) > 0)
    assert i[0] == 0 and i[-1] == n - 1
    assert y[i].min() == y.min() and y[i].max() == y.max()
    # every run of samples between kept ones lies within its neighbours' band
    m = -(-n // (kind.PLOT_MAX_POINTS // 6))
    for a in range(0, n, m * 97):
        seg = y[a:a + m]
        kept = y[i[(i >= a) & (i < a + m)]]
        assert kept.min() == seg.min() and kept.max() == seg.max()


def test_streamed_run_equals_the_recorded_one_and_keeps_no_states(monkeypatch):
    """run() streams the loop's samples into the outputs' arrays (here in blocks of 3):
    its dataset and its checkpoints' are bit for bit those of the whole record."""
    from seamanip.scenarios.load import load_scenario
    from seamanip.sim import loop
    from seamanip.sim.loop import simulate
    from seamanip.systems import rov_system as rs

    cfg = load_scenario(ROOT / "scenarios" / "rov_camera_pan_tether.toml").config
    cfg = cfg.model_copy(update={"simulation": cfg.simulation.model_copy(
        update={"duration_s": 2.0})})
    system, commands, x0 = kind.build(cfg)
    plant = kind._plant(cfg, system, commands, x0)
    run = simulate(plant, x0, 2.0, dt_out=cfg.outputs.dt_s, method="fixed", step=0.01,
                   record_outputs=False)
    res = rs.SimulationResult(run.t, run.x, system.layout)
    ref = kind._dataset(system, res, rs.paper000_outputs(system, res, commands), cfg)
    seen = []
    ctx = RunContext()
    ctx.checkpoint = lambda data: seen.append(data())
    ctx.checkpoint_interval_s = 0.0
    orig = loop.simulate

    def small_blocks(*a, **kw):
        kw["block_samples"] = 3
        return orig(*a, **kw)

    monkeypatch.setattr(loop, "simulate", small_blocks)
    got = kind.run(cfg, ctx)
    assert got.dataset.identical(ref)
    assert seen
    for ds in seen:
        n = ds.sizes["time"]
        assert ds.identical(ref.isel(time=slice(0, n)))
