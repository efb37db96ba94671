"""Scenario kind ``ship_arm_depths``: paper 001's depth study (its Figs. 6-10 and Table 7).

Runs :func:`seamanip.systems.ship_arm_study.depth_study`: the 2-DoF arm of paper 001 on its
ship in the random seas of Table 3 (shallow 50 m, intermediate 750 m, deep 3000 m; Hs = 2 m,
peak frequencies in rad/s) plus the undisturbed arm, with the shipped Capytaine databases
(``seamanip/data/paper001_ship_h<depth>m.nc``; ``python -m seamanip.ship.bem build`` makes
them). Writes

* ``results.nc``: per case (``undisturbed``, then the file's cases) the wave elevation,
  the six ship motions (paper 001's Z-up frame and names), the mounting point's motion,
  joint angles/speeds/accelerations/torques and the torque terms;
* ``summary.json``: Table 7 per case and joint (``max_abs_torque_Nm``,
  ``max_abs_speed_deg_s``, ``increment_Nm``, ``increment_percent`` over undisturbed), the
  paper's values beside them, and the settings used; for sweeps also flat per-joint lists
  (``joint_names``; ``max_abs_torque_Nm`` / ``max_abs_speed_deg_s``: the worst disturbed
  case; ``<case>_max_abs_torque_Nm``, ``<case>_increment_Nm``, ``<case>_increment_percent``),
  so that ``seamanip sweep`` over ``sea.seed`` gives per-case maxima over the samples and the
  motor-sizing envelope / exceedance statistics;
* figures ``fig6_joint_trajectories``, ``fig7_ship_motions``, ``fig8_azimuth_terms``,
  ``fig9_elevation_terms``, ``fig10_joint_torques`` (the paper's Figs. 6-10).

``ctx.quick`` (the demo) shortens the discarded lead-in to ``quick_lead_in_s``; the
analysed window and everything else stay the same.
"""

from __future__ import annotations

import functools
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import model_validator

from seamanip.scenarios.base import RunContext, RunResult, ScenarioModel
from seamanip.scenarios.kinds._arm import ArmMassProperties
from seamanip.scenarios.schema import (
    DampingRatio,
    Duration,
    HeadingDeg,
    NonNegativeDuration,
    PositiveFloat,
    PositiveInt,
    Seed,
    TimeStep,
    Vector3,
    param,
    scenario_error,
)
from seamanip.scenarios.vocabulary import Outputs as _Outputs
from seamanip.scenarios.vocabulary import Renamed
from seamanip.systems import ship_arm_study as sas

#: summary keys ``seamanip run`` does not print (kept in summary.json: the flat per-joint
#: lists of sweeps and the settings; the Table 7 table shows the same numbers)
SUMMARY_HIDE = ("joint_names", "max_abs_torque_Nm", "max_abs_speed_deg_s",
                r"\w+_max_abs_torque_Nm", r"\w+_increment_(Nm|percent)", "settings",
                "seed_statistics_peaks_Nm")

#: keys of earlier versions (:mod:`seamanip.scenarios.vocabulary`)
RENAMED = {
    "cases[].significant_wave_height_m": Renamed("cases[].hs_m"),
    "simulation.dt_s": Renamed("simulation.step_s"),
    "simulation.lead_in_s": Renamed("sea.lead_in_s"),
    "simulation.ramp_s": Renamed("sea.ramp_s"),
    "simulation.quick_lead_in_s": Renamed("sea.quick_lead_in_s"),
    "arm.trajectory_duration_s": Renamed("simulation.duration_s"),
}


class Case(ScenarioModel):
    """One disturbed case (a row of paper 001's Table 3)."""

    name: str = param(..., description="case name (a key of summary.json)",
                      examples=["shallow"])
    depth_m: PositiveFloat = param(..., unit="m", description="water depth", examples=[50.0])
    hs_m: PositiveFloat = param(
        2.0, unit="m", description="JONSWAP significant wave height Hs (Table 3: 2 m)")
    peak_frequency_rad_s: PositiveFloat = param(
        ..., unit="rad s-1", examples=[0.5],
        description="JONSWAP peak angular frequency (Table 3's 'Hz' read as rad/s, "
                    "docs/waves.md)")
    gamma: float = param(3.3, unit="1", ge=1.0,
                         description="JONSWAP peak-enhancement factor (paper: not given)")
    database: str = param(
        "", description="hydrodynamic database: a path relative to the scenario file, or "
                        "the name of a shipped one in seamanip/data; empty: "
                        "paper001_ship_h<depth>m.nc")

    @model_validator(mode="after")
    def _name(self) -> Case:
        if not self.name or self.name == "undisturbed":
            raise scenario_error("reserved or empty case name",
                                 "a non-empty name other than 'undisturbed'", "name", self.name)
        return self


class Sea(ScenarioModel):
    """Random-sea synthesis, common to every case."""

    heading_deg: HeadingDeg = param(
        135.0, unit="deg", description="direction the waves travel to, from +x (bow) towards "
                                       "+y (port); 135 = bow-quartering seas from starboard")
    seed: Seed = param(sas.DEFAULT_SEED, unit="1",
                       description="seed of the random phases, the same for every depth")
    n_components: PositiveInt = param(280, unit="1", description="number of wave components")
    omega_min_rad_s: PositiveFloat = param(0.2, unit="rad s-1",
                                           description="lowest component frequency")
    omega_max_rad_s: PositiveFloat = param(3.0, unit="rad s-1",
                                           description="highest component frequency")
    jitter: bool = param(True, description="random frequency inside each band")
    lead_in_s: NonNegativeDuration = param(
        400.0, unit="s", description="simulated before the window and discarded (start-up "
                                     "transients)")
    ramp_s: NonNegativeDuration = param(100.0, unit="s",
                                        description="cosine ramp of the wave excitation")
    quick_lead_in_s: NonNegativeDuration = param(
        200.0, unit="s", description="lead-in used by the demo's quick runs")
    statistics_seeds: PositiveInt = param(
        5, unit="1", le=1000, description="sea realisations (seeds seed, seed + 1, ...) over "
        "which the summary's seed_statistics gives the peak torques' mean and spread "
        "(1: the one realisation; the demo's quick runs use 1)")

    @model_validator(mode="after")
    def _band(self) -> Sea:
        if not self.omega_min_rad_s < self.omega_max_rad_s:
            raise scenario_error("empty band", "omega_min_rad_s < omega_max_rad_s",
                                 "omega_max_rad_s", self.omega_max_rad_s)
        for f in ("lead_in_s", "quick_lead_in_s"):
            if getattr(self, f) < self.ramp_s:
                raise scenario_error("lead-in shorter than the ramp", f"{f} >= ramp_s",
                                     f, getattr(self, f))
        return self


class Ship(ScenarioModel):
    """Ship motion model (Cummins, paper 001 eq. 24)."""

    roll_damping_ratio: DampingRatio = param(
        0.05, unit="1", description="declared viscous roll damping, fraction of critical")
    memory_time_s: Duration = param(60.0, unit="s",
                                    description="truncation of the radiation kernel")


class Simulation(ScenarioModel):
    """Time stepping and the analysed window."""

    duration_s: Duration = param(30.0, unit="s",
                                 description="analysed window = the arm's quintic motion time")
    step_s: TimeStep = param(0.05, unit="s", description="Cummins and torque time step")


class Outputs(_Outputs):
    """What a run writes, and how often."""

    dt_s: TimeStep = param(0.05, unit="s", description="output sample interval (a multiple "
                           "of simulation.step_s; the statistics use every step)")


class Arm(ArmMassProperties):
    """Paper 001's arm (Tables 1, 6), its mass properties and joint motions (Fig. 6)."""

    mount_zup_m: Vector3 = param(
        (0.0, 0.0, 2.0), unit="m",
        description="arm base in the hull frame (x fwd from midship, y port, z up from the "
                    "waterline); default on deck at midship, 2 m above the waterline")
    variant: Literal["paper", "full"] = param(
        "paper", description="arm parameters: 'paper' (Tables 4-5 subset, reproduces "
                             "Table 7) or 'full' (every Table 6 entry)")
    azimuth_deg: tuple[float, float] = param((0.0, 360.0), unit="deg",
                                             description="azimuth start, end")
    elevation_deg: tuple[float, float] = param((0.0, 60.0), unit="deg",
                                               description="elevation start, end (-20..60)")

    @model_validator(mode="after")
    def _range(self) -> Arm:
        for i, e in enumerate(self.elevation_deg):
            if not -20.0 <= e <= 60.0:
                raise scenario_error("outside the arm's elevation range", "-20 <= deg <= 60",
                                     f"elevation_deg[{i}]", e)
        return self


def _default_cases() -> tuple[Case, ...]:
    return tuple(Case(name=c.name, depth_m=c.depth_m, hs_m=c.hs_m,
                      peak_frequency_rad_s=c.peak_frequency_rad_s, gamma=c.gamma)
                 for c in sas.paper001_cases())


class Config(ScenarioModel):
    """Paper 001's ship-mounted arm in the three depths of Table 3 (Table 7)."""

    kind: Literal["ship_arm_depths"] = "ship_arm_depths"
    description: str = ""
    cases: tuple[Case, ...] = param(_default_cases(), description="disturbed cases")
    sea: Sea = Sea()
    ship: Ship = Ship()
    simulation: Simulation = Simulation()
    arm: Arm = Arm()
    outputs: Outputs = Outputs()

    @model_validator(mode="after")
    def _consistent(self) -> Config:
        names = [c.name for c in self.cases]
        if len(set(names)) != len(names):
            raise scenario_error("duplicate case names", "unique names", "cases", names)
        sim, sea = self.simulation, self.sea
        for f, v in (("sea.lead_in_s", sea.lead_in_s),
                     ("sea.quick_lead_in_s", sea.quick_lead_in_s),
                     ("simulation.duration_s", sim.duration_s),
                     ("outputs.dt_s", self.outputs.dt_s)):
            r = v / sim.step_s
            if abs(r - round(r)) > 1e-9 * max(r, 1.0):
                raise scenario_error("not a multiple of the time step",
                                     f"a multiple of simulation.step_s = {sim.step_s}", f, v)
        return self

    def study(self, quick: bool = False) -> sas.StudyConfig:
        """The library configuration (:class:`~seamanip.systems.ship_arm_study.StudyConfig`).

        Parameters
        ----------
        quick : bool
            Use the short lead-in ``sea.quick_lead_in_s``.

        Returns
        -------
        StudyConfig
        """
        s, a, sim = self.sea, self.arm, self.simulation
        links, payload = a.library()
        return sas.StudyConfig(
            arm_links=links, arm_payload=payload,
            cases=tuple(sas.SeaCase(c.name, c.depth_m, c.hs_m,
                                    c.peak_frequency_rad_s, c.gamma) for c in self.cases),
            heading_deg=s.heading_deg, seed=s.seed, n_components=s.n_components,
            omega_min_rad_s=s.omega_min_rad_s, omega_max_rad_s=s.omega_max_rad_s,
            jitter=s.jitter, dt_s=sim.step_s,
            lead_in_s=s.quick_lead_in_s if quick else s.lead_in_s, ramp_s=s.ramp_s,
            memory_time_s=self.ship.memory_time_s,
            roll_damping_ratio=self.ship.roll_damping_ratio, mount_zup_m=a.mount_zup_m,
            arm_variant=a.variant, trajectory_duration_s=sim.duration_s,
            azimuth_deg=a.azimuth_deg, elevation_deg=a.elevation_deg)


def _data_dir() -> Path:
    from seamanip.ship import bem

    return Path(bem.__file__).resolve().parent.parent / "data"


def resolve_database(case: Case, scenario_path: Path | None) -> Path:
    """The database file of a case (see :class:`Case`'s ``database``).

    Parameters
    ----------
    case : Case
        The sea case (its ``database`` or the default file name for its depth).
    scenario_path : Path, optional
        The scenario file; relative names are looked up next to it first.

    Returns
    -------
    Path
        An existing database file.

    Raises
    ------
    FileNotFoundError
        Naming the places tried.
    """
    from seamanip.ship.bem import database_filename

    name = case.database or database_filename(case.depth_m)
    p = Path(name).expanduser()
    tried = []
    cands = [p] if p.is_absolute() else []
    if not p.is_absolute():
        if scenario_path is not None:
            cands.append(Path(scenario_path).resolve().parent / p)
        cands.append(_data_dir() / p)
    for c in cands:
        tried.append(str(c))
        if c.is_file():
            return c
    raise FileNotFoundError(
        f"cases[{case.name}].database = {name!r}: no such file (tried {tried}); build it with "
        f"`python -m seamanip.ship.bem build --depth {case.depth_m:g} --out DIR`")


def check_inputs(cfg: Config, scenario_path: Path | None) -> None:
    """Every case's database file exists (``seamanip check`` runs this, as ``run`` would).

    Parameters
    ----------
    cfg : Config
        The validated scenario.
    scenario_path : Path, optional
        The scenario file (relative database names are looked up next to it first).

    Raises
    ------
    ScenarioInputError
        Naming ``cases[i].database`` (or ``cases[i].depth_m`` for the default file name),
        the places tried and how to build the database.
    """
    from seamanip.scenarios.base import ScenarioInputError

    for i, c in enumerate(cfg.cases):
        try:
            p = resolve_database(c, scenario_path)
        except FileNotFoundError as e:
            field = f"cases[{i}].database" if c.database else f"cases[{i}].depth_m"
            raise ScenarioInputError(str(e), field, value=c.database or c.depth_m,
                                     allowed="a depth with a shipped database (50, 750, "
                                     "3000 m) or an existing database file") from None
        h = _database_depth(p)
        if h is not None and not np.isclose(h, c.depth_m, rtol=1e-9):
            raise ScenarioInputError(
                f"the database {p.name} is computed for {h:g} m of water, the case says "
                f"{c.depth_m:g} m", f"cases[{i}].depth_m", value=c.depth_m,
                allowed=f"{h:g} (or a database computed for {c.depth_m:g} m)")


def _database_depth(path: Path) -> float | None:
    """The water depth a netCDF database was computed for (its attribute), else None."""
    st = path.stat()
    return _database_depth_cached(str(path.resolve()), st.st_mtime_ns, st.st_size)


@functools.lru_cache(maxsize=64)
def _database_depth_cached(path: str, mtime_ns: int, size: int) -> float | None:
    # keyed by modification time and size: a sweep validates every case with the same files
    try:
        import h5py

        with h5py.File(path, "r") as f:
            v = f.attrs.get("water_depth_m")
            return float(np.ravel(v)[0]) if v is not None else None
    except (OSError, ValueError, IndexError):  # not HDF5 (the run reports it) or no attr
        return None


def run(cfg: Config, ctx: RunContext) -> RunResult:
    """Run the depth study.

    Parameters
    ----------
    cfg : Config
    ctx : RunContext
        ``quick`` uses ``sea.quick_lead_in_s``; ``progress`` gets one step per case;
        ``should_stop`` is polled between cases and every few steps of each case's
        Cummins integration (about every 20 ms): the cases done are returned, the one
        running dropped (a dataset of whole cases, a prefix of the full study along
        ``case``), and a stop during the seed statistics keeps the realisations done and
        marks the run incomplete; ``checkpoint`` receives the dataset of the cases done
        after each case.

    Returns
    -------
    RunResult
        Dataset of :func:`seamanip.systems.ship_arm_study.depth_study`, Table 7 summary and
        the figures of :func:`plot`.
    """
    from seamanip.ship.rao import load_hydro_database

    study = cfg.study(quick=ctx.quick)
    paths = {c.name: resolve_database(c, ctx.scenario_path) for c in cfg.cases}
    cache: dict[Path, object] = {}
    dbs = {}
    for name, p in paths.items():
        if ctx.should_stop():  # (0.6 s a database): the study then keeps the undisturbed case
            break
        if p not in cache:
            ctx.log(f"database {p}")
            cache[p] = load_hydro_database(p)
        dbs[name] = cache[p]
    n_seeds = 1 if ctx.quick else cfg.sea.statistics_seeds
    share = 1.0 / n_seeds

    def prog_main(f: float, m: str = "") -> None:
        ctx.progress(share * f, m)

    k_out = int(round(cfg.outputs.dt_s / cfg.simulation.step_s))

    def stored(ds):  # what results.nc keeps: every k-th sample
        return ds.isel(time=slice(None, None, k_out)) if k_out > 1 else ds

    def with_attrs(ds):
        done = [c for c in study.cases if c.name in ds["case"].values.tolist()]
        ds.attrs["quick"] = int(bool(ctx.quick))
        ds.attrs["databases"] = [str(paths[c.name]) for c in done]
        return ds, done

    def on_case(build) -> None:  # a checkpoint per finished case: the cases done so far
        ctx.checkpoint(lambda: stored(with_attrs(build())[0]))

    ds = sas.depth_study(study, dbs, progress=prog_main, should_stop=ctx.should_stop,
                         on_case=on_case)
    ds, done = with_attrs(ds)
    complete = len(done) == len(study.cases)
    t7 = sas.table7(ds)
    summary: dict[str, object] = dict(t7)
    # flat per-joint lists for sweeps (seamanip.studies.sweep.combine: a `joint` dimension;
    # envelope.nc / exceedance.nc use max_abs_torque_Nm, max_abs_speed_deg_s)
    summary["joint_names"] = list(sas.JOINTS)
    dist = [c for c in t7 if c != "undisturbed"] or ["undisturbed"]
    for key in ("max_abs_torque_Nm", "max_abs_speed_deg_s"):
        summary[key] = [max(t7[c][j][key] for c in dist) for j in sas.JOINTS]
    for c in t7:
        for key in ("max_abs_torque_Nm", "increment_Nm", "increment_percent"):
            summary[f"{c}_{key}"] = [t7[c][j][key] for j in sas.JOINTS]
    summary["paper_table7"] = {
        c: {"azimuth": {"max_abs_torque_Nm": v["azimuth_Nm"],
                        "max_abs_speed_deg_s": sas.TABLE7_PAPER_SPEEDS_DEG_S["azimuth"]},
            "elevation": {"max_abs_torque_Nm": v["elevation_Nm"],
                          "max_abs_speed_deg_s": sas.TABLE7_PAPER_SPEEDS_DEG_S["elevation"]}}
        for c, v in sas.TABLE7_PAPER.items()}
    if n_seeds > 1 and complete:
        seeds = [study.seed + k for k in range(1, n_seeds)]
        stats = sas.seed_statistics(
            study, dbs, seeds, first=ds, should_stop=ctx.should_stop,
            progress=lambda f, m="": ctx.progress(share + (1 - share) * f, m))
        summary["seed_statistics"] = {
            c: {j: {k: v for k, v in row.items() if k not in ("peaks_Nm", "seeds")}
                for j, row in d.items()} for c, d in stats.items()}
        summary["seed_statistics_peaks_Nm"] = {
            c: {j: row["peaks_Nm"] for j, row in d.items()} for c, d in stats.items()}
        summary["seed_statistics_seeds"] = next(iter(next(iter(stats.values())).values()))[
            "seeds"] if stats else []
        # stopped during the realisations: the study asked for is not complete
        complete = not stats or len(summary["seed_statistics_seeds"]) == n_seeds
    summary["ship_motion_std"] = {
        c: {d: float(np.std(ds[d].sel(case=c).values)) for d in sas.DOF_NAMES}
        for c in ds["case"].values.tolist() if c != "undisturbed"}
    summary["ship_motion_std_units"] = "m (surge, sway, heave); rad (roll, pitch, yaw)"
    summary["settings"] = {
        "wave_heading_deg": study.heading_deg, "seed": study.seed,
        "lead_in_s": study.lead_in_s, "ramp_s": study.ramp_s, "dt_s": study.dt_s,
        "mount_zup_m": list(study.mount_zup_m), "roll_damping_ratio": study.roll_damping_ratio,
        "arm_variant": study.arm_variant, "quick": bool(ctx.quick),
        "databases": {c.name: str(paths[c.name]) for c in done},
        "cases": {c.name: {"depth_m": c.depth_m, "hs_m": c.hs_m,
                           "peak_frequency_rad_s": c.peak_frequency_rad_s,
                           "gamma": c.gamma, "peak_kh": c.peak_kh()} for c in done},
    }
    # an interrupted run's figures are drawn by the scenario layer after it saved the data
    figures = plot(ds) if cfg.outputs.figures and complete else {}
    return RunResult(stored(ds), summary, figures, complete=complete)


# ---------------------------------------------------------------------------------------
# Figures (paper 001 Figs. 6-10)
# ---------------------------------------------------------------------------------------
def plot(dataset) -> dict:  # noqa: ANN001
    """Figures equivalent to paper 001's Figs. 6-10 from a results dataset.

    Parameters
    ----------
    dataset : xarray.Dataset
        As returned by :func:`run` (or read back from ``results.nc``).

    Returns
    -------
    dict
        ``{"fig6_joint_trajectories", "fig7_ship_motions", "fig8_azimuth_terms",
        "fig9_elevation_terms", "fig10_joint_torques": Figure}`` (7-9 only with a
        disturbed case).
    """
    from seamanip.scenarios.kinds._common import headless_pyplot

    plt = headless_pyplot()

    ds = dataset
    t = ds["time"].values
    cases = ds["case"].values.tolist()
    dist = [c for c in cases if c != "undisturbed"]
    figs = {}

    fig, ax = plt.subplots(3, 2, sharex=True, figsize=(9, 6.5), constrained_layout=True)
    u = ds.sel(case="undisturbed")
    for j, jn in enumerate(sas.JOINTS):
        for r, (v, lab) in enumerate((("joint_angle", "position [deg]"),
                                      ("joint_speed", "velocity [deg/s]"),
                                      ("joint_acceleration", "acceleration [deg/s²]"))):
            ax[r, j].plot(t, np.degrees(u[v].values[:, j]))
            ax[r, j].set_ylabel(lab)
            ax[r, j].grid(alpha=0.3)
        ax[0, j].set_title(jn)
        ax[2, j].set_xlabel("time [s]")
    fig.suptitle("Fig. 6: joint trajectories (quintic, 30 s)")
    figs["fig6_joint_trajectories"] = fig

    if dist:
        fig, ax = plt.subplots(7, 1, sharex=True, figsize=(9, 12), constrained_layout=True)
        fig.suptitle(f"Fig. 7: wave elevation and ship motions (heading "
                        f"{ds.attrs.get('wave_heading_deg', float('nan')):g} deg, seed "
                        f"{ds.attrs.get('seed', '?')})")
        for c in dist:
            d = ds.sel(case=c)
            lab = f"{c} ({float(d['water_depth']):g} m)"
            ax[0].plot(t, d["wave_elevation"].values, label=lab)
            for i, dof in enumerate(sas.DOF_NAMES):
                y = d[dof].values
                if dof in ("surge", "sway", "yaw"):
                    y = y - y.mean()  # no restoring: the offset is arbitrary (module doc)
                ax[i + 1].plot(t, np.degrees(y) if i >= 3 else y, label=lab)
        ax[0].set_ylabel("elevation [m]")
        for i, dof in enumerate(sas.DOF_NAMES):
            unit = "deg" if i >= 3 else "m"
            note = "\n(about window mean)" if dof in ("surge", "sway", "yaw") else ""
            ax[i + 1].set_ylabel(f"{dof} [{unit}]{note}")
        for a in ax:
            a.grid(alpha=0.3)
        ax[0].legend(fontsize=8, ncol=3)
        ax[-1].set_xlabel("time [s]")
        figs["fig7_ship_motions"] = fig

        groups = ds["group"].values.tolist()
        big = [g for g in groups if g == "gravity"]
        small = [g for g in groups if g not in big]
        for j, (jn, fno) in enumerate((("azimuth", 8), ("elevation", 9))):
            fig, ax = plt.subplots(2, len(cases), sharex=True, sharey="row",
                                   figsize=(3.2 * len(cases) + 1.5, 6.5),
                                   constrained_layout=True, squeeze=False)
            for col, c in enumerate(cases):
                d = ds.sel(case=c)
                top, bot = ax[0, col], ax[1, col]
                top.plot(t, d["joint_torque"].values[:, j], "k", lw=1.2, label="total")
                for g in big:
                    top.plot(t, d["torque_group"].sel(group=g).values[:, j], "C3",
                             label=g)
                for k, g in enumerate(small):
                    bot.plot(t, d["torque_group"].sel(group=g).values[:, j], f"C{k}",
                             lw=0.9, label=g)
                title = c if c == "undisturbed" else f"{c} ({float(d['water_depth']):g} m)"
                top.set_title(title)
                bot.set_xlabel("time [s]")
                for a in (top, bot):
                    a.grid(alpha=0.3)
            ax[0, 0].set_ylabel(f"{jn} torque [N m]\ntotal and gravity")
            ax[1, 0].set_ylabel(f"{jn} torque [N m]\ninertia, Coriolis, centripetal")
            ax[0, -1].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0))
            ax[1, -1].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0))
            fig.suptitle(f"Fig. {fno}: {jn} torque by term, every case (ship-motion terms "
                         "merged into the paper's groups; the small terms on their own scale "
                         "below)")
            figs[f"fig{fno}_{jn}_terms"] = fig

    fig, ax = plt.subplots(2, 1, sharex=True, figsize=(9, 6.5), constrained_layout=True)
    for j, jn in enumerate(sas.JOINTS):
        for c in cases:
            d = ds.sel(case=c)
            style = {"color": "k", "lw": 1.5} if c == "undisturbed" else {"lw": 1.0}
            ax[j].plot(t, d["joint_torque"].values[:, j], label=c, **style)
        ax[j].set_ylabel(f"{jn} torque [N m]")
        ax[j].grid(alpha=0.3)
    ax[0].legend(fontsize=8, ncol=4)
    ax[1].set_xlabel("time [s]")
    fig.suptitle("Fig. 10: joint torques per depth vs undisturbed")
    figs["fig10_joint_torques"] = fig
    return figs
