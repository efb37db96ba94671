"""Paper 000's Fig. 2 assembled: hull (PMP), platform (RMP + TE), thrusters, tether.

Blocks (paper 000, ``../shared/seeds/000_77ac6ef5cd2613ad.txt``): PSU (thrusters),
BGE and HE (restoring and damping, :mod:`seamanip.hydro`), PMP (hull, eq. 1-4),
RMP/TE (:mod:`seamanip.systems.rmp`), T (tether, :mod:`seamanip.tether`).

Coupled hull + platform dynamics (eq. 1, 4 and the RMP law in one solve)
-----------------------------------------------------------------------
Generalised velocity ``[nu; qd]`` (hull body twist in FRD, then the 3 joint rates).
free-floating CRBA/RNEA (:func:`seamanip.dynamics.crba.floating_mass_matrix`,
:func:`seamanip.dynamics.forward.floating_bias`) give ::

    M_fb(q) [nu_dot; qdd] + h_fb(q, qd, nu, R) = [tau_hull; T_J - T_F]

with the base inertia ``I_B = M_RB + Lambda`` (the hull's rigid inertia and its full 6x6
added mass: the paper's ``I_PMP = M + Lambda``), the reflected rotor inertias ``N^2 J_m``
added to the joint diagonal, the platform's velocity products and gravity in ``h`` (
``floating_bias`` with a zero base inertia), and ``tau_hull`` = hull right-hand side
``f`` (:func:`seamanip.vehicles.rov.hull_terms`): ``T_H + T_GB + T_P + T_T`` (eq. 4 minus
``T_RMP``) minus the hull's rigid and added-mass Coriolis terms ``C_RB(nu) nu +
C_A(nu_r) nu_r`` (the paper's ``K I_PMP V``) and the current term. The wrench ``T_RMP``
the platform exerts on the hull is *inside* the solve: it
is not fed back from a previous step. After the solve it is recovered for output as
RNEA base wrench at the solved accelerations, and the paper's terms are the RNEA
split of the joint torques: ``T_C`` (velocity products incl. hull velocity), ``T_G``
(gravity), ``T_BE`` (hull-acceleration part, ``F^T nu_dot``), ``T_F`` (friction), with
``(M_qq + N^2 J_m) qdd = T_J - T_F - T_C - T_G - T_BE`` exactly (tested).

Friction stick-slip and DOF locking (hull roll and trim in the paper's case 1) enter the
same linear solve as constraints (:func:`seamanip.systems.rmp.stick_slip_accelerations`);
the locked DOFs' constraint wrench is reported. Locks act on body-axis velocity
components (``nu_k = 0``); a lock on roll and pitch keeps the hull level exactly.

Current: hull terms act on the relative velocity ``nu_r = nu - [R^T V_c; 0]``
(Fossen 2011 sec. 10.3); the platform is hydrodynamically neutral (paper 000).

State vector layout (one flat array; :class:`StateLayout` gives the slices)
--------------------------------------------------------------------------
==========  =====  ==============================================================
slice       size   content
==========  =====  ==============================================================
``pos``     3      hull origin in NED [m]
``quat``    4      hull attitude, scalar-first quaternion body(FRD)->NED
``nu``      6      hull body twist ``[u, v, w, p, q, r]`` [m/s, rad/s]
``thr``     k      thruster motor states (layout: speeds, currents if dynamic)
``q``       3      joint angles [rad]
``qd``      3      joint rates [rad/s]
``ie``      3      integral of the joint position error [rad s] (PID state)
``cur``     3/0    joint motor currents [A] (only with ``electrical="dynamic"``)
``winch``   3/0    winch ``[drum speed, free length L_T, PI integrator]`` (layout)
``tether``  6m     free tether nodes ``[r (m,3), v (m,3)]`` NED (layout)
==========  =====  ==============================================================

Integration
-----------
* ``"adaptive"``: scipy's DOP853 (or RK45) on the whole state with error control (rtol,
  atol) and a continuous PID. The one discontinuity of the right-hand side, a slipping
  joint entering its stick band, is located as a terminal event and the integration
  restarted there. For the hull and platform alone (no tether) this is the accurate mode
  used by the tests. (With a realistic tether the explicit error-controlled steps are set
  by its axial modes: use the multirate mode.)
* ``"multirate"``: fixed macro step ``H`` (also the sampling period of the discrete
  joint controller, zero-order hold; discrete PID integrator) with classical RK4 for hull,
  platform, thrusters and winch; the tether is sub-cycled inside each macro step with RK4
  at stable step (:func:`seamanip.tether.integrate.auto_dt`, ``0.9 * 2.6 /
  omega_n``, re-evaluated for the current free length) while its running end follows the
  hull's attachment point extrapolated to second order from the macro-step start
  (position, velocity, acceleration of the point from RK4 stage 1), and its free length
  follows the winch linearly; the tether's end force at the RK4 stage times (``t``,
  ``t + H/2``, ``t + H``) enters the hull's stages. This is an explicit multirate
  (Gauss-Seidel) coupling: hull-platform accuracy O(H^4) for a given tether force,
  coupling error O(H^3) per step from the extrapolation; the end node's mass
  (``bottom_mass``, incl. added mass) is added to the hull's inertia at the
  attachment point (no lag). ``H`` is bounded by the stiffest non-tether modes (RK4's
  real-axis limit ``|lambda| H <= 2.78``): the winch drum (~230 1/s, ``H <~ 12 ms``)
  when there is a winch, else the thruster motors (~150 1/s) and the joint drives'
  back-EMF (~85-100 1/s), ``H <~ 18 ms`` (see "Step bound" below).
* ``winch_subcycle=True`` (fast implementation): the winch state is integrated with the
  tether in its sub-cycle instead: one RK4 on ``[tether; winch]`` per sub-step, the top
  tension driving the drum and the drum setting the free length and its rate at every
  stage (coupled to fourth order; the hull coupling stays the explicit one above).
* Implementations of the multirate mode (``simulate(..., implementation=...)``): the
  default ``"fast"`` runs exactly the scheme above through the blocks' compiled kernels
  composed in :mod:`seamanip.vehicles.coupled_kernels` (numba; whole stretches of macro
  steps per call, between controller ticks and output samples); ``"reference"`` through
  :func:`evaluate` and the blocks' numpy functions, one macro step per call. Each kernel
  is tested against its reference function on random states (1e-12 relative) and whole
  runs of both implementations agree to rounding
  (``tests/vehicles/test_coupled_kernels.py``, ``tests/systems/test_rov_system_fast.py``).

Deviations and limits (declared)
--------------------------------
* Current in the tether: the current at the vehicle's depth is applied uniformly along
  the line (the hull's own current terms the vehicle block's, exact for a uniform current).
* The rotor's gyroscopic coupling with its carrier is neglected (Spong's reduced drive
  model, order 1/N); the reflected inertia is kept.
* Step bound, measured (finite-difference Jacobian of the case-2 right-hand side, voltages
  held): the stiffest mode is the *winch drum* (|lambda| ~ 230 1/s, default winch in
  length mode), then the thrusters (154, 105 1/s), joint 1's back-EMF (85 1/s) and the
  stick relaxation (50 1/s). With the winch in the macro step RK4 is therefore stable
  only for ``H <~ 12 ms`` (at 15 ms the drum speed grows, tested); ``winch_subcycle=True``
  integrates the winch with the tether in its sub-cycle and the bound becomes the
  thrusters' ``18 ms``. The motor modes are not split off otherwise (no exponential or
  implicit treatment of the thruster or joint motors).
* The issue's 10x real-time target for case 2 (one core, CPU time) is met by the fast
  path at the scenario file's 10 ms step (14x measured on a quiet machine, 3.0x for the
  reference; numbers and accuracy in ``docs/paper000_cases.md``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seamanip import frames as fr
from seamanip.actuators import dc_motor as dcm
from seamanip.dynamics.crba import floating_mass_matrix
from seamanip.dynamics.forward import floating_bias
from seamanip.hydro.current import current_velocity_ned
from seamanip.systems.rmp import (
    RMPModel,
    stick_slip_accelerations,
)
from seamanip.tether import lumped_mass as tl
from seamanip.vehicles import rov as rv

Array = NDArray[np.float64]

__all__ = [
    "JointController",
    "ROVSystem",
    "StateLayout",
    "Commands",
    "build_layout",
    "initial_state",
    "evaluate",
    "simulate",
    "SimulationResult",
    "drive_torques",
    "servo_voltage",
]

GRAVITY = fr.G_PAPERS


def _cross(a: Array, b: Array) -> Array:
    """3-vector cross product (numpy's ``cross`` costs ~10x more on single vectors)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def _quat_dot(q: Array, w: Array) -> Array:
    """``0.5 q * [0, w]`` (same as :func:`seamanip.frames.quat_derivative`, single sample)."""
    v = q[1:]
    return 0.5 * np.concatenate([[-(v @ w)], q[0] * w + _cross(v, w)])


# --------------------------------------------------------------------------- control
@dataclass(frozen=True)
class JointController:
    """Joint position controller: model feed-forward + PID on each joint, in volts.

    ``V = V_ff + Kp e + Ki int(e) + Kd e_dot`` with ``e = q_d - q``, clipped by the drive
    to its bus voltage; conditional integration (no windup while saturated in the error's
    direction). The feed-forward is the computed torque of the coupled model for
    ``qdd = qdd_d`` (hull, locks and all, at the current state) plus the viscous friction
    at ``qd_d``, converted to volts through the quasi-static motor ``V = R i + k N qd_d``
    with ``i = tau / (N k)``; Coulomb friction is left to the feedback (its sign flips at
    every reversal of the command).

    Parameters
    ----------
    kp : float
        [V/rad]
    ki : float
        [V/(rad s)]
    kd : float
        [V s/rad]
    feedforward : bool
        Use the model feed-forward.
    """

    kp: float = 300.0
    ki: float = 600.0
    kd: float = 0.0
    feedforward: bool = True


@dataclass(frozen=True)
class Commands:
    """Time-dependent commands: joint trajectory and thruster signals.

    Parameters
    ----------
    q_ref : callable
        ``t -> (q_d (3,), qd_d (3,), qdd_d (3,))``.
    u_pmp : callable
        ``t -> u (k,)`` thruster control signals in [-1, 1] (paper's ``u_PMP``).
    """

    q_ref: Callable[[float], tuple[Array, Array, Array]]
    u_pmp: Callable[[float], Array]


def sine_joint_reference(amplitude: ArrayLike, omega: ArrayLike, offset: ArrayLike = (0, 0, 0)
                         ) -> Callable[[float], tuple[Array, Array, Array]]:
    """``q_d = offset + A sin(omega t)`` per joint (paper's ``q = [(pi/6) sin(0.5 t), 0, 0]``).

    Parameters
    ----------
    amplitude, omega, offset : array_like, shape (3,)
        [rad], [rad/s], [rad].

    Returns
    -------
    callable
        ``t -> (q, qd, qdd)``.
    """
    A = np.asarray(amplitude, float)
    w = np.asarray(omega, float)
    o = np.asarray(offset, float)

    def ref(t: float) -> tuple[Array, Array, Array]:
        s, c = np.sin(w * t), np.cos(w * t)
        return o + A * s, A * w * c, -A * w**2 * s

    return ref


# --------------------------------------------------------------------------- system
@dataclass(frozen=True, eq=False)
class ROVSystem:
    """The assembled ROV with its platform (immutable model).

    Parameters
    ----------
    hull : seamanip.vehicles.rov.RovModel
        hull model (vehicle, environment incl. current, electrics of the thrusters).
        Its ``locked_dofs`` must equal ``locked_dofs`` here (the hull model projects them).
    rmp : RMPModel
    controller : JointController or None
        The platform's servo (the drives' position loop, a block of the plant). None: the
        joints take voltages (input ``V_joint``) from controllers in the run loop.
    tether : TetherModel or None
        lumped-mass tether; its running end is on the vehicle's ``tether_point``.
    tether_top : array_like, shape (3,)
        Fixed top (winch) point, NED [m].
    tether_length : float or None
        Free length [m] (default ``tether.length``).
    locked_dofs : tuple of int
        Locked hull body-velocity components (0..5 = u, v, w, p, q, r in FRD).
    gravity : float
        [m/s^2]; 0 switches the platform's gravity off (the hull's BGE is its own).
    electrical : {"quasi_static", "dynamic"}
        Joint-motor electrics (see :mod:`seamanip.systems.rmp`).
    friction : bool
        Joint friction on/off.
    winch : seamanip.actuators.winch.Winch or None
        tether winch (TW block) at the top end; its free length ``L_T`` and payout
        rate ``R omega`` drive the tether. None: fixed free length.
    winch_command : seamanip.actuators.winch.WinchCommand or None
        What the winch does (voltage / speed / length / tension modes); default:
        keep the initial length.
    """

    hull: rv.RovModel
    rmp: RMPModel
    controller: JointController | None = field(default_factory=JointController)
    tether: tl.TetherModel | None = None
    tether_top: Array = field(default_factory=lambda: np.zeros(3))
    tether_length: float | None = None
    locked_dofs: tuple[int, ...] = ()
    gravity: float = GRAVITY
    electrical: Literal["quasi_static", "dynamic"] = "quasi_static"
    friction: bool = True
    winch: Any = None
    winch_command: Any = None

    def __post_init__(self) -> None:
        if self.winch is not None and self.tether is None:
            raise ValueError("ROVSystem: a winch needs a tether (tether=None given)")
        for k in self.locked_dofs:
            if k not in range(6):
                raise ValueError(f"ROVSystem: locked_dofs contains {k!r}; allowed 0..5 "
                                 "(u, v, w, p, q, r)")
        if self.electrical not in ("quasi_static", "dynamic"):
            raise ValueError(f"ROVSystem: electrical = {self.electrical!r}; allowed "
                             "'quasi_static' or 'dynamic'")
        object.__setattr__(self, "tether_top", np.asarray(self.tether_top, float))
        if tuple(self.hull.locked_dofs) != tuple(sorted(set(self.locked_dofs))):
            raise ValueError(
                f"ROVSystem: locked_dofs = {self.locked_dofs!r} differ from the hull model's "
                f"locked_dofs = {self.hull.locked_dofs!r}; build both with the same locks"
            )
        object.__setattr__(self, "_layout", build_layout(self))
        object.__setattr__(self, "locked_dofs", tuple(sorted(set(self.locked_dofs))))

    @property
    def layout(self) -> StateLayout:
        """Slices of the state vector (:func:`build_layout`)."""
        return self._layout  # type: ignore[attr-defined]


@dataclass(frozen=True)
class StateLayout:
    """Slices of the flat state vector (see the module docstring)."""

    pos: slice
    quat: slice
    nu: slice
    q: slice
    qd: slice
    ie: slice
    cur: slice
    thr: slice
    winch: slice
    tether: slice
    size: int

    @property
    def mech(self) -> slice:
        """Everything except the tether (hull, platform, controller, motors, thrusters)."""
        return slice(0, self.tether.start)


def build_layout(system: ROVSystem) -> StateLayout:
    """State layout of ``system``.

    Parameters
    ----------
    system : ROVSystem
        The assembled system (hull electrics, winch and tether decide which blocks exist).

    Returns
    -------
    StateLayout
        Slices of position, quaternion, ``nu``, thruster states, joint angles/rates, joint
        integrators, joint currents, winch and tether states, and the total length.
    """
    i = 0

    def take(n: int) -> slice:
        nonlocal i
        s = slice(i, i + n)
        i += n
        return s

    pos, quat, nu = take(3), take(4), take(6)
    thr = take(rv.state_size(system.hull) - 13)
    n = system.rmp.n
    q, qd = take(n), take(n)
    ie = take(n if system.controller is not None else 0)
    cur = take(n if system.electrical == "dynamic" else 0)
    winch = take(3 if system.winch is not None else 0)
    teth = take(system.tether.n_state if system.tether is not None else 0)
    return StateLayout(pos, quat, nu, q, qd, ie, cur, thr, winch, teth, i)


def _current_ned(system: ROVSystem, z: float) -> Array:
    cur = system.hull.env.current
    if cur.is_zero:
        return np.zeros(3)
    return np.asarray(current_velocity_ned(cur, z), float).reshape(3)


def _length(system: ROVSystem, x: Array | None) -> tuple[float | None, float]:
    """Free length and its rate: from the winch state, else fixed."""
    if system.winch is None or x is None:
        return system.tether_length, 0.0
    w = x[system.layout.winch]
    return float(w[1]), float(system.winch.drum_radius * w[0])


def _tether_inputs(system: ROVSystem, p: Array, R: Array, nu: Array,
                   p_att: Array | None = None, v_att: Array | None = None,
                   x: Array | None = None) -> tl.TetherInputs:
    r = system.hull.rov.tether_point
    if p_att is None:
        p_att = p + R @ r
        v_att = R @ (nu[:3] + _cross(nu[3:], r))
    L, Ld = _length(system, x)
    # the current at the vehicle's depth, applied uniformly along the line (declared)
    return tl.TetherInputs(top_pos=system.tether_top, bottom_pos=p_att, bottom_vel=v_att,
                           current=_current_ned(system, float(p[2])), length=L,
                           length_rate=Ld)


def initial_state(
    system: ROVSystem,
    position: ArrayLike = (0.0, 0.0, 0.0),
    rpy: ArrayLike = (0.0, 0.0, 0.0),
    nu: ArrayLike = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    q: ArrayLike | None = None,
    qd: ArrayLike | None = None,
    tether_state: ArrayLike | None = None,
    static_tether: bool = True,
) -> Array:
    """Initial state vector.

    Thruster motors at rest, PID integrators at zero (the feed-forward carries the static
    loads). The tether starts from ``tether_state`` if given, else from static
    equilibrium between its ends (``static_tether``) or a straight line at rest.

    Parameters
    ----------
    system : ROVSystem
    position : array_like (3,)
        Hull origin, NED [m].
    rpy : array_like (3,)
        Hull ZYX roll, pitch, yaw [rad] (internal convention).
    nu : array_like (6,)
        Hull body twist.
    q, qd : array_like (n,), optional
        Joint angles and rates (default zeros).
    tether_state : array_like, optional
        tether state.
    static_tether : bool
        Solve the tether's static shape (:func:`seamanip.tether.statics.solve_static`).

    Returns
    -------
    ndarray
    """
    L = build_layout(system)
    x = np.zeros(L.size)
    x[L.pos] = position
    x[L.quat] = fr.rpy_to_quat(rpy)
    x[L.nu] = nu
    x[L.q] = 0.0 if q is None else q
    x[L.qd] = 0.0 if qd is None else qd
    if system.winch is not None:
        x[L.winch] = [0.0, system.tether_length or system.tether.length, 0.0]
    if system.tether is not None:
        if tether_state is not None:
            x[L.tether] = tether_state
        else:
            R = fr.rpy_to_matrix(rpy)
            p0 = np.asarray(position, float)
            inp = _tether_inputs(system, p0, R, np.asarray(nu, float))
            if static_tether:
                from seamanip.tether.statics import solve_static

                sol = solve_static(system.tether, inp)
                r_nodes = np.asarray(sol.r)
                x[L.tether] = tl.pack_state(system.tether, r_nodes[1:1 + system.tether.n_free])
            else:
                N = system.tether.n_segments
                s = np.linspace(0.0, 1.0, N + 1)[1:1 + system.tether.n_free, None]
                r = system.tether_top + s * (np.asarray(inp.bottom_pos) - system.tether_top)
                x[L.tether] = tl.pack_state(system.tether, r)
    return x


# --------------------------------------------------------------------------- evaluation
@dataclass
class Evaluation:
    """Everything one right-hand-side evaluation computes (for outputs and tests).

    Attributes
    ----------
    dx : ndarray
        State derivative.
    nu_dot, qdd : ndarray
        Accelerations.
    T_J, T_F : ndarray (3,)
        Motor joint torques and friction torques [N m].
    stuck : ndarray of bool (3,)
        Joints sticking.
    lock_wrench : ndarray (6,)
        Constraint wrench of the locked DOFs on the hull, body axes (zero elsewhere).
    hull_f : ndarray (6,)
        hull right-hand side ``f`` (thrust, damping, restoring, Coriolis, tether).
    T_T : ndarray (6,)
        Tether wrench on the hull (body axes, about the origin).
    tether_force_world : ndarray (3,)
        Tether force on the attachment point, NED.
    voltage : ndarray (3,)
        Joint motor command voltages [V].
    """

    dx: Array
    nu_dot: Array
    qdd: Array
    T_J: Array
    T_F: Array
    stuck: Array
    lock_wrench: Array
    hull_f: Array
    T_T: Array
    tether_force_world: Array
    voltage: Array


def _end_node_inertia(system: ROVSystem, R: Array, M_end_world: Array) -> tuple[Array, Array]:
    """6x6 inertia of the tether's end node at the attachment point (body axes) and M_b."""
    Mb = R.T @ M_end_world @ R
    S = fr.skew(system.hull.rov.tether_point)
    I6 = np.zeros((6, 6))
    I6[:3, :3] = Mb
    I6[:3, 3:] = -Mb @ S
    I6[3:, :3] = S @ Mb
    I6[3:, 3:] = -S @ Mb @ S
    return I6, Mb


def _dynamics_terms(system: ROVSystem, M_hull: Array, R: Array, nu: Array, q: Array,
                    qd: Array, M_end_world: Array | None) -> tuple[Array, Array]:
    """Free-floating mass matrix ``M_fb`` (9x9) and the platform's bias ``h`` (9).

    ``h`` holds the chain's velocity products and gravity (``floating_bias`` with a
    zero base inertia: the hull's own Coriolis, added-mass and current terms are in
    ``f``) and the end-node point mass's velocity term.
    """
    rmp = system.rmp
    IB = M_hull
    if M_end_world is not None:
        I6, Mb = _end_node_inertia(system, R, M_end_world)
        IB = IB + I6
    M = floating_mass_matrix(rmp.chain, q, IB)
    M[6:, 6:] += np.diag(rmp.reflected_inertias)
    g = None if system.gravity == 0.0 else np.array([0.0, 0.0, system.gravity])
    h = floating_bias(rmp.chain, q, qd, nu, _ZERO66, gravity=g, base_rotation=R,
                      gravity_on_base=False)
    if M_end_world is not None:
        r = system.hull.rov.tether_point
        vp = nu[:3] + _cross(nu[3:], r)
        fb = Mb @ _cross(nu[3:], vp)
        h[:6] += np.concatenate([fb, _cross(r, fb)])
    return M, h


_ZERO66 = np.zeros((6, 6))


def _winch_cmd(system: ROVSystem) -> Any:
    from seamanip.actuators.winch import WinchCommand

    if system.winch_command is not None:
        return system.winch_command
    return WinchCommand("length", float(system.tether_length or system.tether.length))


def _motor_torques(system: ROVSystem, voltage: Array, qd: Array, cur: Array | None
                   ) -> tuple[Array, Array | None]:
    """Joint torques ``N k i`` and (dynamic electrics) current derivatives."""
    return drive_torques(system.rmp.drives, voltage, qd, cur)


def drive_torques(drives: Any, voltage: Array, qd: Array, cur: Array | None
                  ) -> tuple[Array, Array | None]:
    """Joint torques ``N k i`` of the drives and (dynamic electrics) current derivatives.

    Parameters
    ----------
    drives : sequence of JointDrive
        The joints' motors and gears.
    voltage : ndarray (n,)
        Motor voltages [V] (clipped to each motor's bus voltage by the motor model).
    qd : ndarray (n,)
        Joint rates [rad/s].
    cur : ndarray (n,) or None
        Motor currents [A] (dynamic electrics); None: quasi-static currents.

    Returns
    -------
    T : ndarray (n,)
        Joint torques [N m].
    di : ndarray (n,) or None
        Current derivatives [A/s] (dynamic electrics).
    """
    if cur is None and all(d.motor is drives[0].motor and d.gear_ratio == drives[0].gear_ratio
                           for d in drives):
        N, m = drives[0].gear_ratio, drives[0].motor
        return N * m.k * dcm.quasi_static_current(m, voltage, N * qd), None
    n = len(drives)
    T = np.empty(n)
    di = None if cur is None else np.empty(n)
    for j, d in enumerate(drives):
        w = d.gear_ratio * qd[j]
        if cur is None:
            i = float(dcm.quasi_static_current(d.motor, voltage[j], w))
        else:
            i = float(cur[j])
            di[j] = float(dcm.current_derivative(d.motor, i, w, voltage[j]))  # type: ignore[index]
        T[j] = d.gear_ratio * d.motor.k * i
    return T, di


def _solve(system: ROVSystem, M: Array, f: Array, v: Array
           ) -> tuple[Array, Array, Array, Array]:
    locked = np.array(system.locked_dofs, int)
    n = system.rmp.n
    jidx = np.arange(6, 6 + n)
    if system.friction:
        return stick_slip_accelerations(M, f, v, jidx,
                                        tuple(d.friction for d in system.rmp.drives), locked)
    nl = locked.size
    m = M.shape[0]
    if nl == 0:
        return np.linalg.solve(M, f), np.zeros(n), np.zeros(n, bool), np.zeros(0)
    K = np.zeros((m + nl, m + nl))
    K[:m, :m] = M
    K[locked, m + np.arange(nl)] = -1.0
    K[m + np.arange(nl), locked] = 1.0
    sol = np.linalg.solve(K, np.concatenate([f, np.zeros(nl)]))
    return sol[:m], np.zeros(n), np.zeros(n, bool), sol[m:]


def feedforward_torque(system: ROVSystem, M: Array, f_b: Array, h_q: Array, qdd_d: Array,
                       qd_d: Array) -> Array:
    """Computed joint torque for ``qdd = qdd_d`` in the coupled, locked system.

    Solves the hull rows ``M_bb nu_dot + M_bq qdd_d = f_b + E lambda``, ``E^T nu_dot = 0``
    and returns ``M_qb nu_dot + M_qq qdd_d + h_q + b qd_d`` (viscous friction only).

    Parameters
    ----------
    system : ROVSystem
    M : ndarray (9, 9)
    f_b : ndarray (6,)
        Hull generalised force ``f_hull - h_b``.
    h_q : ndarray (3,)
        Joint bias.
    qdd_d, qd_d : ndarray (3,)
        Desired joint acceleration and velocity.

    Returns
    -------
    ndarray (3,)
    """
    locked = np.array(system.locked_dofs, int)
    nl = locked.size
    Mbb = M[:6, :6]
    rhs = f_b - M[:6, 6:] @ qdd_d
    if nl:
        K = np.zeros((6 + nl, 6 + nl))
        K[:6, :6] = Mbb
        K[locked, 6 + np.arange(nl)] = -1.0
        K[6 + np.arange(nl), locked] = 1.0
        a_b = np.linalg.solve(K, np.concatenate([rhs, np.zeros(nl)]))[:6]
    else:
        a_b = np.linalg.solve(Mbb, rhs)
    tau = M[6:, :6] @ a_b + M[6:, 6:] @ qdd_d + h_q
    if system.friction:
        tau = tau + np.array([d.friction.b for d in system.rmp.drives]) * qd_d
    return tau


def _control_voltage(system: ROVSystem, q: Array, qd: Array, ie: Array, ref: tuple,
                     tau_ff: Array | None) -> Array:
    return servo_voltage(system.controller, system.rmp.drives, q, qd, ie, ref, tau_ff)


def servo_voltage(controller: JointController, drives: Any, q: Array, qd: Array, ie: Array,
                  ref: tuple, tau_ff: Array | None) -> Array:
    """The joint servo's law in volts: PID on the error plus the feed-forward torque.

    ``V = Kp e + Ki int(e) + Kd (qd_d - qd) + R tau_ff / (N k) + k N qd_d`` (the
    quasi-static motor inverted for the feed-forward torque at the desired rate).

    Parameters
    ----------
    controller : JointController
        Gains.
    drives : sequence of JointDrive
        Motors and gears.
    q, qd, ie : ndarray (n,)
        Joint angles, rates and the integral of the error.
    ref : tuple
        ``(q_d, qd_d, qdd_d)``.
    tau_ff : ndarray (n,) or None
        Feed-forward joint torque [N m] (None: no feed-forward).

    Returns
    -------
    ndarray (n,)
        Voltages [V] (before the drive's bus-voltage limit).
    """
    q_d, qd_d, _ = ref
    c = controller
    e = q_d - q
    V = c.kp * e + c.ki * ie + c.kd * (qd_d - qd)
    if tau_ff is not None:
        for j, d in enumerate(drives):
            N, k, Rm = d.gear_ratio, d.motor.k, d.motor.R
            V[j] += Rm * tau_ff[j] / (N * k) + k * N * qd_d[j]
    return V


def evaluate(
    system: ROVSystem,
    t: float,
    x: ArrayLike,
    commands: Commands,
    *,
    voltage: Array | None = None,
    tether_force: tuple[Array, Array, float] | None = None,
) -> Evaluation:
    """One evaluation of the coupled equations (the right-hand side and its by-products).

    Parameters
    ----------
    system : ROVSystem
    t : float
        Time [s].
    x : array_like
        State (layout :func:`build_layout`).
    commands : Commands
    voltage : ndarray (3,), optional
        Held joint voltages (discrete controller); computed continuously if None.
    tether_force : (force_world (3,), end_mass_world (3, 3), top_tension), optional
        Tether end force, end-node mass and the tension at the winch supplied by the
        multirate driver; computed from the tether state in ``x`` if None.

    Returns
    -------
    Evaluation
    """
    x = np.asarray(x, float)
    L = system.layout
    qt = x[L.quat]
    R = fr.quat_to_matrix(qt)
    nu = x[L.nu].copy()
    nu[list(system.locked_dofs)] = 0.0
    q, qd, ie = x[L.q], x[L.qd], x[L.ie]
    cur = x[L.cur] if system.electrical == "dynamic" else None
    u = np.asarray(commands.u_pmp(t), float)
    dx = np.zeros_like(x)
    F_world, M_end = None, None
    dteth = None
    if system.tether is not None:
        if tether_force is None:
            y = x[L.tether]
            inp = _tether_inputs(system, x[L.pos], R, nu, x=x)
            dteth = tl.rhs(system.tether, y, inp)
            el = tl.end_loads(system.tether, y, inp)
            F_world, M_end, top_tension = el.bottom_force, el.bottom_mass, el.top_tension
        else:
            F_world, M_end, top_tension = tether_force
        if system.winch is not None:
            from seamanip.actuators.winch import winch_rhs

            dx[L.winch] = winch_rhs(system.winch, x[L.winch], _winch_cmd(system),
                                    top_tension)
    r_T = system.hull.rov.tether_point
    inputs = rv.RovInputs(
        u=u,
        load_points=r_T[None, :] if F_world is not None else np.zeros((0, 3)),
        load_forces_ned=F_world[None, :] if F_world is not None else np.zeros((0, 3)),
    )
    ht = rv.hull_terms(system.hull, t, x[:L.thr.stop], inputs)
    M, h = _dynamics_terms(system, ht.M, R, nu, q, qd, M_end)
    ref = commands.q_ref(t)
    f_b = ht.f - h[:6]
    if voltage is None:
        if system.controller is None:
            raise ValueError("evaluate: the platform has no servo (controller=None): give "
                             "the joint voltages (voltage=...)")
        tau_ff = (feedforward_torque(system, M, f_b, h[6:], ref[2], ref[1])
                  if system.controller.feedforward else None)
        voltage = _control_voltage(system, q, qd, ie, ref, tau_ff)
        e = ref[0] - q
        V_sup = np.array([d.motor.V_supply for d in system.rmp.drives])
        # conditional integration: frozen while saturated and the error pushes further
        sat = (np.abs(voltage) >= V_sup) & (np.sign(voltage) == np.sign(e))
        dx[L.ie] = np.where(sat, 0.0, e)
    T_J, di = _motor_torques(system, voltage, qd, cur)
    f = np.concatenate([f_b, T_J - h[6:]])
    v = np.concatenate([nu, qd])
    a, T_F, stuck, lam = _solve(system, M, f, v)
    lock_w = np.zeros(6)
    if system.locked_dofs:
        lock_w[list(system.locked_dofs)] = lam
    TT = np.zeros(6)
    if F_world is not None:
        Fb = R.T @ F_world  # = tl.tether_wrench_on_body (tested equal), inlined for speed
        TT = np.concatenate([Fb, _cross(r_T, Fb)])
    dx[L.pos] = R @ nu[:3]
    dx[L.quat] = _quat_dot(qt, nu[3:])
    dx[L.nu] = a[:6]
    dx[L.thr] = ht.motor_dot
    dx[L.q] = qd
    dx[L.qd] = a[6:]
    if di is not None:
        dx[L.cur] = di
    if dteth is not None:
        dx[L.tether] = dteth
    return Evaluation(dx, a[:6], a[6:], T_J, T_F, stuck, lock_w, ht.f, TT,
                      np.zeros(3) if F_world is None else F_world, voltage)


# --------------------------------------------------------------------------- integration
@dataclass
class SimulationResult:
    """Time series of a run.

    Attributes
    ----------
    t : ndarray (n,)
    x : ndarray (n, size)
        States.
    layout : StateLayout
    n_rhs : int
        Right-hand-side evaluations of the hull-platform part.
    n_tether_steps : int
        Tether sub-steps (multirate).
    complete : bool
        False if stopped early.
    n_events : int
        Stick-band entries located as events (adaptive mode).
    run : seamanip.sim.loop.Run or None
        The run loop's result (inputs, controller logs, saturation times).
    """

    t: Array
    x: Array
    layout: StateLayout
    n_rhs: int = 0
    n_tether_steps: int = 0
    complete: bool = True
    n_events: int = 0
    run: Any = None


def simulate(
    system: ROVSystem,
    x0: ArrayLike,
    commands: Commands,
    t_end: float,
    *,
    dt_out: float = 0.05,
    method: Literal["adaptive", "multirate"] = "adaptive",
    rk_method: str = "DOP853",
    rtol: float = 1e-8,
    atol: float = 1e-10,
    max_step: float = 0.05,
    macro_step: float = 0.01,
    tether_courant: float = 1.0,
    progress: Callable[[float, str], None] | None = None,
    should_stop: Callable[[], bool] | None = None,
    implementation: Literal["fast", "reference"] = "fast",
    winch_subcycle: bool = False,
    controllers: Sequence[Any] = (),
    sensors: Sequence[Any] = (),
    on_checkpoint: Callable[[Any], None] | None = None,
) -> SimulationResult:
    """Integrate the system from ``x0`` over ``[0, t_end]``.

    Parameters
    ----------
    system : ROVSystem
    x0 : array_like
        Initial state (:func:`initial_state`).
    commands : Commands
    t_end : float
        Duration [s], > 0.
    dt_out : float
        Output sampling [s] (a multiple of ``macro_step`` in multirate mode).
    method : {"adaptive", "multirate"}
        See the module docstring.
    rk_method : str
        scipy method for ``"adaptive"`` (``"DOP853"``, ``"RK45"``, ...).
    rtol, atol : float
        Error tolerances (adaptive).
    max_step : float
        Largest adaptive step [s] (bounds steps across the stick-slip switches).
    macro_step : float
        Macro step ``H`` = controller sampling period [s] (multirate).
    tether_courant : float
        Tether sub-step as a multiple of stable RK4 step
        (:func:`seamanip.tether.integrate.auto_dt`, ``0.9 * 2.6 / omega_n``); <= 1.
    progress, should_stop : callable, optional
        Progress report ``(fraction, message)`` and stop request.
    implementation : {"fast", "reference"}
        Multirate only: ``"fast"`` runs the compiled block kernels
        (:mod:`seamanip.vehicles.coupled_kernels`), ``"reference"`` :func:`evaluate` and
        the blocks' numpy functions; the same scheme, equal to rounding (tested).
    controllers, sensors : sequence
        Controllers and sensors in the loop (:func:`seamanip.sim.loop.simulate`); without a
        servo (``system.controller is None``) a controller must write ``V_joint``.
    on_checkpoint : callable, optional
        Called with the run so far (:class:`seamanip.sim.loop.Run`) every couple of seconds.
    winch_subcycle : bool
        Multirate, fast implementation only: integrate the winch (its drum mode,
        |lambda| ~ 230 1/s for default winch, is the stiffest of case 2 and bounds
        the macro step to ``2.78 / 230 = 12 ms``) together with the tether in its RK4
        sub-cycle, driven by the tether's top tension at every stage, instead of in the
        macro step. Removes that bound (the thrusters' ~150 1/s then give ``H <= 18 ms``).

    Returns
    -------
    SimulationResult
    """
    if not (np.isfinite(t_end) and t_end > 0):
        raise ValueError(f"simulate: t_end = {t_end!r}; allowed: finite and > 0 s")
    if method not in ("adaptive", "multirate"):
        raise ValueError(f"simulate: method = {method!r}; allowed 'adaptive' or 'multirate'")
    from seamanip.sim.loop import simulate as run_loop
    from seamanip.systems.rov_plant import RovPlant

    plant = RovPlant(system, commands.q_ref, np.asarray(commands.u_pmp(0.0), float),
                     implementation=implementation, winch_subcycle=winch_subcycle,
                     tether_courant=tether_courant, x_ref=x0)
    x0 = np.asarray(x0, float)
    if x0.shape != (system.layout.size,):
        raise ValueError(f"simulate: x0 must have shape ({system.layout.size},), got "
                         f"{x0.shape}")
    n_out = int(round(t_end / dt_out))
    T = n_out * dt_out
    if method == "adaptive":
        run = run_loop(plant, x0, T, dt_out=dt_out, method="adaptive", rk_method=rk_method,
                       rtol=rtol, atol=atol, max_step=max_step, controllers=controllers,
                       sensors=sensors, progress=progress, should_stop=should_stop,
                       on_checkpoint=on_checkpoint, record_outputs=False)
    else:
        run = run_loop(plant, x0, T, dt_out=dt_out, method="fixed", step=macro_step,
                       controllers=controllers, sensors=sensors, progress=progress,
                       should_stop=should_stop, on_checkpoint=on_checkpoint,
                       record_outputs=False)
    return SimulationResult(run.t, run.x, system.layout, run.n_rhs,
                            int(run.info.get("tether_substeps", 0)), run.complete,
                            run.n_events, run)

def _point_kinematics(system: ROVSystem, x: Array, dx: Array, L: StateLayout
                      ) -> tuple[Array, Array, Array]:
    R = fr.quat_to_matrix(x[L.quat])
    nu, nud = x[L.nu], dx[L.nu]
    r = system.hull.rov.tether_point
    w, v = nu[3:], nu[:3]
    vp = v + _cross(w, r)
    p = x[L.pos] + R @ r
    vw = R @ vp
    aw = R @ (nud[:3] + _cross(nud[3:], r) + _cross(w, vp))
    return p, vw, aw


def subcycle_tether(
    model: tl.TetherModel, y: Array, bc: Callable[[float], tl.TetherInputs], h: float,
    m_sub: int, end_mass: Array,
) -> tuple[Array, tuple[Array, Array, float], tuple[Array, Array, float]]:
    """Advance the tether over one macro step ``H = m_sub * h`` by ``m_sub`` RK4 sub-steps.

    The multirate coupling of the reference path (and of
    :mod:`seamanip.control.stabilise`): the tether's running end follows the vehicle's
    attachment point extrapolated over the macro step (``bc(s)`` gives the tether inputs at
    sub-time ``s`` in ``[0, H]``), and the end loads at ``H/2`` and ``H`` feed the vehicle's
    RK4 stages 2-3 and 4.

    Parameters
    ----------
    model : TetherModel
        The tether.
    y : ndarray
        Tether state at the start of the macro step (free nodes, :func:`tl.pack_state`).
    bc : callable
        ``bc(s) -> TetherInputs``: end motion, free length and current at sub-time ``s`` [s].
    h : float
        Sub-step [s].
    m_sub : int
        Number of sub-steps (even, so that ``H/2`` is a sub-step boundary).
    end_mass : ndarray, shape (3, 3)
        End-node mass matrix [kg] passed through to the vehicle (held over the step).

    Returns
    -------
    y_new : ndarray
        Tether state at the end of the macro step.
    loads_half, loads_end : tuple
        ``(bottom_force [N], end_mass [kg], top_tension [N])`` at ``H/2`` and ``H``.
    """
    yy = y
    loads_half = None
    for j in range(m_sub):
        s0 = j * h
        bcs = [bc(s) for s in (s0, s0 + 0.5 * h, s0 + h)]
        c1 = tl.rhs(model, yy, bcs[0])
        c2 = tl.rhs(model, yy + 0.5 * h * c1, bcs[1])
        c3 = tl.rhs(model, yy + 0.5 * h * c2, bcs[1])
        c4 = tl.rhs(model, yy + h * c3, bcs[2])
        yy = yy + h / 6.0 * (c1 + 2.0 * c2 + 2.0 * c3 + c4)
        if j + 1 == m_sub // 2:
            e_h = tl.end_loads(model, yy, bcs[2])
            loads_half = (e_h.bottom_force, end_mass, e_h.top_tension)
    e_e = tl.end_loads(model, yy, bcs[2])
    loads_end = (e_e.bottom_force, end_mass, e_e.top_tension)
    return yy, loads_half, loads_end


# split by concern: outputs and paper 000's catalogue live in their own modules; their names
# stay reachable from here (resolved on first use: PEP 562)
_MOVED = {
    "decompose": "rov_outputs", "paper000_outputs": "rov_outputs",
    "total_momentum_world": "rov_outputs",
    "paper000_commands": "rov_catalogue", "paper000_system": "rov_catalogue",
    "paper000_vehicle_with_rmp": "rov_catalogue",
}


def __getattr__(name: str) -> Any:
    """Names moved to :mod:`.rov_outputs` and :mod:`.rov_catalogue`."""
    if name in _MOVED:
        import importlib

        return getattr(importlib.import_module(f"seamanip.systems.{_MOVED[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
