"""A driven chain on a ship's deck, the ship moved by the sea (paper 001's setting), as a System.

The ship's motion comes from the Cummins equation (:mod:`seamanip.ship.cummins`, computed
before the run: the chain's reaction on a 2000 t ship is neglected, one-way coupling,
declared) and is interpolated by cubic splines of each sampled quantity (position,
velocity, acceleration, ZYX angles and their first two derivatives, paper 001's Z-up frame,
exact derivatives at the samples). The chain (any :class:`~seamanip.systems.rmp.RMPModel`:
paper 000's camera platform, a DH arm) is mounted at ``chain.base`` in the ship's body frame
(FRD about the ship's reference point) and its joints follow from

    (M_qq(q) + N^2 J_m) qdd = T_J(V, qd) - T_F - h(q, qd; ship twist, ship acceleration, g)

with ``h`` the moving-base RNEA at ``qdd = 0`` (:func:`seamanip.dynamics.rnea.rnea`), the drive
torques through the quasi-static DC motors and the stick-slip friction as a constraint
(:func:`seamanip.systems.rmp.stick_slip_accelerations`), exactly as on the ROV. The servo
(:class:`~seamanip.systems.rov_system.JointController`) is the drives' position loop,
sampled at the macro step (discrete integrator), with the computed-torque feed-forward of
this model.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import CubicSpline

from seamanip import frames as fr
from seamanip.dynamics.crba import mass_matrix
from seamanip.dynamics.rnea import base_motion_from_world, rnea
from seamanip.sim.sanity import SanityChecked
from seamanip.sim.stability import StepBound, rk4_step_bound
from seamanip.sim.system import Block, Input, StateLayout
from seamanip.systems import rov_system as rs
from seamanip.systems.rmp import RMPModel, stick_slip_accelerations

Array = NDArray[np.float64]

__all__ = ["ShipChainPlant", "ShipMotionSpline"]


class ShipMotionSpline:
    """Ship motion between samples, for the chain's base (NED/FRD).

    Parameters
    ----------
    motion : seamanip.systems.ship_arm.ShipMotion
        Sampled Z-up motion of the ship's reference point.
    """

    def __init__(self, motion: Any) -> None:
        t = motion.t
        self.t0, self.t1 = float(t[0]), float(t[-1])
        self._s = {k: CubicSpline(t, getattr(motion, k), axis=0)
                   for k in ("pos", "vel", "acc", "rpy", "rpy_dot", "rpy_ddot")}
        self.reference_point = np.asarray(motion.reference_point, float)

    def at(self, t: float) -> tuple[Array, Array, Array, Array]:
        """``(R, p_ned, twist, twist_dot)`` of the ship frame at ``t``.

        Parameters
        ----------
        t : float
            Time [s], inside the sampled span.

        Returns
        -------
        R : ndarray (3, 3)
            FRD -> NED rotation.
        p : ndarray (3,)
            Reference point, NED [m].
        twist, twist_dot : ndarray (6,)
            Body twist ``[v; w]`` (FRD) and its derivative.
        """
        if not (self.t0 - 1e-9 <= t <= self.t1 + 1e-9):
            raise ValueError(f"ShipMotionSpline: t = {t!r} s outside the ship motion's span "
                             f"[{self.t0}, {self.t1}] s")
        v = {k: s(t) for k, s in self._s.items()}
        T = fr.T_FLU_TO_FRD
        bm = base_motion_from_world(fr.zup_to_frd_rpy(v["rpy"]), v["vel"] @ T,
                                    fr.zup_to_frd_rpy(v["rpy_dot"]), v["acc"] @ T,
                                    fr.zup_to_frd_rpy(v["rpy_ddot"]))
        return (np.asarray(bm.rotation), v["pos"] @ T, np.asarray(bm.twist),
                np.asarray(bm.accel))


class ShipChainPlant(SanityChecked, StepBound):
    """A driven chain on a moving ship as a :class:`~seamanip.sim.system.System`.

    Parameters
    ----------
    rmp : RMPModel
        The chain and its drives (``chain.base``: mount pose in the ship frame, FRD).
    ship : ShipMotionSpline
        The ship's motion.
    controller : JointController or None
        The servo; None: the joints take ``V_joint`` from controllers in the loop.
    q_ref : callable, optional
        ``t -> (q_d, qd_d, qdd_d)`` for the servo.
    friction : bool
        Joint stick-slip friction.
    gravity : float
        [m/s^2].
    """

    def __init__(self, rmp: RMPModel, ship: ShipMotionSpline,
                 controller: rs.JointController | None = None, q_ref: Callable | None = None,
                 friction: bool = True, gravity: float = fr.G_PAPERS) -> None:
        self.rmp = rmp
        self.ship = ship
        self.controller = controller
        n = rmp.n
        z = np.zeros(n)
        self.q_ref = q_ref or (lambda t: (z, z, z))
        self.friction = friction
        self.g = np.array([0.0, 0.0, float(gravity)])
        self.layout = StateLayout([
            Block("joints.q", n, "rad", "joint angles"),
            Block("joints.qd", n, "rad s-1", "joint rates"),
            Block("servo.integral", n if controller is not None else 0, "rad s",
                  "joint servo: integral of the position error")])
        V_sup = np.array([d.motor.V_supply for d in rmp.drives])
        self.inputs = () if controller is not None else (
            Input("V_joint", (n,), "V", -V_sup, V_sup, None, "joint motor voltages"),)
        self._bound: tuple[float, str] | None = None
        self.last_advance_info: dict[str, int] = {}

    # ---------------------------------------------------------------- the model
    def terms(self, t: float, q: Array, qd: Array) -> tuple[Array, Array]:
        """Joint-space inertia (with the rotors') and bias at ``t``.

        Parameters
        ----------
        t : float
            Time [s].
        q, qd : ndarray (n,)
            Joint angles and rates.

        Returns
        -------
        M : ndarray (n, n)
        h : ndarray (n,)
            Velocity products, ship acceleration and gravity terms.
        """
        R, _, tw, twd = self.ship.at(t)
        M = mass_matrix(self.rmp.chain, q) + np.diag(self.rmp.reflected_inertias)
        h = np.asarray(rnea(self.rmp.chain, q, qd, np.zeros_like(q), base_twist=tw,
                            base_accel=twd, gravity=self.g, base_rotation=R).tau)
        return M, h

    def servo_voltage(self, t: float, x: Array) -> tuple[Array, Array]:
        """The servo's voltage and integrator rate at ``(t, x)``.

        Parameters
        ----------
        t : float
            Time [s].
        x : ndarray
            State.

        Returns
        -------
        V : ndarray (n,)
        ie_rate : ndarray (n,)
        """
        L = self.layout
        q, qd, ie = x[L["joints.q"]], x[L["joints.qd"]], x[L["servo.integral"]]
        ref = self.q_ref(t)
        c = self.controller
        tau_ff = None
        if c.feedforward:
            M, h = self.terms(t, q, qd)
            tau_ff = M @ ref[2] + h
            if self.friction:
                tau_ff = tau_ff + np.array([d.friction.b for d in self.rmp.drives]) * ref[1]
        V = rs.servo_voltage(c, self.rmp.drives, q, qd, ie, ref, tau_ff)
        e = ref[0] - q
        V_sup = np.array([d.motor.V_supply for d in self.rmp.drives])
        sat = (np.abs(V) >= V_sup) & (np.sign(V) == np.sign(e))
        return V, np.where(sat, 0.0, e)

    def _accel(self, t: float, q: Array, qd: Array, V: Array) -> Array:
        M, h = self.terms(t, q, qd)
        T_J, _ = rs.drive_torques(self.rmp.drives, V, qd, None)
        f = T_J - h
        n = self.rmp.n
        if self.friction:
            a = stick_slip_accelerations(M, f, qd, np.arange(n),
                                         tuple(d.friction for d in self.rmp.drives),
                                         np.zeros(0, int))[0]
        else:
            a = np.linalg.solve(M, f)
        return a

    # ---------------------------------------------------------------- protocol
    def rhs(self, t: float, x: Array, u: Mapping[str, Array]) -> Array:
        """State derivative with the voltages held (``u["V_joint"]``) or the servo's.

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
        L = self.layout
        q, qd = x[L["joints.q"]], x[L["joints.qd"]]
        if self.controller is None:
            V, ie_rate = u["V_joint"], np.zeros(0)
        else:
            V, ie_rate = self.servo_voltage(t, x)
        return np.concatenate([qd, self._accel(t, q, qd, V), ie_rate])

    def advance(self, t: float, x: Array, u: Mapping[str, Array], H: float) -> Array:
        """One macro step: the servo sampled at ``t`` (held), RK4 on the joints.

        Parameters
        ----------
        t : float
            Step start [s].
        x : ndarray
            State.
        u : mapping
            Held inputs.
        H : float
            Macro step [s].

        Returns
        -------
        ndarray
        """
        L = self.layout
        n = self.rmp.n
        if self.controller is None:
            V, ie_rate = u["V_joint"], None
        else:
            V, ie_rate = self.servo_voltage(t, x)

        def f(tt: float, y: Array) -> Array:
            return np.concatenate([y[n:], self._accel(tt, y[:n], y[n:], V)])

        y = x[:2 * n]
        k1 = f(t, y)
        k2 = f(t + H / 2, y + H / 2 * k1)
        k3 = f(t + H / 2, y + H / 2 * k2)
        k4 = f(t + H, y + H * k3)
        x = x.copy()
        x[:2 * n] = y + H / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        if ie_rate is not None:
            x[L["servo.integral"]] = x[L["servo.integral"]] + H * ie_rate
        return x

    def outputs(self, t: float, x: Array, u: Mapping[str, Array]) -> dict[str, Array]:
        """Ship attitude and position, joint angles and rates, tool pose in the world.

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
        """
        from seamanip.kinematics.chain import forward_kinematics

        L = self.layout
        R, p, tw, _ = self.ship.at(t)
        q = x[L["joints.q"]]
        T = forward_kinematics(self.rmp.chain, q).tool
        Rt = R @ T[:3, :3]
        return {"ship_rpy": fr.matrix_to_rpy(R), "ship_position_ned": p,
                "ship_rate": tw[3:].copy(), "q": q.copy(), "qd": x[L["joints.qd"]].copy(),
                "tool_position_ned": p + R @ T[:3, 3], "tool_rpy": fr.matrix_to_rpy(Rt)}

    def _stability(self) -> tuple[float, str]:
        if self._bound is None:
            n = self.rmp.n
            V = np.zeros(n)
            x = np.zeros(self.layout.size)

            def f(y: Array) -> Array:
                return np.concatenate([y[n:2 * n], self._accel(self.ship.t0, y[:n],
                                                               y[n:2 * n], V),
                                       np.zeros(self.layout.size - 2 * n)])

            b, blk, lam = rk4_step_bound(f, x, range(2 * n),
                                         lambda i: self.layout.block_of(i).name)
            self._bound = (b, f"the {blk} mode, |lambda| = {lam:.0f} 1/s" if blk else "")
        return self._bound



    def initial_state(self, q: ArrayLike | None = None, qd: ArrayLike | None = None) -> Array:
        """State at rest (or at ``q``, ``qd``), servo integrator zero.

        Parameters
        ----------
        q, qd : array_like (n,), optional
            Joint angles and rates.

        Returns
        -------
        ndarray
        """
        x = np.zeros(self.layout.size)
        L = self.layout
        if q is not None:
            x[L["joints.q"]] = q
        if qd is not None:
            x[L["joints.qd"]] = qd
        return x
