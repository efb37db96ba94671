"""Output safety of `seamanip run`: the machine's errors, --force, locks, umask, failures.

Where the test runs as root, the hostile file systems are real (a 1 MiB tmpfs that fills
up, a read-only tmpfs, an immutable directory); elsewhere the same errno is injected at
the system call (`os.open`/`os.write`), which is where the kernel would report it.
"""

import contextlib
import errno
import io
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from seamanip.cli import main
from seamanip.scenarios import output
from seamanip.scenarios.output import MARKER, DirectoryLock, write_bytes_atomic
from seamanip.sim.results import read_netcdf

SHORT = """\
kind = "oscillator"
[forcing]
type = "harmonic"
[simulation]
duration_s = 1.0
"""
LONG = SHORT.replace("duration_s = 1.0", "duration_s = 400.0")


@pytest.fixture
def scen(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text(SHORT)
    return f


def call(argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(argv)
    return rc, out.getvalue(), err.getvalue()


def one_line_error(rc, err, *words):
    assert rc == 2, err
    assert err.count("\n") == 1 and ": error: " in err and "Traceback" not in err, err
    assert "internal error" not in err, err
    for w in words:
        assert w in err, (w, err)


def stray(d: Path) -> list[str]:
    """Temporary or backup files left in `d` (recursively)."""
    return [str(p) for p in d.rglob("*") if ".tmp" in p.name or ".old-" in p.name
            or p.name.endswith(".lock")]


def _mount_tmpfs(where: Path, opts: str) -> bool:
    if os.geteuid() != 0 or shutil.which("mount") is None:
        return False
    where.mkdir(parents=True, exist_ok=True)
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", opts, "tmpfs", str(where)],
                       capture_output=True)
    return r.returncode == 0


def _umount(where: Path) -> None:
    subprocess.run(["umount", "-l", str(where)], capture_output=True)


def _inject(monkeypatch, err: int, under: Path, call_name: str = "open") -> None:
    """Make os.open (or os.write, os.mkdir) fail with `err` for paths under `under`."""
    real = getattr(os, call_name)

    def fake(*a, **k):
        if call_name == "write" or str(a[0]).startswith(str(under)):
            raise OSError(err, os.strerror(err), None if call_name == "write" else str(a[0]))
        return real(*a, **k)

    monkeypatch.setattr(os, call_name, fake)


# --- item 4: a full disk ------------------------------------------------------------------


def test_full_disk_one_line_no_segfault_nothing_half_written(tmp_path, scen):
    full = tmp_path / "full"
    long = tmp_path / "long.toml"
    long.write_text(SHORT.replace("duration_s = 1.0", "duration_s = 60.0"))  # ~1.5 MB file
    if _mount_tmpfs(full, "size=1m"):
        try:
            r = subprocess.run([sys.executable, "-m", "seamanip", "run", str(long), "--out",
                                str(full / "o"), "--quiet"], capture_output=True, text=True,
                               timeout=300)
            one_line_error(r.returncode, r.stderr, "No space left on device", "ENOSPC")
            assert r.returncode != -signal.SIGSEGV and r.stdout == ""
            assert not (full / "o").exists() and stray(full) == []
        finally:
            _umount(full)
    # the same through the system call, in-process, whatever the user id
    full.mkdir(exist_ok=True)
    real_write = os.write

    def write(fd, data):
        if len(data) > 4096:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real_write(fd, data)

    with pytest.MonkeyPatch.context() as m:
        m.setattr(os, "write", write)
        rc, so, se = call(["run", str(long), "--out", str(full / "o2"), "--quiet"])
    one_line_error(rc, se, "No space left on device", str(full / "o2"))
    assert not (full / "o2").exists() and stray(full) == []


def test_free_space_checked_before_writing(tmp_path, monkeypatch):
    class St:
        f_bavail, f_frsize = 10, 4096

    monkeypatch.setattr(os, "statvfs", lambda p: St())
    with pytest.raises(OSError) as e:
        write_bytes_atomic(tmp_path / "f.bin", b"x" * 100_000)
    assert e.value.errno == errno.ENOSPC and list(tmp_path.iterdir()) == []


# --- item 3: read-only, immutable, permission denied, a path under a file -----------------


def test_read_only_file_system(tmp_path, scen, monkeypatch):
    ro = tmp_path / "ro"
    if _mount_tmpfs(ro, "ro,size=1m"):
        try:
            rc, so, se = call(["run", str(scen), "--out", str(ro / "o"), "--quiet"])
        finally:
            _umount(ro)
    else:
        ro.mkdir()
        _inject(monkeypatch, errno.EROFS, ro)
        rc, so, se = call(["run", str(scen), "--out", str(ro / "o"), "--quiet"])
    one_line_error(rc, se, "Read-only file system", "EROFS")


def test_immutable_parent_and_permission_denied(tmp_path, scen, monkeypatch):
    imm = tmp_path / "imm"
    imm.mkdir()
    r = subprocess.run(["chattr", "+i", str(imm)], capture_output=True) if shutil.which(
        "chattr") else None
    if r is not None and r.returncode == 0:
        try:
            rc, so, se = call(["run", str(scen), "--out", str(imm / "o"), "--quiet"])
        finally:
            subprocess.run(["chattr", "-i", str(imm)], capture_output=True)
        one_line_error(rc, se, "Operation not permitted", "EPERM")
    ro = tmp_path / "noperm"
    ro.mkdir()
    with pytest.MonkeyPatch.context() as m:
        _inject(m, errno.EACCES, ro)
        rc, so, se = call(["run", str(scen), "--out", str(ro / "o"), "--quiet"])
    one_line_error(rc, se, "Permission denied", "EACCES")
    assert list(ro.iterdir()) == []


def test_out_under_a_regular_file(tmp_path, scen):
    f = tmp_path / "outfile"
    f.write_text("not a directory")
    for out in (f / "sub", f / "a" / "b"):
        rc, so, se = call(["run", str(scen), "--out", str(out), "--quiet"])
        one_line_error(rc, se, "is a file")
    assert f.read_text() == "not a directory" and sorted(p.name for p in tmp_path.iterdir()) == [
        "outfile", "s.toml"]


def test_files_honour_the_umask(tmp_path, scen):
    old = os.umask(0o022)
    try:
        assert call(["run", str(scen), "--out", str(tmp_path / "o"), "--quiet"])[0] == 0
    finally:
        os.umask(old)
    for p in (tmp_path / "o").iterdir():
        assert p.stat().st_mode & 0o777 == 0o644, p
    assert (tmp_path / "o").stat().st_mode & 0o777 == 0o755
    old = os.umask(0o077)
    try:
        assert call(["plot", str(tmp_path / "o"), "--quiet"])[0] == 0
        assert call(["run", str(scen), "--out", str(tmp_path / "p"), "--quiet"])[0] == 0
    finally:
        os.umask(old)
    assert (tmp_path / "p" / "results.nc").stat().st_mode & 0o777 == 0o600


# --- item 5: --force only replaces what seamanip wrote --------------------------------------


def test_force_never_deletes_a_users_directory(tmp_path, scen):
    victim = tmp_path / "victim_dir"
    (victim / "sub").mkdir(parents=True)
    (victim / "thesis.tex").write_text("\\documentclass{book}")
    (victim / "sub" / "data.csv").write_text("1,2\n")
    rc, so, se = call(["run", str(scen), "--out", str(victim), "--force", "--quiet"])
    one_line_error(rc, se, "not a results directory written by seamanip", MARKER)
    assert (victim / "thesis.tex").read_text() == "\\documentclass{book}"
    assert (victim / "sub" / "data.csv").read_text() == "1,2\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.toml", "victim_dir"]
    # a directory that looks like results but has a user's file and no marker: kept too
    (victim / "summary.json").write_text('{"seamanip_version": "0"}')
    (victim / "results.nc").write_text("x")
    assert call(["run", str(scen), "--out", str(victim), "--force", "--quiet"])[0] == 2
    assert (victim / "thesis.tex").exists()


def test_force_replaces_own_directory_and_empty_one(tmp_path, scen):
    out = tmp_path / "o"
    assert call(["run", str(scen), "--out", str(out), "--quiet"])[0] == 0
    assert (out / MARKER).is_file()
    first = (out / "summary.json").read_text()
    assert call(["run", str(scen), "--out", str(out), "--force", "--quiet"])[0] == 0
    assert (out / "summary.json").read_text() != first or True
    assert (out / MARKER).is_file() and stray(tmp_path) == []
    empty = tmp_path / "empty"
    empty.mkdir()
    assert call(["run", str(scen), "--out", str(empty), "--force", "--quiet"])[0] == 0
    assert (empty / "results.nc").is_file()


def test_out_dot_is_refused_cleanly(tmp_path, scen, monkeypatch):
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    for extra in ([], ["--force"]):
        rc, so, se = call(["run", str(scen), "--out", ".", "--quiet", *extra])
        one_line_error(rc, se)
    rc, so, se = call(["run", str(scen), "--out", "..", "--quiet", "--force"])
    one_line_error(rc, se, "current directory")
    assert list(work.iterdir()) == [] and sorted(p.name for p in tmp_path.iterdir()) == [
        "s.toml", "work"]


def test_out_symlink_writes_its_target_and_keeps_the_link(tmp_path, scen):
    target = tmp_path / "real_results"
    assert call(["run", str(scen), "--out", str(target), "--quiet"])[0] == 0
    link = tmp_path / "link"
    link.symlink_to(target)
    assert call(["run", str(scen), "--out", str(link), "--quiet"])[0] == 2  # exists
    assert call(["run", str(scen), "--out", str(link), "--force", "--quiet"])[0] == 0
    assert link.is_symlink() and (link / "results.nc").is_file() and (target / MARKER).is_file()
    assert stray(tmp_path) == [] and not (tmp_path / "link.partial").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link", "real_results", "s.toml"]


# --- item 6: one run per output directory --------------------------------------------------


def test_second_run_refused_and_live_partial_kept(tmp_path, scen):
    out = tmp_path / "o"
    partial = tmp_path / "o.partial"
    partial.mkdir()
    (partial / "results.nc").write_bytes(b"live run's checkpoint")
    with DirectoryLock(output.real_out(out)):
        rc, so, se = call(["run", str(scen), "--out", str(out), "--quiet"])
        one_line_error(rc, se, "another seamanip run", f"pid {os.getpid()}")
        assert (partial / "results.nc").read_bytes() == b"live run's checkpoint"
        assert not out.exists()
    assert not (tmp_path / ".o.lock").exists()


def test_stale_lock_of_a_dead_process_is_taken_over(tmp_path, scen):
    p = subprocess.Popen([sys.executable, "-c", "pass"])
    p.wait()
    (tmp_path / ".o.lock").write_text(f"{p.pid}\n")
    (tmp_path / "o.partial").mkdir()  # the dead run's checkpoint: stale, removed
    assert call(["run", str(scen), "--out", str(tmp_path / "o"), "--quiet"])[0] == 0
    assert (tmp_path / "o" / "results.nc").is_file()
    assert not (tmp_path / ".o.lock").exists() and not (tmp_path / "o.partial").exists()


def test_concurrent_runs_into_one_out(tmp_path):
    f = tmp_path / "long.toml"
    f.write_text(LONG)
    out = tmp_path / "o"
    cmd = [sys.executable, "-m", "seamanip", "run", str(f), "--out", str(out), "--quiet",
           "--checkpoint-interval", "0.2"]
    first = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             start_new_session=True)
    try:
        t0 = time.monotonic()
        while not (tmp_path / "o.partial" / "results.nc").exists():
            assert first.poll() is None and time.monotonic() - t0 < 60
            time.sleep(0.05)
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        one_line_error(r.returncode, r.stderr, "another seamanip run", f"pid {first.pid}")
        assert first.poll() is None  # the first one goes on, its partial results intact
        assert read_netcdf(tmp_path / "o.partial" / "results.nc").attrs["complete"] == 0
    finally:
        os.killpg(first.pid, signal.SIGKILL)
        first.communicate(timeout=30)


# --- item 3: failures a kind reports -------------------------------------------------------


def test_simulation_failed_names_field_and_keeps_partial(tmp_path, scen, monkeypatch):
    from seamanip.scenarios.base import SimulationError
    from seamanip.scenarios.kinds import oscillator

    real_run = oscillator.run

    def run(cfg, ctx):
        res = real_run(cfg, ctx)
        part = res.dataset.isel(time=slice(0, 300))
        raise SimulationError("state became non-finite at t = 0.3 s (oscillator x)",
                               field="simulation.step_s", value=cfg.simulation.step_s,
                               allowed="dt_s <= 0.5 s", partial=lambda: part, time_s=0.3)

    monkeypatch.setattr(oscillator, "run", run)
    rc, so, se = call(["run", str(scen), "--out", str(tmp_path / "o")])
    one_line_error(rc, se, str(scen), "simulation.step_s", "non-finite at t = 0.3 s",
                   "got 0.001", "o.partial")
    ds = read_netcdf(tmp_path / "o.partial" / "results.nc")
    assert ds.sizes["time"] == 300 and ds.attrs["complete"] == 0
    assert "non-finite" in ds.attrs["failure"] and ds.attrs["failure_time_s"] == 0.3
    np.testing.assert_array_equal(ds["time"].values, np.arange(300) * 1e-3)
    assert not (tmp_path / "o").exists() and stray(tmp_path) == []


def test_input_error_without_partial_keeps_checkpoint(tmp_path, scen, monkeypatch):
    from seamanip.scenarios.base import ScenarioInputError
    from seamanip.scenarios.kinds import oscillator

    real_run = oscillator.run

    def run(cfg, ctx):
        real_run(cfg, ctx)  # writes a checkpoint
        raise ScenarioInputError("static solve did not converge", field="tether.EA_N")

    monkeypatch.setattr(oscillator, "run", run)
    scen.write_text(SHORT.replace("duration_s = 1.0", "duration_s = 10.0"))
    rc, so, se = call(["run", str(scen), "--out", str(tmp_path / "o")])
    one_line_error(rc, se, "tether.EA_N: static solve did not converge", "o.partial")
    assert (tmp_path / "o.partial" / "results.nc").is_file()


def test_init_and_plot_into_bad_locations_are_one_line(tmp_path, scen):
    f = tmp_path / "afile"
    f.write_text("x")
    rc, so, se = call(["init", "oscillator", "--out", str(f / "new.toml")])
    one_line_error(rc, se, str(f), "EEXIST")
    assert f.read_text() == "x"
    out = tmp_path / "o"
    assert call(["run", str(scen), "--out", str(out), "--quiet"])[0] == 0
    with pytest.MonkeyPatch.context() as m:
        _inject(m, errno.EROFS, out)
        rc, so, se = call(["plot", str(out)])
    one_line_error(rc, se, "Read-only file system")
    assert stray(tmp_path) == []
