"""Scenario kind ``rov_tether_payout``: paper 000's ROV on its tether, winch paying out.

Paper 000's blocks PMP + PSU + BGE + HE (the vehicle of :mod:`seamanip.vehicles.rov`,
catalogue ``paper000``) coupled to T + TW (:mod:`seamanip.tether`,
:mod:`seamanip.actuators.winch`): the tether runs from a winch at a fixed surface point to
the vehicle's tether point (paper 000 Table 2: {-0.25, 0.15, 0} in its Y-up body frame =
(-0.25, 0, -0.15) m FRD). The vehicle's attachment-point motion is the tether's boundary
condition; the tether's end force ``F_T = -F_n`` acts on the vehicle at that point (paper
000's ``T_T = [-F_n; -r_T x F_n]`` in body axes). The winch pays out (length-keeping mode
to a target free length) while the thrusters drive the vehicle away.

The run starts from rest with the tether in static equilibrium for the initial vehicle
position (:func:`seamanip.tether.statics.solve_static`). Vehicle and winch drum advance
with RK4 at ``simulation.step_s`` (default 10 ms), the tether is sub-stepped inside
each coupling step by the compiled RK4 loop at its automatic step
(:func:`seamanip.tether.payout.payout_dt`) along the cubic Hermite path of the attachment
point, and returns its average end force (the multirate scheme of
:mod:`seamanip.tether.payout`, second order in the coupling step); ``step_s = 0``
integrates all three together at the tether's step (single rate).

A coupling step above RK4's stable step of the vehicle (its thruster motors, -154 1/s) or
of the winch drum's loop (-224 1/s with the defaults) is refused by the Config's validator,
so by ``seamanip check`` as by ``run``, naming the bound (:func:`coupling_step_bound`,
computed from the blocks' own equations without the tether's static solve).
"""

from __future__ import annotations

import functools
from typing import Literal

import numpy as np
from pydantic import model_validator

from seamanip import frames
from seamanip.actuators.winch import Winch, WinchCommand
from seamanip.scenarios.base import RunContext, RunResult, ScenarioModel
from seamanip.scenarios.schema import (
    Duration,
    FiniteFloat,
    NonNegativeFloat,
    PositiveFloat,
    PositiveInt,
    TimeStep,
    Vector3,
    param,
    scenario_error,
)
from seamanip.scenarios.vocabulary import (
    THRUSTER_SIGNALS_PAPER000,
    Renamed,
    check_thruster_signals,
)
from seamanip.scenarios.vocabulary import Outputs as _Outputs
from seamanip.sim.results import time_series_dataset
from seamanip.tether.lumped_mass import LineProperties, TetherInputs, TetherModel
from seamanip.tether.payout import AttachedBody, simulate_payout, winch_model
from seamanip.tether.statics import solve_static
from seamanip.vehicles import catalogue as cat
from seamanip.vehicles import rov as rv

_DOFS = Literal["surge", "sway", "heave", "roll", "pitch", "yaw"]

#: keys of earlier versions (:mod:`seamanip.scenarios.vocabulary`)
RENAMED = {
    "rho_kg_m3": Renamed("environment.rho_kg_m3"),
    "tether.n_segments": Renamed("tether.segments"),
    "winch.position_ned_m": Renamed("tether.top_ned_m"),
    "initial.yaw_deg": Renamed("initial.rpy_deg", "[0.0, 0.0, yaw_deg]"),
    "initial.heading_deg": Renamed("initial.rpy_deg", "[0.0, 0.0, heading_deg]"),
    "simulation.output_dt_s": Renamed("outputs.dt_s"),
    "simulation.coupling_dt_s": Renamed("simulation.step_s"),
    "simulation.locked_dofs": Renamed("vehicle.locked_dofs"),
    "control.u": Renamed("control.thruster_signals"),
}


class Tether(ScenarioModel):
    """Tether properties (defaults: a 15 mm umbilical, see LineProperties)."""

    length_m: PositiveFloat = param(100.0, unit="m", description="initial free length "
                                    "(paper 000 Table 2: 100 m)")
    segments: PositiveInt = param(50, unit="1", description="number of segments")
    diameter_m: PositiveFloat = param(0.015, unit="m", description="hydrodynamic diameter")
    mass_per_length_kg_m: PositiveFloat = param(0.25, unit="kg m-1",
                                                description="mass per length in air")
    EA_N: PositiveFloat = param(5.0e5, unit="N", description="axial stiffness")
    damping_ratio: NonNegativeFloat = param(0.8, unit="1",
                                            description="segment axial damping ratio")
    Cd_normal: NonNegativeFloat = param(1.2, unit="1", description="normal drag coefficient")
    Cd_tangential: NonNegativeFloat = param(0.008, unit="1",
                                            description="tangential drag coefficient (pi d)")
    Ca_normal: NonNegativeFloat = param(1.0, unit="1", description="normal added mass coeff.")
    top_ned_m: Vector3 = param((0.0, 0.0, 0.0), unit="m",
                               description="top of the tether (the fixed winch point), NED")


class WinchSection(ScenarioModel):
    """Winch at the top end (at ``tether.top_ned_m``)."""

    payout_m: FiniteFloat = param(20.0, unit="m",
                                  description="length to pay out (negative: haul in)")
    gear_ratio: PositiveFloat = param(30.0, unit="1", description="motor / drum speed")
    drum_radius_m: PositiveFloat = param(0.2, unit="m", description="drum radius")
    drum_inertia_kg_m2: PositiveFloat = param(2.0, unit="kg m2", description="drum inertia")
    max_drum_speed_rad_s: PositiveFloat = param(
        2.5, unit="rad s-1", description="speed limit of the length-keeping loop")


class Initial(ScenarioModel):
    """Initial vehicle state (at rest)."""

    position_ned_m: Vector3 = param((60.0, 0.0, 50.0), unit="m",
                                    description="NED position of the vehicle origin")
    rpy_deg: Vector3 = param((0.0, 0.0, 0.0), unit="deg",
                             description="internal ZYX roll, pitch, yaw (yaw 0 = north, away "
                             "from the winch for a vehicle north of it)")


class Control(ScenarioModel):
    """Thruster signals (constant)."""

    thruster_signals: tuple[FiniteFloat, ...] = param(
        (0.2, -0.2, 0.0), unit="1", description=THRUSTER_SIGNALS_PAPER000)


class Simulation(ScenarioModel):
    """Run settings."""

    duration_s: Duration = param(60.0, unit="s", description="simulated time")
    step_s: NonNegativeFloat = param(
        0.01, unit="s", description="multirate coupling step of vehicle and winch drum "
        "(the tether is sub-stepped inside it at its stable step; RK4 on the drum's loop, "
        "-224 1/s, needs < 12.4 ms, on the vehicle's thruster-motor mode, -154 1/s, "
        "< 18 ms; a larger step is refused, naming the bound); 0: single rate, all at "
        "the tether's step")


class Vehicle(ScenarioModel):
    """Paper 000's vehicle (its Table 2)."""

    locked_dofs: tuple[_DOFS, ...] = param(
        ("roll", "pitch"), description="hull DOFs held at zero (the free paper-000 hull "
        "trims 68 deg nose-up, see vehicles.catalogue)")


class Environment(ScenarioModel):
    """The water."""

    rho_kg_m3: PositiveFloat = param(1025.0, unit="kg m-3", description="water density")


class Outputs(_Outputs):
    """What a run writes, and how often."""

    dt_s: TimeStep = param(0.2, unit="s", description="output sample interval")


class Config(ScenarioModel):
    """Paper 000's ROV on a 100 m tether from a surface winch that pays out."""

    kind: Literal["rov_tether_payout"] = "rov_tether_payout"
    description: str = ""
    vehicle: Vehicle = Vehicle()
    environment: Environment = Environment()
    tether: Tether = Tether()
    winch: WinchSection = WinchSection()
    initial: Initial = Initial()
    control: Control = Control()
    simulation: Simulation = Simulation()
    outputs: Outputs = Outputs()

    @model_validator(mode="after")
    def _check(self) -> Config:
        check_thruster_signals(self.control.thruster_signals, 3)
        if self.tether.segments < 2:
            raise scenario_error("too few segments", ">= 2", "tether.segments",
                                 self.tether.segments)
        if self.tether.length_m + self.winch.payout_m <= 2 * self.tether.length_m / \
                self.tether.segments:
            raise scenario_error("hauls in the whole tether", "length_m + payout_m > 2 l_seg",
                                 "winch.payout_m", self.winch.payout_m)
        d = np.subtract(self.initial.position_ned_m, self.tether.top_ned_m)
        if np.linalg.norm(d) >= self.tether.length_m:
            raise scenario_error("vehicle out of reach of the tether",
                                 "distance to the winch < length_m",
                                 "initial.position_ned_m", list(self.initial.position_ned_m))
        # (a step longer than the run is refused as such by the layer's check_steps)
        s = self.simulation
        problem = coupling_step_problem(self) if s.step_s <= s.duration_s else None
        if problem is not None:
            raise scenario_error(problem[0], problem[1], "simulation.step_s",
                                 self.simulation.step_s)
        return self


def build(cfg: Config) -> tuple[rv.RovModel, TetherModel, Winch]:
    """Vehicle, tether and winch models described by a config.

    Parameters
    ----------
    cfg : Config
        The validated scenario.

    Returns
    -------
    vehicle : RovModel
        Paper 000's vehicle with the configured density and DOF locks.
    tether : TetherModel
        Lumped-mass line in winch payout mode.
    winch : Winch
        The surface winch.
    """
    rho = cfg.environment.rho_kg_m3
    vm = _vehicle_model(cfg.vehicle, cfg.environment)
    t = cfg.tether
    line = LineProperties(diameter=t.diameter_m, mass_per_length=t.mass_per_length_kg_m,
                          EA=t.EA_N, damping_ratio=t.damping_ratio, Cd_n=t.Cd_normal,
                          Cd_t=t.Cd_tangential, Ca_n=t.Ca_normal, Ca_t=0.0)
    tm = winch_model(TetherModel(line=line, n_segments=t.segments, length=t.length_m,
                                 rho_water=rho))
    return vm, tm, _winch(cfg.winch)


def _vehicle_model(vehicle: Vehicle, environment: Environment) -> rv.RovModel:
    rho = environment.rho_kg_m3
    return rv.RovModel(cat.paper000_rov(rho=rho), env=rv.Environment(rho=rho),
                       locked_dofs=tuple(vehicle.locked_dofs))


def _winch(w: WinchSection) -> Winch:
    return Winch(gear_ratio=w.gear_ratio, drum_radius=w.drum_radius_m,
                 drum_inertia=w.drum_inertia_kg_m2, omega_max=w.max_drum_speed_rad_s)


def coupling_step_bound(cfg: Config) -> tuple[float, str, float]:
    """RK4's stable coupling step of the vehicle and the winch drum, and its mode.

    ``simulation.step_s`` advances the vehicle (hull and thruster motors) and the drum by
    RK4 (the tether sub-cycles at its own stable step, :func:`~seamanip.tether.payout.
    payout_dt`, so it sets no bound on the coupling step). The bound is
    :func:`~seamanip.sim.stability.rk4_step_bound` of each at the start: the vehicle at its
    initial state with the thrusters' commands, the drum holding its target length with
    its loops unsaturated.

    No static tether solve is needed (``seamanip check`` computes this in about 30 ms,
    once per distinct vehicle, winch and start):
    the tether's tension enters the drum's equation only as an added torque ``R F_1``
    and the vehicle's only as an applied force, both held over a coupling step, so
    neither changes the Jacobian (measured on the shipped scenario: the drum's bound is
    0.012448 s for tensions 0, 53 and 1000 N, equal to 12 digits; the vehicle's 0.018105
    s with and without the static end force).

    Parameters
    ----------
    cfg : Config
        The scenario.

    Returns
    -------
    bound : float
        Largest stable ``simulation.step_s`` [s] (``inf`` if no mode limits it).
    what : str
        The mode that sets it.
    lam : float
        Its ``|lambda|`` [1/s].
    """
    return _coupling_step_bound(cfg.vehicle, cfg.environment, cfg.winch,
                                cfg.tether.length_m, cfg.initial, cfg.control)


@functools.lru_cache(maxsize=256)
def _coupling_step_bound(vehicle: Vehicle, environment: Environment, winch_s: WinchSection,
                         length_m: float, initial: Initial, control: Control
                         ) -> tuple[float, str, float]:
    """:func:`coupling_step_bound` from the sections it depends on.

    Cached: the cases of a sweep that differ elsewhere (the tether's segments or
    stiffness, ...) share it.
    """
    from seamanip.actuators.winch import winch_rhs
    from seamanip.sim.stability import rk4_step_bound

    vm, winch = _vehicle_model(vehicle, environment), _winch(winch_s)
    target = length_m + winch_s.payout_m
    cmd = WinchCommand("length", target)
    drum = rk4_step_bound(lambda xw: winch_rhs(winch, xw, cmd, 0.0),
                          np.array([0.0, target, 0.0]), (0, 2), lambda i: "winch drum")
    x0 = rv.initial_state(vm, position=initial.position_ned_m,
                          rpy=np.deg2rad(initial.rpy_deg))
    body = _body(vm, np.array(control.thruster_signals, dtype=float), x0)
    motors = rv.state_layout(vm)["omega_motor"].start
    hull = rk4_step_bound(lambda x: body.rhs(0.0, x, np.zeros(3)), x0, range(x0.size),
                          lambda i: "thruster motors" if i >= motors else "vehicle hull")
    return min(drum, hull, key=lambda b: b[0])


def static_shape(cfg: Config):  # noqa: ANN201  (a tether.statics solution)
    """The tether's static equilibrium between the winch and the vehicle's start.

    The run starts from it; ``seamanip check`` solves it too (:func:`check_inputs`), so a
    stiffness, length or start position without a static catenary is refused before the
    run. Cached on the sections it depends on (about 0.2 s for 50 segments; a sweep over
    the commands or the winch solves it once).

    Parameters
    ----------
    cfg : Config
        The scenario.

    Returns
    -------
    seamanip.tether.statics solution
        ``y`` (the tether state) and ``tension``.

    Raises
    ------
    ScenarioInputError
        Naming ``tether.EA_N`` when the solve does not converge.
    """
    from seamanip.scenarios.base import ScenarioInputError

    try:
        return _static_shape(cfg.tether, cfg.environment, cfg.vehicle, cfg.initial)
    except RuntimeError as e:
        raise ScenarioInputError(
            f"the tether's static shape between the winch and the vehicle was not found ({e})",
            "tether.EA_N", value=cfg.tether.EA_N,
            allowed="a stiffness, length and start position with a static catenary") from None


@functools.lru_cache(maxsize=32)
def _static_shape(tether: Tether, environment: Environment, vehicle: Vehicle,
                  initial: Initial):  # noqa: ANN202
    cfg = Config.model_construct(tether=tether, environment=environment, vehicle=vehicle,
                                 winch=WinchSection())
    vm, tm, _ = build(cfg)
    x0 = rv.initial_state(vm, position=initial.position_ned_m,
                          rpy=np.deg2rad(initial.rpy_deg))
    p0, _ = _body(vm, np.zeros(3), x0).attach(x0)
    return solve_static(tm, TetherInputs(top_pos=np.array(tether.top_ned_m, dtype=float),
                                         bottom_pos=p0, length=tether.length_m))


def check_inputs(cfg: Config, scenario_path: object = None) -> None:
    """What ``run`` refuses before its first step (``seamanip check`` runs this).

    The tether's static shape (:func:`static_shape`); the coupling step's bound is
    checked by the Config itself.

    Parameters
    ----------
    cfg : Config
        The validated scenario.
    scenario_path : Path, optional
        Unused.

    Raises
    ------
    ScenarioInputError
        Naming ``tether.EA_N`` when the static solve does not converge.
    """
    static_shape(cfg)


def coupling_step_problem(cfg: Config) -> tuple[str, str] | None:
    """Why ``simulation.step_s`` is above :func:`coupling_step_bound`, or None.

    Parameters
    ----------
    cfg : Config
        The scenario.

    Returns
    -------
    (message, allowed) or None
        The refusal (the same line from ``seamanip check`` and ``run``).
    """
    H = cfg.simulation.step_s
    if not H:  # single rate: everything at the tether's own stable step
        return None
    bound, what, lam = coupling_step_bound(cfg)
    if H <= bound * (1 + 1e-12):
        return None
    return (f"coupling step above the RK4 stability of the {what} mode "
            f"(|lambda| = {lam:.0f} 1/s)", f"step_s <= {bound:.4g} s")


def _body(vm: rv.RovModel, u: np.ndarray, x0: np.ndarray) -> AttachedBody:
    r_T = vm.rov.tether_point

    def attach(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        R = frames.quat_to_matrix(x[3:7])
        nu = x[7:13]
        return x[:3] + R @ r_T, R @ (nu[:3] + np.cross(nu[3:], r_T))

    def rhs(t: float, x: np.ndarray, force_ned: np.ndarray) -> np.ndarray:
        return rv.rhs(vm, t, x, rv.RovInputs(u=u, load_points=r_T[None, :],
                                             load_forces_ned=np.asarray(force_ned)[None, :]))

    return AttachedBody(x0=x0, rhs=rhs, attach=attach)


def run(cfg: Config, ctx: RunContext) -> RunResult:
    """Simulate the tethered vehicle while the winch pays out.

    Parameters
    ----------
    cfg : Config
    ctx : RunContext
        ``quick`` shortens the run to 4 s.

    Returns
    -------
    RunResult
        Dataset: tether node positions (NaN-padded over the changing node count), the
        tension at the winch (``F_1``) and at the vehicle, free length, winch speed,
        vehicle position/attitude and the tether wrench on the vehicle in body axes
        (``T_T``). Summary: peak and final tensions, final length, vehicle travel.
    """
    vm, tm, winch = build(cfg)
    u = np.array(cfg.control.thruster_signals, dtype=float)
    ini = cfg.initial
    x0 = rv.initial_state(vm, position=ini.position_ned_m, rpy=np.deg2rad(ini.rpy_deg))
    body = _body(vm, u, x0)
    top = np.array(cfg.tether.top_ned_m, dtype=float)
    L0 = cfg.tether.length_m
    from seamanip.scenarios.base import SimulationError

    sol = static_shape(cfg)  # (cached: check_inputs solved it already)
    target = L0 + cfg.winch.payout_m
    problem = coupling_step_problem(cfg)  # again: a Config built by model_copy skips it
    if problem is not None:
        raise SimulationError(problem[0], "simulation.step_s", value=cfg.simulation.step_s,
                              allowed=problem[1])
    duration = min(cfg.simulation.duration_s, 4.0) if ctx.quick else cfg.simulation.duration_s
    n_out = max(1, int(round(duration / cfg.outputs.dt_s)))
    t = np.linspace(0.0, n_out * cfg.outputs.dt_s, n_out + 1)
    ctx.progress(0.0, "tether static equilibrium solved")
    from seamanip.tether.payout import PayoutDivergedError

    def to_dataset(runr):
        return _dataset(cfg, vm, winch, runr)

    def on_sample(build) -> None:
        ctx.checkpoint(lambda: to_dataset(build()))

    try:
        runr = simulate_payout(tm, winch, sol.y, [0.0, L0, 0.0], t,
                               lambda _t: TetherInputs(top_pos=top),
                               lambda _t: WinchCommand("length", target),
                               should_stop=ctx.should_stop, body=body,
                               coupling_dt=cfg.simulation.step_s or None,
                               on_sample=on_sample)
    except PayoutDivergedError as e:
        raise SimulationError(f"the run diverged: {e}", "simulation.step_s",
                              value=cfg.simulation.step_s,
                              allowed="a smaller coupling step",
                              partial=lambda build=e.partial: to_dataset(build()),
                              time_s=e.t) from None
    ctx.progress(1.0, "done")
    t = runr.t
    X = runr.body
    ds = to_dataset(runr)
    pos = X[:, :3]
    summary = {
        "simulated_time_s": float(t[-1]),
        "peak_tension_winch_N": float(np.max(runr.top_tension)),
        "peak_tension_vehicle_N": float(np.max(runr.bottom_tension)),
        "final_tension_winch_N": float(runr.top_tension[-1]),
        "final_tension_vehicle_N": float(runr.bottom_tension[-1]),
        "initial_length_m": float(L0),
        "final_length_m": float(runr.length[-1]),
        "paid_out_m": float(runr.length[-1] - L0),
        "final_n_segments": int(runr.n_segments[-1]),
        "vehicle_travel_m": float(np.linalg.norm(pos[-1] - pos[0])),
        "vehicle_depth_change_m": float(pos[-1, 2] - pos[0, 2]),
        "time_step_s": float(runr.dt),
        "coupling_step_s": float(cfg.simulation.step_s or runr.dt),
        "limit_active_s": limit_active_s(ds),
    }
    return RunResult(ds, summary, {}, complete=len(t) == n_out + 1)


#: The winch drive's limits in the dataset and summary (:func:`~seamanip.actuators.winch.
#: winch_limits`).
_WINCH_LIMITS = {
    "voltage_saturated": "the length loop asks for more than the bus voltage (clipped)",
    "current_limited": "the drive's current-limit loop holds the armature current",
    "bridge_saturated": "the armature voltage sits at the supply voltage",
    "speed_limited": "the length loop's speed reference is cut at max_drum_speed_rad_s",
}


def limit_active_s(ds) -> dict[str, float]:  # noqa: ANN001
    """How long each drive limit acted [s], sampled and held over each output interval.

    Parameters
    ----------
    ds : xarray.Dataset
        The results (``winch_*`` and ``thruster_current_limited``).

    Returns
    -------
    dict
        ``winch_<limit>`` and ``thruster_current_limited_<thruster>`` -> seconds (a limit
        acting at a sample counts until the next sample; at most the simulated time).
    """
    dt = np.diff(ds["time"].values)
    out = {f"winch_{k}": float(ds[f"winch_{k}"].values[:-1] @ dt) for k in _WINCH_LIMITS}
    lim = ds["thruster_current_limited"].values[:-1]
    for j, name in enumerate(ds["thruster"].values.tolist()):
        out[f"thruster_current_limited_{name}"] = float(lim[:, j] @ dt)
    return out


def _dataset(cfg: Config, vm: rv.RovModel, winch: Winch, runr):
    """The results dataset of a (partial) payout run."""
    t = runr.t
    X = runr.body
    R = frames.quat_to_matrix(X[:, 3:7])
    F_T = np.einsum("kji,kj->ki", R, runr.bottom_force)  # body axes
    M_T = np.cross(vm.rov.tether_point, F_T)
    rpy = frames.quat_to_rpy(X[:, 3:7])
    n_nodes = runr.nodes.shape[1]
    u = np.array(cfg.control.thruster_signals, dtype=float)
    r_T = vm.rov.tether_point[None, :]
    load = dict(zip(t.tolist(), runr.bottom_force, strict=True))
    vo = rv.outputs(vm, t, X.T, lambda tt: rv.RovInputs(u=u, load_points=r_T,
                                                        load_forces_ned=load[tt][None, :]))
    limits = {f"winch_{k}": (runr.limits[k].astype(np.int8), "1",
                             f"winch drive limit acting: {d}") for k, d in _WINCH_LIMITS.items()}
    return time_series_dataset(
        t,
        {
            "tether_nodes_ned": (runr.nodes, "m", "tether node positions, NED (node 0 at the "
                                 "winch; NaN beyond the current node count)",
                                 ("time", "node", "axis")),
            "n_segments": (runr.n_segments, "1", "number of tether segments"),
            "tension_winch": (runr.top_tension, "N", "tether tension at the winch F_1"),
            "tension_vehicle": (runr.bottom_tension, "N",
                                "tether tension in the last segment at the vehicle"),
            "free_length": (runr.length, "m", "unstretched free length L_T"),
            "winch_speed": (runr.omega, "rad s-1", "drum speed (positive paying out)"),
            "payout_speed": (winch.drum_radius * runr.omega, "m s-1", "L_T' = R omega"),
            "vehicle_position_ned": (X[:, :3], "m", "vehicle origin, NED", ("time", "axis")),
            "vehicle_rpy": (rpy, "rad", "vehicle roll, pitch, yaw (ZYX)", ("time", "angle")),
            "tether_force_ned": (runr.bottom_force, "N",
                                 "force of the tether on the vehicle, NED", ("time", "axis")),
            "T_T": (np.concatenate([F_T, M_T], axis=1), "N | N m",
                    "paper 000 T_T = [-F_n; -r_T x F_n] in body FRD axes", ("time", "dof")),
            "thrust": (vo["thrust"], "N", "thruster thrusts", ("time", "thruster")),
            "motor_current": (vo["current"], "A", "thruster motor currents",
                              ("time", "thruster")),
            "thruster_current_limited": (vo["current_limited"].astype(np.int8), "1",
                                         "thruster drive's current limit acting",
                                         ("time", "thruster")),
            **limits,
        },
        coords={"axis": (np.array(["x", "y", "z"]), "1", "component"),
                "angle": (np.array(["roll", "pitch", "yaw"]), "1", "ZYX Euler angle"),
                "node": (np.arange(n_nodes), "1", "node index from the winch"),
                "dof": (np.array(list(rv.DOF_NAMES)), "1", "body DOF"),
                "thruster": (np.array([th.name for th in vm.rov.thrusters]), "1", "thruster")},
        attrs={"vehicle": vm.rov.name, "dt_s": runr.dt,
               "coupling_dt_s": float(cfg.simulation.step_s),
               "locked_dofs": ",".join(rv.DOF_NAMES[i] for i in vm.locked_dofs) or "none"},
    )


def plot(dataset) -> dict:
    """Figures ``payout`` (tensions, length, vehicle motion) and ``tether_shape``.

    Parameters
    ----------
    dataset : xarray.Dataset
        As returned by :func:`run` (or read back from ``results.nc``).

    Returns
    -------
    dict
        ``{"payout": Figure, "tether_shape": Figure}``.
    """
    from seamanip.scenarios.kinds._common import headless_pyplot

    plt = headless_pyplot()
    t = dataset["time"].values
    fig, ax = plt.subplots(2, 2, figsize=(11, 6.5), sharex=True, constrained_layout=True)
    ax[0, 0].plot(t, dataset["tension_winch"].values, label="at the winch")
    ax[0, 0].plot(t, dataset["tension_vehicle"].values, label="at the vehicle")
    ax[0, 0].set_ylabel("tether tension [N]")
    ax[0, 0].set_title("tether tension")
    ax[0, 0].legend(loc="best", fontsize=8)
    a = ax[0, 1]
    a.plot(t, dataset["free_length"].values, "C0")
    a.set_ylabel("free length L_T [m]", color="C0")
    a.set_title("winch: free length and payout speed")
    b = a.twinx()
    b.plot(t, dataset["payout_speed"].values, "C1", lw=0.9)
    b.set_ylabel("payout speed [m/s]", color="C1")
    pos = dataset["vehicle_position_ned"].values
    for j, lab in enumerate(("north", "east", "depth (down)")):
        ax[1, 0].plot(t, pos[:, j] - pos[0, j], label=lab)
    ax[1, 0].set_ylabel("vehicle position change [m]")
    ax[1, 0].set_title("vehicle position from its start (NED: depth positive down)")
    ax[1, 0].legend(loc="best", fontsize=8)
    rpy = np.rad2deg(np.unwrap(dataset["vehicle_rpy"].values, axis=0))
    for j, lab in enumerate(("roll", "pitch", "yaw")):
        ax[1, 1].plot(t, rpy[:, j], label=lab)
    ax[1, 1].set_ylabel("vehicle attitude [deg]")
    ax[1, 1].set_title("vehicle roll, pitch, yaw (ZYX, yaw unwrapped)")
    ax[1, 1].legend(loc="best", fontsize=8)
    for x in ax[1]:
        x.set_xlabel("time [s]")
    fig.suptitle("winch paying out: tether tension, length and the vehicle's motion")

    nodes = dataset["tether_nodes_ned"].values
    fig2, ax2 = plt.subplots(figsize=(9, 5.5), constrained_layout=True)
    picks = np.unique(np.linspace(0, t.size - 1, 5).round().astype(int))
    cmap = plt.get_cmap("viridis")
    for k, i in enumerate(picks):
        p = nodes[i]
        p = p[np.all(np.isfinite(p), axis=1)]
        horiz = np.hypot(p[:, 0] - p[0, 0], p[:, 1] - p[0, 1])
        ax2.plot(horiz, p[:, 2], "-", color=cmap(k / max(len(picks) - 1, 1)),
                 label=f"t = {t[i]:.1f} s ({len(p) - 1} segments)")
        ax2.plot(horiz[-1:], p[-1:, 2], "o", color=cmap(k / max(len(picks) - 1, 1)))
    ax2.plot([0.0], [nodes[0, 0, 2]], "ks", label="winch")
    ax2.invert_yaxis()
    ax2.set_xlabel("horizontal distance from the winch [m]")
    ax2.set_ylabel("depth [m] (down)")
    ax2.set_title("tether shape in the vertical plane through the winch (dots: the vehicle)")
    ax2.legend(loc="best", fontsize=8)
    ax2.grid(alpha=0.3)
    return {"payout": fig, "tether_shape": fig2}
