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
