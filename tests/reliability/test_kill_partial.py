"""SIGKILL or Ctrl-C a run of every kind at a random moment: what is kept is an exact prefix.

For each kind a short scenario (:data:`RUNS`, written into the test's directory) is run
uninterrupted in this process (the data of ``seamanip run``, without figures): the
reference. Then

* **SIGKILL**: a second run, in its own process group, is killed with SIGKILL at a random
  wall time after its first checkpoint. ``DIR.partial/results.nc`` must open with plain
  ``xarray.open_dataset``, say ``complete = 0``, hold at least one sample, and ``DIR``
  itself must not exist (never half-written);
* **Ctrl-C**: a third run gets SIGINT (what a terminal's Ctrl-C sends to the process
  group) at a random wall time after its first checkpoint. It must exit with 130, print no
  traceback, and write ``DIR/results.nc`` with ``complete = 0``; ``DIR.partial`` is gone.
  The wall time from the signal to the save of the results so far (``DIR.partial``
  rewritten before the figures are drawn, or ``DIR`` written) is bounded
  (:data:`CTRL_C_SAVE_S`) and printed with the time to the exit.

In both cases every variable along the kind's prefix dimension (``time``; ``case`` for
the depth study, which saves per finished case) must be bit for bit the first entries of
the reference, and every other variable equal in full. Kinds that run their cases one
after the other (:data:`CASE_BY_CASE`) save the cases done and the running one so far:
the variables of a case not started yet are absent, so there the variables kept are a
subset of the reference's (and at least those of the first case). The seed of the random
moments is printed in every failure message (set ``SEAMANIP_KILL_SEED`` to replay one).

A registered kind missing from :data:`RUNS` fails :func:`test_every_kind_is_covered`.
"""

from __future__ import annotations

import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import xarray as xr

from seamanip.scenarios.load import load_scenario
from seamanip.scenarios.registry import KINDS
from seamanip.scenarios.run import execute
from seamanip.sim.results import write_netcdf

ROOT = Path(__file__).resolve().parents[2]
SCEN = ROOT / "scenarios"


def _variant(name: str, *edits: tuple[str, str]) -> str:
    text = (SCEN / f"{name}.toml").read_text()
    for old, new in edits:
        assert old in text, (name, old)
        text = text.replace(old, new)
    return text


#: kind -> scenario text of a run of a few seconds, long enough to be interrupted midway.
RUNS = {
    "oscillator": 'kind = "oscillator"\n[forcing]\ntype = "random"\nseed = 3\n'
                  "[simulation]\nduration_s = 20.0\n",
    "rov_vehicle": _variant("rov_straight_run", ("duration_s = 60.0", "duration_s = 30.0")),
    "rov_camera": _variant("rov_camera_pan", ("duration_s = 30.0", "duration_s = 8.0")),
    "assembly": _variant("assembly_bluerov2_arm", ("duration_s = 20.0", "duration_s = 3.0")),
    "rov_camera_stabilised": _variant("rov_camera_stabilised",
                                      ("duration_s = 60.0", "duration_s = 1.5")),
    "rov_tether_payout": _variant("rov_tether_payout", ("duration_s = 60.0",
                                                        "duration_s = 3.0"),
                                  ("segments = 50", "segments = 10")),
    "ship_arm_aiming": _variant("ship_arm_aiming", ("duration_s = 60.0", "duration_s = 3.0"),
                                ("lead_in_s = 400.0", "lead_in_s = 100.0")),
    "ship_rov": _variant("ship_rov_deployed", ("duration_s = 120.0", "duration_s = 1.5"),
                         ("settle_s = 10.0", "settle_s = 0.5"),
                         ("lead_in_s = 100.0", "lead_in_s = 40.0")),
    "ship_arm_depths": _variant("ship_arm_depths", ("lead_in_s = 400.0", "lead_in_s = 60.0"),
                                ("ramp_s = 100.0", "ramp_s = 30.0"),
                                ("quick_lead_in_s = 200.0", "quick_lead_in_s = 60.0"),
                                ("duration_s = 30.0", "duration_s = 10.0")),
}

#: the dimension along which a kind's partial results are a prefix of the whole run's
PREFIX_DIM = {"ship_arm_depths": "case"}

#: kinds whose cases run one after the other (a case not started yet is absent)
CASE_BY_CASE = {"rov_camera_stabilised": "_locked", "ship_arm_aiming": "_undisturbed"}

#: wall time allowed from Ctrl-C to the results so far being on disk [s]: the run loop
#: polls the stop request every 0.2 s, the payout driver every output sample, the depth
#: study's Cummins integration every 32 steps (tests/reliability/
#: test_long_computations_stop.py measures these within a second); the save comes before
#: the figures. Generous bounds: the suite runs on a loaded machine.
CTRL_C_SAVE_S: dict[str, float] = {}
CTRL_C_SAVE_DEFAULT_S = 10.0

SEED = int(os.environ.get("SEAMANIP_KILL_SEED", time.time_ns() % 2**32))

_REFS: dict[str, tuple[xr.Dataset, float]] = {}


def test_every_kind_is_covered():
    assert set(RUNS) == set(KINDS), sorted(set(KINDS) ^ set(RUNS))


def _reference(kind: str, tmp: Path) -> tuple[Path, xr.Dataset, float]:
    """The scenario file and the uninterrupted run's results (as written and read back)."""
    f = tmp / f"{kind}.toml"
    f.write_text(RUNS[kind])
    if kind not in _REFS:
        t0 = time.monotonic()
        result = execute(load_scenario(f), figures=False)  # the data of `seamanip run`
        wall = time.monotonic() - t0
        assert result.complete, kind
        ref_file = write_netcdf(result.dataset, tmp / "ref" / "results.nc")
        with xr.open_dataset(ref_file, engine="h5netcdf") as ds:
            _REFS[kind] = (ds.load(), wall)
    return f, *_REFS[kind]


def _same(a: xr.Variable, b: xr.Variable) -> bool:
    if a.dtype.kind in "USO" and b.dtype.kind in "USO":  # labels: the width may differ
        return a.shape == b.shape and a.values.tolist() == b.values.tolist()
    return a.dtype == b.dtype and a.shape == b.shape and a.values.tobytes() == b.values.tobytes()


def _assert_prefix(kind: str, part: xr.Dataset, ref: xr.Dataset, why: str) -> int:
    """Every variable of ``part`` is the first entries of ``ref``'s; return the count kept."""
    dim = PREFIX_DIM.get(kind, "time")
    n, n_total = part.sizes[dim], ref.sizes[dim]
    names = set(part.variables)
    # complete = 1 only if the stop came after the last step (then it is the whole run)
    whole = n == n_total and names == set(ref.variables)
    assert part.attrs["complete"] == 0 or whole, (n, n_total, why)
    assert 1 <= n <= n_total, (n, n_total, why)
    if kind in CASE_BY_CASE:
        assert names <= set(ref.variables), (sorted(names - set(ref.variables)), why)
        first = {v for v in ref.variables if v.endswith(CASE_BY_CASE[kind])}
        assert first and first <= names, (sorted(first - names), why)
    else:
        assert names == set(ref.variables), (sorted(names ^ set(ref.variables)), why)
    exact = 0
    for name, v in part.variables.items():
        r = ref[name].variable
        if dim in v.dims:
            r = r.isel({dim: slice(0, n)})
        assert _same(v, r), f"{kind}: {name} differs from the uninterrupted run's first {n} " \
            f"entries along {dim} {why}"
        exact += dim in v.dims
    assert exact >= 2, f"{kind}: fewer than two series along {dim} checked {why}"
    return n


def _start(f: Path, out: Path, interval_s: float) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "seamanip", "run", str(f), "--out", str(out), "--quiet",
         "--checkpoint-interval", str(interval_s)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)


def _mtime(path: Path) -> int | None:
    try:
        return path.stat().st_mtime_ns
    except FileNotFoundError:
        return None


def _interrupt(f: Path, out: Path, wall: float, sig: int, rng: random.Random, why: str,
               interval_s: float = 0.1) -> tuple[subprocess.Popen, str, str, float, float]:
    """Start runs until one is hit by ``sig`` (at a random moment after its first
    checkpoint) before it finishes. Return it, its stdout and stderr, the wall time from
    the signal to the next save (``DIR.partial`` rewritten or ``DIR`` written) and to the
    exit."""
    partial = out.parent / f"{out.name}.partial" / "results.nc"
    span = wall  # how long a run goes on after its first checkpoint (first guess)
    for _attempt in range(6):
        p = _start(f, out, interval_s)
        t_sig = t_saved = None
        try:
            t_start = time.monotonic()
            while not partial.exists() and p.poll() is None:
                assert time.monotonic() - t_start < 600, why
                time.sleep(0.01)
            t_cp = time.monotonic()
            time.sleep(rng.uniform(0.0, 0.8 * span))
            if p.poll() is None:
                m0 = _mtime(partial)
                t_sig = time.monotonic()
                os.killpg(p.pid, sig)
                while p.poll() is None and t_saved is None:
                    if out.exists() or _mtime(partial) not in (m0, None):
                        t_saved = time.monotonic()
                    time.sleep(0.005)
        finally:
            so, se = p.communicate(timeout=300)
        t_end = time.monotonic()
        finished = p.returncode == 0 or (
            # SIGINT while the interpreter exits after the run (results written, complete):
            # Python ends an unhandled KeyboardInterrupt at exit with the signal itself
            p.returncode == -signal.SIGINT and so.strip().endswith(str(out))
            and (out / "results.nc").exists() and not partial.parent.exists()) or (
            # Ctrl-C after the last step (while the results were written): complete
            p.returncode == 130 and (out / "summary.json").exists()
            and json.loads((out / "summary.json").read_text())["complete"]) or (
            # SIGKILL after the results directory was renamed into place, before the exit:
            # the run was complete (the directory appears whole or not at all)
            p.returncode == -signal.SIGKILL and (out / "summary.json").exists()
            and json.loads((out / "summary.json").read_text())["complete"]
            and not partial.parent.exists())
        last = _attempt == 5 and sig == signal.SIGINT and p.returncode == 130
        if t_sig is not None and (not finished or last):  # (last: complete results kept)
            return p, so, se, (t_saved or t_end) - t_sig, t_end - t_sig
        assert finished, (p.returncode, se, why)  # finished before the signal: try earlier,
        span = min(span, t_end - t_cp) / 2  # within what this run took after its checkpoint
        shutil.rmtree(out)
    pytest.fail(f"the run always finished before the signal {why}")


@pytest.mark.parametrize("kind", sorted(RUNS))
def test_sigkill_at_a_random_moment_keeps_an_exact_prefix(tmp_path, kind):
    rng = random.Random(f"{SEED}-{kind}-kill")
    f, ref, wall = _reference(kind, tmp_path)
    out = tmp_path / "killed"
    why = f"(SEAMANIP_KILL_SEED={SEED}, reference wall time {wall:.2f} s)"
    p, _, se, _, _ = _interrupt(f, out, wall, signal.SIGKILL, rng, why)
    assert p.returncode == -signal.SIGKILL, (p.returncode, se, why)
    assert not out.exists(), f"a killed run left a results directory {why}"
    with xr.open_dataset(tmp_path / "killed.partial" / "results.nc", engine="h5netcdf") as ds:
        part = ds.load()
    n = _assert_prefix(kind, part, ref, why)
    dim = PREFIX_DIM.get(kind, "time")
    print(f"{kind}: killed at {n}/{ref.sizes[dim]} {dim} entries {why}")


@pytest.mark.parametrize("kind", sorted(RUNS))
def test_ctrl_c_at_a_random_moment_keeps_an_exact_prefix(tmp_path, kind):
    rng = random.Random(f"{SEED}-{kind}-int")
    f, ref, wall = _reference(kind, tmp_path)
    out = tmp_path / "stopped"
    why = f"(SEAMANIP_KILL_SEED={SEED}, reference wall time {wall:.2f} s)"
    # no checkpoint after the first: the next write after the signal is the stop's save
    p, so, se, saved, latency = _interrupt(f, out, wall, signal.SIGINT, rng, why,
                                           interval_s=1e4)
    assert p.returncode == 130, (p.returncode, se, why)
    assert "Traceback" not in se, (se, why)
    assert not (tmp_path / "stopped.partial").exists(), (so, se, why)
    with xr.open_dataset(out / "results.nc", engine="h5netcdf") as ds:
        part = ds.load()
    n = _assert_prefix(kind, part, ref, why)
    bound = CTRL_C_SAVE_S.get(kind, CTRL_C_SAVE_DEFAULT_S)
    if part.attrs["complete"] == 0:  # (else the signal came after the last step)
        assert saved < bound, f"{kind}: {saved:.1f} s from Ctrl-C to the save {why}"
    dim = PREFIX_DIM.get(kind, "time")
    print(f"{kind}: Ctrl-C kept {n}/{ref.sizes[dim]} {dim} entries, saved {saved:.2f} s and "
          f"exit {latency:.2f} s after the signal {why}")
