"""Scenario kind ``ship_rov``: waves -> ship -> crane tip -> winch and umbilical -> ROV -> camera.

Issue 14's chain (:class:`seamanip.systems.ship_rov_chain.ShipRovChain`, physics and
declared simplifications in its module docstring and ``docs/ship_rov_chain.md``): paper
001's ship on its shipped 750 m database in a JONSWAP sea, station-kept (declared PD,
:mod:`seamanip.ship.station_keeping`) and computed up front (one-way coupling); the crane
tip's motion; paper 000's winch at the tip in one of three modes (``fixed`` length,
``passive`` gas-spring compensator in series, ``active`` heave compensation from a motion
sensor); the 100 m lumped-mass umbilical through the splash zone (the same wave
components as the ship); paper 000's ROV with its camera platform, a station-keeping
autopilot (position + heading; paper 000's vehicle has no sway thruster, so the axis
across its heading is not actuated: stated) and the camera stabiliser pointing at a world
target (:class:`seamanip.control.stabilise.CameraStabiliser`).

Two phases: ``deployed`` (hold station at depth) and ``lowering`` (pay out from just below
the surface to depth while the depth set-point follows).

Why a kind of its own rather than the ``assembly`` kind: the operability study sweeps the
sea state, the heading and the winch mode; sweep parameters are dotted table paths
(``sea.hs_m``) and the assembly kind keeps its bodies in arrays of tables
(``[[bodies]]``), which a dotted path cannot address. The blocks are the same.

Outputs (results.nc): tensions at the tip and at the vehicle (at the output samples and
their maxima/minima over each output interval from every half macro step), the end
segments' tensions (slack at the tip, the snatch hazard of the line over the A-frame,
is what the limits judge; slack at the vehicle's end and in the loose catenary of a
neutrally buoyant tethered vehicle, a slack-tether operation by design, are reported, not
judged), tip and vehicle motion, vehicle excursion from the station point,
camera pointing error (angle between the optical axis and the line of sight to the
target), winch length, line speed, electrical power and energy, compensator stroke.
Summary: their extremes after ``simulation.settle_s``, slack events and the snap loads
after them, and the verdict against ``[limits]``. Figures: tension time series with its
exceedance curve, excursion, camera error.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike
from pydantic import model_validator

from seamanip.scenarios.base import RunContext, RunResult, ScenarioInputError, ScenarioModel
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

Vec3 = tuple[FiniteFloat, FiniteFloat, FiniteFloat]

#: Safe working load of the default umbilical [N] (docs/operability.md: MBL / 3 with the
#: minimum breaking load estimated as EA x 2.4 %, the elongation at break of aramid fibre).
SWL_DEFAULT_N = 4000.0

#: Water density of the shipped ship database [kg m-3] (``HydroDatabase.rho``).
SHIP_DATABASE_RHO = 1025.0

#: Keys of earlier versions: an error naming the new key
#: (:mod:`seamanip.scenarios.vocabulary`).
RENAMED = {
    "simulation.output_dt_s": Renamed("outputs.dt_s"),
    "simulation.macro_step_s": Renamed("simulation.step_s"),
    "vehicle.heading_deg": Renamed("initial.rpy_deg", "[0.0, 0.0, heading_deg]",
                                   lambda h: [0.0, 0.0, h]),
    "sea.tp_s": Renamed("sea.peak_frequency_rad_s", "2 pi / tp_s",
                        lambda tp: 2.0 * np.pi / tp),
    "ship.lead_in_s": Renamed("sea.lead_in_s"),
    "ship.dt_s": Renamed("ship.step_s"),
    "umbilical.length_m": Renamed("tether.length_m"),
    "umbilical.segments": Renamed("tether.segments"),
    "umbilical": Renamed("tether"),
    "rho_kg_m3": Renamed("environment.rho_kg_m3"),
    "vehicle.rho_kg_m3": Renamed("environment.rho_kg_m3"),
}


class Sea(ScenarioModel):
    """The sea state (JONSWAP), the same components on the ship and the umbilical."""

    hs_m: NonNegativeFloat = param(2.0, unit="m", description="significant wave height "
                                   "(0: calm sea, still surface)")
    peak_frequency_rad_s: PositiveFloat = param(
        2.0 * np.pi / 8.0, unit="rad s-1", description="JONSWAP peak frequency (default: "
        "Tp = 8 s)")
    gamma: PositiveFloat = param(3.3, unit="1", description="JONSWAP peak enhancement")
    heading_deg: Literal[0.0, 45.0, 90.0, 135.0, 180.0] = param(
        135.0, unit="degree", description="direction the waves travel, counter-clockwise "
        "from the bow in the Z-up frame (0 following, 90 from starboard, 180 head seas): "
        "the database's headings")
    n_components: PositiveInt = param(60, unit="1", description="harmonic components")
    seed: Seed = param(1, description="random phases")
    jitter: bool = param(True, description="jittered frequencies (a sea that does not "
                         "repeat); false: a uniform grid, repeating every 2 pi / d omega")
    depth_m: Literal[750.0] = param(750.0, unit="m", description="water depth (the shipped "
                                    "750 m database)")
    # FiniteFloat, not PositiveFloat: pydantic keeps one bound of a kind, and the type's
    # Gt(0) would override the field's gt=30
    lead_in_s: FiniteFloat = param(100.0, unit="s", description="ship time discarded "
                                   "before the chain starts (> the 30 s ramp)", gt=30.0)

    @property
    def tp_s(self) -> float:
        """Peak period 2 pi / ``peak_frequency_rad_s`` [s].

        Returns
        -------
        float
        """
        return float(2.0 * np.pi / self.peak_frequency_rad_s)


class Ship(ScenarioModel):
    """Paper 001's ship: Cummins motions with station keeping, computed up front."""

    held: bool = param(False, description="hold the ship still (the tip at rest)")
    step_s: TimeStep = param(0.05, unit="s", description="Cummins step (computed up front)")
    roll_damping_ratio: NonNegativeFloat = param(0.05, unit="1",
                                                 description="added linear roll damping")
    station_keeping_periods_s: tuple[PositiveFloat, PositiveFloat, PositiveFloat] = param(
        (100.0, 100.0, 120.0), unit="s", description="surge, sway, yaw natural periods")


class Crane(ScenarioModel):
    """The overboarding point (A-frame sheave) on the ship."""

    tip_m: Vec3 = param((-10.0, 5.75, -10.0), unit="m", description="tip in the ship's "
                        "body frame FRD from midship at the waterline (z < 0: above water)")

    @model_validator(mode="after")
    def _above(self) -> Crane:
        if not self.tip_m[2] < 0.0:
            raise scenario_error("the crane tip is at or below the waterline",
                                 "z < 0 (FRD, z down: above the still-water level)",
                                 "tip_m", self.tip_m)
        return self


class Tether(ScenarioModel):
    """The lumped-mass umbilical (the default 15 mm line of :mod:`seamanip.tether`).

    Its top is the crane tip (``crane.tip_m``), so the section has no ``top_ned_m``.
    """

    length_m: PositiveFloat = param(100.0, unit="m", description="free length (deployed)")
    segments: PositiveInt = param(20, unit="1", description="number of lumped-mass "
                                  "segments", ge=2)


class Environment(ScenarioModel):
    """The water."""

    rho_kg_m3: PositiveFloat = param(
        SHIP_DATABASE_RHO, unit="kg m-3", description="water density of the umbilical and "
        "the vehicle (paper 000's vehicle is trimmed for it); the ship's shipped database "
        "is computed at 1025, so a moving ship needs 1025")


class Initial(ScenarioModel):
    """The vehicle's start attitude (its start position is ``vehicle.*offset_from_tip_m``)."""

    rpy_deg: Vec3 = param((0.0, 0.0, 90.0), unit="deg", description="start attitude, ZYX "
                          "roll, pitch, yaw (NED / FRD); the yaw is the heading the autopilot "
                          "holds")


class Compensator(ScenarioModel):
    """Passive heave compensator (gas spring + damper in series at the tip)."""

    natural_period_s: PositiveFloat = param(20.0, unit="s", description="natural period")
    stroke_m: PositiveFloat = param(6.0, unit="m", description="stroke")
    piston_mass_kg: PositiveFloat = param(50.0, unit="kg", description="rod and sheave")
    damping_ratio: NonNegativeFloat = param(0.1, unit="1", description="damper")
    piston_area_m2: PositiveFloat = param(2e-3, unit="m2", description="piston area")


class ActiveComp(ScenarioModel):
    """Active heave compensation: the motion sensor and the speed law."""

    rate_hz: PositiveFloat = param(100.0, unit="Hz", description="controller rate")
    noise_m_s: NonNegativeFloat = param(0.005, unit="m s-1", description="MRU noise")
    bias_m_s: FiniteFloat = param(0.01, unit="m s-1", description="MRU bias")
    delay_s: NonNegativeFloat = param(0.05, unit="s", description="MRU delay")
    length_gain_1_s: NonNegativeFloat = param(1.0 / 30.0, unit="s-1",
                                              description="slow length hold")


class WinchCfg(ScenarioModel):
    """Paper 000's winch at the tip."""

    mode: Literal["fixed", "passive", "active"] = param(
        "fixed", description="fixed length, passive compensator, active compensation")
    passive: Compensator = Compensator()
    active: ActiveComp = ActiveComp()


class Phase(ScenarioModel):
    """What the operation does."""

    type: Literal["deployed", "lowering"] = param("deployed", description="hold station "
                                                  "at depth, or pay out to depth")
    initial_length_m: PositiveFloat = param(20.0, unit="m",
                                            description="lowering: free length at the start")
    payout_speed_m_s: NonNegativeFloat = param(0.5, unit="m s-1",
                                               description="lowering: line speed")


class Vehicle(ScenarioModel):
    """Paper 000's ROV with its camera platform."""

    offset_from_tip_m: Vec3 = param((0.0, 40.0, 70.0), unit="m", description="deployed: "
                                    "start and station point relative to the tip at rest, "
                                    "NED")
    lowering_offset_from_tip_m: Vec3 = param(
        (0.0, 8.0, 15.0), unit="m", description="lowering: start relative to the tip, NED "
        "(just below the surface)")


class Control(ScenarioModel):
    """Thruster signals held from the start (until the autopilot's first tick, if on)."""

    thruster_signals: tuple[FiniteFloat, FiniteFloat, FiniteFloat] = param(
        (0.0, 0.0, 0.0), unit="1", description=THRUSTER_SIGNALS_PAPER000)

    @model_validator(mode="after")
    def _range(self) -> Control:
        check_thruster_signals(self.thruster_signals, field="thruster_signals")
        return self


class Autopilot(ScenarioModel):
    """Station keeping (position along the heading, depth, heading)."""

    enabled: bool = param(True, description="hold station")
    rate_hz: PositiveFloat = param(10.0, unit="Hz", description="sampling rate")
    bandwidth_rad_s: PositiveFloat = param(0.8, unit="rad s-1", description="loop bandwidth")


class Camera(ScenarioModel):
    """The camera stabiliser pointing at a world target."""

    enabled: bool = param(True, description="stabilise (else the servo holds q = 0)")
    target_from_tip_m: Vec3 = param((0.0, 55.0, 80.0), unit="m",
                                    description="target relative to the tip at rest, NED")
    rate_hz: PositiveFloat = param(50.0, unit="Hz", description="sampling rate")
    kp_V_rad: NonNegativeFloat = param(300.0, unit="V rad-1", description="joint P gain")
    kd_V_s_rad: NonNegativeFloat = param(2.0, unit="V s rad-1", description="joint D gain")


class Limits(ScenarioModel):
    """Operability limits (docs/operability.md)."""

    safe_working_load_N: PositiveFloat = param(SWL_DEFAULT_N, unit="N",
                                               description="umbilical SWL")
    excursion_m: PositiveFloat = param(2.0, unit="m", description="vehicle excursion in "
                                       "the axes the autopilot holds")
    camera_error_deg: PositiveFloat = param(0.5, unit="degree",
                                            description="camera pointing error")
    slack_tension_N: NonNegativeFloat = param(0.0, unit="N", description="the segment at "
                                              "the tip at or below this tension is slack")
    snap_window_s: PositiveFloat = param(5.0, unit="s",
                                         description="window after a slack event")


class Simulation(ScenarioModel):
    """The run loop."""

    duration_s: Duration = param(60.0, unit="s", description="simulated time")
    step_s: TimeStep = param(0.01, unit="s", description="macro step (the umbilical is "
                             "sub-cycled inside it)")
    settle_s: NonNegativeFloat = param(10.0, unit="s",
                                       description="start transient left out of the summary")
    implementation: Literal["fast", "reference"] = param("fast", description="same scheme")


class Config(ScenarioModel):
    """The ship -> crane -> umbilical -> ROV -> camera chain."""

    kind: Literal["ship_rov"] = "ship_rov"
    description: str = ""
    sea: Sea = Sea()
    ship: Ship = Ship()
    crane: Crane = Crane()
    environment: Environment = Environment()
    tether: Tether = Tether()
    winch: WinchCfg = WinchCfg()
    phase: Phase = Phase()
    vehicle: Vehicle = Vehicle()
    initial: Initial = Initial()
    control: Control = Control()
    autopilot: Autopilot = Autopilot()
    camera: Camera = Camera()
    limits: Limits = Limits()
    simulation: Simulation = Simulation()
    outputs: Outputs = Outputs()

    @model_validator(mode="after")
    def _consistent(self) -> Config:
        s = self.simulation
        n = self.outputs.dt_s / s.step_s
        if abs(n - round(n)) > 1e-9 * n or round(n) < 1:
            raise scenario_error("output step not a multiple of the macro step",
                                 "outputs.dt_s = k * simulation.step_s", "outputs.dt_s",
                                 self.outputs.dt_s)
        moving_ship = self.sea.hs_m > 0.0 and not self.ship.held
        if moving_ship and self.environment.rho_kg_m3 != SHIP_DATABASE_RHO:
            raise scenario_error("the ship's shipped database is computed for sea water of "
                                 f"{SHIP_DATABASE_RHO:g} kg m-3",
                                 f"{SHIP_DATABASE_RHO:g} (or ship.held = true, or hs_m = 0)",
                                 "environment.rho_kg_m3", self.environment.rho_kg_m3)
        # the rates of the controllers in the loop (an unused controller's rate is free)
        winch_loop = self.winch.mode == "active" or self.phase.type == "lowering"
        rates = [(n, r) for n, r, used in (
            ("autopilot.rate_hz", self.autopilot.rate_hz, self.autopilot.enabled),
            ("camera.rate_hz", self.camera.rate_hz, self.camera.enabled),
            ("winch.active.rate_hz", self.winch.active.rate_hz, winch_loop)) if used]
        for name, r in rates:
            k = 1.0 / (r * s.step_s)
            if abs(k - round(k)) > 1e-9 * k or round(k) < 1:
                raise scenario_error("rate not an integer fraction of 1/simulation.step_s",
                                     f"1/(k * {s.step_s:g} s)", name, r)
        if s.settle_s >= s.duration_s:
            raise scenario_error("the settling time leaves nothing to judge",
                                 "settle_s < duration_s", "simulation.settle_s", s.settle_s)
        lowering = self.phase.type == "lowering"
        off = np.asarray(self.vehicle.lowering_offset_from_tip_m if lowering
                         else self.vehicle.offset_from_tip_m, float)
        L0 = self.phase.initial_length_m if lowering else self.tether.length_m
        d = float(np.linalg.norm(off))
        if L0 <= d:
            field = "phase.initial_length_m" if lowering else "tether.length_m"
            raise scenario_error(f"the umbilical is shorter than the tip-to-vehicle distance "
                                 f"{d:.2f} m", f"> {d:.2f} m (or move the vehicle)", field, L0)
        if lowering and self.phase.initial_length_m >= self.tether.length_m:
            raise scenario_error("lowering starts longer than the final length",
                                 f"< tether.length_m = {self.tether.length_m}",
                                 "phase.initial_length_m", self.phase.initial_length_m)
        if self.crane.tip_m[2] - 0 >= 0:  # pragma: no cover - Crane validates
            raise scenario_error("crane tip below the waterline", "z < 0", "crane.tip_m",
                                 self.crane.tip_m)
        return self


# --------------------------------------------------------------------------- build
def _vehicle_part(cfg: Config, p0: np.ndarray) -> dict:
    """The ROV, its umbilical from the tip at ``p0`` and their initial state (no ship).

    :func:`build` calls it with the tip's position at the start of the ship's record;
    :func:`check_inputs` with the tip at rest (no Cummins run).

    Parameters
    ----------
    cfg : Config
    p0 : ndarray (3,)
        The umbilical's top (the crane tip), NED [m].

    Returns
    -------
    dict
        ``system`` (ROVSystem), ``x_rov`` (its initial state), ``q_ref``, and the build's
        quantities derived from ``cfg`` (``lowering, station, start, L_final, L0, rho, veh,
        tm, mode, winch_input, camera, rpy0, yaw, R0``).
    """
    from seamanip import frames as fr
    from seamanip.actuators.winch import Winch, WinchCommand
    from seamanip.ship.crane import CraneTip
    from seamanip.systems import rov_system as rs
    from seamanip.systems.rmp import paper000_rmp
    from seamanip.tether import lumped_mass as tl
    from seamanip.vehicles import rov as rv

    tip0 = np.asarray(CraneTip(tuple(cfg.crane.tip_m)).position, float)
    lowering = cfg.phase.type == "lowering"
    off = np.asarray(cfg.vehicle.lowering_offset_from_tip_m if lowering
                     else cfg.vehicle.offset_from_tip_m, float)
    station = tip0 + off  # relative to the tip at rest; the vehicle starts there
    start = station
    L_final = cfg.tether.length_m
    L0 = cfg.phase.initial_length_m if lowering else L_final
    rho = cfg.environment.rho_kg_m3
    rmp = paper000_rmp()
    veh = rs.paper000_vehicle_with_rmp(rmp, rho=rho)
    hull = rv.RovModel(veh, rv.Environment(rho=rho))
    tm = tl.TetherModel(n_segments=int(cfg.tether.segments), length=L0, rho_water=rho)
    mode = cfg.winch.mode
    winch_input = mode == "active" or lowering
    wcmd = WinchCommand("speed", 0.0) if winch_input else None
    camera = cfg.camera.enabled
    ctrl = None if camera else rs.JointController()
    system = rs.ROVSystem(hull, rmp, ctrl, tm, p0, L0, (), winch=Winch(), winch_command=wcmd)
    rpy0 = np.deg2rad(np.asarray(cfg.initial.rpy_deg, float))
    yaw = float(rpy0[2])
    R0 = fr.rpy_to_matrix(rpy0)
    try:
        x_rov = rs.initial_state(system, start, rpy0)
    except RuntimeError as e:
        raise ScenarioInputError(f"no static shape of the umbilical between the tip and the "
                                 f"vehicle ({e}); change the length or the vehicle offset",
                                 "tether.length_m", value=L0) from None
    zero = np.zeros(3)
    q_ref = None if camera else (lambda t: (zero, zero, zero))
    return {"lowering": lowering, "station": station, "start": start, "L_final": L_final,
            "L0": L0, "rho": rho, "veh": veh, "tm": tm, "mode": mode,
            "winch_input": winch_input, "camera": camera, "system": system, "rpy0": rpy0,
            "yaw": yaw, "R0": R0, "x_rov": x_rov, "q_ref": q_ref}


def check_inputs(cfg: Config, scenario_path: object = None) -> None:
    """A macro step above the chain's stable step (``seamanip check`` runs this).

    The bound is the vehicle part's ``max_stable_step()`` (RK4's real-axis bound of the
    stiffest mode of hull, platform, thrusters and winch; the umbilical sub-cycles), the
    bound the run loop refuses the step with, the same line printed. ``check`` takes it
    with the umbilical hanging from the tip at rest; ``run`` from the tip where the ship's
    record starts (its bound differs by the small change of the line's static shape; the
    run refuses on its own bound).

    Parameters
    ----------
    cfg : Config
        The validated scenario.
    scenario_path : Path, optional
        Unused (the ship database is the shipped one).

    Raises
    ------
    ScenarioInputError
        Naming ``simulation.step_s``, the mode and the bound.
    """
    from seamanip.scenarios.kinds._common import check_step
    from seamanip.ship.crane import CraneTip
    from seamanip.systems.rov_plant import RovPlant

    def make_plant() -> RovPlant:
        v = _vehicle_part(cfg, np.asarray(CraneTip(tuple(cfg.crane.tip_m)).position, float))
        return RovPlant(v["system"], v["q_ref"], np.asarray(cfg.control.thruster_signals, float),
                        implementation=cfg.simulation.implementation, x_ref=v["x_rov"])

    # the sea, the ship, the limits and the run's span do not enter the bound: a sweep's
    # cases over those share one computation
    key = "ship_rov" + cfg.model_dump_json(exclude={"sea", "ship", "limits", "outputs",
                                                    "simulation", "description"}) \
        + cfg.simulation.implementation
    check_step(cfg.simulation.step_s, key, make_plant)


def build(cfg: Config, should_stop: Callable[[], bool] | None = None):  # noqa: ANN201
    """The chain plant, its initial state, controllers, sensors and the station/target.

    Parameters
    ----------
    cfg : Config
    should_stop : callable, optional
        Polled during the ship's Cummins motion (Ctrl-C).

    Returns
    -------
    dict
        ``plant, x0, controllers, sensors, station (3,)`` (the start), ``station_at``
        (``t -> (n, 3)``: the station point over time; lowering: it follows the depth
        set-point), ``target (3,), tip0 (3,), field, ship`` (the ship dataset or None).
    """
    from seamanip import frames as fr
    from seamanip.actuators.heave_compensator import PassiveHeaveCompensator
    from seamanip.control import autopilots as ap
    from seamanip.control.heave_compensation import (
        ActiveHeaveCompensation,
        WinchSpeedController,
    )
    from seamanip.control.sensors import Sensor
    from seamanip.control.stabilise import CameraStabiliser
    from seamanip.ship.crane import CraneTip
    from seamanip.systems import rov_system as rs
    from seamanip.systems.ship_rov_chain import ShipRovChain, TopMotion, ship_tip_record
    from seamanip.tether import lumped_mass as tl
    from seamanip.tether.splash_zone import WaveField

    s = cfg.simulation
    tip = CraneTip(tuple(cfg.crane.tip_m))
    tip0 = np.asarray(tip.position, float)  # body FRD at rest = world NED
    sea = cfg.sea
    ship_ds = None
    if sea.hs_m == 0.0 or cfg.ship.held:
        top = TopMotion.fixed(tip0, s.duration_s)
        field = WaveField.regular(0.0, 0.8, depth=sea.depth_m) if sea.hs_m == 0.0 else None
    if sea.hs_m > 0.0:
        from seamanip.ship.rao import check_sea_coverage
        from seamanip.ship.station_keeping import StationKeeping
        from seamanip.systems.ship_arm_study import load_databases
        from seamanip.waves.sea import synthesise
        from seamanip.waves.spectra import Jonswap

        db = load_databases([sea.depth_m])[float(sea.depth_m)]
        spec = Jonswap(hs=sea.hs_m, tp=sea.tp_s, gamma=sea.gamma)
        try:
            check_sea_coverage(db, spec)
        except ValueError as e:
            raise ScenarioInputError(str(e), "sea.peak_frequency_rad_s",
                                     value=sea.peak_frequency_rad_s) from None
        rho = cfg.environment.rho_kg_m3
        if not cfg.ship.held and float(db.rho) != rho:  # pragma: no cover - Config checks
            raise ScenarioInputError(f"the ship database is computed at {db.rho:g} kg m-3",
                                     "environment.rho_kg_m3", value=rho,
                                     allowed=f"{db.rho:g}")
        w = np.asarray(db.excitation_omega, float)
        w_lo, w_hi = float(np.min(w[w > 0])), float(np.max(w))
        comps = synthesise(spec, int(sea.n_components), w_lo, w_hi,
                           heading=np.deg2rad(sea.heading_deg), depth=sea.depth_m,
                           seed=int(sea.seed), jitter=sea.jitter)
        Tsk = cfg.ship.station_keeping_periods_s
        top_s, field, ship_ds = ship_tip_record(
            db, comps, tip, s.duration_s, lead_in=sea.lead_in_s, dt=cfg.ship.step_s,
            roll_damping_ratio=cfg.ship.roll_damping_ratio,
            station_keeping=StationKeeping(period_surge=Tsk[0], period_sway=Tsk[1],
                                           period_yaw=Tsk[2]), should_stop=should_stop)
        if cfg.ship.held:
            ship_ds = None  # the waves act on the line, the ship is held still
        else:
            top = top_s
    p0 = top.state(0.0)[0]
    v = _vehicle_part(cfg, p0)
    lowering, station, start, L_final, L0, rho = (v["lowering"], v["station"], v["start"],
                                                  v["L_final"], v["L0"], v["rho"])
    veh, tm, mode, winch_input = v["veh"], v["tm"], v["mode"], v["winch_input"]
    camera, system, rpy0, yaw, R0 = v["camera"], v["system"], v["rpy0"], v["yaw"], v["R0"]
    x_rov, q_ref = v["x_rov"], v["q_ref"]
    phc = None
    if mode == "passive":
        import dataclasses

        base = rs._tether_inputs(system, x_rov[system.layout.pos], R0, np.zeros(6), x=x_rov)
        # the static pull with the line in air above the still surface (dry nodes)
        calm = WaveField.regular(0.0, 0.8, depth=sea.depth_m)
        el = tl.end_loads(tm, x_rov[system.layout.tether], tl.TetherInputs(
            base.top_pos, base.top_vel, base.bottom_pos, base.bottom_vel, base.current,
            base.length, 0.0, calm, 0.0))
        c = cfg.winch.passive
        W = el.top_end_load + c.piston_mass_kg * fr.G_PAPERS  # the gas holds rod and line
        M = c.piston_mass_kg + tm.line.mass_per_length * L_final
        phc = PassiveHeaveCompensator.from_design(
            W, M, c.natural_period_s, c.stroke_m, piston_area=c.piston_area_m2,
            damping_ratio=c.damping_ratio, piston_mass=c.piston_mass_kg)
        # the line's top hangs from the rod at mid-stroke: the static shape from there
        system = dataclasses.replace(system, tether_top=p0 + np.array([0.0, 0.0,
                                                                        0.5 * c.stroke_m]))
        x_rov = rs.initial_state(system, start, rpy0)
    plant = ShipRovChain(system, top, waves=field, compensator=phc, winch_input=winch_input,
                         q_ref=q_ref, u0=np.asarray(cfg.control.thruster_signals, float),
                         implementation=s.implementation, x_ref=x_rov)
    x0 = plant.initial_state(x_rov)
    controllers, sensors = [], []
    # lowering: the depth set-point follows the payout down to the deployed depth, the
    # station point moves with it
    d0 = float(start[2])
    d1 = float(tip0[2] + cfg.vehicle.offset_from_tip_m[2]) if lowering else d0
    v_d = (cfg.phase.payout_speed_m_s * (d1 - d0) / max(L_final - L0, 1e-9)
           if lowering else 0.0)

    def depth_sp(t: float) -> float:
        return min(d0 + v_d * t, d1) if v_d > 0 else d1

    def station_at(t: ArrayLike) -> np.ndarray:
        z = np.minimum(d0 + v_d * np.asarray(t, float), d1) if v_d > 0 else \
            np.full(np.shape(t), d1)
        return np.column_stack([np.full(np.shape(t), station[0]),
                                np.full(np.shape(t), station[1]), z])

    target = tip0 + np.asarray(cfg.camera.target_from_tip_m, float)
    if cfg.autopilot.enabled:
        Md = veh.M.diagonal()
        w = cfg.autopilot.bandwidth_rad_s
        # the horizontal axis along the heading (surge); the one across it is not actuated
        along = "east" if abs(np.sin(yaw)) > abs(np.cos(yaw)) else "north"
        k = 1 if along == "east" else 0
        if lowering:
            depth = depth_sp
            hold = float(start[k])
        else:
            depth = float(station[2])
            hold = float(station[k])
        loops = [ap.AxisLoop(along, hold, ap.pid_from_poles(Md[0], w), ref_omega=w / 2, mass=Md[0]),
                 ap.AxisLoop("down", depth, ap.pid_from_poles(Md[2], w), ref_omega=w / 2,
                          mass=Md[2]),
                 ap.AxisLoop("heading", yaw, ap.pid_from_poles(Md[5], w), ref_omega=w / 2,
                          mass=Md[5])]
        # the pilot trims for the umbilical's static pull on the vehicle (feed-forward of
        # its wrench at the start, body axes); the integrators take the rest
        Lr = system.layout
        base = rs._tether_inputs(system, x_rov[Lr.pos], R0, np.zeros(6), x=x_rov)
        calm = WaveField.regular(0.0, 0.8, depth=sea.depth_m)
        F = tl.end_loads(tm, x_rov[Lr.tether], tl.TetherInputs(
            base.top_pos, base.top_vel, base.bottom_pos, base.bottom_vel, base.current,
            base.length, 0.0, calm, 0.0)).bottom_force
        Fb = fr.rpy_to_matrix((0.0, 0.0, yaw)).T @ F
        Mb = np.cross(veh.tether_point, Fb)
        bias = {"surge": -float(Fb[0]), "heave": -float(Fb[2]), "yaw": -float(Mb[2])}
        controllers.append(ap.Autopilot(veh, rho, loops, ("surge", "heave", "yaw"),
                                        rate_hz=cfg.autopilot.rate_hz, tau_bias=bias,
                                        name="autopilot"))
        sensors += [Sensor("position_ned", noise_std=0.01), Sensor("rpy", noise_std=1e-3)]
    if camera:
        c = cfg.camera
        controllers.append(CameraStabiliser(system, rate_hz=c.rate_hz, kp=c.kp_V_rad,
                                            kd=c.kd_V_s_rad, mode="point",
                                            target_point=target, name="camera",
                                            implementation=s.implementation))
        sensors += [Sensor("hull_quat", noise_std=5e-4), Sensor("hull_rate", noise_std=2e-3),
                    Sensor("q", resolution=2 * np.pi / 2**14), Sensor("qd", noise_std=2e-3),
                    Sensor("camera_position", noise_std=0.01)]
    if winch_input:
        a = cfg.winch.active
        ahc = ActiveHeaveCompensation(sample_time=1.0 / a.rate_hz,
                                      length_gain=a.length_gain_1_s)
        controllers.append(WinchSpeedController(
            system.winch, ahc, L0, compensate=mode == "active",
            payout_speed=cfg.phase.payout_speed_m_s if lowering else 0.0,
            final_length=L_final if lowering else None, name="winch"))
        sensors += [Sensor("tip_velocity_z", noise_std=a.noise_m_s, bias=a.bias_m_s,
                           delay_s=a.delay_s), Sensor("winch_length")]
    return {"plant": plant, "x0": x0, "controllers": controllers, "sensors": sensors,
            "station": station, "station_at": station_at, "target": target, "tip0": tip0,
            "field": field, "ship": ship_ds}


# --------------------------------------------------------------------------- outputs
def _dataset(cfg: Config, b: dict, r) -> object:  # noqa: ANN001
    from seamanip import frames as fr
    from seamanip.actuators.winch import winch_power
    from seamanip.sim.results import time_series_dataset
    from seamanip.systems import rov_system as rs
    from seamanip.systems.rov_plant import rov_outputs
    from seamanip.tether import lumped_mass as tl

    plant = b["plant"]
    s = plant.model
    L = s.layout
    t = np.asarray(r.t, float)
    n = t.size
    tip = np.empty((n, 3))
    top_load = np.empty(n)
    veh_load = np.empty(n)
    min_seg = np.empty(n)
    first_seg = np.empty(n)
    last_seg = np.empty(n)
    pos = np.empty((n, 3))
    rpy = np.empty((n, 3))
    cam_err = np.empty(n)
    power = np.empty(n)
    length = r.x[:, L.winch][:, 1]
    line_speed = s.winch.drum_radius * r.x[:, L.winch][:, 0]
    target = b["target"]
    ws = r.inputs.get("winch_speed") if hasattr(r, "inputs") else None
    for i in range(n):
        x = r.x[i]
        xc = x[plant._ic] if plant.compensator is not None else None
        p_top, v_top = plant._top(float(t[i]), xc)
        tip[i] = plant.top.state(float(t[i]))[0]
        R = fr.quat_to_matrix(fr.quat_normalize(x[L.quat]))
        base = rs._tether_inputs(s, x[L.pos], R, x[L.nu], x=x)
        inp = tl.TetherInputs(p_top, v_top, base.bottom_pos, base.bottom_vel, base.current,
                              base.length, base.length_rate, plant.waves, float(t[i]))
        nf = tl.node_forces(s.tether, x[L.tether], inp)
        el = tl.end_loads(s.tether, x[L.tether], inp)
        top_load[i] = el.top_end_load
        veh_load[i] = el.bottom_end_load
        min_seg[i] = float(np.min(nf.tension))
        first_seg[i] = el.first_segment_tension
        last_seg[i] = el.last_segment_tension
        o = rov_outputs(s, x)
        pos[i] = o["position_ned"]
        rpy[i] = o["hull_rpy"]
        Rc = fr.quat_to_matrix(o["camera_quat"])
        los = target - o["camera_position"]
        c = float(Rc[:, 0] @ los / np.linalg.norm(los))
        cam_err[i] = float(np.arccos(np.clip(c, -1.0, 1.0)))
        cmd = plant.winch_command({"winch_speed": ws[i]} if ws is not None else {})
        power[i] = winch_power(s.winch, x[L.winch], cmd, el.first_segment_tension)["electrical"]
    energy = np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(t))])
    # extremes over each output interval from the half-macro-step log
    lg = np.array(plant.tension_log) if plant.tension_log else np.zeros((0, 7))
    if lg.size and n:  # a checkpoint's run ends before the log does: only its intervals
        lg = lg[lg[:, 0] <= t[-1] + 1e-9]
    tmax, tmin, vmax, vmin, fmin, lmin = (top_load.copy(), top_load.copy(), veh_load.copy(),
                                          veh_load.copy(), first_seg.copy(), last_seg.copy())
    if lg.size:
        idx = np.searchsorted(t, lg[:, 0] - 1e-9)
        idx = np.clip(idx, 0, n - 1)
        np.maximum.at(tmax, idx, lg[:, 1])
        np.minimum.at(tmin, idx, lg[:, 2])
        np.maximum.at(vmax, idx, lg[:, 3])
        np.minimum.at(vmin, idx, lg[:, 4])
        np.minimum.at(fmin, idx, lg[:, 5])
        np.minimum.at(lmin, idx, lg[:, 6])
    d = pos - b["station_at"](t)
    exc = np.linalg.norm(d, axis=1)
    yaw0 = np.deg2rad(cfg.initial.rpy_deg[2])
    across_dir = np.array([-np.sin(yaw0), np.cos(yaw0), 0.0])  # starboard of the heading
    across = d @ across_dir
    held = np.linalg.norm(d - across[:, None] * across_dir, axis=1)
    series = {
        "tip_position": (tip, "m", "crane tip position, NED", ("time", "axis")),
        "vehicle_position": (pos, "m", "vehicle origin position, NED", ("time", "axis")),
        "vehicle_rpy": (rpy, "rad", "vehicle roll, pitch, yaw (ZYX, NED/FRD)",
                        ("time", "angle")),
        "excursion": (exc, "m", "vehicle distance from its station point"),
        "excursion_held": (held, "m", "excursion in the axes the autopilot holds (along the "
                           "heading and depth)"),
        "excursion_across": (across, "m", "excursion across the heading (not actuated on "
                             "paper 000's vehicle: no sway thruster)"),
        "tension_tip": (top_load, "N", "end load of the umbilical at the tip |F_0|"),
        "tension_tip_max": (tmax, "N", "largest tip end load over the output interval "
                            "(every half macro step)"),
        "tension_tip_min": (tmin, "N", "smallest tip end load over the output interval"),
        "tension_vehicle": (veh_load, "N", "end load of the umbilical at the vehicle"),
        "tension_vehicle_max": (vmax, "N", "largest vehicle end load over the interval"),
        "tension_vehicle_min": (vmin, "N", "smallest vehicle end load over the interval"),
        "tip_segment_tension_min": (fmin, "N", "smallest tension of the segment at the tip "
                                    "over the output interval (every half macro step): "
                                    "slack when zero"),
        "vehicle_segment_tension_min": (lmin, "N", "smallest tension of the segment at the "
                                        "vehicle over the output interval"),
        "segment_tension_min": (min_seg, "N", "smallest tension of all segments at the "
                                "sample (interior slack of the catenary)"),
        "camera_error": (cam_err, "rad", "angle between the optical axis and the line of "
                         "sight to the target"),
        "winch_length": (length, "m", "free (paid-out) length"),
        "winch_line_speed": (line_speed, "m s-1", "line speed R omega (positive pays out)"),
        "winch_power": (power, "W", "winch electrical power V_a i"),
        "winch_energy": (energy, "J", "winch electrical energy since the start"),
        "q": (r.x[:, L.q], "rad", "platform joint angles", ("time", "joint")),
        "u": (r.inputs["u"], "1", "thruster signals", ("time", "thruster")),
    }
    if plant.compensator is not None:
        series["compensator_stroke"] = (r.x[:, plant._ic][:, 0], "m",
                                        "heave compensator rod extension s")
    if ws is not None:
        series["winch_speed_command"] = (np.asarray(ws).reshape(n, -1)[:, 0], "rad s-1",
                                         "drum speed reference")
    coords = {"axis": (["north", "east", "down"], "1", "NED axis"),
              "angle": (["roll", "pitch", "yaw"], "1", "Euler angle"),
              "joint": ([f"q{i + 1}" for i in range(s.rmp.n)], "1", "joint"),
              "thruster": ([th.name for th in s.hull.rov.thrusters], "1", "thruster")}
    return time_series_dataset(t, series, coords, attrs={
        "title": "ship -> crane -> umbilical -> ROV -> camera", "frames": "world NED, body FRD",
        "description": cfg.description, "winch_mode": cfg.winch.mode,
        "phase": cfg.phase.type, "safe_working_load_N": cfg.limits.safe_working_load_N,
        "excursion_limit_m": cfg.limits.excursion_m,
        "camera_error_limit_deg": cfg.limits.camera_error_deg,
        "settle_s": cfg.simulation.settle_s,
        **({"compensator_stroke_m": plant.compensator.stroke} if plant.compensator else {})})


def chain_summary(ds, lim: Limits, settle_s: float) -> dict:  # noqa: ANN001
    """Extremes after the settling time, slack events, snap loads and the verdict.

    Parameters
    ----------
    ds : xarray.Dataset
        :func:`run`'s dataset.
    lim : Limits
        The operability limits.
    settle_s : float
        Start transient left out [s].

    Returns
    -------
    dict
    """
    t = ds["time"].values
    k = t >= t[0] + settle_s
    dt = float(t[1] - t[0]) if t.size > 1 else 0.0
    tmax = ds["tension_tip_max"].values[k]
    tk = t[k]

    def events(tension: np.ndarray) -> tuple[np.ndarray, list[float]]:
        sk = tension[k] <= lim.slack_tension_N
        starts = np.flatnonzero(sk & ~np.concatenate([[False], sk[:-1]]))
        ends = np.flatnonzero(~sk & np.concatenate([[False], sk[:-1]]))
        snaps = []
        for i in starts:
            e = ends[ends > i]
            t_end = tk[e[0]] if e.size else tk[-1]
            w = (tk >= t_end) & (tk <= t_end + lim.snap_window_s)
            if np.any(w):
                snaps.append(float(tmax[w].max()))
        return sk, snaps

    smin = ds["tip_segment_tension_min"].values
    sk, snaps = events(smin)
    starts = np.flatnonzero(sk & ~np.concatenate([[False], sk[:-1]]))
    vsk, vsnaps = events(ds["vehicle_segment_tension_min"].values)
    vstarts = np.flatnonzero(vsk & ~np.concatenate([[False], vsk[:-1]]))
    cam = np.rad2deg(ds["camera_error"].values[k])
    exc = ds["excursion"].values[k]
    held = ds["excursion_held"].values[k]
    across = ds["excursion_across"].values[k]
    tip_z = ds["tip_position"].values[k, 2]
    veh = ds["vehicle_position"].values[k]
    out = {
        "tension_tip_max_N": float(tmax.max()),
        "tension_tip_min_N": float(ds["tension_tip_min"].values[k].min()),
        "tension_tip_mean_N": float(ds["tension_tip"].values[k].mean()),
        "tension_tip_std_N": float(ds["tension_tip"].values[k].std()),
        "tension_vehicle_max_N": float(ds["tension_vehicle_max"].values[k].max()),
        "tension_vehicle_min_N": float(ds["tension_vehicle_min"].values[k].min()),
        "tip_segment_tension_min_N": float(smin[k].min()),
        "slack_events": int(starts.size),
        "slack_time_s": float(np.sum(sk) * dt),
        "snap_load_max_N": float(max(snaps)) if snaps else 0.0,
        "vehicle_segment_tension_min_N": float(ds["vehicle_segment_tension_min"].values[k]
                                               .min()),
        "vehicle_slack_events": int(vstarts.size),
        "vehicle_slack_time_s": float(np.sum(vsk) * dt),
        "vehicle_snap_load_max_N": float(max(vsnaps)) if vsnaps else 0.0,
        "interior_slack_time_s": float(np.sum(ds["segment_tension_min"].values[k]
                                              <= lim.slack_tension_N) * dt),
        "tip_heave_std_m": float(np.std(tip_z)),
        "tip_heave_range_m": float(np.ptp(tip_z)),
        "vehicle_motion_std_m": np.std(veh, axis=0).tolist(),
        "excursion_max_m": float(exc.max()),
        "excursion_rms_m": float(np.sqrt(np.mean(exc**2))),
        "excursion_held_max_m": float(held.max()),
        "excursion_across_max_m": float(np.abs(across).max()),
        "camera_error_max_deg": float(cam.max()),
        "camera_error_rms_deg": float(np.sqrt(np.mean(cam**2))),
        "winch_line_speed_max_m_s": float(np.abs(ds["winch_line_speed"].values[k]).max()),
        "winch_power_max_W": float(ds["winch_power"].values[k].max()),
        "winch_energy_J": float(ds["winch_energy"].values[-1]),
        "winch_length_final_m": float(ds["winch_length"].values[-1]),
    }
    if "compensator_stroke" in ds:
        st = ds["compensator_stroke"].values[k]
        out["compensator_stroke_range_m"] = [float(st.min()), float(st.max())]
        out["compensator_at_end_stop_s"] = float(np.sum((st <= 0.0) | (st >= float(
            ds.attrs.get("compensator_stroke_m", np.inf)))) * (t[1] - t[0]))
    checks = {
        "tension_below_swl": out["tension_tip_max_N"] < lim.safe_working_load_N
        and out["tension_vehicle_max_N"] < lim.safe_working_load_N,
        "no_slack": out["slack_events"] == 0,
        # the axes the vehicle can hold; the drift across its heading (no sway thruster on
        # paper 000's vehicle) is reported, not judged (docs/operability.md)
        "excursion_within_limit": out["excursion_held_max_m"] < lim.excursion_m,
        "camera_within_limit": out["camera_error_max_deg"] < lim.camera_error_deg,
    }
    for k_, v in checks.items():  # flat 1/0 values: the sweep combines numbers
        out[f"check_{k_}"] = int(bool(v))
    out["operable"] = int(all(checks.values()))
    return out


def run(cfg: Config, ctx: RunContext) -> RunResult:
    """Build the chain and run it through the one run loop.

    Parameters
    ----------
    cfg : Config
    ctx : RunContext
        ``quick`` shortens the run to 15 s.

    Returns
    -------
    RunResult
    """
    from seamanip.scenarios.kinds._common import run_loop

    s = cfg.simulation
    if ctx.quick:
        cfg = cfg.model_copy(update={"simulation": s.model_copy(update={
            "duration_s": min(s.duration_s, 15.0), "settle_s": min(s.settle_s, 5.0)})})
        s = cfg.simulation
    w0 = time.perf_counter()
    from seamanip.ship.cummins import SimulationStopped

    try:
        b = build(cfg, ctx.should_stop)
    except SimulationStopped:  # Ctrl-C during the ship motion: no result yet to keep
        raise KeyboardInterrupt from None
    w_build = time.perf_counter() - w0

    def to_dataset(rr):  # noqa: ANN001, ANN202
        return _dataset(cfg, b, rr)

    w0 = time.perf_counter()
    r = run_loop(b["plant"], b["x0"], s.duration_s, ctx, to_dataset,
                 step_field="simulation.step_s", step_value=s.step_s,
                 dt_out=cfg.outputs.dt_s, method="fixed", step=s.step_s,
                 controllers=b["controllers"], sensors=b["sensors"], record_outputs=False)
    wall = time.perf_counter() - w0
    ds = to_dataset(r)
    summary = {"simulated_time_s": float(r.t[-1]), "wall_time_s": wall,
               "build_wall_time_s": w_build,
               "real_time_factor": float(r.t[-1] / wall) if wall > 0 else None,
               "winch_mode": cfg.winch.mode, "phase": cfg.phase.type,
               "hs_m": cfg.sea.hs_m, "heading_deg": cfg.sea.heading_deg,
               "safe_working_load_N": cfg.limits.safe_working_load_N,
               "input_saturation_s": {k: float(v) for k, v in r.saturation_s.items()}}
    if r.t[-1] > s.settle_s + cfg.outputs.dt_s:
        summary.update(chain_summary(ds, cfg.limits, s.settle_s))
    # figures are drawn by the scenario layer from plot(dataset) when wanted (not in sweeps)
    return RunResult(ds, summary, complete=r.complete)


def plot(dataset) -> dict:  # noqa: ANN001
    """Figures: tension with its exceedance curve, vehicle excursion, camera error.

    Parameters
    ----------
    dataset : xarray.Dataset
        As returned by :func:`run` (or read from ``results.nc``).

    Returns
    -------
    dict
        ``name -> Figure``.
    """
    from seamanip.scenarios.kinds._common import headless_pyplot

    plt = headless_pyplot()
    t = dataset["time"].values
    settle = float(dataset.attrs.get("settle_s", 0.0))
    swl = dataset.attrs.get("safe_working_load_N")
    figs = {}
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5), constrained_layout=True,
                           gridspec_kw={"width_ratios": [2.2, 1]})
    ax[0].fill_between(t, dataset["tension_tip_min"].values, dataset["tension_tip_max"].values,
                       color="C0", alpha=0.3, lw=0)
    ax[0].plot(t, dataset["tension_tip"].values, color="C0", lw=0.8, label="at the tip")
    ax[0].plot(t, dataset["tension_vehicle"].values, color="C1", lw=0.8,
               label="at the vehicle")
    if swl:
        ax[0].axhline(float(swl), color="C3", ls="--", lw=1, label="safe working load")
    ax[0].axvspan(t[0], t[0] + settle, color="0.9", zorder=-1)
    ax[0].set_xlabel("time [s]")
    ax[0].set_ylabel("end load [N]")
    ax[0].set_title("umbilical tension (band: extremes between samples)")
    ax[0].legend(fontsize=8)
    k = t >= t[0] + settle
    for name, col in (("tension_tip_max", "C0"), ("tension_vehicle_max", "C1")):
        v = np.sort(dataset[name].values[k])[::-1]
        p = np.arange(1, v.size + 1) / (v.size + 1)
        ax[1].semilogy(v, p, color=col, label=name.replace("_max", "").replace("_", " "))
    if swl:
        ax[1].axvline(float(swl), color="C3", ls="--", lw=1)
    ax[1].set_xlabel("tension [N]")
    ax[1].set_ylabel("exceedance probability")
    ax[1].set_title("exceedance (after settling)")
    ax[1].legend(fontsize=8)
    for a in ax:
        a.grid(alpha=0.3)
    figs["tension"] = fig
    fig, ax = plt.subplots(2, 1, sharex=True, figsize=(10, 6), constrained_layout=True)
    ax[0].plot(t, dataset["excursion"].values, color="C2", label="3-D")
    if "excursion_held" in dataset:
        ax[0].plot(t, dataset["excursion_held"].values, color="C0", lw=1,
                   label="held axes (along heading, depth)")
        ax[0].plot(t, dataset["excursion_across"].values, color="C7", lw=1,
                   label="across the heading (not actuated)")
    lim = dataset.attrs.get("excursion_limit_m")
    if lim:
        ax[0].axhline(float(lim), color="C3", ls="--", lw=1, label="limit")
    ax[0].legend(fontsize=8)
    ax[0].set_ylabel("excursion [m]")
    ax[0].set_title("vehicle distance from its station point")
    tip = dataset["tip_position"].values
    ax[1].plot(t, tip[:, 2] - tip[0, 2], label="tip heave (down +)")
    ax[1].plot(t, dataset["winch_length"].values - dataset["winch_length"].values[0],
               label="paid-out length change")
    if "compensator_stroke" in dataset:
        st = dataset["compensator_stroke"].values
        ax[1].plot(t, st - st[0], label="compensator stroke change")
    ax[1].set_ylabel("[m]")
    ax[1].set_xlabel("time [s]")
    ax[1].legend(fontsize=8)
    for a in ax:
        a.grid(alpha=0.3)
    figs["excursion"] = fig
    fig, ax = plt.subplots(figsize=(10, 3.5), constrained_layout=True)
    ax.plot(t, np.rad2deg(dataset["camera_error"].values), color="C4")
    lim = dataset.attrs.get("camera_error_limit_deg")
    if lim:
        ax.axhline(float(lim), color="C3", ls="--", lw=1, label="limit")
        ax.legend(fontsize=8)
    ax.axvspan(t[0], t[0] + settle, color="0.9", zorder=-1)
    ax.set_yscale("log")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("pointing error [deg]")
    ax.set_title("camera: angle between the optical axis and the line of sight to the target")
    ax.grid(alpha=0.3)
    figs["camera_error"] = fig
    return figs
