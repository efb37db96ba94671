"""Scenario kind ``rov_vehicle``: an ROV hull alone (paper 000's PMP with PSU, BGE, HE).

Runs :mod:`seamanip.vehicles.rov` for a catalogue vehicle (paper 000's, BlueROV2 Heavy),
optionally with user overrides of its mass properties, added mass and damping, under
constant thruster commands, a uniform sea current and optional locked hull DOFs (paper
000's case 1 holds roll and trim at zero). Outputs the motion in the internal frames
(NED / FRD, ZYX angles) and in paper 000's (Y up; roll theta, course phi, trim psi).
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import model_validator

from seamanip.actuators.thruster import thruster_from_rated_power
from seamanip.hydro.current import Current
from seamanip.hydro.drag import HullDrag
from seamanip.scenarios.base import RunContext, RunResult, ScenarioModel
from seamanip.scenarios.schema import (
    AbsoluteTolerance,
    Duration,
    FiniteFloat,
    HeadingDeg,
    InertiaMatrix3,
    NonNegativeFloat,
    NonZeroVector3,
    PositiveFloat,
    RelativeTolerance,
    SymmetricPSDMatrix6,
    TimeStep,
    Vector3,
    param,
    scenario_error,
)
from seamanip.scenarios.vocabulary import (
    THRUSTER_SIGNALS,
    Outputs,
    Renamed,
    check_thruster_signals,
)
from seamanip.sim.results import time_series_dataset
from seamanip.vehicles import catalogue as cat
from seamanip.vehicles import rov as rv

_DOFS = Literal["surge", "sway", "heave", "roll", "pitch", "yaw"]

#: keys of earlier versions (:mod:`seamanip.scenarios.vocabulary`)
RENAMED = {
    "simulation.output_dt_s": Renamed("outputs.dt_s"),
    "simulation.locked_dofs": Renamed("vehicle.locked_dofs"),
    "initial.heading_deg": Renamed("initial.rpy_deg", "[0.0, 0.0, heading_deg]"),
    "initial.yaw_deg": Renamed("initial.rpy_deg", "[0.0, 0.0, yaw_deg]"),
    "vehicle.rho_kg_m3": Renamed("environment.rho_kg_m3"),
    "rho_kg_m3": Renamed("environment.rho_kg_m3"),
    "control.u": Renamed("control.thruster_signals"),
}


class ThrusterSpec(ScenarioModel):
    """One thruster of a user-defined layout (DC motor + B4-70 propeller, rated at bollard)."""

    name: str = param("T", description="unique label")
    position_m: Vector3 = param((0.0, 0.0, 0.0), unit="m", description="position, body FRD")
    direction: NonZeroVector3 = param((1.0, 0.0, 0.0), unit="1",
                                      description="positive-thrust direction, body FRD")
    handedness: Literal[1, -1] = param(1, description="spin sense: +1 or -1 (mirror pitch)")
    power_W: PositiveFloat = param(500.0, unit="W", description="rated shaft power")
    voltage_V: PositiveFloat = param(48.0, unit="V", description="rated / supply voltage")
    diameter_m: PositiveFloat = param(0.15, unit="m", description="propeller diameter")


class Vehicle(ScenarioModel):
    """Catalogue vehicle and optional overrides (a user-defined vehicle in the file)."""

    catalogue: Literal["paper000", "bluerov2_heavy"] = param(
        "paper000", description="base vehicle: paper000 (paper 000 Table 2) or bluerov2_heavy")
    mass_kg: PositiveFloat | None = param(None, unit="kg", description="override: mass")
    volume_m3: NonNegativeFloat | None = param(None, unit="m3",
                                               description="override: displaced volume")
    r_g_m: Vector3 | None = param(None, unit="m", description="override: CG, body FRD")
    r_b_m: Vector3 | None = param(None, unit="m", description="override: CB, body FRD")
    inertia_cg_kg_m2: InertiaMatrix3 | None = param(
        None, unit="kg m2", description="override: inertia about CG (3x3 or its diagonal)")
    added_mass: SymmetricPSDMatrix6 | None = param(
        None, unit="kg, kg m, kg m2", description="override: 6x6 added mass about the origin")
    drag_linear: tuple[NonNegativeFloat, ...] | None = param(
        None, unit="N s m-1 / N m s", description="override: 6 linear damping coefficients")
    drag_quadratic: tuple[NonNegativeFloat, ...] | None = param(
        None, unit="N s2 m-2 / N m s2", description="override: 6 quadratic damping coefficients")
    thrusters: tuple[ThrusterSpec, ...] | None = param(
        None, description="override: thruster layout ([[vehicle.thrusters]] tables)")
    locked_dofs: tuple[_DOFS, ...] = param(
        ("roll", "pitch"), description="hull DOFs held at zero (paper 000 case 1: roll, pitch)")

    @model_validator(mode="after")
    def _six(self) -> Vehicle:
        for n in ("drag_linear", "drag_quadratic"):
            v = getattr(self, n)
            if v is not None and len(v) != 6:
                raise scenario_error("need 6 values", "[surge, sway, heave, roll, pitch, yaw]",
                                     f"vehicle.{n}", list(v))
        if self.thrusters is not None:
            names = [t.name for t in self.thrusters]
            if len(set(names)) != len(names):
                raise scenario_error("thruster names repeat", "unique names",
                                     "vehicle.thrusters", names)
        return self

    def n_thrusters(self) -> int:
        """Number of thrusters of the vehicle described.

        Returns
        -------
        int
            Length of ``thrusters`` if given, else of the catalogue vehicle's.
        """
        if self.thrusters is not None:
            return len(self.thrusters)
        return len(cat.CATALOGUE[self.catalogue]().thrusters)


class Environment(ScenarioModel):
    """Water, gravity and current."""

    rho_kg_m3: PositiveFloat | None = param(
        None, unit="kg m-3", description="water density (default: 1025 for paper000, 1000 "
        "for bluerov2_heavy, as identified)")
    g_m_s2: NonNegativeFloat = param(9.81, unit="m s-2", description="gravity (0 = off)")
    current_speed_m_s: NonNegativeFloat = param(0.0, unit="m s-1",
                                                description="uniform current speed")
    current_direction_deg: HeadingDeg = param(
        0.0, unit="deg", description="direction the current flows towards, from north")


class Initial(ScenarioModel):
    """Initial state (at rest unless given)."""

    position_ned_m: Vector3 = param((0.0, 0.0, 50.0), unit="m",
                                    description="NED position of the body origin")
    rpy_deg: Vector3 = param((0.0, 0.0, 0.0), unit="deg",
                             description="internal ZYX roll, pitch, yaw")
    nu: tuple[FiniteFloat, ...] = param(
        (0.0,) * 6, unit="m s-1, rad s-1", description="body velocity [u v w p q r]")


class Control(ScenarioModel):
    """Constant thruster signals."""

    thruster_signals: tuple[FiniteFloat, ...] = param(
        (0.2, -0.2, 0.0), unit="1", description=THRUSTER_SIGNALS)


class AutopilotSection(ScenarioModel):
    """Heading and depth autopilot on the thrusters (the assembly kind's heading_depth).

    :func:`seamanip.control.autopilots.heading_depth_autopilot`: depth and heading loops
    (and roll / pitch held level on a vehicle with six or more thrusters, e.g. the
    BlueROV2 Heavy) write every thruster's signal; ``control.thruster_signals`` are then
    only the signals held until the first tick.
    """

    enabled: bool = param(False, description="hold heading and depth")
    heading_deg: FiniteFloat | None = param(
        None, unit="deg", description="heading set-point, NED yaw (default: the start yaw)")
    depth_m: FiniteFloat | None = param(
        None, unit="m", description="depth set-point, positive down (default: the start "
        "depth)")
    surge_force_N: FiniteFloat = param(0.0, unit="N",
                                       description="open-loop surge force added to the demand")
    rate_hz: PositiveFloat = param(20.0, unit="Hz", description="sampling rate")
    bandwidth_rad_s: PositiveFloat = param(0.6, unit="rad s-1",
                                           description="heading and depth loop bandwidth")
    attitude_bandwidth_rad_s: PositiveFloat = param(
        2.0, unit="rad s-1", description="roll and pitch loop bandwidth (six or more "
        "thrusters)")


class Simulation(ScenarioModel):
    """Integration settings."""

    duration_s: Duration = param(60.0, unit="s", description="simulated time")
    method: Literal["lsoda", "radau", "bdf", "dop853", "rk45", "rk4"] = param(
        "lsoda", description="scipy solve_ivp method (thruster motors are stiff: lsoda/radau),"
        " or rk4 at step_s (needed by the autopilot)")
    step_s: TimeStep = param(0.0025, unit="s", description="rk4: fixed step (at most the "
                             "vehicle's stable step; the thruster motors bound it)")
    rtol: RelativeTolerance = param(1e-7, unit="1", description="relative tolerance")
    atol: AbsoluteTolerance = param(1e-9, unit="1", description="absolute tolerance")
    electrical: Literal["quasi_static", "dynamic"] = param(
        "quasi_static", description="armature current algebraic (L->0) or a state")


class Config(ScenarioModel):
    """An ROV hull alone under constant thruster commands (paper 000's PMP)."""

    kind: Literal["rov_vehicle"] = "rov_vehicle"
    description: str = ""
    vehicle: Vehicle = Vehicle()
    environment: Environment = Environment()
    initial: Initial = Initial()
    control: Control = Control()
    autopilot: AutopilotSection = AutopilotSection()
    simulation: Simulation = Simulation()
    outputs: Outputs = Outputs()

    @model_validator(mode="after")
    def _consistent(self) -> Config:
        check_thruster_signals(self.control.thruster_signals, self.vehicle.n_thrusters())
        if len(self.initial.nu) != 6:
            raise scenario_error("need 6 values", "[u, v, w, p, q, r]", "initial.nu",
                                 list(self.initial.nu))
        for d in self.vehicle.locked_dofs:
            i = rv.DOF_NAMES.index(d)
            if self.initial.nu[i] != 0.0:
                raise scenario_error("locked DOF must start at rest", "0",
                                     f"initial.nu[{i}] ({d})", self.initial.nu[i])
        if self.autopilot.enabled and self.simulation.method != "rk4":
            raise scenario_error("the autopilot runs at fixed steps between its ticks",
                                 "method = 'rk4' (with step_s)", "simulation.method",
                                 self.simulation.method)
        if self.simulation.method == "rk4":
            s = self.simulation
            for name, step in (("outputs.dt_s", self.outputs.dt_s),
                               ("autopilot.rate_hz", 1.0 / self.autopilot.rate_hz)):
                if name.startswith("autopilot") and not self.autopilot.enabled:
                    continue
                k = step / s.step_s
                if abs(k - round(k)) > 1e-9 * max(k, 1.0) or round(k) < 1:
                    value = self.outputs.dt_s if name == "outputs.dt_s" else \
                        self.autopilot.rate_hz
                    raise scenario_error("not a whole number of rk4 steps",
                                         f"a multiple of simulation.step_s = {s.step_s:g} s",
                                         name, value)
        if self.outputs.dt_s > self.simulation.duration_s:
            raise scenario_error("output interval longer than the run",
                                 "outputs.dt_s <= simulation.duration_s", "outputs.dt_s",
                                 self.outputs.dt_s)
        return self


def build_model(cfg: Config) -> rv.RovModel:
    """The :class:`~seamanip.vehicles.rov.RovModel` described by a config.

    Parameters
    ----------
    cfg : Config
        The validated scenario (``vehicle`` and ``environment`` sections).

    Returns
    -------
    RovModel
        Catalogue vehicle with the configured overrides, environment and DOF locks.
    """
    v, e = cfg.vehicle, cfg.environment
    rho = e.rho_kg_m3 if e.rho_kg_m3 is not None else (
        1025.0 if v.catalogue == "paper000" else 1000.0)
    base = cat.CATALOGUE[v.catalogue](rho=rho)
    kw = {}
    if v.mass_kg is not None:
        kw["mass"] = v.mass_kg
    if v.volume_m3 is not None:
        kw["volume"] = v.volume_m3
    if v.r_g_m is not None:
        kw["r_g"] = np.array(v.r_g_m)
    if v.r_b_m is not None:
        kw["r_b"] = np.array(v.r_b_m)
    if v.inertia_cg_kg_m2 is not None:
        kw["inertia_cg"] = np.array(v.inertia_cg_kg_m2)
    if v.added_mass is not None:
        kw["added_mass"] = np.array(v.added_mass)
    if v.drag_linear is not None or v.drag_quadratic is not None:
        kw["drag"] = HullDrag(
            linear=base.drag.linear if v.drag_linear is None else v.drag_linear,
            quadratic=base.drag.quadratic if v.drag_quadratic is None else v.drag_quadratic,
            source="scenario override")
    if v.thrusters is not None:
        kw["thrusters"] = tuple(
            thruster_from_rated_power(t.name, t.position_m, t.direction, t.handedness,
                                      t.power_W, t.voltage_V, t.diameter_m, rho=rho)
            for t in v.thrusters)
    if kw:
        from dataclasses import replace

        base = replace(base, **kw)
    a = np.deg2rad(e.current_direction_deg)
    cur = Current.uniform([e.current_speed_m_s * np.cos(a), e.current_speed_m_s * np.sin(a), 0])
    return rv.RovModel(base, env=rv.Environment(rho=rho, g=e.g_m_s2, current=cur),
                       electrical=cfg.simulation.electrical,
                       locked_dofs=tuple(cfg.vehicle.locked_dofs))


def _dataset(model: rv.RovModel, run, u0: np.ndarray):
    """The kind's dataset of a (partial) run; ``u`` as held (the autopilot's, or ``u0``)."""
    t, Y = run.t, run.x.T
    u = run.inputs.get("u")
    if u is None or len(u) != len(t):
        u = np.broadcast_to(np.asarray(u0, float), (len(t), len(u0)))
    u = np.asarray(u, float)

    def inputs(tt: float) -> rv.RovInputs:
        k = min(max(int(np.searchsorted(t, tt, side="right")) - 1, 0), len(t) - 1)
        return rv.RovInputs(u=u[k])

    o = rv.outputs(model, t, Y, inputs if len(t) else rv.RovInputs(u=np.asarray(u0, float)))
    names = [th.name for th in model.rov.thrusters]
    return time_series_dataset(
        t,
        {
            "thruster_signal": (u, "1", "thruster control signal in [-1, 1] (held)",
                                ("time", "thruster")),
            "position_ned": (o["position_ned"], "m", "position of the body origin, NED",
                             ("time", "axis")),
            "rpy": (o["rpy"], "rad", "roll phi, pitch theta, yaw psi (ZYX, NED/FRD)",
                    ("time", "rpy_angle")),
            "quaternion": (o["quaternion"], "1", "attitude quaternion [w x y z] body-to-NED",
                           ("time", "quat")),
            "nu": (o["nu"], "m s-1 | rad s-1", "body velocity [u v w p q r], FRD",
                   ("time", "dof")),
            "velocity_ned": (o["velocity_ned"], "m s-1", "velocity over ground, NED",
                             ("time", "axis")),
            "P_PMP": (o["P_PMP"], "m", "paper 000 P_PMP: position in RCS (X north, Y up, Z east)",
                      ("time", "axis")),
            "H_PMP": (o["H_PMP"], "rad",
                      "paper 000 H_PMP: roll theta, course phi, trim psi",
                      ("time", "paper_angle")),
            "V_PMP": (o["V_PMP"], "m s-1", "paper 000 V_PMP: body velocity, Y-up BCS",
                      ("time", "axis")),
            "Omega_PMP": (o["Omega_PMP"], "rad s-1",
                          "paper 000 Omega_PMP: angular velocity, Y-up BCS", ("time", "axis")),
            "thrust": (o["thrust"], "N", "thrust of each thruster along its direction",
                       ("time", "thruster")),
            "motor_current": (o["current"], "A", "armature current", ("time", "thruster")),
            "motor_speed": (o["omega_motor"], "rad s-1", "motor shaft speed",
                            ("time", "thruster")),
            "current_limited": (o["current_limited"].astype(np.int8), "1",
                                "1 while the drive's current limit acts", ("time", "thruster")),
            "advance_speed": (o["advance_speed"], "m s-1", "propeller axial advance speed",
                              ("time", "thruster")),
            "tau_thrust": (o["tau_thrust"], "N | N m", "propulsion wrench T_P (body)",
                           ("time", "dof")),
            "tau_restoring": (o["tau_restoring"], "N | N m", "gravity+buoyancy T_GB (body)",
                              ("time", "dof")),
            "tau_damping": (o["tau_damping"], "N | N m", "hydrodynamic damping T_H (body)",
                            ("time", "dof")),
            "constraint_wrench": (o["constraint_wrench"], "N | N m",
                                  "wrench of the DOF lock (zero on free DOFs)", ("time", "dof")),
        },
        coords={
            "axis": (np.array(["x", "y", "z"]), "1", "vector component"),
            "rpy_angle": (np.array(["roll", "pitch", "yaw"]), "1", "ZYX Euler angle (NED/FRD)"),
            "paper_angle": (np.array(["theta_roll", "phi_course", "psi_trim"]), "1",
                            "paper 000 Euler angle (Y-up frames)"),
            "quat": (np.array(["w", "x", "y", "z"]), "1", "quaternion component"),
            "dof": (np.array(list(rv.DOF_NAMES)), "1", "body DOF"),
            "thruster": (np.array(names), "1", "thruster name"),
        },
        attrs={"vehicle": model.rov.name, "locked_dofs": ",".join(
            rv.DOF_NAMES[i] for i in model.locked_dofs) or "none",
            "electrical": model.electrical, "rho_kg_m3": model.env.rho},
    )


def check_inputs(cfg: Config, scenario_path: object = None) -> None:
    """An ``rk4`` step above the vehicle's stable step (``seamanip check`` runs this).

    The bound is the plant's ``max_stable_step()`` at the initial state with the
    thruster signals held (RK4's real-axis bound of its stiffest mode, the thruster
    motors' for the catalogue vehicles), the bound the run loop refuses the step with;
    the same line is printed by ``check`` and ``run``.

    Parameters
    ----------
    cfg : Config
        The validated scenario.
    scenario_path : Path, optional
        Unused (the vehicle comes from the catalogue).

    Raises
    ------
    ScenarioInputError
        Naming ``simulation.step_s``, the mode and the bound.
    """
    from seamanip.scenarios.base import ScenarioInputError
    from seamanip.scenarios.kinds._common import step_refusal
    from seamanip.vehicles.plant import VehiclePlant

    s, ini = cfg.simulation, cfg.initial
    if s.method != "rk4":
        return
    model = build_model(cfg)
    x = rv.initial_state(model, position=ini.position_ned_m, rpy=np.deg2rad(ini.rpy_deg),
                         nu=ini.nu)
    plant = VehiclePlant(model, np.array(cfg.control.thruster_signals, dtype=float), x_ref=x)
    bound = float(plant.max_stable_step())
    if s.step_s > bound * (1 + 1e-12):
        message, allowed = step_refusal(bound, plant.stability_limit())
        raise ScenarioInputError(message, "simulation.step_s", value=s.step_s,
                                 allowed=allowed)


def run(cfg: Config, ctx: RunContext) -> RunResult:
    """Simulate the vehicle and summarise the motion.

    Parameters
    ----------
    cfg : Config
    ctx : RunContext
        ``quick`` shortens the run to 10 s; progress and checkpoints every 5 s of
        simulated time; Ctrl-C (``should_stop``) returns the part computed.

    Returns
    -------
    RunResult
        Dataset of time series (see :func:`_dataset`); summary with
        ``final_speed_m_s`` (speed over ground), ``final_surge_m_s``,
        ``heading_change_deg`` (unwrapped yaw), ``depth_change_m`` (positive = deeper),
        peak thrust and current, peak roll and pitch; with the autopilot its heading and
        depth errors over the last 5 s.
    """
    model = build_model(cfg)
    s, ini = cfg.simulation, cfg.initial
    inputs = rv.RovInputs(u=np.array(cfg.control.thruster_signals, dtype=float))
    x = rv.initial_state(model, position=ini.position_ned_m, rpy=np.deg2rad(ini.rpy_deg),
                         nu=ini.nu)
    duration = min(s.duration_s, 10.0) if ctx.quick else s.duration_s
    method = {"lsoda": "LSODA", "radau": "Radau", "bdf": "BDF", "dop853": "DOP853",
              "rk45": "RK45", "rk4": None}[s.method]
    from seamanip.scenarios.kinds._common import run_loop
    from seamanip.vehicles.plant import VehiclePlant

    plant = VehiclePlant(model, inputs.u, x_ref=x)
    dt_out = cfg.outputs.dt_s
    n_out = int(round(duration / dt_out))
    ap = cfg.autopilot
    if s.method == "rk4":
        controllers, sensors = [], []
        if ap.enabled:
            from seamanip.control.autopilots import heading_depth_autopilot
            from seamanip.control.sensors import Sensor

            heading = ini.rpy_deg[2] if ap.heading_deg is None else ap.heading_deg
            depth = ini.position_ned_m[2] if ap.depth_m is None else ap.depth_m
            controllers = [heading_depth_autopilot(
                model.rov, model.env.rho, heading, depth, surge_force_N=ap.surge_force_N,
                rate_hz=ap.rate_hz, bandwidth_rad_s=ap.bandwidth_rad_s,
                attitude_bandwidth_rad_s=ap.attitude_bandwidth_rad_s)]
            sensors = [Sensor("position_ned"), Sensor("rpy")]
        run = run_loop(plant, x, n_out * dt_out, ctx, lambda r: _dataset(model, r, inputs.u),
                       step_field="simulation.step_s", step_value=s.step_s, dt_out=dt_out,
                       method="fixed", step=s.step_s, controllers=controllers,
                       sensors=sensors, record_outputs=False)
    else:
        run = run_loop(plant, x, n_out * dt_out, ctx, lambda r: _dataset(model, r, inputs.u),
                       dt_out=dt_out, method="adaptive", rk_method=method, rtol=s.rtol,
                       atol=s.atol, record_outputs=False)
    t, complete, nfev = run.t, run.complete, run.n_rhs
    ds = _dataset(model, run, inputs.u)
    vel = ds["velocity_ned"].values
    yaw = np.unwrap(ds["rpy"].values[:, 2])
    pos = ds["position_ned"].values
    summary = {
        "vehicle": model.rov.name,
        "simulated_time_s": float(t[-1]),
        "final_speed_m_s": float(np.linalg.norm(vel[-1])),
        "final_horizontal_speed_m_s": float(np.hypot(vel[-1, 0], vel[-1, 1])),
        "final_surge_m_s": float(ds["nu"].values[-1, 0]),
        "heading_change_deg": float(np.rad2deg(yaw[-1] - yaw[0])),
        "depth_change_m": float(pos[-1, 2] - pos[0, 2]),
        "distance_travelled_m": float(np.sum(np.linalg.norm(np.diff(pos, axis=0), axis=1))),
        "max_abs_thrust_N": float(np.max(np.abs(ds["thrust"].values))) if len(inputs.u) else 0.0,
        "max_abs_motor_current_A": float(np.max(np.abs(ds["motor_current"].values)))
        if len(inputs.u) else 0.0,
        "current_limited_time_fraction": float(np.mean(np.any(
            ds["current_limited"].values, axis=1))) if len(inputs.u) else 0.0,
        "max_abs_constraint_moment_Nm": float(np.max(np.abs(
            ds["constraint_wrench"].values[:, 3:]))),
        "locked_dofs": [rv.DOF_NAMES[i] for i in model.locked_dofs],
        "n_rhs_evaluations": int(nfev),
        "max_abs_roll_deg": float(np.rad2deg(np.max(np.abs(ds["rpy"].values[:, 0])))),
        "max_abs_pitch_deg": float(np.rad2deg(np.max(np.abs(ds["rpy"].values[:, 1])))),
    }
    if ap.enabled:
        tail = t >= t[-1] - 5.0
        psi_ref = np.deg2rad(ini.rpy_deg[2] if ap.heading_deg is None else ap.heading_deg)
        z_ref = ini.position_ned_m[2] if ap.depth_m is None else ap.depth_m
        err = np.angle(np.exp(1j * (ds["rpy"].values[tail, 2] - psi_ref)))
        summary["autopilot_heading_error_last_5s_deg"] = float(np.rad2deg(np.max(np.abs(err))))
        summary["autopilot_depth_error_last_5s_m"] = float(np.max(np.abs(pos[tail, 2] - z_ref)))
    return RunResult(ds, summary, {}, complete=complete)


def plot(dataset) -> dict:
    """Figure ``motion``: position, attitude (angles unwrapped), thrusts and motor currents.

    Paper 000's vehicle is drawn in the paper's frames and names (``P_PMP`` in its RCS,
    X north / Y up / Z east; roll theta, course phi, trim psi); any other vehicle in the
    internal ones (NED position, depth positive down; ZYX roll, pitch, yaw).

    Parameters
    ----------
    dataset : xarray.Dataset
        As returned by :func:`run`.

    Returns
    -------
    dict
        ``{"motion": Figure}``.
    """
    from seamanip.scenarios.kinds._common import headless_pyplot

    plt = headless_pyplot()

    t = dataset["time"].values
    vehicle = str(dataset.attrs.get("vehicle", ""))
    paper = vehicle.startswith("paper000")
    fig, ax = plt.subplots(2, 2, figsize=(11, 6.5), constrained_layout=True, sharex=True)
    if paper:
        P = dataset["P_PMP"].values
        P = P - P[:1]
        labels = ("X (north)", "Y (up)", "Z (east)")
        ax[0, 0].set_title("position change P_PMP, paper 000 RCS (X north, Y up, Z east)")
        ax[0, 0].set_ylabel("P_PMP - P_PMP(0) [m]")
        H = np.rad2deg(np.unwrap(dataset["H_PMP"].values, axis=0))
        alab = ("roll θ", "course φ", "trim ψ")
        ax[0, 1].set_title("attitude H_PMP (paper 000 angles; course unwrapped)")
        ax[0, 1].set_ylabel("H_PMP [deg]")
    else:
        P = dataset["position_ned"].values
        P = P - P[:1]
        labels = ("north", "east", "depth (down)")
        ax[0, 0].set_title("position change of the body origin, NED (depth + down)")
        ax[0, 0].set_ylabel("position change [m]")
        H = np.rad2deg(np.unwrap(dataset["rpy"].values, axis=0))
        alab = ("roll", "pitch", "yaw")
        ax[0, 1].set_title("attitude, ZYX roll / pitch / yaw (yaw unwrapped)")
        ax[0, 1].set_ylabel("angle [deg]")
    for j, n in enumerate(labels):
        ax[0, 0].plot(t, P[:, j], label=n)
    for j, n in enumerate(alab):
        ax[0, 1].plot(t, H[:, j], label=n)
    ax[0, 0].legend(loc="best", fontsize=8)
    ax[0, 1].legend(loc="best", fontsize=8)
    names = [str(n) for n in dataset["thruster"].values]
    for j, n in enumerate(names):
        ax[1, 0].plot(t, dataset["thrust"].values[:, j], label=n, lw=0.9)
        ax[1, 1].plot(t, dataset["motor_current"].values[:, j], label=n, lw=0.9)
    ax[1, 0].set_ylabel("thrust [N]")
    ax[1, 0].set_title("thrust of each thruster (along its direction)")
    ax[1, 1].set_ylabel("motor current [A]")
    ax[1, 1].set_title("armature current of each thruster motor")
    if names:
        ax[1, 0].legend(loc="best", fontsize=7, ncol=2 if len(names) > 4 else 1)
    for a in ax[1]:
        a.set_xlabel("time [s]")
    fig.suptitle(f"{vehicle or 'vehicle'}: motion under the thruster commands")
    return {"motion": fig}
