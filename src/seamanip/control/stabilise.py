"""Camera stabilisation on paper 000's rotary platform (RMP), and a tether-aware scheduler.

Issue 8, "camera stabilisation: the rotary platform holds the camera's world attitude (or
points it at a world target) while the hull pitches, rolls and yaws under tether
disturbance — the reason the platform exists" (paper 000: the RMP "changes and maintains
the position and spatial orientation of the TE by rotating it relative to the PMP").

Control law (:class:`CameraStabiliser`, one discrete controller, joint voltages out)
---------------------------------------------------------------------------------
With the measured hull attitude ``R_h`` (IMU) and body rate ``w_h`` (gyro), the encoder
angles ``q`` and rates ``qd``:

1. **Target.** Hold: ``R_d`` = the camera's world attitude at the first sample (or a given
   one). Point: ``R_d`` = :func:`look_at_rotation` of the line of sight to a world point
   (optical axis X on the line, camera Y as close to world up as possible).
2. **Inverse kinematics** of the 3-joint platform for ``R_te(q_d) = R_h^T R_d``: Newton
   iterations on the rotation-vector error with the angular Jacobian of the chain (the chain's
   :func:`~seamanip.kinematics.chain.jacobian`), warm-started from the previous solution
   (:func:`platform_ik`). Joint 1 turns about the hull's vertical, joint 2 about its roll
   axis, joint 3 about its trim axis (a yaw-roll-pitch gimbal; singular at ``q_2 = +-90 deg``,
   far outside the hull's motions).
3. **Feed-forward** of the measured hull rotation: the joint rates that cancel it,
   ``J_w(q_d) qd_d = R_h^T w_d - w_h`` (``w_d = 0`` when holding), and the static joint
   torques: platform gravity at the measured attitude (RNEA, the paper's ``T_G``) plus
   the viscous and Coulomb joint friction at ``qd_d`` (the paper's ``T_F``, the law of
   :mod:`seamanip.systems.rmp`). Torque to volts through the quasi-static drive,
   ``V = R tau / (N k) + k N qd_d``.
4. **Joint PD** in volts on ``q_d - q`` and ``qd_d - qd``, clipped to the drive's bus
   voltage by the plant.

The locked-platform baseline is the same controller with ``lock=True``: the servo holds
``q = q_lock`` (the camera then moves with the hull).

Running it on the tethered vehicle (:func:`simulate_rov_system`)
----------------------------------------------------------------
No loop of its own: the platform's servo is removed from the assembled system (its joints
then take the input ``V_joint``) and the one run loop (:func:`seamanip.sim.loop.simulate`)
runs the stabiliser and any other controllers at their rates on the system's multirate macro
step (:class:`seamanip.systems.rov_plant.RovPlant`), with sensors from
:mod:`seamanip.control.sensors`.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seamanip import frames as fr
from seamanip.control.sensors import Sensor
from seamanip.dynamics.rnea import rnea
from seamanip.kinematics.chain import forward_kinematics, jacobian

Array = NDArray[np.float64]

__all__ = [
    "rotation_error",
    "look_at_rotation",
    "platform_ik",
    "CameraStabiliser",
    "rov_system_outputs",
    "simulate_rov_system",
    "RovSystemRun",
]


@functools.cache
def _kernels() -> Any:
    """:mod:`seamanip.control.kernels` (numba), imported with the first fast controller."""
    from seamanip.control import kernels

    return kernels


def rotation_error(R_a: ArrayLike, R_b: ArrayLike) -> Array:
    """Rotation vector ``log(R_a R_b^T)`` (axis * angle, in the frame of ``R_a``'s rows).

    Parameters
    ----------
    R_a, R_b : array_like (..., 3, 3)

    Returns
    -------
    ndarray (..., 3)
        Small-angle: ``R_a ~ (I + skew(e)) R_b``. Angle = norm, in [0, pi].
    """
    R = np.einsum("...ij,...kj->...ik", np.asarray(R_a, float), np.asarray(R_b, float))
    c = (np.trace(R, axis1=-2, axis2=-1) - 1.0) / 2.0
    v = fr.unskew(R)  # sin(angle) * axis
    s = np.linalg.norm(v, axis=-1)
    ang = np.arctan2(s, c)  # accurate for small angles too (arccos(c) is not)
    with np.errstate(invalid="ignore", divide="ignore"):
        k = np.where(s > 1e-300, ang / np.where(s > 1e-300, s, 1.0), 1.0)
    out = v * k[..., None]
    # near pi the skew part vanishes: axis from the symmetric part
    near_pi = (c < -0.999999) & (ang > 3.0)
    if np.any(near_pi):
        S = 0.5 * (R + np.swapaxes(R, -1, -2))  # = c I + (1 - c) a a^T
        for idx in zip(*np.nonzero(np.atleast_1d(near_pi)), strict=False):
            Ri = S[idx] if S.ndim > 2 else S
            ci = c[idx] if np.ndim(c) else float(c)
            A = (Ri - ci * np.eye(3)) / (1.0 - ci)  # a a^T
            j = int(np.argmax(np.diag(A)))
            ax = A[j] / np.sqrt(A[j, j])
            ax /= np.linalg.norm(ax)
            vi = v[idx] if v.ndim > 1 else v
            if ax @ vi < 0:
                ax = -ax
            if out.ndim > 1:
                out[idx] = ax * ang[idx]
            else:
                out = ax * float(ang)
    return out


def look_at_rotation(p_cam: ArrayLike, target: ArrayLike,
                     up: ArrayLike = (0.0, 0.0, -1.0)) -> Array:
    """Camera attitude (paper-000 camera axes: X optical, Y up) looking at a world point.

    Parameters
    ----------
    p_cam, target : array_like (3,)
        Camera position and target, NED [m].
    up : array_like (3,)
        World "up" (NED: -z).

    Returns
    -------
    ndarray (3, 3)
        Columns = camera X (to the target), Y (up, orthogonalised), Z = X x Y, in NED.

    Raises
    ------
    ValueError
        If the target coincides with the camera or lies straight up/down.
    """
    d = np.asarray(target, float) - np.asarray(p_cam, float)
    n = np.linalg.norm(d)
    if n < 1e-9:
        raise ValueError("look_at_rotation: target coincides with the camera position.")
    x = d / n
    u = np.asarray(up, float)
    y = u - (u @ x) * x
    ny = np.linalg.norm(y)
    if ny < 1e-9:
        raise ValueError("look_at_rotation: line of sight parallel to 'up'; roll undefined.")
    y /= ny
    return np.column_stack([x, y, np.cross(x, y)])


def platform_ik(chain: Any, R_target: ArrayLike, q0: ArrayLike, *, iters: int = 20,
                tol: float = 1e-12) -> tuple[Array, bool]:
    """Joint angles whose tool orientation (hull axes) is ``R_target``.

    Newton on ``e = log(R_target R_te(q)^T)`` with ``dq = J_w(q)^-1 e`` (``J_w``: angular
    rows of the chain's geometric Jacobian, base axes); damped (``J^T (J J^T + mu I)^-1``,
    ``mu = 1e-9``) near a singularity.

    Parameters
    ----------
    chain : Chain
        A 3-joint chain whose tool orientation spans SO(3) (paper 000's RMP).
    R_target : array_like (3, 3)
    q0 : array_like (3,)
        Start (the previous solution: continuity across samples).
    iters : int
    tol : float
        Convergence on ``|e|`` [rad].

    Returns
    -------
    q : ndarray (3,)
    converged : bool
    """
    q = np.array(q0, dtype=float)
    Rt = np.asarray(R_target, float)
    for _ in range(iters):
        R = forward_kinematics(chain, q).tool[:3, :3]
        e = rotation_error(Rt, R)
        if np.linalg.norm(e) < tol:
            return q, True
        Jw = jacobian(chain, q, frame="tool")[3:]
        dq = Jw.T @ np.linalg.solve(Jw @ Jw.T + 1e-9 * np.eye(3), e)
        q = q + dq
    R = forward_kinematics(chain, q).tool[:3, :3]
    return q, bool(np.linalg.norm(rotation_error(Rt, R)) < max(tol, 1e-9))


@dataclass
class CameraStabiliser:
    """Joint-voltage controller holding the camera's world attitude (see module docstring).

    Reads ``hull_quat`` (4), ``hull_rate`` (3, body), ``q`` (3), ``qd`` (3) and, in
    pointing mode, ``camera_position`` (3, NED); writes ``V_joint`` and the internal
    signals ``q_d`` and ``qd_d``.

    Parameters
    ----------
    system : seamanip.systems.rov_system.ROVSystem
        For the chain, the drives and gravity (the model the feed-forward uses).
    rate_hz : float
    kp : float
        [V/rad].
    kd : float
        [V s/rad].
    mode : {"hold", "point"}
    target_rotation : array_like (3, 3), optional
        World attitude to hold (default: the first measured one).
    target_point : array_like (3,), optional
        World point to look at (mode "point").
    rate_feedforward, torque_feedforward : bool
    lock : bool
        Hold ``q = q_lock`` instead (the locked-platform baseline).
    q_lock : array_like (3,)
    name : str
    implementation : {"fast", "reference"}
        ``"fast"`` (default): the whole sample in one compiled call
        (:func:`seamanip.control.kernels.stabiliser_step`, loaded when the controller is
        built, so never inside a timed run; equal to the reference to ~1e-12,
        ``tests/control/test_stabiliser_kernel.py``); ``"reference"``: the numpy code of
        this module (:func:`platform_ik`, :func:`~seamanip.kinematics.chain.jacobian`,
        :func:`~seamanip.dynamics.rnea.rnea`). Measured per sample on paper 000's platform:
        ~3.3 ms (reference) against ~0.01 ms (``benchmarks/bench_stabiliser.py``). The fast
        path needs a 3-joint platform; a sample it cannot compute (non-finite
        ``hull_quat`` or ``q``, a target on the camera or straight above it, a singular
        Jacobian) goes through the reference code, which raises or returns NaN as before.
    """

    system: Any
    rate_hz: float = 50.0
    kp: float = 300.0
    kd: float = 2.0
    mode: str = "hold"
    target_rotation: ArrayLike | None = None
    target_point: ArrayLike | None = None
    rate_feedforward: bool = True
    torque_feedforward: bool = True
    lock: bool = False
    q_lock: ArrayLike = (0.0, 0.0, 0.0)
    name: str = "stabiliser"
    implementation: str = "fast"
    _Rd: Array | None = field(default=None, init=False, repr=False)
    _qd_prev: Array | None = field(default=None, init=False, repr=False)
    n_ik_failures: int = field(default=0, init=False)

    def __post_init__(self) -> None:
        if self.mode not in ("hold", "point"):
            raise ValueError(f"CameraStabiliser: mode = {self.mode!r}; allowed 'hold' or "
                             "'point'.")
        if self.mode == "point" and self.target_point is None:
            raise ValueError("CameraStabiliser: mode 'point' needs target_point (NED, m).")
        if self.implementation not in ("fast", "reference"):
            raise ValueError(f"CameraStabiliser: implementation = {self.implementation!r}; "
                             "allowed 'fast' or 'reference'.")
        d = self.system.rmp.drives
        if self.implementation == "fast":
            self._init_fast()
        self._N = np.array([x.gear_ratio for x in d])
        self._k = np.array([x.motor.k for x in d])
        self._R = np.array([x.motor.R for x in d])
        self._b = np.array([x.friction.b for x in d])
        self._tc = np.array([x.friction.tau_c for x in d])
        self._vs = np.array([x.friction.v_stribeck for x in d])

    def _init_fast(self) -> None:
        from seamanip.dynamics.kernels import pack_chain

        ck = _kernels()

        chain = self.system.rmp.chain
        n = chain.n
        if n != 3:
            raise ValueError(f"CameraStabiliser: implementation 'fast' needs a 3-joint "
                             f"platform; the chain {chain.name!r} has {n} joints (use "
                             "'reference').")
        self._cp = pack_chain(chain)
        self._Rtool = np.ascontiguousarray(np.asarray(chain.tool, float)[:3, :3])
        self._dp = ck.pack_drives(self.system.rmp.drives)
        self._pack_params()
        self._st = ck.new_state(n)
        self._m = np.zeros(ck.measurement_size(n))
        self._slices = (slice(0, 4), slice(4, 7), slice(7, 7 + n), slice(7 + n, 7 + 2 * n),
                        slice(7 + 2 * n, 10 + 2 * n))
        ck.ensure_loaded(self._cp)

    def _pack_params(self) -> None:
        """Gains, modes and targets for the kernel (at construction and at every reset)."""
        self._par = _kernels().pack_params(
            self.system.rmp.chain.n, float(self.kp), float(self.kd), float(self.system.gravity),
            self.mode == "point", bool(self.lock), bool(self.rate_feedforward),
            bool(self.torque_feedforward), self.target_point, self.q_lock)
        self._reads_camera = self.mode == "point" and not self.lock

    def reset(self) -> None:
        """Forget the captured target and the IK warm start."""
        self._Rd = None if self.target_rotation is None else np.asarray(self.target_rotation,
                                                                          float)
        self._qd_prev = None
        self.n_ik_failures = 0
        if self.implementation == "fast":
            self._pack_params()  # gains changed since construction take effect, as in the reference
            self._st = _kernels().new_state(self.system.rmp.chain.n, self._Rd)

    def _step_fast(self, m: Mapping[str, Array]) -> dict[str, Array]:
        ck = _kernels()
        buf = self._m
        s_quat, s_rate, s_q, s_qd, s_cam = self._slices
        buf[s_quat] = m["hull_quat"]
        buf[s_rate] = m["hull_rate"]
        buf[s_q] = m["q"]
        buf[s_qd] = m["qd"]
        if self._reads_camera:
            buf[s_cam] = m["camera_position"]
        out = np.empty((3, 3))
        code = ck.stabiliser_step(self._cp, self._Rtool, self._dp, self._par, self._st, buf,
                                  out)
        if code < 0:  # an error or a non-finite reading: the reference decides
            return self._reference_sample(m)
        self.n_ik_failures += code == ck.IK_FAILED
        return {"V_joint": out[0], "q_d": out[1], "qd_d": out[2]}

    def _reference_sample(self, m: Mapping[str, Array]) -> dict[str, Array]:
        """The reference code on the fast path's state (its errors, its NaNs)."""
        ck, st, n = _kernels(), self._st, self.system.rmp.chain.n
        self._Rd = st[ck.S_RD:ck.S_RD + 9].reshape(3, 3).copy() if st[ck.S_HAVE_RD] else None
        self._qd_prev = st[ck.S_Q:ck.S_Q + n].copy() if st[ck.S_HAVE_Q] else None
        try:
            return self._step_reference(m)
        finally:
            st[ck.S_HAVE_RD] = float(self._Rd is not None)
            if self._Rd is not None:
                st[ck.S_RD:ck.S_RD + 9] = np.asarray(self._Rd, float).ravel()
            st[ck.S_HAVE_Q] = float(self._qd_prev is not None)
            if self._qd_prev is not None:
                st[ck.S_Q:ck.S_Q + n] = self._qd_prev

    def step(self, t: float, m: Mapping[str, Array]) -> dict[str, Array]:
        """One sample.

        Parameters
        ----------
        t : float
            Sampling instant [s].
        m : mapping
            Measurements: ``hull_quat`` (4,), ``hull_rate`` (3,) body [rad/s], ``q``, ``qd`` (3,)
            joint angles/rates, and ``camera_position`` (3,) NED [m] in ``point`` mode.

        Returns
        -------
        dict
            ``V_joint`` (3,) joint motor voltages [V]; ``q_d``, ``qd_d`` (3,) demanded joint angles
            and rates.
        """
        if self.implementation == "fast":
            return self._step_fast(m)
        return self._step_reference(m)

    def _step_reference(self, m: Mapping[str, Array]) -> dict[str, Array]:
        chain = self.system.rmp.chain
        R_h = fr.quat_to_matrix(fr.quat_normalize(np.asarray(m["hull_quat"], float)))
        w_h = np.asarray(m["hull_rate"], float)
        q = np.asarray(m["q"], float)
        qd = np.asarray(m["qd"], float)
        if self.lock:
            q_d = np.asarray(self.q_lock, float)
            qd_d = np.zeros(3)
        else:
            if self.mode == "point":
                self._Rd = look_at_rotation(np.asarray(m["camera_position"], float),
                                            self.target_point)
            elif self._Rd is None:
                self._Rd = R_h @ forward_kinematics(chain, q).tool[:3, :3]
            q0 = q if self._qd_prev is None else self._qd_prev
            q_d, ok = platform_ik(chain, R_h.T @ self._Rd, q0)
            self.n_ik_failures += int(not ok)
            self._qd_prev = q_d
            qd_d = np.zeros(3)
            if self.rate_feedforward:
                Jw = jacobian(chain, q_d, frame="tool")[3:]
                qd_d = np.linalg.solve(Jw, -w_h)
        V = self.kp * (q_d - q) + self.kd * (qd_d - qd)
        if self.torque_feedforward:
            g = self.system.gravity
            tau = np.zeros(3)
            if g:
                tau = rnea(chain, q, None, None, gravity=np.array([0.0, 0.0, g]),
                           base_rotation=R_h).tau
            tau = tau + self._b * qd_d + self._tc * np.tanh(qd_d / self._vs)
            V = V + self._R * tau / (self._N * self._k) + self._k * self._N * qd_d
        return {"V_joint": V, "q_d": q_d, "qd_d": qd_d}


# --------------------------------------------------------------------------- plant side
def rov_system_outputs(system: Any, x: ArrayLike) -> dict[str, Array]:
    """True signals of the assembled system at state ``x`` (what sensors can measure).

    The signals of :func:`seamanip.systems.rov_plant.rov_outputs` (kept here under its
    former name).

    Parameters
    ----------
    system : ROVSystem
        The assembled hull + platform (+ tether) system.
    x : array_like
        Its state vector (layout ``system.layout``).

    Returns
    -------
    dict
        ``hull_quat, hull_rpy (= "rpy"), hull_rate (body), position_ned, q, qd,
        camera_quat, camera_rpy``, ``camera_position`` (NED).
    """
    from seamanip.systems.rov_plant import rov_outputs

    return rov_outputs(system, x)


@dataclass
class RovSystemRun:
    """Output of :func:`simulate_rov_system`.

    Attributes
    ----------
    t : ndarray (n,)
    x : ndarray (n, size)
    commands : dict of name -> ndarray (n, ...)
        Held commands and internal signals at the output times (``V_joint``, ``u``, ...).
    outputs : dict of name -> ndarray (n, ...)
        :func:`rov_system_outputs` at the output times.
    logs : dict
        Per controller: tick times.
    complete : bool
    n_rhs, n_tether_steps : int
    saturation_s : dict
        Simulated time each input limit was active [s].
    """

    t: Array
    x: Array
    commands: dict[str, Array]
    outputs: dict[str, Array]
    logs: dict[str, Array]
    complete: bool
    n_rhs: int
    n_tether_steps: int
    saturation_s: dict[str, float] = field(default_factory=dict)


def voltage_driven(system: Any, x0: ArrayLike | None = None) -> tuple[Any, Array | None]:
    """The same system without the platform servo (joints driven by ``V_joint``).

    Parameters
    ----------
    system : ROVSystem
        The assembled system (with or without a servo).
    x0 : array_like, optional
        A state of ``system``; returned without the servo's integrator entries.

    Returns
    -------
    system : ROVSystem
        ``controller=None``.
    x0 : ndarray or None
    """
    import dataclasses

    if system.controller is None:
        return system, None if x0 is None else np.asarray(x0, float)
    bare = dataclasses.replace(system, controller=None)
    if x0 is None:
        return bare, None
    x0 = np.asarray(x0, float)
    ie = system.layout.ie
    return bare, np.concatenate([x0[:ie.start], x0[ie.stop:]])


def simulate_rov_system(
    system: Any,
    x0: ArrayLike,
    controllers: Sequence[Any],
    t_end: float,
    sensors: Sequence[Sensor] = (),
    *,
    u0: ArrayLike | None = None,
    macro_step: float = 0.01,
    dt_out: float = 0.1,
    tether_courant: float = 1.0,
    seed: int | None = 0,
    progress: Callable[[float, str], None] | None = None,
    should_stop: Callable[[], bool] | None = None,
    on_checkpoint: Callable[[RovSystemRun], None] | None = None,
    checkpoint_every_s: float = 2.0,
) -> RovSystemRun:
    """Discrete controllers on the hull + platform (+ tether) system, fixed macro step.

    The platform's servo is taken out (:func:`voltage_driven`) and the run goes through
    the one run loop (:func:`seamanip.sim.loop.simulate`) with the system as
    :class:`seamanip.systems.rov_plant.RovPlant`: its multirate macro step, the
    controllers at their rates (zero-order hold), the sensors, checkpoints and stop
    requests.

    Parameters
    ----------
    system : ROVSystem
    x0 : array_like
        Initial state of ``system``.
    controllers : sequence of Controller
        They write ``V_joint`` (3, joint volts) and/or ``u`` (thruster signals); both are
        clipped to the drives' limits (``+-V_supply``, ``[-1, 1]``) and the time at a limit
        is reported. Rates must be integer fractions of ``1 / macro_step``.
    t_end : float
        [s].
    sensors : sequence of Sensor
        On the signals of :func:`rov_system_outputs`.
    u0 : array_like, optional
        Initial thruster signals (default zero).
    macro_step : float
        Macro step = the base tick [s] (at most the plant's ``max_stable_step()``).
    dt_out : float
        Output spacing (a multiple of ``macro_step``) [s].
    tether_courant : float
        Tether sub-step as a fraction of its stable RK4 step.
    seed : int or None
        Sensor noise seed.
    progress, should_stop : callable, optional
        Hooks of the run loop.
    on_checkpoint : callable, optional
        ``on_checkpoint(run_so_far)`` with a :class:`RovSystemRun` of the samples so far
        (``complete = False``), at most every ``checkpoint_every_s`` of wall time.
    checkpoint_every_s : float
        Wall time between two checkpoints [s].

    Returns
    -------
    RovSystemRun

    Raises
    ------
    seamanip.sim.loop.StepTooLargeError
        ``macro_step`` above the plant's stable step.
    seamanip.sim.loop.SimulationDivergedError
        A blow-up; its ``partial`` is a :class:`RovSystemRun` of the samples before.
    """
    from seamanip.sim.loop import SimulationDivergedError, simulate
    from seamanip.systems.rov_plant import RovPlant

    if getattr(system, "winch", None) is not None:
        raise ValueError("simulate_rov_system: systems with a winch are not supported "
                         "(fixed free length only); use winch=False.")
    bare, x = voltage_driven(system, x0)
    plant = RovPlant(bare, None, u0, tether_courant=tether_courant, x_ref=x)

    def converted(run: Any) -> RovSystemRun:
        if system.controller is not None:  # back to the caller's layout (servo integrator 0)
            ie = system.layout.ie
            xs = np.zeros((run.x.shape[0], system.layout.size))
            if run.x.size:
                xs[:, :ie.start] = run.x[:, :ie.start]
                xs[:, ie.stop:] = run.x[:, ie.start:]
        else:
            xs = run.x
        return RovSystemRun(run.t, xs, dict(run.inputs), dict(run.outputs),
                            {k: lg.t for k, lg in run.logs.items()}, run.complete, run.n_rhs,
                            int(run.info.get("tether_substeps", 0)), dict(run.saturation_s))

    cp = None if on_checkpoint is None else (lambda r: on_checkpoint(converted(r)))
    try:
        run = simulate(plant, x, t_end, dt_out=dt_out, method="fixed", step=macro_step,
                       controllers=controllers, sensors=sensors, seed=seed, progress=progress,
                       should_stop=should_stop, on_checkpoint=cp,
                       checkpoint_every_s=checkpoint_every_s)
    except SimulationDivergedError as e:
        if e.partial is not None:
            e.partial = converted(e.partial)
        raise
    return converted(run)
