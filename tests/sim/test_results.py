"""Results helpers: CF attributes, atomic netCDF round trip, CSV export."""

import numpy as np
import pandas as pd
import pytest

from seamanip.sim.results import (
    cf_problems,
    read_netcdf,
    time_series_dataset,
    write_csv,
    write_netcdf,
)


def ds():
    t = np.linspace(0, 1, 11)
    return time_series_dataset(
        t,
        {"x": (np.sin(t), "m", "position"),
         "tau": (np.c_[t, 2 * t], "N m", "joint torque", ("time", "joint"))},
        coords={"joint": (np.array(["j1", "j2"]), "1", "joint name")},
        attrs={"flag": True, "numbers": [1, 2]},
    )


def test_cf_attrs_and_problems():
    d = ds()
    assert cf_problems(d) == []
    d["y"] = ("time", np.zeros(11))
    assert cf_problems(d) == ["y: no units attribute", "y: no long_name attribute"]


def test_variable_dims_checked():
    with pytest.raises(ValueError, match="one dimension name per axis"):
        time_series_dataset([0, 1], {"x": (np.zeros((2, 2)), "m", "x")})


def test_netcdf_round_trip_bit_identical(tmp_path):
    d = ds()
    f = write_netcdf(d, tmp_path / "r.nc")
    back = read_netcdf(f)
    assert back["x"].values.tobytes() == d["x"].values.tobytes()
    assert back["tau"].attrs["units"] == "N m" and back.attrs["flag"] == 1
    assert list(tmp_path.iterdir()) == [f]  # no temporary left behind


def test_csv_export(tmp_path):
    files = write_csv(ds(), tmp_path)
    assert [f.name for f in files] == ["results.csv"]
    df = pd.read_csv(files[0], float_precision="round_trip")
    assert list(df.columns) == ["time (s)", "x (m)", "tau[j1] (N m)", "tau[j2] (N m)"]
    np.testing.assert_array_equal(df["tau[j2] (N m)"].values, 2 * np.linspace(0, 1, 11))
    # shortest round-trip decimals: 0.1 is written as 0.1, not 0.10000000000000001
    text = files[0].read_text()
    assert "0.10000000000000001" not in text and "\n0.1," in text
    np.testing.assert_array_equal(df["x (m)"].values, np.sin(np.linspace(0, 1, 11)))


def test_csv_units_per_label_and_long_format(tmp_path):
    t = np.linspace(0, 1, 3)
    d = time_series_dataset(
        t, {"nu": (np.ones((3, 6)), "m s-1 | rad s-1", "body velocity", ("time", "dof")),
            "nodes": (np.zeros((3, 2, 3)), "m", "node positions", ("time", "node", "axis"))},
        coords={"dof": (np.array(["surge", "sway", "heave", "roll", "pitch", "yaw"]), "1",
                        "DOF"),
                "node": (np.arange(2), "1", "node"), "axis": (np.array(list("xyz")), "1", "")})
    files = write_csv(d, tmp_path)
    head = pd.read_csv(tmp_path / "results.csv").columns.tolist()
    assert head[:2] == ["time (s)", "nu[surge] (m s-1)"] and head[-1] == "nu[yaw] (rad s-1)"
    assert "nodes (m)" in pd.read_csv(files[1]).columns



@pytest.mark.parametrize("umask", [0o022, 0o077, 0o002])
def test_netcdf_honours_the_umask_and_replaces_atomically(tmp_path, umask):
    """A results file gets 0o666 minus the umask (like any file the user creates), not the
    0600 of a temporary file, and a failed write leaves the previous file untouched."""
    import os
    import stat

    old = os.umask(umask)
    try:
        f = write_netcdf(ds(), tmp_path / "r.nc")
    finally:
        os.umask(old)
    assert stat.S_IMODE(f.stat().st_mode) == 0o666 & ~umask
    before = f.read_bytes()

    class Unserialisable:  # an attribute netCDF cannot store makes to_netcdf fail midway
        def __str__(self):
            raise RuntimeError("cannot serialise")

    bad = ds()
    bad.attrs["x"] = Unserialisable()
    with pytest.raises(RuntimeError, match="cannot serialise"):
        write_netcdf(bad, f)
    assert f.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.nc"]  # no temporary left


def test_netcdf_full_disk_is_one_oserror(tmp_path, monkeypatch):
    """A file system without room gives ENOSPC before anything is written (HDF5 never
    writes to the disk itself, so no crash in its deallocators)."""
    import errno
    import os
    from collections import namedtuple

    st = namedtuple("st", "f_bavail f_frsize")(1, 4096)
    monkeypatch.setattr(os, "statvfs", lambda d: st)
    with pytest.raises(OSError) as e:
        write_netcdf(ds(), tmp_path / "r.nc")
    assert e.value.errno == errno.ENOSPC
    assert list(tmp_path.iterdir()) == []


def _long_ds(n=4000):
    t = np.arange(n) * 0.1
    return time_series_dataset(
        t, {"x": (np.sin(t), "m", "position"),
            "tau": (np.c_[np.cos(t), t ** 0.5], "N m", "joint torque", ("time", "joint"))},
        coords={"joint": (np.array(["j1", "j2"]), "1", "joint name")},
        attrs={"flag": True, "numbers": [1, 2]})


@pytest.mark.parametrize("umask", [0o022, 0o077])
def test_large_datasets_are_written_chunk_by_chunk_with_the_same_variables(
        tmp_path, monkeypatch, umask):
    """Above the threshold HDF5 writes the file itself (no file image in memory): the
    variables read back are those of the in-memory path, the mode honours the umask, the
    file is renamed into place and a failure leaves nothing behind."""
    import os
    import stat

    import seamanip.sim.results as res

    d = _long_ds()
    small = write_netcdf(d, tmp_path / "small.nc")
    called = []
    real = res.netcdf_bytes
    monkeypatch.setattr(res, "netcdf_bytes", lambda *a, **k: called.append(1) or real(*a, **k))
    old = os.umask(umask)
    try:
        big = write_netcdf(d, tmp_path / "big.nc", stream_above_bytes=1000)
    finally:
        os.umask(old)
    assert called == []  # not through the in-memory image
    assert stat.S_IMODE(big.stat().st_mode) == 0o666 & ~umask
    a, b = read_netcdf(small), read_netcdf(big)
    for name in a.variables:
        assert a[name].values.tobytes() == b[name].values.tobytes(), name
        assert a[name].attrs == b[name].attrs
    assert a.attrs["flag"] == b.attrs["flag"] == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["big.nc", "small.nc"]

    class Unserialisable:
        def __str__(self):
            raise RuntimeError("cannot serialise")

    bad = _long_ds()
    bad.attrs["x"] = Unserialisable()
    before = big.read_bytes()
    with pytest.raises(RuntimeError, match="cannot serialise"):
        write_netcdf(bad, big, stream_above_bytes=1000)
    assert big.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["big.nc", "small.nc"]


def test_large_dataset_free_space_checked_before_hdf5_writes(tmp_path, monkeypatch):
    """The streamed path refuses (ENOSPC) before HDF5 touches the disk when the file system
    lacks the variables' uncompressed size."""
    import errno
    import os
    from collections import namedtuple

    from seamanip.sim.results import dataset_nbytes, netcdf_need_bytes

    d = _long_ds()
    need = netcdf_need_bytes(d)
    assert need > dataset_nbytes(d)
    st = namedtuple("st", "f_bavail f_frsize")(need // 4096 - 1, 4096)
    monkeypatch.setattr(os, "statvfs", lambda p: st)
    with pytest.raises(OSError) as e:
        write_netcdf(d, tmp_path / "r.nc", stream_above_bytes=1000)
    assert e.value.errno == errno.ENOSPC
    assert list(tmp_path.iterdir()) == []
