"""Running a scenario and writing its results directory atomically.

Layout of a results directory ``DIR`` written by ``seamanip run FILE --out DIR``::

    DIR/results.nc      xarray Dataset, netCDF-4 (h5netcdf), CF-style attributes
    DIR/summary.json    {"kind", "complete", "scenario_file", "seamanip_version", "seeds",
                         "date_created", "wall_time_s", "results": {<kind's summary>},
                         "numerical_warnings": [...] (only if numpy warned)}
    DIR/<figure>.png    figures (the kind's ``RunResult.figures`` or its ``plot(dataset)``)
    DIR/results*.csv    with --csv (see :func:`seamanip.sim.results.write_csv`)

Guarantees:

* nothing is created before the scenario validates;
* ``DIR`` is never replaced without ``force``, and ``force`` replaces only a directory
  seamanip wrote (marker file ``DIR/.seamanip-results``, see
  :mod:`seamanip.scenarios.output`), never the current directory or one of its parents;
  ``--out`` naming a symbolic link writes the directory the link points to;
* one run at a time per ``DIR``: the run holds an exclusive lock (``.DIR.lock`` beside
  ``DIR``) from before it touches ``DIR.partial`` until ``DIR`` is written; a second run
  is refused with one line, a lock left by a killed run is taken over;
* everything is written into ``.DIR.tmp-<pid>`` next to ``DIR`` and renamed at the end, so
  ``DIR`` is either absent, the old one, or complete; files honour the umask;
* a full disk, a read-only file system, a directory without write permission or a path
  under a regular file give one line (:class:`~seamanip.scenarios.load.ScenarioError`,
  exit code 2) and leave no temporary file; the output location is checked (and locked)
  before the simulation starts;
* while the kind runs, ``ctx.checkpoint`` writes the dataset so far to
  ``DIR.partial/results.nc`` (attribute ``complete = 0``); it is removed when ``DIR`` is
  written, and kept when the process dies or is killed (a kill at 90 % keeps the first 90 %);
* a :class:`~seamanip.scenarios.base.ScenarioInputError` or
  :class:`~seamanip.scenarios.base.SimulationError` raised by the kind is one line naming
  the scenario file and field; the partial dataset it carries (or the last checkpoint) is
  kept in ``DIR.partial`` with the message in its ``failure`` attribute;
* on Ctrl-C ``ctx.should_stop()`` turns True (a second Ctrl-C aborts at once); what the
  kind returns is saved at once to ``DIR.partial/results.nc``, then (figures drawn) written
  to ``DIR`` with ``complete = 0``, and the exit code is 130.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import json
import math
import os
import shutil
import signal
import threading
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr
from pydantic import BaseModel

import seamanip
from seamanip.scenarios import output
from seamanip.scenarios.base import RunContext, RunResult, ScenarioInputError, SimulationError
from seamanip.scenarios.load import Scenario, ScenarioError
from seamanip.scenarios.output import write_netcdf
from seamanip.sim.results import cf_problems, write_csv

__all__ = [
    "CFWarning",
    "Outcome",
    "add_figures",
    "execute",
    "find_seeds",
    "json_ready",
    "results_dataset",
    "run_to_directory",
]


class CFWarning(UserWarning):
    """A kind returned a variable without ``units`` or ``long_name``."""


def find_seeds(cfg: BaseModel, prefix: str = "") -> dict[str, int]:
    """Return every seed in a config: fields named ``seed`` or ``*_seed``, by dotted path.

    Parameters
    ----------
    cfg : pydantic.BaseModel
        A validated config (searched recursively, including lists of models).
    prefix : str
        Dotted path of ``cfg`` itself.

    Returns
    -------
    dict
        Dotted path -> seed.
    """
    out: dict[str, int] = {}
    for name in type(cfg).model_fields:
        v = getattr(cfg, name)
        path = f"{prefix}{name}"
        if isinstance(v, BaseModel):
            out.update(find_seeds(v, path + "."))
        elif isinstance(v, tuple | list):
            for i, item in enumerate(v):
                if isinstance(item, BaseModel):
                    out.update(find_seeds(item, f"{path}[{i}]."))
        elif (name == "seed" or name.endswith("_seed")) and isinstance(v, int):
            out[path] = int(v)
    return out


def json_ready(obj: Any) -> Any:
    """Convert numpy scalars/arrays, tuples and non-finite floats to JSON-friendly values.

    NaN and infinities become ``None`` (JSON has no such numbers).

    Parameters
    ----------
    obj : any
        Nested dicts, lists, tuples, numpy or Python scalars and arrays.

    Returns
    -------
    any
        The same structure made of dict, list, int, float, bool, str and None.
    """
    if isinstance(obj, dict):
        return {str(k): json_ready(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [json_ready(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return json_ready(obj.tolist())
    if isinstance(obj, np.bool_ | bool):
        return bool(obj)
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.floating | float):
        f = float(obj)
        return f if math.isfinite(f) else None
    if isinstance(obj, Path):
        return str(obj)
    return obj


def _dump_toml(table: dict[str, Any]) -> str:
    import tomli_w

    try:
        return tomli_w.dumps(table)
    except (TypeError, ValueError):  # e.g. values tomli_w cannot write; fall back to JSON
        return json.dumps(json_ready(table), indent=1, default=str)


def results_dataset(scenario: Scenario, result: RunResult) -> xr.Dataset:
    """The kind's dataset with the layer's global attributes (provenance) added.

    Parameters
    ----------
    scenario : Scenario
    result : RunResult

    Returns
    -------
    xarray.Dataset
        Copy of ``result.dataset`` with ``Conventions``, ``title``, ``kind``,
        ``scenario_file``, ``scenario_text`` (the file as written), ``scenario_resolved``
        (after extends/include), ``seamanip_version``, ``seed``, ``seeds``,
        ``date_created`` and ``complete`` (1/0).
    """
    ds = result.dataset
    if not isinstance(ds, xr.Dataset):
        raise TypeError(
            f"kind {scenario.kind!r}: run() returned a {type(ds).__name__} as dataset; "
            "an xarray.Dataset is required"
        )
    problems = cf_problems(ds)
    if problems:
        warnings.warn(
            f"kind {scenario.kind!r} results lack CF attributes: " + "; ".join(problems),
            CFWarning,
            stacklevel=2,
        )
    seeds = find_seeds(scenario.config)
    ds = ds.copy()
    ds.attrs.update(
        {
            "Conventions": "CF-1.10",
            "title": scenario.description or f"seamanip {scenario.kind} scenario",
            "kind": scenario.kind,
            "scenario_file": str(scenario.path),
            "scenario_text": scenario.text,
            "scenario_resolved": _dump_toml(
                {k: v for k, v in scenario.table.items() if k != "sweep"}
            ),
            "seamanip_version": seamanip.__version__,
            "seed": next(iter(seeds.values())) if seeds else -1,
            "seeds": json.dumps(seeds),
            "date_created": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
            "complete": int(bool(result.complete)),
        }
    )
    return ds


class _Checkpointer:
    """Rate-limited writer of ``DIR.partial/results.nc`` for ``ctx.checkpoint``.

    A checkpoint that cannot be written (a full disk, ...) is reported once through
    ``log`` and the run goes on: the final write says what is wrong if it persists.
    """

    def __init__(self, scenario: Scenario, path: Path | None, interval_s: float,
                 log: Callable[[str], None] | None = None) -> None:
        self.scenario, self.path, self.interval = scenario, path, interval_s
        self.log = log or (lambda m: None)
        self.last = -math.inf  # the first checkpoint is written at once
        self.writes = 0
        self.failed = False

    def __call__(self, data: Any) -> None:
        if self.path is None:
            return
        now = time.monotonic()
        if now - self.last < self.interval:
            return
        ds = data() if callable(data) else data
        self.write(ds)
        self.last = time.monotonic()

    def write(self, ds: Any, failure: str | None = None) -> bool:
        """Write ``ds`` (with ``complete = 0``, and ``failure`` if given); True if written."""
        if self.path is None:
            return False
        ds = results_dataset(self.scenario, RunResult(ds, {}, complete=False))
        if failure is not None:
            ds.attrs["failure"] = failure
        try:
            write_netcdf(ds, self.path)
        except OSError as e:
            if not self.failed:
                self.log(output.output_error(e, self.path, "cannot save the results so far")
                         .format() + " (the run goes on)")
            self.failed = True
            return False
        self.writes += 1
        return True


def loop_timing(runs: list[dict[str, float]]) -> dict[str, float]:
    """The run-loop time of a scenario and its real-time factor.

    Parameters
    ----------
    runs : list of dict
        :attr:`RunResult.loop_runs`.

    Returns
    -------
    dict
        ``simulated_s`` (summed over the loop's runs), ``wall_s``, ``cpu_s`` (the
        stepping, without checkpoint writing), ``checkpoints`` and ``checkpoint_wall_s``,
        ``block_wall_s`` (a streamed run's deriving of its blocks, not in ``wall_s``),
        ``real_time_factor`` (simulated over wall time) and ``real_time_factor_cpu``
        (over CPU time: the measure on a shared machine), or ``{}`` without a timed run.
    """
    if not runs:
        return {}
    sim = sum(r["simulated_s"] for r in runs)
    wall = sum(r["wall_s"] for r in runs)
    cpu = sum(r["cpu_s"] for r in runs)
    out = {"simulated_s": round(sim, 6), "wall_s": round(wall, 4), "cpu_s": round(cpu, 4),
           "checkpoints": int(sum(r.get("checkpoints", 0) for r in runs)),
           "checkpoint_wall_s": round(sum(r.get("checkpoint_wall_s", 0.0) for r in runs), 4)}
    streamed = sum(r.get("block_wall_s", 0.0) for r in runs)
    if streamed:
        out["block_wall_s"] = round(streamed, 4)
    if wall > 0:
        out["real_time_factor"] = round(sim / wall, 2)
    if cpu > 0:
        out["real_time_factor_cpu"] = round(sim / cpu, 2)
    return out


def execute(
    scenario: Scenario,
    *,
    quick: bool = False,
    progress: Callable[[float, str], None] | None = None,
    should_stop: Callable[[], bool] | None = None,
    checkpoint: Callable[[Any], None] | None = None,
    log: Callable[[str], None] | None = None,
    checkpoint_interval_s: float = 2.0,
    figures: bool = True,
) -> RunResult:
    """Run a validated scenario's kind in memory (no files).

    Parameters
    ----------
    scenario : Scenario
    quick : bool
        Passed to the kind (demo's shortened runs).
    progress, should_stop, checkpoint, log : callable, optional
        Hooks placed into the :class:`~seamanip.scenarios.base.RunContext`.
    checkpoint_interval_s : float
        Placed into the context.
    figures : bool
        If the kind returned no figures, call its ``plot(dataset)``, or draw the generic
        time-series figure if it has none. A scenario's ``outputs.figures = false`` turns
        figures off (and ``outputs.csv = true`` adds the CSV export in
        :func:`run_to_directory`).

    Returns
    -------
    RunResult
        The kind's result (figures filled in when requested).
    """
    ctx = RunContext(scenario_path=scenario.path, quick=quick)
    if progress is not None:
        ctx.progress = progress
    if should_stop is not None:
        ctx.should_stop = should_stop
    if checkpoint is not None:
        ctx.checkpoint = checkpoint
    if log is not None:
        ctx.log = log
    ctx.checkpoint_interval_s = checkpoint_interval_s
    result = scenario.module.run(scenario.config, ctx)
    if not isinstance(result, RunResult):
        raise TypeError(f"kind {scenario.kind!r}: run() must return a RunResult")
    result.loop_runs = list(ctx.loop_runs)
    if figures:
        add_figures(scenario, result)
    return result


def add_figures(scenario: Scenario, result: RunResult) -> RunResult:
    """Fill in ``result.figures`` if the kind returned none (unless the file turns them off).

    The kind's ``plot(dataset)``, or the generic time-series figure if it has none; with
    ``[outputs] figures = false`` none at all.

    Parameters
    ----------
    scenario : Scenario
        The scenario that ran.
    result : RunResult
        Its result (changed in place).

    Returns
    -------
    RunResult
        ``result``.
    """
    outputs = getattr(scenario.config, "outputs", None)
    if outputs is not None and not getattr(outputs, "figures", True):
        result.figures = {}
        return result
    if not result.figures:
        if hasattr(scenario.module, "plot"):
            result.figures = dict(scenario.module.plot(result.dataset) or {})
        else:
            from seamanip.scenarios.plotting import generic_figures

            result.figures = generic_figures(result.dataset)
    return result


@dataclass
class Outcome:
    """What :func:`run_to_directory` did.

    Attributes
    ----------
    summary : dict
        The content of ``summary.json``.
    out : Path
        The results directory.
    complete : bool
        False if interrupted.
    interrupted : bool
        True if Ctrl-C (or ``should_stop``) ended the run.
    """

    summary: dict[str, Any]
    out: Path
    complete: bool
    interrupted: bool


@contextlib.contextmanager
def _numerical_warnings(log: Callable[[str], None]) -> Any:
    """Gather numpy's floating-point ``RuntimeWarning``s of a run into one line.

    An overflow or an invalid value while a run blows up would otherwise print a few
    two-line warnings before the one-line error of the finite checks (which names the time,
    the state and the field to change). Yields a list that receives, when the run ends,
    ``"<message> (<file>:<line>)"`` per place that warned; a run that completes with such
    warnings gets one ``log`` line and the list in ``summary.json`` (``numerical_warnings``).
    Other warnings pass through.
    """
    places: list[str] = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("default", RuntimeWarning)  # once per place, not per step
        try:
            yield places
        finally:
            numerical = [w for w in caught if issubclass(w.category, RuntimeWarning)]
            others = [w for w in caught if not issubclass(w.category, RuntimeWarning)]
    for w in others:
        warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    places += [f"{w.message} ({Path(w.filename).name}:{w.lineno})" for w in numerical]
    if places:
        log(f"note: numerical warnings at {len(places)} place(s) during the run, first: "
            f"{places[0]} (listed in summary.json)")


def _stop_flag(log: Callable[[str], None]) -> tuple[Callable[[], bool], Callable[[], None]]:
    """Install a SIGINT handler: first Ctrl-C asks to stop, the second aborts."""
    flag = threading.Event()
    if threading.current_thread() is not threading.main_thread():
        return flag.is_set, lambda: None
    previous = signal.getsignal(signal.SIGINT)

    def handler(signum: int, frame: Any) -> None:
        if flag.is_set():
            raise KeyboardInterrupt
        flag.set()
        log("interrupt: stopping after the current step and saving (Ctrl-C again to abort)")

    signal.signal(signal.SIGINT, handler)
    return flag.is_set, lambda: signal.signal(signal.SIGINT, previous)


def check_out_dir(out: str | Path, force: bool) -> Path:
    """Check that a run may write ``out`` (see :func:`seamanip.scenarios.output.check_out_dir`).

    Parameters
    ----------
    out : str or Path
        Results directory as given.
    force : bool
        Whether replacing an existing results directory is allowed.

    Returns
    -------
    Path
        The real path the run will write.
    """
    return output.check_out_dir(out, force)


def write_directory(
    tmp: Path, ds: xr.Dataset, summary: dict[str, Any], figures: dict[str, Any], csv: bool
) -> None:
    """Write the marker, results.nc, summary.json, figures and CSV into directory ``tmp``.

    Parameters
    ----------
    tmp : Path
        Directory to write (created if needed).
    ds : xarray.Dataset
        Results, written as ``results.nc`` (and as CSV files when ``csv``).
    summary : dict
        Written as ``summary.json`` (through :func:`json_ready`).
    figures : dict
        Name -> matplotlib Figure, saved as ``<name>.png`` and closed.
    csv : bool
        Also export the variables as CSV (:func:`seamanip.sim.results.write_csv`).
    """
    tmp.mkdir(parents=True, exist_ok=True)
    output.write_marker(tmp, {"seamanip_version": seamanip.__version__,
                              "kind": summary.get("kind")})
    write_netcdf(ds, tmp / "results.nc")
    output.write_text_atomic(tmp / "summary.json", json.dumps(json_ready(summary), indent=2)
                             + "\n")
    if figures:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        try:
            for name, fig in figures.items():
                output.write_figure(fig, tmp / f"{name}.png")
        finally:
            for fig in figures.values():
                plt.close(fig)
    if csv:
        write_csv(ds, tmp)


def replace_directory(tmp: Path, out: Path) -> None:
    """Move ``tmp`` to ``out``, replacing an existing ``out`` (caller checked --force).

    Parameters
    ----------
    tmp : Path
        The finished directory.
    out : Path
        Its final name (an existing one is moved aside, replaced, then deleted).
    """
    output.replace_directory(tmp, out)


def run_to_directory(
    scenario: Scenario,
    out: str | Path,
    *,
    force: bool = False,
    csv: bool = False,
    quick: bool = False,
    progress: Callable[[float, str], None] | None = None,
    log: Callable[[str], None] | None = None,
    should_stop: Callable[[], bool] | None = None,
    checkpoint_interval_s: float = 2.0,
) -> Outcome:
    """Run a scenario and write its results directory (see the module docstring).

    Parameters
    ----------
    scenario : Scenario
        Validated scenario (:func:`seamanip.scenarios.load.load_scenario`).
    out : str or Path
        Results directory ``DIR``.
    force : bool
        Replace an existing ``DIR``.
    csv : bool
        Also export CSV.
    quick : bool
        Shortened run (demo).
    progress, log : callable, optional
        Progress and message hooks (the CLI passes a tqdm bar).
    should_stop : callable, optional
        Extra stop condition (tests); Ctrl-C always works from the main thread.
    checkpoint_interval_s : float
        Minimum time between checkpoint writes.

    Returns
    -------
    Outcome

    Raises
    ------
    ScenarioError
        If ``DIR`` exists without ``force``.
    KeyboardInterrupt
        On a second Ctrl-C (the checkpoint in ``DIR.partial`` is kept).
    """
    shown = Path(out)
    real = check_out_dir(shown, force)
    log = log or (lambda m: None)
    output.make_parent(real, shown)
    partial = real.parent / f"{real.name}.partial"
    tmp = real.parent / f".{real.name}.tmp-{os.getpid()}"
    with output.DirectoryLock(real, shown):
        real = check_out_dir(shown, force)  # again, now that no other run can change it
        shutil.rmtree(tmp, ignore_errors=True)
        if partial.exists():
            log(f"removing stale partial results {partial}")
            shutil.rmtree(partial, ignore_errors=True)
        ckpt = _Checkpointer(scenario, partial / "results.nc", checkpoint_interval_s, log)
        return _run_locked(scenario, shown, real, partial, tmp, ckpt, csv=csv, quick=quick,
                           progress=progress, log=log, should_stop=should_stop,
                           checkpoint_interval_s=checkpoint_interval_s)


def _failure_error(scenario: Scenario, e: ScenarioInputError, ckpt: _Checkpointer,
                   partial: Path) -> ScenarioError:
    """The one-line error for a failure the kind reported; its partial results saved."""
    message = str(e.message if hasattr(e, "message") else e)
    kept = False
    if getattr(e, "partial", None) is not None:
        try:
            ds = e.partial() if callable(e.partial) else e.partial
        except Exception:  # noqa: BLE001  (building the partial dataset failed: keep the rest)
            ds = None
        if isinstance(ds, xr.Dataset):
            if isinstance(e, SimulationError) and e.time_s is not None:
                ds = ds.copy()
                ds.attrs["failure_time_s"] = float(e.time_s)
            kept = ckpt.write(ds, failure=message)
    elif ckpt.writes:
        kept = True
    if kept:
        message += f" (results up to the failure kept in {partial})"
    value = getattr(e, "value", ScenarioInputError.NO_VALUE)
    if value is ScenarioInputError.NO_VALUE:
        value = ScenarioError.NO_VALUE
    return ScenarioError(message, file=scenario.path, field=e.field, value=value,
                         allowed=getattr(e, "allowed", None))


def _run_locked(
    scenario: Scenario, shown: Path, real: Path, partial: Path, tmp: Path, ckpt: _Checkpointer,
    *, csv: bool, quick: bool, progress: Callable[[float, str], None] | None,
    log: Callable[[str], None], should_stop: Callable[[], bool] | None,
    checkpoint_interval_s: float,
) -> Outcome:
    user_stop, restore = _stop_flag(log)
    try:  # the stop handler stays until DIR is written: a Ctrl-C while writing waits for it
        return _run_and_write(scenario, shown, real, partial, tmp, ckpt, user_stop, csv=csv,
                              quick=quick, progress=progress, log=log,
                              should_stop=should_stop,
                              checkpoint_interval_s=checkpoint_interval_s)
    finally:
        restore()


def _run_and_write(
    scenario: Scenario, shown: Path, real: Path, partial: Path, tmp: Path, ckpt: _Checkpointer,
    user_stop: Callable[[], bool], *, csv: bool, quick: bool,
    progress: Callable[[float, str], None] | None, log: Callable[[str], None],
    should_stop: Callable[[], bool] | None, checkpoint_interval_s: float,
) -> Outcome:
    def stop() -> bool:
        return user_stop() or (should_stop is not None and should_stop())

    t0 = time.perf_counter()
    try:
        with _numerical_warnings(log) as numerical:
            result = execute(
                scenario, quick=quick, progress=progress, should_stop=stop, checkpoint=ckpt,
                log=log, checkpoint_interval_s=checkpoint_interval_s, figures=False,
            )
        wall = time.perf_counter() - t0
        if not result.complete and ckpt.write(result.dataset):
            # saved at once (figures take seconds); a second Ctrl-C from here keeps it
            log(f"results so far saved in {partial}")
        add_figures(scenario, result)
    except ScenarioInputError as e:
        raise _failure_error(scenario, e, ckpt, partial) from None
    except FileNotFoundError as e:
        raise ScenarioError(f"file not found: {e}", file=scenario.path) from None
    ds = results_dataset(scenario, result)
    summary = {
        "kind": scenario.kind,
        "complete": bool(result.complete),
        "scenario_file": str(scenario.path),
        "seamanip_version": seamanip.__version__,
        "seeds": find_seeds(scenario.config),
        "date_created": ds.attrs["date_created"],
        "wall_time_s": round(wall, 3),
        "results": result.summary,
    }
    timing = loop_timing(result.loop_runs)
    if timing:
        summary["run_loop"] = timing
    if numerical:
        summary["numerical_warnings"] = numerical
    try:
        csv = csv or bool(getattr(getattr(scenario.config, "outputs", None), "csv", False))
        write_directory(tmp, ds, summary, result.figures, csv)
        replace_directory(tmp, real)
    except OSError as e:
        shutil.rmtree(tmp, ignore_errors=True)
        where = e.filename if isinstance(e.filename, str) else shown
        if isinstance(where, str) and where.startswith(str(tmp)):
            where = str(shown) + where[len(str(tmp)):]
        raise output.output_error(e, where, "cannot write the results") from None
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    with contextlib.suppress(OSError):
        shutil.rmtree(partial)
    interrupted = stop() or not result.complete
    return Outcome(summary, shown, bool(result.complete), interrupted)
