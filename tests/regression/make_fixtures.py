"""Store decimated outputs of every ready-made scenario as regression fixtures.

Run from the repository root (``python tests/regression/make_fixtures.py [NAME ...]``).
Each scenario in ``scenarios/`` is run whole, as ``seamanip run`` would (no quick mode),
and every numeric variable of its dataset is kept at about ``N_KEEP`` evenly spaced time
samples, with the numeric summary values, in ``tests/regression/fixtures/<name>.nc``.
``test_regression.py`` reruns the scenarios and compares them with these files.

Regenerate only for an intentional change of results, and name the change and its cause
in the commit message.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np
import xarray as xr

ROOT = Path(__file__).resolve().parents[2]
FIXTURES = Path(__file__).resolve().parent / "fixtures"
N_KEEP = 200


def decimate(ds: xr.Dataset) -> xr.Dataset:
    """Numeric variables only, thinned to about ``N_KEEP`` samples along each time axis."""
    keep = {}
    for name, var in ds.data_vars.items():
        if var.dtype.kind not in "fiub":
            continue
        keep[name] = var.astype(np.float64) if var.dtype.kind == "b" else var
    out = xr.Dataset(keep)
    for dim in out.dims:
        if "time" in str(dim) and out.sizes[dim] > N_KEEP:
            step = int(np.ceil(out.sizes[dim] / N_KEEP))
            out = out.isel({dim: slice(None, None, step)})
    return out


def flat_summary(obj, prefix: str = "") -> dict[str, float]:
    """Numeric leaves of a summary dict by dotted key."""
    out: dict[str, float] = {}
    if isinstance(obj, dict):
        for k, v in obj.items():
            out.update(flat_summary(v, f"{prefix}{k}."))
    elif isinstance(obj, list | tuple):
        for i, v in enumerate(obj):
            out.update(flat_summary(v, f"{prefix}{i}."))
    elif isinstance(obj, bool):
        out[prefix[:-1]] = float(obj)
    elif isinstance(obj, int | float) and obj is not None:
        out[prefix[:-1]] = float(obj)
    return out


#: scenarios stored over a shortened duration [s] (added after the run-loop refactor; the
#: test reruns them over the same duration): slow ones, or one tested equal to another
SHORT_FIXTURE = {"assembly_bluerov2_arm": 2.0, "assembly_ship_platform": 3.0,
                 "assembly_paper000_case2": 5.0,
                 # regenerated after the refactor, shortened (intentional changes named in
                 # the commit: the fast multirate implementation, exact fixed steps)
                 "rov_camera_stabilised": 5.0, "ship_arm_aiming": 6.0,
                 # the ship -> umbilical -> ROV chain (1-2x real time): 2 s past the 10 s
                 # settling time, so that the summary is computed
                 "ship_rov_deployed": 12.0, "ship_rov_lowering": 12.0,
                 "ship_rov_operability": 12.0}

#: summary keys that measure the machine, not the physics
VOLATILE = ("wall_time", "real_time_factor", "cpu_time", "wall_s", "speed")


def run_scenario(path: Path):
    """Run ``path`` whole; return (decimated dataset, numeric summary)."""
    from seamanip.scenarios.load import load_scenario
    from seamanip.scenarios.run import execute

    sc = load_scenario(path)
    if path.stem in SHORT_FIXTURE:
        import dataclasses

        from seamanip.scenarios.load import set_path, validate_table

        table = set_path(dict(sc.table), "simulation.duration_s", SHORT_FIXTURE[path.stem])
        _, cfg = validate_table(table, path)
        sc = dataclasses.replace(sc, config=cfg, table=table)
    res = execute(sc, figures=False)
    summ = {k: v for k, v in flat_summary(res.summary).items()
            if not any(s in k for s in VOLATILE)}
    return decimate(res.dataset), summ


def main(names: list[str]) -> None:
    files = sorted((ROOT / "scenarios").glob("*.toml"))
    if names:
        files = [f for f in files if f.stem in names]
    FIXTURES.mkdir(parents=True, exist_ok=True)
    for f in files:
        w = time.perf_counter()
        ds, summ = run_scenario(f)
        ds.attrs["summary_json"] = json.dumps(summ, sort_keys=True)
        ds.attrs["scenario"] = f.name
        ds.to_netcdf(FIXTURES / f"{f.stem}.nc", engine="h5netcdf")
        print(f"{f.stem}: {len(ds.data_vars)} variables, {time.perf_counter() - w:.1f} s",
              flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
