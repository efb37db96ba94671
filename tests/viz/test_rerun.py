"""The optional Rerun export (``seamanip view DIR --rrd``)."""

from __future__ import annotations

import subprocess
import sys

import pytest
from viz_runs import standard_run

from seamanip.cli import main


def test_without_rerun_sdk_one_line_exit_2(tmp_path, capsys, monkeypatch):
    d = standard_run(tmp_path / "run", duration=1.0)
    monkeypatch.setitem(sys.modules, "rerun", None)  # import fails as if not installed
    assert main(["view", str(d), "--rrd"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "rerun-sdk" in err and "seamanip[rerun]" in err
    assert (d / "replay.html").is_file() and not (d / "replay.rrd").exists()


def test_rrd_is_a_valid_recording_with_the_scene(tmp_path, capsys):
    pytest.importorskip("rerun", reason="optional extra not installed: pip install "
                        "'seamanip[rerun]' to test the Rerun export")
    d = standard_run(tmp_path / "run", duration=2.0)
    capsys.readouterr()
    assert main(["view", str(d), "--rrd"]) == 0
    rrd = d / "replay.rrd"
    assert f"wrote {rrd}" in capsys.readouterr().out  # the user is told where it is
    assert rrd.stat().st_size > 10_000
    v = subprocess.run([sys.executable, "-m", "rerun", "rrd", "verify", str(rrd)],
                       capture_output=True, text=True, timeout=120)
    assert v.returncode == 0, v.stderr
    p = subprocess.run([sys.executable, "-m", "rerun", "rrd", "print", str(rrd)],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    for entity in ("/world/rov", "/world/ship/shape", "/world/tether", "/world/arm_link1",
                   "/world/sea", "/world/seabed", "/headlines/max_tether_tension"):
        assert entity in p.stdout, entity
