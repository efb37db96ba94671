"""The ship branch of the ``assembly`` kind: a driven chain on paper 001's ship in a sea.

Not a kind itself (the registry lists kinds by name): :mod:`.assembly` hands a scenario with a
ship body here. The ship moves by the Cummins equation on its shipped database
(:func:`seamanip.systems.ship_arm_study.simulate_case`, the depth study's model), the chain
on its deck by :class:`seamanip.systems.ship_chain.ShipChainPlant`.
"""

from __future__ import annotations

import numpy as np

from seamanip.scenarios.base import RunContext, RunResult


def build(cfg, base_dir=None, should_stop=None):
    """The plant and its initial state.

    Parameters
    ----------
    cfg : seamanip.scenarios.kinds.assembly.Config
    base_dir : Path, optional
        The scenario file's directory (a database file it names is relative to it).
    should_stop : callable, optional
        A run's stop request, polled during the ship's Cummins integration.

    Returns
    -------
    (ShipChainPlant, ndarray)

    Raises
    ------
    seamanip.ship.cummins.SimulationStopped
        When ``should_stop()`` turned True during the ship motion.
    """
    from seamanip import frames as fr
    from seamanip.scenarios.kinds.assembly import _chain_model, _reference, resolve_path
    from seamanip.systems import rov_system as rs
    from seamanip.systems import ship_arm_study as sas
    from seamanip.systems.rmp import RMPModel
    from seamanip.systems.ship_arm import ShipMotion
    from seamanip.systems.ship_chain import ShipChainPlant, ShipMotionSpline

    ship = next(b for b in cfg.bodies if b.type == "ship")
    c = cfg.chains[0]
    sea = ship.sea
    study = sas.StudyConfig(heading_deg=sea.heading_deg, seed=sea.seed,
                            lead_in_s=sea.lead_in_s)
    case = sas.SeaCase("assembly", sea.depth_m, sea.hs_m, sea.peak_frequency_rad_s, sea.gamma)
    if ship.database:
        from seamanip.ship.formats import read_database
        from seamanip.ship.rao import load_hydro_database

        db = load_hydro_database(read_database(resolve_path(ship.database, base_dir)))
    else:
        db = sas.load_databases([sea.depth_m])[float(sea.depth_m)]
    ds = sas.simulate_case(study, case, db, window_s=cfg.simulation.duration_s + 1.0,
                           should_stop=should_stop)
    ds = ds.sel(time=ds["time"] >= -1.0)
    motion = ShipMotion.from_dataset(ds)
    rmp = _chain_model(c, base_dir)
    base = rmp.chain.base
    if c.catalogue is not None:  # the catalogue chain's base, then the mount on the deck
        base = fr.homogeneous(fr.rpy_to_matrix(np.deg2rad(c.mount_rpy_deg)),
                              np.asarray(c.mount_position_m, float)) @ base
    # the mount is given from the waterline midship; the ship frame's origin is its
    # reference point (centre of gravity)
    rc_frd = np.asarray(motion.reference_point, float) * np.array([1.0, -1.0, -1.0])
    chain = rmp.chain.replace(base=fr.homogeneous(np.eye(3), -rc_frd) @ base)
    rmp = RMPModel(chain, rmp.drives, rmp.te_mass, rmp.gravity, rmp.body_masses)
    servo = c.servo
    ctrl = None if servo is None else rs.JointController(
        servo.kp_V_rad, servo.ki_V_rad_s, servo.kd_V_s_rad, servo.feedforward)
    ref = _reference(servo, rmp.n)
    plant = ShipChainPlant(rmp, ShipMotionSpline(motion), ctrl, ref, friction=c.drives.friction)
    qd0 = ref(0.0)[1] if ref is not None else None
    return plant, plant.initial_state(qd=qd0)


def _dataset(cfg, plant, r):
    from seamanip import frames as fr
    from seamanip.sim.results import time_series_dataset

    ys = [plant.outputs(t, x, {}) for t, x in zip(r.t, r.x, strict=True)]

    def stack(k):
        return np.array([y[k] for y in ys])

    Rt = fr.rpy_to_matrix(stack("tool_rpy"))
    change = fr.matrix_to_rpy(np.swapaxes(Rt[:1], -1, -2) @ Rt)

    n = plant.rmp.n
    series = {
        "ship_rpy": (stack("ship_rpy"), "rad", "ship roll, pitch, yaw (ZYX, NED/FRD)",
                     ("time", "angle")),
        "ship_position_ned": (stack("ship_position_ned"), "m",
                              "ship reference point (centre of gravity), NED", ("time", "axis")),
        "ship_heave": (stack("ship_position_ned")[:, 2], "m",
                       "ship heave (down positive, NED)", ("time",)),
        "q": (stack("q"), "rad", "joint angles", ("time", "joint")),
        "qd": (stack("qd"), "rad s-1", "joint rates", ("time", "joint")),
        "q_cmd": (np.array([plant.q_ref(t)[0] for t in r.t]), "rad",
                  "commanded joint angles", ("time", "joint")),
        "tool_position_ned": (stack("tool_position_ned"), "m", "tool (camera) position, NED",
                              ("time", "axis")),
        "tool_rpy": (stack("tool_rpy"), "rad", "tool (camera) attitude, ZYX in NED",
                     ("time", "angle")),
        "tool_attitude_change": (change, "rad", "tool (camera) attitude relative to its "
                                 "start, ZYX of R(0)^T R(t)", ("time", "angle")),
    }
    if plant.controller is not None:
        V = np.array([plant.servo_voltage(t, x)[0] for t, x in zip(r.t, r.x, strict=True)])
        series["V_joint"] = (V, "V", "servo voltage commanded (before the bus limit)",
                             ("time", "joint"))
    coords = {"axis": (["north", "east", "down"], "1", "NED axis"),
              "angle": (["roll", "pitch", "yaw"], "1", "Euler angle"),
              "joint": ([f"q{i + 1}" for i in range(n)], "1", "joint")}
    return time_series_dataset(r.t, series, coords, attrs={
        "title": "assembly: chain on a ship in a sea", "frames": "world NED, body FRD",
        "description": cfg.description})


def run(cfg, ctx: RunContext) -> RunResult:
    """Simulate the chain on the moving ship.

    Parameters
    ----------
    cfg : seamanip.scenarios.kinds.assembly.Config
    ctx : RunContext

    Returns
    -------
    RunResult
    """
    from seamanip.scenarios.kinds._common import run_loop
    from seamanip.ship.cummins import SimulationStopped

    try:
        plant, x0 = build(cfg, None if ctx.scenario_path is None else ctx.scenario_path.parent,
                          ctx.should_stop)
    except SimulationStopped:  # Ctrl-C during the ship motion: no result yet to keep
        raise KeyboardInterrupt from None
    s = cfg.simulation
    T = min(s.duration_s, 10.0) if ctx.quick else s.duration_s
    r = run_loop(plant, x0, T, ctx, lambda rr: _dataset(cfg, plant, rr),
                 step_field="simulation.step_s", step_value=s.step_s,
                 dt_out=cfg.outputs.dt_s, method="fixed", step=s.step_s,
                 record_outputs=False)
    ds = _dataset(cfg, plant, r)
    q, qc = ds["q"].values, ds["q_cmd"].values
    rpy, trpy = ds["ship_rpy"].values, ds["tool_attitude_change"].values
    summary = {
        "simulated_time_s": float(r.t[-1]), "wall_time_s": r.wall_s,
        "real_time_factor": r.real_time_factor,
        "max_abs_ship_roll_deg": float(np.rad2deg(np.abs(rpy[:, 0]).max())),
        "max_abs_ship_pitch_deg": float(np.rad2deg(np.abs(rpy[:, 1]).max())),
        "ship_heave_std_m": float(ds["ship_heave"].std()),
        "max_abs_tracking_error_rad": np.abs(q - qc).max(axis=0).tolist(),
        "max_abs_tool_roll_change_deg": float(np.rad2deg(np.abs(trpy[:, 0]).max())),
        "max_abs_tool_pitch_change_deg": float(np.rad2deg(np.abs(trpy[:, 1]).max())),
        "input_saturation_s": {k: float(v) for k, v in r.saturation_s.items()},
    }
    if "V_joint" in ds:
        summary["max_abs_servo_voltage_V"] = np.abs(ds["V_joint"].values).max(axis=0).tolist()
    complete = r.complete
    # an interrupted run's figures are drawn by the scenario layer after it saved the data
    return RunResult(ds, summary, plot(ds) if complete else {}, complete=complete)


def plot(dataset) -> dict:
    """Ship motion, joints and the tool's attitude.

    Parameters
    ----------
    dataset : xarray.Dataset

    Returns
    -------
    dict
    """
    from seamanip.scenarios.kinds._common import headless_pyplot

    plt = headless_pyplot()
    t = dataset["time"].values
    fig, ax = plt.subplots(3, 1, sharex=True, figsize=(9, 8), constrained_layout=True)
    rpy = np.rad2deg(dataset["ship_rpy"].values)
    ax[0].plot(t, rpy[:, 0], label="roll")
    ax[0].plot(t, rpy[:, 1], label="pitch")
    a2 = ax[0].twinx()
    a2.plot(t, dataset["ship_heave"].values, color="C2", label="heave (down +)")
    a2.set_ylabel("heave [m]")
    ax[0].set_ylabel("ship angle [deg]")
    ax[0].set_title("ship motion (Cummins, JONSWAP sea)")
    ax[0].legend(loc="upper left", fontsize=8)
    a2.legend(loc="upper right", fontsize=8)
    q, qc = np.rad2deg(dataset["q"].values), np.rad2deg(dataset["q_cmd"].values)
    for i in range(q.shape[1]):
        ax[1].plot(t, q[:, i], color=f"C{i}", label=f"q{i + 1}")
        ax[1].plot(t, qc[:, i], "--", color=f"C{i}", lw=0.8)
    ax[1].set_ylabel("joint angle [deg]")
    ax[1].set_title("joints (dashed: commanded)")
    ax[1].legend(fontsize=8, loc="upper right")
    tr = np.rad2deg(dataset["tool_attitude_change"].values)
    ax[2].plot(t, tr[:, 0], label="roll")
    ax[2].plot(t, tr[:, 1], label="pitch")
    ax[2].plot(t, tr[:, 2], label="yaw")
    ax[2].set_ylabel("attitude change [deg]")
    ax[2].set_xlabel("time [s]")
    ax[2].set_title("tool (camera) attitude relative to its start (ZYX of R(0)^T R(t))")
    ax[2].legend(fontsize=8, loc="upper right")
    for a in ax:
        a.grid(alpha=0.3)
    return {"ship_chain": fig}
