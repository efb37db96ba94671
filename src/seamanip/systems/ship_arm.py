"""Paper 001's arm on a moving ship: joint torques and their decomposition (Figs. 8-10).

Paper 001 block: "inverse dynamics of a manipulator system" fed by the ship motions (its
Fig. 3): the six ship motions (surge, sway, heave, roll, pitch, yaw; from the Cummins
solver :mod:`seamanip.ship.cummins` or any other source) excite the base of the 2-DoF arm
(:mod:`seamanip.systems.paper001_arm`) while the joints follow their prescribed
trajectories; the joint torques are computed by inverse dynamics and split into inertia,
Coriolis, centripetal, gravity and ship-motion terms.

Frames and the mounting point
-----------------------------
Ship motions are given in paper 001's Z-up frame (x forward, y to port, z up), as the
Cummins solver outputs them: the position of the ship's reference point (the database's
``rotation_center``) and ZYX Euler angles (eq. 3). They are converted once to the internal
NED/FRD convention (:func:`seamanip.frames.zup_to_frd_vec`,
:func:`seamanip.frames.zup_to_frd_rpy`) and passed as body twist and its derivative
(:func:`seamanip.dynamics.rnea.base_motion_from_world`) to the recursive Newton-Euler
inverse dynamics (:func:`seamanip.dynamics.terms.decompose`), which is exact for any
attitude.

The mounting point is given in the hull's Z-up frame (z = 0 the calm waterline, x from
midship). Default (our choice; the paper does not say where the arm sits): **on deck, on
the centreline at midship, 2.0 m above the waterline**. Table 2 gives no depth; a freeboard
of 2.0 m corresponds to a depth of about 5.1 m for the 3.13 m draught (depth/draught 1.6,
usual for small work vessels). Paper 001's eq. 2 (``H = T_s T_M``) puts the arm base at the
ship's reference origin; ``MOUNT_PAPER_EQ2`` reproduces that.

Ship motions from the linear Cummins model are small rotations; they are used here as the
Euler angles of eq. 3 with exact rigid-body kinematics (the difference is second order in
the angles, consistent with the linear hydrodynamics).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seamanip import frames as fr
from seamanip.systems import paper001_arm as pa

if TYPE_CHECKING:
    from seamanip.dynamics import lagrange as lg
    from seamanip.dynamics.model import Chain
    from seamanip.dynamics.rnea import BaseMotion

Array = NDArray[np.float64]

#: Default mounting point, hull Z-up frame [m]: deck at midship on the centreline, 2 m
#: above the calm waterline (see module docstring).
MOUNT_DECK_MIDSHIP: tuple[float, float, float] = (0.0, 0.0, 2.0)


def _arr3(x: ArrayLike, n: int | None, name: str) -> Array:
    a = np.asarray(x, dtype=float)
    if a.ndim != 2 or a.shape[1] != 3 or (n is not None and a.shape[0] != n):
        want = f"({n}, 3)" if n is not None else "(n, 3)"
        raise ValueError(f"ShipMotion: {name} must have shape {want}, got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"ShipMotion: {name} contains non-finite values")
    return a


@dataclass(frozen=True, eq=False)
class ShipMotion:
    """6-DoF motion of the ship's reference point, paper 001's Z-up frame.

    Parameters
    ----------
    t : array_like, shape (n,)
        Times [s], strictly increasing.
    pos, vel, acc : array_like, shape (n, 3)
        Reference-point position ``(X_S, Y_S, Z_S)`` in the Z-up world and its time
        derivatives [m, m/s, m/s^2].
    rpy, rpy_dot, rpy_ddot : array_like, shape (n, 3)
        Roll, pitch, yaw (ZYX, Z-up frames, paper 001 eq. 3) and their time derivatives.
    reference_point : tuple of float
        Where the reference point is in the hull frame (Z-up, waterline z = 0) [m];
        the mounting point is taken relative to it.
    """

    t: Array
    pos: Array
    vel: Array
    acc: Array
    rpy: Array
    rpy_dot: Array
    rpy_ddot: Array
    reference_point: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        t = np.asarray(self.t, dtype=float)
        if t.ndim != 1 or t.size < 1 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
            raise ValueError(f"ShipMotion: t must be 1-D, finite, strictly increasing; got "
                             f"shape {t.shape}")
        object.__setattr__(self, "t", t)
        for name in ("pos", "vel", "acc", "rpy", "rpy_dot", "rpy_ddot"):
            object.__setattr__(self, name, _arr3(getattr(self, name), t.size, name))
        rp = tuple(float(v) for v in self.reference_point)
        if len(rp) != 3 or not all(np.isfinite(rp)):
            raise ValueError(f"ShipMotion: reference_point must be 3 finite numbers, got {rp}")
        object.__setattr__(self, "reference_point", rp)

    @property
    def n(self) -> int:
        """Number of samples."""
        return int(self.t.size)

    @classmethod
    def at_rest(cls, t: ArrayLike, reference_point: tuple[float, float, float] = (0, 0, 0)
                ) -> ShipMotion:
        """A ship that does not move (the undisturbed case).

        Parameters
        ----------
        t : array_like, shape (n,)
            Sample times [s].
        reference_point : tuple of float
            Ship reference point (Z-up ship frame) [m] the motion refers to.

        Returns
        -------
        ShipMotion
            All motions zero.
        """
        t = np.asarray(t, dtype=float)
        z = np.zeros((t.size, 3))
        return cls(t, z, z, z, z, z, z, reference_point)

    @classmethod
    def from_samples(
        cls, t: ArrayLike, pos: ArrayLike, rpy: ArrayLike,
        reference_point: tuple[float, float, float] = (0.0, 0.0, 0.0),
    ) -> ShipMotion:
        """From sampled positions and angles, differentiated by not-a-knot cubic splines.

        Error O(h^3) in velocity and O(h^2) in acceleration for smooth motion sampled at
        spacing ``h``; prefer exact derivatives (e.g. :meth:`from_dataset`) when available.

        Parameters
        ----------
        t : array_like, shape (n,), n >= 4
        pos, rpy : array_like, shape (n, 3)
            Z-up position and ZYX angles (unwrap yaw first).
        reference_point : tuple of float
            See the class docstring.

        Returns
        -------
        ShipMotion
        """
        from scipy.interpolate import CubicSpline

        t = np.asarray(t, dtype=float)
        if t.ndim != 1 or t.size < 4:
            raise ValueError(f"ShipMotion.from_samples: need >= 4 samples, got shape {t.shape}")
        P, A = _arr3(pos, t.size, "pos"), _arr3(rpy, t.size, "rpy")
        sp_, sa = CubicSpline(t, P, axis=0), CubicSpline(t, A, axis=0)
        return cls(t, P, sp_(t, 1), sp_(t, 2), A, sa(t, 1), sa(t, 2), reference_point)

    @classmethod
    def from_dataset(cls, ds: Any) -> ShipMotion:
        """From the Z-up dataset of :func:`seamanip.ship.cummins.simulate`.

        Uses its ``position``, ``velocity`` and ``acceleration`` (time, dof) variables
        (dof order surge, sway, heave, roll, pitch, yaw; linear motions about
        ``rotation_center``, whose rest position is added to the translations).

        Parameters
        ----------
        ds : xarray.Dataset

        Returns
        -------
        ShipMotion
        """
        for name in ("position", "velocity", "acceleration"):
            if name not in ds:
                raise ValueError(f"ShipMotion.from_dataset: dataset has no {name!r} variable")
        frame = str(ds.attrs.get("frame", "Z-up"))
        if "NED" in frame:
            raise ValueError("ShipMotion.from_dataset: expects the Z-up dataset of "
                             f"cummins.simulate, got frame {frame!r}")
        rc = np.asarray(ds.attrs.get("rotation_center", (0.0, 0.0, 0.0)), dtype=float)
        X, V, A = (np.asarray(ds[k].values, dtype=float) for k in
                   ("position", "velocity", "acceleration"))
        return cls(np.asarray(ds["time"].values, float), X[:, :3] + rc, V[:, :3], A[:, :3],
                   X[:, 3:], V[:, 3:], A[:, 3:], tuple(rc))

    def base_motion_ned(self) -> BaseMotion:
        """Rotation, body twist and its derivative of the ship frame, NED/FRD convention.

        Returns
        -------
        BaseMotion
            :class:`seamanip.dynamics.rnea.BaseMotion` (rotation, ``nu``, ``nu_dot``) for
            :func:`seamanip.dynamics.rnea.rnea`.
        """
        from seamanip.dynamics.rnea import base_motion_from_world

        T = fr.T_FLU_TO_FRD
        return base_motion_from_world(
            fr.zup_to_frd_rpy(self.rpy), self.vel @ T, fr.zup_to_frd_rpy(self.rpy_dot),
            self.acc @ T, fr.zup_to_frd_rpy(self.rpy_ddot))

    def lagrange_base(self) -> lg.BaseMotion:
        """The same motion as :class:`seamanip.dynamics.lagrange.BaseMotion` (Z-up).

        Returns
        -------
        seamanip.dynamics.lagrange.BaseMotion
        """
        from seamanip.dynamics.lagrange import BaseMotion as LagrangeBaseMotion

        return LagrangeBaseMotion(self.pos, self.vel, self.acc, self.rpy, self.rpy_dot,
                                  self.rpy_ddot)


@dataclass(frozen=True)
class ShipArm:
    """Paper 001's arm mounted on the ship.

    Parameters
    ----------
    mount_zup : tuple of float
        Mounting point of DH frame 0 in the hull's Z-up frame [m] (default: deck, midship,
        centreline, 2 m above the waterline; module docstring).
    variant : {'paper', 'full'}
        Arm parameter set (:func:`seamanip.systems.paper001_arm.parameters`); ``'paper'``
        reproduces Table 7's undisturbed values.
    products_sign : {-1.0, +1.0}
        Products-of-inertia convention.
    links : (LinkMass or None, LinkMass or None)
        A user's mass properties of the azimuth and elevation links
        (:class:`seamanip.systems.paper001_arm.LinkMass`; None keeps the variant's).
    payload : Payload, optional
        A point mass on the elevation link (:class:`seamanip.systems.paper001_arm.Payload`).
    """

    mount_zup: tuple[float, float, float] = MOUNT_DECK_MIDSHIP
    variant: str = "paper"
    products_sign: float = -1.0
    links: tuple = (None, None)
    payload: object = None
    _chains: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def chain(self, reference_point: tuple[float, float, float]) -> Chain:
        """Numeric chain with frame 0 at the mount, relative to the ship reference point.

        Parameters
        ----------
        reference_point : tuple of float
            Ship reference point in the Z-up ship frame [m] (cached per point).

        Returns
        -------
        Chain
            The arm's chain with its base at the mount relative to that point.
        """
        key = tuple(float(v) for v in reference_point)
        if key not in self._chains:
            rel = np.asarray(self.mount_zup, float) - np.asarray(key, float)
            self._chains[key] = pa.chain(self.variant, mount=pa.MountPoint(tuple(rel)),
                                         products_sign=self.products_sign,
                                         links=tuple(self.links), payload=self.payload)
        return self._chains[key]


@dataclass(frozen=True, eq=False)
class ShipArmResult:
    """Joint torques of the ship-mounted arm and their decomposition.

    Attributes
    ----------
    t : ndarray, shape (n,)
    q, qd, qdd : ndarray, shape (n, 2)
        Joint trajectories (azimuth, elevation) [rad, rad/s, rad/s^2].
    tau : ndarray, shape (n, 2)
        Joint torques [N m].
    terms : dict
        Name -> (n, 2) [N m]: ``inertia, coriolis, centripetal, gravity`` (joint motion
        only, gravity in the moving base's axes), ``base_acceleration``,
        ``base_joint_coupling``, ``base_coriolis``, ``base_centripetal`` (ship motion);
        :mod:`seamanip.dynamics.terms`. They sum to ``tau``.
    paper_groups : dict
        Paper 001's grouping (Figs. 8-9 / Tables 4-5): ``inertia, coriolis, centripetal,
        gravity`` with the ship terms merged in (base rates as body twist components).
    base_wrench : ndarray, shape (n, 6)
        Wrench of the arm on the ship at the reference point, FRD axes [N, N m].
    """

    t: Array
    q: Array
    qd: Array
    qdd: Array
    tau: Array
    terms: dict[str, Array]
    paper_groups: dict[str, Array]
    base_wrench: Array

    def maxima(self) -> dict[str, dict[str, float]]:
        """Peak |torque| and |speed| per joint (Table 7 layout).

        Returns
        -------
        dict
            ``{"azimuth"|"elevation": {"max_abs_torque_Nm", "max_abs_speed_deg_s"}}``.
        """
        out = {}
        for j, name in enumerate(("azimuth", "elevation")):
            out[name] = {
                "max_abs_torque_Nm": float(np.max(np.abs(self.tau[:, j]))),
                "max_abs_speed_deg_s": float(np.degrees(np.max(np.abs(self.qd[:, j])))),
            }
        return out


def joint_torques(
    arm: ShipArm, motion: ShipMotion, q: ArrayLike | None = None, qd: ArrayLike | None = None,
    qdd: ArrayLike | None = None, g: float = 9.81,
) -> ShipArmResult:
    """Inverse dynamics of the ship-mounted arm over a motion time series.

    Parameters
    ----------
    arm : ShipArm
    motion : ShipMotion
        Ship motion (Z-up); its times are the sample times.
    q, qd, qdd : array_like, shape (n, 2), optional
        Joint trajectories; default: paper 001's quintics
        (:func:`seamanip.systems.paper001_arm.undisturbed_trajectory`) on ``motion.t``
        (measured from ``motion.t[0]``).
    g : float
        Gravity [m/s^2] (Table 2 / Table 6: 9.81).

    Returns
    -------
    ShipArmResult
    """
    from seamanip.dynamics.terms import decompose

    n = motion.n
    if q is None:
        if qd is not None or qdd is not None:
            raise ValueError("joint_torques: give q, qd and qdd together, or none of them")
        s = pa.undisturbed_trajectory(motion.t - motion.t[0])
        q, qd, qdd = s.q, s.qd, s.qdd
    arrs = []
    for name, x in (("q", q), ("qd", qd), ("qdd", qdd)):
        if x is None:
            raise ValueError(f"joint_torques: {name} missing (give q, qd and qdd together)")
        a = np.asarray(x, dtype=float)
        if a.shape != (n, 2) or not np.all(np.isfinite(a)):
            raise ValueError(f"joint_torques: {name} must be finite with shape ({n}, 2), "
                             f"got {a.shape}")
        arrs.append(a)
    q, qd, qdd = arrs
    if not (np.isfinite(g) and g >= 0.0):
        raise ValueError(f"joint_torques: g = {g!r} m/s^2; need finite >= 0")
    bm = motion.base_motion_ned()
    dec = decompose(arm.chain(motion.reference_point), q, qd, qdd, base_twist=bm.twist,
                    base_accel=bm.accel, base_rotation=bm.rotation,
                    gravity=np.array([0.0, 0.0, g]))
    terms = {k: v for k, v in dec.tau.as_dict().items() if k != "external"}
    groups = {k: v for k, v in dec.tau.paper001_groups().items() if k != "external"}
    tau = sum(terms.values())
    return ShipArmResult(motion.t, q, qd, qdd, tau, terms, groups,
                         dec.base_wrench.total)
