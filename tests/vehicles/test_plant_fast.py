"""The vehicle alone through the run loop: compiled stretches vs the reference RK4 steps."""

import numpy as np

from seamanip.sim.loop import simulate
from seamanip.vehicles import catalogue as cat
from seamanip.vehicles import rov as rv
from seamanip.vehicles.plant import VehiclePlant


def test_compiled_stretches_equal_reference_steps():
    """Paper 000's vehicle, roll and trim free, 5 s at 10 ms: the compiled stretches
    (vehicles.kernels.rk4_span) give the reference path's states to 1e-12 (rounding)."""
    m = rv.RovModel(cat.paper000_rov())
    x0 = rv.initial_state(m, (0.0, 0.0, 50.0))
    u0 = [0.2, -0.2, 0.1]
    runs = [simulate(VehiclePlant(m, u0, implementation=impl), x0, 5.0, dt_out=0.1,
                     method="fixed", step=0.01) for impl in ("fast", "reference")]
    assert runs[0].x.shape == runs[1].x.shape == (51, x0.size)
    scale = np.max(np.abs(runs[1].x), axis=0) + 1.0
    assert np.max(np.abs(runs[0].x - runs[1].x) / scale) < 1e-12
    assert np.ptp(runs[0].x[:, 0]) > 0.1  # the vehicle moved
