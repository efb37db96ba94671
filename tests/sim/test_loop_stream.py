"""Streaming the run loop's record block by block (``simulate(on_block=...)``)."""

import numpy as np
import pytest

from seamanip.control.sensors import Sensor
from seamanip.sim.loop import SimulationDivergedError, simulate
from seamanip.sim.system import Block, FunctionSystem, Input

W = 3.0


def osc():
    def rhs(t, x, u):
        return np.array([x[1], -W * W * x[0] - 0.3 * x[1] + u["F"][0]])

    return FunctionSystem(rhs, 2, (Input("F", (1,), "N", -1.0, 1.0),),
                          blocks=(Block("position", 1, "m"), Block("velocity", 1, "m s-1")))


class Gather:
    """What a consumer of the blocks sees, joined (and the block sizes)."""

    def __init__(self):
        self.t, self.x, self.sizes = [], [], []
        self.inputs, self.outputs = {}, {}
        self.n = 0

    def __call__(self, start, t, x, inputs, outputs):
        assert start == self.n  # in order, each sample once
        k = len(t)
        assert x.shape[0] == k and all(v.shape[0] == k for v in inputs.values())
        self.t.append(np.array(t))
        self.x.append(np.array(x))
        for store, got in ((self.inputs, inputs), (self.outputs, outputs)):
            for name, v in got.items():
                store.setdefault(name, []).append(np.array(v))
        self.sizes.append(k)
        self.n += k

    def joined(self, name):
        return {k: np.concatenate(v) for k, v in getattr(self, name).items()}


def pd(t, m):
    return {"F": [-0.5 * m["x"][0]], "setpoint": [0.1 * t]}


KW = {"fixed": dict(method="fixed", step=0.01), "adaptive": dict(rk_method="RK45")}


@pytest.mark.parametrize("method", ["fixed", "adaptive"])
@pytest.mark.parametrize("controlled", [False, True])
def test_streamed_blocks_are_the_record_bit_for_bit(method, controlled):
    """The blocks joined are the unstreamed run's times, states, inputs and outputs; each
    checkpoint first receives the samples so far; every Run keeps its last sample only."""
    extra = dict(controllers=[(pd, 10.0)], sensors=[Sensor("x")]) if controlled else {}
    ref = simulate(osc(), [1.0, 0.0], 3.0, dt_out=0.1, **KW[method], **extra)
    got, seen = Gather(), []

    def checkpoint(r):
        assert got.n == r.t.size  # the consumer has every sample of the checkpoint
        seen.append((r.t.size, r.first_row, np.array(r.x)))

    run = simulate(osc(), [1.0, 0.0], 3.0, dt_out=0.1, **KW[method], **extra,
                   on_block=got, block_samples=7, on_checkpoint=checkpoint,
                   checkpoint_every_s=0.0)
    assert run.complete and got.n == ref.t.size == run.t.size
    assert max(got.sizes) <= 7  # a checkpoint at every sample: blocks of one
    np.testing.assert_array_equal(run.t, ref.t)
    assert np.concatenate(got.t).tobytes() == ref.t.tobytes()
    assert np.concatenate(got.x).tobytes() == ref.x.tobytes()
    for store, want in ((got.joined("inputs"), ref.inputs), (got.joined("outputs"), ref.outputs)):
        assert set(store) == set(want)
        for k, v in want.items():
            assert store[k].tobytes() == v.tobytes(), k
    assert run.first_row == run.t.size - 1 and run.x.tobytes() == ref.x[-1:].tobytes()
    assert not np.shares_memory(run.x, got.x[-1])
    for n, first, x in seen:
        assert first == n - 1 and x.tobytes() == ref.x[n - 1:n].tobytes()
    assert run.block_wall_s > 0.0
    with pytest.raises(ValueError, match="streamed run"):
        run.to_dataset()


def test_streamed_memory_is_one_block():
    """The state buffer of a streamed run has block_samples rows, whatever the length."""
    bases = []

    def keep(start, t, x, inputs, outputs):
        bases.append(x.base if x.base is not None else x)

    simulate(osc(), [1.0, 0.0], 20.0, dt_out=0.01, method="fixed", step=0.01,
             on_block=keep, block_samples=64)
    assert len(bases) == 2001 // 64 + 1  # full blocks, then the rest at the end
    assert all(b.shape[0] == 64 for b in bases) and all(b is bases[0] for b in bases)


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_streamed_divergence_and_stop_keep_prefixes():
    unstable = FunctionSystem(lambda t, x, u: np.array([x[0] ** 2]), 1,
                              blocks=(Block("growth", 1, "1"),))
    got = Gather()
    with pytest.raises(SimulationDivergedError) as e:
        simulate(unstable, [1.0], 2.0, dt_out=0.01, method="fixed", step=0.01, on_block=got,
                 block_samples=16)
    part = e.value.partial
    assert got.n == part.t.size and np.all(np.isfinite(np.concatenate(got.x)))
    assert part.first_row == part.t.size - 1

    calls = [0]

    def stop():
        calls[0] += 1
        return calls[0] > 250

    got = Gather()
    run = simulate(osc(), [1.0, 0.0], 1e4, dt_out=0.1, method="fixed", step=0.01,
                   should_stop=stop, poll_every_s=0.0, on_block=got, block_samples=100)
    full = simulate(osc(), [1.0, 0.0], run.t[-1], dt_out=0.1, method="fixed", step=0.01)
    assert not run.complete and got.n == run.t.size == full.t.size
    assert np.concatenate(got.x).tobytes() == full.x.tobytes()


def test_block_samples_is_checked():
    with pytest.raises(ValueError, match="block_samples = 0"):
        simulate(osc(), [1.0, 0.0], 1.0, dt_out=0.1, on_block=lambda *a: None,
                 block_samples=0)
