"""Command line: ``seamanip demo | run | check | init | sweep | plot | view | info | convert``.

Exit codes: 0 success, 2 user error (bad scenario file, bad arguments, existing output
directory; one line on stderr, never a traceback), 130 interrupted by Ctrl-C (what was
computed is saved first), 1 internal error (a bug: please report it with the traceback).
"""

from __future__ import annotations

import argparse
import json
import sys
import traceback
from pathlib import Path
from typing import Any, NoReturn

EXIT_OK, EXIT_INTERNAL, EXIT_USAGE, EXIT_INTERRUPTED = 0, 1, 2, 130


class _Parser(argparse.ArgumentParser):
    """Argument parser whose errors are one line (``seamanip run: error: ...``)."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message} (see `{self.prog} --help`)\n")


def _is_terminal(stream: Any) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False


class _Progress:
    """tqdm bar on stderr fed by ``ctx.progress(fraction, message)``; shown after 1 s."""

    def __init__(self, disable: bool, desc: str, total: int = 1000, unit: str = "") -> None:
        from tqdm import tqdm

        self.total = total
        # a bar redraws its line with carriage returns: only on a terminal (piped into a
        # file or a pager, those returns glue the bar onto the next line)
        self.bar = tqdm(
            total=total, file=sys.stderr, disable=disable or not _is_terminal(sys.stderr),
            delay=1.0, desc=desc, leave=False,
            dynamic_ncols=True,
            bar_format="{desc}: {percentage:3.0f}%|{bar}| {elapsed}<{remaining} {postfix}"
            if total == 1000 else None, unit=unit or "it",
        )

    def __call__(self, fraction: float, message: str = "") -> None:
        n = int(round(min(max(fraction, 0.0), 1.0) * self.total))
        if n > self.bar.n:
            self.bar.update(n - self.bar.n)
        if message:
            self.bar.set_postfix_str(message, refresh=False)

    def write(self, message: str) -> None:
        if not self.bar.disable:
            from seamanip.scenarios.load import escape

            self.bar.write(escape(message), file=sys.stderr)

    def close(self) -> None:
        self.bar.close()


def _esc(text: str) -> str:
    """Text with control characters escaped (file names reach the terminal)."""
    from seamanip.scenarios.load import escape

    return escape(text)


def _print_summary(summary: dict[str, Any], title: str, hide: tuple[str, ...] = ()) -> None:
    from seamanip.scenarios.report import summary_lines

    print(_esc(title))
    for line in summary_lines(summary.get("results", {}), hide=hide):
        print(_esc(line))


# --- commands ------------------------------------------------------------------------------


def _cmd_demo(args: argparse.Namespace) -> int:
    from seamanip.demo import run_demo

    return run_demo(out=args.out, quiet=args.quiet, force=args.force)


def _load(args: argparse.Namespace) -> Any:
    from seamanip.scenarios.load import load_scenario

    return load_scenario(args.file, allow_outside=args.allow_outside_includes,
                         allow_large=args.allow_large)


def _cmd_check(args: argparse.Namespace) -> int:
    sc = _load(args)
    extra = ""
    report: dict[str, Any] = {"file": str(sc.path), "kind": sc.kind, "valid": True}
    if sc.sweep is not None:
        from seamanip.studies.sweep import plan_sweep

        plan = plan_sweep(sc, allow_large=args.allow_large)
        extra = f", sweep of {len(plan.cases)} cases over {', '.join(plan.parameters)}"
        report["sweep"] = {"n_cases": len(plan.cases), "parameters": list(plan.parameters)}
    if args.json:
        print(json.dumps(report))
    elif not args.quiet:
        files = "" if len(sc.sources) == 1 else f" (from {len(sc.sources)} files)"
        print(_esc(f"{sc.path}: valid {sc.kind!r} scenario{files}{extra}"))
    return EXIT_OK


def _cmd_run(args: argparse.Namespace) -> int:
    from seamanip.scenarios.load import ScenarioError
    from seamanip.scenarios.run import check_out_dir, run_to_directory

    sc = _load(args)
    if sc.sweep is not None:  # a file is valid as a whole or not at all
        from seamanip.studies.sweep import plan_sweep

        plan_sweep(sc, allow_large=args.allow_large)
    if not args.checkpoint_interval >= 0:
        raise ScenarioError("out of range", field="--checkpoint-interval",
                            value=args.checkpoint_interval, allowed="a number of seconds >= 0")
    out = Path(args.out) if args.out else Path("results") / sc.path.stem
    real = check_out_dir(out, args.force)
    bar = _Progress(args.quiet, f"{sc.kind} {sc.path.name}")
    try:
        outcome = run_to_directory(
            sc, out, force=args.force, csv=args.csv, quick=args.quick, progress=bar,
            log=bar.write, checkpoint_interval_s=args.checkpoint_interval,
        )
    except KeyboardInterrupt:
        bar.close()
        partial = real.parent / f"{real.name}.partial"
        where = f"; partial results in {partial}" if partial.exists() else ""
        print(_esc(f"seamanip run: interrupted{where}"), file=sys.stderr)
        return EXIT_INTERRUPTED
    bar.close()
    s = outcome.summary
    if args.json:
        print(json.dumps(s))
    elif args.quiet:
        print(f"{out}")
    else:
        state = "complete" if outcome.complete else "INTERRUPTED, partial"
        _print_summary(s, f"{sc.kind} scenario {sc.path.name}: {state}, {s['wall_time_s']:.3g} s",
                       tuple(getattr(sc.module, "SUMMARY_HIDE", ())))
        rl = s.get("run_loop") or {}
        if rl.get("real_time_factor"):
            cp = (f"; {rl['checkpoints']} checkpoints written in {rl['checkpoint_wall_s']:.3g} s"
                  if rl.get("checkpoints") else "")
            print(f"run loop: {rl['simulated_s']:.4g} s simulated in {rl['wall_s']:.3g} s "
                  f"wall ({rl['real_time_factor']:.3g}x real time; {rl['cpu_s']:.3g} s CPU, "
                  f"{rl.get('real_time_factor_cpu', 0):.3g}x){cp}")
        pngs = sorted(p.name for p in out.glob("*.png"))
        print(_esc(f"results: {out}/results.nc, {out}/summary.json"
                   + (f"; figures: {', '.join(pngs)}" if pngs else "")))
    if args.view:
        code = _view(out, None, args.quiet)
        if code != EXIT_OK and not outcome.interrupted:
            return code
    return EXIT_INTERRUPTED if outcome.interrupted else EXIT_OK


def _cmd_init(args: argparse.Namespace) -> int:
    from seamanip.scenarios.load import ScenarioError, kind_of
    from seamanip.scenarios.template import template

    kind_of({"kind": args.kind}, None)
    text = template(args.kind)
    if args.out is None:
        sys.stdout.write(text)
        return EXIT_OK
    out = Path(args.out)
    if out.exists() and not args.force:
        raise ScenarioError("file exists", file=out, allowed="a new file name, or --force")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text, encoding="utf-8")
    if not args.quiet:
        print(f"wrote {out}; edit it, then `seamanip check {out}` and `seamanip run {out}`")
    return EXIT_OK


def _cmd_sweep(args: argparse.Namespace) -> int:
    from seamanip.scenarios.load import ScenarioError
    from seamanip.studies.sweep import plan_sweep, run_sweep

    sc = _load(args)
    if sc.sweep is None:
        raise ScenarioError(
            "no [sweep] table", file=sc.path, field="sweep",
            allowed="a [sweep] table with grid and/or random parameters (docs/user_guide.md)",
        )
    plan = plan_sweep(sc, allow_large=args.allow_large)
    out = Path(args.out) if args.out else Path("results") / f"{sc.path.stem}-sweep"
    if args.dry_run:
        from seamanip.studies.sweep import dry_run

        print(dry_run(plan, out, cluster=args.cluster, scheduler=args.scheduler,
                      force=args.force, retry_failed=args.retry_failed), end="")
        return EXIT_OK
    bar = _Progress(args.quiet, f"sweep {sc.path.name}", total=len(plan.cases), unit="case")
    try:
        report = run_sweep(
            plan, out, scheduler=args.scheduler, n_workers=args.workers, force=args.force,
            progress=bar, log=bar.write, time_series=args.time_series, cluster=args.cluster,
            retry_failed=args.retry_failed,
        )
    except KeyboardInterrupt:
        bar.close()
        print(_esc(f"seamanip sweep: interrupted; finished cases kept in {out}/cases "
              "(rerun the same command to compute only the missing ones)"), file=sys.stderr)
        return EXIT_INTERRUPTED
    bar.close()
    if args.json:
        print(json.dumps(report))
    elif args.quiet:
        print(f"{out}")
    else:
        print(f"sweep {_esc(sc.path.name)}: {report['n_cases']} cases, "
              f"{report['n_computed']} computed now, {report['n_reused']} already stored, "
              f"{report['n_failed']} failed, "
              f"{report['wall_time_s']:.3g} s")
        print(_esc(f"results: {out}/sweep.nc, {out}/cases/<case_id>/"))
    return EXIT_OK if report["n_failed"] == 0 else EXIT_INTERNAL


def _cmd_plot(args: argparse.Namespace) -> int:
    from seamanip.scenarios.plotting import replot

    written = replot(Path(args.dir), allow_large=args.allow_large)
    if not args.quiet:
        print("wrote " + ", ".join(str(p) for p in written) if written else "no figures")
    return EXIT_OK


def _view(directory: Path, case: str | None, quiet: bool, rrd: bool = False) -> int:
    """Write DIR/replay.html; 2 with one line if there is nothing (or only part) to replay."""
    from seamanip.viz import ReplayError, write_replay

    try:
        o = write_replay(directory, case=case)
        if rrd:
            from seamanip.viz.rerun_export import write_rrd

            write_rrd(o.scene, o.path.with_suffix(".rrd"))
    except (ReplayError, ImportError) as e:
        print(f"seamanip view: error: {e}", file=sys.stderr)
        return EXIT_USAGE
    if o.scene.partial:
        print(f"seamanip view: {o.source}: partial run (complete = 0), replayed up to t = "
              f"{o.scene.time[-1]:.6g} s in {o.path}", file=sys.stderr)
        return EXIT_USAGE
    if not quiet:
        print(f"wrote {o.path} ({o.size_bytes / 1e6:.2f} MB); open it in a browser")
        if rrd:
            print(f"wrote {o.path.with_suffix('.rrd')}; open it with the Rerun viewer "
                  "(rerun FILE)")
    return EXIT_OK


def _cmd_view(args: argparse.Namespace) -> int:
    return _view(Path(args.dir), args.case, args.quiet, args.rrd)


def _cmd_info(args: argparse.Namespace) -> int:
    from seamanip.scenarios.info import info

    data = info()
    if args.json:
        print(json.dumps(data))
        return EXIT_OK
    print(f"seamanip {data['seamanip']}  (python {data['python']})")
    print("dependencies: " + ", ".join(f"{k} {v}" for k, v in data["dependencies"].items()))
    print("scenario kinds:")
    for k, v in data["kinds"].items():
        print(f"  {k:<24} {v}")
    print("catalogue:")
    if not data["catalogue"]:
        print("  (empty)")
    for e in data["catalogue"]:
        print(f"  {e['section'] + '/' + e['name']:<40} {e['description']}")
    return EXIT_OK


def _cmd_convert(args: argparse.Namespace) -> int:
    from seamanip.scenarios.load import ScenarioError
    from seamanip.ship.formats import detect_format, read_database, write_database

    fin = args.from_format or detect_format(args.input)
    fout = args.to_format or detect_format(args.output, for_writing=True)
    if args.ulen is not None and "wamit" not in (fin, fout):
        raise ScenarioError("applies to WAMIT files only", field="--ulen", value=args.ulen,
                            allowed=f"no --ulen for {fin} -> {fout}")
    rc = None
    if args.rotation_center is not None:
        try:
            rc = [float(x) for x in args.rotation_center.split(",")]
        except ValueError:
            rc = []
        if len(rc) != 3:
            raise ScenarioError("not three numbers", field="--rotation-center",
                                value=args.rotation_center, allowed="X,Y,Z in metres")
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ds = read_database(args.input, format=fin, rho=args.rho, g=args.g,
                           ulen=args.ulen if fin == "wamit" else None,
                           water_depth=args.water_depth, rotation_center=rc)
        written = write_database(ds, args.output, format=fout,
                                 ulen=args.ulen if fout == "wamit" else None)
    for w in caught:  # what a format cannot hold, one line each
        print(f"seamanip convert: warning: {w.message}", file=sys.stderr)
    if not args.quiet:
        print("wrote " + ", ".join(str(p) for p in written))
    return EXIT_OK


# --- parser --------------------------------------------------------------------------------


def _input_options(p: argparse.ArgumentParser) -> None:
    """The options that lift the scenario layer's bounds on input files."""
    p.add_argument("--allow-large", action="store_true",
                   help="lift the resource bounds (10^7 output samples per time series, "
                   "10^6 for a count, 10^4 sweep cases or values per sweep axis)")
    p.add_argument("--allow-outside-includes", action="store_true",
                   help="let extends/include name files outside the scenario file's "
                   "directory tree (their content is embedded in the results)")


def build_parser() -> argparse.ArgumentParser:
    """Build the top-level argument parser with one sub-command per action.

    Returns
    -------
    argparse.ArgumentParser
        Parser whose sub-commands set ``func`` to their handler.
    """
    import seamanip

    p = _Parser(
        prog="seamanip",
        description=(__doc__ or "").replace("``", ""),  # plain text, not reST, in --help
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--version", action="version", version=f"seamanip {seamanip.__version__}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    d = sub.add_parser(
        "demo", help="run the headline cases of both papers (quick versions)",
        description="Run the headline results of both papers in quick form (about half a "
        "minute): paper 001's closed-form arm torques, its undisturbed Table 7 and depth "
        "study; paper 000's camera-platform cases 1 and 2. Writes OUT/summary.json, tables "
        "and one results directory per scenario (results.nc, summary.json, PNG figures). "
        "An existing OUT is refused, as by `seamanip run`; --force replaces a directory "
        "seamanip wrote. Exit 0 when every checked number is within its tolerance.")
    d.add_argument("--out", default="demo-output", help="output directory (default: %(default)s)")
    d.add_argument("--force", action="store_true",
                   help="replace OUT if it is a directory seamanip wrote")
    d.add_argument("--quiet", action="store_true", help="print only the final summary")
    d.set_defaults(func=_cmd_demo)

    r = sub.add_parser(
        "run", help="run a scenario file and write its results directory",
        description="Validate FILE, run it, and write DIR/results.nc (netCDF, CF attributes, "
        "scenario embedded), DIR/summary.json and PNG figures. DIR is written atomically; "
        "while running, DIR.partial/results.nc holds the results so far. Ctrl-C stops "
        "cleanly, saves what was computed (complete = 0) and exits with 130.",
    )
    r.add_argument("file", metavar="FILE", help="scenario file (TOML)")
    r.add_argument("--out", metavar="DIR", default=None,
                   help="results directory (default: results/<FILE stem>)")
    r.add_argument("--force", action="store_true", help="replace DIR if it exists")
    r.add_argument("--quiet", action="store_true",
                   help="no progress bar or table; print only the results directory")
    r.add_argument("--json", action="store_true",
                   help="print summary.json's content as one JSON line on stdout")
    r.add_argument("--csv", action="store_true", help="also export the time series as CSV")
    r.add_argument("--quick", action="store_true",
                   help="shortened run where the kind supports it (as in the demo)")
    r.add_argument("--checkpoint-interval", metavar="SECONDS", type=float, default=2.0,
                   help="least time between two saves of the results so far to "
                   "DIR.partial/results.nc (default: %(default)s)")
    r.add_argument("--view", action="store_true",
                   help="also write DIR/replay.html, the 3-D replay (as `seamanip view DIR`)")
    _input_options(r)
    r.set_defaults(func=_cmd_run)

    c = sub.add_parser(
        "check", help="validate a scenario file without running it",
        description="Read FILE (with extends/include), validate it and every case of its "
        "[sweep] table; print one line. Exit 0 if valid, 2 with the problem otherwise.",
    )
    c.add_argument("file", metavar="FILE", help="scenario file (TOML)")
    c.add_argument("--quiet", action="store_true", help="print nothing when valid")
    c.add_argument("--json", action="store_true", help="print the result as JSON")
    _input_options(c)
    c.set_defaults(func=_cmd_check)

    i = sub.add_parser(
        "init", help="write a commented template scenario for a kind",
        description="Write a TOML template for KIND with every parameter, its description, "
        "unit, allowed range and default (see `seamanip info` for the kinds).",
    )
    i.add_argument("kind", metavar="KIND", help="scenario kind, e.g. oscillator")
    i.add_argument("--out", metavar="FILE", default=None,
                   help="file to write (default: print to stdout)")
    i.add_argument("--force", action="store_true", help="overwrite FILE if it exists")
    i.add_argument("--quiet", action="store_true", help="print nothing after writing FILE")
    i.set_defaults(func=_cmd_init)

    s = sub.add_parser(
        "sweep", help="run a parameter study (the file's [sweep] table) on Dask",
        description="Expand FILE's [sweep] table into cases (grid and/or random samples), "
        "validate every case, and run them on a Dask cluster. Each case is stored in "
        "DIR/cases/<case_id>/ as soon as it finishes; rerunning computes only missing "
        "cases. The combined dataset over the swept parameters is DIR/sweep.nc.",
    )
    s.add_argument("file", metavar="FILE", help="scenario file with a [sweep] table")
    s.add_argument("--out", metavar="DIR", default=None,
                   help="sweep directory (default: results/<FILE stem>-sweep)")
    s.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="address of a running Dask scheduler (tcp://host:8786); default: "
                   "start a local cluster of processes (DIR must then be reachable by the "
                   "client only: results come back to it)")
    s.add_argument("--workers", metavar="N", type=int, default=None,
                   help="worker processes of the local cluster (default: number of cores)")
    s.add_argument("--cluster", choices=("slurm", "pbs"), default=None,
                   help="submit batch jobs of Dask workers (dask-jobqueue, extra [cluster]) as "
                   "the file's [sweep.cluster] table describes")
    s.add_argument("--dry-run", action="store_true",
                   help="print what would be computed (and with --cluster the job script) "
                   "without submitting, computing or writing anything")
    s.add_argument("--retry-failed", action="store_true",
                   help="rerun only the cases recorded as failed in DIR/failed.json")
    s.add_argument("--force", action="store_true",
                   help="discard stored cases of a different base scenario in DIR and start over")
    s.add_argument("--time-series", action="store_true",
                   help="also combine the cases' time series into DIR/sweep_time_series.nc")
    s.add_argument("--quiet", action="store_true", help="no progress bar; print only DIR")
    s.add_argument("--json", action="store_true", help="print the sweep report as JSON")
    _input_options(s)
    s.set_defaults(func=_cmd_sweep)

    pl = sub.add_parser(
        "plot", help="re-make the figures of a results directory from results.nc",
        description="Read DIR/results.nc and (re)write DIR/<figure>.png with the kind's "
        "plot function (or a generic time-series plot if the kind has none).",
    )
    pl.add_argument("dir", metavar="DIR", help="results directory (or DIR.partial)")
    pl.add_argument("--quiet", action="store_true", help="print nothing")
    pl.add_argument("--allow-large", action="store_true",
                    help="read a results.nc larger than the bounds for untrusted files "
                    "(4 GiB on disk; declared data at most 200 x the file size + 64 MiB)")
    pl.set_defaults(func=_cmd_plot)

    v = sub.add_parser(
        "view", help="write DIR/replay.html: a 3-D replay of the run in the browser",
        description="Read DIR/results.nc (or DIR.partial/results.nc) and write "
        "DIR/replay.html: one self-contained page (three.js inlined, no network) showing "
        "the run's bodies, links, tether, sea and seabed with play/pause, time slider, "
        "speed and follow controls (docs/replay.md). Exit 2 with one line when DIR has no "
        "results or nothing to replay, and when the run is partial (the page is written).",
    )
    v.add_argument("dir", metavar="DIR", help="results directory of `seamanip run`")
    v.add_argument("--case", default=None,
                   help="case or run to show, for results holding several")
    v.add_argument("--rrd", action="store_true",
                   help="also write DIR/replay.rrd for the Rerun viewer (optional package "
                   "rerun-sdk: pip install 'seamanip[rerun]')")
    v.add_argument("--quiet", action="store_true", help="print nothing on success")
    v.set_defaults(func=_cmd_view)

    f = sub.add_parser("info", help="versions, scenario kinds and catalogue entries",
                       description="Print the versions of seamanip and its key dependencies, "
                       "the registered scenario kinds and the catalogue of named entries.")
    f.add_argument("--json", action="store_true", help="print as JSON")
    f.set_defaults(func=_cmd_info)

    cv = sub.add_parser(
        "convert", help="convert a hydrodynamic database (WAMIT, Nemoh, BEMIO .h5, netCDF)",
        description="Read IN (WAMIT stem.1 with .3/.hst beside, a Nemoh case directory, a "
        "WEC-Sim BEMIO .h5 or a seamanip/Capytaine .nc) and write OUT (WAMIT .1/.3/.hst/.mmx, "
        "BEMIO .h5 or .nc), converting units, phase convention and layout "
        "(docs/interop.md). Formats are detected from the names and contents.",
    )
    cv.add_argument("input", metavar="IN", help="input file, stem or Nemoh directory")
    cv.add_argument("output", metavar="OUT", help="output file (WAMIT: stem or stem.1)")
    cv.add_argument("--from", dest="from_format", default=None,
                    choices=("wamit", "nemoh", "bemio", "netcdf"), help="input format")
    cv.add_argument("--to", dest="to_format", default=None,
                    choices=("wamit", "bemio", "netcdf"), help="output format")
    cv.add_argument("--rho", type=float, default=None,
                    help="water density [kg/m^3] (WAMIT input: not stored in its files)")
    cv.add_argument("--g", type=float, default=None, help="gravity [m/s^2] (WAMIT input)")
    cv.add_argument("--ulen", type=float, default=None,
                    help="WAMIT length scale ULEN [m] (WAMIT input, or output; default 1)")
    cv.add_argument("--water-depth", type=float, default=None,
                    help="water depth [m], inf for deep water (WAMIT input)")
    cv.add_argument("--rotation-center", default=None, metavar="X,Y,Z",
                    help="rotation centre XBODY [m] (WAMIT input)")
    cv.add_argument("--quiet", action="store_true", help="print nothing")
    cv.set_defaults(func=_cmd_convert)
    return p


def _error_json(command: str, e: Any) -> dict[str, Any]:
    """A :class:`~seamanip.scenarios.load.ScenarioError` as the ``--json`` error object."""
    from seamanip.scenarios.run import json_ready

    err: dict[str, Any] = {"command": command, "message": e.message, "file": e.file,
                           "field": e.field, "allowed": e.allowed, "line": e.line,
                           "column": e.column, "text": e.format()}
    if e.value is not e.NO_VALUE:
        try:
            err["value"] = json_ready(e.value)
            json.dumps(err["value"])
        except (TypeError, ValueError):
            err["value"] = repr(e.value)
    return {"valid": False, "error": err, "exit_code": EXIT_USAGE}


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``seamanip`` console script; returns the process exit code.

    Parameters
    ----------
    argv : list of str, optional
        Arguments without the program name; ``None`` reads ``sys.argv``.

    Returns
    -------
    int
        Exit code: 0 success, 1 internal error (traceback printed), 2 usage or scenario error,
        130 interrupted (``EXIT_*`` constants).
    """
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # --help (0) or a usage error (2)
        return e.code if isinstance(e.code, int) else EXIT_USAGE
    from seamanip.scenarios.load import ScenarioError

    try:
        return int(args.func(args) or 0)
    except ScenarioError as e:
        print(f"seamanip {args.command}: error: {e.format()}", file=sys.stderr)
        if getattr(args, "json", False):  # machine output: the error as JSON on stdout too
            print(json.dumps(_error_json(args.command, e)))
        return EXIT_USAGE
    except KeyboardInterrupt:
        print(f"seamanip {args.command}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        return EXIT_OK
    except OSError as e:  # the machine's side (full disk, read-only, permissions): one line
        from seamanip.scenarios.output import USER_ERRNOS, output_error

        if e.errno not in USER_ERRNOS:
            print(f"seamanip {args.command}: internal error (please report):", file=sys.stderr)
            traceback.print_exc()
            return EXIT_INTERNAL
        err = output_error(e, None, "cannot access")
        print(f"seamanip {args.command}: error: {err.format()}", file=sys.stderr)
        if getattr(args, "json", False):
            print(json.dumps(_error_json(args.command, err)))
        return EXIT_USAGE
    except Exception:  # a bug, not a user error: say so, with the traceback to report
        print(f"seamanip {args.command}: internal error (please report):", file=sys.stderr)
        traceback.print_exc()
        return EXIT_INTERNAL


if __name__ == "__main__":
    sys.exit(main())
