"""ROV heading, depth and station-keeping autopilots with thrust allocation.

Issue 8, "ROV heading, depth and station-keeping autopilots with thrust allocation", on the
vehicles of :mod:`seamanip.vehicles.catalogue` (paper 000's PMP: PSU block with three EMDs;
the BlueROV2 Heavy with eight thrusters). The loop, per sample (one discrete controller):

1. **Errors.** Position errors in NED, heading error wrapped to ``[-pi, pi)``.
2. **PID per degree of freedom** (:class:`seamanip.control.pid.PID`, derivative on
   measurement, back-calculation anti-windup) gives a *generalised force*: the north, east,
   down forces are rotated into body axes with the measured attitude, ``tau_b = R^T f_n``;
   heading gives a yaw moment, roll and pitch (BlueROV2) moments. Gains by pole placement
   on each DOF's diagonal inertia ``m_jj`` of ``M_RB + M_A`` (:func:`pid_from_poles`):
   ``Kp = m wn^2``, ``Kd = 2 zeta wn m``, ``Ki = Kp / (ti_factor / wn)``.
3. **Feed-forward** of the restoring wrench ``-g(eta)`` (net buoyancy and its moment) at the
   measured attitude, from the vehicle model (Fossen 2011, *Handbook of Marine Craft
   Hydrodynamics and Motion Control*, ch. 12: PID control with compensation of the
   restoring forces): the integral only has to remove the model error.
4. **Thrust allocation** on the controlled rows ``B_c`` of the vehicle's allocation matrix
   (:func:`seamanip.actuators.thruster.allocation_matrix`): minimum-norm
   ``f = B_c^+ tau_c``. Saturation is handled by **direction-preserving scaling** by
   default (``saturation="scale"``: ``f <- alpha f`` with the largest ``alpha <= 1`` that
   keeps every thruster within its limits, so the achieved wrench keeps the demanded
   direction; Fossen 2011 ch. 12 on control allocation), or by **redistribution**
   (``"redistribute"``: the redistributed pseudo-inverse — the most saturated thruster is
   fixed at its limit and the rest of the demand is re-allocated to the others by their
   pseudo-inverse, repeated until none saturates; Bodson, J. Guid. Control Dyn. 25(4),
   2002, compares it with optimal allocation).
5. **Thrust to command.** The bollard (zero advance speed) steady-state thrust of each
   thruster as a function of ``u`` is tabulated from the motor + propeller model
   (:func:`seamanip.actuators.thruster.thruster_steady_state`) and inverted, so ``u`` is
   limited to ``[-1, 1]`` *by construction* and the real thrust limits (asymmetric:
   reversing a B4-70 gives ~76 % of the ahead thrust) enter the allocation. The motors'
   dynamics, the drive's current limit and the fall of thrust with advance speed then act
   in the plant, as they would on the vehicle; the PIDs' back-calculation uses the wrench
   that the allocation could achieve.

Paper 000's vehicle has three thrusters: the two horizontal ones give surge and yaw, the
vertical one heave (and a roll moment, as it sits 0.2 m to starboard). It has no pitch or
sway actuator; with CG at the origin the free hull trims 68 deg nose-up, so, as in the
paper's case 1, roll and pitch are locked in :func:`paper000_autopilot_model` and the
autopilot controls surge, heave and yaw (station keeping holds x, depth and heading; sway
is not actuated and is left free — stated).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seamanip import frames
from seamanip.actuators.thruster import thruster_steady_state
from seamanip.control.interface import Plant
from seamanip.control.pid import PID, PIDGains
from seamanip.vehicles import rov as rv

Array = NDArray[np.float64]

__all__ = [
    "ThrusterMap",
    "effective_allocation_matrix",
    "Allocator",
    "AllocationResult",
    "pid_from_poles",
    "ReferenceModel",
    "AxisLoop",
    "Autopilot",
    "heading_depth_autopilot",
    "rov_plant",
    "paper000_autopilot_model",
    "step_metrics",
]

#: generalised-force index of each controllable body DOF
DOF = {"surge": 0, "sway": 1, "heave": 2, "roll": 3, "pitch": 4, "yaw": 5}


# --------------------------------------------------------------------------- thrusters
@dataclass(frozen=True)
class ThrusterMap:
    """Bollard steady-state thrust ``T_i(u)`` of each thruster and its inverse.

    Parameters
    ----------
    u : ndarray (m,)
        Command grid in [-1, 1].
    thrust : ndarray (n, m)
        Steady thrust at zero advance speed [N] (monotonic in ``u`` per thruster).
    """

    u: Array
    thrust: Array

    def __post_init__(self) -> None:
        # per thruster the (thrust, u) table in ascending thrust, contiguous: what
        # np.interp needs, built once instead of at every command
        u = np.asarray(self.u, float)
        tables = []
        for row in np.asarray(self.thrust, float):
            if row[-1] >= row[0]:
                tables.append((np.ascontiguousarray(row), u))
            else:
                tables.append((np.ascontiguousarray(row[::-1]), np.ascontiguousarray(u[::-1])))
        object.__setattr__(self, "_tables", tuple(tables))

    @classmethod
    def from_vehicle(cls, rov: rv.ROV, rho: float, n_grid: int = 161) -> ThrusterMap:
        """Tabulate every thruster of ``rov`` (steady state of the DC motor + propeller).

        Parameters
        ----------
        rov : ROV
        rho : float
            Water density [kg/m^3].
        n_grid : int
            Grid points on [-1, 1] (odd, so that u = 0 is on it).

        Returns
        -------
        ThrusterMap
            Grid ``u`` (n_grid,) and thrust table (n_thrusters, n_grid) [N] at zero advance speed.
        """
        u = np.linspace(-1.0, 1.0, n_grid)
        T = np.array([[thruster_steady_state(t, float(ui), 0.0, rho)["thrust_N"] for ui in u]
                      for t in rov.thrusters])
        for i, row in enumerate(T):
            d = np.diff(row) * np.sign(row[-1] - row[0])
            if np.any(d < -1e-9):
                raise ValueError(f"ThrusterMap: thrust of {rov.thrusters[i].name!r} is not "
                                 "monotonic in u; cannot invert.")
        return cls(u, T)

    @property
    def f_min(self) -> Array:
        """Most negative bollard thrust of each thruster [N]."""
        return self.thrust.min(axis=1)

    @property
    def f_max(self) -> Array:
        """Largest bollard thrust of each thruster [N]."""
        return self.thrust.max(axis=1)

    def command(self, f: ArrayLike) -> Array:
        """Commands ``u`` in [-1, 1] that give the thrusts ``f`` (clipped to the range).

        Parameters
        ----------
        f : array_like, shape (n,)
            Desired bollard thrust of each thruster [N].

        Returns
        -------
        ndarray, shape (n,)
            Commands ``u`` (inverse of the tabulated steady-state thrust).
        """
        f = np.asarray(f, float)
        # np.interp per thruster, then np.clip to [-1, 1] (min/max of each float: the same)
        return np.array([min(max(float(np.interp(fi, xp, fp)), -1.0), 1.0)
                         for fi, (xp, fp) in zip(f.tolist(), self._tables, strict=True)])  # type: ignore[attr-defined]

    def thrust_of(self, u: ArrayLike) -> Array:
        """Bollard thrust at commands ``u`` [N].

        Parameters
        ----------
        u : array_like, shape (n,)
            Command of each thruster in [-1, 1].

        Returns
        -------
        ndarray, shape (n,)
            Interpolated steady-state thrust at zero advance speed [N].
        """
        u = np.asarray(u, float)
        return np.array([np.interp(u[i], self.u, row) for i, row in enumerate(self.thrust)])


def effective_allocation_matrix(rov: rv.ROV) -> Array:
    """Allocation matrix including the propellers' reaction torques (bollard ratio).

    Column i is ``[d_i; r_i x d_i - h_i (K_Q0 D / K_T0) d_i]``: in steady state the stator
    reacts on the hull with ``-tau_load d_i = -h_i Q d_i`` and ``Q / T = K_Q D / K_T``
    (taken at J = 0). For paper 000's vertical EMD this is a 0.022 m lever: holding the
    29.4 N net buoyancy costs a 0.65 N m yaw moment that a heading loop would otherwise
    have to integrate away.

    Parameters
    ----------
    rov : ROV

    Returns
    -------
    ndarray (6, n)
    """
    B = np.array(rov.allocation_matrix, float)
    for i, t in enumerate(rov.thrusters):
        p = t.propeller
        B[3:, i] -= t.handedness * (p.kq0 * p.D / p.kt0) * t.direction
    return B


@dataclass
class AllocationResult:
    """Outcome of one allocation.

    Attributes
    ----------
    f : ndarray (n,)
        Thrusts within the limits [N].
    tau : ndarray (k,)
        Achieved generalised forces on the controlled DOFs.
    saturated : bool
        True if the unconstrained solution exceeded a limit.
    scale : float
        Scaling factor applied (1 if none).
    """

    f: Array
    tau: Array
    saturated: bool
    scale: float


@dataclass(frozen=True)
class Allocator:
    """Pseudo-inverse thrust allocation on selected DOFs with saturation handling.

    Parameters
    ----------
    B : ndarray (6, n)
        Allocation matrix (body wrench per unit thrust).
    dofs : sequence of str
        Controlled DOFs (keys of :data:`DOF`).
    f_min, f_max : ndarray (n,)
        Thrust limits [N] (``f_min < 0 < f_max``).
    saturation : {"scale", "redistribute"}
        See the module docstring.
    """

    B: Array
    dofs: tuple[str, ...]
    f_min: Array
    f_max: Array
    saturation: str = "scale"

    def __post_init__(self) -> None:
        for d in self.dofs:
            if d not in DOF:
                raise ValueError(f"Allocator: unknown DOF {d!r}; allowed {tuple(DOF)}.")
        if self.saturation not in ("scale", "redistribute"):
            raise ValueError(f"Allocator: saturation = {self.saturation!r}; allowed 'scale' "
                             "or 'redistribute'.")
        if np.any(np.asarray(self.f_min) >= 0) or np.any(np.asarray(self.f_max) <= 0):
            raise ValueError("Allocator: need f_min < 0 < f_max for every thruster.")
        Bc = np.asarray(self.B, float)[[DOF[d] for d in self.dofs]]
        if np.linalg.matrix_rank(Bc) < len(self.dofs):
            raise ValueError(f"Allocator: the thrusters cannot produce the DOFs {self.dofs} "
                             "independently (rank-deficient allocation rows).")
        object.__setattr__(self, "_Bc", Bc)
        object.__setattr__(self, "_P", np.linalg.pinv(Bc))
        object.__setattr__(self, "_limits", tuple(zip(np.asarray(self.f_min, float).tolist(),
                                                      np.asarray(self.f_max, float).tolist(),
                                                      strict=True)))

    @property
    def Bc(self) -> Array:
        """Allocation rows of the controlled DOFs (k x n)."""
        return self._Bc  # type: ignore[attr-defined]

    def dof_limits(self) -> tuple[Array, Array]:
        """Largest negative / positive force achievable in each DOF alone (others zero).

        Returns
        -------
        lo, hi : ndarray, shape (k,)
            Most negative and most positive force/moment per controlled DOF [N, N m].
        """
        lo, hi = [], []
        for j in range(len(self.dofs)):
            p = self._P[:, j]  # type: ignore[attr-defined]
            with np.errstate(divide="ignore"):
                a_hi = np.where(p > 0, self.f_max / p, np.where(p < 0, self.f_min / p, np.inf))
                a_lo = np.where(p > 0, self.f_min / p, np.where(p < 0, self.f_max / p, -np.inf))
            hi.append(a_hi.min())
            lo.append(a_lo.max())
        return np.array(lo), np.array(hi)

    def _scale(self, f: Array) -> float:
        # min over the thrusters of f_max / f above the limit, f_min / f below it, else 1
        a = 1.0
        for fi, (lo, hi) in zip(f.tolist(), self._limits, strict=True):  # type: ignore[attr-defined]
            r = hi / fi if fi > hi else lo / fi if fi < lo else 1.0
            if r < a:
                a = r
        return a

    def allocate(self, tau: ArrayLike) -> AllocationResult:
        """Thrusts for the demanded generalised forces ``tau`` (order of ``dofs``).

        Parameters
        ----------
        tau : array_like, shape (k,)
            Demanded generalised forces on the controlled DOFs ``dofs`` [N, N m].

        Returns
        -------
        AllocationResult
            Thrusts within the limits and what they achieve (``saturation`` chooses scaling or
            redistribution when a limit is hit).
        """
        tau = np.asarray(tau, float)
        f = self._P @ tau  # type: ignore[attr-defined]
        a = self._scale(f)
        if a >= 1.0:
            return AllocationResult(f, self.Bc @ f, False, 1.0)
        if self.saturation == "scale":
            f = a * f
            return AllocationResult(f, self.Bc @ f, True, a)
        # redistributed pseudo-inverse
        n = f.size
        free = np.ones(n, bool)
        fixed = np.zeros(n)
        for _ in range(n):
            Bf = self.Bc[:, free]
            resid = tau - self.Bc[:, ~free] @ fixed[~free]
            ff = np.linalg.pinv(Bf) @ resid
            trial = fixed.copy()
            trial[free] = ff
            over = (trial > self.f_max + 1e-12) | (trial < self.f_min - 1e-12)
            if not np.any(over & free):
                break
            ratio = np.where(trial > self.f_max, trial / self.f_max,
                             np.where(trial < self.f_min, trial / self.f_min, 0.0))
            ratio[~free] = -np.inf
            j = int(np.argmax(ratio))
            fixed[j] = np.clip(trial[j], self.f_min[j], self.f_max[j])
            free[j] = False
            if not np.any(free):
                trial = fixed
                break
        f = np.clip(trial, self.f_min, self.f_max)
        return AllocationResult(f, self.Bc @ f, True, 1.0)


# --------------------------------------------------------------------------- tuning
def pid_from_poles(mass: float, omega_n: float, zeta: float = 1.0, ti_factor: float = 10.0,
                   tf_factor: float = 0.1, b: float = 1.0) -> PIDGains:
    """PID gains placing the closed-loop poles of ``m x'' = u`` (integral slow).

    ``Kp = m wn^2``, ``Kd = 2 zeta wn m``, ``Ki = Kp / Ti`` with ``Ti = ti_factor / wn``
    (``ti_factor = inf``: no integral), ``Tf = tf_factor / wn``.

    Parameters
    ----------
    mass : float
        Inertia of the DOF incl. added mass [kg or kg m^2].
    omega_n : float
        Natural frequency of the PD part [rad/s].
    zeta : float
        Damping ratio of the PD part.
    ti_factor, tf_factor, b : float
        See above; ``b`` = set-point weight.

    Returns
    -------
    PIDGains
    """
    if not (mass > 0 and omega_n > 0 and zeta >= 0):
        raise ValueError(f"pid_from_poles: mass = {mass!r}, omega_n = {omega_n!r}, zeta = "
                         f"{zeta!r}; need mass > 0, omega_n > 0, zeta >= 0.")
    kp = mass * omega_n**2
    ki = 0.0 if np.isinf(ti_factor) else kp * omega_n / ti_factor
    return PIDGains(kp=kp, ki=ki, kd=2.0 * zeta * omega_n * mass, tf=tf_factor / omega_n, b=b)


@dataclass
class ReferenceModel:
    """Critically damped second-order reference model ``x'' = w^2 (r - x) - 2 w x'``.

    The usual set-point pre-filter of marine autopilots (Fossen 2011, ch. 10 on reference
    models): the loop tracks the smooth ``x_d(t)`` with its velocity and acceleration fed
    forward, instead of a step. Advanced exactly over one sample (matrix exponential of
    the ZOH-held set-point), the error ``r - x`` wrapped for angles.

    Parameters
    ----------
    omega : float
        Bandwidth [rad/s], > 0.
    dt : float
        Sample period [s].
    wrap : bool
        Angle (wrap ``r - x`` to ``[-pi, pi)``).
    """

    omega: float
    dt: float
    wrap: bool = False
    x: float = field(default=0.0, init=False)
    v: float = field(default=0.0, init=False)

    def __post_init__(self) -> None:
        if not (np.isfinite(self.omega) and self.omega > 0):
            raise ValueError(f"ReferenceModel: omega = {self.omega!r}; allowed > 0 rad/s.")
        from scipy.linalg import expm

        w = self.omega
        A = np.array([[0.0, 1.0, 0.0], [-w * w, -2.0 * w, w * w], [0.0, 0.0, 0.0]])
        self._Phi = expm(A * self.dt)

    def reset(self, x0: float) -> None:
        """Start at rest at ``x0``.

        Parameters
        ----------
        x0 : float
            Initial position [m or rad].
        """
        self.x, self.v = float(x0), 0.0

    def step(self, r: float) -> tuple[float, float, float]:
        """Return ``(x_d, v_d, a_d)`` at this sample, then advance one period.

        Parameters
        ----------
        r : float
            Raw set-point of this sample.

        Returns
        -------
        x_d, v_d, a_d : float
            Smoothed reference, its rate and acceleration.
        """
        w = self.omega
        # wrap_angle on a float (the same operations, without the array round trip)
        e = (float(r - self.x) + np.pi) % (2.0 * np.pi) - np.pi if self.wrap else r - self.x
        a = w * w * e - 2.0 * w * self.v
        out = (self.x, self.v, a)
        z = self._Phi @ np.array([0.0, self.v, e])  # in error coordinates around x
        self.x, self.v = self.x + z[0], z[1]
        return out


@dataclass
class AxisLoop:
    """Set-point, optional reference model and PID of one controlled axis.

    Parameters
    ----------
    axis : str
        ``"north", "east", "down"`` (position, NED force), ``"heading"`` (yaw moment),
        ``"roll"``, ``"pitch"`` (moments).
    setpoint : float or callable
        Constant or ``t -> value`` [m or rad].
    gains : PIDGains
    ref_omega : float, optional
        Bandwidth of a :class:`ReferenceModel` on the set-point [rad/s] (None = the PID
        sees the raw set-point).
    mass : float, optional
        Inertia for the acceleration feed-forward ``m a_d`` of the reference model
        (with ``ref_omega``; the velocity feed-forward ``Kd v_d`` is always added then).
    """

    axis: str
    setpoint: float | Callable[[float], float]
    gains: PIDGains
    ref_omega: float | None = None
    mass: float | None = None

    def r(self, t: float) -> float:
        """Set-point at time ``t``.

        Parameters
        ----------
        t : float
            Time [s].

        Returns
        -------
        float
            Set-point [m or rad].
        """
        return float(self.setpoint(t)) if callable(self.setpoint) else float(self.setpoint)


_AXES = ("north", "east", "down", "roll", "pitch", "heading")


def _rpy_matrix(rpy: Array) -> Array:
    """:func:`seamanip.frames.rpy_to_matrix` of one ``(3,)`` attitude, built from floats.

    The same ``Rz(psi) @ Ry(theta) @ Rx(phi)`` with the same entries and products (so the
    same bits), without the per-axis array set-up (a third of an autopilot sample).
    """
    c0, c1, c2 = np.cos(rpy).tolist()
    s0, s1, s2 = np.sin(rpy).tolist()
    Rx = np.array([[1.0, 0.0, 0.0], [0.0, c0, -s0], [0.0, s0, c0]])
    Ry = np.array([[c1, 0.0, s1], [0.0, 1.0, 0.0], [-s1, 0.0, c1]])
    Rz = np.array([[c2, -s2, 0.0], [s2, c2, 0.0], [0.0, 0.0, 1.0]])
    return Rz @ Ry @ Rx


@dataclass
class Autopilot:
    """Heading / depth / station-keeping autopilot (a :class:`Controller`).

    Reads sensors ``position_ned`` (3) and ``rpy`` (3); writes ``u`` (thruster commands)
    and the internal signals ``tau_demand`` and ``tau_achieved`` (controlled DOFs, body).

    Parameters
    ----------
    rov : ROV
        The vehicle (its allocation matrix, weight and buoyancy for the feed-forward).
    rho, g : float
        Water density [kg/m^3] and gravity [m/s^2] of the feed-forward.
    loops : sequence of AxisLoop
    dofs : sequence of str
        Body DOFs the thrusters must produce (e.g. ``("surge", "heave", "yaw")``); the
        NED position loops are rotated into these.
    rate_hz : float
    saturation : {"scale", "redistribute"}
    buoyancy_feedforward : bool
        Feed-forward of ``-g(eta)``.
    tau_bias : mapping of DOF name -> float
        Constant generalised force added to the demand (e.g. an open-loop surge thrust
        while the loops hold heading and depth) [N or N m].
    name : str
    thruster_map : ThrusterMap, optional
        Default: tabulated from the vehicle.
    """

    rov: rv.ROV
    rho: float
    loops: Sequence[AxisLoop]
    dofs: Sequence[str]
    rate_hz: float = 10.0
    g: float = frames.G_PAPERS
    saturation: str = "scale"
    buoyancy_feedforward: bool = True
    tau_bias: Mapping[str, float] = field(default_factory=dict)
    name: str = "autopilot"
    thruster_map: ThrusterMap | None = None
    _pids: dict[str, PID] = field(default_factory=dict, init=False, repr=False)
    _refs: dict[str, ReferenceModel] = field(default_factory=dict, init=False, repr=False)

    def __post_init__(self) -> None:
        self.dofs = tuple(self.dofs)
        for lp in self.loops:
            if lp.axis not in _AXES:
                raise ValueError(f"Autopilot: axis {lp.axis!r}; allowed {_AXES}.")
        if self.thruster_map is None:
            self.thruster_map = ThrusterMap.from_vehicle(self.rov, self.rho)
        self.allocator = Allocator(effective_allocation_matrix(self.rov), self.dofs,
                                   self.thruster_map.f_min, self.thruster_map.f_max,
                                   self.saturation)
        lo, hi = self.allocator.dof_limits()
        self._dof_lim = dict(zip(self.dofs, zip(lo, hi, strict=True), strict=True))
        dt = 1.0 / self.rate_hz
        for lp in self.loops:
            dof = {"heading": "yaw", "roll": "roll", "pitch": "pitch"}.get(lp.axis)
            if dof is not None and dof not in self.dofs:
                raise ValueError(f"Autopilot: loop {lp.axis!r} needs DOF {dof!r} in dofs "
                                 f"{self.dofs}.")
            # a moment loop saturates at its DOF's limit; a NED force loop at the largest
            # force any controlled translational DOF can give (rotated, so conservative)
            if dof is not None:
                u_lo, u_hi = self._dof_lim[dof]
            else:
                tr = [self._dof_lim[d] for d in ("surge", "sway", "heave") if d in self.dofs]
                u_lo, u_hi = min(x[0] for x in tr), max(x[1] for x in tr)
            self._pids[lp.axis] = PID(lp.gains, dt, u_min=float(u_lo), u_max=float(u_hi),
                                      wrap=lp.axis == "heading")
            if lp.ref_omega is not None:
                self._refs[lp.axis] = ReferenceModel(lp.ref_omega, dt, lp.axis == "heading")
        self._idx = np.array([DOF[d] for d in self.dofs], dtype=np.intp)
        self._loop_table = [(lp, self._pids[lp.axis], self._refs.get(lp.axis),
                             _AXES.index(lp.axis)) for lp in self.loops]

    def reset(self) -> None:
        """Reset all PIDs; the first sample initialises them bumplessly (zero output)."""
        for p in self._pids.values():
            p.reset()
        self._started = False

    def _restoring(self, R: Array) -> Array:
        rov = self.rov
        W, B = rov.mass * self.g, self.rho * self.g * rov.volume
        d0, d1, d2 = R[2].tolist()
        g0, g1, g2 = np.asarray(rov.r_g, float).tolist()
        b0, b1, b2 = np.asarray(rov.r_b, float).tolist()
        # (W - B) down and W r_g x down - B r_b x down, written out (np.cross's operations)
        return np.array([(W - B) * d0, (W - B) * d1, (W - B) * d2,
                         W * (g1 * d2 - g2 * d1) - B * (b1 * d2 - b2 * d1),
                         W * (g2 * d0 - g0 * d2) - B * (b2 * d0 - b0 * d2),
                         W * (g0 * d1 - g1 * d0) - B * (b0 * d1 - b1 * d0)])

    def step(self, t: float, measurements: Mapping[str, Array]) -> dict[str, Array]:
        """One autopilot sample.

        Parameters
        ----------
        t : float
            Sampling instant [s].
        measurements : mapping
            ``position_ned`` (3,) [m] and ``rpy`` (3,) [rad].

        Returns
        -------
        dict
            ``u`` thruster commands in [-1, 1]; ``tau_demand`` and ``tau_achieved`` on the
            controlled DOFs; ``allocation_scale`` (1,); ``reference`` (one per loop, after the
            reference model).
        """
        p = np.asarray(measurements["position_ned"], float)
        rpy = np.asarray(measurements["rpy"], float)
        R = _rpy_matrix(rpy)
        idx = self._idx
        # per loop: (axis, PID, reference model or None, index in the NED force (0..2) or
        # in the moment (3..5), measurement)
        y = p.tolist() + rpy.tolist()
        if not getattr(self, "_started", False):
            # set-point weighting relative to the start: I0 = Kp (1 - b) y0, so that the
            # proportional term is Kp (b (r - y0) - (y - y0)) (translation invariant)
            for lp in self.loops:
                k = _AXES.index(lp.axis)
                y0 = p[k] if k < 3 else rpy[k - 3]
                pid = self._pids[lp.axis]
                pid.reset()
                if not pid.wrap:
                    pid.I = lp.gains.kp * (1.0 - lp.gains.b) * float(y0)
                if lp.axis in self._refs:
                    self._refs[lp.axis].reset(float(y0))
            self._started = True
        mom = np.zeros(3)
        v_ned = np.zeros(3)
        refs = []
        for lp, pid, ref, k in self._loop_table:
            r = lp.r(t)
            uff = 0.0
            if ref is not None:
                r, v_d, a_d = ref.step(r)
                uff = lp.gains.kd * v_d + (lp.mass or 0.0) * a_d
            refs.append(r)
            if k < 3:
                v_ned[k] = pid.output(r, y[k], uff)
            else:
                mom[k - 3] = pid.output(r, y[k], uff)
        f_ned = v_ned
        tau6 = np.concatenate([R.T @ f_ned, mom])
        ff = -self._restoring(R) if self.buoyancy_feedforward else np.zeros(6)
        for d, v in self.tau_bias.items():
            ff[DOF[d]] += float(v)
        tau_c = tau6[idx] + ff[idx]
        res = self.allocator.allocate(tau_c)
        # back-calculation: the achieved feedback part, mapped back to each loop's axis
        ach6 = np.zeros(6)
        ach6[idx] = res.tau - ff[idx]
        f_ach_ned = R @ ach6[:3]
        for _, pid, _, k in self._loop_table:
            if not res.saturated:
                pid.update(None)
            elif k < 3:
                # a NED axis no controlled DOF reaches (e.g. sway) keeps its own saturation
                pid.update(f_ach_ned[k])
            else:
                pid.update(ach6[k])
        u = self.thruster_map.command(res.f)  # type: ignore[union-attr]
        return {"u": u, "tau_demand": tau_c, "tau_achieved": res.tau,
                "allocation_scale": np.array([res.scale]), "reference": np.array(refs)}


# --------------------------------------------------------------------------- plants
def heading_depth_autopilot(
    rov: rv.ROV, rho: float, heading_deg: float, depth_m: float, *,
    surge_force_N: float = 0.0, rate_hz: float = 20.0, bandwidth_rad_s: float = 0.6,
    attitude_bandwidth_rad_s: float | None = None, name: str = "autopilot",
) -> Autopilot:
    """The heading and depth autopilot of the scenario kinds (assembly, rov_vehicle).

    Depth (NED down) and heading loops with PID gains placed at ``bandwidth_rad_s``
    (:func:`pid_from_poles`, critically damped, integral time ten periods) on the hull's
    heave and yaw masses (rigid + added), smoothed set-points (reference models at half the
    bandwidth); a vehicle with at least six thrusters (enough vertical ones, as the
    BlueROV2 Heavy) also holds roll and pitch level. ``surge_force_N`` is an open-loop
    surge force added to the demand.

    Parameters
    ----------
    rov : ROV
        The vehicle.
    rho : float
        Water density of the weight/buoyancy feed-forward [kg/m^3].
    heading_deg : float
        Heading set-point [deg] (NED yaw).
    depth_m : float
        Depth set-point [m] (positive down).
    surge_force_N : float
        Open-loop surge force [N].
    rate_hz : float
        Sampling rate [Hz].
    bandwidth_rad_s : float
        Loop bandwidth [rad/s].
    attitude_bandwidth_rad_s : float, optional
        Bandwidth of the roll and pitch loops [rad/s] (default: ``bandwidth_rad_s``). The
        weight/buoyancy feed-forward cancels the hydrostatic restoring moments, so these
        loops alone hold the hull level against the moments of the thrust and the flow.
    name : str
        Controller name.

    Returns
    -------
    Autopilot
    """
    M = rov.M
    w = float(bandwidth_rad_s)
    loops = [AxisLoop("down", float(depth_m), pid_from_poles(M[2, 2], w), ref_omega=w / 2,
                      mass=M[2, 2]),
             AxisLoop("heading", float(np.deg2rad(heading_deg)), pid_from_poles(M[5, 5], w),
                      ref_omega=w / 2, mass=M[5, 5])]
    dofs: tuple[str, ...] = ("surge", "heave", "yaw")
    if len(rov.thrusters) >= 6:  # enough vertical thrusters to hold roll and pitch level too
        wa = w if attitude_bandwidth_rad_s is None else float(attitude_bandwidth_rad_s)
        loops += [AxisLoop(a, 0.0, pid_from_poles(M[k, k], wa)) for a, k in (("roll", 3),
                                                                              ("pitch", 4))]
        dofs = ("surge", "heave", "roll", "pitch", "yaw")
    bias = {"surge": float(surge_force_N)} if surge_force_N else {}
    return Autopilot(rov, rho, loops, dofs, rate_hz=rate_hz, tau_bias=bias, name=name)


def rov_plant(model: rv.RovModel, disturbance: Callable[[float, Array], rv.RovInputs] | None
              = None) -> Plant:
    """Vehicle as a :class:`Plant` with the thruster commands ``u`` in [-1, 1].

    Parameters
    ----------
    model : RovModel
    disturbance : callable, optional
        ``(t, x) -> RovInputs`` whose ``wrench_body`` / point loads are added (its ``u`` is
        ignored).

    Returns
    -------
    Plant
        Outputs: ``position_ned, rpy, nu, depth, heading, thrust, current,
        current_limited`` (per thruster, bool as 0/1).
    """
    n = len(model.rov.thrusters)

    def inputs(t: float, x: Array, c: Mapping[str, Array]) -> rv.RovInputs:
        u = np.asarray(c["u"], float)
        if disturbance is None:
            return rv.RovInputs(u=u)
        d = disturbance(t, x)
        return rv.RovInputs(u=u, wrench_body=d.wrench_body, load_points=d.load_points,
                            load_forces_ned=d.load_forces_ned)

    def rhs(t: float, x: Array, c: Mapping[str, Array]) -> Array:
        return rv.rhs(model, t, x, inputs(t, x, c))

    motors = model._c.motors

    def outputs(t: float, x: Array, c: Mapping[str, Array]) -> dict[str, Array]:
        h = rv.hull_terms(model, t, x, inputs(t, x, c))
        rpy = frames.matrix_to_rpy(h.R)
        return {"position_ned": x[0:3].copy(), "rpy": rpy, "nu": x[7:13].copy(),
                "depth": x[2:3].copy(), "heading": rpy[2:3].copy(), "thrust": h.thrust,
                "current": h.current,
                "current_limited": np.abs(h.current) > motors.I_max * (1 + 1e-9)}

    def post(x: Array) -> Array:
        x = x.copy()
        x[3:7] /= np.linalg.norm(x[3:7])
        return x

    return Plant(rhs, outputs, {"u": np.zeros(n)}, {"u": (-np.ones(n), np.ones(n))}, post,
                 name=model.rov.name)


def paper000_autopilot_model(rho: float = 1025.0) -> rv.RovModel:
    """Paper 000's PMP (catalogue) with roll and pitch locked (see module docstring).

    Parameters
    ----------
    rho : float
        Water density [kg/m^3].

    Returns
    -------
    RovModel
        Vehicle model used to design and test the autopilot.
    """
    from seamanip.vehicles.catalogue import paper000_rov

    return rv.RovModel(paper000_rov(rho=rho), rv.Environment(rho=rho),
                       locked_dofs=("roll", "pitch"))


# --------------------------------------------------------------------------- metrics
def step_metrics(t: ArrayLike, y: ArrayLike, y0: float, y1: float, band: float = 0.02
                 ) -> dict[str, float]:
    """Overshoot, settling and rise time of a step from ``y0`` to ``y1``.

    Parameters
    ----------
    t, y : array_like (n,)
    y0, y1 : float
        Initial and final (commanded) values.
    band : float
        Settling band as a fraction of the step.

    Returns
    -------
    dict
        ``overshoot`` (fraction of the step, >= 0), ``settling_time_s`` (last exit from the
        band; inf if never inside at the end), ``rise_time_s`` (10 % -> 90 %),
        ``final_error`` (fraction).
    """
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    s = y1 - y0
    z = (y - y0) / s
    over = max(0.0, float(z.max() - 1.0))
    out = np.abs(z - 1.0) > band
    if out[-1]:
        ts = np.inf
    else:
        j = np.flatnonzero(out)
        ts = float(t[j[-1] + 1] - t[0]) if j.size else 0.0
    i10 = np.flatnonzero(z >= 0.1)
    i90 = np.flatnonzero(z >= 0.9)
    tr = float(t[i90[0]] - t[i10[0]]) if i10.size and i90.size else np.inf
    return {"overshoot": over, "settling_time_s": ts, "rise_time_s": tr,
            "final_error": float(abs(z[-1] - 1.0))}
