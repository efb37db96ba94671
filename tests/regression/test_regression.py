"""Every ready-made scenario against its stored regression fixture.

The fixtures (``fixtures/<scenario>.nc``, written by ``make_fixtures.py``) hold decimated
outputs and the numeric summary of each file in ``scenarios/`` as computed before the
run-loop refactor. Cheap scenarios rerun whole and must agree to 1e-9 relative (variables
relative to their largest magnitude; summary values relative to themselves, with an
absolute floor of 1e-12 for values that are rounding noise around zero). The expensive
ones rerun over a shortened duration and must reproduce the fixture's prefix (the runs are
causal: fixed steps exactly, adaptive steps until the last one before the shortened end).
Intentional changes regenerate the fixture and are named in the commit that does it.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(HERE))
import make_fixtures as mf  # noqa: E402

RTOL = 1e-9
#: absolute floor of the summary comparison (e.g. a roll of 1e-15 deg that should be 0)
SUMMARY_ATOL = 1e-12

#: scenario -> (dotted duration field, shortened duration [s], time margin before it [s])
SHORTENED: dict[str, tuple[str, float, float]] = {}

#: scenarios whose fixture itself is a shortened run (compared whole, summary included)
SHORT_FIXTURE = mf.SHORT_FIXTURE

SCENARIOS = sorted(p.stem for p in (ROOT / "scenarios").glob("*.toml"))


def _run(name: str):
    import dataclasses

    from seamanip.scenarios.load import load_scenario, set_path, validate_table
    from seamanip.scenarios.run import execute

    path = ROOT / "scenarios" / f"{name}.toml"
    if name in SHORT_FIXTURE:
        return mf.run_scenario(path)
    sc = load_scenario(path)
    if name in SHORTENED:
        key, T, _ = SHORTENED[name]
        table = set_path(dict(sc.table), key, T)
        _, cfg = validate_table(table, path)
        sc = dataclasses.replace(sc, config=cfg, table=table)
    res = execute(sc, figures=False)
    return mf.decimate(res.dataset), mf.flat_summary(res.summary)


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    scale = np.nanmax(np.abs(b)) if b.size else 0.0
    if not b.size:
        return 0.0
    if scale == 0.0:
        return float(np.nanmax(np.abs(a)))
    return float(np.nanmax(np.abs(a - b)) / scale)


def test_every_scenario_has_a_fixture():
    missing = [n for n in SCENARIOS if not (HERE / "fixtures" / f"{n}.nc").is_file()]
    assert not missing, f"no regression fixture for {missing}: run make_fixtures.py"
    assert len(SCENARIOS) >= 9


@pytest.mark.parametrize("name", SCENARIOS)
def test_scenario_reproduces_its_fixture(name):
    ref = xr.load_dataset(HERE / "fixtures" / f"{name}.nc", engine="h5netcdf")
    ds, summ = _run(name)
    short = SHORTENED.get(name)
    bad = []
    for v in ref.data_vars:
        assert v in ds, f"{name}: variable {v!r} of the fixture is no longer written"
        a, b = ds[v], ref[v]
        if short is not None and "time" in b.dims:
            t_max = short[1] - short[2]
            b = b.sel(time=b["time"] <= t_max + 1e-9)
            a = a.sel(time=b["time"].values, method="nearest")
            np.testing.assert_allclose(a["time"].values, b["time"].values, rtol=0, atol=1e-9)
        elif short is not None:
            continue  # a whole-run quantity of a shortened run
        a, b = np.asarray(a.values, float), np.asarray(b.values, float)
        assert a.shape == b.shape, f"{name}: {v!r} has shape {a.shape}, fixture {b.shape}"
        e = _rel(a, b)
        if not e <= RTOL:
            bad.append(f"{v}: {e:.3g}")
    assert not bad, f"{name}: variables differ beyond {RTOL:g} relative: {bad}"
    if short is None:
        ref_summ = json.loads(ref.attrs["summary_json"])
        diffs = []
        for k, v in ref_summ.items():
            assert k in summ, f"{name}: summary value {k!r} is no longer reported"
            # relative, with an absolute floor for values that are rounding noise around 0
            if abs(summ[k] - v) > RTOL * abs(v) + SUMMARY_ATOL:
                diffs.append(f"{k}: {summ[k]!r} vs {v!r}")
        assert not diffs, f"{name}: summary differs: {diffs}"
