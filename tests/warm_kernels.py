"""Compile (or load from numba's cache) the kernels the suite uses, before the tests run.

Not a test module: ``tests/conftest.py`` runs it in subprocesses at the start of a session
(before pytest-xdist starts its workers), so that every worker and every ``seamanip run``
subprocess of the suite loads the compiled kernels from numba's on-disk cache instead of
each compiling its own copy (the coupled ROV kernels alone take 1-3 minutes on a 2-core
machine). It runs a short scenario of each named kind through ``seamanip run``'s code
(no figures), which exercises the same argument types as the tests.

Run: ``python tests/warm_kernels.py NAME [NAME ...]``: a name of :data:`SHORT` runs that
short scenario (written into a temporary directory); ``stabiliser`` loads the
camera-stabiliser kernel alone.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

SCEN = Path(__file__).resolve().parents[1] / "scenarios"

#: kind -> (shipped scenario, TOML appended: a run of a fraction of a second)
SHORT = {
    "rov_camera": ("rov_camera_pan_tether", "[simulation]\nduration_s = 0.2\n"),
    "rov_camera_case1": ("rov_camera_pan", "[simulation]\nduration_s = 0.2\n"),
    "assembly": ("assembly_bluerov2_arm", "[simulation]\nduration_s = 0.2\n"),
    "ship_rov": ("ship_rov_deployed", "[simulation]\nduration_s = 0.2\nsettle_s = 0.1\n"
                 "[sea]\nlead_in_s = 40.0\n"),
    "rov_camera_stabilised": ("rov_camera_stabilised", "[simulation]\nduration_s = 0.2\n"),
    "rov_tether_payout": ("rov_tether_payout", "[simulation]\nduration_s = 0.2\n"),
    "ship_arm_aiming": ("ship_arm_aiming", "[simulation]\nduration_s = 1.0\nsettle_s = 0.5\n"
                        "[sea]\nlead_in_s = 100.0\n"),
}


def main(kinds: list[str]) -> None:
    """Run the short scenario of each kind in ``kinds``."""
    from seamanip.scenarios.load import load_scenario
    from seamanip.scenarios.run import execute

    with tempfile.TemporaryDirectory() as tmp:
        for k in kinds:
            if k == "stabiliser":  # the camera-stabiliser kernel alone (no plant)
                from seamanip.control.kernels import ensure_loaded
                from seamanip.dynamics.kernels import pack_chain
                from seamanip.systems.rmp import paper000_rmp

                t0 = time.perf_counter()
                ensure_loaded(pack_chain(paper000_rmp().chain))
                print(f"{k}: {time.perf_counter() - t0:.1f} s", flush=True)
                continue
            base, extra = SHORT[k]
            f = Path(tmp) / f"{k}.toml"
            f.write_text(f'extends = "{SCEN / (base + ".toml")}"\n{extra}')
            t0 = time.perf_counter()
            execute(load_scenario(f, allow_outside=True), figures=False)
            print(f"{k}: {time.perf_counter() - t0:.1f} s", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
