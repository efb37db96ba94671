"""The ``System`` protocol: what the run loop (:mod:`seamanip.sim.loop`) needs of a model.

A system is an immutable model with a flat state vector ``x`` and named, held inputs ``u``
(a mapping of names to arrays). It provides

* ``layout`` (:class:`StateLayout`): named blocks of the state, each with its size, unit and
  description, so results can be labelled and sliced by name;
* ``inputs`` (tuple of :class:`Input`): every input it accepts, with shape, unit and physical
  limits (a command beyond a limit is clipped *by the block that saturates* and the loop
  reports for how long each limit was active);
* ``rhs(t, x, u) -> dx/dt`` and ``outputs(t, x, u) -> {name: array}`` (the true signals that
  sensors and controllers may read);
* ``max_stable_step() -> float``: the largest fixed step [s] the system's explicit scheme is
  stable with, computed from its model (``inf`` if it has no such bound); the loop refuses a
  larger step before it starts.

Optional, found by ``getattr``:

* ``advance(t, x, u, H) -> x_new``: the system advances itself over one macro step ``H``
  with the inputs held (systems that sub-cycle a stiff part, e.g. a tether or a winch drum,
  through :func:`seamanip.sim.multirate.exchange_step`); without it the loop takes one
  classical RK4 step of ``rhs``;
* ``advance_span(t, x, u, H, n, per_out) -> X``: ``n`` such macro steps in one call (a
  compiled stretch), returning the states every ``per_out`` steps; the fixed mode then
  calls it between controller ticks and output samples instead of ``advance`` per step;
* ``prepare(method)``: one-off set-up for the loop's mode (``"fixed"`` or ``"adaptive"``)
  before the loop starts its clock (loading or compiling kernels, the step bound), so a
  run's real-time factor times the stepping only;
* ``normalise(x) -> x``: after every step (unit quaternions);
* ``events() -> list`` and ``on_event(t, x, i) -> x``: terminal events of the adaptive
  integrator (scipy's ``event(t, x)`` functions with ``direction``), located and restarted
  from by the loop (e.g. a joint entering its friction stick band);
* ``check_state(t, x) -> str | None``: a physical-sanity check run at every output sample
  (returns what is wrong, naming the block, or None);
* ``state_names() -> dict``: extra labels for outputs.

:class:`FunctionSystem` builds a system from plain functions (as a test or a user would).

Model vs state: a system object holds parameters only; the loop owns the state arrays.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

Array = NDArray[np.float64]

__all__ = [
    "Block",
    "FunctionSystem",
    "Input",
    "StateLayout",
    "System",
]


@dataclass(frozen=True)
class Block:
    """One named block of a state vector.

    Parameters
    ----------
    name : str
        Name (unique in its layout), e.g. ``"hull.position"``.
    size : int
        Number of entries (>= 0).
    unit : str
        UDUNITS unit of the entries (``"1"`` if dimensionless, ``"mixed"`` if they differ).
    description : str
        What the entries are, in which frame.
    """

    name: str
    size: int
    unit: str = "1"
    description: str = ""

    def __post_init__(self) -> None:
        if not isinstance(self.size, int | np.integer) or self.size < 0:
            raise ValueError(f"Block {self.name!r}: size = {self.size!r}; allowed an integer >= 0")


class StateLayout:
    """Named, contiguous blocks of a flat state vector.

    Parameters
    ----------
    blocks : sequence of Block
        In storage order.

    Attributes
    ----------
    blocks : tuple of Block
    size : int
        Total length of the state vector.
    """

    def __init__(self, blocks: Sequence[Block]) -> None:
        self.blocks: tuple[Block, ...] = tuple(blocks)
        self._slices: dict[str, slice] = {}
        i = 0
        for b in self.blocks:
            if b.name in self._slices:
                raise ValueError(f"StateLayout: block name {b.name!r} appears twice")
            self._slices[b.name] = slice(i, i + int(b.size))
            i += int(b.size)
        self.size: int = i

    def __getitem__(self, name: str) -> slice:
        """Slice of block ``name``."""
        try:
            return self._slices[name]
        except KeyError:
            raise KeyError(f"state block {name!r} does not exist; blocks are "
                           f"{list(self._slices)}") from None

    def __contains__(self, name: object) -> bool:
        return name in self._slices

    @property
    def names(self) -> tuple[str, ...]:
        """Block names in storage order."""
        return tuple(self._slices)

    def block_of(self, index: int) -> Block:
        """The block holding state entry ``index``.

        Parameters
        ----------
        index : int
            Position in the state vector.

        Returns
        -------
        Block
        """
        for b in self.blocks:
            s = self._slices[b.name]
            if s.start <= index < s.stop:
                return b
        raise IndexError(f"state index {index} outside the layout (size {self.size})")

    def shifted(self, prefix: str, offset: int = 0) -> list[tuple[str, slice]]:
        """``(prefix + name, slice + offset)`` of every block (for composing layouts).

        Parameters
        ----------
        prefix : str
            Added in front of each block name.
        offset : int
            Added to each slice.

        Returns
        -------
        list of (str, slice)
        """
        return [(prefix + n, slice(s.start + offset, s.stop + offset))
                for n, s in self._slices.items()]


@dataclass(frozen=True)
class Input:
    """A named input of a system.

    Parameters
    ----------
    name : str
        Key in the input mapping ``u``.
    shape : tuple of int
        Shape of the value.
    unit : str
        UDUNITS unit.
    lower, upper : array_like or None
        Physical limits (e.g. a bus voltage, thruster signals in [-1, 1]); None: unbounded.
        The system saturates at them; the loop clips a controller's command to them and
        reports the time each limit was active.
    default : array_like or None
        Value held before any controller writes it (default zeros).
    description : str
        What the input is.
    """

    name: str
    shape: tuple[int, ...]
    unit: str = "1"
    lower: ArrayLike | None = None
    upper: ArrayLike | None = None
    default: ArrayLike | None = None
    description: str = ""

    def initial(self) -> Array:
        """The held value before the first command.

        Returns
        -------
        ndarray
        """
        if self.default is None:
            return np.zeros(self.shape)
        return np.broadcast_to(np.asarray(self.default, float), self.shape).copy()

    def clip(self, value: ArrayLike) -> tuple[Array, Array]:
        """Clip ``value`` to the limits.

        Parameters
        ----------
        value : array_like
            Commanded value.

        Returns
        -------
        clipped : ndarray
        active : ndarray of bool
            Where a limit was active.
        """
        a = np.array(value, dtype=float)
        b = a
        if self.lower is not None:
            b = np.maximum(b, np.asarray(self.lower, float))
        if self.upper is not None:
            b = np.minimum(b, np.asarray(self.upper, float))
        return b, b != a


@runtime_checkable
class System(Protocol):
    """What the run loop needs of a model (see the module docstring)."""

    layout: StateLayout
    inputs: tuple[Input, ...]

    def rhs(self, t: float, x: Array, u: Mapping[str, Array]) -> Array:
        """State derivative at ``(t, x)`` with inputs ``u`` held.

        Parameters
        ----------
        t : float
            Time [s].
        x : ndarray
            State.
        u : mapping
            Inputs by name.

        Returns
        -------
        ndarray
        """
        ...

    def outputs(self, t: float, x: Array, u: Mapping[str, Array]) -> Mapping[str, ArrayLike]:
        """True signals at ``(t, x)`` (what sensors can measure).

        Parameters
        ----------
        t : float
            Time [s].
        x : ndarray
            State.
        u : mapping
            Inputs by name.

        Returns
        -------
        mapping of str to array_like
        """
        ...

    def max_stable_step(self) -> float:
        """Largest stable fixed step [s] of the system's explicit scheme (``inf``: none).

        Returns
        -------
        float
        """
        ...


@dataclass(frozen=True, eq=False)
class FunctionSystem:
    """A :class:`System` made of plain functions.

    Parameters
    ----------
    rhs : callable
        ``rhs(t, x, u) -> dx/dt``.
    size : int
        State length (one block ``"x"`` unless ``blocks`` is given).
    inputs : sequence of Input
        The inputs (their defaults are held until a controller writes them).
    outputs : callable, optional
        ``outputs(t, x, u) -> {name: array}``; default ``{"x": x}``.
    max_step : float
        Returned by :meth:`max_stable_step` [s].
    normalise : callable, optional
        ``x -> x`` after every step.
    blocks : sequence of Block, optional
        Named state blocks (their sizes must add up to ``size``).
    name : str
        For messages.
    """

    rhs_fn: Callable[[float, Array, Mapping[str, Array]], Array]
    size: int
    inputs: tuple[Input, ...] = ()
    outputs_fn: Callable[[float, Array, Mapping[str, Array]], Mapping[str, ArrayLike]] | None = None
    max_step: float = np.inf
    normalise_fn: Callable[[Array], Array] | None = None
    blocks: tuple[Block, ...] | None = None
    name: str = "system"
    layout: StateLayout = field(init=False)

    def __post_init__(self) -> None:
        blocks = self.blocks or (Block("x", int(self.size), "mixed", "state"),)
        lay = StateLayout(blocks)
        if lay.size != self.size:
            raise ValueError(f"FunctionSystem {self.name!r}: blocks add up to {lay.size} "
                             f"entries; size = {self.size}")
        object.__setattr__(self, "layout", lay)
        object.__setattr__(self, "inputs", tuple(self.inputs))

    def rhs(self, t: float, x: Array, u: Mapping[str, Array]) -> Array:
        """``rhs_fn(t, x, u)``.

        Parameters
        ----------
        t : float
            Time [s].
        x : ndarray
            State.
        u : mapping
            Inputs.

        Returns
        -------
        ndarray
        """
        return self.rhs_fn(t, x, u)

    def outputs(self, t: float, x: Array, u: Mapping[str, Array]) -> Mapping[str, ArrayLike]:
        """``outputs_fn(t, x, u)`` or ``{"x": x}``.

        Parameters
        ----------
        t : float
            Time [s].
        x : ndarray
            State.
        u : mapping
            Inputs.

        Returns
        -------
        mapping
        """
        if self.outputs_fn is None:
            return {"x": x}
        return self.outputs_fn(t, x, u)

    def max_stable_step(self) -> float:
        """The ``max_step`` given.

        Returns
        -------
        float
        """
        return float(self.max_step)

    def normalise(self, x: Array) -> Array:
        """``normalise_fn(x)`` or ``x``.

        Parameters
        ----------
        x : ndarray
            State after a step.

        Returns
        -------
        ndarray
        """
        return x if self.normalise_fn is None else self.normalise_fn(x)


def describe_inputs(system: Any) -> dict[str, Input]:
    """The inputs of ``system`` by name.

    Parameters
    ----------
    system : System

    Returns
    -------
    dict of str to Input
    """
    return {i.name: i for i in getattr(system, "inputs", ())}
