"""Physical-sanity bounds on the state, checked by the run loop at every output sample.

A fixed step slightly above a mode's stability limit, or a model pushed outside its range,
does not always give a non-finite state at once: it can grow for many steps through values
that are finite but physically impossible (a hull spinning at 50 rad/s, a tether node at
300 m/s) and end as a "result". The run loop stops a run whose state leaves these bounds
(:class:`~seamanip.sim.loop.SimulationDivergedError`, partial results kept), naming the
time, the block, the entry, the value and the bound.

The bounds are declared per state-block name, so every system whose layout uses the
project's block names (``hull.twist``, ``joints.qd``, ``tether.nodes``...) gets them
through :class:`SanityChecked`. They are far outside anything the modelled hardware can
do, so that they never stop a physical run, and far inside what a growing instability
passes through:

* hull: 20 m s-1 per linear velocity component (work-class ROVs top out near 2 m s-1,
  support vessels near 10 m s-1) and 20 rad s-1 per angular rate (about 3 turns per
  second);
* joints: 100 rad s-1 (the platform's and the arms' drives reach about 3 rad s-1 at the
  joint);
* tether nodes: 100 m s-1 per velocity component (the nodes move with the vehicle, the
  waves and the winch, metres per second; the cable's axial waves carry force, not node
  speed).

No library has such a table; it is a few lines of numpy.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]

__all__ = ["DEFAULT_BOUNDS", "SanityBound", "SanityChecked", "first_violation"]


def _all(n: int) -> slice:
    return slice(0, n)


def _first_half(n: int) -> slice:
    return slice(0, n // 2)


def _second_half(n: int) -> slice:
    return slice(n // 2, n)


def _head3(n: int) -> slice:
    return slice(0, min(3, n))


def _tail3(n: int) -> slice:
    return slice(min(3, n), n)


@dataclass(frozen=True)
class SanityBound:
    """A largest absolute value for some entries of one state block.

    Attributes
    ----------
    block : str
        State block name (``StateLayout`` of the system).
    limit : float
        Largest allowed absolute value of an entry, in ``unit``.
    unit : str
        UDUNITS unit of the entries.
    what : str
        What the entries are, for the message ("hull angular rate").
    part : callable
        ``part(block_size) -> slice`` of the block's entries bounded.
    """

    block: str
    limit: float
    unit: str
    what: str
    part: Callable[[int], slice] = _all


#: The bounds of the project's state blocks (module docstring).
DEFAULT_BOUNDS: tuple[SanityBound, ...] = (
    SanityBound("hull.twist", 20.0, "m s-1", "hull velocity component", _head3),
    SanityBound("hull.twist", 20.0, "rad s-1", "hull angular rate", _tail3),
    SanityBound("joints.qd", 100.0, "rad s-1", "joint rate"),
    SanityBound("tether.nodes", 100.0, "m s-1", "tether node velocity component",
                _second_half),
)


def first_violation(x: Array, layout: object, bounds: Sequence[SanityBound]) -> str | None:
    """The first bound that ``x`` breaks, as a message, or None.

    Parameters
    ----------
    x : ndarray (nx,)
        State.
    layout : StateLayout
        The system's layout (blocks absent from it are skipped).
    bounds : sequence of SanityBound

    Returns
    -------
    str or None
        E.g. ``"hull angular rate |x| = 53.1 rad s-1 (state block 'hull.twist' entry 5)
        above the sanity bound 20 rad s-1"``.
    """
    names = {b.name: b for b in layout.blocks}
    for sb in bounds:
        blk = names.get(sb.block)
        if blk is None or blk.size == 0:
            continue
        s = layout[sb.block]
        part = sb.part(blk.size)
        v = np.abs(np.asarray(x[s])[part])
        if v.size == 0:
            continue
        i = int(np.argmax(v))
        if v[i] > sb.limit:
            return (f"{sb.what} |x| = {v[i]:.4g} {sb.unit} (state block {sb.block!r} entry "
                    f"{part.start + i}) above the sanity bound {sb.limit:g} {sb.unit}")
    return None


class SanityChecked:
    """Mixin: ``check_state(t, x)`` against the class's ``sanity_bounds`` on ``layout``.

    ``sanity_bounds`` defaults to :data:`DEFAULT_BOUNDS`; a system overrides it to add its
    own.
    """

    sanity_bounds: tuple[SanityBound, ...] = DEFAULT_BOUNDS

    def check_state(self, t: float, x: Array) -> str | None:
        """Physical-sanity check of the state at an output sample.

        Parameters
        ----------
        t : float
            Time [s] (unused: the bounds do not depend on it).
        x : ndarray (nx,)
            State.

        Returns
        -------
        str or None
            What is wrong, or None.
        """
        return first_violation(x, self.layout, self.sanity_bounds)
