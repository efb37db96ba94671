"""numba's on-disk cache of the kernels: lookup, compile notice, consistency.

Whether a kernel is in the cache, the notice before it compiles, and the cache's
consistency with the kernels' sources.

The compiled paths (``vehicles/coupled_kernels.py``, ``control/kernels.py``) load their
kernels before a timed run; the first run on a machine compiles them (tens of seconds to
minutes), and the user is told so before it starts.

Consistency: numba validates a cached kernel against the modification time and size of
the kernel's *own* source file only. A kernel that calls kernels of another module
(``control/kernels.py`` calls ``dynamics/kernels.py``) keeps running the callees' old
machine code from its cache after only the callee's file changed (an edited checkout, a
``git pull``). :func:`ensure_fresh` (run when ``seamanip`` is imported) keeps a digest of
all kernel sources (:data:`KERNEL_MODULES`) beside the cache and, when it differs, removes
the cache files of those modules, so that they recompile together. It handles numba's
in-tree cache (``__pycache__`` beside the sources) and ``NUMBA_CACHE_DIR``.
"""

from __future__ import annotations

import hashlib
import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

__all__ = ["KERNEL_MODULES", "announce_compile", "ensure_fresh", "is_cached",
           "sources_digest"]

#: the package's modules with cached numba kernels (paths relative to the package;
#: ``tests/test_kernel_cache.py`` checks that the list is complete)
KERNEL_MODULES = (
    "actuators/kernels.py",
    "control/kernels.py",
    "dynamics/kernels.py",
    "systems/signal_kernels.py",
    "tether/kernels.py",
    "tether/splash_zone.py",
    "vehicles/coupled_kernels.py",
    "vehicles/kernels.py",
)

_PACKAGE = Path(__file__).resolve().parent
_STAMP = "seamanip-kernel-sources.sha1"


def _cache_dirs(source: Path) -> list[Path]:
    """Where numba may keep the cache files of ``source``'s kernels."""
    dirs = [source.parent / "__pycache__"]
    user = os.environ.get("NUMBA_CACHE_DIR")
    if user:
        try:
            from numba.core.caching import _CacheLocator

            dirs.append(Path(user) / _CacheLocator.get_suitable_cache_subpath(str(source)))
        except Exception:  # numba internals moved: the in-tree cache only
            pass
    return dirs


def sources_digest(package: Path = _PACKAGE) -> str:
    """SHA-1 of the kernel modules' sources (:data:`KERNEL_MODULES`).

    Parameters
    ----------
    package : Path
        The package directory.

    Returns
    -------
    str
        Hex digest.
    """
    h = hashlib.sha1()
    for rel in KERNEL_MODULES:
        h.update(rel.encode())
        try:
            h.update((package / rel).read_bytes())
        except OSError:
            h.update(b"missing")
    return h.hexdigest()


def ensure_fresh(package: Path = _PACKAGE) -> bool:
    """Remove the kernels' cache files if any kernel source changed since they were made.

    Parameters
    ----------
    package : Path
        The package directory.

    Returns
    -------
    bool
        True if cache files were removed (the kernels compile again on first use).
        Best effort: a read-only location or a concurrent removal is not an error.
    """
    digest = sources_digest(package)
    stems: dict[Path, list[str]] = {}
    for rel in KERNEL_MODULES:
        src = package / rel
        for d in _cache_dirs(src):
            stems.setdefault(d, []).append(src.stem)
    removed = False
    for d, names in stems.items():
        stamp = d / _STAMP
        try:
            if stamp.read_text() == digest:
                continue
        except OSError:
            pass
        for stem in names:
            try:
                stale = [p for p in d.glob(f"{stem}.*") if p.suffix in (".nbi", ".nbc")]
            except OSError:
                stale = []
            for p in stale:
                try:
                    p.unlink()
                    removed = True
                except OSError:
                    pass
        try:
            d.mkdir(parents=True, exist_ok=True)
            tmp = d / f"{_STAMP}.{os.getpid()}.tmp"
            tmp.write_text(digest)
            os.replace(tmp, stamp)
        except OSError:
            pass
    return removed


def is_cached(dispatcher: Any) -> bool:
    """Whether numba's on-disk cache holds an entry for ``dispatcher``'s source.

    Parameters
    ----------
    dispatcher : numba dispatcher
        A ``@njit(cache=True)`` function.

    Returns
    -------
    bool
        False also when numba's internals moved (only a notice depends on it).
    """
    try:
        return bool(dispatcher._cache._cache_file._load_index())
    except Exception:  # numba internals moved: assume not cached
        return False


def announce_compile(dispatcher: Any, what: str, duration: str,
                     notify: Callable[[str], Any] | None = None) -> bool:
    """Say that ``dispatcher`` will compile now, if it is not in the cache.

    Parameters
    ----------
    dispatcher : numba dispatcher
        The kernel about to be called for the first time in this process.
    what : str
        What it is, for the message ("the coupled ROV kernels").
    duration : str
        How long a compile takes ("1-3 minutes").
    notify : callable, optional
        ``notify(message)``; default: a line on stderr.

    Returns
    -------
    bool
        True if it will compile.
    """
    if is_cached(dispatcher):
        return False
    msg = (f"seamanip: compiling {what} (numba; once per installed version and machine, "
           f"{duration}; cached afterwards)")
    if notify is None:
        print(msg, file=sys.stderr, flush=True)
    else:
        notify(msg)
    return True
