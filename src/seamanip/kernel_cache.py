"""Whether a numba kernel is in the on-disk cache, and the notice before it compiles.

The compiled paths (``vehicles/coupled_kernels.py``, ``control/kernels.py``) load their
kernels before a timed run; the first run on a machine compiles them (tens of seconds to
minutes), and the user is told so before it starts.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from typing import Any

__all__ = ["is_cached", "announce_compile"]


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
