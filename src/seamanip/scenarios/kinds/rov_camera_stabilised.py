"""Scenario kind ``rov_camera_stabilised``: the camera platform holding the camera's attitude.

Paper 000's vehicle on its tether (:mod:`seamanip.systems.rov_system`: hull + rotary
platform + camera + 100 m lumped-mass tether) driving as in the paper's case 2, with
two discrete controllers in the loop (:func:`seamanip.control.stabilise.simulate_rov_system`):

* a heading + depth autopilot on the thrusters (:class:`seamanip.control.autopilots.Autopilot`,
  10 Hz), whose open-loop surge thrust is that of ``control.thruster_signals`` (the paper's
  ``u = [0.2, -0.2, 0]``: the bollard thrust of each signal along the body x axis): the
  finless hull is directionally unstable (its Munk moment; see ``docs/control.md``) and a
  pilot would hold its heading; the tether still rolls, pitches and yaws the hull;
* the camera stabiliser on the platform's joint motors
  (:class:`seamanip.control.stabilise.CameraStabiliser`, 50 Hz) reading an IMU (attitude,
  rates) and the joint encoders, all with seeded noise.

The run is made twice from the same initial state: **platform locked** (the servo holds
``q = 0``: the camera turns with the hull) and **stabilised** (the camera holds its initial
world attitude, or looks at a world point). Summary: RMS and maximum camera attitude
error in both cases and their ratio; figure ``stabilisation``: the two error histories
side by side, with the hull's attitude.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import model_validator

from seamanip.scenarios.base import RunContext, RunResult, ScenarioModel
from seamanip.scenarios.schema import (
    Duration,
    FiniteFloat,
    NonNegativeFloat,
    PositiveFloat,
    PositiveInt,
    Seed,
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

#: keys of earlier versions (:mod:`seamanip.scenarios.vocabulary`)
RENAMED = {
    "vehicle.rho_kg_m3": Renamed("environment.rho_kg_m3"),
    "initial.heading_deg": Renamed("initial.rpy_deg", "[0.0, 0.0, heading_deg]"),
    "simulation.output_dt_s": Renamed("outputs.dt_s"),
    "simulation.macro_step_s": Renamed("simulation.step_s"),
    "sensors.attitude_noise_rad": Renamed("sensors.attitude_noise_deg", "the value in degrees"),
    "sensors.rate_noise_rad_s": Renamed(
        "sensors.rate_noise_deg_s", "the gyro's value in deg/s (and joint_rate_noise_rad_s "
        "for the joint rates)"),
    "vehicle.surge_command": Renamed("control.thruster_signals",
                                     "[surge_command, -surge_command, 0.0]",
                                     lambda u: [u, -u, 0.0]),
}


class Control(ScenarioModel):
    """Thruster signals, held from the start until the autopilot's first tick.

    Without the autopilot they are held all the run; with it, its open-loop surge force is
    their thrust along the body x axis (bollard thrust of each signal).
    """

    thruster_signals: tuple[FiniteFloat, FiniteFloat, FiniteFloat] = param(
        (0.2, -0.2, 0.0), unit="1", description=THRUSTER_SIGNALS_PAPER000)

    @model_validator(mode="after")
    def _range(self) -> Control:
        check_thruster_signals(self.thruster_signals, field="thruster_signals")
        return self


class Environment(ScenarioModel):
    """The water."""

    rho_kg_m3: PositiveFloat = param(1025.0, unit="kg m-3", description="water density")


class Tether(ScenarioModel):
    """The tether (lumped-mass line, paper 000's 100 m) from a fixed surface point."""

    enabled: bool = param(True, description="include the tether")
    segments: PositiveInt = param(20, unit="1", description="number of segments", ge=2)
    top_ned_m: tuple[FiniteFloat, FiniteFloat, FiniteFloat] = param(
        (0.0, 0.0, 0.0), unit="m", description="fixed surface point, NED")


class Initial(ScenarioModel):
    """Initial state (hull at rest, platform at q = 0)."""

    position_ned_m: tuple[FiniteFloat, FiniteFloat, FiniteFloat] = param(
        (40.0, 0.0, 60.0), unit="m", description="hull origin, NED")
    rpy_deg: tuple[FiniteFloat, FiniteFloat, FiniteFloat] = param(
        (0.0, 0.0, 0.0), unit="deg", description="hull ZYX roll, pitch, yaw (NED/FRD); the "
        "autopilot holds this yaw")


class AutopilotCfg(ScenarioModel):
    """Heading and depth autopilot of the hull (10 Hz)."""

    enabled: bool = param(True, description="hold heading and depth")
    rate_hz: PositiveFloat = param(10.0, unit="Hz", description="sampling rate")
    heading_omega_rad_s: PositiveFloat = param(1.5, unit="rad s-1",
                                               description="heading loop bandwidth")
    depth_omega_rad_s: PositiveFloat = param(0.8, unit="rad s-1",
                                             description="depth loop bandwidth")


class Stabiliser(ScenarioModel):
    """Camera stabiliser on the platform's joint motors."""

    rate_hz: PositiveFloat = param(50.0, unit="Hz", description="sampling rate")
    kp_V_rad: NonNegativeFloat = param(300.0, unit="V rad-1", description="joint P gain")
    kd_V_s_rad: NonNegativeFloat = param(2.0, unit="V s rad-1", description="joint D gain")
    mode: Literal["hold", "point"] = param("hold", description="hold the initial world "
                                           "attitude, or point at target_ned_m")
    target_ned_m: tuple[FiniteFloat, FiniteFloat, FiniteFloat] = param(
        (60.0, 0.0, 62.0), unit="m", description="world target (mode 'point'), NED")


class Sensors(ScenarioModel):
    """Sensor errors (white noise per sample, seeded)."""

    attitude_noise_deg: NonNegativeFloat = param(float(np.rad2deg(1e-3)), unit="deg",
                                                 description="IMU attitude noise (per axis)")
    rate_noise_deg_s: NonNegativeFloat = param(float(np.rad2deg(2e-3)), unit="deg s-1",
                                               description="gyro noise")
    joint_rate_noise_rad_s: NonNegativeFloat = param(2e-3, unit="rad s-1",
                                                     description="joint rate noise")
    encoder_resolution_rad: NonNegativeFloat = param(
        2 * np.pi / 2**14, unit="rad", description="joint encoder step (14 bit)")
    delay_s: NonNegativeFloat = param(0.0, unit="s", description="IMU transport delay")
    seed: Seed = param(1, unit="1", description="noise seed")


class Simulation(ScenarioModel):
    """Fixed-step multirate integration."""

    duration_s: Duration = param(60.0, unit="s", description="simulated time")
    step_s: TimeStep = param(0.01, unit="s", description="macro step = base tick")


class Config(ScenarioModel):
    """Camera stabilisation on paper 000's tethered vehicle, locked vs stabilised."""

    kind: Literal["rov_camera_stabilised"] = "rov_camera_stabilised"
    description: str = ""
    control: Control = Control()
    environment: Environment = Environment()
    tether: Tether = Tether()
    initial: Initial = Initial()
    autopilot: AutopilotCfg = AutopilotCfg()
    stabiliser: Stabiliser = Stabiliser()
    sensors: Sensors = Sensors()
    simulation: Simulation = Simulation()
    outputs: Outputs = Outputs()

    @model_validator(mode="after")
    def _consistent(self) -> Config:
        s = self.simulation
        if s.step_s > 0.015:
            raise scenario_error("macro step beyond the RK4 stability of the thruster modes",
                                 "step_s <= 0.015", "simulation.step_s", s.step_s)
        for name, r in (("autopilot.rate_hz", self.autopilot.rate_hz),
                        ("stabiliser.rate_hz", self.stabiliser.rate_hz)):
            k = 1.0 / (r * s.step_s)
            if abs(k - round(k)) > 1e-9 or round(k) < 1:
                raise scenario_error("controller rate not an integer fraction of the tick "
                                     "rate 1/step_s", "rate = 1 / (k step_s)",
                                     name, r)
        n = self.outputs.dt_s / s.step_s
        if abs(n - round(n)) > 1e-9 * n:
            raise scenario_error("output step not a multiple of the macro step",
                                 "outputs.dt_s = k * simulation.step_s", "outputs.dt_s",
                                 self.outputs.dt_s)
        return self


def build(cfg: Config):
    """System, initial state and the controller factory.

    Parameters
    ----------
    cfg : Config
        The validated scenario.

    Returns
    -------
    (ROVSystem, ndarray, callable)
        ``controllers(lock: bool) -> list`` builds fresh controllers for one run.
    """
    from seamanip.actuators.thruster import thruster_steady_state
    from seamanip.control.autopilots import Autopilot, AxisLoop, pid_from_poles
    from seamanip.control.stabilise import CameraStabiliser
    from seamanip.systems import rov_system as rs

    system = rs.paper000_system(tether=cfg.tether.enabled, lock_roll_trim=False,
                                tether_segments=cfg.tether.segments,
                                tether_top=cfg.tether.top_ned_m, rho=cfg.environment.rho_kg_m3)
    x0 = rs.initial_state(system, cfg.initial.position_ned_m, np.deg2rad(cfg.initial.rpy_deg))
    rov = system.hull.rov
    rho = cfg.environment.rho_kg_m3
    # open-loop surge force: the bollard thrust of the held signals along body x
    surge = 0.0
    for th, u in zip(rov.thrusters, cfg.control.thruster_signals, strict=True):
        if th.direction[0] != 0.0:
            surge += float(th.direction[0]) * thruster_steady_state(th, u, 0.0,
                                                                     rho)["thrust_N"]
    M = rov.M.diagonal()
    a, st = cfg.autopilot, cfg.stabiliser

    def controllers(lock: bool) -> list:
        out = []
        if a.enabled:
            loops = [AxisLoop("heading", np.deg2rad(cfg.initial.rpy_deg[2]),
                              pid_from_poles(M[5], a.heading_omega_rad_s, 1.0, 10.0)),
                     AxisLoop("down", cfg.initial.position_ned_m[2],
                              pid_from_poles(M[2], a.depth_omega_rad_s, 1.0, 10.0))]
            out.append(Autopilot(rov, rho, loops, ("surge", "heave", "yaw"),
                                 rate_hz=a.rate_hz, buoyancy_feedforward=False,
                                 tau_bias={"surge": surge}))
        out.append(CameraStabiliser(system, rate_hz=st.rate_hz, kp=st.kp_V_rad,
                                    kd=st.kd_V_s_rad, mode=st.mode,
                                    target_point=st.target_ned_m if st.mode == "point"
                                    else None, lock=lock))
        return out

    return system, x0, controllers


def _sensors(cfg: Config):
    from seamanip.control.sensors import Sensor

    s = cfg.sensors
    att, rate = np.deg2rad(s.attitude_noise_deg), np.deg2rad(s.rate_noise_deg_s)
    return [Sensor("hull_quat", noise_std=att / 2, delay_s=s.delay_s),
            Sensor("rpy", noise_std=att, delay_s=s.delay_s),
            Sensor("position_ned", noise_std=0.01),
            Sensor("hull_rate", noise_std=rate, delay_s=s.delay_s),
            Sensor("q", resolution=s.encoder_resolution_rad),
            Sensor("qd", noise_std=s.joint_rate_noise_rad_s),
            Sensor("camera_position", noise_std=0.01)]


def camera_error(run, R_target) -> np.ndarray:
    """Camera attitude error vectors (world axes) [rad] against ``R_target`` per sample.

    Parameters
    ----------
    run : ClosedLoopResult
        A closed-loop run whose outputs hold ``camera_quat`` and ``camera_position``.
    R_target : ndarray (3, 3) or callable
        Desired camera attitude (camera axes to NED), fixed or ``camera_position -> R``.

    Returns
    -------
    ndarray, shape (n, 3)
        Rotation-vector error of each sample [rad], world axes.
    """
    from seamanip import frames as fr
    from seamanip.control.stabilise import rotation_error

    Rc = fr.quat_to_matrix(run.outputs["camera_quat"])
    if callable(R_target):
        Rt = np.array([R_target(p) for p in run.outputs["camera_position"]])
    else:
        Rt = np.broadcast_to(R_target, Rc.shape)
    return rotation_error(Rc, Rt)


def run(cfg: Config, ctx: RunContext) -> RunResult:
    """Run locked and stabilised; compare the camera attitude errors.

    Parameters
    ----------
    cfg : Config
    ctx : RunContext
        ``quick`` shortens each run to 4 s. Checkpoints (``ctx.checkpoint``) hold the
        locked case so far, then the locked case and the stabilised case so far over the
        stabilised case's samples (a prefix of the whole run's dataset, with the
        stabilised variables absent while the locked case runs).

    Returns
    -------
    RunResult
    """
    import time

    from seamanip.control.stabilise import simulate_rov_system
    from seamanip.scenarios.base import SimulationError
    from seamanip.sim.loop import SimulationDivergedError, StepTooLargeError

    system, x0, controllers = build(cfg)
    s = cfg.simulation
    T = min(s.duration_s, 4.0) if ctx.quick else s.duration_s
    runs: dict = {}
    walls: dict = {}
    for i, case in enumerate(("locked", "stabilised")):
        w0 = time.perf_counter()

        def prog(f: float, m: str = "", i: int = i, case: str = case) -> None:
            ctx.progress(0.5 * (i + f), f"{case}: {m}")

        def checkpoint(r, case: str = case) -> None:
            ctx.checkpoint(lambda: _results(cfg, {**runs, case: r}, {}, T)[0])

        try:
            runs[case] = simulate_rov_system(
                system, x0, controllers(case == "locked"), T, _sensors(cfg),
                macro_step=s.step_s, dt_out=cfg.outputs.dt_s, seed=cfg.sensors.seed,
                u0=np.asarray(cfg.control.thruster_signals, float),
                progress=prog, should_stop=ctx.should_stop, on_checkpoint=checkpoint,
                checkpoint_every_s=ctx.checkpoint_interval_s)
        except StepTooLargeError as e:
            raise SimulationError(f"{case}: {e}", "simulation.step_s",
                                  value=s.step_s, allowed=f"<= {e.bound:.4g} s") from None
        except SimulationDivergedError as e:
            part = e.partial
            keep = ({**runs, case: part} if part is not None and part.t.size else runs)
            raise SimulationError(
                f"{case}: {e}", "simulation.step_s", value=s.step_s,
                allowed="a smaller macro step or milder controller gains",
                partial=(lambda keep=keep: _results(cfg, keep, {}, T)[0]) if keep else None,
                time_s=e.t) from None
        walls[case] = time.perf_counter() - w0
        if not runs[case].complete:
            break
    ds, summary = _results(cfg, runs, walls, T)
    complete = all(r.complete for r in runs.values()) and len(runs) == 2
    # an interrupted run's figures are drawn by the scenario layer after it saved the data
    return RunResult(ds, summary, plot(ds) if complete else {}, complete=complete)


def _results(cfg: Config, runs: dict, walls: dict, T: float) -> tuple:
    """Dataset and summary of the runs made (over the samples every run has)."""
    from seamanip import frames as fr
    from seamanip.control.stabilise import look_at_rotation

    if cfg.stabiliser.mode == "point":
        tgt = np.asarray(cfg.stabiliser.target_ned_m, float)

        def R_target(p):
            return look_at_rotation(p, tgt)
    else:
        R_target = fr.quat_to_matrix(runs["locked"].outputs["camera_quat"][0])
    series = {}
    summary: dict = {"duration_s": float(T), "mode": cfg.stabiliser.mode}
    n = min(r.t.size for r in runs.values())
    t = runs["locked"].t[:n]
    for case, r in runs.items():
        e = camera_error(r, R_target)[:n]
        ang = np.linalg.norm(e, axis=1)
        rpy = r.outputs["hull_rpy"][:n]
        series[f"camera_error_{case}"] = (e, "rad", f"camera attitude error vector, {case} "
                                          "platform (world NED axes)", ("time", "axis"))
        series[f"camera_error_angle_{case}"] = (ang, "rad", f"camera attitude error angle, "
                                                f"{case}")
        series[f"hull_rpy_{case}"] = (rpy, "rad", f"hull roll, pitch, yaw (NED/FRD), {case}",
                                      ("time", "angle"))
        series[f"q_{case}"] = (r.outputs["q"][:n], "rad", f"platform joint angles, {case}",
                               ("time", "joint"))
        series[f"V_joint_{case}"] = (r.commands["V_joint"][:n], "V",
                                     f"joint motor voltages, {case}", ("time", "joint"))
        series[f"position_ned_{case}"] = (r.outputs["position_ned"][:n], "m",
                                          f"hull position NED, {case}", ("time", "axis"))
        if n == 0:
            continue
        summary[case] = {
            "camera_error_rms_deg": float(np.rad2deg(np.sqrt(np.mean(ang**2)))),
            "camera_error_max_deg": float(np.rad2deg(ang.max())),
            "camera_error_rms_roll_pitch_yaw_deg": np.rad2deg(np.sqrt(np.mean(e**2, axis=0)))
            .tolist(),
            "hull_rpy_range_deg": np.rad2deg(np.ptp(np.unwrap(rpy, axis=0), axis=0)).tolist(),
            "max_abs_joint_voltage_V": np.abs(r.commands["V_joint"][:n]).max(axis=0).tolist(),
            "depth_change_m": float(r.outputs["position_ned"][n - 1, 2]
                                    - r.outputs["position_ned"][0, 2]),
            "input_saturation_s": {k: float(v) for k, v in r.saturation_s.items()},
            "wall_time_s": walls.get(case),
        }
    if "stabilised" in summary and "locked" in summary:
        summary["rms_ratio_locked_over_stabilised"] = (
            summary["locked"]["camera_error_rms_deg"]
            / max(summary["stabilised"]["camera_error_rms_deg"], 1e-300))
    ds = time_series_dataset(t, series, {
        "axis": (["x", "y", "z"], "1", "NED axis"),
        "angle": (["roll", "pitch", "yaw"], "1", "ZYX Euler angle"),
        "joint": (["q1", "q2", "q3"], "1", "RMP joint")},
        attrs={"title": "paper 000 ROV: camera stabilisation, locked vs stabilised platform",
               "frames": "internal NED world, FRD body, ZYX Euler angles",
               "description": cfg.description})
    return ds, summary


def plot(dataset) -> dict:
    """Figure ``stabilisation``: camera error locked | stabilised, hull attitude below.

    Parameters
    ----------
    dataset : xarray.Dataset

    Returns
    -------
    dict of name -> Figure
    """
    from seamanip.scenarios.kinds._common import headless_pyplot

    plt = headless_pyplot()

    t = dataset["time"].values
    # each case's error on its own scale (the stabilised one is ~40x smaller); the hull rows
    # share theirs
    fig, ax = plt.subplots(2, 2, figsize=(12, 7.5), sharex=True, constrained_layout=True)
    ax[1, 1].sharey(ax[1, 0])
    cases = [c for c in ("locked", "stabilised") if f"camera_error_{c}" in dataset]
    for j, case in enumerate(cases):
        e = np.rad2deg(dataset[f"camera_error_{case}"].values)
        a = np.rad2deg(dataset[f"camera_error_angle_{case}"].values)
        for k, lab in enumerate(("north", "east", "down")):
            ax[0, j].plot(t, e[:, k], lw=0.9, label=f"error about {lab}")
        ax[0, j].plot(t, a, "k", lw=1.2, label="error angle")
        rms = np.sqrt(np.mean(a**2))
        ax[0, j].set_title(f"camera error, platform {case}\n(RMS {rms:.3g} deg)")
        ax[0, j].set_ylabel("camera attitude error [deg]")
        rpy = np.rad2deg(np.unwrap(dataset[f"hull_rpy_{case}"].values, axis=0))
        for k, lab in enumerate(("roll", "pitch", "yaw")):
            ax[1, j].plot(t, rpy[:, k], lw=0.9, label=f"hull {lab}")
        ax[1, j].set_title(f"hull attitude, platform {case} (ZYX, yaw unwrapped)")
        ax[1, j].set_xlabel("time [s]")
        ax[1, j].set_ylabel("hull angle [deg]")
    # one legend per row, outside the data (below the figure's panels)
    for r in range(2):
        h, lab = ax[r, 0].get_legend_handles_labels()
        ax[r, -1].legend(h, lab, fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0),
                         borderaxespad=0.0)
    fig.suptitle("camera stabilisation on the tethered ROV: world-frame error of the camera "
                 "(NED axes)")
    return {"stabilisation": fig}
