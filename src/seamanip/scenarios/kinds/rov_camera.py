"""Scenario kind ``rov_camera``: paper 000's ROV with its camera platform (its Fig. 2, cases 1-2).

Runs :mod:`seamanip.systems.rov_system` (hull + RMP + camera, optionally the tether) with the
paper's commands ``q = [(pi/6) sin(0.5 t), 0, 0]`` and ``u_PMP = [0.2, -0.2, 0]`` and
returns the paper's output set (``P_PMP, P_TE, H_PMP, H_TE, Omega_PMP, Omega_TE, q_RMP,
qd_RMP, V_PMP``) in its frames (Y up; roll theta, course phi, trim psi), the RMP-law terms
(``T_J, T_F, T_C, T_G, T_BE``), the platform's wrench on the hull ``T_RMP``, the lock's
constraint wrench and the tether tension, with figures equivalent to the paper's Fig. 4
(TE Euler angles; TE coordinates) and Fig. 6 (PMP and TE attitude and position).

Files: ``scenarios/rov_camera_pan.toml`` (case 1: no disturbances, hull roll and trim
locked) and ``scenarios/rov_camera_pan_tether.toml`` (case 2: the 100 m tether from a fixed
surface point disturbs the free hull).
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import model_validator

from seamanip.scenarios.base import RunContext, RunResult, ScenarioModel
from seamanip.scenarios.schema import (
    AbsoluteTolerance,
    Duration,
    FiniteFloat,
    NonNegativeFloat,
    PositiveFloat,
    PositiveInt,
    RelativeTolerance,
    TimeStep,
    param,
    scenario_error,
)
from seamanip.scenarios.vocabulary import (
    THRUSTER_SIGNALS_PAPER000,
    Outputs,
    Renamed,
    check_thruster_signals,
)
from seamanip.sim.results import time_series_dataset

_DOF = ("surge", "sway", "heave", "roll", "pitch", "yaw")

#: Keys of earlier versions: an error naming the new key
#: (:mod:`seamanip.scenarios.vocabulary`).
RENAMED = {
    "vehicle.rho_kg_m3": Renamed("environment.rho_kg_m3"),
    "initial.heading_deg": Renamed("initial.rpy_deg", "[0.0, 0.0, heading_deg]",
                                   lambda h: [0.0, 0.0, h]),
    "simulation.output_dt_s": Renamed("outputs.dt_s"),
    "simulation.macro_step_s": Renamed("simulation.step_s"),
    "commands.u_pmp": Renamed("control.thruster_signals"),
}


class Environment(ScenarioModel):
    """The water."""

    rho_kg_m3: PositiveFloat = param(1025.0, unit="kg m-3", description="water density")


class Vehicle(ScenarioModel):
    """Paper 000's vehicle (hull re-balanced for the platform)."""

    neutral: bool = param(True, description="total mass = rho V (else hull = 120 kg - RMP)")
    level: bool = param(True, description="hull CG placed so the vehicle floats level")
    locked_dofs: tuple[Literal["surge", "sway", "heave", "roll", "pitch", "yaw"], ...] = param(
        ("roll", "pitch"), description="hull DOFs held at zero (FRD body velocity components); "
        "paper case 1: roll and trim (pitch)")


class Platform(ScenarioModel):
    """Joint drives and controller of the RMP."""

    gear_ratio: PositiveFloat = param(200.0, unit="1", description="joint gear ratio N")
    friction: bool = param(True, description="joint stick-slip friction on")
    kp_V_rad: NonNegativeFloat = param(300.0, unit="V rad-1", description="PID proportional")
    ki_V_rad_s: NonNegativeFloat = param(600.0, unit="V rad-1 s-1", description="PID integral")
    kd_V_s_rad: NonNegativeFloat = param(0.0, unit="V s rad-1", description="PID derivative")
    feedforward: bool = param(True, description="computed-torque feed-forward of the model")


class Commands(ScenarioModel):
    """The paper's joint commands (its thruster signals: ``[control]``)."""

    q_amplitude_rad: tuple[FiniteFloat, FiniteFloat, FiniteFloat] = param(
        (np.pi / 6, 0.0, 0.0), unit="rad", description="joint sine amplitudes")
    q_omega_rad_s: tuple[NonNegativeFloat, NonNegativeFloat, NonNegativeFloat] = param(
        (0.5, 0.0, 0.0), unit="rad s-1", description="joint sine frequencies")


class Control(ScenarioModel):
    """The thruster signals, held constant (paper 000's ``u_PMP``)."""

    thruster_signals: tuple[FiniteFloat, FiniteFloat, FiniteFloat] = param(
        (0.2, -0.2, 0.0), unit="1", description=THRUSTER_SIGNALS_PAPER000)

    @model_validator(mode="after")
    def _range(self) -> Control:
        check_thruster_signals(self.thruster_signals, field="thruster_signals")
        return self


class Tether(ScenarioModel):
    """Paper 000's tether (lumped-mass line, default umbilical properties)."""

    enabled: bool = param(False, description="include the tether")
    segments: PositiveInt = param(20, unit="1", description="number of segments", ge=2)
    length_m: PositiveFloat = param(100.0, unit="m", description="free length (paper: 100 m)")
    top_ned_m: tuple[FiniteFloat, FiniteFloat, FiniteFloat] = param(
        (0.0, 0.0, 0.0), unit="m", description="fixed surface point of the tether, NED")
    winch: bool = param(False, description="winch at the top end (TW block), keeping "
                        "the free length (length mode)")


class Initial(ScenarioModel):
    """Initial state."""

    position_ned_m: tuple[FiniteFloat, FiniteFloat, FiniteFloat] = param(
        (0.0, 0.0, 50.0), unit="m", description="hull origin, NED")
    rpy_deg: tuple[FiniteFloat, FiniteFloat, FiniteFloat] = param(
        (0.0, 0.0, 0.0), unit="deg", description="hull ZYX roll, pitch, yaw (NED/FRD)")


class Simulation(ScenarioModel):
    """Integration."""

    duration_s: Duration = param(60.0, unit="s", description="simulated time")
    method: Literal["adaptive", "multirate"] = param(
        "adaptive", description="adaptive (DOP853, error control) or multirate (fixed "
        "macro step, discrete controller, tether sub-cycled)")
    rtol: RelativeTolerance = param(1e-8, unit="1", description="adaptive: relative tolerance")
    atol: AbsoluteTolerance = param(1e-9, unit="1", description="adaptive: absolute tolerance")
    step_s: TimeStep = param(0.01, unit="s", description="multirate: macro step")
    winch_subcycle: bool = param(
        False, description="multirate: integrate the winch drum with the tether sub-steps "
        "(needed for macro steps above 12 ms with a winch: its drum mode is ~230 1/s)")


class Config(ScenarioModel):
    """Paper 000's ROV with the camera platform (cases 1 and 2)."""

    kind: Literal["rov_camera"] = "rov_camera"
    description: str = ""
    vehicle: Vehicle = Vehicle()
    environment: Environment = Environment()
    platform: Platform = Platform()
    commands: Commands = Commands()
    control: Control = Control()
    tether: Tether = Tether()
    initial: Initial = Initial()
    simulation: Simulation = Simulation()
    outputs: Outputs = Outputs()

    @model_validator(mode="after")
    def _consistent(self) -> Config:
        s = self.simulation
        if s.method == "multirate":
            n = self.outputs.dt_s / s.step_s
            if abs(n - round(n)) > 1e-9 * n:
                raise scenario_error("output step not a multiple of the macro step",
                                     "outputs.dt_s = k * simulation.step_s",
                                     "outputs.dt_s", self.outputs.dt_s)
            bound, what = _step_bound(self)
            if s.step_s > bound * (1 + 1e-12):
                raise scenario_error(f"macro step beyond the RK4 stability of {what}",
                                     f"step_s <= {bound:.4g} s" + (
                                         " (or winch_subcycle = true)"
                                         if "winch" in what and not s.winch_subcycle else ""),
                                     "simulation.step_s", s.step_s)
        if s.winch_subcycle and not (s.method == "multirate" and self.tether.enabled
                                     and self.tether.winch):
            raise scenario_error("winch_subcycle needs the multirate method and a tether "
                                 "with a winch", "false, or method = 'multirate' with "
                                 "tether.enabled = tether.winch = true",
                                 "simulation.winch_subcycle", s.winch_subcycle)
        if self.tether.enabled and s.method == "adaptive" and self.tether.segments > 10:
            raise scenario_error("an adaptive explicit run with a stiff tether takes "
                                 "hours", "method = 'multirate' with the tether",
                                 "simulation.method", s.method)
        return self


def _plant(cfg: Config, system, commands, x0):
    from seamanip.systems.rov_plant import RovPlant

    s = cfg.simulation
    return RovPlant(system, commands.q_ref, commands.u_pmp(0.0),
                    winch_subcycle=s.winch_subcycle, x_ref=x0)


def _step_bound(cfg: Config) -> tuple[float, str]:
    """The plant's stable macro step [s] and the mode that sets it."""
    plant = _plant(cfg, *build(cfg))
    return plant.max_stable_step(), plant.stability_limit()


def build(cfg: Config):
    """The :class:`~seamanip.systems.rov_system.ROVSystem`, commands and initial state.

    Parameters
    ----------
    cfg : Config

    Returns
    -------
    (ROVSystem, Commands, ndarray)
    """
    from seamanip.systems import rov_system as rs
    from seamanip.systems.rmp import paper000_rmp
    from seamanip.tether.lumped_mass import TetherModel
    from seamanip.vehicles import rov as rv

    rmp = paper000_rmp(gear_ratio=cfg.platform.gear_ratio)
    rho = cfg.environment.rho_kg_m3
    veh = rs.paper000_vehicle_with_rmp(rmp, rho, cfg.vehicle.neutral, cfg.vehicle.level)
    locks = tuple(sorted({_DOF.index(d) for d in cfg.vehicle.locked_dofs}))
    hull = rv.RovModel(veh, rv.Environment(rho=rho), locked_dofs=locks)
    tm = None
    if cfg.tether.enabled:
        tm = TetherModel(n_segments=int(cfg.tether.segments), length=cfg.tether.length_m,
                         rho_water=rho)
    p = cfg.platform
    ctrl = rs.JointController(p.kp_V_rad, p.ki_V_rad_s, p.kd_V_s_rad, p.feedforward)
    winch = None
    if tm is not None and cfg.tether.winch:
        from seamanip.actuators.winch import Winch

        winch = Winch()
    system = rs.ROVSystem(hull, rmp, ctrl, tm, np.asarray(cfg.tether.top_ned_m, float),
                          cfg.tether.length_m if tm is not None else None, locks,
                          friction=p.friction, winch=winch)
    c = cfg.commands
    u = np.asarray(cfg.control.thruster_signals, float)
    ref = rs.sine_joint_reference(c.q_amplitude_rad, c.q_omega_rad_s)
    commands = rs.Commands(ref, lambda t: u)
    _, qd0, _ = ref(0.0)
    x0 = rs.initial_state(system, cfg.initial.position_ned_m, np.deg2rad(cfg.initial.rpy_deg),
                          qd=qd0)
    return system, commands, x0


#: Samples per block when deriving the outputs of a long record (:func:`_outputs_blocked`).
BLOCK_SAMPLES = 4096


def _dataset(system, res, out, cfg: Config, extras=None):
    return _dataset_from(system, res, out, cfg.description, lambda t: _ref(cfg, t), extras)


def _outputs_blocked(system, res, commands, block: int = BLOCK_SAMPLES) -> dict:
    """:func:`~seamanip.systems.rov_system.paper000_outputs` of a record, block by block.

    The same values as one call over the whole record (every output of a sample depends on
    that sample only, and the vectorised operations act row by row), written into arrays
    allocated once: the temporaries of the frames, the kinematics and the Jacobians are
    those of ``block`` samples, not of a 3-hour record, and no output is a view of the
    record's states (which may then be freed while the dataset lives on).

    Parameters
    ----------
    system : ROVSystem
    res : SimulationResult
    commands : Commands
    block : int
        Samples per call.

    Returns
    -------
    dict of name -> ndarray (n, ...)
    """
    return _GrowingOutputs(system, commands, res.t.size, block).upto(res)


class _GrowingOutputs:
    """The outputs of a growing record, each sample derived once.

    Rows derived are kept in arrays of the run's final length (allocated once, their
    memory used as they fill). Fed either block by block as the run loop streams its
    samples (:meth:`add`, the loop's ``on_block``: the loop then keeps no states) or from
    a record whose first rows are those already derived (:meth:`upto`, a checkpoint's
    record being a prefix of the next one's); either way a dataset is views of these
    arrays, not a copy. With ``q_ref`` the commanded joint angles (``q_cmd``) and the
    winch's free length and drum speed (``L_T``, ``winch_speed``, from the states) are
    kept as well (:meth:`extras`), so that no dataset needs the states.
    """

    def __init__(self, system, commands, capacity: int, block: int = BLOCK_SAMPLES,
                 q_ref=None) -> None:
        self.system, self.commands = system, commands
        self.cap, self.block = max(int(capacity), 1), int(block)
        self.q_ref = q_ref
        self.bufs: dict = {}
        self.more: dict = {}
        self.n = 0

    def _put(self, bufs: dict, a: int, b: int, values: dict) -> None:
        for k, v in values.items():
            v = np.asarray(v)
            if k not in bufs:
                bufs[k] = np.empty((self.cap, *v.shape[1:]), v.dtype)
            bufs[k][a:b] = v

    def add(self, start: int, t, x) -> None:
        """Derive samples ``start, start + 1, ...`` (times ``t``, states ``x``)."""
        from seamanip.systems import rov_system as rs

        if start != self.n:
            raise ValueError(f"_GrowingOutputs.add: samples from {start}; allowed: the next "
                             f"one, {self.n}")
        n = start + len(t)
        if n > self.cap:
            self.cap = max(n, self.cap + self.cap // 2)
            for bufs in (self.bufs, self.more):
                for k, v in bufs.items():
                    grown = np.empty((self.cap, *v.shape[1:]), v.dtype)
                    grown[:self.n] = v[:self.n]
                    bufs[k] = grown
        L = self.system.layout
        for a in range(0, len(t), self.block):
            b = min(len(t), a + self.block)
            part = rs.SimulationResult(t[a:b], x[a:b], L)
            self._put(self.bufs, start + a, start + b,
                      rs.paper000_outputs(self.system, part, self.commands))
            if self.q_ref is not None:
                more = {"q_cmd": _blocked_rows(self.q_ref, np.asarray(t[a:b]))}
                if self.system.winch is not None:
                    w = x[a:b, L.winch]
                    more.update(L_T=w[:, 1], winch_speed=w[:, 0])
                self._put(self.more, start + a, start + b, more)
        self.n = n

    def upto(self, res) -> dict:
        """Outputs of ``res`` (a record whose first rows are those already derived)."""
        from seamanip.systems import rov_system as rs

        n = res.t.size
        if n < self.n:  # not a continuation: derive afresh
            self.bufs, self.more, self.n = {}, {}, 0
        if n > self.n:
            self.add(self.n, res.t[self.n:n], res.x[self.n:n])
        if not self.bufs:  # an empty record: the output names and shapes, no rows
            part = rs.SimulationResult(res.t[:0], res.x[:0], res.layout)
            return {k: np.array(v) for k, v in
                    rs.paper000_outputs(self.system, part, self.commands).items()}
        return self.view(n)

    def view(self, n: int) -> dict:
        """The outputs of the first ``n`` samples (views)."""
        return {k: v[:n] for k, v in self.bufs.items()}

    def extras(self, n: int) -> dict:
        """``q_cmd`` (and ``L_T``, ``winch_speed``) of the first ``n`` samples (views)."""
        return {k: v[:n] for k, v in self.more.items()}


def _blocked_rows(fn, t):
    """``np.array([fn(tt) for tt in t])`` built block by block (no list of the whole run)."""
    out = None
    for a in range(0, t.size, BLOCK_SAMPLES):
        rows = np.array([fn(tt) for tt in t[a:a + BLOCK_SAMPLES]])
        if out is None:
            out = np.empty((t.size, *rows.shape[1:]), rows.dtype)
        out[a:a + rows.shape[0]] = rows
    return out if out is not None else np.array([fn(tt) for tt in t])


def _dataset_from(system, res, out, description: str, q_ref, extras=None) -> object:
    """Paper 000's output set as a dataset (shared with the assembly kind).

    Parameters
    ----------
    system : ROVSystem
    res : SimulationResult
        Its states are read only for what ``extras`` lacks (the winch's).
    out : dict
        :func:`seamanip.systems.rov_system.paper000_outputs`.
    description : str
        The scenario's description.
    q_ref : callable
        ``t -> q_cmd`` commanded joint angles.
    extras : dict, optional
        ``q_cmd`` and (with a winch) ``L_T``, ``winch_speed`` already derived
        (:meth:`_GrowingOutputs.extras`).

    Returns
    -------
    xarray.Dataset
    """
    xyz = ("x", "y", "z")
    ang = ("theta_roll", "phi_course", "psi_trim")
    series = {}

    def add(name, vals, units, long, dims=("time", "axis")):
        series[name] = (vals, units, long, dims)

    add("P_PMP", out["P_PMP"], "m", "PMP position (paper RCS: X north, Y up, Z east)")
    add("P_TE", out["P_TE"], "m", "TE (camera) position (paper RCS)")
    add("P_TE_rel", out["P_TE_rel_BCS"], "m", "TE position relative to the PMP (BCS, Y up)")
    add("H_PMP", out["H_PMP"], "rad", "PMP Euler angles [roll theta, course phi, trim psi]",
        ("time", "angle"))
    add("H_TE", out["H_TE"], "rad", "TE Euler angles [roll theta, course phi, trim psi]",
        ("time", "angle"))
    add("H_TE_bare", out["H_TE_bare"], "rad",
        "Euler angles of the bare product prod A_i (no camera mount)", ("time", "angle"))
    add("V_PMP", out["V_PMP"], "m s-1", "PMP velocity in the BCS")
    add("Omega_PMP", out["Omega_PMP"], "rad s-1", "PMP angular velocity in the BCS")
    add("Omega_TE", out["Omega_TE"], "rad s-1", "TE angular velocity in TE axes")
    add("q_RMP", out["q_RMP"], "rad", "RMP joint angles", ("time", "joint"))
    add("qd_RMP", out["qd_RMP"], "rad s-1", "RMP joint rates", ("time", "joint"))
    t = np.array(res.t)  # its own copy: the dataset keeps no view of the record
    extras = extras or {}
    qref = extras.get("q_cmd")
    if qref is None:
        qref = _blocked_rows(q_ref, t)
    add("q_cmd", qref, "rad", "commanded joint angles", ("time", "joint"))
    for nm, long in (("T_J", "joint motor torques T_J"), ("T_F", "joint friction T_F"),
                     ("T_C", "centripetal and Coriolis T_C"), ("T_G", "gravity T_G"),
                     ("T_BE", "PMP-motion coupling T_BE")):
        add(nm, out[nm], "N m", long, ("time", "joint"))
    add("V_joint", out["voltage"], "V", "joint motor command voltages (the servo's demand)",
        ("time", "joint"))
    V_sup = np.array([d.motor.V_supply for d in system.rmp.drives])
    add("V_joint_applied", np.clip(out["voltage"], -V_sup, V_sup), "V",
        "joint motor voltages applied (the demand clipped to the drives' bus voltage)",
        ("time", "joint"))
    for nm, long in (("T_RMP", "wrench of the RMP on the PMP (its mounting point)"),
                     ("lock_wrench", "constraint wrench of the locked hull DOFs"),
                     ("T_T", "tether wrench on the PMP")):
        add(nm + "_F", out[nm][:, :3], "N", long + ": force, BCS axes")
        add(nm + "_M", out[nm][:, 3:], "N m", long + ": moment about the BCS origin, BCS axes")
    series["tether_tension"] = (out["tether_tension_bottom"], "N",
                                "tether tension at the running end")
    L = system.layout
    if system.winch is not None:
        if "L_T" in extras:
            lt, speed = extras["L_T"], extras["winch_speed"]
        else:
            w = np.array(res.x[:, L.winch])  # copies, not views of the record's states
            lt, speed = w[:, 1].copy(), w[:, 0].copy()
        series["L_T"] = (lt, "m", "free tether length L_T (winch)")
        series["winch_speed"] = (speed, "rad s-1", "winch drum speed")
    series["stuck"] = (out["stuck"].astype(np.int8), "1", "joint sticking (1) or slipping (0)",
                       ("time", "joint"))
    coords = {"axis": (list(xyz), "1", "coordinate"), "angle": (list(ang), "1", "Euler angle"),
              "joint": (["q1", "q2", "q3"], "1", "RMP joint")}
    return time_series_dataset(t, series, coords, attrs={
        "title": "paper 000 ROV with camera platform", "frames":
        "paper 000: RCS X north, Y up, Z east; BCS X forward, Y up, Z starboard",
        "description": description, "tether": int(system.tether is not None)})


def _saturated_fraction(ds) -> list | None:
    """Per joint, the fraction of output samples whose voltage demand the drive clipped."""
    if "V_joint_applied" not in ds:
        return None
    demand, applied = ds["V_joint"].values, ds["V_joint_applied"].values
    return np.mean(np.abs(demand) > np.abs(applied), axis=0).tolist()


def case_summary(ds) -> dict:
    """The case checks of paper 000's cases from the output dataset.

    Parameters
    ----------
    ds : xarray.Dataset
        As written by this kind (or the assembly kind for paper 000's vehicle).

    Returns
    -------
    dict
    """
    H_te, H_pmp = ds["H_TE"].values, ds["H_PMP"].values
    rel = ds["P_TE_rel"].values
    q = ds["q_RMP"].values
    course_rel = np.angle(np.exp(1j * (H_te[:, 1] - H_pmp[:, 1] + q[:, 0])))
    P = ds["P_PMP"].values
    return {
        "max_abs_TE_roll_rad": float(np.max(np.abs(H_te[:, 0]))),
        "max_abs_TE_trim_rad": float(np.max(np.abs(H_te[:, 2]))),
        "max_abs_TE_course_minus_PMP_course_plus_q1_rad": float(np.max(np.abs(course_rel))),
        "TE_vertical_offset_range_m": float(np.ptp(rel[:, 1])),
        "max_abs_PMP_roll_rad": float(np.max(np.abs(H_pmp[:, 0]))),
        "max_abs_PMP_trim_rad": float(np.max(np.abs(H_pmp[:, 2]))),
        # positive = deeper, as everywhere a name says depth (P_PMP's Y is up)
        "depth_change_m": float(P[0, 1] - P[-1, 1]),
        "max_abs_q1_tracking_error_rad": float(np.max(np.abs(q[:, 0]
                                                             - ds["q_cmd"].values[:, 0]))),
        "max_abs_q23_rad": float(np.max(np.abs(q[:, 1:]))),
        "joint_voltage_saturated_fraction": _saturated_fraction(ds),
        "max_tether_tension_N": float(np.max(ds["tether_tension"].values)),
        "max_abs_T_RMP_force_N": float(np.max(np.abs(ds["T_RMP_F"].values))),
        "max_abs_T_RMP_moment_Nm": float(np.max(np.abs(ds["T_RMP_M"].values))),
        "final_speed_m_s": float(np.linalg.norm(ds["V_PMP"].values[-1])),
    }


def _ref(cfg: Config, t: float) -> np.ndarray:
    c = cfg.commands
    return np.asarray(c.q_amplitude_rad) * np.sin(np.asarray(c.q_omega_rad_s) * t)


def run(cfg: Config, ctx: RunContext) -> RunResult:
    """Simulate paper 000's ROV with the camera platform.

    Parameters
    ----------
    cfg : Config
    ctx : RunContext
        ``quick`` shortens the run to 10 s.

    Returns
    -------
    RunResult
        Dataset with the paper's outputs; summary with the case checks; figures ``fig4``
        of :func:`plot`.
    """
    from seamanip.systems import rov_system as rs

    system, commands, x0 = build(cfg)
    s = cfg.simulation
    T = min(s.duration_s, 10.0) if ctx.quick else s.duration_s
    from seamanip.scenarios.kinds._common import run_loop

    plant = _plant(cfg, system, commands, x0)

    # the run's output samples (and the end itself if the duration is not a multiple of
    # the output step, adaptive mode): the outputs' arrays never grow
    n_out = int(np.floor(T / cfg.outputs.dt_s + 1e-9)) + 2
    outputs = _GrowingOutputs(system, commands, n_out, q_ref=lambda t: _ref(cfg, t))

    def on_block(start, t, x, inputs, outs):
        # the run loop streams its samples: each derived once, the states then dropped
        outputs.add(start, t, x)

    def to_dataset(run):
        # built once per run: the run loop's last checkpoint and the result share it
        ds = run.derived.get("dataset")
        if ds is None:
            n = run.t.size
            r = rs.SimulationResult(run.t, run.x, system.layout)  # x: its last sample
            ds = _dataset(system, r, outputs.view(n), cfg, outputs.extras(n))
            run.derived["dataset"] = ds
        return ds

    if s.method == "adaptive":
        run = run_loop(plant, x0, T, ctx, to_dataset, dt_out=cfg.outputs.dt_s,
                       method="adaptive", rk_method="DOP853", rtol=s.rtol, atol=s.atol,
                       max_step=0.05, record_outputs=False, on_block=on_block)
    else:
        run = run_loop(plant, x0, T, ctx, to_dataset, step_field="simulation.step_s",
                       step_value=s.step_s, dt_out=cfg.outputs.dt_s, method="fixed",
                       step=s.step_s, record_outputs=False, on_block=on_block)
    ds = to_dataset(run)
    summary = {
        "simulated_time_s": float(run.t[-1]),
        "wall_time_s": run.wall_s,
        "real_time_factor": run.real_time_factor,
        "n_rhs_evaluations": int(run.n_rhs),
    }
    summary.update(case_summary(ds))
    summary["input_saturation_s"] = {k: float(v) for k, v in run.saturation_s.items()}
    complete = run.complete
    del run
    # an interrupted run's figures are drawn by the scenario layer after it saved the data
    return RunResult(ds, summary, plot(ds) if complete else {}, complete=complete)


def _has_tether(dataset) -> bool:
    if "tether" in dataset.attrs:
        return bool(int(dataset.attrs["tether"]))
    return bool(np.any(dataset["tether_tension"].values != 0.0))


def _flat_ylim(ax, y: np.ndarray, pad: float = 1e-3) -> None:
    """Give a flat curve a visible y-range (matplotlib's would be empty or 1e-16 wide)."""
    lo, hi = float(np.nanmin(y)), float(np.nanmax(y))
    if hi - lo < pad:
        mid = 0.5 * (lo + hi)
        ax.set_ylim(mid - pad, mid + pad)


#: A line of more samples is drawn from its envelope (:func:`_drawn`): at the figures'
#: resolution (about 1000 pixels per panel) the same curve, without holding and rendering
#: every sample of a long record (3 hours at 0.1 s: 108 001 per line, ~30 lines).
PLOT_MAX_POINTS = 8000


def _drawn(n: int, *ys, max_points: int = PLOT_MAX_POINTS):
    """Indices of the samples a line over ``n`` samples is drawn through.

    All of them for up to ``max_points``; else the record is cut into ``max_points // 6``
    runs of consecutive samples and each run keeps its first and last sample and the
    lowest and highest of each of ``ys`` (NaN counts as lowest), in time order: the
    min/max envelope, which draws the same band as every sample at the figure's
    resolution.

    Parameters
    ----------
    n : int
        Samples of the line.
    *ys : array_like (n,)
        The values drawn (a line's y; x and y of a parametric curve).
    max_points : int
        Largest line drawn sample by sample.

    Returns
    -------
    slice or ndarray of int
    """
    if n <= max_points:
        return slice(None)
    bins = max(1, max_points // 6)
    m = -(-n // bins)  # samples per run (the last one padded with its last sample)
    start = np.arange(bins) * m
    start = start[start < n]
    keep = [start, np.minimum(start + m, n) - 1]
    for y in ys:
        y = np.asarray(y, float)
        rows = np.pad(y, (0, start.size * m - n), mode="edge").reshape(start.size, m)
        for arg in (np.argmin, np.argmax):
            keep.append(np.minimum(start + arg(rows, axis=1), n - 1))
    return np.unique(np.concatenate(keep))


def _line(ax, x, y, *args, **kw):
    """``ax.plot(x, y, ...)`` through the samples :func:`_drawn` keeps (of y)."""
    i = _drawn(len(y), y)
    return ax.plot(np.asarray(x)[i], np.asarray(y)[i], *args, **kw)


def _curve(ax, x, y, *args, **kw):
    """``ax.plot(x, y, ...)`` of a parametric curve through the extremes of x and of y."""
    i = _drawn(len(y), x, y)
    return ax.plot(np.asarray(x)[i], np.asarray(y)[i], *args, **kw)


def plot(dataset) -> dict:
    """Figures equivalent to paper 000's Fig. 4 (case 1) or Fig. 6 (case 2), and checks.

    Case 1 (no tether) draws ``fig4`` (the camera's Euler angles and coordinates, the
    paper's Fig. 4), ``fig4c`` (the camera's position relative to the hull against the
    circle law) and ``motion`` (hull and camera attitude and position); case 2 (tether)
    draws ``fig6`` (the paper's Fig. 6: the same four panels under tether disturbance),
    ``tether`` (tension, free length) and ``fig4c``. Angles are unwrapped (the course
    runs past +-180 deg continuously); positions are in the paper's RCS (X north, Y up,
    Z east), as changes from the start. Lines of more than :data:`PLOT_MAX_POINTS` samples
    are drawn through their min/max envelope (:func:`_drawn`).

    Parameters
    ----------
    dataset : xarray.Dataset
        As returned by :func:`run` (or read from ``results.nc``).

    Returns
    -------
    dict
        Name -> Figure (see above).
    """
    from seamanip.scenarios.kinds._common import headless_pyplot

    plt = headless_pyplot()

    t = dataset["time"].values
    tether = _has_tether(dataset)
    lab_a = (r"$\theta$ (roll)", r"$\varphi$ (course)", r"$\psi$ (trim)")
    lab_p = ("x (north)", "y (up)", "z (east)")
    H = np.rad2deg(np.unwrap(dataset["H_TE"].values, axis=0))
    P = dataset["P_TE"].values
    figs = {}
    if not tether:  # case 2 draws the same panels in fig6
        fig4, (a, b) = plt.subplots(2, 1, sharex=True, figsize=(8, 6),
                                    constrained_layout=True)
        for i in range(3):
            _line(a, t, H[:, i], label=lab_a[i] + r"$_{TE}$")
            _line(b, t, P[:, i] - P[0, i], label=lab_p[i])
        a.set_ylabel("TE Euler angles [deg]")
        a.set_title("a: camera (TE) Euler angles, paper 000 angles (course unwrapped)")
        a.legend(loc="upper right", fontsize=8)
        b.set_ylabel("TE position change [m]")
        b.set_xlabel("time [s]")
        b.set_title("b: camera (TE) position from t = 0, paper RCS (x north, y up, z east)")
        b.legend(loc="upper left", fontsize=8)
        fig4.suptitle("paper 000 case 1 (Fig. 4): camera panning, no disturbances")
        figs["fig4"] = fig4
    fig6, ax = plt.subplots(2, 2, sharex=True, figsize=(11, 6.5), constrained_layout=True)
    Hp = np.rad2deg(np.unwrap(dataset["H_PMP"].values, axis=0))
    Pp = dataset["P_PMP"].values
    for i in range(3):
        _line(ax[0, 0], t, Hp[:, i], label=lab_a[i])
        _line(ax[0, 1], t, H[:, i], label=lab_a[i])
        _line(ax[1, 0], t, Pp[:, i] - Pp[0, i], label=lab_p[i])
        _line(ax[1, 1], t, P[:, i] - P[0, i], label=lab_p[i])
    ax[0, 0].set_title("hull (PMP) Euler angles")
    ax[0, 1].set_title("camera (TE) Euler angles")
    ax[1, 0].set_title("hull (PMP) position change, RCS (y up)")
    ax[1, 1].set_title("camera (TE) position change, RCS (y up)")
    for a_ in ax[0]:
        a_.set_ylabel("angle [deg]")
    for a_ in ax[1]:
        a_.set_ylabel("position change [m]")
        a_.set_xlabel("time [s]")
    for a_ in ax.ravel():
        a_.legend(loc="best", fontsize=8)
    if tether:
        fig6.suptitle("paper 000 case 2 (Fig. 6): hull and camera under tether disturbance")
        figs["fig6"] = fig6
        figt, axt = plt.subplots(2, 1, sharex=True, figsize=(8, 5.5), constrained_layout=True)
        _line(axt[0], t, dataset["tether_tension"].values)
        axt[0].set_ylabel("tension [N]")
        axt[0].set_title("tether tension at the vehicle (running end)")
        if "L_T" in dataset:
            _line(axt[1], t, dataset["L_T"].values)
            axt[1].set_ylabel("free length L_T [m]")
            axt[1].set_title("free tether length (winch keeping it)")
            _flat_ylim(axt[1], dataset["L_T"].values, 0.01)
        else:
            d = Pp[:, 1] - Pp[0, 1]
            _line(axt[1], t, -d)
            axt[1].set_ylabel("depth change [m] (+ deeper)")
            axt[1].set_title("hull depth change (the tether's weight pulls it down)")
        axt[1].set_xlabel("time [s]")
        figt.suptitle("paper 000 case 2: the tether")
        figs["tether"] = figt
    else:
        fig6.suptitle("paper 000 case 1: hull and camera motion")
        figs["motion"] = fig6
    # the analytic check of Fig. 4b: TE relative to the PMP in its BCS against the circle
    from seamanip.systems.rmp import paper000_circle_law, paper000_printed_law, paper000_rmp

    geo = paper000_rmp()
    q1 = dataset["q_RMP"].values[:, 0]
    rel = dataset["P_TE_rel"].values
    law = paper000_circle_law(geo, q1)
    printed = paper000_printed_law(geo, q1, horizontal_rho=True)
    fig4c, axc = plt.subplots(1, 2, figsize=(11, 4.5), constrained_layout=True)
    lab_b = ("x (forward)", "y (up)", "z (starboard)")
    for i, c in ((0, "C0"), (2, "C2")):  # y (up) is constant: stated in the title
        _line(axc[0], t, rel[:, i], color=c, label=lab_b[i] + " simulated")
        _line(axc[0], t, law[:, i], "--", color="k", lw=0.8)
    _line(axc[0], t, printed[:, 0], ":", color="C3", label="x, printed law (horizontal rho)")
    _line(axc[0], t, printed[:, 2], ":", color="C4", label="z, printed law (horizontal rho)")
    axc[0].set_xlabel("time [s]")
    axc[0].set_ylabel("TE position in the BCS [m]")
    y = rel[:, 1]
    axc[0].set_title(f"camera relative to the hull, BCS (dashed: circle law)\n"
                     f"y (up) = {np.mean(y):.4g} m, range {np.ptp(y):.2g} m (not drawn)")
    axc[0].legend(fontsize=7, loc="best")
    _curve(axc[1], rel[:, 0], rel[:, 2], label="simulated")
    _curve(axc[1], law[:, 0], law[:, 2], "--k", lw=0.8, label="circle about joint 1")
    _curve(axc[1], printed[:, 0], printed[:, 2], ":", color="C3", label="printed law")
    axc[1].plot([geo.chain.joints[0].a], [0.0], "k+", ms=10, label="joint 1 axis")
    axc[1].set_aspect("equal", adjustable="datalim")
    axc[1].set_xlabel("x_BCS (forward) [m]")
    axc[1].set_ylabel("z_BCS (starboard) [m]")
    axc[1].set_title("camera path seen from above the hull (BCS x-z plane)")
    axc[1].legend(fontsize=7, loc="best")
    fig4c.suptitle("check of Fig. 4b: the camera moves on a circle about joint 1")
    figs["fig4c"] = fig4c
    return figs
