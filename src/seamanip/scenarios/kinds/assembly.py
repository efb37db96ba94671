"""Scenario kind ``assembly``: a system composed, by name, from the blocks in a scenario file.

A file lists

* ``[[bodies]]``: a vehicle (``type = "vehicle"``, from the catalogue: paper 000's ROV or
  the BlueROV2 Heavy; its start pose, locked DOFs, held thruster signals) or a ship
  (``type = "ship"``: paper 001's hull on its shipped Capytaine database, moved by the
  Cummins equation in a JONSWAP sea);
* ``[[chains]]``: an arm or platform mounted on a named body at a pose: paper 000's camera
  platform (``catalogue = "paper000_platform"``) or any DH table with link bodies, with its
  joint drives and, optionally, a servo (the drives' position loop) following a reference;
* ``[[tethers]]``: a lumped-mass tether between a fixed point (``top = "fixed"``) and a
  named vehicle, optionally paid out by a winch at the top;
* ``[[controllers]]``: controllers in the run loop wired to a named body's inputs
  (``heading_depth``: the vehicle autopilot of :class:`seamanip.control.autopilots.Autopilot`
  on measured position and attitude; it also holds roll and pitch level on vehicles with
  at least six thrusters);
* ``[simulation]``: the run loop's settings.

Every name is checked: unknown or duplicate names, a chain mounted on a missing body, a
tether attached to a point that does not exist or from a body to itself, a controller wired
to a missing body or input, each a one-line error naming the field.

What is composed (declared): one vehicle with at most one chain and one tether from a fixed
point (:class:`seamanip.systems.rov_plant.RovPlant`: the hull and chain solved together, the
tether sub-cycled), or one ship with one chain on its deck
(:class:`seamanip.systems.ship_chain.ShipChainPlant`: the ship's motion from the Cummins
equation drives the chain's base). Several vehicles, a tether whose top rides on a ship, and
chains mounted on chains are refused with a message saying so.
"""

from __future__ import annotations

from typing import Annotated, Literal

import numpy as np
from pydantic import Discriminator, Tag, model_validator

from seamanip.scenarios.base import RunContext, RunResult, ScenarioModel
from seamanip.scenarios.schema import (
    AbsoluteTolerance,
    AngleDeg,
    Duration,
    FiniteFloat,
    HeadingDeg,
    InertiaMatrix3,
    NonNegativeFloat,
    PositiveFloat,
    PositiveInt,
    RelativeTolerance,
    Seed,
    TimeStep,
    param,
    scenario_error,
)
from seamanip.scenarios.vocabulary import (
    THRUSTER_SIGNALS,
    Outputs,
    Renamed,
    check_thruster_signals,
)

_DOF = ("surge", "sway", "heave", "roll", "pitch", "yaw")

#: ``seamanip init assembly`` writes this (every section and key commented).
#: keys of earlier versions (:mod:`seamanip.scenarios.vocabulary`)
RENAMED = {
    "bodies[].rho_kg_m3": Renamed("environment.rho_kg_m3"),
    "bodies[].heading_deg": Renamed("bodies[].rpy_deg", "[0.0, 0.0, heading_deg]"),
    "bodies[].sea.significant_wave_height_m": Renamed("bodies[].sea.hs_m"),
    "simulation.output_dt_s": Renamed("outputs.dt_s"),
    "simulation.macro_step_s": Renamed("simulation.step_s"),
}

TEMPLATE = """\
# seamanip scenario, kind 'assembly': a system composed from named blocks.
# Written by `seamanip init`. Check with `seamanip check FILE`, run with
# `seamanip run FILE --out DIR`. Names tie the sections together: a chain is mounted on
# a body by its name, a tether's running end is on a vehicle by its name, a controller
# writes a vehicle's thruster signals by the vehicle's name. Units: SI, angles in degrees
# only where a key ends in _deg. Frames: world NED (z down), body FRD.
kind = "assembly"
description = "a vehicle with its camera platform on a tether, heading/depth autopilot"

# One body: a vehicle (catalogue 'paper000' or 'bluerov2_heavy') or a ship
# (type = "ship", catalogue 'paper001', with a [bodies.sea] table: depth_m 50/750/3000,
# hs_m, peak_frequency_rad_s, gamma, heading_deg, seed, lead_in_s).
[[bodies]]
name = "rov"
type = "vehicle"
catalogue = "paper000"
position_ned_m = [40.0, 0.0, 60.0]   # start position [m], NED (z = depth, down > 0)
rpy_deg = [0.0, 0.0, 0.0]           # start attitude [deg]: ZYX roll, pitch, yaw
locked_dofs = []                    # e.g. ["roll", "pitch"]: body velocity components held at 0
thruster_signals = [0.0, 0.0, 0.0]  # held from the start, in [-1, 1], the vehicle's thruster order
                                    # (paper000: [left, right, vertical]; [a, -a, 0] = forward)

# One chain on the body: catalogue 'paper000_platform', or DH rows ([[chains.dh]] with
# a_m, alpha_deg, d_m, theta_deg, joint_type, mass_kg, com_m, inertia_kg_m2).
[[chains]]
name = "platform"
mount = "rov"                       # the body carrying it
catalogue = "paper000_platform"
mount_position_m = [0.0, 0.0, 0.0]  # chain base in the body frame [m] (FRD)
mount_rpy_deg = [0.0, 0.0, 0.0]     # chain base attitude in the body frame [deg] (ZYX)

[chains.drives]                     # the same DC motor and gear on every joint
motor_power_W = 100.0
motor_voltage_V = 24.0
motor_rpm = 3000.0
gear_ratio = 200.0
gear_coulomb_Nm = 1.0
gear_viscous_Nms = 0.5
friction = true                     # stick-slip joint friction

[chains.servo]                      # the drives' position loop (omit for voltage inputs)
kp_V_rad = 300.0
ki_V_rad_s = 600.0
kd_V_s_rad = 0.0
feedforward = true                  # computed-torque feed-forward of the coupled model

[chains.servo.reference]            # q = offset + amplitude sin(omega t), one value per joint
amplitude_rad = [0.5235987755982988, 0.0, 0.0]
omega_rad_s = [0.5, 0.0, 0.0]
offset_rad = [0.0, 0.0, 0.0]

# A lumped-mass tether from a fixed point to the vehicle (optional).
[[tethers]]
name = "umbilical"
top = "fixed"
top_ned_m = [0.0, 0.0, 0.0]         # top point [m], NED
bottom = "rov"                      # the vehicle carrying the running end
length_m = 100.0                    # free length [m]
segments = 20
winch = true                        # a winch at the top keeps the free length

# Controllers in the loop (optional): the heading/depth autopilot writes the thruster signals.
[[controllers]]
name = "autopilot"
type = "heading_depth"
body = "rov"
heading_deg = 0.0
depth_m = 60.0                      # depth set-point [m] (down > 0)
surge_force_N = 0.0                 # open-loop surge force added to the demand [N]
rate_hz = 20.0                      # an integer fraction of 1 / simulation.step_s
bandwidth_rad_s = 0.6

# [environment]
# rho_kg_m3 = 1025.0                # water density (default: the vehicle's design water)

[simulation]
duration_s = 30.0
method = "multirate"                # fixed macro step, the tether sub-cycled
step_s = 0.01                       # at most the system's stable step (checked, named if not)
winch_subcycle = false              # the winch drum in the tether's sub-cycle

[outputs]
dt_s = 0.1                          # output interval [s], a multiple of simulation.step_s
figures = true
"""

Vec3 = tuple[FiniteFloat, FiniteFloat, FiniteFloat]


class VehicleBody(ScenarioModel):
    """A vehicle from the catalogue."""

    name: str = param(description="name other sections refer to")
    type: Literal["vehicle"] = "vehicle"
    catalogue: Literal["paper000", "bluerov2_heavy"] = param(
        "paper000", description="vehicle: paper 000's ROV or the BlueROV2 Heavy")
    file: str = param(
        "", description="UUV Simulator / DAVE hydrodynamic parameters (xacro, URDF, SDF or "
        "YAML; path relative to this scenario file): mass, inertia, added mass, damping, "
        "volume and centres from the file, the thrusters of the catalogue vehicle")
    neutral: bool = param(True, description="paper000 with its platform: total mass = rho V")
    level: bool = param(True, description="paper000 with its platform: CG under the CB")
    locked_dofs: tuple[Literal["surge", "sway", "heave", "roll", "pitch", "yaw"], ...] = param(
        (), description="hull DOFs held at zero (FRD body velocity components)")
    position_ned_m: Vec3 = param((0.0, 0.0, 10.0), unit="m", description="start, NED")
    rpy_deg: Vec3 = param((0.0, 0.0, 0.0), unit="deg",
                          description="start attitude: ZYX roll, pitch, yaw (NED/FRD)")
    thruster_signals: tuple[FiniteFloat, ...] = param(
        (), unit="1", description="held from the start (default zeros; a controller may "
        "write them): " + THRUSTER_SIGNALS)

    @model_validator(mode="after")
    def _signals(self) -> VehicleBody:
        check_thruster_signals(self.thruster_signals, field="thruster_signals")
        return self


class Sea(ScenarioModel):
    """The ship's sea state (JONSWAP)."""

    depth_m: Literal[50.0, 750.0, 3000.0] = param(
        50.0, unit="m", description="water depth (a shipped database exists for 50/750/3000)")
    hs_m: PositiveFloat = param(2.0, unit="m", description="significant wave height")
    peak_frequency_rad_s: PositiveFloat = param(0.5, unit="rad s-1", description="peak")
    gamma: PositiveFloat = param(3.3, unit="1", description="JONSWAP peak enhancement")
    heading_deg: HeadingDeg = param(135.0, unit="degree",
                                    description="wave heading relative to the bow")
    seed: Seed = param(20240601, description="random phases")
    lead_in_s: PositiveFloat = param(400.0, unit="s", description="discarded start-up", ge=100)


class ShipBody(ScenarioModel):
    """Paper 001's ship, moved by the sea."""

    name: str = param(description="name other sections refer to")
    type: Literal["ship"] = "ship"
    catalogue: Literal["paper001"] = param("paper001", description="paper 001's hull")
    database: str = param(
        "", description="a hydrodynamic database file of the hull (Capytaine .nc, WAMIT .1/"
        ".3/.hst, Nemoh, BEMIO .h5; path relative to this scenario file); default the "
        "shipped one of sea.depth_m")
    sea: Sea = Sea()


def _body_type(v: object) -> str:
    if isinstance(v, dict):
        return str(v.get("type", "vehicle"))
    return str(getattr(v, "type", "vehicle"))


Body = Annotated[Annotated[VehicleBody, Tag("vehicle")] | Annotated[ShipBody, Tag("ship")],
                 Discriminator(_body_type)]


class DHRow(ScenarioModel):
    """One DH row with its link body."""

    a_m: FiniteFloat = param(0.0, unit="m", description="link length")
    alpha_deg: AngleDeg = param(0.0, unit="degree", description="link twist")
    d_m: FiniteFloat = param(0.0, unit="m", description="link offset")
    theta_deg: AngleDeg = param(0.0, unit="degree", description="constant joint angle")
    joint_type: Literal["revolute", "prismatic"] = param("revolute", description="joint")
    mass_kg: PositiveFloat = param(1.0, unit="kg", description="link mass")
    com_m: Vec3 = param((0.0, 0.0, 0.0), unit="m", description="centre of mass, link frame")
    inertia_kg_m2: InertiaMatrix3 = param(
        (1e-3, 1e-3, 1e-3), unit="kg m2",
        description="inertia about the COM in link axes (3x3, or the 3 principal moments)")


class Drives(ScenarioModel):
    """Joint drives (the same on every joint)."""

    motor_power_W: PositiveFloat = param(100.0, unit="W", description="rated power")
    motor_voltage_V: PositiveFloat = param(24.0, unit="V", description="rated voltage")
    motor_rpm: PositiveFloat = param(3000.0, unit="rpm", description="rated speed")
    gear_ratio: PositiveFloat = param(200.0, unit="1", description="gear ratio")
    gear_coulomb_Nm: NonNegativeFloat = param(1.0, unit="N m", description="gear Coulomb")
    gear_viscous_Nms: NonNegativeFloat = param(0.5, unit="N m s rad-1", description="viscous")
    friction: bool = param(True, description="joint stick-slip friction on")


class Reference(ScenarioModel):
    """Joint reference ``q = offset + amplitude sin(omega t)``."""

    amplitude_rad: tuple[FiniteFloat, ...] = param((), unit="rad", description="per joint")
    omega_rad_s: tuple[NonNegativeFloat, ...] = param((), unit="rad s-1", description="")
    offset_rad: tuple[FiniteFloat, ...] = param((), unit="rad", description="per joint")


class Servo(ScenarioModel):
    """The drives' position loop (PID in volts + computed-torque feed-forward)."""

    kp_V_rad: NonNegativeFloat = param(300.0, unit="V rad-1", description="proportional")
    ki_V_rad_s: NonNegativeFloat = param(600.0, unit="V rad-1 s-1", description="integral")
    kd_V_s_rad: NonNegativeFloat = param(0.0, unit="V s rad-1", description="derivative")
    feedforward: bool = param(True, description="model feed-forward")
    reference: Reference = Reference()


class ChainSpec(ScenarioModel):
    """A chain mounted on a body."""

    name: str = param(description="name")
    mount: str = param(description="name of the body carrying the chain")
    catalogue: Literal["paper000_platform"] | None = param(
        None, description="a ready chain (else give dh rows or a urdf file)")
    urdf: str | None = param(
        None, description="a URDF file (path relative to this scenario file, or "
        "'example:subsea_arm_4dof' / 'example:industrial_arm_6dof')")
    root_link: str | None = param(None, description="urdf: first link (default the root)")
    tip_link: str | None = param(None, description="urdf: last link (default the tip)")
    added_mass: str | None = param(
        None, description="urdf: per-link added mass: 'geometry' (from the collision "
        "shapes) or a TOML table path; default none")
    convention: Literal["standard", "modified"] = param("modified", description="DH rows")
    dh: tuple[DHRow, ...] = param((), description="DH rows with their link bodies")
    mount_position_m: Vec3 = param((0.0, 0.0, 0.0), unit="m",
                                   description="chain base in the body frame (FRD; a ship's "
                                   "from the waterline midship)")
    mount_rpy_deg: Vec3 = param((0.0, 0.0, 0.0), unit="degree",
                                description="chain base attitude in the body frame (ZYX)")
    drives: Drives = Drives()
    servo: Servo | None = Servo()

    @model_validator(mode="after")
    def _rows(self) -> ChainSpec:
        given = [k for k, v in (("catalogue", self.catalogue), ("dh", self.dh),
                                ("urdf", self.urdf)) if v]
        if len(given) != 1:
            raise scenario_error("a chain needs exactly one of catalogue, dh rows, urdf",
                                 "catalogue = 'paper000_platform', [[chains.dh]] rows or "
                                 "urdf = 'arm.urdf'", given[1] if given else "dh",
                                 getattr(self, given[1]) if len(given) > 1 else ())
        if self.urdf is not None:
            return self  # its joint count is known once the file is read
        n = 3 if self.catalogue else len(self.dh)
        if self.servo is not None:
            for f in ("amplitude_rad", "omega_rad_s", "offset_rad"):
                v = getattr(self.servo.reference, f)
                if v and len(v) != n:
                    raise scenario_error(f"reference has {len(v)} values for {n} joints",
                                         f"{n} values (one per joint)",
                                         f"servo.reference.{f}", v)
        return self

    @property
    def n(self) -> int:
        """Number of joints."""
        return 3 if self.catalogue else len(self.dh)


class TetherSpec(ScenarioModel):
    """A lumped-mass tether from a fixed point to a vehicle."""

    name: str = param(description="name")
    top: str = param("fixed", description="'fixed' (a point in the world)")
    top_ned_m: Vec3 = param((0.0, 0.0, 0.0), unit="m", description="fixed top point, NED")
    bottom: str = param(description="name of the vehicle carrying the running end")
    length_m: PositiveFloat = param(100.0, unit="m", description="free length")
    segments: PositiveInt = param(20, unit="1", description="number of segments", ge=2)
    winch: bool = param(False, description="a winch at the top keeps the free length")


class ControllerSpec(ScenarioModel):
    """A controller in the run loop."""

    name: str = param(description="name")
    type: Literal["heading_depth"] = param("heading_depth",
                                           description="heading and depth autopilot")
    body: str = param(description="vehicle whose thruster signals it writes")
    heading_deg: FiniteFloat = param(0.0, unit="degree", description="heading set-point")
    depth_m: FiniteFloat = param(10.0, unit="m", description="depth set-point (down > 0)")
    surge_force_N: FiniteFloat = param(0.0, unit="N", description="open-loop surge force")
    rate_hz: PositiveFloat = param(20.0, unit="Hz", description="sampling rate")
    bandwidth_rad_s: PositiveFloat = param(0.6, unit="rad s-1", description="loop bandwidth")
    attitude_bandwidth_rad_s: PositiveFloat | None = param(
        None, unit="rad s-1", description="roll and pitch loop bandwidth, vehicles with six or "
        "more thrusters (default: bandwidth_rad_s)")


class Simulation(ScenarioModel):
    """The run loop."""

    duration_s: Duration = param(30.0, unit="s", description="simulated time")
    method: Literal["adaptive", "multirate"] = param(
        "multirate", description="adaptive (DOP853) or multirate (fixed macro step)")
    rtol: RelativeTolerance = param(1e-8, unit="1", description="adaptive: relative tolerance")
    atol: AbsoluteTolerance = param(1e-9, unit="1", description="adaptive: absolute tolerance")
    step_s: TimeStep = param(0.01, unit="s", description="multirate: macro step")
    winch_subcycle: bool = param(False, description="multirate: winch in the tether sub-cycle")


class Environment(ScenarioModel):
    """The water (one for every body)."""

    rho_kg_m3: PositiveFloat | None = param(
        None, unit="kg m-3", description="water density (default: the vehicle's design water)")


class Config(ScenarioModel):
    """A system composed from named blocks."""

    kind: Literal["assembly"] = "assembly"
    description: str = ""
    bodies: tuple[Body, ...] = param(description="vehicles and ships")
    chains: tuple[ChainSpec, ...] = ()
    tethers: tuple[TetherSpec, ...] = ()
    controllers: tuple[ControllerSpec, ...] = ()
    environment: Environment = Environment()
    simulation: Simulation = Simulation()
    outputs: Outputs = Outputs()

    @model_validator(mode="after")
    def _wiring(self) -> Config:
        names: dict[str, str] = {}
        for sec, items in (("bodies", self.bodies), ("chains", self.chains),
                           ("tethers", self.tethers), ("controllers", self.controllers)):
            for i, it in enumerate(items):
                if not it.name or not it.name.isidentifier():
                    raise scenario_error("a name must be an identifier (letters, digits, _)",
                                         "e.g. 'rov', 'platform'", f"{sec}[{i}].name", it.name)
                if it.name in names:
                    raise scenario_error(f"name already used in {names[it.name]}",
                                         "unique names", f"{sec}[{i}].name", it.name)
                names[it.name] = sec
        bodies = {b.name: b for b in self.bodies}
        if not bodies:
            raise scenario_error("no body", "at least one [[bodies]] entry", "bodies", ())
        vehicles = [b for b in self.bodies if b.type == "vehicle"]
        ships = [b for b in self.bodies if b.type == "ship"]
        if len(vehicles) + len(ships) > 1:
            raise scenario_error("this version composes one vehicle or one ship",
                                 "a single [[bodies]] entry", "bodies", [b.name for b in
                                                                         self.bodies])
        for i, c in enumerate(self.chains):
            if c.mount not in bodies:
                known = names.get(c.mount)
                why = (f"'{c.mount}' is a {known[:-1]} entry, not a body" if known
                       else f"no body named '{c.mount}'")
                raise scenario_error(why, f"one of {sorted(bodies)}", f"chains[{i}].mount",
                                     c.mount)
        if len(self.chains) > 1:
            raise scenario_error("this version mounts one chain", "one [[chains]] entry",
                                 "chains", [c.name for c in self.chains])
        if ships and not self.chains:
            raise scenario_error("a ship needs a chain on its deck to simulate",
                                 "one [[chains]] entry with mount = the ship", "chains", ())
        if vehicles and not self.chains and self.tethers:
            raise scenario_error("a tethered vehicle needs its chain in this version",
                                 "one [[chains]] entry mounted on the vehicle", "chains", ())
        for i, t in enumerate(self.tethers):
            if t.bottom not in bodies:
                raise scenario_error(f"no body named '{t.bottom}'", f"one of {sorted(bodies)}",
                                     f"tethers[{i}].bottom", t.bottom)
            if t.top == t.bottom:
                raise scenario_error("a tether from a body to itself (a loop of attachments)",
                                     "top = 'fixed' and bottom = a vehicle",
                                     f"tethers[{i}].top", t.top)
            if t.top != "fixed":
                raise scenario_error(
                    "a tether whose top rides on a body is not composed in this version",
                    "top = 'fixed'", f"tethers[{i}].top", t.top)
            if bodies[t.bottom].type != "vehicle":
                raise scenario_error("the running end must be on a vehicle", "a vehicle name",
                                     f"tethers[{i}].bottom", t.bottom)
        if len(self.tethers) > 1:
            raise scenario_error("this version composes one tether", "one [[tethers]] entry",
                                 "tethers", [t.name for t in self.tethers])
        for i, c in enumerate(self.controllers):
            if c.body not in bodies:
                raise scenario_error(f"no body named '{c.body}'", f"one of {sorted(bodies)}",
                                     f"controllers[{i}].body", c.body)
            if bodies[c.body].type != "vehicle":
                raise scenario_error("the heading/depth autopilot writes a vehicle's thruster "
                                     "signals", "a vehicle name", f"controllers[{i}].body",
                                     c.body)
        s = self.simulation
        if s.method == "multirate":
            n = self.outputs.dt_s / s.step_s
            if abs(n - round(n)) > 1e-9 * n:
                raise scenario_error("output step not a multiple of the macro step",
                                     "outputs.dt_s = k * simulation.step_s",
                                     "outputs.dt_s", self.outputs.dt_s)
            for i, c in enumerate(self.controllers):
                k = 1.0 / (c.rate_hz * s.step_s)
                if abs(k - round(k)) > 1e-9 * k or round(k) < 1:
                    raise scenario_error("rate not an integer fraction of 1/step_s",
                                         f"1/(k * {s.step_s:g} s)",
                                         f"controllers[{i}].rate_hz", c.rate_hz)
        elif self.tethers:
            raise scenario_error("an adaptive explicit run with a stiff tether takes hours",
                                 "method = 'multirate' with a tether", "simulation.method",
                                 s.method)
        if s.method == "adaptive" and self.controllers:
            raise scenario_error("controllers need the multirate method in this kind",
                                 "method = 'multirate'", "simulation.method", s.method)
        if ships and s.method != "multirate":
            raise scenario_error("the ship's sampled motion drives the chain at fixed steps",
                                 "method = 'multirate'", "simulation.method", s.method)
        return self


# --------------------------------------------------------------------------- build
def _reference(servo: Servo | None, n: int):
    from seamanip.systems.rov_system import sine_joint_reference

    if servo is None:
        return None
    r = servo.reference
    z = (0.0,) * n
    return sine_joint_reference(r.amplitude_rad or z, r.omega_rad_s or z, r.offset_rad or z)


def resolve_path(name: str, base_dir) -> object:
    """A file named in the scenario: relative to the scenario file's directory.

    Parameters
    ----------
    name : str
        As written in the file.
    base_dir : Path or None
        The scenario file's directory (None: the working directory).

    Returns
    -------
    Path
    """
    from pathlib import Path

    p = Path(name)
    return p if p.is_absolute() or base_dir is None else Path(base_dir) / p


def _check_files(cfg: Config, scenario_path: object = None) -> None:
    """The files the scenario names exist (:func:`check_inputs`; ``run`` reads them).

    Parameters
    ----------
    cfg : Config
        The validated scenario.
    scenario_path : Path, optional
        The scenario file (relative names are relative to its directory).

    Raises
    ------
    ScenarioInputError
        Naming the field (``bodies[i].database``, ``bodies[i].file``, ``chains[i].urdf``,
        ``chains[i].added_mass``) and the path looked for.
    """
    from pathlib import Path

    from seamanip.scenarios.base import ScenarioInputError

    base_dir = None if scenario_path is None else Path(scenario_path).parent
    named = []
    for i, b in enumerate(cfg.bodies):
        for key in ("file", "database"):
            v = getattr(b, key, "")
            if v:
                named.append((f"bodies[{i}].{key}", v))
    for i, c in enumerate(cfg.chains):
        if c.urdf and not c.urdf.startswith("example:"):
            named.append((f"chains[{i}].urdf", c.urdf))
        if c.added_mass and c.added_mass != "geometry":
            named.append((f"chains[{i}].added_mass", c.added_mass))
    for field, name in named:
        p = Path(resolve_path(name, base_dir))
        # a WAMIT run may be named by its stem (run -> run.1, run.3, ...)
        if not (p.exists() or any(p.parent.glob(p.name + ".*"))):
            raise ScenarioInputError(f"file not found: {p}", field, value=name,
                                     allowed="an existing file (relative to the scenario "
                                     "file's directory)")


def _chain_model(c: ChainSpec, base_dir=None, rho: float = 1025.0):
    from seamanip import frames as fr
    from seamanip.systems.driven_chain import DriveSpec, LinkSpec, driven_chain, drives_for
    from seamanip.systems.rmp import RMPModel, paper000_rmp

    if c.catalogue == "paper000_platform":
        return paper000_rmp(gear_ratio=c.drives.gear_ratio)
    mount = fr.homogeneous(fr.rpy_to_matrix(np.deg2rad(c.mount_rpy_deg)),
                           np.asarray(c.mount_position_m, float))
    d = c.drives
    spec = DriveSpec(d.motor_power_W, d.motor_voltage_V, d.motor_rpm, d.gear_ratio,
                     d.gear_coulomb_Nm, d.gear_viscous_Nms)
    if c.urdf is not None:
        from seamanip.multibody.urdf import example_path, load_urdf

        path = (example_path(c.urdf.split(":", 1)[1]) if c.urdf.startswith("example:")
                else resolve_path(c.urdf, base_dir))
        am = c.added_mass
        if am is not None and am != "geometry":
            am = resolve_path(am, base_dir)
        uc = load_urdf(path, c.root_link, c.tip_link, added_mass=am, rho=rho, mount=mount)
        return RMPModel(uc.chain, drives_for(uc.chain.n, spec), 0.0, fr.G_PAPERS,
                        tuple(lk.mass for lk in uc.chain.links))
    rows = [(r.a_m, np.deg2rad(r.alpha_deg), r.d_m, np.deg2rad(r.theta_deg)) for r in c.dh]
    links = [LinkSpec(r.mass_kg, r.com_m, r.inertia_kg_m2) for r in c.dh]
    return driven_chain(rows, links, convention=c.convention,
                        joint_types=[r.joint_type for r in c.dh], mount=mount,
                        drives=DriveSpec(d.motor_power_W, d.motor_voltage_V, d.motor_rpm,
                                         d.gear_ratio, d.gear_coulomb_Nm, d.gear_viscous_Nms),
                        name=c.name)


def build_vehicle(cfg: Config, base_dir=None):
    """The vehicle plant, its initial state and the controllers and sensors in the loop.

    Parameters
    ----------
    cfg : Config
    base_dir : Path, optional
        The scenario file's directory (files it names are relative to it).

    Returns
    -------
    (RovPlant, ndarray, list, list)
    """
    from seamanip.control.sensors import Sensor
    from seamanip.systems import rov_system as rs
    from seamanip.systems.rov_plant import RovPlant
    from seamanip.tether.lumped_mass import TetherModel
    from seamanip.vehicles import catalogue as cat
    from seamanip.vehicles import rov as rv

    b = next(x for x in cfg.bodies if x.type == "vehicle")
    c = cfg.chains[0]
    rho_cfg = cfg.environment.rho_kg_m3
    rmp = _chain_model(c, base_dir, rho_cfg or 1025.0)
    if b.file:
        import dataclasses

        from seamanip.vehicles.uuv_simulator import rov_from_uuv_simulator

        thr = cat.CATALOGUE[b.catalogue]().thrusters
        veh, rho_file = rov_from_uuv_simulator(resolve_path(b.file, base_dir), thrusters=thr)
        rho = rho_cfg or rho_file
        veh = dataclasses.replace(veh, rho_design=rho)
    elif b.catalogue == "paper000":
        rho = rho_cfg or 1025.0
        veh = rs.paper000_vehicle_with_rmp(rmp, rho, b.neutral, b.level)
    else:
        # the vehicle sized for the water it is in (ballast for another density)
        veh = (cat.CATALOGUE[b.catalogue](rho_cfg) if rho_cfg
               else cat.CATALOGUE[b.catalogue]())
        rho = veh.rho_design
    locks = tuple(sorted({_DOF.index(d) for d in b.locked_dofs}))
    hull = rv.RovModel(veh, rv.Environment(rho=rho), locked_dofs=locks)
    n_thr = len(veh.thrusters)
    if b.thruster_signals and len(b.thruster_signals) != n_thr:
        from seamanip.scenarios.base import ScenarioInputError

        raise ScenarioInputError(f"{b.catalogue} has {n_thr} thrusters; {len(b.thruster_signals)}"
                                 " signals given", f"bodies.{b.name}.thruster_signals")
    tm, top, L, winch = None, np.zeros(3), None, None
    if cfg.tethers:
        t = cfg.tethers[0]
        tm = TetherModel(n_segments=int(t.segments), length=t.length_m, rho_water=rho)
        top, L = np.asarray(t.top_ned_m, float), t.length_m
        if t.winch:
            from seamanip.actuators.winch import Winch

            winch = Winch()
    servo = c.servo
    ctrl = None if servo is None else rs.JointController(
        servo.kp_V_rad, servo.ki_V_rad_s, servo.kd_V_s_rad, servo.feedforward)
    system = rs.ROVSystem(hull, rmp, ctrl, tm, top, L, locks, friction=c.drives.friction,
                          winch=winch)
    ref = _reference(servo, rmp.n)
    qd0 = ref(0.0)[1] if ref is not None else None
    try:
        x0 = rs.initial_state(system, b.position_ned_m, np.deg2rad(b.rpy_deg), qd=qd0)
    except RuntimeError as e:  # the tether's static shape between its ends
        from seamanip.scenarios.base import ScenarioInputError

        raise ScenarioInputError(
            f"the tether's static shape between its top and the vehicle was not found ({e})"
            "; change the length or the vehicle's start position",
            "tethers[0].length_m", value=cfg.tethers[0].length_m) from None
    u0 = np.asarray(b.thruster_signals, float) if b.thruster_signals else np.zeros(n_thr)
    plant = RovPlant(system, ref, u0, winch_subcycle=cfg.simulation.winch_subcycle, x_ref=x0)
    controllers, sensors = [], []
    for cs in cfg.controllers:
        controllers.append(_autopilot(cs, veh, rho))
        sensors = [Sensor("position_ned"), Sensor("rpy")]
    return plant, x0, controllers, sensors


def check_inputs(cfg: Config, scenario_path: object = None) -> None:
    """What ``run`` would refuse before its first step (``seamanip check`` runs this).

    The files the scenario names exist (:func:`_check_files`). For a vehicle with the
    multirate loop: the vehicle plant is built (the model files it
    names read, the tether's static shape solved, as ``run`` does) and
    ``simulation.step_s`` is compared with its ``max_stable_step()``, the bound the run
    loop would refuse it with (the same line). A ship's chain is not built here: its
    plant needs the ship's Cummins motion over the lead-in (seconds), so its step is
    refused when the run starts.

    Parameters
    ----------
    cfg : Config
        The validated scenario.
    scenario_path : Path, optional
        The scenario file (model files are relative to its directory).

    Raises
    ------
    ScenarioInputError
        Naming ``simulation.step_s`` and the bound, or the field of a model file or the
        tether that ``run`` would name.
    """
    from pathlib import Path

    from seamanip.scenarios.kinds._common import check_step

    _check_files(cfg, scenario_path)
    s = cfg.simulation
    if s.method != "multirate" or any(b.type == "ship" for b in cfg.bodies):
        return
    base_dir = None if scenario_path is None else Path(str(scenario_path)).parent
    # the run's span and outputs do not enter the bound: a sweep's cases over them (or
    # repeated checks of one file) share one build
    key = "assembly" + cfg.model_dump_json(exclude={"outputs"}) + str(base_dir)
    key = key.replace(f'"duration_s":{s.duration_s!r}', "")

    def make_plant():  # noqa: ANN202
        try:
            return build_vehicle(cfg, base_dir)[0]
        except FileNotFoundError:  # a model file: reported by run with its field
            return None

    check_step(s.step_s, key, make_plant)


def _autopilot(cs: ControllerSpec, veh, rho: float):
    from seamanip.control.autopilots import heading_depth_autopilot

    return heading_depth_autopilot(veh, rho, cs.heading_deg, cs.depth_m,
                                   surge_force_N=cs.surge_force_N, rate_hz=cs.rate_hz,
                                   bandwidth_rad_s=cs.bandwidth_rad_s,
                                   attitude_bandwidth_rad_s=cs.attitude_bandwidth_rad_s,
                                   name=cs.name)


# --------------------------------------------------------------------------- run
def run(cfg: Config, ctx: RunContext) -> RunResult:
    """Build the composed system and run it through the one run loop.

    Parameters
    ----------
    cfg : Config
    ctx : RunContext
        ``quick`` shortens the run to 10 s.

    Returns
    -------
    RunResult
    """
    if any(b.type == "ship" for b in cfg.bodies):
        from seamanip.scenarios.kinds import _assembly_ship

        return _assembly_ship.run(cfg, ctx)

    from seamanip.scenarios.kinds._common import run_loop
    from seamanip.systems import rov_system as rs

    base_dir = None if ctx.scenario_path is None else ctx.scenario_path.parent
    plant, x0, controllers, sensors = build_vehicle(cfg, base_dir)
    system = plant.model
    s = cfg.simulation
    T = min(s.duration_s, 10.0) if ctx.quick else s.duration_s
    zero = np.zeros(system.rmp.n)
    commands = rs.Commands(plant.q_ref or (lambda t: (zero, zero, zero)),
                           lambda t: plant.inputs[0].initial())

    def to_dataset(r):
        return _dataset(cfg, plant, r, commands)

    if s.method == "adaptive":
        run_ = run_loop(plant, x0, T, ctx, to_dataset, dt_out=cfg.outputs.dt_s,
                        method="adaptive", rk_method="DOP853", rtol=s.rtol, atol=s.atol,
                        max_step=0.05, record_outputs=False)
    else:
        run_ = run_loop(plant, x0, T, ctx, to_dataset, step_field="simulation.step_s",
                        step_value=s.step_s, dt_out=cfg.outputs.dt_s, method="fixed",
                        step=s.step_s, controllers=controllers, sensors=sensors,
                        record_outputs=False)
    ds = to_dataset(run_)
    summary = _summary(cfg, plant, run_, ds)
    complete = run_.complete
    # an interrupted run's figures are drawn by the scenario layer after it saved the data
    return RunResult(ds, summary, plot(ds) if complete else {}, complete=complete)


def _paper000_platform(cfg: Config) -> bool:
    b = cfg.bodies[0]
    return b.type == "vehicle" and b.catalogue == "paper000" and bool(cfg.chains) and \
        cfg.chains[0].catalogue == "paper000_platform"


def _dataset(cfg: Config, plant, r, commands):
    """Paper 000's outputs for its vehicle and platform, else the internal-frame outputs."""
    from seamanip import frames as fr
    from seamanip.sim.results import time_series_dataset
    from seamanip.systems import rov_system as rs
    from seamanip.systems.rov_plant import rov_outputs

    system = plant.model
    res = rs.SimulationResult(r.t, r.x, system.layout, r.n_rhs,
                              int(r.info.get("tether_substeps", 0)), r.complete, r.n_events, r)
    if _paper000_platform(cfg):
        from seamanip.scenarios.kinds import rov_camera

        out = rs.paper000_outputs(system, res, commands)
        ds = rov_camera._dataset_from(system, res, out, cfg.description,
                                      lambda t: commands.q_ref(t)[0])
    else:
        L = system.layout
        ys = [rov_outputs(system, x) for x in r.x]
        series = {
            "position_ned": (np.array([y["position_ned"] for y in ys]), "m",
                             "vehicle origin position, NED", ("time", "axis")),
            "rpy": (np.array([y["hull_rpy"] for y in ys]), "rad",
                    "vehicle roll, pitch, yaw (ZYX, NED/FRD)", ("time", "angle")),
            "nu": (r.x[:, L.nu], "mixed", "body twist [u v w (m s-1), p q r (rad s-1)]",
                   ("time", "dof")),
            "q": (r.x[:, L.q], "rad", "joint angles", ("time", "joint")),
            "qd": (r.x[:, L.qd], "rad s-1", "joint rates", ("time", "joint")),
            "camera_position_ned": (np.array([y["camera_position"] for y in ys]), "m",
                                    "tool (end-effector) position, NED", ("time", "axis")),
            "u": (r.inputs["u"], "1", "thruster signals", ("time", "thruster")),
        }
        if system.tether is not None:
            T = []
            for x in r.x:
                inp = rs._tether_inputs(system, x[L.pos], fr.quat_to_matrix(x[L.quat]),
                                        x[L.nu], x=x)
                from seamanip.tether import lumped_mass as tl

                T.append(tl.end_loads(system.tether, x[L.tether], inp).bottom_end_load)
            series["tether_tension"] = (np.array(T), "N", "tether end load at the vehicle",
                                        ("time",))
        coords = {"axis": (["north", "east", "down"], "1", "NED axis"),
                  "angle": (["roll", "pitch", "yaw"], "1", "Euler angle"),
                  "dof": (list(_DOF), "1", "body DOF"),
                  "joint": ([f"q{i + 1}" for i in range(system.rmp.n)], "1", "joint"),
                  "thruster": ([t.name for t in system.hull.rov.thrusters], "1", "thruster")}
        ds = time_series_dataset(r.t, series, coords, attrs={
            "title": "assembly", "frames": "world NED, body FRD",
            "description": cfg.description})
    return ds


def _summary(cfg: Config, plant, r, ds) -> dict:
    out = {"simulated_time_s": float(r.t[-1]), "wall_time_s": r.wall_s,
           "real_time_factor": r.real_time_factor,
           "n_rhs_evaluations": int(r.n_rhs),
           "input_saturation_s": {k: float(v) for k, v in r.saturation_s.items()}}
    if _paper000_platform(cfg):
        from seamanip.scenarios.kinds import rov_camera

        out.update(rov_camera.case_summary(ds))
        return out
    rpy = ds["rpy"].values
    pos = ds["position_ned"].values
    yaw = np.unwrap(rpy[:, 2])
    out.update({
        "max_abs_roll_deg": float(np.rad2deg(np.max(np.abs(rpy[:, 0])))),
        "max_abs_pitch_deg": float(np.rad2deg(np.max(np.abs(rpy[:, 1])))),
        "final_heading_deg": float(np.rad2deg(yaw[-1])),
        "final_depth_m": float(pos[-1, 2]),
        "distance_travelled_m": float(np.sum(np.linalg.norm(np.diff(pos, axis=0), axis=1))),
    })
    for c in cfg.controllers:
        tail = ds["time"].values >= ds["time"].values[-1] - 5.0
        out[f"{c.name}_heading_error_last_5s_deg"] = float(np.max(np.abs(
            np.rad2deg(np.angle(np.exp(1j * (rpy[tail, 2] - np.deg2rad(c.heading_deg))))))))
        out[f"{c.name}_depth_error_last_5s_m"] = float(np.max(np.abs(pos[tail, 2]
                                                                     - c.depth_m)))
    if "tether_tension" in ds:
        out["max_tether_tension_N"] = float(ds["tether_tension"].max())
    return out


def plot(dataset) -> dict:
    """Figures: paper 000's for its vehicle and platform, else motion and joints.

    Parameters
    ----------
    dataset : xarray.Dataset
        As returned by :func:`run` (or read from ``results.nc``).

    Returns
    -------
    dict
        ``name -> Figure``.
    """
    if "P_PMP" in dataset:
        from seamanip.scenarios.kinds import rov_camera

        return rov_camera.plot(dataset)
    if "ship_heave" in dataset:
        from seamanip.scenarios.kinds import _assembly_ship

        return _assembly_ship.plot(dataset)
    from seamanip.scenarios.kinds._common import headless_pyplot

    plt = headless_pyplot()
    t = dataset["time"].values
    fig, ax = plt.subplots(2, 2, sharex=True, figsize=(11, 6), constrained_layout=True)
    pos = dataset["position_ned"].values
    for i, lab in enumerate(("north", "east", "down")):
        ax[0, 0].plot(t, pos[:, i] - pos[0, i], label=lab)
    ax[0, 0].set_ylabel("position change [m]")
    ax[0, 0].set_title("vehicle position (NED, change from start)")
    rpy = np.rad2deg(dataset["rpy"].values)
    ax[0, 1].plot(t, rpy[:, 0], label="roll")
    ax[0, 1].plot(t, rpy[:, 1], label="pitch")
    ax[0, 1].plot(t, np.rad2deg(np.unwrap(np.deg2rad(rpy[:, 2]))), label="yaw (unwrapped)")
    ax[0, 1].set_ylabel("attitude [deg]")
    ax[0, 1].set_title("vehicle attitude (ZYX, NED/FRD)")
    q = np.rad2deg(dataset["q"].values)
    for i in range(q.shape[1]):
        ax[1, 0].plot(t, q[:, i], label=f"q{i + 1}")
    ax[1, 0].set_ylabel("joint angle [deg]")
    ax[1, 0].set_title("arm joints")
    if "tether_tension" in dataset:
        ax[1, 1].plot(t, dataset["tether_tension"].values, color="C3")
        ax[1, 1].set_ylabel("tension [N]")
        ax[1, 1].set_title("tether end load at the vehicle")
    else:
        ax[1, 1].plot(t, dataset["u"].values)
        ax[1, 1].set_ylabel("signal [1]")
        ax[1, 1].set_title("thruster signals")
    for a in ax.ravel():
        a.grid(alpha=0.3)
    for a in ax[0]:
        a.legend(fontsize=8, loc="best")
    ax[1, 0].legend(fontsize=8, loc="best")
    for a in ax[1]:
        a.set_xlabel("time [s]")
    return {"motion": fig}
