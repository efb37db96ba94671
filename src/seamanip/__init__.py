"""seamanip: manipulators and equipment on marine vehicles.

See ``seamanip.frames`` for the one internal frame and unit convention used everywhere.
"""

__version__ = "0.1.0"

from seamanip.kernel_cache import ensure_fresh as _ensure_fresh

_ensure_fresh()  # numba's cache of the kernels consistent with their sources
