"""Safe writing of results: atomic files, output-directory checks, locks, untrusted reads.

Everything the scenario layer writes goes through this module, so that the guarantees of
``seamanip run`` and ``seamanip sweep`` hold in one place:

* **Atomic, umask-honouring files.** :func:`write_bytes_atomic` (from
  :mod:`seamanip.sim.results`, re-exported here) writes into a temporary file next to the
  target (created with mode ``0o666`` minus the umask, like any file a program creates;
  ``tempfile.mkstemp`` would make it ``0600``), flushes it to disk and renames it. On any
  failure the temporary file is removed: nothing half-written stays.
* **netCDF without HDF5 meeting a full disk.** :func:`write_netcdf` (the same function as
  :func:`seamanip.sim.results.write_netcdf`) serialises a small dataset to netCDF-4 in
  memory (h5netcdf into a buffer) and writes the bytes with plain ``os.write``. Why: when
  HDF5 itself writes into a full file system, the failed writes
  surface in h5py's object deallocators, the library's metadata cache is left
  inconsistent, and closing the file crashes the process (a segfault, exit 139: h5py
  issue #914, "bug in external lib"). Writing the bytes ourselves turns a full disk into
  one ``OSError`` (``ENOSPC``), checked first against the free space of the file system.
  A large dataset (above :data:`seamanip.sim.results.STREAM_ABOVE_BYTES`: a long run's,
  a sweep's combined time series) is written chunk by chunk by HDF5 itself
  (:func:`write_netcdf_streamed`), so that its file is never held in memory, after the
  free-space check for all of its variables uncompressed.
* **One-line errors for the user's side of the machine.** :func:`output_error` turns an
  ``OSError`` met while writing (no space, read-only file system, permission denied, a
  path under a regular file, an immutable directory, ...) into a
  :class:`~seamanip.scenarios.load.ScenarioError`: one line, exit code 2.
* **``--force`` replaces only what seamanip wrote.** Every results directory holds the
  marker file :data:`MARKER` (``.seamanip-results``); :func:`check_out_dir` lets ``force``
  replace an existing directory only if it has the marker (or is empty, or is a results
  directory written before the marker existed: ``summary.json`` with a
  ``seamanip_version`` and only file names seamanip writes).
* **One run per output directory.** :class:`DirectoryLock` holds an exclusive ``flock`` on
  ``.DIR.lock`` next to ``DIR`` while a run or sweep writes ``DIR``: a second run into the
  same ``DIR`` is refused with one line naming the first one's pid. The kernel releases the
  lock when its holder dies, so a lock file left by a killed run (a dead pid) is taken over
  without any guessing about pids.
* **Untrusted reads.** :func:`open_results` opens a ``results.nc`` (for ``seamanip plot``
  and sweep resume) only after checking its size, its HDF5 signature and the size its
  variables declare, so that a small crafted file cannot make the reader allocate
  hundreds of megabytes; any problem is one line.

The atomic byte writer lives in :mod:`seamanip.sim.results` (why it is written by hand is
said there); the locks and directory checks are built here on ``os.replace`` and
``fcntl.flock``.
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import io
import json
import math
import os
import re
import shutil
import stat
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import xarray as xr

from seamanip.scenarios.load import ScenarioError
from seamanip.sim.results import (
    SPACE_MARGIN_BYTES,
    check_free_space,
    netcdf_bytes,
    write_bytes_atomic,
    write_netcdf,
    write_netcdf_streamed,
)

__all__ = [
    "MARKER",
    "SPACE_MARGIN_BYTES",
    "DirectoryLock",
    "check_free_space",
    "check_out_dir",
    "netcdf_bytes",
    "open_results",
    "output_error",
    "real_out",
    "write_bytes_atomic",
    "write_netcdf",
    "write_netcdf_streamed",
    "write_text_atomic",
]

#: Name of the marker file in every results directory seamanip writes.
MARKER = ".seamanip-results"

#: Names seamanip writes into a results directory (for directories without the marker).
_OWN_NAMES = re.compile(r"(results\.nc|summary\.json|[\w\-]+\.png|results[\w\-]*\.csv|"
                        + re.escape(MARKER) + r")")

_HINTS = {
    errno.ENOSPC: "free some space, or another --out",
    errno.EDQUOT: "free some space (disk quota), or another --out",
    errno.EFBIG: "a file system that takes larger files, or another --out",
    errno.EROFS: "a writable file system (--out)",
    errno.EACCES: "a directory you may write to (--out)",
    errno.EPERM: "a directory you may write to (not immutable or append-only) (--out)",
    errno.ENOTDIR: "a path whose parents are directories (--out)",
    errno.EEXIST: "a path that does not exist yet, or a directory (--out)",
    errno.EISDIR: "a file path, not a directory",
    errno.ENAMETOOLONG: "a shorter path",
    errno.ELOOP: "a path without symbolic-link loops",
    errno.EMLINK: "a directory with fewer entries",
    errno.ENOENT: "an existing parent directory",
    errno.EIO: "a working disk (an input/output error was reported)",
}

#: errno values that are the user's (or the machine's) side, not a bug of seamanip.
USER_ERRNOS = frozenset(_HINTS)


def output_error(
    e: OSError, path: str | Path | None = None, what: str = "cannot write"
) -> ScenarioError:
    """One-line :class:`ScenarioError` for an ``OSError`` met while writing results.

    Parameters
    ----------
    e : OSError
        The error.
    path : str or Path, optional
        The path concerned (default: the error's own file name).
    what : str
        What was being done (``"cannot write"``, ``"cannot create the output directory"``).

    Returns
    -------
    ScenarioError
        ``path: what: <strerror> (<ERRNO>); allowed: <hint>``.
    """
    name = errno.errorcode.get(e.errno or 0, "")
    reason = e.strerror or str(e)
    return ScenarioError(
        f"{what}: {reason}" + (f" ({name})" if name else ""),
        file=path if path is not None else (e.filename or None),
        allowed=_HINTS.get(e.errno or 0, "a writable location with free space (--out)"),
    )


# --- writing files ---------------------------------------------------------------------------


def write_text_atomic(path: str | Path, text: str) -> Path:
    """:func:`write_bytes_atomic` of UTF-8 text.

    Parameters
    ----------
    path : str or Path
        Target file.
    text : str
        Content.

    Returns
    -------
    Path
        ``path``.
    """
    return write_bytes_atomic(path, text.encode("utf-8"))


def write_figure(fig: Any, path: str | Path, dpi: int = 120) -> Path:
    """Render a matplotlib figure to PNG in memory and write it atomically.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure (not closed here).
    path : str or Path
        Target ``.png``.
    dpi : int
        Resolution.

    Returns
    -------
    Path
        ``path``.
    """
    buf = io.BytesIO()
    fig.savefig(buf, dpi=dpi, format="png")
    return write_bytes_atomic(path, buf.getbuffer())


# --- output directories ----------------------------------------------------------------------


def real_out(out: str | Path) -> Path:
    """The directory an ``--out`` path really names (symbolic links followed, absolute).

    Parameters
    ----------
    out : str or Path
        As the user gave it (``.``, a symbolic link, a relative path...).

    Returns
    -------
    Path
        ``os.path.realpath(out)``: the run writes and replaces this directory, so that a
        link given as ``--out`` keeps pointing at the new results.
    """
    return Path(os.path.realpath(out))


def _is_own_directory(d: Path) -> bool:
    """True if ``d`` is a results directory seamanip wrote (marker, or the old layout)."""
    marker = d / MARKER
    if marker.is_file() and not marker.is_symlink():
        return True
    names = [p.name for p in d.iterdir()]
    if not names:
        return True  # an empty directory: replacing it loses nothing
    if "summary.json" not in names or "results.nc" not in names:
        return False
    if not all(_OWN_NAMES.fullmatch(n) for n in names):
        return False
    try:
        with open(d / "summary.json", "rb") as f:
            s = json.loads(f.read(1 << 20))
    except (OSError, ValueError):
        return False
    return isinstance(s, dict) and "seamanip_version" in s


def check_out_dir(out: str | Path, force: bool, *, shown: str | Path | None = None) -> Path:
    """Check, without writing, that a run may write ``out``; return its real path.

    Refused with one line (:class:`ScenarioError`): an existing ``out`` without ``force``;
    with ``force``, an ``out`` that is not a directory seamanip wrote (see the module
    docstring), the current directory or one of its parents; a path under a regular file.

    Parameters
    ----------
    out : str or Path
        The results directory as given.
    force : bool
        Whether an existing results directory may be replaced.
    shown : str or Path, optional
        How to name ``out`` in messages (default ``out``).

    Returns
    -------
    Path
        :func:`real_out` of ``out``.
    """
    shown = out if shown is None else shown
    real = real_out(out)
    try:
        exists = real.exists()
        if exists and not real.is_dir():
            raise ScenarioError("output path is a file", file=shown, allowed="a directory path")
        if exists and not force:
            raise ScenarioError("output directory exists", file=shown,
                                allowed="a new directory, or --force to replace it")
        if exists:
            cwd = Path(os.path.realpath(os.getcwd()))
            if real == cwd or real in cwd.parents:
                raise ScenarioError(
                    "--force cannot replace the current directory or one of its parents",
                    file=shown, allowed="a results directory below the current one")
            if not _is_own_directory(real):
                raise ScenarioError(
                    f"not a results directory written by seamanip (no {MARKER} marker); "
                    "--force replaces only those", file=shown,
                    allowed="a new directory, or remove or rename this one yourself")
        anc = real.parent
        while not anc.exists():
            if anc.is_symlink():
                raise ScenarioError("a parent of the output path is a dangling symbolic link",
                                    file=shown, value=str(anc),
                                    allowed="a path whose parents are directories")
            anc = anc.parent
        if not anc.is_dir():
            raise ScenarioError("a parent of the output path is a file, not a directory",
                                file=shown, value=str(anc),
                                allowed="a path whose parents are directories")
    except OSError as e:  # e.g. a symbolic-link loop, permission denied on a parent
        raise output_error(e, shown, "cannot use the output path") from None
    return real


def make_parent(real: Path, shown: str | Path) -> None:
    """Create the parent directories of ``real`` (one-line error on failure).

    Parameters
    ----------
    real : Path
        The results directory (real path).
    shown : str or Path
        Its name in messages.
    """
    try:
        real.parent.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise output_error(e, shown, "cannot create the output directory") from None


def replace_directory(tmp: Path, out: Path) -> None:
    """Move the finished ``tmp`` to ``out``, replacing an existing ``out``.

    The caller checked ``--force`` (:func:`check_out_dir`) and holds the lock. An existing
    ``out`` is renamed aside (``.NAME.old-PID``), ``tmp`` renamed into place, then the old
    one deleted; if the second rename fails the old one is put back.

    Parameters
    ----------
    tmp : Path
        The finished directory.
    out : Path
        Its final (real) path.
    """
    if out.exists():
        trash = out.parent / f".{out.name}.old-{os.getpid()}"
        os.replace(out, trash)
        try:
            os.replace(tmp, out)
        except BaseException:
            os.replace(trash, out)
            raise
        shutil.rmtree(trash, ignore_errors=True)
    else:
        os.replace(tmp, out)


def write_marker(directory: Path, info: Mapping[str, Any]) -> None:
    """Write the :data:`MARKER` file saying seamanip wrote ``directory``.

    Parameters
    ----------
    directory : Path
        A results directory being written.
    info : mapping
        JSON-serialisable content (version, kind).
    """
    write_text_atomic(directory / MARKER, json.dumps(dict(info)) + "\n")


class DirectoryLock:
    """Exclusive lock of an output directory: ``flock`` on ``.NAME.lock`` beside it.

    Use as a context manager around everything a run does to ``DIR`` and ``DIR.partial``.
    The lock file holds the pid of its holder (for the message of a refused run) and is
    removed on release. A lock file left behind by a killed run is free (the kernel drops
    the ``flock`` of a dead process) and is taken over; after taking a lock the file is
    checked to still be the one at the path, so a holder removing it at the same moment
    cannot let two runs in.

    Parameters
    ----------
    out : Path
        The (real) output directory.
    shown : str or Path, optional
        Its name in messages.
    """

    def __init__(self, out: Path, shown: str | Path | None = None) -> None:
        self.out = Path(out)
        self.shown = shown if shown is not None else out
        self.path = self.out.parent / f".{self.out.name}.lock"
        self.fd: int | None = None

    def acquire(self) -> DirectoryLock:
        """Take the lock or raise :class:`ScenarioError` if another run holds it.

        Returns
        -------
        DirectoryLock
            ``self``.
        """
        for _ in range(100):
            try:
                fd = os.open(self.path, os.O_RDWR | os.O_CREAT | getattr(os, "O_CLOEXEC", 0),
                             0o666)
            except OSError as e:
                raise output_error(e, self.shown, "cannot create the lock file") from None
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                holder = os.read(fd, 32).decode("ascii", "replace").strip()
                os.close(fd)
                who = f" (pid {holder})" if holder.isdigit() else ""
                raise ScenarioError(
                    f"another seamanip run{who} is writing this output directory",
                    file=self.shown, allowed="wait for it to finish, or another --out",
                ) from None
            except OSError as e:
                os.close(fd)
                raise output_error(e, self.shown, "cannot lock the output directory") from None
            try:
                here = os.stat(self.path)
            except FileNotFoundError:
                here = None
            mine = os.fstat(fd)
            if here is None or (here.st_dev, here.st_ino) != (mine.st_dev, mine.st_ino):
                os.close(fd)  # the previous holder removed it meanwhile: lock the new one
                continue
            os.ftruncate(fd, 0)
            os.write(fd, f"{os.getpid()}\n".encode())
            self.fd = fd
            return self
        raise ScenarioError("cannot lock the output directory (lock file keeps changing)",
                            file=self.shown, allowed="another --out")

    def release(self) -> None:
        """Remove the lock file and release the lock (idempotent)."""
        if self.fd is None:
            return
        with contextlib.suppress(OSError):
            os.unlink(self.path)
        os.close(self.fd)
        self.fd = None

    def __enter__(self) -> DirectoryLock:
        return self.acquire()

    def __exit__(self, *exc: Any) -> None:
        self.release()


# --- reading untrusted results -----------------------------------------------------------------

#: Largest ``results.nc`` read by ``plot`` and sweep resume [bytes].
MAX_RESULTS_FILE_BYTES = 4 * 1024**3
#: Largest in-memory size the variables of a results file may declare [bytes].
MAX_RESULTS_DECLARED_BYTES = 2 * 1024**3
#: A file may declare at most this many times its own size (plus 64 MiB) of data.
MAX_EXPANSION = 200

_HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"


def declared_nbytes(ds: xr.Dataset) -> int:
    """Bytes the variables of a lazily opened dataset would take in memory.

    Parameters
    ----------
    ds : xarray.Dataset
        Opened without loading.

    Returns
    -------
    int
        Sum over variables and coordinates of size x item size.
    """
    total = 0
    for v in (*ds.variables.values(),):
        n = math.prod(int(s) for s in v.shape)
        total += n * max(int(v.dtype.itemsize), 8 if v.dtype.kind == "O" else 1)
    return total


@contextlib.contextmanager
def _opened(path: Path) -> Iterator[xr.Dataset]:
    with xr.open_dataset(path, engine="h5netcdf", cache=False) as ds:
        yield ds


def open_results(path: str | Path, *, allow_large: bool = False) -> xr.Dataset:
    """Read a ``results.nc`` that may be corrupt or crafted; one-line errors.

    Checked before any data is loaded: a regular file of at most
    :data:`MAX_RESULTS_FILE_BYTES`, the HDF5 signature, and a declared in-memory size of at
    most ``min(MAX_RESULTS_DECLARED_BYTES, MAX_EXPANSION x file size + 64 MiB)`` (lifted by
    ``allow_large``).

    Parameters
    ----------
    path : str or Path
        The file.
    allow_large : bool
        Skip the declared-size bound (``--allow-large``).

    Returns
    -------
    xarray.Dataset
        Loaded into memory, file closed.

    Raises
    ------
    ScenarioError
        Not a regular file, too large, not netCDF-4/HDF5, truncated or unreadable.
    """
    path = Path(path)
    try:
        st = os.stat(path)
    except OSError as e:
        raise output_error(e, path, "cannot read") from None
    if not stat.S_ISREG(st.st_mode):
        raise ScenarioError("not a regular file", file=path, allowed="a results.nc file")
    if st.st_size > MAX_RESULTS_FILE_BYTES and not allow_large:
        raise ScenarioError(f"file too large ({st.st_size} bytes)", file=path,
                            allowed=f"at most {MAX_RESULTS_FILE_BYTES} bytes, or --allow-large")
    try:
        with open(path, "rb") as f:
            head = f.read(8)
    except OSError as e:
        raise output_error(e, path, "cannot read") from None
    if head != _HDF5_SIGNATURE:
        raise ScenarioError("not a netCDF-4 file (no HDF5 signature)", file=path,
                            allowed="a results.nc written by seamanip")
    limit = min(MAX_RESULTS_DECLARED_BYTES, MAX_EXPANSION * st.st_size + 64 * 1024**2)
    try:
        with _opened(path) as ds:
            n = declared_nbytes(ds)
            if n > limit and not allow_large:
                raise ScenarioError(
                    f"variables declare {n} bytes, too much for a {st.st_size}-byte file",
                    file=path, allowed=f"at most {limit} bytes, or --allow-large")
            return ds.load()
    except ScenarioError:
        raise
    except MemoryError:
        raise ScenarioError("not enough memory to read it", file=path,
                            allowed="a smaller results file") from None
    except Exception as e:  # noqa: BLE001  (h5py/h5netcdf/xarray raise many types on bad files)
        raise ScenarioError(f"cannot read results.nc: {type(e).__name__}: {e}", file=path,
                            allowed="a complete results.nc written by seamanip") from None
