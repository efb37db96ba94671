"""Parameter studies: the ``[sweep]`` table of a scenario, run case by case on Dask.

A sweep varies any parameters of a scenario, named by their dotted path in the file::

    [sweep.grid]                      # cartesian product of all grid parameters
    "sea.Hs_m" = [1.0, 2.0, 3.0]      # explicit values
    "sea.Tp_s" = { linspace = [6.0, 12.0, 4] }     # start, stop, number of values
    "tether.segments" = { range = [10, 50, 10] }    # integers start <= n < stop, step

    [sweep.random]                    # `samples` draws, combined with every grid point
    samples = 20
    seed = 0                          # of the draws (default 0): the plan is reproducible
    "waves.seed" = { integers = [0, 1000000] }     # lo <= n < hi
    "controller.kp" = { uniform = [1.0, 10.0] }    # also normal = [mean, std],
                                                    # loguniform = [lo, hi], choice = [...]

Unquoted dotted keys (``sea.Hs_m = [...]``, which TOML reads as nested tables) work too.
A parameter inside a catalogue reference (``vehicle = "paper000"`` and ``vehicle.mass_kg``
swept) turns the reference into ``{from = "paper000", mass_kg = ...}``.

Every case is validated before anything runs (one :class:`ScenarioError` names the case
and the field). Cases run on a ``dask.distributed`` cluster -- a local cluster of worker
processes by default, the scheduler at ``--scheduler ADDRESS``, or batch jobs of workers
submitted to Slurm or PBS (``--cluster``, the ``[sweep.cluster]`` table:
:mod:`seamanip.studies.cluster`). Results come back to the
client, which stores each case as soon as it finishes in ``DIR/cases/<case_id>/``
(``results.nc`` and ``summary.json``, written atomically); ``case_id`` is a hash of the
case's parameter values. Rerunning the same sweep into ``DIR`` computes only the cases not
stored yet. A worker process that dies is restarted by its nanny and the scheduler reruns
the cases it held (``distributed.scheduler.allowed-failures`` times, default 3). ``DIR``
also holds ``sweep.json`` (the plan and the hash of the base scenario, so that a different
base scenario is not mixed into the same directory), ``failed.json`` (the cases whose last
attempt failed, which ``--retry-failed`` reruns alone), ``sweep.nc``: the scalars of every
case's summary over the swept dimensions (:func:`combine`), and, when the summaries allow
them, ``envelope.nc`` and ``exceedance.nc`` (:func:`write_studies`). The client forgets
each case once stored, and :func:`write_time_series` combines the time series one case at a
time, so the size of a study is bounded by the disk, not by the memory.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import os
import shutil
import signal
import threading
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr
from pydantic import BaseModel

import seamanip
from seamanip.scenarios import output
from seamanip.scenarios.limits import MAX_CASES, check_resources
from seamanip.scenarios.load import (
    LAYER_KEYS,
    Scenario,
    ScenarioError,
    model_classes,
    set_path,
    validate_table,
)
from seamanip.scenarios.output import write_netcdf, write_text_atomic
from seamanip.scenarios.run import execute, json_ready, results_dataset
from seamanip.studies.cluster import ClusterConfig, cluster_config

__all__ = [
    "Case",
    "SweepPlan",
    "combine",
    "dry_run",
    "load_case_summaries",
    "plan_sweep",
    "recorded_failures",
    "run_case",
    "run_sweep",
    "sweep_status",
    "units_from_key",
    "write_time_series",
]

_GRID_SPECS = ("linspace", "range")
_RANDOM_SPECS = ("uniform", "normal", "loguniform", "integers", "choice")


@dataclass(frozen=True)
class Case:
    """One case of a sweep.

    Attributes
    ----------
    case_id : str
        16 hex digits: SHA-256 of the canonical JSON of ``params``.
    params : dict
        Dotted parameter path -> value of this case.
    grid_index : tuple of int
        Index of the case in each grid dimension (in :attr:`SweepPlan.grid` order).
    sample : int or None
        Index of the random sample (None without a random section).
    table : dict
        The full scenario table of the case (base with ``params`` set, no sweep).
    """

    case_id: str
    params: dict[str, Any]
    grid_index: tuple[int, ...]
    sample: int | None
    table: dict[str, Any] = field(repr=False)


@dataclass(frozen=True)
class SweepPlan:
    """A validated sweep.

    Attributes
    ----------
    scenario : Scenario
        The base scenario.
    grid : dict
        Grid parameter -> list of values (cartesian product).
    random : dict
        Random parameter -> list of ``samples`` drawn values.
    n_samples : int
        Random samples per grid point (0 without a random section).
    cases : list of Case
    base_hash : str
        SHA-256 of the base scenario table (without the sweep).
    cluster : ClusterConfig or None
        The ``[sweep.cluster]`` table (batch jobs for ``--cluster``), if any.
    """

    scenario: Scenario
    grid: dict[str, list[Any]]
    random: dict[str, list[Any]]
    n_samples: int
    cases: list[Case]
    base_hash: str
    cluster: ClusterConfig | None = None

    @property
    def parameters(self) -> list[str]:
        """All swept parameter paths."""
        return [*self.grid, *self.random]


def _canonical(obj: Any) -> str:
    return json.dumps(json_ready(obj), sort_keys=True, separators=(",", ":"), default=str)


def case_id(params: Mapping[str, Any]) -> str:
    """Hash of a case's parameters (16 hex digits of SHA-256 of their canonical JSON).

    Parameters
    ----------
    params : mapping
        Parameter path -> value of one case.

    Returns
    -------
    str
        16 hexadecimal digits, stable across runs and machines.
    """
    return hashlib.sha256(_canonical(params).encode()).hexdigest()[:16]


def _py(v: Any) -> Any:
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, np.floating):
        return float(v)
    return v


def _is_section(model: type[BaseModel] | None, path: str) -> bool:
    """True if ``path`` names a sub-table (a nested model) of the kind's Config."""
    cur = model
    for part in path.split("."):
        if cur is None or part not in cur.model_fields:
            return False
        cands = model_classes(cur.model_fields[part].annotation)
        cur = cands[0] if cands else None
    return cur is not None


def _flatten(
    table: Mapping[str, Any], specs: tuple[str, ...], model: type[BaseModel] | None,
    prefix: str = "",
) -> dict[str, Any]:
    """Flatten nested tables (unquoted dotted keys) down to parameter specs.

    A table is descended into only where the kind's Config has a section of that name, so
    that ``sea.Hs_m = {linspace = [...]}`` and a misspelt ``{lin = [...]}`` both stay
    parameter specifications (the second then gets a clear error).
    """
    out: dict[str, Any] = {}
    for k, v in table.items():
        path = f"{prefix}{k}"
        if (isinstance(v, Mapping) and v and not (set(v) & set(specs))
                and _is_section(model, path)):
            out.update(_flatten(v, specs, model, path + "."))
        else:
            out[path] = v
    return out


def _is_num(x: Any) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x)


def _too_many(n: int, where: str, file: Path, what: str, allow_large: bool) -> None:
    if n > MAX_CASES and not allow_large:
        raise ScenarioError(f"{what} too large ({n})", file=file, field=where, value=n,
                            allowed=f"at most {MAX_CASES}, or --allow-large to lift this bound")


def _grid_values(path: str, spec: Any, file: Path, allow_large: bool = False) -> list[Any]:
    where = f"sweep.grid.{path}"
    allowed = ("an array of values, {linspace = [start, stop, num]} or "
               "{range = [start, stop]} / {range = [start, stop, step]}")
    if isinstance(spec, list):
        if not spec:
            raise ScenarioError("empty list of values", file=file, field=where, value=spec,
                                allowed=allowed)
        return [_py(v) for v in spec]
    if isinstance(spec, Mapping) and len(spec) == 1:
        (name, a), = spec.items()
        if name == "linspace" and isinstance(a, list) and len(a) == 3 and all(map(_is_num, a)) \
                and isinstance(a[2], int) and not isinstance(a[2], bool) and a[2] >= 1:
            _too_many(a[2], where, file, "number of values", allow_large)
            return [float(v) for v in np.linspace(a[0], a[1], a[2])]
        if name == "range" and isinstance(a, list) and len(a) in (2, 3) and all(
                isinstance(x, int) and not isinstance(x, bool) for x in a):
            if len(a) == 3 and a[2] == 0:
                raise ScenarioError("range step is 0", file=file, field=where, value=a,
                                    allowed="{range = [start, stop, step]} with step != 0")
            r = range(*a)
            _too_many(len(r), where, file, "number of values", allow_large)
            if len(r):
                return list(r)
        if name in _GRID_SPECS:
            raise ScenarioError(f"bad {name} specification", file=file, field=where, value=a,
                                allowed=allowed + " (linspace num >= 1; range not empty)")
    raise ScenarioError("bad grid specification", file=file, field=where, value=spec,
                        allowed=allowed)


def _random_values(path: str, spec: Any, n: int, rng: np.random.Generator,
                   file: Path) -> list[Any]:
    where = f"sweep.random.{path}"
    allowed = ("one of {uniform = [lo, hi]}, {normal = [mean, std]}, {loguniform = [lo, hi]}"
               " (0 < lo), {integers = [lo, hi]} (lo <= n < hi), {choice = [values...]}")
    if not (isinstance(spec, Mapping) and len(spec) == 1):
        raise ScenarioError("bad random specification", file=file, field=where, value=spec,
                            allowed=allowed)
    (name, a), = spec.items()
    ok2 = isinstance(a, list) and len(a) == 2 and all(map(_is_num, a))
    if name == "uniform" and ok2 and a[0] < a[1]:
        return [float(v) for v in rng.uniform(a[0], a[1], n)]
    if name == "normal" and ok2 and a[1] >= 0:
        return [float(v) for v in rng.normal(a[0], a[1], n)]
    if name == "loguniform" and ok2 and 0 < a[0] < a[1]:
        return [float(v) for v in np.exp(rng.uniform(np.log(a[0]), np.log(a[1]), n))]
    if name == "integers" and ok2 and all(isinstance(x, int) for x in a) and a[0] < a[1]:
        return [int(v) for v in rng.integers(a[0], a[1], n)]
    if name == "choice" and isinstance(a, list) and a:
        return [_py(a[i]) for i in rng.integers(0, len(a), n)]
    raise ScenarioError(f"bad random specification {name!r}", file=file, field=where, value=a,
                        allowed=allowed)


def plan_sweep(scenario: Scenario, *, allow_large: bool = False) -> SweepPlan:
    """Expand and validate the ``[sweep]`` table of a scenario.

    Sizes are checked before any value is generated: at most
    :data:`~seamanip.scenarios.limits.MAX_CASES` values per grid axis, random samples and
    cases in all, and every case within the resource bounds of
    :func:`~seamanip.scenarios.limits.check_resources` (``allow_large`` lifts both).

    Parameters
    ----------
    scenario : Scenario
        Loaded scenario with a ``sweep`` table.
    allow_large : bool
        Lift the size bounds (``--allow-large``).

    Returns
    -------
    SweepPlan

    Raises
    ------
    ScenarioError
        Bad sweep table, or a case that does not validate (the message names the case).
    """
    file = scenario.path
    sw = scenario.sweep
    if not isinstance(sw, Mapping):
        raise ScenarioError("wrong type", file=file, field="sweep", value=sw,
                            allowed="a [sweep] table with [sweep.grid] and/or [sweep.random]")
    unknown = set(sw) - {"grid", "random", "cluster"}
    if unknown:
        import difflib

        k = sorted(unknown)[0]
        close = difflib.get_close_matches(k, ["grid", "random", "cluster"], n=1)
        raise ScenarioError("unknown key" + (f" (did you mean {close[0]!r}?)" if close else ""),
                            file=file, field=f"sweep.{k}",
                            allowed="known keys: grid, random, cluster")
    cluster = cluster_config(sw["cluster"], file) if "cluster" in sw else None
    grid_t = sw.get("grid", {})
    rand_t = dict(sw.get("random", {}))
    for name, t in (("grid", grid_t), ("random", rand_t)):
        if not isinstance(t, Mapping):
            raise ScenarioError("wrong type", file=file, field=f"sweep.{name}", value=t,
                                allowed="a table of parameter = specification")
    model = scenario.module.Config
    grid = {p: _grid_values(p, s, file, allow_large)
            for p, s in _flatten(grid_t, _GRID_SPECS, model).items()}
    n_samples = 0
    random: dict[str, list[Any]] = {}
    if rand_t:
        n_samples = rand_t.pop("samples", None)
        seed = rand_t.pop("seed", 0)
        if not (isinstance(n_samples, int) and not isinstance(n_samples, bool) and n_samples > 0):
            raise ScenarioError("missing or bad" if n_samples is None else "out of range",
                                file=file, field="sweep.random.samples",
                                value=ScenarioError.NO_VALUE if n_samples is None else n_samples,
                                allowed="an integer > 0")
        _too_many(n_samples, "sweep.random.samples", file, "number of samples", allow_large)
        if not (isinstance(seed, int) and not isinstance(seed, bool) and 0 <= seed < 2**63):
            raise ScenarioError("out of range", file=file, field="sweep.random.seed", value=seed,
                                allowed="an integer >= 0")
        rng = np.random.default_rng(seed)
        specs = _flatten(rand_t, _RANDOM_SPECS, model)
        if not specs:
            raise ScenarioError("no random parameters", file=file, field="sweep.random",
                                allowed="parameter = {uniform = [lo, hi]} etc.")
        random = {p: _random_values(p, s, n_samples, rng, file) for p, s in specs.items()}
    both = set(grid) & set(random)
    if both:
        raise ScenarioError("parameter both in grid and random", file=file,
                            field=f"sweep.random.{sorted(both)[0]}", allowed="one of the two")
    params_all = [*grid, *random]
    if not params_all:
        raise ScenarioError("nothing to sweep", file=file, field="sweep",
                            allowed="at least one parameter in [sweep.grid] or [sweep.random]")
    for p in params_all:
        if p.split(".")[0] in LAYER_KEYS or p == "kind":
            raise ScenarioError("cannot be swept", file=file, field=f"sweep: {p}",
                                allowed="a parameter of the kind's Config")
    n_cases = math.prod(len(v) for v in grid.values()) * max(n_samples, 1)
    _too_many(n_cases, "sweep", file, "number of cases", allow_large)
    base = {k: v for k, v in scenario.table.items() if k != "sweep"}
    base_hash = hashlib.sha256(_canonical(base).encode()).hexdigest()
    cases: list[Case] = []
    samples = range(n_samples) if n_samples else [None]
    for gi in itertools.product(*(range(len(v)) for v in grid.values())):
        for s in samples:
            params = {p: grid[p][i] for p, i in zip(grid, gi, strict=True)}
            if s is not None:
                params.update({p: random[p][s] for p in random})
            table = base
            for p, v in params.items():
                table = set_path(table, p, v)
            label = ", ".join(f"{p}={v!r}" for p, v in params.items())
            try:
                _, cfg = validate_table(table, file)
                check_resources(cfg, file, allow_large=allow_large)
            except ScenarioError as e:
                e.message = f"{e.message} [in sweep case {label}]"
                raise ScenarioError(e.message, file=e.file, field=e.field, value=e.value,
                                    allowed=e.allowed) from None
            cases.append(Case(case_id(params), params, tuple(gi), s, table))
    ids = [c.case_id for c in cases]
    if len(set(ids)) != len(ids):
        raise ScenarioError("two cases have the same parameters", file=file, field="sweep",
                            allowed="distinct values (check repeated grid values or samples)")
    return SweepPlan(scenario, grid, random, n_samples, cases, base_hash, cluster)


# --- running -------------------------------------------------------------------------------


def run_case(table: dict[str, Any], file: str, text: str) -> dict[str, Any]:
    """Run one case (on a worker): validate, execute, return dataset and summary.

    Parameters
    ----------
    table : dict
        The case's scenario table.
    file : str
        The scenario file (for messages and provenance).
    text : str
        The base scenario file's text (embedded in the case's results).

    Returns
    -------
    dict
        ``{"dataset": xarray.Dataset (with provenance attributes), "summary": dict,
        "complete": bool, "wall_time_s": float, "pid": int}``.
    """
    t0 = time.perf_counter()
    module, cfg = validate_table(table, file)
    sc = Scenario(Path(file), text, table, str(table["kind"]), module, cfg, [Path(file)])
    result = execute(sc, figures=False)
    ds = results_dataset(sc, result)
    return {"dataset": ds, "summary": json_ready(result.summary), "complete": result.complete,
            "wall_time_s": time.perf_counter() - t0, "pid": os.getpid()}


def _store_case(out: Path, case: Case, payload: Mapping[str, Any]) -> None:
    cases = out / "cases"
    tmp = cases / f".{case.case_id}.tmp-{os.getpid()}"
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    ds = payload["dataset"]
    ds.attrs["case_id"] = case.case_id
    ds.attrs["case_parameters"] = _canonical(case.params)
    write_netcdf(ds, tmp / "results.nc")
    summary = {
        "case_id": case.case_id,
        "parameters": case.params,
        "complete": bool(payload["complete"]),
        "wall_time_s": round(float(payload["wall_time_s"]), 3),
        "results": payload["summary"],
    }
    write_text_atomic(tmp / "summary.json", json.dumps(json_ready(summary), indent=2) + "\n")
    target = cases / case.case_id
    if target.exists():
        shutil.rmtree(target)
    os.replace(tmp, target)


#: Largest case ``summary.json`` read [bytes].
MAX_SUMMARY_BYTES = 16 * 1024**2


def _read_summary(f: Path) -> dict[str, Any] | None:
    """A case's summary.json, or None if missing, too large, not JSON or not a table."""
    try:
        if not f.is_file() or f.stat().st_size > MAX_SUMMARY_BYTES:
            return None
        s = json.loads(f.read_bytes())
    except (OSError, ValueError, RecursionError):
        return None
    if not isinstance(s, dict) or not isinstance(s.get("results"), dict):
        return None
    return s


def _results_ok(f: Path) -> bool:
    """True if ``f`` is a complete HDF5 file within the bounds of untrusted results.

    A truncated file fails to open; a small file whose variables declare more than
    :func:`~seamanip.scenarios.output.open_results` would load (``min(
    MAX_RESULTS_DECLARED_BYTES, MAX_EXPANSION x size + 64 MiB)``) is refused too, so
    that it is recomputed instead of being kept as a stored case that nothing can read.
    """
    try:
        if not f.is_file() or f.stat().st_size > output.MAX_RESULTS_FILE_BYTES:
            return False
        with open(f, "rb") as fh:
            if fh.read(8) != b"\x89HDF\r\n\x1a\n":
                return False
        import h5py

        limit = min(output.MAX_RESULTS_DECLARED_BYTES,
                    output.MAX_EXPANSION * f.stat().st_size + 64 * 1024**2)
        with h5py.File(f, "r") as h:
            h.attrs.get("case_id")
            declared = 0

            def add(_name: str, obj: object) -> None:
                nonlocal declared
                if isinstance(obj, h5py.Dataset):
                    declared += math.prod(obj.shape or ()) * max(obj.dtype.itemsize, 1)

            h.visititems(add)
        return declared <= limit
    except Exception:  # noqa: BLE001  (h5py raises several types on damaged files)
        return False


def _stored(out: Path, case: Case) -> bool:
    """True if the case's results are stored intact (a corrupt case is recomputed)."""
    d = out / "cases" / case.case_id
    s = _read_summary(d / "summary.json")
    return (s is not None and s.get("case_id") == case.case_id
            and _results_ok(d / "results.nc"))


def _manifest(plan: SweepPlan) -> dict[str, Any]:
    return {
        "scenario_file": str(plan.scenario.path),
        "kind": plan.scenario.kind,
        "base_hash": plan.base_hash,
        "seamanip_version": seamanip.__version__,
        "grid": plan.grid,
        "random": plan.random,
        "n_samples": plan.n_samples,
        "cases": [{"case_id": c.case_id, "parameters": c.params} for c in plan.cases],
    }


def _check_dir(plan: SweepPlan, out: Path, force: bool) -> bool:
    """Check (read-only) that ``out`` can take this sweep; True if stored cases must go."""
    man = out / "sweep.json"
    if out.exists() and not out.is_dir():
        raise ScenarioError("output path is a file", file=out, allowed="a directory path")
    if man.exists():
        old = _read_summary_like(man)
        if old is None:
            if not force:
                raise ScenarioError(
                    "sweep.json is damaged (not a readable sweep plan)", file=man,
                    allowed="--force to discard the stored cases and start over, or a new "
                    "directory")
            return True
        if old.get("base_hash") != plan.base_hash:
            if not force:
                raise ScenarioError(
                    "directory holds a sweep of a different base scenario", file=out,
                    allowed="the same scenario (to resume), a new directory, or --force",
                )
            return True
    elif out.exists() and any(out.iterdir()):
        raise ScenarioError("output directory exists and is not a sweep directory", file=out,
                            allowed="a new or empty directory (--force only starts over in "
                            "a sweep directory)")
    return False


def _read_summary_like(f: Path) -> dict[str, Any] | None:
    try:
        if not f.is_file() or f.stat().st_size > 64 * MAX_SUMMARY_BYTES:
            return None
        d = json.loads(f.read_bytes())
    except (OSError, ValueError, RecursionError):
        return None
    return d if isinstance(d, dict) else None


def _prepare_dir(plan: SweepPlan, out: Path, discard: bool) -> None:
    """Create ``out/cases``, drop leftovers (and stored cases if ``discard``), write the plan."""
    if discard:
        shutil.rmtree(out / "cases", ignore_errors=True)
        (out / FAILED_FILE).unlink(missing_ok=True)
    (out / "cases").mkdir(parents=True, exist_ok=True)
    for leftover in (out / "cases").glob(".*.tmp-*"):  # from a killed run
        shutil.rmtree(leftover, ignore_errors=True)
    write_text_atomic(out / "sweep.json", json.dumps(json_ready(_manifest(plan)), indent=1)
                      + "\n")


def _client(scheduler: str | None, n_workers: int | None, connect_timeout_s: float = 10.0,
            system: str | None = None, cluster_cfg: ClusterConfig | None = None):
    import logging

    from distributed import Client, LocalCluster

    if system is not None and cluster_cfg is not None:
        from seamanip.studies.cluster import start_cluster

        jobs = start_cluster(system, cluster_cfg)
        try:
            return Client(jobs), jobs
        except BaseException:
            jobs.close()
            raise

    if scheduler:
        try:
            return Client(scheduler, timeout=f"{connect_timeout_s}s"), None
        except (OSError, TimeoutError, ValueError) as e:
            raise ScenarioError(f"cannot connect to the Dask scheduler: {e}", field="--scheduler",
                                value=scheduler, allowed="the address of a running scheduler, "
                                "e.g. tcp://127.0.0.1:8786") from None
    n = n_workers or os.cpu_count() or 1
    # Worker processes are started with SIGINT ignored (the disposition survives exec), so
    # that a Ctrl-C in the terminal, sent to the whole process group, stops the client
    # cleanly instead of printing a KeyboardInterrupt traceback from every worker.
    main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN) if main else None
    try:
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                               dashboard_address=":0", silence_logs=logging.ERROR)
    finally:
        if main:
            signal.signal(signal.SIGINT, previous)
    return Client(cluster), cluster


def _sigint_flag() -> tuple[threading.Event, Callable[[], None]]:
    """Make SIGINT set an event instead of raising (main thread only); return it and a restorer."""
    flag = threading.Event()
    if threading.current_thread() is not threading.main_thread():
        return flag, lambda: None
    previous = signal.signal(signal.SIGINT, lambda signum, frame: flag.set())
    return flag, lambda: signal.signal(signal.SIGINT, previous)


def run_sweep(
    plan: SweepPlan,
    out: str | Path,
    *,
    scheduler: str | None = None,
    n_workers: int | None = None,
    force: bool = False,
    progress: Callable[[float, str], None] | None = None,
    log: Callable[[str], None] | None = None,
    time_series: bool = False,
    case_function: Callable[[dict[str, Any], str, str], dict[str, Any]] = run_case,
    connect_timeout_s: float = 10.0,
    cluster: str | None = None,
    retry_failed: bool = False,
) -> dict[str, Any]:
    """Run the cases of a sweep not stored yet in ``out``, then combine.

    Parameters
    ----------
    plan : SweepPlan
        From :func:`plan_sweep`.
    out : str or Path
        Sweep directory ``DIR``.
    scheduler : str, optional
        Address of a running Dask scheduler; default: a local cluster of processes.
    n_workers : int, optional
        Workers of the local cluster (default: number of cores).
    force : bool
        Start over if ``DIR`` holds a sweep of a different base scenario.
    progress, log : callable, optional
        ``progress(fraction_of_cases_done, message)`` and ``log(message)``.
    time_series : bool
        Also write ``DIR/sweep_time_series.nc`` (all cases' datasets along ``case``).
    case_function : callable
        ``f(table, file, text) -> payload`` run per case (default :func:`run_case`; tests
        wrap it to inject faults).
    connect_timeout_s : float
        How long to try to reach ``scheduler``.
    cluster : str, optional
        ``"slurm"`` or ``"pbs"``: run on batch jobs described by the plan's
        ``[sweep.cluster]`` table (:mod:`seamanip.studies.cluster`).
    retry_failed : bool
        Compute only the cases recorded as failed in ``DIR/failed.json`` (and not stored
        since); cases never attempted are left for a plain rerun.

    Returns
    -------
    dict
        Report: ``n_cases``, ``n_reused``, ``n_computed``, ``n_failed``, ``failed``
        (case_id -> message, this run's failures), ``wall_time_s``, ``out``.

    Raises
    ------
    KeyboardInterrupt
        On Ctrl-C (cases finished so far are stored).
    """
    out = Path(out)
    log = log or (lambda m: None)
    progress = progress or (lambda f, m="": None)
    t0 = time.perf_counter()
    if n_workers is not None and n_workers < 1:  # before anything is written
        raise ScenarioError("out of range", field="--workers", value=n_workers,
                            allowed="an integer >= 1")
    _check_options(plan, out, scheduler=scheduler, cluster=cluster, force=force,
                   retry_failed=retry_failed)
    output.make_parent(output.real_out(out), out)
    with output.DirectoryLock(output.real_out(out), out):
        return _run_sweep_locked(plan, out, scheduler=scheduler, n_workers=n_workers,
                                 force=force, progress=progress, log=log,
                                 time_series=time_series, case_function=case_function,
                                 connect_timeout_s=connect_timeout_s, t0=t0,
                                 cluster=cluster, retry_failed=retry_failed)


def _check_options(plan: SweepPlan, out: Path, *, scheduler: str | None, cluster: str | None,
                   force: bool, retry_failed: bool) -> None:
    """One-line errors for contradicting options, before anything is written."""
    if cluster is not None and scheduler:
        raise ScenarioError("both --cluster and --scheduler given", field="--cluster",
                            value=cluster, allowed="one of the two")
    if cluster is not None and plan.cluster is None:
        raise ScenarioError("--cluster needs a [sweep.cluster] table", file=plan.scenario.path,
                            field="sweep.cluster", allowed="a [sweep.cluster] table with the "
                            "jobs' queue, cores, memory_GiB, walltime_s (docs/user_guide.md)")
    if retry_failed and force:
        raise ScenarioError("--retry-failed and --force together", field="--retry-failed",
                            allowed="--retry-failed to rerun the failed cases of DIR, or "
                            "--force to start over")
    if retry_failed and not (out / "sweep.json").is_file():
        raise ScenarioError("no sweep to retry (no sweep.json)", file=out,
                            field="--retry-failed",
                            allowed="the directory of an earlier `seamanip sweep` of FILE")


#: File of ``DIR`` recording the cases whose last attempt failed.
FAILED_FILE = "failed.json"


def recorded_failures(plan: SweepPlan, out: str | Path) -> dict[str, dict[str, Any]]:
    """Cases of ``plan`` recorded as failed in ``DIR/failed.json`` (their last attempt).

    Directories written before ``failed.json`` existed: the ``failed`` table of
    ``DIR/report.json`` (the last run's failures).

    Parameters
    ----------
    plan : SweepPlan
        The expanded sweep.
    out : str or Path
        Sweep directory.

    Returns
    -------
    dict
        case_id -> ``{"parameters": ..., "error": message}``.
    """
    out = Path(out)
    ids = {c.case_id: c for c in plan.cases}
    rec = _read_summary_like(out / FAILED_FILE) if (out / FAILED_FILE).exists() else None
    if rec is None and (out / "report.json").exists():
        rep = _read_summary_like(out / "report.json") or {}
        failed = rep.get("failed")
        rec = ({k: {"error": str(v)} for k, v in failed.items()}
               if isinstance(failed, dict) else {})
    res = {}
    for k, v in (rec or {}).items():
        if k in ids:
            err = v.get("error") if isinstance(v, dict) else v
            res[k] = {"parameters": ids[k].params, "error": str(err)}
    return res


def _write_failures(out: Path, failures: Mapping[str, Any]) -> None:
    write_text_atomic(out / FAILED_FILE, json.dumps(json_ready(dict(failures)), indent=1)
                      + "\n")


def sweep_status(plan: SweepPlan, out: str | Path, *, force: bool = False,
                 retry_failed: bool = False) -> dict[str, Any]:
    """What a sweep into ``out`` would compute, reading ``out`` only (``--dry-run``).

    Parameters
    ----------
    plan : SweepPlan
        The expanded sweep.
    out : str or Path
        Sweep directory.
    force, retry_failed : bool
        As for :func:`run_sweep`.

    Returns
    -------
    dict
        ``n_cases``, ``n_stored``, ``n_failed`` (recorded failed) and ``to_compute``
        (case ids).

    Raises
    ------
    ScenarioError
        What :func:`run_sweep` would refuse (a different base scenario without force...).
    """
    out = Path(out)
    _check_options(plan, out, scheduler=None, cluster=None, force=force,
                   retry_failed=retry_failed)
    discard = _check_dir(plan, out, force)
    failed = {} if discard else recorded_failures(plan, out)
    stored = set() if discard else {c.case_id for c in plan.cases if _stored(out, c)}
    todo = [c.case_id for c in plan.cases if c.case_id not in stored
            and (not retry_failed or c.case_id in failed)]
    return {"n_cases": len(plan.cases), "n_stored": len(stored), "n_failed": len(failed),
            "to_compute": todo}


def _run_sweep_locked(
    plan: SweepPlan, out: Path, *, scheduler: str | None, n_workers: int | None, force: bool,
    progress: Callable[[float, str], None], log: Callable[[str], None], time_series: bool,
    case_function: Callable[[dict[str, Any], str, str], dict[str, Any]],
    connect_timeout_s: float, t0: float, cluster: str | None, retry_failed: bool,
) -> dict[str, Any]:
    discard = _check_dir(plan, out, force)
    recorded = {} if discard else recorded_failures(plan, out)
    todo = [c for c in plan.cases if (discard or not _stored(out, c))
            and (not retry_failed or c.case_id in recorded)]
    if not discard:
        for c in todo:
            d = out / "cases" / c.case_id
            if d.exists() or d.is_symlink():
                log(f"case {c.case_id}: stored results damaged or incomplete; recomputing")
                if d.is_dir() and not d.is_symlink():
                    shutil.rmtree(d, ignore_errors=True)
                else:
                    d.unlink(missing_ok=True)
    n_reused = len(plan.cases) - len(todo)
    n_done = n_reused
    failed: dict[str, str] = {}
    client = dask_cluster = None
    if todo:  # connect first: a bad address or worker count leaves nothing behind
        client, dask_cluster = _client(scheduler, n_workers, connect_timeout_s,
                                       cluster, plan.cluster)
    try:
        _prepare_dir(plan, out, discard)
        if discard or (out / FAILED_FILE).exists() or recorded:
            _write_failures(out, recorded)
    except BaseException:
        if client is not None:
            client.close()
        if dask_cluster is not None:
            dask_cluster.close()
        raise
    progress(n_done / len(plan.cases), f"{n_reused} stored")
    # Ctrl-C only sets a flag, checked at safe points: a KeyboardInterrupt raised
    # asynchronously can land in a garbage-collection callback, where Python prints
    # "Exception ignored" and carries on, so the sweep would not stop.
    interrupted, restore_sigint = _sigint_flag()
    try:
        if todo:
            from distributed import as_completed

            try:
                text = plan.scenario.text
                futures = {
                    client.submit(case_function, c.table, str(plan.scenario.path), text,
                                  key=f"seamanip-case-{c.case_id}-{plan.base_hash[:8]}",
                                  pure=False, retries=0): c
                    for c in todo
                }
                pending = as_completed(futures)
                while not pending.is_empty():
                    if interrupted.is_set():
                        raise KeyboardInterrupt
                    batch = pending.next_batch(block=False)
                    if not batch:
                        time.sleep(0.05)
                        continue
                    for fut in batch:
                        # the client forgets a finished case at once, so that the
                        # workers do not keep every result of a large study in memory
                        case = futures.pop(fut)
                        try:
                            payload = fut.result()
                        except Exception as e:  # noqa: BLE001  (a failing case must not stop others)
                            failed[case.case_id] = f"{type(e).__name__}: {e}"
                            log(f"case {case.case_id} ({case.params}) failed: "
                                f"{failed[case.case_id]}")
                            recorded[case.case_id] = {"parameters": case.params,
                                                      "error": failed[case.case_id]}
                            _write_failures(out, recorded)
                        else:
                            _store_case(out, case, payload)
                            del payload
                            if recorded.pop(case.case_id, None) is not None:
                                _write_failures(out, recorded)
                        fut.release()
                        n_done += 1
                        progress(n_done / len(plan.cases), f"case {case.case_id}")
            finally:
                client.close()
                if dask_cluster is not None:
                    dask_cluster.close()
        if interrupted.is_set():
            raise KeyboardInterrupt
    finally:
        restore_sigint()
    n_computed = len(todo) - len(failed)
    ds = combine(plan, out)
    write_netcdf(ds, out / "sweep.nc")
    if time_series:
        write_time_series(plan, out)
    studies = write_studies(ds, out)
    if write_sweep_figure(ds, out):
        studies.append("sweep.png")
    report = {
        "n_cases": len(plan.cases), "n_reused": n_reused, "n_computed": n_computed,
        "n_failed": len(failed), "failed": failed, "n_failed_recorded": len(recorded),
        "studies": studies,
        "wall_time_s": round(time.perf_counter() - t0, 3), "out": str(out),
    }
    write_text_atomic(out / "report.json", json.dumps(report, indent=1) + "\n")
    return report


def write_studies(ds: xr.Dataset, out: Path) -> list[str]:
    """Write the standard studies the combined dataset allows; return the file names.

    * ``envelope.nc`` -- :func:`seamanip.studies.envelope.motor_sizing_envelope` over all
      swept dimensions, when the summaries have ``max_abs_torque_Nm`` and
      ``max_abs_speed_deg_s``;
    * ``exceedance.nc`` -- :func:`seamanip.studies.extremes.peak_exceedance` of
      ``max_abs_torque_Nm`` over the random samples (``sample`` >= 3), per grid point.

    Parameters
    ----------
    ds : xarray.Dataset
        Combined summaries of the sweep (one dimension per swept parameter).
    out : Path
        Sweep output directory.

    Returns
    -------
    list of str
        Names of the files written (possibly empty).
    """
    from seamanip.studies.envelope import motor_sizing_envelope
    from seamanip.studies.extremes import peak_exceedance

    written = []
    if {"max_abs_torque_Nm", "max_abs_speed_deg_s"} <= set(ds.data_vars):
        write_netcdf(motor_sizing_envelope(ds), out / "envelope.nc")
        written.append("envelope.nc")
    if "max_abs_torque_Nm" in ds.data_vars and ds.sizes.get("sample", 0) >= 3:
        write_netcdf(peak_exceedance(ds, "max_abs_torque_Nm", over="sample"),
                     out / "exceedance.nc")
        written.append("exceedance.nc")
    return written


#: summary quantities that describe the run, not the study's result (not drawn)
_BOOKKEEPING = ("n_rhs_evaluations", "simulated_time_s", "wall_time", "real_time_factor",
                "seed", "stored", "case_id", "complete")


def sweep_quantities(ds: xr.Dataset, limit: int = 6) -> list[str]:
    """The combined summary quantities a sweep's figure shows (the study's results).

    Numeric variables over the swept dimensions that vary across the cases, without
    bookkeeping (evaluation counts, times, seeds) and without the swept parameters
    themselves; peaks (``max_*``) and RMS values first.

    Parameters
    ----------
    ds : xarray.Dataset
        Combined summaries (:func:`combine`).
    limit : int
        Most quantities returned.

    Returns
    -------
    list of str
    """
    names = []
    for n, v in ds.data_vars.items():
        if v.dtype.kind not in "fiu" or any(b in n for b in _BOOKKEEPING):
            continue
        if not set(v.dims) or set(v.dims) - set(ds.dims):
            continue
        vals = np.asarray(v.values, float)
        if not np.any(np.isfinite(vals)) or np.nanmax(vals) == np.nanmin(vals):
            continue
        if any(n == str(d).rsplit(".", 1)[-1] for d in ds.dims):
            continue  # a swept parameter echoed in the summary
        names.append(n)
    order = {n: i for i, n in enumerate(names)}
    names.sort(key=lambda n: (not n.startswith("max_"), "rms" not in n, order[n]))
    return names[:limit]


def write_sweep_figure(ds: xr.Dataset, out: Path) -> bool:
    """Draw ``sweep.png``: each result quantity against the first swept parameter.

    One panel per quantity (:func:`sweep_quantities`); the x axis is the first grid
    parameter (one line per value of a second grid parameter, if any); the random samples
    at each grid point are drawn as points with their mean as the line, so the spread over
    seeds shows. A study with random samples only draws a histogram of each quantity.

    Parameters
    ----------
    ds : xarray.Dataset
        Combined summaries (:func:`combine`).
    out : Path
        Sweep output directory.

    Returns
    -------
    bool
        True if the figure was written.
    """
    from seamanip.scenarios.kinds._common import headless_pyplot
    from seamanip.scenarios.output import write_figure
    from seamanip.scenarios.report import split_unit

    quantities = sweep_quantities(ds)
    if not quantities:
        return False
    plt = headless_pyplot()
    grid = [d for d in ds.dims if d != "sample"]
    n = len(quantities)
    cols = min(n, 3)
    rows = -(-n // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.6 * cols, 3.6 * rows),
                             constrained_layout=True, squeeze=False)
    for ax, q in zip(axes.ravel(), quantities, strict=False):
        v = ds[q]
        name, unit = split_unit(q)
        ylab = f"{name} [{unit}]" if unit else name
        if grid:
            x_dim = grid[0]
            others = [d for d in v.dims if d not in (x_dim, "sample")]
            stacked = v.transpose(x_dim, *others, *(["sample"] if "sample" in v.dims else []))
            x = np.asarray(ds[x_dim].values)
            vals = np.asarray(stacked.values, float).reshape(len(x), -1,
                                                            ds.sizes.get("sample", 1)
                                                            if "sample" in v.dims else 1)
            labels = ([", ".join(f"{d} = {ds[d].values[i]}" for d in others)
                       for i in np.ndindex(*[ds.sizes[d] for d in others])]
                      if others else [""])
            for k in range(vals.shape[1]):
                pts = vals[:, k, :]
                color = f"C{k % 10}"
                if pts.shape[1] > 1:
                    for j in range(pts.shape[1]):
                        ax.plot(x, pts[:, j], ".", color=color, alpha=0.5, ms=4)
                n_ok = np.sum(np.isfinite(pts), axis=1)  # failed cases are NaN
                mean = np.where(n_ok > 0, np.nansum(pts, axis=1) / np.maximum(n_ok, 1), np.nan)
                ax.plot(x, mean, "-o", color=color, ms=3,
                        label=(labels[k] or None) if k < len(labels) else None)
            ax.set_xlabel(x_dim)
            if others and vals.shape[1] <= 8:
                ax.legend(fontsize=7, loc="best")
        else:
            ax.hist(np.asarray(v.values, float).ravel(), bins="auto")
            ax.set_xlabel(ylab)
            ylab = "number of samples"
        ax.set_ylabel(ylab)
        ax.set_title(name if len(name) < 40 else name[:37] + "...")
        ax.grid(alpha=0.3)
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    note = " (points: random samples, line: their mean)" if "sample" in ds.dims and grid else ""
    fig.suptitle(f"sweep of {Path(str(ds.attrs.get('scenario_file', ''))).name}: "
                 f"{ds.attrs.get('n_cases', '')} cases{note}")
    write_figure(fig, out / "sweep.png")
    plt.close(fig)
    return True


# --- combining -----------------------------------------------------------------------------

#: Unit suffixes of summary keys (longest first) -> UDUNITS strings.
UNIT_SUFFIXES = {
    "_deg_s2": "deg s-2", "_rad_s2": "rad s-2", "_m_s2": "m s-2", "_deg_s": "deg s-1",
    "_rad_s": "rad s-1", "_m_s": "m s-1", "_N_m": "N m-1", "_Nm": "N m", "_kg_m2": "kg m2",
    "_kN": "kN", "_kW": "kW", "_N": "N", "_W": "W", "_J": "J", "_Pa": "Pa", "_Hz": "Hz",
    "_kg": "kg", "_deg": "deg", "_rad": "rad", "_m": "m", "_s": "s", "_A": "A", "_V": "V",
    "_percent": "percent",
}


def units_from_key(key: str) -> str:
    """Unit of a summary value from its key's suffix (``max_abs_torque_Nm`` -> ``N m``).

    Returns ``"1"`` (dimensionless) when the key ends in no known unit suffix.

    Parameters
    ----------
    key : str
        Summary key, e.g. ``max_abs_torque_Nm``.

    Returns
    -------
    str
        Unit string (UDUNITS style), e.g. ``"N m"``.
    """
    for suf in sorted(UNIT_SUFFIXES, key=len, reverse=True):
        if key.endswith(suf):
            return UNIT_SUFFIXES[suf]
    return "1"


def load_case_summaries(plan: SweepPlan, out: str | Path) -> dict[str, dict[str, Any]]:
    """Read ``summary.json`` of every stored case: case_id -> summary (missing cases absent).

    Parameters
    ----------
    plan : SweepPlan
        The expanded sweep.
    out : str or Path
        Sweep output directory (cases under ``cases/<case_id>/``).

    Returns
    -------
    dict
        case_id -> summary dict.
    """
    out = Path(out)
    res = {}
    for c in plan.cases:
        s = _read_summary(out / "cases" / c.case_id / "summary.json")
        if s is not None:
            res[c.case_id] = s
    return res


def _dims(plan: SweepPlan) -> tuple[list[str], list[int]]:
    names = list(plan.grid) + (["sample"] if plan.n_samples else [])
    sizes = [len(v) for v in plan.grid.values()] + ([plan.n_samples] if plan.n_samples else [])
    return names, sizes


def _index(plan: SweepPlan, c: Case) -> tuple[int, ...]:
    return c.grid_index + ((c.sample,) if c.sample is not None else ())


def combine(plan: SweepPlan, out: str | Path) -> xr.Dataset:
    """Combined dataset of a sweep's summaries over the swept dimensions.

    Dimensions: one per grid parameter (its values as coordinate) and ``sample`` for the
    random draws (each random parameter a coordinate over ``sample``). Every numeric
    summary value becomes a variable (NaN where a case is missing or failed); a list value
    (e.g. per joint) gets an extra dimension ``joint`` if the summary has ``joint_names``
    of that length, else ``<key>_index``. Units from key suffixes (:func:`units_from_key`).

    Parameters
    ----------
    plan : SweepPlan
    out : str or Path
        Sweep directory.

    Returns
    -------
    xarray.Dataset
        Also has ``case_id`` (string) over the sweep dimensions, ``stored`` (1/0) and
        ``failed`` (1 where ``DIR/failed.json`` records the case as failed).
    """
    names, sizes = _dims(plan)
    shape = tuple(sizes)
    summaries = load_case_summaries(plan, out)
    values: dict[str, np.ndarray] = {}
    extra_dim: dict[str, tuple[str, Any]] = {}
    ids = np.empty(shape, dtype=object)
    stored = np.zeros(shape, dtype=np.int8)
    for c in plan.cases:
        idx = _index(plan, c)
        ids[idx] = c.case_id
        s = summaries.get(c.case_id)
        if s is None:
            continue
        stored[idx] = 1
        res = s.get("results", {})
        joints = res.get("joint_names")
        for k, v in res.items():
            if isinstance(v, bool):
                v = int(v)
            if v is None:
                v = math.nan
            if isinstance(v, int | float):
                arr = values.setdefault(k, np.full(shape, np.nan))
                arr[idx] = v
            elif isinstance(v, list) and v and all(
                    isinstance(x, int | float) and not isinstance(x, bool) or x is None for x in v):
                n = len(v)
                if k not in extra_dim:
                    if isinstance(joints, list) and len(joints) == n:
                        extra_dim[k] = ("joint", list(map(str, joints)))
                    else:
                        extra_dim[k] = (f"{k}_index", list(range(n)))
                arr = values.setdefault(k, np.full((*shape, n), np.nan))
                if arr.shape[-1] == n:
                    arr[idx] = [math.nan if x is None else x for x in v]
    coords: dict[str, Any] = {}
    for p, vals in plan.grid.items():
        coords[p] = xr.Variable((p,), np.asarray(vals), {"long_name": p, "units": _unit_of(p)})
    for p, vals in plan.random.items():
        coords[p] = xr.Variable(("sample",), np.asarray(vals), {"long_name": p,
                                                                 "units": _unit_of(p)})
    if plan.n_samples:
        coords["sample"] = xr.Variable(("sample",), np.arange(plan.n_samples),
                                       {"long_name": "random sample index", "units": "1"})
    data = {}
    for k, arr in values.items():
        dims = names + ([extra_dim[k][0]] if k in extra_dim else [])
        data[k] = xr.Variable(dims, arr, {"long_name": k.replace("_", " "),
                                          "units": units_from_key(k)})
        if k in extra_dim:
            d, labels = extra_dim[k]
            coords.setdefault(d, xr.Variable((d,), np.asarray(labels),
                                             {"long_name": d.replace("_", " ")}))
    data["case_id"] = xr.Variable(names, ids.astype(str), {"long_name": "case identifier"})
    data["stored"] = xr.Variable(names, stored, {"long_name": "case results stored (1) or "
                                                 "missing/failed (0)", "units": "1"})
    rec = recorded_failures(plan, out)
    failed = np.zeros(shape, dtype=np.int8)
    for c in plan.cases:
        if c.case_id in rec:
            failed[_index(plan, c)] = 1
    data["failed"] = xr.Variable(names, failed, {"long_name": "last attempt of the case "
                                                 "failed (1, see failed.json)", "units": "1"})
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update({
        "Conventions": "CF-1.10", "title": f"seamanip sweep of {plan.scenario.path.name}",
        "kind": plan.scenario.kind, "scenario_file": str(plan.scenario.path),
        "scenario_text": plan.scenario.text, "seamanip_version": seamanip.__version__,
        "base_hash": plan.base_hash, "n_cases": len(plan.cases),
        "complete": int(bool(stored.all())),
    })
    return ds


def _unit_of(path: str) -> str:
    return units_from_key(path.split(".")[-1])


def combine_time_series(plan: SweepPlan, out: str | Path) -> xr.Dataset | None:
    """All stored cases' results along a ``case`` dimension, in memory (small sweeps).

    Reads ``DIR/sweep_time_series.nc`` after writing it with :func:`write_time_series`
    (which holds one case at a time); the returned dataset is loaded, so use it for
    studies that fit in memory and open the file lazily otherwise.

    Parameters
    ----------
    plan : SweepPlan
        The expanded sweep.
    out : str or Path
        Sweep output directory.

    Returns
    -------
    xarray.Dataset or None
        Time series of the stored cases stacked along ``case``; None when none is stored.
    """
    f = write_time_series(plan, out)
    if f is None:
        return None
    with xr.open_dataset(f, engine="h5netcdf") as ds:
        return ds.load()


def _case_layout(f: Path) -> tuple[np.ndarray, dict[str, tuple[int, ...]]] | None:
    """Time axis and numeric variable shapes of a case file, or None if damaged or too big.

    The bounds of :func:`~seamanip.scenarios.output.open_results` without loading any
    variable but ``time``: a regular file within the size bound with the HDF5 signature,
    whose variables declare at most ``min(MAX_RESULTS_DECLARED_BYTES, MAX_EXPANSION x
    size + 64 MiB)`` bytes.
    """
    import h5py

    try:
        if not f.is_file() or f.stat().st_size > output.MAX_RESULTS_FILE_BYTES:
            return None
        with open(f, "rb") as fh:
            if fh.read(8) != b"\x89HDF\r\n\x1a\n":
                return None
        limit = min(output.MAX_RESULTS_DECLARED_BYTES,
                    output.MAX_EXPANSION * f.stat().st_size + 64 * 1024**2)
        with h5py.File(f, "r") as h:
            shapes = {k: tuple(v.shape) for k, v in h.items() if isinstance(v, h5py.Dataset)}
            declared = sum(math.prod(sh) * max(h[k].dtype.itemsize, 1)
                           for k, sh in shapes.items())
            if declared > limit or "time" not in shapes or len(shapes["time"]) != 1:
                return None
            time_axis = np.asarray(h["time"][()], dtype=float)
            numeric = {k: sh for k, sh in shapes.items() if h[k].dtype.kind in "iuf"}
    except Exception:  # noqa: BLE001  (h5py raises several types on damaged files)
        return None
    return time_axis, numeric


def write_time_series(plan: SweepPlan, out: str | Path) -> Path | None:
    """Write ``DIR/sweep_time_series.nc``: every stored case along ``case``, streamed.

    All stored cases' results along a ``case`` dimension (the swept parameters as
    coordinates over ``case``); cases with different time axes are aligned on the union
    of times (NaN elsewhere); a damaged case file is left out (it is recomputed on the
    next run). Memory: one case at a time. xarray writes the file's layout (dimensions,
    coordinates, attributes and encodings of the first case, the values as lazy dask
    fills), then each case's variables are read and written into their row with h5py.
    Written by hand because ``xarray.open_mfdataset`` keeps every file's
    metadata and dask graph in memory and decodes each file through xarray: measured on a
    loaded 2-core machine, 0.44 MB and 0.4 s per case file (a 1000-case study over
    600 MB resident), against 0.03 s per case read with h5py here.

    Parameters
    ----------
    plan : SweepPlan
        The expanded sweep.
    out : str or Path
        Sweep output directory.

    Returns
    -------
    Path or None
        The file written, or None when no case is stored.
    """
    import dask.array as dsa

    out = Path(out)
    kept: list[tuple[Case, Path, np.ndarray, dict[str, tuple[int, ...]]]] = []
    for c in plan.cases:
        f = out / "cases" / c.case_id / "results.nc"
        lay = _case_layout(f)
        if lay is not None:
            kept.append((c, f, *lay))
    first = None
    while kept and first is None:
        try:
            first = output.open_results(kept[0][1])
        except ScenarioError:
            kept.pop(0)
    if first is None:
        return None
    times = kept[0][2]
    same_time = all(np.array_equal(k[2], times) for k in kept)
    if not same_time:
        times = np.unique(np.concatenate([k[2] for k in kept]))
    n = len(kept)
    data = {}
    for name, v in first.data_vars.items():
        if name not in kept[0][3]:
            continue  # not numeric: left out of the combined file
        shape = tuple(len(times) if d == "time" else first.sizes[d] for d in v.dims)
        dtype = v.dtype if same_time else np.result_type(v.dtype, np.float64)
        fill = np.nan if np.dtype(dtype).kind == "f" else 0
        # the fill is written in dask chunks of at most 8 MB (few tasks, bounded memory)
        rows = max(1, min(n, 8 * 1024**2 // max(1, math.prod(shape) * np.dtype(dtype).itemsize)))
        data[name] = xr.Variable(("case", *v.dims),
                                 dsa.full((n, *shape), fill, dtype=dtype,
                                          chunks=(rows, *shape)), v.attrs)
    coords = {k: c for k, c in first.coords.items() if k != "time" and "time" not in c.dims}
    coords["time"] = xr.Variable(("time",), times, first["time"].attrs)
    coords["case"] = xr.Variable(("case",), np.asarray([k[0].case_id for k in kept]),
                                 {"long_name": "case id"})
    for p in plan.parameters:
        coords[p] = xr.Variable(("case",), np.asarray([k[0].params[p] for k in kept]),
                                {"long_name": p, "units": _unit_of(p)})
    ts = xr.Dataset(data, coords=coords)
    ts.attrs.update({"title": f"time series of the sweep of {plan.scenario.path.name}",
                     "scenario_text": plan.scenario.text,
                     "seamanip_version": seamanip.__version__})
    names = list(data)
    time_dim = {k: first[k].dims.index("time") if "time" in first[k].dims else None
                for k in names}

    def fill_rows(tmp: Path) -> None:
        import h5py

        # plain h5py writes into the datasets xarray laid out (h5netcdf's own __setitem__
        # looks up every dimension's size on each write: 6 ms per row measured)
        with h5py.File(tmp, "a") as dst:
            dsets = {k: dst[k] for k in names}
            for i, (_, f, t, shapes) in enumerate(kept):
                idx = None if same_time else np.searchsorted(times, t)
                rows = {}
                try:
                    with h5py.File(f, "r") as h:
                        for k, d in dsets.items():
                            if k in shapes and len(shapes[k]) == d.ndim - 1:
                                rows[k] = h[k][()]
                except Exception:  # noqa: BLE001  (damaged since checked: its row stays NaN)
                    continue
                for k, a in rows.items():  # a failing write (full disk) raises
                    d, td = dsets[k], time_dim[k]
                    if td is not None and a.shape[td] != len(t):
                        continue
                    if idx is not None and td is not None:
                        row = np.full(d.shape[1:], np.nan)
                        row[(slice(None),) * td + (idx,)] = a
                        a = row
                    if a.shape == d.shape[1:]:
                        d[i, ...] = a

    need = sum(k[1].stat().st_size for k in kept) + int(ts.nbytes) + 16 * 1024**2
    return output.write_netcdf_streamed(ts, out / "sweep_time_series.nc", need_bytes=need,
                                        fill=fill_rows)


def dry_run(plan: SweepPlan, out: str | Path, *, cluster: str | None = None,
            scheduler: str | None = None, force: bool = False,
            retry_failed: bool = False) -> str:
    """The text ``seamanip sweep --dry-run`` prints: what would run, where, and the job script.

    Nothing is submitted, computed or written.

    Parameters
    ----------
    plan : SweepPlan
        The expanded sweep.
    out : str or Path
        Sweep directory.
    cluster : str, optional
        ``"slurm"`` or ``"pbs"``: add the batch script each job would run.
    scheduler : str, optional
        Address of a running scheduler (named in the text).
    force, retry_failed : bool
        As for :func:`run_sweep`.

    Returns
    -------
    str
        Lines ending in a newline.

    Raises
    ------
    ScenarioError
        What :func:`run_sweep` would refuse.
    """
    from seamanip.studies.cluster import SYSTEMS, job_script

    _check_options(plan, Path(out), scheduler=scheduler, cluster=cluster, force=force,
                   retry_failed=retry_failed)
    st = sweep_status(plan, out, force=force, retry_failed=retry_failed)
    lines = [f"sweep {plan.scenario.path.name}: {st['n_cases']} cases, {st['n_stored']} stored, "
             f"{st['n_failed']} recorded failed; would compute {len(st['to_compute'])} into "
             f"{out}"]
    if cluster is not None and plan.cluster is not None:
        cfg = plan.cluster
        per_job = cfg.processes or cfg.cores
        lines.append(f"would start a Dask scheduler here and submit {cfg.jobs} {cluster} "
                     f"job(s) with {SYSTEMS[cluster][2]} ({per_job} worker process(es) each), "
                     "each running this script:")
        lines.append(job_script(cluster, cfg).rstrip("\n"))
    elif scheduler:
        lines.append(f"on the Dask scheduler at {scheduler}")
    else:
        lines.append("on a local cluster of worker processes")
    return "\n".join(lines) + "\n"
