"""Physical-sanity bounds: every plant checks them, the run loop stops on them."""

from __future__ import annotations

import numpy as np
import pytest

from seamanip.sim.loop import SimulationDivergedError, simulate
from seamanip.sim.sanity import DEFAULT_BOUNDS, SanityChecked, first_violation
from seamanip.sim.system import Block, StateLayout
from seamanip.systems.rov_plant import RovPlant
from seamanip.systems.ship_chain import ShipChainPlant
from seamanip.systems.ship_rov_chain import ShipRovChain
from seamanip.vehicles.plant import VehiclePlant

LAYOUT = StateLayout([Block("hull.position", 3, "m"), Block("hull.twist", 6, "mixed"),
                      Block("joints.qd", 3, "rad s-1"), Block("tether.nodes", 12, "mixed")])


@pytest.mark.parametrize("cls", [RovPlant, VehiclePlant, ShipRovChain, ShipChainPlant])
def test_every_plant_checks_the_sanity_bounds(cls):
    assert issubclass(cls, SanityChecked)
    assert cls.check_state is SanityChecked.check_state


def test_inside_the_bounds_passes_and_each_bound_is_named():
    x = np.zeros(LAYOUT.size)
    x[LAYOUT["hull.position"]] = 1e4  # positions are not bounded
    x[LAYOUT["tether.nodes"]][:6] = 500.0  # node positions (first half) are not bounded
    assert first_violation(x, LAYOUT, DEFAULT_BOUNDS) is None
    cases = [("hull.twist", 1, 20.5, "hull velocity component", "m s-1"),
             ("hull.twist", 5, -21.0, "hull angular rate", "rad s-1"),
             ("joints.qd", 2, 101.0, "joint rate", "rad s-1"),
             ("tether.nodes", 8, 150.0, "tether node velocity component", "m s-1")]
    for block, i, value, what, unit in cases:
        y = x.copy()
        y[LAYOUT[block].start + i] = value
        msg = first_violation(y, LAYOUT, DEFAULT_BOUNDS)
        assert msg is not None and what in msg and f"{abs(value):.4g} {unit}" in msg, msg
        assert f"state block {block!r} entry {i}" in msg, msg
    # just at the bound: still inside
    y = x.copy()
    y[LAYOUT["hull.twist"].start + 4] = 20.0
    assert first_violation(y, LAYOUT, DEFAULT_BOUNDS) is None


def test_run_loop_stops_on_an_insane_state_and_keeps_the_samples_before():
    """Paper 000's vehicle started rolling at 10 rad/s (inside the bound) runs; started at
    25 rad/s (finite, but no thruster can do it) the loop stops at the first sample and
    names the entry and the bound."""
    from seamanip.vehicles import catalogue as cat
    from seamanip.vehicles import rov as rv

    m = rv.RovModel(cat.paper000_rov())
    plant = VehiclePlant(m)
    x0 = rv.initial_state(m, (0.0, 0.0, 50.0))
    p = plant.layout["hull.twist"].start + 3
    x0[p] = 10.0
    run = simulate(plant, x0, 1.0, dt_out=0.1, method="fixed", step=0.01)
    assert run.complete and np.all(np.isfinite(run.x))
    x0[p] = 25.0
    with pytest.raises(SimulationDivergedError, match="hull angular rate") as e:
        simulate(plant, x0, 1.0, dt_out=0.1, method="fixed", step=0.01)
    assert "sanity bound 20 rad s-1" in str(e.value) and "t = 0 s" in str(e.value)
    assert e.value.partial is not None and e.value.block is None
