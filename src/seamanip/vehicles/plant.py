"""A vehicle alone (hull, thrusters, current) as a ``System`` of the run loop.

:class:`VehiclePlant` wraps the vehicle block's own equations (:func:`seamanip.vehicles.rov.rhs`:
Fossen's 6-DoF model with added mass, damping, restoring and the thrusters' motor states,
paper 000's PMP, PSU, HE and BGE blocks) with the names the run loop
(:func:`seamanip.sim.loop.simulate`) needs: state blocks, the thruster input ``u`` (each in
[-1, 1]), outputs for sensors and controllers, and a step bound from its own Jacobian.
In the run loop's fixed mode the steps go through the compiled kernel
(:func:`seamanip.vehicles.kernels.rk4_span`: stretches of RK4 steps of
:func:`~seamanip.vehicles.kernels.vehicle_rhs`, tested equal to ``rov.rhs``) unless
``implementation="reference"``.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seamanip import frames as fr
from seamanip.sim.sanity import SanityChecked
from seamanip.sim.stability import StepBound, rk4_step_bound
from seamanip.sim.system import Block, Input, StateLayout
from seamanip.vehicles import rov as rv

Array = NDArray[np.float64]

__all__ = ["VehiclePlant"]


class VehiclePlant(SanityChecked, StepBound):
    """The vehicle as a :class:`~seamanip.sim.system.System`.

    Parameters
    ----------
    model : seamanip.vehicles.rov.RovModel
        Vehicle, environment (water, current) and thruster electrics.
    u0 : array_like, optional
        Thruster signals held until a controller writes ``u`` (default 0).
    x_ref : array_like, optional
        Reference state of :meth:`max_stable_step` (default: at rest at 10 m depth).
    implementation : {"fast", "reference"}
        Fixed-step mode: ``"fast"`` steps through the compiled kernel in stretches
        (``advance_span``), ``"reference"`` one RK4 step of :meth:`rhs` per step.
    """

    def __init__(self, model: rv.RovModel, u0: ArrayLike | None = None,
                 x_ref: ArrayLike | None = None, implementation: str = "fast") -> None:
        if implementation not in ("fast", "reference"):
            raise ValueError(f"VehiclePlant: implementation = {implementation!r}; allowed "
                             "'fast' or 'reference'")
        self.model = model
        self.fast = implementation == "fast"
        self.advance_span = self._advance_span if self.fast else None
        n = rv.state_size(model)
        self.layout = StateLayout([
            Block("hull.position", 3, "m", "hull origin, NED"),
            Block("hull.quaternion", 4, "1", "hull attitude, scalar-first quaternion FRD->NED"),
            Block("hull.twist", 6, "mixed", "hull body twist [u, v, w, p, q, r] (m s-1, rad s-1)"),
            Block("thrusters", n - 13, "mixed",
                  "thruster motor states (shaft speeds rad s-1, currents A)"),
        ])
        n_thr = len(model.rov.thrusters)
        u0 = np.zeros(n_thr) if u0 is None else np.asarray(u0, float)
        self.inputs = (Input("u", (n_thr,), "1", -1.0, 1.0, u0, "thruster control signals"),)
        self._x_ref = (rv.initial_state(model, (0.0, 0.0, 10.0)) if x_ref is None
                       else np.asarray(x_ref, float))
        self._bound: tuple[float, str] | None = None

    def rhs(self, t: float, x: Array, u: Mapping[str, Array]) -> Array:
        """The vehicle's state derivative.

        Parameters
        ----------
        t : float
            Time [s].
        x : ndarray
            State (:func:`seamanip.vehicles.rov.initial_state` layout).
        u : mapping
            ``u``: thruster signals.

        Returns
        -------
        ndarray
        """
        return rv.rhs(self.model, t, x, rv.RovInputs(u=u["u"]))

    def outputs(self, t: float, x: Array, u: Mapping[str, Array]) -> dict[str, Array]:
        """Position, attitude and rates (what an INS, a DVL and a depth sensor measure).

        Parameters
        ----------
        t : float
            Time [s].
        x : ndarray
            State.
        u : mapping
            Inputs (unused).

        Returns
        -------
        dict
            ``position_ned`` [m], ``rpy`` [rad], ``quat``, ``nu`` (body twist), ``depth`` [m]
            (positive down).
        """
        qt = fr.quat_normalize(x[3:7])
        return {"position_ned": x[0:3].copy(), "rpy": fr.quat_to_rpy(qt), "quat": qt,
                "nu": x[7:13].copy(), "depth": np.array([x[2]])}

    def normalise(self, x: Array) -> Array:
        """Unit quaternion.

        Parameters
        ----------
        x : ndarray
            State after a step.

        Returns
        -------
        ndarray
        """
        x[3:7] /= np.linalg.norm(x[3:7])
        return x

    def prepare(self, method: str) -> None:
        """Before a timed fixed-step run: load (or compile) the kernel.

        Parameters
        ----------
        method : str
            The run loop's mode.

        Returns
        -------
        None
        """
        if method == "fixed" and self.fast:
            x = self._x_ref.copy()
            self._advance_span(0.0, x, {"u": self.inputs[0].initial()}, 1e-3, 1)
        self._stability()

    def _advance_span(self, t: float, x: Array, u: Mapping[str, Array], H: float,
                      n_steps: int, per_out: int | None = None) -> Array:
        """``n_steps`` RK4 steps with ``u`` held, states every ``per_out`` steps."""
        from seamanip.vehicles import kernels as vk

        hp, cp, tp = vk.pack_hull(self.model)
        per_out = n_steps if per_out is None else int(per_out)
        X = np.empty((n_steps // per_out, x.size))
        st, done = vk.rk4_span(hp, cp, tp, np.array(x, dtype=float), int(n_steps), float(H),
                               per_out, np.array(u["u"], dtype=float), X)
        if st != 0:
            raise ValueError(f"VehiclePlant: thruster signal u = {np.asarray(u['u'])!r} at "
                             f"t = {t + done * H:.6g} s rejected by the thruster model "
                             f"(status {st}); allowed: finite, -1 <= u <= 1")
        return X

    def _stability(self) -> tuple[float, str]:
        if self._bound is None:
            u = {"u": self.inputs[0].initial()}
            b, blk, lam = rk4_step_bound(lambda xx: self.rhs(0.0, xx, u), self._x_ref,
                                         range(self.layout.size),
                                         lambda i: self.layout.block_of(i).name)
            self._bound = (b, f"the {blk} mode, |lambda| = {lam:.0f} 1/s" if blk else "")
        return self._bound


