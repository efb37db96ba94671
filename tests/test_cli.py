"""The command line: run/check/init/plot/info, outputs, determinism, --force, interrupts."""

import json
import os
import signal
import subprocess
import sys
import time
import warnings

import numpy as np
import pandas as pd
import pytest

from seamanip import __version__
from seamanip.cli import build_parser, main
from seamanip.scenarios.run import CFWarning
from seamanip.sim.results import VOLATILE_ATTRS, cf_problems, read_netcdf

SHORT = """\
kind = "oscillator"
description = "short random-forced oscillator"
[system]
damping_ratio = 0.1
[forcing]
type = "random"
seed = 5
[simulation]
duration_s = 1.0
"""


@pytest.fixture
def scen(tmp_path):
    f = tmp_path / "short.toml"
    f.write_text(SHORT)
    return f


def test_run_writes_complete_results(tmp_path, scen, capsys):
    out = tmp_path / "out"
    with warnings.catch_warnings():
        warnings.simplefilter("error", CFWarning)
        assert main(["run", str(scen), "--out", str(out)]) == 0
    so = capsys.readouterr().out
    assert "max_abs_error [m]" in so and f"{out}/results.nc" in so  # a table with units
    assert sorted(p.name for p in out.iterdir()) == [
        ".seamanip-results", "displacement.png", "results.nc", "summary.json"]
    ds = read_netcdf(out / "results.nc")
    assert cf_problems(ds) == []
    a = ds.attrs
    assert a["scenario_text"] == SHORT and a["seamanip_version"] == __version__
    assert a["seed"] == 5 and json.loads(a["seeds"]) == {"forcing.seed": 5}
    assert a["complete"] == 1 and a["kind"] == "oscillator" and a["Conventions"].startswith("CF")
    assert a["title"] == "short random-forced oscillator" and "date_created" in a
    s = json.loads((out / "summary.json").read_text())
    assert s["complete"] is True and s["results"]["max_abs_error_m"] < 1e-9
    assert not (tmp_path / "out.partial").exists()
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []


def test_run_json_quiet_csv(tmp_path, scen, capsys):
    out = tmp_path / "o"
    assert main(["run", str(scen), "--out", str(out), "--json", "--quiet", "--csv"]) == 0
    cap = capsys.readouterr()
    s = json.loads(cap.out)
    assert s["kind"] == "oscillator" and "results" in s
    assert cap.err == ""  # quiet: no progress bar
    df = pd.read_csv(out / "results.csv")
    assert df.columns[0] == "time (s)" and "x (m)" in df.columns and len(df) == 1001


def test_deterministic_bit_identical(tmp_path, scen):
    for d in ("a", "b"):
        assert main(["run", str(scen), "--out", str(tmp_path / d), "--quiet"]) == 0
    a, b = (read_netcdf(tmp_path / d / "results.nc") for d in ("a", "b"))
    for name in [*a.data_vars, *a.coords]:
        assert a[name].values.tobytes() == b[name].values.tobytes(), name
    for k in VOLATILE_ATTRS:
        a.attrs.pop(k, None)
        b.attrs.pop(k, None)
    assert a.identical(b)


def test_force_required_to_replace(tmp_path, scen, capsys):
    out = tmp_path / "o"
    assert main(["run", str(scen), "--out", str(out), "--quiet"]) == 0
    before = (out / "results.nc").read_bytes()
    (out / "marker").write_text("old")
    capsys.readouterr()
    assert main(["run", str(scen), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "exists" in err and "--force" in err and err.count("\n") == 1
    assert (out / "results.nc").read_bytes() == before and (out / "marker").exists()
    assert main(["run", str(scen), "--out", str(out), "--force", "--quiet"]) == 0
    assert not (out / "marker").exists() and (out / "results.nc").exists()
    assert [p.name for p in tmp_path.iterdir()] == ["short.toml", "o"] or sorted(
        p.name for p in tmp_path.iterdir()) == ["o", "short.toml"]


def test_check_and_errors_exit_2_one_line(tmp_path, scen, capsys):
    assert main(["check", str(scen)]) == 0
    assert "valid 'oscillator' scenario" in capsys.readouterr().out
    bad = tmp_path / "bad.toml"
    bad.write_text(SHORT.replace("damping_ratio = 0.1", "damping_ratio = -0.1"))
    for cmd in (["check", str(bad)], ["run", str(bad), "--out", str(tmp_path / "x")]):
        assert main(cmd) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "system.damping_ratio" in err and "-0.1" in err
        assert ">= 0" in err and "Traceback" not in err
    assert not (tmp_path / "x").exists()


def test_usage_errors_exit_2(capsys):
    assert main(["run"]) == 2
    assert main(["frobnicate"]) == 2
    assert main(["sweep", "x.toml", "--workers", "two"]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and err.count("\n") == 3


def test_help_explains_every_option(capsys):
    parser = build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    for name, p in sub.choices.items():
        assert main([name, "--help"]) == 0
        text = capsys.readouterr().out
        for action in p._actions:
            for opt in action.option_strings:
                assert opt in text, (name, opt)
            assert action.help, (name, action.dest)


def test_init_writes_template_and_refuses_overwrite(tmp_path, capsys):
    f = tmp_path / "new.toml"
    assert main(["init", "oscillator", "--out", str(f)]) == 0
    assert main(["check", str(f)]) == 0
    assert main(["init", "oscillator", "--out", str(f)]) == 2
    assert main(["init", "nokind"]) == 2
    err = capsys.readouterr().err
    assert "unknown kind" in err and "oscillator" in err
    assert main(["init", "oscillator"]) == 0
    assert capsys.readouterr().out.startswith("# seamanip scenario, kind 'oscillator'")


def test_plot_remakes_figures(tmp_path, scen, capsys):
    out = tmp_path / "o"
    assert main(["run", str(scen), "--out", str(out), "--quiet"]) == 0
    (out / "displacement.png").unlink()
    assert main(["plot", str(out)]) == 0
    assert (out / "displacement.png").stat().st_size > 1000
    assert main(["plot", str(tmp_path)]) == 2
    assert "no results.nc" in capsys.readouterr().err


def test_info_lists_versions_kinds_catalogue(capsys):
    assert main(["info"]) == 0
    out = capsys.readouterr().out
    assert f"seamanip {__version__}" in out and "xarray" in out and "distributed" in out
    assert "oscillator" in out and "oscillators/lightly_damped_1Hz" in out
    assert main(["info", "--json"]) == 0
    assert "oscillator" in json.loads(capsys.readouterr().out)["kinds"]


def test_keyboard_interrupt_keeps_checkpoint(tmp_path, scen, monkeypatch, capsys):
    """A KeyboardInterrupt escaping the kind (second Ctrl-C) keeps DIR.partial, exits 130."""
    from seamanip.scenarios.kinds import oscillator

    real_run = oscillator.run

    def run(cfg, ctx):
        def stop():  # the interrupt arrives after the first checkpoint has been written
            if (tmp_path / "o.partial" / "results.nc").exists():
                raise KeyboardInterrupt
            return False

        ctx.should_stop = stop
        return real_run(cfg, ctx)

    monkeypatch.setattr(oscillator, "run", run)
    scen.write_text(SHORT.replace("duration_s = 1.0", "duration_s = 10.0"))
    assert main(["run", str(scen), "--out", str(tmp_path / "o")]) == 130
    assert "partial results in" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()
    part = read_netcdf(tmp_path / "o.partial" / "results.nc")
    assert part.attrs["complete"] == 0 and 0 < part.sizes["time"] < 10001
    assert np.max(np.abs(part["x_error"].values)) < 1e-9


LONG = SHORT.replace("duration_s = 1.0", "duration_s = 400.0")


def _cli(*args, **kw):
    return subprocess.Popen([sys.executable, "-m", "seamanip", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, **kw)


def _wait_for(path, proc, timeout=30.0):
    t0 = time.monotonic()
    while not path.exists():
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() - t0 < timeout
        time.sleep(0.05)


def test_ctrl_c_saves_what_was_computed(tmp_path):
    f = tmp_path / "long.toml"
    f.write_text(LONG)
    out = tmp_path / "o"
    p = _cli("run", str(f), "--out", str(out), "--checkpoint-interval", "0.2")
    _wait_for(out.parent / "o.partial" / "results.nc", p)
    time.sleep(0.3)
    p.send_signal(signal.SIGINT)
    so, se = p.communicate(timeout=60)
    assert p.returncode == 130, se
    assert "Traceback" not in se and "INTERRUPTED" in so
    ds = read_netcdf(out / "results.nc")
    n = ds.sizes["time"]
    # the run loop polls the stop request every 0.2 s of wall time: what was computed up to
    # then (a prefix, contiguous), not a multiple of a chunk
    assert ds.attrs["complete"] == 0 and 1 <= n < 400001
    np.testing.assert_array_equal(ds["time"].values, np.arange(n) * 1e-3)
    assert json.loads((out / "summary.json").read_text())["complete"] is False
    assert not (tmp_path / "o.partial").exists()


def test_sigkill_keeps_progressive_results(tmp_path):
    f = tmp_path / "long.toml"
    f.write_text(LONG)
    out = tmp_path / "o"
    p = _cli("run", str(f), "--out", str(out), "--checkpoint-interval", "0.2",
             start_new_session=True)
    partial = tmp_path / "o.partial" / "results.nc"
    _wait_for(partial, p)
    first = partial.stat().st_mtime_ns
    t0 = time.monotonic()
    while partial.stat().st_mtime_ns == first:  # let one more checkpoint be written
        assert time.monotonic() - t0 < 30 and p.poll() is None
        time.sleep(0.05)
    os.killpg(p.pid, signal.SIGKILL)
    p.communicate(timeout=30)
    assert not out.exists()  # never a half-written results directory
    ds = read_netcdf(partial)
    # checkpoints every 0.2 s of wall time: the second holds more than the first sample
    assert ds.attrs["complete"] == 0 and ds.sizes["time"] > 1
    assert np.max(np.abs(ds["x_error"].values)) < 1e-9  # the part kept is correct


def test_real_subprocess_errors(tmp_path):
    """The installed entry point: exit 2, one line on stderr, nothing on stdout, no output."""
    cases = [
        ('kind = "oscillator"\n[system]\nmass_kg = 0\n', "check", "system.mass_kg"),
        ('kind = "oscillator"\n[system\n', "run", ":2:8:"),
    ]
    for text, cmd, field in cases:
        f = tmp_path / "bad.toml"
        f.write_text(text)
        extra = ["--out", str(tmp_path / "o")] if cmd == "run" else []
        r = subprocess.run([sys.executable, "-m", "seamanip", cmd, str(f), *extra],
                           capture_output=True, text=True, timeout=60)
        assert r.returncode == 2 and field in r.stderr and "Traceback" not in r.stderr
        assert r.stderr.count("\n") == 1 and r.stdout == ""
    assert not (tmp_path / "o").exists()


def test_input_error_found_while_running_is_a_user_error(tmp_path, scen, monkeypatch, capsys):
    from seamanip.scenarios.base import ScenarioInputError
    from seamanip.scenarios.kinds import oscillator

    def run(cfg, ctx):
        raise ScenarioInputError("database 'x.nc' not found; build it with ...", field="db")

    monkeypatch.setattr(oscillator, "run", run)
    assert main(["run", str(scen), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "db: database 'x.nc' not found" in err
    assert not (tmp_path / "o").exists() and not (tmp_path / "o.partial").exists()


def test_kind_without_plot_gets_generic_figure(tmp_path, scen, monkeypatch):
    from seamanip.scenarios.kinds import oscillator

    monkeypatch.delattr(oscillator, "plot")
    out = tmp_path / "o"
    assert main(["run", str(scen), "--out", str(out), "--quiet"]) == 0
    assert sorted(p.name for p in out.glob("*.png")) == ["time_series.png"]
    (out / "time_series.png").unlink()
    assert main(["plot", str(out), "--quiet"]) == 0
    assert (out / "time_series.png").stat().st_size > 1000


def test_version_and_plain_help(capsys):
    import seamanip
    from seamanip.cli import main

    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"seamanip {seamanip.__version__}"
    assert main(["--help"]) == 0
    top = capsys.readouterr().out
    assert "``" not in top and "seamanip demo | run" in top
    assert main(["demo", "--help"]) == 0
    dh = capsys.readouterr().out
    assert "Run the headline results of both papers" in dh and "--force" in dh
    for sub in ("run", "check", "init", "sweep", "plot", "view", "info", "convert"):
        assert main([sub, "--help"]) == 0
        assert "``" not in capsys.readouterr().out, sub


def test_demo_refuses_an_existing_directory_before_any_work(tmp_path, capsys):
    import time

    from seamanip.cli import main

    out = tmp_path / "demo-output"
    out.mkdir()
    (out / "mine.txt").write_text("keep me")
    t0 = time.perf_counter()
    assert main(["demo", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "output directory exists" in err and "--force" in err and err.count("\n") == 1
    assert main(["demo", "--out", str(out), "--force"]) == 2  # not written by seamanip
    assert "marker" in capsys.readouterr().err
    assert (out / "mine.txt").read_text() == "keep me"
    assert time.perf_counter() - t0 < 5.0  # refused up front, not after the sections


def test_progress_bar_writes_nothing_into_a_pipe(capsys):
    from seamanip.cli import _Progress

    bar = _Progress(False, "run x")  # captured stderr is not a terminal
    for f in (0.1, 0.5, 1.0):
        bar(f, "t = 1 s")
    bar.close()
    assert "\r" not in capsys.readouterr().err
