"""Summaries printed as aligned tables; --json output (errors included) is JSON."""

from __future__ import annotations

import contextlib
import io
import json

from seamanip.cli import main
from seamanip.scenarios.report import split_unit, summary_lines


def call(argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(argv)
    return rc, out.getvalue(), err.getvalue()


def _t7():
    row = {"max_abs_torque_Nm": 2.896784142374984, "max_abs_speed_deg_s": 22.5,
           "increment_percent": 0.0}
    return {c: {"azimuth": dict(row), "elevation": dict(row, max_abs_torque_Nm=803.94)}
            for c in ("undisturbed", "shallow")}


def _columns_aligned(lines):
    """Every line of a table ends at the same column (right-aligned numbers)."""
    return len({len(x.rstrip()) for x in lines}) == 1


def test_units_come_from_the_key_suffix():
    assert split_unit("max_abs_torque_Nm") == ("max_abs_torque", "N m")
    assert split_unit("max_abs_speed_deg_s") == ("max_abs_speed", "deg/s")
    assert split_unit("increment_percent") == ("increment", "%")
    assert split_unit("camera_error_rms_deg") == ("camera_error_rms", "deg")
    assert split_unit("mode") == ("mode", "")


def test_table7_like_summary_is_one_table_of_case_and_joint_rows():
    lines = summary_lines(_t7())
    text = "\n".join(lines)
    assert "{" not in text and "'" not in text  # no raw dicts
    head = next(x for x in lines if "max_abs_torque [N m]" in x)
    assert "max_abs_speed [deg/s]" in head and "increment [%]" in head
    rows = [x for x in lines if "azimuth" in x or "elevation" in x]
    assert len(rows) == 4 and rows[0].split()[:2] == ["undisturbed", "azimuth"]
    assert "2.89678" in rows[0] and "803.94" in rows[1]
    assert _columns_aligned([head, *rows])


def test_cases_with_the_same_quantities_are_columns():
    res = {"duration_s": 3.0, "mode": "hold",
           "locked": {"camera_error_rms_deg": 3.6, "hull_rpy_range_deg": [9.0, 4.5, 1.4]},
           "stabilised": {"camera_error_rms_deg": 0.093, "hull_rpy_range_deg": [8.7, 4.5, 1.4]},
           "aim": {"pointing_error_rms_deg": 1.0,
                   "torque": {"azimuth": {"max_abs_torque_Nm": 5.0},
                              "elevation": {"max_abs_torque_Nm": 800.0}}}}
    lines = summary_lines(res)
    text = "\n".join(lines)
    assert "{" not in text
    head = next(x for x in lines if "locked" in x)
    assert "stabilised" in head and "quantity" in head
    row = next(x for x in lines if "camera_error_rms [deg]" in x)
    assert "3.6" in row and "0.093" in row
    assert "torque:" in text and any(x.split()[:2] == ["aim", "elevation"] for x in lines)
    assert any(x.split()[:2] == ["duration", "[s]"] for x in lines)


def test_hidden_keys_are_counted_not_shown():
    lines = summary_lines({"a_m": 1.0, "joint_names": ["x", "y"]}, hide=("joint_names",))
    text = "\n".join(lines)
    assert "joint_names" not in text and "1 more entries in summary.json" in text


def test_run_prints_tables_and_json_errors_are_json(tmp_path):
    f = tmp_path / "o.toml"
    f.write_text('kind = "oscillator"\n[simulation]\nduration_s = 0.2\n')
    rc, so, _ = call(["run", str(f), "--out", str(tmp_path / "r")])
    assert rc == 0
    assert "{" not in so and "max_abs_displacement [m]" in so
    bad = tmp_path / "bad.toml"
    bad.write_text('kind = "oscillator"\n[system]\nmass_kg = -1.0\n')
    for argv in (["check", str(bad), "--json"], ["run", str(bad), "--json"]):
        rc, so, se = call(argv)
        assert rc == 2 and se.count("\n") == 1
        doc = json.loads(so)
        assert doc["valid"] is False and doc["exit_code"] == 2
        assert doc["error"]["field"] == "system.mass_kg" and doc["error"]["value"] == -1.0
        assert doc["error"]["file"] == str(bad) and "allowed" in doc["error"]


def test_check_json_counts_the_sweep_cases(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text('kind = "oscillator"\n[sweep.grid]\n"system.damping_ratio" = [0.02, 0.05, 0.1]\n'
                 '"initial.x0_m" = [0.1, 0.2]\n')
    rc, so, _ = call(["check", str(f), "--json"])
    doc = json.loads(so)
    assert rc == 0 and doc["valid"] and doc["sweep"]["n_cases"] == 6
    assert sorted(doc["sweep"]["parameters"]) == ["initial.x0_m", "system.damping_ratio"]
