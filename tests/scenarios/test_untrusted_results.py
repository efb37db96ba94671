"""`seamanip plot` on results files from anywhere: bounded reads, one-line errors."""

import contextlib
import io
import os

import h5netcdf
import numpy as np
import xarray as xr

from seamanip.cli import main
from seamanip.scenarios.output import write_netcdf


def call(argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(argv)
    return rc, out.getvalue(), err.getvalue()


def one_line(rc, se, *words):
    assert rc == 2 and se.count("\n") == 1 and "Traceback" not in se, se
    assert "internal error" not in se, se
    for w in words:
        assert w in se, (w, se)


def test_crafted_small_file_declaring_800_MB_is_refused_before_loading(tmp_path):
    d = tmp_path / "r"
    d.mkdir()
    with h5netcdf.File(d / "results.nc", "w") as f:
        f.dimensions = {"time": 100_000_000}
        v = f.create_variable("x", ("time",), float, chunks=(1_000_000,), compression="gzip")
        v.attrs.update({"long_name": "x", "units": "m"})
        f.attrs["kind"] = "oscillator"
    assert os.path.getsize(d / "results.nc") < 20_000
    import resource

    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    rc, so, se = call(["plot", str(d)])
    after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    one_line(rc, se, "declare 800000000 bytes", "--allow-large")
    assert (after - before) * 1024 < 100 * 2**20  # the 800 MB were never allocated


def test_not_hdf5_truncated_and_missing_variable(tmp_path):
    d = tmp_path / "r"
    d.mkdir()
    (d / "results.nc").write_bytes(b"GIF89a" + b"\0" * 100)
    one_line(*call(["plot", str(d)])[::2], "no HDF5 signature")
    ds = xr.Dataset({"x": ("time", np.arange(5000.0), {"units": "m", "long_name": "x"})},
                    coords={"time": ("time", np.arange(5000.0), {"units": "s",
                                                                 "long_name": "time"})},
                    attrs={"kind": "oscillator"})
    write_netcdf(ds, d / "results.nc")
    full = (d / "results.nc").read_bytes()
    (d / "results.nc").write_bytes(full[: len(full) // 2])
    one_line(*call(["plot", str(d)])[::2], "cannot read results.nc")
    write_netcdf(ds, d / "results.nc")  # complete, but lacks what the oscillator plots
    one_line(*call(["plot", str(d)])[::2], "cannot be plotted", "variable 'x_exact' missing")


def test_bad_mathtext_and_control_characters_in_labels_are_plain_text(tmp_path):
    d = tmp_path / "r"
    d.mkdir()
    ds = xr.Dataset(
        {"x": ("time", np.sin(np.arange(50.0)), {"units": "$\\frac{", "long_name": "$\\x^{"}),
         "y": ("time", np.arange(50.0), {"units": "m", "long_name": "evil\x1b[2J\nname"})},
        coords={"time": ("time", np.arange(50.0), {"units": "s", "long_name": "time"})},
        attrs={"kind": "no_such_kind"})
    write_netcdf(ds, d / "results.nc")
    rc, so, se = call(["plot", str(d), "--quiet"])
    assert rc == 0, se
    assert (d / "time_series.png").stat().st_size > 1000
