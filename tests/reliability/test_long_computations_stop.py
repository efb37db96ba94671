"""Ctrl-C inside a long computation outside the run loop: the Cummins ship motion.

The depth study's cases are each one Cummins integration (8600 Newmark steps for the
shipped 400 s lead-in and 30 s window, about 5 s of wall time). A stop request used to be
honoured only between cases. Now :func:`seamanip.ship.cummins.simulate` polls it every
:data:`~seamanip.ship.cummins.STOP_POLL_STEPS` steps:

* the integration ends within a second of wall time of the request, with the samples
  computed so far, bit for bit the first samples of the uninterrupted integration;
* the depth study returns the cases done (the running one dropped), equal to those of the
  uninterrupted study, within a second of the request;
* the scenario kind returns them as an incomplete result, and a stop during the seed
  statistics marks the run incomplete instead of drawing figures before the save;
* kinds that compute the ship motion before their run loop (``ship_arm_aiming``, the
  ``assembly`` kind's ship branch) end the run within a second when stopped there, keeping
  nothing (there is no result yet).

The stop requests come from a timer thread, as Ctrl-C's handler sets the run's flag.
"""

from __future__ import annotations

import threading
import time
from pathlib import Path

import numpy as np
import pytest

from seamanip.scenarios.base import RunContext
from seamanip.scenarios.kinds import ship_arm_depths as k
from seamanip.scenarios.load import load_scenario
from seamanip.ship import cummins
from seamanip.systems import ship_arm_study as sas

SCEN = Path(__file__).resolve().parents[2] / "scenarios"

#: wall time allowed from the request to the return [s] (issue: a second; the machine of
#: the suite is loaded)
STOP_S = 1.0


class _Flag:
    """A stop flag set by a timer ``after_s`` after ``start()``; records when it was set."""

    def __init__(self, after_s: float) -> None:
        self.after_s = after_s
        self.event = threading.Event()
        self.set_at: float | None = None

    def start(self) -> _Flag:
        def fire() -> None:
            self.set_at = time.monotonic()
            self.event.set()

        self.timer = threading.Timer(self.after_s, fire)
        self.timer.daemon = True
        self.timer.start()
        return self

    def __call__(self) -> bool:
        return self.event.is_set()

    def latency(self) -> float:
        assert self.set_at is not None, "the computation ended before the stop request"
        return time.monotonic() - self.set_at


@pytest.fixture(scope="module")
def shallow():
    cfg = sas.StudyConfig(cases=sas.paper001_cases()[:1])
    db = sas.load_databases([50.0])[50.0]
    return cfg, db, sas.cummins_model(cfg, db)


def test_cummins_stops_within_a_second_with_an_exact_prefix(shallow):
    cfg, db, model = shallow
    sea = sas.case_sea(cfg, cfg.cases[0], 40.0)
    whole = cummins.simulate(model, 60.0, sea, ramp_time=30.0)  # 1200 steps
    # without a request, the hook changes nothing (bit for bit)
    again = cummins.simulate(model, 60.0, sea, ramp_time=30.0, should_stop=lambda: False)
    for name in whole.variables:
        assert again[name].values.tobytes() == whole[name].values.tobytes(), name
    # the request at the 5th poll (1 excitation block, 1 elevation block, then steps 0,
    # 32, 64): the samples 0 .. 64 kept, the uninterrupted run's first 65
    polls = []
    with pytest.raises(cummins.SimulationStopped) as e:
        cummins.simulate(model, 60.0, sea, ramp_time=30.0,
                         should_stop=lambda: polls.append(1) or len(polls) >= 5)
    part = e.value.partial
    n = 2 * cummins.STOP_POLL_STEPS + 1
    assert part.sizes["time"] == n and e.value.t == part["time"].values[-1]
    assert set(part.variables) == set(whole.variables)
    for name, v in part.variables.items():
        w = whole[name]
        if "time" in w.dims:
            w = w.isel(time=slice(0, n))
        assert v.values.tobytes() == w.values.tobytes(), name
    # the shipped case's length (430 s, 8600 steps, ~5 s): stopped within a second
    flag = _Flag(1.5).start()  # (after the excitation, ~1 s: during the steps)
    with pytest.raises(cummins.SimulationStopped) as e:
        cummins.simulate(model, 430.0, sea, ramp_time=30.0, should_stop=flag)
    latency = flag.latency()
    assert latency < STOP_S, latency
    print(f"Cummins: stopped {latency * 1e3:.0f} ms after the request, at t = "
          f"{e.value.t:.2f} s")


def test_depth_study_stops_within_a_second_keeping_the_cases_done(shallow):
    cfg, db, _ = shallow
    seen = []
    t0 = time.monotonic()
    # the request during the disturbed case (about 5 s of Cummins steps)
    flag = _Flag(0.5).start()
    ds = sas.depth_study(cfg, {50.0: db}, should_stop=flag,
                         on_case=lambda build: seen.append(build()))
    latency = flag.latency()
    assert latency < STOP_S, latency
    assert time.monotonic() - t0 < 3.0
    assert ds["case"].values.tolist() == ["undisturbed"]
    ref = sas.undisturbed_case(cfg)
    assert ds["joint_torque"].sel(case="undisturbed").values.tobytes() == ref.tau.tobytes()
    assert len(seen) == 1  # the checkpoint of the undisturbed case, nothing after it
    print(f"depth study: stopped {latency * 1e3:.0f} ms after the request")


def test_kind_returns_an_incomplete_result_within_a_second(tmp_path):
    """The kind, as `seamanip run` calls it: a stop during a case, then one during the seed
    statistics (one case, its lead-in shortened to keep the test short)."""
    f = tmp_path / "depths.toml"
    f.write_text((SCEN / "ship_arm_depths.toml").read_text())
    full = load_scenario(f).config
    outputs = full.outputs.model_copy(update={"figures": True})
    for why in ("case", "seed statistics"):
        ctx = RunContext(scenario_path=f)
        flag = _Flag(0.5)
        if why == "case":
            cfg = full.model_copy(update={"cases": full.cases[:1], "outputs": outputs})
            flag.start()
        else:  # the main case short, then the request during the realisations
            cfg = full.model_copy(update={
                "cases": full.cases[:1], "outputs": outputs,
                "sea": full.sea.model_copy(update={"lead_in_s": 30.0, "ramp_s": 20.0,
                                                   "statistics_seeds": 3})})

            def progress(frac: float, msg: str = "", flag: _Flag = flag) -> None:
                if msg.startswith("seed") and flag.set_at is None and \
                        not hasattr(flag, "timer"):
                    flag.start()

            ctx.progress = progress
        ctx.should_stop = flag
        result = k.run(cfg, ctx)
        latency = flag.latency()
        assert latency < STOP_S, (why, latency)
        assert not result.complete, why
        assert result.figures == {}, why  # drawn by the layer after it saved the data
        cases = result.dataset["case"].values.tolist()
        if why == "case":
            assert cases == ["undisturbed"], cases
        else:
            assert cases == ["undisturbed", "shallow"], cases
            assert 1 <= len(result.summary["seed_statistics_seeds"]) < 3
        assert np.isfinite(result.dataset["joint_torque"].values).all()
        print(f"stop during the {why}: {latency * 1e3:.0f} ms after the request")


class _ArmedFlag(_Flag):
    """A :class:`_Flag` whose timer starts at its first poll (the computation has begun)."""

    def __call__(self) -> bool:
        if not hasattr(self, "timer"):
            self.start()
        return super().__call__()


@pytest.mark.parametrize("name", ["ship_arm_aiming", "assembly_ship_platform",
                                  "ship_rov_deployed"])
def test_stop_during_the_ship_motion_ends_the_run_within_a_second(tmp_path, name):
    """Kinds whose ship motion is computed before the run loop starts (a 400 s lead-in, ~5 s
    of Cummins steps): stopped there they have no result yet, so the run ends at once
    (KeyboardInterrupt: `seamanip run` prints one line, exit 130) and leaves nothing behind:
    no results directory, no partial results, no temporary file, the lock released."""
    from seamanip.scenarios.run import run_to_directory

    sc = load_scenario(SCEN / f"{name}.toml")
    flag = _ArmedFlag(0.3)
    out = tmp_path / "out"
    with pytest.raises(KeyboardInterrupt):
        run_to_directory(sc, out, should_stop=flag)
    latency = flag.latency()
    assert latency < STOP_S, latency
    assert sorted(p.name for p in tmp_path.iterdir()) == [], list(tmp_path.iterdir())
    print(f"{name}: stopped {latency * 1e3:.0f} ms after the request")
