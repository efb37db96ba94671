"""Results as CF-style xarray Datasets: building, checking, writing netCDF and CSV.

Kinds build their ``RunResult.dataset`` with :func:`time_series_dataset` (or
:func:`variable` for single arrays) so that every variable carries ``units`` and
``long_name`` attributes (CF conventions, UDUNITS unit strings). The scenario layer writes
it with :func:`write_netcdf` and optionally :func:`write_csv`.

Files: :func:`write_netcdf` builds a small netCDF-4 file (variables of at most
:data:`STREAM_ABOVE_BYTES`) in memory (h5netcdf into a buffer) and
:func:`write_bytes_atomic` writes the bytes into a temporary file next to the target
(mode ``0o666`` minus the umask, like any file the user's programs create), flushes it and
renames it: a reader or a crash never sees a half-written file, and HDF5 never writes to
the disk itself (into a full file system its failed writes crash the process, h5py issue
#914). A larger dataset (a long run's: 68 MB of variables for 3 hours of paper 000's case 2
at 0.1 s) would need its whole file in memory, twice (the buffer and its bytes): it is
written by :func:`write_netcdf_streamed` instead, HDF5 compressing and writing it chunk by
chunk into the temporary file, after a check that the file system has room for all of
its variables uncompressed (:func:`netcdf_need_bytes`; the crash needs HDF5 to meet a full
disk, which the check rules out unless another program fills it meanwhile). The standard
library has the pieces (``os.open``, ``os.replace``) but no atomic write that keeps the
umask; :mod:`seamanip.scenarios.output` builds its output safety on these functions.

Determinism: the data written depends only on the dataset; the global attributes the
layer adds (date) are the only run-to-run difference, so ``xarray.open_dataset`` of two
runs of the same scenario and seed compare equal with ``Dataset.identical`` once those
attributes are dropped, and the variables' bytes are identical.
"""

from __future__ import annotations

import contextlib
import errno
import os
import secrets
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

__all__ = [
    "SPACE_MARGIN_BYTES",
    "cf_problems",
    "check_free_space",
    "STREAM_ABOVE_BYTES",
    "dataset_nbytes",
    "netcdf_bytes",
    "netcdf_need_bytes",
    "read_netcdf",
    "time_series_dataset",
    "variable",
    "write_bytes_atomic",
    "write_csv",
    "write_files_atomic",
    "write_netcdf",
    "write_netcdf_streamed",
]

#: Global attributes that differ from run to run (ignored when comparing results).
VOLATILE_ATTRS = ("date_created", "history")

#: Free space kept in reserve beyond the bytes of a file about to be written [bytes].
SPACE_MARGIN_BYTES = 64 * 1024

#: :func:`write_netcdf` writes a dataset whose variables hold more than this chunk by chunk
#: (:func:`write_netcdf_streamed`) rather than building the file in memory [bytes].
STREAM_ABOVE_BYTES = 8 * 1024**2


def variable(
    values: Any, units: str, long_name: str, dims: Sequence[str] = ("time",), **attrs: Any
) -> xr.Variable:
    """Build one CF-annotated variable.

    Parameters
    ----------
    values : array_like
        The data.
    units : str
        UDUNITS string (``"m"``, ``"N m"``, ``"rad s-1"``, ``"1"`` if dimensionless).
    long_name : str
        Human-readable name (used as the axis label of plots).
    dims : sequence of str
        Dimension names, one per axis of ``values``.
    **attrs
        Further attributes (``standard_name``, ``comment``, ``frame``...).

    Returns
    -------
    xarray.Variable
    """
    a = np.asarray(values)
    if a.ndim != len(dims):
        raise ValueError(
            f"variable {long_name!r}: values have {a.ndim} axes but dims={tuple(dims)}; "
            "give one dimension name per axis"
        )
    return xr.Variable(tuple(dims), a, attrs={"units": units, "long_name": long_name, **attrs})


def time_series_dataset(
    t: Any,
    series: Mapping[str, tuple[Any, str, str] | tuple[Any, str, str, Sequence[str]]],
    coords: Mapping[str, tuple[Any, str, str]] | None = None,
    attrs: Mapping[str, Any] | None = None,
    time_long_name: str = "time",
) -> xr.Dataset:
    """Build a Dataset of time series with units and long names.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times [s]; becomes the ``time`` coordinate.
    series : mapping
        ``name -> (values, units, long_name)`` with ``values`` of shape ``(n,)``, or
        ``name -> (values, units, long_name, dims)`` for arrays with further axes (``dims``
        starting with ``"time"``, e.g. ``("time", "joint")``).
    coords : mapping, optional
        Extra coordinates ``name -> (values, units, long_name)`` (e.g. ``joint`` names;
        ``units`` ``"1"`` for labels).
    attrs : mapping, optional
        Global attributes.
    time_long_name : str
        Long name of the time coordinate.

    Returns
    -------
    xarray.Dataset
    """
    t = np.asarray(t, dtype=float)
    data_vars = {}
    for name, spec in series.items():
        dims = spec[3] if len(spec) == 4 else ("time",)
        data_vars[name] = variable(spec[0], spec[1], spec[2], dims)
    c: dict[str, xr.Variable] = {"time": variable(t, "s", time_long_name, ("time",))}
    for name, (vals, units, long_name) in (coords or {}).items():
        c[name] = variable(vals, units, long_name, (name,))
    return xr.Dataset(data_vars, coords=c, attrs=dict(attrs or {}))


def cf_problems(ds: xr.Dataset) -> list[str]:
    """List variables or coordinates lacking ``units`` or ``long_name`` (empty when fine).

    Parameters
    ----------
    ds : xarray.Dataset

    Returns
    -------
    list of str
        One entry per problem, e.g. ``"x: no units attribute"``.
    """
    out = []
    for name, v in {**ds.coords, **ds.data_vars}.items():
        for a in ("units", "long_name"):
            if a not in v.attrs or v.attrs[a] in (None, ""):
                if a == "units" and v.dtype.kind in "OUS":
                    continue  # text labels have no unit
                out.append(f"{name}: no {a} attribute")
    return out


def _clean_attrs(attrs: Mapping[str, Any]) -> dict[str, Any]:
    """NetCDF attributes must be str, numbers or arrays of numbers: convert the rest."""
    out: dict[str, Any] = {}
    for k, v in attrs.items():
        if isinstance(v, bool | np.bool_):
            out[k] = int(v)
        elif v is None:
            out[k] = ""
        elif isinstance(v, str | int | float | np.number):
            out[k] = v
        elif isinstance(v, list | tuple | np.ndarray) and np.asarray(v).dtype.kind in "iuf":
            out[k] = np.asarray(v)
        else:
            out[k] = str(v)
    return out


def check_free_space(directory: Path, nbytes: int) -> None:
    """Raise ``OSError(ENOSPC)`` if the file system of ``directory`` lacks ``nbytes``.

    Parameters
    ----------
    directory : Path
        An existing directory.
    nbytes : int
        Bytes about to be written (:data:`SPACE_MARGIN_BYTES` more are required).
    """
    try:
        st = os.statvfs(directory)
    except OSError:
        return  # no statvfs here: the write itself will tell
    free = st.f_bavail * st.f_frsize
    if free < nbytes + SPACE_MARGIN_BYTES:
        raise OSError(errno.ENOSPC, f"No space left on device (need {nbytes} bytes, "
                      f"{free} free)", str(directory))


def write_bytes_atomic(
    path: str | Path, data: bytes | memoryview, *, check_space: bool = True
) -> Path:
    """Write ``data`` to ``path`` atomically (temporary file, fsync, rename).

    The file gets mode ``0o666`` minus the process umask, like any file a program creates
    (``tempfile.mkstemp`` would make it ``0600``). If anything fails the temporary file is
    removed and ``path`` is untouched; the ``OSError`` propagates.

    Parameters
    ----------
    path : str or Path
        Target file; its directory must exist.
    data : bytes or memoryview
        Content.
    check_space : bool
        Refuse (``ENOSPC``) before writing if the file system has not enough free space.

    Returns
    -------
    Path
        ``path``.
    """
    return write_files_atomic({Path(path): data}, check_space=check_space)[0]


def write_files_atomic(
    files: Mapping[Path, bytes | memoryview], *, check_space: bool = True
) -> list[Path]:
    """Write several files atomically as a group (:func:`write_bytes_atomic`'s procedure).

    Every file is first written to a temporary file next to its target (mode ``0o666``
    minus the umask) and flushed; only when all are on disk are they renamed onto their
    targets. A failure before the renames (a full disk, an unwritable directory) removes
    every temporary file and leaves every target untouched.

    Parameters
    ----------
    files : mapping of Path to bytes
        Target file (its directory must exist) -> content.
    check_space : bool
        Refuse (``ENOSPC``) before writing if a file system has not enough free space for
        its files.

    Returns
    -------
    list of Path
        The targets, in the mapping's order.
    """
    items = [(Path(p), memoryview(d).cast("B")) for p, d in files.items()]
    if check_space:
        need: dict[Path, int] = {}
        for p, view in items:
            need[p.parent] = need.get(p.parent, 0) + view.nbytes
        for directory, nbytes in need.items():
            check_free_space(directory, nbytes)
    tmps: list[Path] = []
    try:
        for p, view in items:
            tmp = p.parent / f".{p.name}.{os.getpid()}-{secrets.token_hex(4)}.tmp"
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL
                         | getattr(os, "O_CLOEXEC", 0), 0o666)
            tmps.append(tmp)
            try:
                done = 0
                while done < view.nbytes:
                    done += os.write(fd, view[done:])
                os.fsync(fd)
            finally:
                os.close(fd)
        for tmp, (p, _) in zip(tmps, items, strict=True):
            os.replace(tmp, p)
    except BaseException:
        for tmp in tmps:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
        raise
    return [p for p, _ in items]


def netcdf_encoding(ds: xr.Dataset, compress: bool) -> dict[str, dict[str, Any]]:
    """The encoding :func:`netcdf_bytes` uses: zlib level 4 + shuffle on numeric arrays.

    Parameters
    ----------
    ds : xarray.Dataset
        The dataset.
    compress : bool
        False: no compression (empty encoding).

    Returns
    -------
    dict
        ``name -> {"zlib": True, "complevel": 4, "shuffle": True}`` for numeric variables
        of more than 16 values.
    """
    encoding = {}
    if compress:
        for name, v in {**ds.data_vars, **ds.coords}.items():
            if v.dtype.kind in "iuf" and v.ndim > 0 and v.size > 16:
                encoding[name] = {"zlib": True, "complevel": 4, "shuffle": True}
    return encoding


def netcdf_safe(ds: xr.Dataset) -> xr.Dataset:
    """A shallow copy of ``ds`` whose attributes netCDF can store.

    Booleans become 0/1, None ``""``, lists of numbers arrays, other objects ``str``.

    Parameters
    ----------
    ds : xarray.Dataset
        The dataset.

    Returns
    -------
    xarray.Dataset
    """
    ds = ds.copy()
    ds.attrs = _clean_attrs(ds.attrs)
    for v in (*ds.data_vars.values(), *ds.coords.values()):
        v.attrs = _clean_attrs(v.attrs)
    return ds


def netcdf_bytes(ds: xr.Dataset, compress: bool = True) -> memoryview:
    """Serialise ``ds`` to netCDF-4 (h5netcdf) in memory.

    Attributes are made netCDF-safe (:func:`netcdf_safe`); with ``compress`` numeric
    variables of more than 16 values get zlib level 4 with shuffle (lossless,
    deterministic).

    Parameters
    ----------
    ds : xarray.Dataset
        The dataset.
    compress : bool
        Compress numeric variables.

    Returns
    -------
    memoryview
        The file's bytes.
    """
    ds = netcdf_safe(ds)
    encoding = netcdf_encoding(ds, compress)
    with _local_scheduler():
        data = ds.to_netcdf(engine="h5netcdf", encoding=encoding)
    return memoryview(data)


def _local_scheduler() -> Any:
    """Dask's synchronous scheduler for a write (a no-op context without dask).

    xarray takes a write lock named after the target; with a dask.distributed client in
    this process (a sweep's) that is a distributed.Lock, which cannot be named after an
    in-memory buffer; and a dask-backed dataset is then computed one chunk at a time in
    this thread.
    """
    try:
        import dask
    except ImportError:  # pragma: no cover  (dask comes with distributed)
        return contextlib.nullcontext()
    return dask.config.set(scheduler="synchronous")


def dataset_nbytes(ds: xr.Dataset) -> int:
    """Bytes the variables and coordinates of ``ds`` hold (text counted at 8 per label).

    Parameters
    ----------
    ds : xarray.Dataset
        The dataset (numpy- or dask-backed; nothing is computed).

    Returns
    -------
    int
    """
    total = 0
    for v in ds.variables.values():
        total += int(v.size) * max(int(v.dtype.itemsize), 8 if v.dtype.kind == "O" else 1)
    return total


def netcdf_need_bytes(ds: xr.Dataset) -> int:
    """An upper estimate of the size of ``ds``'s netCDF-4 file [bytes].

    The variables uncompressed (zlib with shuffle only shrinks time series; its worst case
    adds a few bytes per chunk), plus 8 KiB of HDF5 metadata per variable and the global
    and variable attributes' text twice over.

    Parameters
    ----------
    ds : xarray.Dataset
        The dataset.

    Returns
    -------
    int
    """
    attrs = sum(len(str(k)) + len(str(a)) for k, a in ds.attrs.items())
    for v in ds.variables.values():
        attrs += sum(len(str(k)) + len(str(a)) for k, a in v.attrs.items())
    nbytes = dataset_nbytes(ds)
    return nbytes + nbytes // 64 + 8192 * len(ds.variables) + 2 * attrs + 65536


def write_netcdf(ds: xr.Dataset, path: str | Path, compress: bool = True, *,
                 stream_above_bytes: int = STREAM_ABOVE_BYTES) -> Path:
    """Write ``ds`` to netCDF-4 (h5netcdf) atomically; small files without HDF5's disk I/O.

    A dataset of at most ``stream_above_bytes`` is serialised in memory
    (:func:`netcdf_bytes`) and the bytes written by :func:`write_bytes_atomic`: a temporary
    file next to ``path`` (mode ``0o666`` minus the umask), flushed and renamed, so a
    reader (or a crash) never sees a half-written file, and a full disk is one ``OSError``
    (``ENOSPC``), not HDF5's crash in its deallocators (h5py issue #914). A larger one is
    written chunk by chunk (:func:`write_netcdf_streamed`, the same temporary file and
    rename), after checking that the file system has room for it
    (:func:`netcdf_need_bytes`), so that its file is never held in memory. The variables
    read back are the same either way.

    Parameters
    ----------
    ds : xarray.Dataset
        The dataset.
    path : str or Path
        Target file (its directory is created if missing).
    compress : bool
        zlib level 4 with shuffle on numeric variables (lossless, deterministic).
    stream_above_bytes : int
        Datasets holding more bytes (:func:`dataset_nbytes`) are written chunk by chunk.

    Returns
    -------
    Path
        ``path``.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if dataset_nbytes(ds) > stream_above_bytes:
        return write_netcdf_streamed(ds, path, need_bytes=netcdf_need_bytes(ds),
                                     compress=compress)
    return write_bytes_atomic(path, netcdf_bytes(ds, compress))


def write_netcdf_streamed(ds: xr.Dataset, path: str | Path, *, need_bytes: int | None = None,
                          compress: bool = True,
                          fill: Callable[[Path], None] | None = None) -> Path:
    """Write ``ds`` (numpy- or dask-backed) to netCDF-4 chunk by chunk, atomically.

    For datasets larger than memory should hold twice (a long run's time series, a sweep's
    combined ones): HDF5 compresses and writes one chunk at a time, and dask (synchronous
    scheduler) computes one chunk at a time, so the memory used is that of the dataset (of
    a chunk if dask-backed), never of the file. Unlike the in-memory path of
    :func:`write_netcdf`, HDF5 writes the (temporary) file itself; the full-disk crash that
    path avoids is guarded against by checking first that the file system has
    ``need_bytes`` free. The temporary file next to ``path`` (mode ``0o666`` minus the
    umask, as HDF5 creates it) is flushed to disk and renamed; on any failure it is
    removed.

    Parameters
    ----------
    ds : xarray.Dataset
        The dataset (numpy- or dask-backed).
    path : str or Path
        Target file; its directory must exist.
    need_bytes : int, optional
        Free space required before writing [bytes]: an upper estimate of the file's size
        (default :func:`netcdf_need_bytes`, which a dask-backed dataset's caller may
        improve on).
    compress : bool
        zlib level 4 with shuffle on numeric variables of more than 16 values; variables
        along ``case`` are chunked one case per HDF5 chunk.
    fill : callable, optional
        ``fill(temporary_path)`` called after xarray wrote the file and before it is
        renamed: fills in the values (e.g. with h5netcdf, row by row).

    Returns
    -------
    Path
        ``path``.
    """
    path = Path(path)
    check_free_space(path.parent, netcdf_need_bytes(ds) if need_bytes is None
                     else int(need_bytes))
    ds = netcdf_safe(ds)
    encoding = netcdf_encoding(ds, compress)
    for name, enc in encoding.items():
        v = ds[name]
        if v.ndim > 1 and v.dims[0] == "case":
            enc["chunksizes"] = (1, *v.shape[1:])
    tmp = path.parent / f".{path.name}.{os.getpid()}-{secrets.token_hex(4)}.tmp"
    try:
        with _local_scheduler():
            ds.to_netcdf(tmp, engine="h5netcdf", encoding=encoding)
        if fill is not None:
            fill(tmp)
        fd = os.open(tmp, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    return path


def read_netcdf(path: str | Path) -> xr.Dataset:
    """Read a results file fully into memory (file closed on return).

    Parameters
    ----------
    path : str or Path
        A netCDF file written by :func:`write_netcdf` (h5netcdf engine).

    Returns
    -------
    xarray.Dataset
        The whole file, loaded.
    """
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        return ds.load()


def _label_units(units: str, n: int) -> list[str]:
    """Units of each of ``n`` labels from a variable's ``units``.

    ``"m s-1 | rad s-1"`` over 6 DOFs: the first 3 labels in m s-1, the last 3 in rad s-1.
    """
    parts = [p.strip() for p in str(units).split("|")]
    if len(parts) > 1 and n % len(parts) == 0:
        k = n // len(parts)
        return [parts[i // k] for i in range(n)]
    return [str(units).strip()] * n


def _header(name: str, units: str, label: Any = None) -> str:
    lab = "" if label is None else f"[{label}]"
    u = units.strip()
    return f"{name}{lab} ({u})" if u and u != "1" else f"{name}{lab}"


def write_csv(ds: xr.Dataset, directory: str | Path, stem: str = "results") -> list[Path]:
    """Export the variables of ``ds`` as CSV, one file per set of dimensions.

    Variables over ``time`` only go to ``<stem>.csv`` (columns ``time (s)`` then
    ``name (units)``); variables over ``time`` and one more dimension are flattened into
    columns ``name[label] (units)`` (the label from the dimension's coordinate, e.g.
    ``nu[surge] (m s-1)``, ``rpy[yaw] (rad)``; a ``units`` of ``"m s-1 | rad s-1"``
    gives the first labels the first unit, the others the second); variables over other
    dimensions go to ``<stem>_<dims>.csv`` in long format, with the units in the column
    names. Scalars go to ``<stem>_scalars.csv``. Numbers are written as the shortest
    decimal that reads back to the same float (Python's ``repr``: ``0.1``, not
    ``0.10000000000000001``), so the files round-trip exactly.

    Parameters
    ----------
    ds : xarray.Dataset
    directory : str or Path
    stem : str

    Returns
    -------
    list of Path
        Files written.
    """
    import pandas as pd

    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    groups: dict[tuple[str, ...], list[str]] = {}
    for name, v in ds.data_vars.items():
        key = v.dims
        if len(v.dims) == 2 and v.dims[0] == "time":
            key = ("time",)
        groups.setdefault(key, []).append(name)
    written = []

    def units(v: xr.DataArray) -> str:
        return str(v.attrs.get("units", ""))

    for dims, names in groups.items():
        if dims == ("time",):
            t_units = str(ds["time"].attrs.get("units", "s")) if "time" in ds.coords else "s"
            cols = {_header("time", t_units if "since" not in t_units else ""):
                    ds["time"].values}
            for n in names:
                v = ds[n]
                if v.ndim == 1:
                    cols[_header(n, units(v))] = v.values
                else:
                    other = v.dims[1]
                    labels = ds[other].values if other in ds.coords else range(v.shape[1])
                    per = _label_units(units(v), v.shape[1])
                    for j, lab in enumerate(labels):
                        cols[_header(n, per[j], lab)] = v.values[:, j]
            f = directory / f"{stem}.csv"
            pd.DataFrame(cols).to_csv(f, index=False)
        else:
            sub = ds[names]
            f = directory / (f"{stem}_{'_'.join(dims)}.csv" if dims else f"{stem}_scalars.csv")
            if dims:
                df = sub.to_dataframe()
                df.columns = [_header(c, units(ds[c])) for c in df.columns]
                df.to_csv(f)
            else:
                pd.DataFrame({_header(n, units(ds[n])): [ds[n].values.item()]
                              for n in names}).to_csv(f, index=False)
        written.append(f)
    return written
