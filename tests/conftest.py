"""Session set-up: compile the numba kernels once, before pytest-xdist starts its workers.

Without it each xdist worker and each ``seamanip run`` subprocess the suite starts would
compile the same kernels while numba's on-disk cache is still empty (the coupled ROV
kernels take 1-3 minutes of one core). Here the controller process runs
``tests/warm_kernels.py`` in two subprocesses, one per core, and waits for them; later
processes load the cache. Skipped when the kernels' cache entries exist already and when
the tests run in one process (``-n 0``: it compiles only the kernels its tests use). A failed
warm-up is reported and the tests run anyway (they then show the same failure).
"""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import pytest

WARM = Path(__file__).with_name("warm_kernels.py")

#: two groups, one per core: the coupled ROV kernels first (the longest compile), and the
#: kernels the other kinds add
GROUPS = (["rov_camera", "rov_camera_case1", "assembly", "ship_rov", "rov_camera_stabilised"],
          ["stabiliser", "rov_tether_payout", "ship_arm_aiming"])


def _all_cached() -> bool:
    from seamanip.control.kernels import stabiliser_step
    from seamanip.kernel_cache import is_cached
    from seamanip.systems.signal_kernels import rov_signals
    from seamanip.vehicles.coupled_kernels import run_multirate

    return all(is_cached(k) for k in (run_multirate, stabiliser_step, rov_signals))


def pytest_sessionstart(session: pytest.Session) -> None:
    """Warm numba's cache in the controller process (not in xdist workers)."""
    if hasattr(session.config, "workerinput"):
        return
    # one process (-n 0) compiles only what its tests need, and nothing twice
    if not session.config.getoption("numprocesses", None) or _all_cached():
        return
    tr = session.config.pluginmanager.get_plugin("terminalreporter")
    say = tr.write_line if tr is not None else print
    say("compiling the numba kernels once for all test processes (first run on this "
        "machine only, about 2 minutes)...")
    t0 = time.monotonic()
    procs = [subprocess.Popen([sys.executable, str(WARM), *g], stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True) for g in GROUPS]
    for p in procs:
        out, _ = p.communicate()
        if p.returncode != 0:
            say(f"kernel warm-up failed (exit {p.returncode}); the tests run anyway:\n"
                + out[-3000:])
    say(f"kernels compiled in {time.monotonic() - t0:.0f} s")
