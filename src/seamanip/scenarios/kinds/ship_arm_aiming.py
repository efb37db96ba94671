"""Scenario kind ``ship_arm_aiming``: paper 001's arm kept aimed at a sea-surface target.

Paper 001's ship (Cummins time domain from the stored hydrodynamic database of the
water depth, the sea of its Table 3 — default the shallow case: 50 m, Hs = 2 m,
``wp = 0.50 rad/s`` — at the study's heading, via
:func:`seamanip.systems.ship_arm_study.simulate_case`) carries 2-DoF arm
(:class:`seamanip.systems.ship_arm.ShipArm`, on deck at midship by default). The arm must
keep its elevation link aimed at a fixed target on the calm sea surface. Three runs of the
same discrete computed-torque controller (:class:`seamanip.control.aiming.AimingController`,
50 Hz, motion-sensor noise and delay, encoder quantisation):

* ``undisturbed`` — ship at rest (the reference for the torques, as paper 001's Table 7);
  the servo aims from the rest pose and reads no motion sensor;
* ``tracking`` — ship moving, joint tracking alone (joint angles aimed from the ship at
  rest, no ship-motion information);
* ``feedforward`` — ship moving, inverse kinematics in the loop with feed-forward of the
  measured ship motion.

Summary: pointing error RMS / max per run (after ``settle_s``) and the ratio
tracking / feed-forward; joint torques (max |tau| and RMS per joint) and their increments
over the undisturbed run, in N m and %. Figure ``aiming``: pointing errors side by side and
the joint torques.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Literal

import numpy as np
from pydantic import model_validator

from seamanip.scenarios.base import RunContext, RunResult, ScenarioModel
from seamanip.scenarios.kinds._arm import ArmMassProperties
from seamanip.scenarios.schema import (
    Duration,
    FiniteFloat,
    NonNegativeFloat,
    PositiveFloat,
    Seed,
    TimeStep,
    param,
    scenario_error,
)
from seamanip.scenarios.vocabulary import Outputs, Renamed
from seamanip.sim.results import time_series_dataset

#: keys of earlier versions (:mod:`seamanip.scenarios.vocabulary`)
RENAMED = {
    "simulation.output_dt_s": Renamed("outputs.dt_s"),
    "sea.significant_wave_height_m": Renamed("sea.hs_m"),
}

JOINTS = ("azimuth", "elevation")
CASES = ("undisturbed", "tracking", "feedforward")


class Sea(ScenarioModel):
    """Sea state and ship motion (paper 001 Table 3; Cummins model)."""

    case_name: str = param("shallow", description="label of the sea case")
    depth_m: PositiveFloat = param(50.0, unit="m", description="water depth (a database for "
                                   "it must exist)")
    hs_m: PositiveFloat = param(2.0, unit="m", description="significant wave height")
    peak_frequency_rad_s: PositiveFloat = param(0.5, unit="rad s-1",
                                                description="JONSWAP peak frequency")
    heading_deg: FiniteFloat = param(135.0, unit="degree", description="wave heading (Z-up, "
                                     "propagation from +x towards +y); in the database")
    seed: Seed = param(20240601, unit="1", description="wave phase seed")
    lead_in_s: PositiveFloat = param(400.0, unit="s", description="discarded start-up")
    database_dir: str = param("", description="directory of <name>_h<depth>m.nc databases "
                              "(empty: the shipped ones)")


class Arm(ArmMassProperties):
    """Paper 001's arm on the ship, its mass properties and the target."""

    mount_zup_m: tuple[FiniteFloat, FiniteFloat, FiniteFloat] = param(
        (0.0, 0.0, 2.0), unit="m", description="DH frame 0 in the hull's Z-up frame "
        "(waterline z = 0)")
    variant: Literal["paper", "full"] = param("paper", description="Table 6 parameter set")
    target_zup_m: tuple[FiniteFloat, FiniteFloat, FiniteFloat] = param(
        (20.0, -20.0, 0.0), unit="m", description="target on the calm sea surface, Z-up "
        "world (x forward, y port at rest)")


class Controller(ScenarioModel):
    """Computed-torque joint servo."""

    rate_hz: PositiveFloat = param(50.0, unit="Hz", description="sampling rate")
    omega_n_rad_s: PositiveFloat = param(12.0, unit="rad s-1",
                                         description="joint error bandwidth")
    zeta: PositiveFloat = param(1.0, unit="1", description="joint error damping ratio")


class Sensors(ScenarioModel):
    """Motion sensor unit and encoders (white noise per sample, seeded)."""

    position_noise_m: NonNegativeFloat = param(0.01, unit="m", description="MRU position")
    attitude_noise_deg: NonNegativeFloat = param(0.02, unit="degree",
                                                 description="MRU roll/pitch/yaw")
    velocity_noise_m_s: NonNegativeFloat = param(0.005, unit="m s-1", description="MRU")
    rate_noise_deg_s: NonNegativeFloat = param(0.05, unit="degree s-1", description="MRU")
    acceleration_noise_m_s2: NonNegativeFloat = param(0.02, unit="m s-2", description="MRU")
    angular_acceleration_noise_deg_s2: NonNegativeFloat = param(
        0.1, unit="degree s-2", description="MRU (differentiated rates)")
    delay_s: NonNegativeFloat = param(0.01, unit="s", description="MRU transport delay")
    encoder_bits: int = param(16, unit="1", description="joint encoder resolution", ge=8,
                              le=32)
    joint_rate_noise_rad_s: NonNegativeFloat = param(1e-3, unit="rad s-1",
                                                     description="joint rate noise")
    seed: Seed = param(3, unit="1", description="sensor noise seed")


class Simulation(ScenarioModel):
    """Fixed-step run."""

    duration_s: Duration = param(60.0, unit="s", description="analysed window")
    settle_s: NonNegativeFloat = param(2.0, unit="s", description="initial part left out of "
                                       "the statistics (start-up of the servo)")
    step_s: TimeStep = param(0.02, unit="s", description="RK4 step (<= controller period)")


class Config(ScenarioModel):
    """Aiming paper 001's arm at a sea-surface target: tracking vs feed-forward."""

    kind: Literal["ship_arm_aiming"] = "ship_arm_aiming"
    description: str = ""
    sea: Sea = Sea()
    arm: Arm = Arm()
    controller: Controller = Controller()
    sensors: Sensors = Sensors()
    simulation: Simulation = Simulation()
    outputs: Outputs = Outputs()

    @model_validator(mode="after")
    def _consistent(self) -> Config:
        s = self.simulation
        if s.settle_s >= s.duration_s:
            raise scenario_error("settling time not shorter than the run", "settle_s < "
                                 "duration_s", "simulation.settle_s", s.settle_s)
        if s.step_s > 1.0 / self.controller.rate_hz + 1e-12:
            raise scenario_error("integration step longer than the controller period",
                                 "step_s <= 1 / rate_hz", "simulation.step_s", s.step_s)
        c = self.controller
        rho = sampled_servo_radius(c.omega_n_rad_s, c.zeta, 1.0 / c.rate_hz)
        if rho >= 1.0:
            w_max = c.rate_hz * min(1.0 / c.zeta, 4.0 * c.zeta)
            raise scenario_error(
                f"the sampled servo is unstable at {c.rate_hz:g} Hz (spectral radius "
                f"{rho:.3g} of its error dynamics under zero-order hold)",
                f"omega_n_rad_s < {w_max:.4g} (rate_hz * min(1 / zeta, 4 zeta)), or a higher "
                "controller.rate_hz", "controller.omega_n_rad_s", c.omega_n_rad_s)
        if self.sea.lead_in_s < 100.0:
            raise scenario_error("lead-in shorter than the study's 100 s excitation ramp",
                                 ">= 100 s", "sea.lead_in_s", self.sea.lead_in_s)
        return self


def sampled_servo_radius(omega_n: float, zeta: float, period: float) -> float:
    """Spectral radius of the computed-torque servo's error dynamics, sampled with ZOH.

    The controller makes the joint acceleration ``v = -omega_n^2 e - 2 zeta omega_n e'``
    from the state sampled every ``period`` and holds it: over one period
    ``e_{k+1} = e_k + T e'_k + T^2 v_k / 2``, ``e'_{k+1} = e'_k + T v_k``. The loop is stable
    iff the radius is below 1; by the Jury criterion this is ``zeta omega_n T < 1`` and
    ``omega_n T < 4 zeta`` (derived here; exact for the linearised joint, necessary for the
    arm, whose sensor delay and ship motion only add to it).

    Parameters
    ----------
    omega_n : float
        Error bandwidth [rad/s].
    zeta : float
        Error damping ratio [1].
    period : float
        Controller period ``1 / rate_hz`` [s].

    Returns
    -------
    float
        Largest eigenvalue magnitude of the one-period transition matrix.
    """
    kp, kd, T = omega_n**2, 2.0 * zeta * omega_n, period
    A = np.array([[1.0 - kp * T * T / 2.0, T - kd * T * T / 2.0], [-kp * T, 1.0 - kd * T]])
    return float(np.max(np.abs(np.linalg.eigvals(A))))


def ship_motion(cfg: Config, should_stop: Callable[[], bool] | None = None):
    """Cummins ship motion of the configured sea over the window (Z-up ShipMotion).

    Parameters
    ----------
    cfg : Config
        The validated scenario (``sea`` and ``arm`` sections; ``simulation.duration_s``
        sets the window).
    should_stop : callable, optional
        A run's stop request, polled during the Cummins integration.

    Returns
    -------
    ShipMotion
        Z-up ship motion on the window grid, time starting at 0 (one second longer than
        ``simulation.duration_s``).

    Raises
    ------
    seamanip.ship.cummins.SimulationStopped
        When ``should_stop()`` turned True before the motion was complete.
    """
    from seamanip.systems import ship_arm_study as st
    from seamanip.systems.ship_arm import ShipMotion

    sea = cfg.sea
    case = st.SeaCase(sea.case_name, sea.depth_m, sea.hs_m, sea.peak_frequency_rad_s)
    dur = cfg.simulation.duration_s + 1.0
    scfg = st.StudyConfig(cases=(case,), heading_deg=sea.heading_deg, seed=sea.seed,
                          lead_in_s=sea.lead_in_s, trajectory_duration_s=round(dur / 0.05)
                          * 0.05, mount_zup_m=cfg.arm.mount_zup_m, arm_variant=cfg.arm.variant)
    dbs = st.load_databases([sea.depth_m], directory=sea.database_dir or None)
    ds = st.simulate_case(scfg, case, dbs[float(sea.depth_m)], should_stop=should_stop)
    w = st.window(ds, scfg.trajectory_duration_s, scfg.dt_s)
    t = w["time"].values
    return ShipMotion.from_dataset(w.assign_coords(time=t - t[0]))


def _sensors(cfg: Config):
    from seamanip.control.sensors import Sensor

    s = cfg.sensors
    d = np.deg2rad
    std = ([s.position_noise_m] * 3 + [d(s.attitude_noise_deg)] * 3
           + [s.velocity_noise_m_s] * 3 + [d(s.rate_noise_deg_s)] * 3
           + [s.acceleration_noise_m_s2] * 3 + [d(s.angular_acceleration_noise_deg_s2)] * 3)
    return [Sensor("ship_pose", noise_std=tuple(std), delay_s=s.delay_s),
            Sensor("q", resolution=2 * np.pi / 2**s.encoder_bits),
            Sensor("qd", noise_std=s.joint_rate_noise_rad_s)]


def run_cases(cfg: Config, motion, progress=None, should_stop=None, checkpoint=None,
              checkpoint_every_s: float = 2.0) -> dict:
    """The three runs on a given ship motion (see module docstring).

    Parameters
    ----------
    cfg : Config
        The validated scenario.
    motion : ShipMotion
        Ship motion in the Z-up convention (from :func:`ship_motion`).
    progress : callable, optional
        ``progress(fraction, message)``.
    should_stop : callable, optional
        ``should_stop() -> bool``, polled to end the runs early.
    checkpoint : callable, optional
        ``checkpoint(runs_so_far)`` with the cases done and the running one so far (the
        same dict as returned), at most every ``checkpoint_every_s`` of wall time.
    checkpoint_every_s : float
        Wall time between two checkpoints [s].

    Returns
    -------
    dict
        case -> (ClosedLoopResult, tick times, torques at the ticks).
    """
    from seamanip import frames as fr
    from seamanip.control.aiming import (
        AimingController,
        ShipMotionSignal,
        aim_angles,
        arm_plant,
    )
    from seamanip.control.interface import simulate_closed_loop
    from seamanip.systems.ship_arm import ShipArm, ShipMotion

    links, payload = cfg.arm.library()
    arm = ShipArm(mount_zup=cfg.arm.mount_zup_m, variant=cfg.arm.variant, links=links,
                  payload=payload)
    chain = arm.chain(motion.reference_point)
    target = fr.zup_to_frd_vec(np.asarray(cfg.arm.target_zup_m, float))
    moving = ShipMotionSignal(motion)
    rest = ShipMotionSignal(ShipMotion.at_rest(motion.t, motion.reference_point))
    p0, R0, _, _ = rest.at(0.0)
    q_rest = aim_angles(chain, p0, R0, target)
    pS, RS, _, _ = moving.at(0.0)
    q_ship = aim_angles(chain, pS, RS, target)
    c, s = cfg.controller, cfg.simulation
    out = {}
    # undisturbed: the ship at rest, so the aim from the rest pose is exact and the servo
    # needs no motion-sensor input (paper 001's undisturbed arm; MRU noise not injected)
    for i, (case, sig, ff, q0) in enumerate((("undisturbed", rest, False, q_rest),
                                             ("tracking", moving, False, q_rest),
                                             ("feedforward", moving, True, q_ship))):
        ctrl = AimingController(chain, target, rate_hz=c.rate_hz, omega_n=c.omega_n_rad_s,
                                zeta=c.zeta, feedforward=ff, rest_pose=(p0, R0))

        def prog(f: float, m: str = "", i: int = i, case: str = case) -> None:
            if progress is not None:
                progress((i + f) / 3.0, f"{case}: {m}")

        from seamanip.scenarios.base import SimulationError
        from seamanip.sim.loop import SimulationDivergedError

        def entry(res):
            lg = res.logs["aiming"]
            return res, lg.t, lg.commands["tau"]

        def cp(res, case: str = case) -> None:
            checkpoint({**out, case: entry(res)})

        try:
            res = simulate_closed_loop(arm_plant(chain, sig, target), np.r_[q0, 0.0, 0.0],
                                       [ctrl], s.duration_s, _sensors(cfg), dt_out=cfg.outputs.dt_s,
                                       fixed_dt=s.step_s, seed=cfg.sensors.seed, progress=prog,
                                       should_stop=should_stop,
                                       on_checkpoint=None if checkpoint is None else cp,
                                       checkpoint_every_s=checkpoint_every_s)
        except SimulationDivergedError as e:
            from seamanip.control.interface import ClosedLoopResult

            keep = dict(out)
            p = e.partial
            if p is not None and p.t.size:
                keep[case] = entry(ClosedLoopResult(p.t, p.x, p.inputs, p.outputs, p.logs,
                                                    p.n_rhs, False))
            raise SimulationError(f"{case}: {e}", "controller.omega_n_rad_s",
                                  value=c.omega_n_rad_s,
                                  allowed="a servo bandwidth the RK4 step resolves "
                                  "(omega_n * step_s well below 2.8)", time_s=e.t,
                                  partial=(lambda keep=keep: dataset(cfg, keep, motion))
                                  if keep else None) from None
        out[case] = entry(res)
        if not res.complete:
            break
    return out


def summarise(cfg: Config, runs: dict) -> dict:
    """Pointing errors and torques per case (see module docstring).

    Parameters
    ----------
    cfg : Config
        The validated scenario (``simulation.settle_s`` is left out).
    runs : dict
        Output of :func:`run_cases`.

    Returns
    -------
    dict
        Per case RMS and peak pointing error [deg] and per-joint torque statistics [N m],
        plus ratios between the cases.
    """
    settle = cfg.simulation.settle_s
    summ: dict = {}
    for case, (res, tt, tau) in runs.items():
        e = np.rad2deg(res.outputs["pointing_error"][res.t >= settle, 0])
        tk = tau[tt >= settle]
        if not (e.size and tk.size):  # stopped (Ctrl-C) before the settling time
            summ[case] = {"pointing_error_rms_deg": None, "pointing_error_max_deg": None,
                          "torque": {j: {"max_abs_torque_Nm": None, "rms_torque_Nm": None}
                                     for j in JOINTS}}
            continue
        summ[case] = {
            "pointing_error_rms_deg": float(np.sqrt(np.mean(e**2))),
            "pointing_error_max_deg": float(e.max()),
            "torque": {j: {"max_abs_torque_Nm": float(np.abs(tk[:, k]).max()),
                           "rms_torque_Nm": float(np.sqrt(np.mean(tk[:, k] ** 2)))}
                       for k, j in enumerate(JOINTS)},
        }
    if "undisturbed" in summ:
        ref = summ["undisturbed"]["torque"]
        for case in summ:
            for j in JOINTS:
                d = summ[case]["torque"][j]
                for key in ("max_abs_torque_Nm", "rms_torque_Nm"):
                    if d[key] is None or ref[j][key] is None:
                        d[key.replace("_Nm", "_increment_Nm")] = None
                        d[key.replace("_Nm", "_increment_pct")] = None
                        continue
                    inc = d[key] - ref[j][key]
                    d[key.replace("_Nm", "_increment_Nm")] = inc
                    r0 = ref[j][key]
                    d[key.replace("_Nm", "_increment_pct")] = (
                        100.0 * inc / r0 if r0 > 1e-9 else None)  # None: zero reference
    if "tracking" in summ and "feedforward" in summ and None not in (
            summ["tracking"]["pointing_error_rms_deg"],
            summ["feedforward"]["pointing_error_rms_deg"]):
        summ["rms_ratio_tracking_over_feedforward"] = (
            summ["tracking"]["pointing_error_rms_deg"]
            / max(summ["feedforward"]["pointing_error_rms_deg"], 1e-300))
    summ["settle_s"] = settle
    return summ


def check_inputs(cfg: Config, scenario_path: object = None) -> None:
    """The sea's database file exists (``seamanip check`` runs this, as ``run`` would).

    Parameters
    ----------
    cfg : Config
        The validated scenario.
    scenario_path : Path, optional
        The scenario file (unused: ``sea.database_dir`` is taken as written).

    Raises
    ------
    ScenarioInputError
        Naming ``sea.depth_m`` (shipped databases) or ``sea.database_dir``.
    """
    from pathlib import Path

    from seamanip.scenarios.base import ScenarioInputError
    from seamanip.ship.bem import database_filename, shipped_database_path

    sea = cfg.sea
    if not sea.database_dir:
        try:
            shipped_database_path(sea.depth_m)
        except FileNotFoundError as e:
            raise ScenarioInputError(str(e), "sea.depth_m", value=sea.depth_m,
                                     allowed="50, 750 or 3000 (shipped), or "
                                     "sea.database_dir") from None
        return
    p = Path(sea.database_dir).expanduser() / database_filename(sea.depth_m)
    if not p.is_file():
        raise ScenarioInputError(f"no database {p.name} in {sea.database_dir}",
                                 "sea.database_dir", value=sea.database_dir,
                                 allowed=f"a directory holding {p.name}")


def run(cfg: Config, ctx: RunContext) -> RunResult:
    """Ship motion, then the three runs.

    Parameters
    ----------
    cfg : Config
    ctx : RunContext
        ``quick`` shortens the window to 5 s.

    Returns
    -------
    RunResult
    """
    if ctx.quick:
        cfg = cfg.model_copy(update={"simulation": cfg.simulation.model_copy(
            update={"duration_s": min(cfg.simulation.duration_s, 5.0)})})
    from seamanip.ship.cummins import SimulationStopped

    ctx.progress(0.0, "ship motion (Cummins)")
    try:
        motion = ship_motion(cfg, ctx.should_stop)
    except SimulationStopped:  # Ctrl-C during the ship motion: no result yet to keep
        raise KeyboardInterrupt from None

    def checkpoint(runs: dict) -> None:
        ctx.checkpoint(lambda: dataset(cfg, runs, motion))

    runs = run_cases(cfg, motion, ctx.progress, ctx.should_stop, checkpoint,
                     ctx.checkpoint_interval_s)
    summary = summarise(cfg, runs)
    ds = dataset(cfg, runs, motion)
    complete = all(r[0].complete for r in runs.values()) and len(runs) == 3
    # an interrupted run's figures are drawn by the scenario layer after it saved the data
    return RunResult(ds, summary, plot(ds) if complete else {}, complete=complete)


def dataset(cfg: Config, runs: dict, motion):
    """The results dataset of the runs made, over the samples every run has.

    Parameters
    ----------
    cfg : Config
        The validated scenario.
    runs : dict
        Output of :func:`run_cases` (or the part of it done so far).
    motion : ShipMotion
        The ship motion the runs used.

    Returns
    -------
    xarray.Dataset
        Per case pointing error, joint angles and torques; the ship motion at the samples.
    """
    n = min(r[0].t.size for r in runs.values())
    t = next(iter(runs.values()))[0].t[:n]
    series = {}
    for case, (res, _, _) in runs.items():
        series[f"pointing_error_{case}"] = (res.outputs["pointing_error"][:n, 0], "rad",
                                            f"pointing error, {case}")
        series[f"q_{case}"] = (res.x[:n, :2], "rad", f"joint angles, {case}", ("time", "joint"))
        series[f"tau_{case}"] = (res.commands["tau"][:n], "N m", f"joint torques, {case}",
                                 ("time", "joint"))
    ship = np.stack([np.interp(t, motion.t, a) for a in (
        *motion.pos.T, *motion.rpy.T)], axis=1)
    series["ship_motion"] = (ship, "1", "ship reference point position [m] and ZYX angles "
                             "[rad], paper 001 Z-up frame", ("time", "dof"))
    return time_series_dataset(t, series, {
        "joint": (list(JOINTS), "1", "arm joint"),
        "dof": (["surge", "sway", "heave", "roll", "pitch", "yaw"], "1", "ship dof")},
        attrs={"title": "paper 001 arm aimed at a sea-surface target",
               "sea_case": cfg.sea.case_name, "description": cfg.description})


def plot(dataset) -> dict:
    """Figure ``aiming``: pointing error per case side by side; joint torques below.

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
    cases = [c for c in CASES if f"pointing_error_{c}" in dataset]
    fig, ax = plt.subplots(2, len(cases), figsize=(4.2 * len(cases), 6.0), sharex=True,
                           squeeze=False)
    for j, case in enumerate(cases):
        e = np.rad2deg(dataset[f"pointing_error_{case}"].values)
        ax[0, j].plot(t, e, "k", lw=0.9)
        ax[0, j].set_title(f"{case}: pointing error (RMS {np.sqrt(np.mean(e**2)):.3g} deg)",
                           fontsize=9)
        ax[0, j].set_ylabel("deg")
        tau = dataset[f"tau_{case}"].values
        ax[1, j].plot(t, tau[:, 0], lw=0.9, label="azimuth")
        ax[1, j].plot(t, tau[:, 1] - np.median(tau[:, 1]), lw=0.9,
                      label=f"elevation - {np.median(tau[:, 1]):.0f} N m")
        ax[1, j].set_ylabel("N m")
        ax[1, j].set_xlabel("time [s]")
        ax[1, j].legend(fontsize=7)
    fig.tight_layout()
    return {"aiming": fig}
