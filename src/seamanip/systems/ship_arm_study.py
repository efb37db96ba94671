"""Paper 001's depth study end to end: sea -> ship motion -> arm torques (its Table 7).

Paper 001 block: the whole chain of its Fig. 3 for the three sea states of its Table 3
(shallow 50 m, intermediate 750 m, deep 3000 m; Hs = 2 m) plus the undisturbed arm, i.e.
its Figs. 6-10 and Table 7:

1. **Sea** (eqs. 16-18, :mod:`seamanip.waves`): JONSWAP with Hs = 2 m, peak angular
   frequency ``wp`` = 0.50 / 0.48 / 0.46 rad/s (Table 3 read in rad/s:
   :data:`seamanip.waves.paper001.TABLE3_FREQUENCY_UNIT`, reason in ``docs/waves.md``),
   ``gamma`` = 3.3 (:data:`seamanip.waves.paper001.PAPER001_GAMMA`; the paper gives none),
   long-crested, heading ``beta`` (default 135 deg: bow-quartering seas, waves travelling
   towards port-aft, i.e. coming from the starboard bow; this excites all six motions,
   as the paper's Fig. 7 shows sway, roll and yaw responses), ``n_components`` random-phase
   components with the **same seed for every depth** (so that, for equal spectra, the
   elevation at the ship is identical and only depth changes the motions).
2. **Ship** (eq. 24, :mod:`seamanip.ship.cummins`): Cummins time domain with the
   database of that depth (:mod:`seamanip.ship.bem`; shipped files for 50/750/3000 m),
   excitation from the same wave components, declared viscous roll damping
   (``roll_damping_ratio``, default 5 % of critical: the usual order for hulls with bilge
   keels, Himeno 1981; potential flow alone gives a fraction of a percent).
3. **Lead-in**: the simulation starts ``lead_in_s`` before the trajectory window (default
   400 s, excitation ramped in over ``ramp_s`` = 100 s) and that part is discarded, so
   that the start-up transients of the lightly damped heave and pitch have decayed (the
   decay is measured in ``tests/systems/test_ship_arm_study.py`` and
   ``docs/paper001_table7.md``). The wave phases are shifted by ``-w_i lead_in_s`` so that
   the sea inside the window does not depend on the lead-in: changing the lead-in changes
   only the (discarded) start-up.
4. **Arm** (Tables 1, 6; :mod:`seamanip.systems.ship_arm`): mounted at ``mount_zup_m``
   (default :data:`seamanip.systems.ship_arm.MOUNT_DECK_MIDSHIP`: on deck, centreline,
   midship, 2 m above the waterline; the paper does not say), following the undisturbed
   rest-to-rest quintics of 30 s (azimuth 0 -> 360 deg, elevation 0 -> 60 deg;
   ``docs/paper001_trajectory.md``) while the ship moves; joint torques by recursive
   Newton-Euler inverse dynamics, exact for the ship's rigid-body motion, decomposed into
   inertia / Coriolis / centripetal / gravity and base-motion terms
   (:func:`seamanip.dynamics.terms.decompose`).

Frames and names of the output: paper 001's Z-up frame (x forward, y to port, z up;
Capytaine's), motions ``surge, sway, heave`` of the centre of gravity (the databases'
``rotation_center``) and ``roll, pitch, yaw`` (small angles, linear theory), as the paper
reports them. Surge, sway and yaw have no restoring force: the ramped start leaves a small
free drift at constant velocity (``docs/ship_motion.md``) that the window keeps; a
constant velocity exerts no force on the arm (the torques depend on the accelerations,
the angular rates and the attitude).

Nothing here is fitted to the paper's numbers: the hull is our parametric Wigley-type
hull with Table 2's dimensions, mass and radii of gyration (:mod:`seamanip.ship.hull`),
not the paper's (unknown) geometry.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from seamanip.frames import G_PAPERS as G_STANDARD
from seamanip.ship.cummins import (
    CumminsModel,
    SimulationStopped,
    build_cummins_model,
    point_motion,
    simulate,
)
from seamanip.ship.rao import HydroDatabase, load_hydro_database, point_rao, rao, response_std
from seamanip.systems import paper001_arm as pa
from seamanip.systems.ship_arm import MOUNT_DECK_MIDSHIP, ShipArm, ShipMotion, joint_torques
from seamanip.waves.dispersion import wavenumber
from seamanip.waves.paper001 import PAPER001_GAMMA, sea_states
from seamanip.waves.sea import WaveComponents, synthesise
from seamanip.waves.spectra import Jonswap

Array = NDArray[np.float64]

#: Case names in output order (paper 001 Table 7's columns).
CASE_NAMES = ("undisturbed", "shallow", "intermediate", "deep")
#: Joint names (Table 7's rows).
JOINTS = ("azimuth", "elevation")
#: Ship dof names (paper 001's Fig. 7).
DOF_NAMES = ("surge", "sway", "heave", "roll", "pitch", "yaw")
#: Fine torque terms of :mod:`seamanip.dynamics.terms` (joint-motion terms, then ship terms).
TERM_NAMES = ("inertia", "coriolis", "centripetal", "gravity", "base_acceleration",
              "base_joint_coupling", "base_coriolis", "base_centripetal")
#: Paper 001's grouping (its Figs. 8-9, Tables 4-5): ship terms merged into the four.
GROUP_NAMES = ("inertia", "coriolis", "centripetal", "gravity")

#: Paper 001 Table 7 as printed (peak |torque| [N m], peak |speed| [deg/s]).
TABLE7_PAPER: dict[str, dict[str, float]] = {
    "undisturbed": {"azimuth_Nm": 2.895, "elevation_Nm": 803.943},
    "shallow": {"azimuth_Nm": 11.166, "elevation_Nm": 854.261},
    "intermediate": {"azimuth_Nm": 7.468, "elevation_Nm": 857.264},
    "deep": {"azimuth_Nm": 7.147, "elevation_Nm": 856.325},
}
TABLE7_PAPER_SPEEDS_DEG_S = {"azimuth": 22.492, "elevation": 3.749}

#: Default heading [deg]: bow-quartering seas (module docstring).
DEFAULT_HEADING_DEG = 135.0
#: Default seed of the wave phases (any fixed integer; the ensemble spread over seeds is
#: reported in docs/paper001_table7.md).
DEFAULT_SEED = 20240601


@dataclass(frozen=True)
class SeaCase:
    """One disturbed case: water depth and sea state.

    Parameters
    ----------
    name : str
        Case name (e.g. ``"shallow"``); not ``"undisturbed"``.
    depth_m : float
        Water depth [m] (a database for it must be given to :func:`depth_study`).
    hs_m : float
        Significant wave height [m].
    peak_frequency_rad_s : float
        JONSWAP peak angular frequency ``wp`` [rad/s].
    gamma : float
        JONSWAP peak-enhancement factor (>= 1).
    """

    name: str
    depth_m: float
    hs_m: float
    peak_frequency_rad_s: float
    gamma: float = PAPER001_GAMMA

    def __post_init__(self) -> None:
        if not self.name or self.name == "undisturbed":
            raise ValueError(f"SeaCase.name = {self.name!r}; need a non-empty name other "
                             "than 'undisturbed' (that case is added by the study)")
        for n in ("depth_m", "hs_m", "peak_frequency_rad_s"):
            v = getattr(self, n)
            if not (np.isfinite(v) and v > 0):
                raise ValueError(f"SeaCase {self.name!r}: {n} = {v!r}; need finite > 0")
        if not (np.isfinite(self.gamma) and self.gamma >= 1.0):
            raise ValueError(f"SeaCase {self.name!r}: gamma = {self.gamma!r}; need >= 1")

    def spectrum(self) -> Jonswap:
        """The JONSWAP spectrum (exact normalisation, ``4 sqrt(m0) = Hs``).

        Returns
        -------
        Jonswap
        """
        return Jonswap(hs=self.hs_m, tp=2.0 * np.pi / self.peak_frequency_rad_s,
                       gamma=self.gamma)

    def peak_kh(self, g: float = G_STANDARD) -> float:
        """``k_p h`` of the peak component (> pi: deep water).

        Parameters
        ----------
        g : float
            Gravity [m/s^2].

        Returns
        -------
        float
        """
        return float(wavenumber(self.peak_frequency_rad_s, self.depth_m, g) * self.depth_m)


def paper001_cases(gamma: float = PAPER001_GAMMA) -> tuple[SeaCase, ...]:
    """Paper 001 Table 3's three cases (frequencies in rad/s, the documented decision).

    Parameters
    ----------
    gamma : float
        JONSWAP peak-enhancement factor (the paper gives none; default 3.3).

    Returns
    -------
    tuple of SeaCase
        ``shallow`` (50 m, 0.50 rad/s), ``intermediate`` (750 m, 0.48 rad/s), ``deep``
        (3000 m, 0.46 rad/s), Hs = 2 m.
    """
    return tuple(SeaCase(s.name, s.depth, s.hs, s.wp, gamma) for s in sea_states(gamma=gamma))


@dataclass(frozen=True)
class StudyConfig:
    """Parameters of the depth study (model; see the module docstring for the choices).

    Parameters
    ----------
    cases : tuple of SeaCase
        Disturbed cases (default :func:`paper001_cases`).
    heading_deg : float
        Wave heading ``beta`` [deg], direction of propagation from +x towards +y (Z-up,
        Capytaine's ``wave_direction``); must be in every database.
    seed : int
        Seed of the random phases (and jitter), the same for every case.
    n_components : int
        Number of wave components.
    omega_min_rad_s, omega_max_rad_s : float
        Frequency band of the synthesised sea [rad/s]; must lie in the databases' range.
    jitter : bool
        Random frequency inside each band (:func:`seamanip.waves.sea.synthesise`).
    dt_s : float
        Time step of the Cummins integration and of the output [s].
    lead_in_s : float
        Simulated time before the trajectory window, discarded [s] (multiple of ``dt_s``).
    ramp_s : float
        Cosine ramp of the wave excitation at the start of the lead-in [s] (<= lead-in).
    memory_time_s : float
        Truncation of the radiation kernel [s].
    roll_damping_ratio : float
        Declared viscous roll damping, fraction of critical (module docstring).
    mount_zup_m : (float, float, float)
        Arm base (DH frame 0) in the hull's Z-up frame, z = 0 at the waterline [m].
    arm_variant : {'paper', 'full'}
        Arm parameter set (:func:`seamanip.systems.paper001_arm.parameters`).
    arm_links : (LinkMass or None, LinkMass or None)
        A user's mass properties of the two links (None: the variant's).
    arm_payload : Payload, optional
        A point mass on the elevation link.
    trajectory_duration_s : float
        Length of the quintic joint motions = the analysed window [s] (paper: 30 s).
    azimuth_deg, elevation_deg : (float, float)
        Start/end joint angles [deg].
    g : float
        Gravity [m/s^2].
    """

    cases: tuple[SeaCase, ...] = field(default_factory=paper001_cases)
    heading_deg: float = DEFAULT_HEADING_DEG
    seed: int = DEFAULT_SEED
    n_components: int = 280
    omega_min_rad_s: float = 0.2
    omega_max_rad_s: float = 3.0
    jitter: bool = True
    dt_s: float = 0.05
    lead_in_s: float = 400.0
    ramp_s: float = 100.0
    memory_time_s: float = 60.0
    roll_damping_ratio: float = 0.05
    mount_zup_m: tuple[float, float, float] = MOUNT_DECK_MIDSHIP
    arm_variant: str = "paper"
    arm_links: tuple = (None, None)
    arm_payload: object = None
    trajectory_duration_s: float = pa.DURATION_S
    azimuth_deg: tuple[float, float] = pa.AZIMUTH_DEG
    elevation_deg: tuple[float, float] = pa.ELEVATION_DEG
    g: float = G_STANDARD

    def __post_init__(self) -> None:
        object.__setattr__(self, "cases", tuple(self.cases))
        names = [c.name for c in self.cases]
        if len(set(names)) != len(names):
            raise ValueError(f"StudyConfig.cases: case names must be unique, got {names}")
        if not (np.isfinite(self.heading_deg) and -360.0 <= self.heading_deg <= 360.0):
            raise ValueError(f"StudyConfig.heading_deg = {self.heading_deg!r}; need [-360, 360]")
        if int(self.n_components) != self.n_components or self.n_components < 1:
            raise ValueError(f"StudyConfig.n_components = {self.n_components!r}; need int >= 1")
        if not (0 < self.omega_min_rad_s < self.omega_max_rad_s < np.inf):
            raise ValueError(
                f"StudyConfig: need 0 < omega_min_rad_s < omega_max_rad_s; got "
                f"{self.omega_min_rad_s!r}, {self.omega_max_rad_s!r}")
        for n in ("dt_s", "memory_time_s", "trajectory_duration_s", "g"):
            v = getattr(self, n)
            if not (np.isfinite(v) and v > 0):
                raise ValueError(f"StudyConfig.{n} = {v!r}; need finite > 0")
        for n in ("lead_in_s", "ramp_s", "roll_damping_ratio"):
            v = getattr(self, n)
            if not (np.isfinite(v) and v >= 0):
                raise ValueError(f"StudyConfig.{n} = {v!r}; need finite >= 0")
        if self.ramp_s > self.lead_in_s:
            raise ValueError(f"StudyConfig.ramp_s = {self.ramp_s!r} s exceeds lead_in_s = "
                             f"{self.lead_in_s!r} s: the ramp must end before the window")
        for n in ("lead_in_s", "trajectory_duration_s"):
            r = getattr(self, n) / self.dt_s
            if abs(r - round(r)) > 1e-9 * max(1.0, r):
                raise ValueError(f"StudyConfig.{n} = {getattr(self, n)!r} s must be a "
                                 f"multiple of dt_s = {self.dt_s!r} s")
        if len(self.mount_zup_m) != 3 or not np.all(np.isfinite(self.mount_zup_m)):
            raise ValueError(f"StudyConfig.mount_zup_m = {self.mount_zup_m!r}; need 3 finite "
                             "numbers [m]")
        object.__setattr__(self, "mount_zup_m", tuple(float(v) for v in self.mount_zup_m))
        if self.arm_variant not in pa.VARIANTS:
            raise ValueError(f"StudyConfig.arm_variant = {self.arm_variant!r}; allowed "
                             f"{pa.VARIANTS}")

    @property
    def heading_rad(self) -> float:
        """Wave heading [rad]."""
        return float(np.deg2rad(self.heading_deg))

    @property
    def window_time(self) -> Array:
        """Sample times of the analysed window, ``0 .. trajectory_duration_s`` [s]."""
        n = int(round(self.trajectory_duration_s / self.dt_s))
        return np.arange(n + 1) * self.dt_s

    def with_(self, **changes: Any) -> StudyConfig:
        """Copy with some fields changed.

        Parameters
        ----------
        **changes
            Field name -> new value.

        Returns
        -------
        StudyConfig
        """
        return replace(self, **changes)


# ---------------------------------------------------------------------------------------
# Databases
# ---------------------------------------------------------------------------------------
DatabaseSource = HydroDatabase | xr.Dataset | str | Path


def load_databases(
    depths: Sequence[float], directory: str | Path | None = None, name: str = "paper001_ship"
) -> dict[float, HydroDatabase]:
    """Load the hydrodynamic databases for ``depths``.

    Parameters
    ----------
    depths : sequence of float
        Water depths [m].
    directory : str or Path, optional
        Directory holding ``<name>_h<depth>m.nc`` files
        (:func:`seamanip.ship.bem.database_filename`); default: the databases shipped in
        ``seamanip/data`` (:func:`seamanip.ship.bem.shipped_database_path`).
    name : str
        Database name prefix.

    Returns
    -------
    dict
        depth -> :class:`~seamanip.ship.rao.HydroDatabase`.
    """
    from seamanip.ship.bem import database_filename, shipped_database_path

    out: dict[float, HydroDatabase] = {}
    for d in dict.fromkeys(float(x) for x in depths):
        p = (shipped_database_path(d, name) if directory is None
             else Path(directory) / database_filename(d, name))
        out[d] = load_hydro_database(p)
    return out


def _as_database(src: DatabaseSource) -> HydroDatabase:
    return src if isinstance(src, HydroDatabase) else load_hydro_database(src)


def _database_for(dbs: Mapping[Any, DatabaseSource], case: SeaCase) -> HydroDatabase:
    for key in (case.name, float(case.depth_m)):
        if key in dbs:
            db = _as_database(dbs[key])
            break
    else:
        raise ValueError(f"databases: none for case {case.name!r} (depth {case.depth_m:g} m); "
                         f"given keys {list(dbs)} (case names or depths [m])")
    if not np.isclose(db.water_depth, case.depth_m, rtol=1e-9):
        raise ValueError(f"databases: case {case.name!r} has depth {case.depth_m:g} m but its "
                         f"database has water_depth {db.water_depth:g} m")
    return db


# ---------------------------------------------------------------------------------------
# One case
# ---------------------------------------------------------------------------------------
def case_sea(cfg: StudyConfig, case: SeaCase, lead_in_s: float | None = None) -> WaveComponents:
    """The sea of ``case`` in simulation time (``t_sim = t_window + lead_in``).

    The components are drawn with ``cfg.seed`` (identical frequencies and phases for every
    case; the amplitudes follow each case's spectrum) and their phases shifted by
    ``-w_i lead_in`` so that the elevation in the window is the same for any lead-in.

    Parameters
    ----------
    cfg : StudyConfig
    case : SeaCase
    lead_in_s : float, optional
        Default ``cfg.lead_in_s``.

    Returns
    -------
    WaveComponents
    """
    lead = cfg.lead_in_s if lead_in_s is None else float(lead_in_s)
    ref = synthesise(case.spectrum(), int(cfg.n_components), cfg.omega_min_rad_s,
                     cfg.omega_max_rad_s, jitter=cfg.jitter, heading=cfg.heading_rad,
                     depth=case.depth_m, seed=int(cfg.seed), g=cfg.g)
    return WaveComponents(ref.omega, ref.amplitude, ref.phase - ref.omega * lead,
                          heading=ref.heading, depth=ref.depth, g=ref.g)


def cummins_model(cfg: StudyConfig, db: HydroDatabase) -> CumminsModel:
    """The Cummins model of the study for one database (roll damping as configured).

    Parameters
    ----------
    cfg : StudyConfig
        Time step, memory length and roll damping of the study.
    db : HydroDatabase
        BEM database of one water depth.

    Returns
    -------
    CumminsModel
    """
    return build_cummins_model(db, dt=cfg.dt_s, memory_time=cfg.memory_time_s,
                               roll_damping_ratio=cfg.roll_damping_ratio)


def simulate_case(
    cfg: StudyConfig, case: SeaCase, db: HydroDatabase, *, model: CumminsModel | None = None,
    lead_in_s: float | None = None, window_s: float | None = None,
    should_stop: Callable[[], bool] | None = None,
) -> xr.Dataset:
    """Cummins ship motion for one case, time measured from the start of the window.

    Parameters
    ----------
    cfg : StudyConfig
    case : SeaCase
    db : HydroDatabase
        Database of the case's depth.
    model : CumminsModel, optional
        Prebuilt :func:`cummins_model` (reused across calls).
    lead_in_s : float, optional
        Default ``cfg.lead_in_s``.
    window_s : float, optional
        Length simulated after the lead-in (default ``cfg.trajectory_duration_s``).
    should_stop : callable, optional
        A stop request polled during the integration (:func:`seamanip.ship.cummins.simulate`).

    Returns
    -------
    xarray.Dataset
        :func:`seamanip.ship.cummins.simulate`'s dataset (Z-up, about the CoG) over
        ``time`` in ``[-lead_in, window]``; ``time = 0`` is the start of the window.

    Raises
    ------
    seamanip.ship.cummins.SimulationStopped
        When ``should_stop()`` turned True before the end.
    """
    lead = cfg.lead_in_s if lead_in_s is None else float(lead_in_s)
    win = cfg.trajectory_duration_s if window_s is None else float(window_s)
    if not lead >= cfg.ramp_s:
        raise ValueError(f"lead_in_s = {lead!r} s is shorter than ramp_s = {cfg.ramp_s!r} s")
    m = cummins_model(cfg, db) if model is None else model
    sea = case_sea(cfg, case, lead)
    ds = simulate(m, lead + win, sea, ramp_time=cfg.ramp_s, should_stop=should_stop)
    t = ds["time"].values - lead
    ds = ds.assign_coords(time=("time", np.round(t / cfg.dt_s) * cfg.dt_s,
                                {"units": "s", "long_name": "time from the window start"}))
    ds.attrs["lead_in_s"] = lead
    return ds


def window(ds: xr.Dataset, duration_s: float, dt_s: float) -> xr.Dataset:
    """The samples ``0 <= time <= duration_s`` of :func:`simulate_case`'s dataset.

    Parameters
    ----------
    ds : xarray.Dataset
        Output of :func:`simulate_case` (time 0 = start of the window, lead-in before).
    duration_s : float
        Window length [s].
    dt_s : float
        Time step [s].

    Returns
    -------
    xarray.Dataset
        ``round(duration_s / dt_s) + 1`` samples from time 0.
    """
    n = int(round(duration_s / dt_s))
    i0 = int(np.argmin(np.abs(ds["time"].values)))
    return ds.isel(time=slice(i0, i0 + n + 1))


@dataclass(frozen=True, eq=False)
class CaseResult:
    """Arrays of one case on the window grid.

    Attributes
    ----------
    name : str
    t : ndarray, shape (n,)
    motion : ndarray, shape (n, 6)
        Ship displacement (surge, sway, heave of the CoG [m]; roll, pitch, yaw [rad]).
    velocity, acceleration : ndarray, shape (n, 6)
    wave_elevation : ndarray, shape (n,)
        At the ship's origin (midship, waterline) [m].
    mount_displacement, mount_acceleration : ndarray, shape (n, 3)
        Of the arm's mounting point, Z-up world axes [m, m/s^2].
    q, qd, qdd, tau : ndarray, shape (n, 2)
    terms : ndarray, shape (n, 2, 8)
        Fine torque terms (:data:`TERM_NAMES`).
    groups : ndarray, shape (n, 2, 4)
        Paper 001's groups (:data:`GROUP_NAMES`).
    """

    name: str
    t: Array
    motion: Array
    velocity: Array
    acceleration: Array
    wave_elevation: Array
    mount_displacement: Array
    mount_acceleration: Array
    q: Array
    qd: Array
    qdd: Array
    tau: Array
    terms: Array
    groups: Array


def _arm_result(cfg: StudyConfig, motion: ShipMotion):  # -> ShipArmResult
    t = motion.t - motion.t[0]
    s = pa.undisturbed_trajectory(t, cfg.azimuth_deg, cfg.elevation_deg,
                                  cfg.trajectory_duration_s)
    return joint_torques(ShipArm(mount_zup=cfg.mount_zup_m, variant=cfg.arm_variant,
                                 links=tuple(cfg.arm_links), payload=cfg.arm_payload),
                         motion, s.q, s.qd, s.qdd, g=cfg.g)


def _pack(name: str, t: Array, ship: dict[str, Array], res) -> CaseResult:  # noqa: ANN001
    terms = np.stack([res.terms[k] for k in TERM_NAMES], axis=-1)
    groups = np.stack([res.paper_groups[k] for k in GROUP_NAMES], axis=-1)
    return CaseResult(name, t, ship["motion"], ship["velocity"], ship["acceleration"],
                      ship["eta"], ship["mount_d"], ship["mount_a"], res.q, res.qd, res.qdd,
                      res.tau, terms, groups)


def undisturbed_case(cfg: StudyConfig) -> CaseResult:
    """The arm on a ship at rest (Table 7's undisturbed column).

    Parameters
    ----------
    cfg : StudyConfig
        The study (its window time and arm).

    Returns
    -------
    CaseResult
        Arm torques and motions with zero ship motion.
    """
    t = cfg.window_time
    z6, z3 = np.zeros((t.size, 6)), np.zeros((t.size, 3))
    res = _arm_result(cfg, ShipMotion.at_rest(t))
    ship = {"motion": z6, "velocity": z6, "acceleration": z6, "eta": np.zeros(t.size),
            "mount_d": z3, "mount_a": z3}
    return _pack("undisturbed", t, ship, res)


def disturbed_case(
    cfg: StudyConfig, case: SeaCase, db: HydroDatabase, model: CumminsModel | None = None,
    should_stop: Callable[[], bool] | None = None,
) -> CaseResult:
    """Ship motion and arm torques of one disturbed case on the window grid.

    Parameters
    ----------
    cfg : StudyConfig
    case : SeaCase
    db : HydroDatabase
        Database of the case's depth.
    model : CumminsModel, optional
        Prebuilt :func:`cummins_model`.
    should_stop : callable, optional
        A stop request polled during the Cummins integration.

    Returns
    -------
    CaseResult

    Raises
    ------
    seamanip.ship.cummins.SimulationStopped
        When ``should_stop()`` turned True before the case was done.
    """
    full = simulate_case(cfg, case, db, model=model, should_stop=should_stop)
    w = window(full, cfg.trajectory_duration_s, cfg.dt_s)
    t = w["time"].values
    motion = ShipMotion.from_dataset(w.assign_coords(time=t - t[0]))
    res = _arm_result(cfg, motion)
    pm = point_motion(w, cfg.mount_zup_m)
    ship = {"motion": w["position"].values, "velocity": w["velocity"].values,
            "acceleration": w["acceleration"].values, "eta": w["wave_elevation"].values,
            "mount_d": pm["position"].values - np.asarray(cfg.mount_zup_m),
            "mount_a": pm["acceleration"].values}
    return _pack(case.name, t - t[0], ship, res)


# ---------------------------------------------------------------------------------------
# The study
# ---------------------------------------------------------------------------------------
def depth_study(
    cfg: StudyConfig,
    databases: Mapping[Any, DatabaseSource],
    progress: Callable[[float, str], None] | None = None,
    should_stop: Callable[[], bool] | None = None,
    on_case: Callable[[Callable[[], xr.Dataset]], None] | None = None,
) -> xr.Dataset:
    """Run the undisturbed case and every disturbed case of ``cfg``.

    Parameters
    ----------
    cfg : StudyConfig
    databases : mapping
        Case name or depth [m] -> database (``HydroDatabase``, Capytaine dataset or netCDF
        path), e.g. :func:`load_databases`.
    progress : callable, optional
        ``progress(fraction, message)``.
    should_stop : callable, optional
        Checked before each disturbed case and every few steps of its Cummins
        integration (about every 20 ms of wall time); when it returns True the cases done
        so far are returned (the case running is dropped: its lead-in alone holds nothing
        the dataset keeps, and a case is kept whole or not at all, so the dataset stays a
        prefix of the whole study along ``case``).
    on_case : callable, optional
        Called after each finished case (the undisturbed one first) with a zero-argument
        callable that builds the dataset of the cases done so far (the first cases of the
        returned dataset, equal to them value for value): a caller's checkpoint.

    Returns
    -------
    xarray.Dataset
        Dims ``case`` (``undisturbed`` first), ``time`` (window, 0 .. 30 s), ``joint``,
        ``term``, ``group``, ``axis``; variables: ``wave_elevation``, ``surge`` ... ``yaw``,
        ``ship_velocity``, ``ship_acceleration``, ``mount_displacement``,
        ``mount_acceleration``, ``joint_angle``, ``joint_speed``, ``joint_acceleration``,
        ``joint_torque``, ``torque_term``, ``torque_group``; case coordinates
        ``water_depth``, ``significant_wave_height``, ``peak_frequency``, ``peak_kh``;
        every variable with ``units`` and ``long_name``; the configuration in attrs.
    """
    prog = progress or (lambda f, m="": None)
    results = [undisturbed_case(cfg)]
    if on_case is not None:
        on_case(lambda done=list(results): _dataset(cfg, done))
    models: dict[int, CumminsModel] = {}
    for i, case in enumerate(cfg.cases):
        if should_stop is not None and should_stop():
            break
        prog(i / max(len(cfg.cases), 1), f"case {case.name} ({case.depth_m:g} m)")
        db = _database_for(databases, case)
        db.heading_index(cfg.heading_rad)  # raises, listing the available headings
        key = id(db)
        if key not in models:
            models[key] = cummins_model(cfg, db)
        try:
            results.append(disturbed_case(cfg, case, db, models[key], should_stop))
        except SimulationStopped:
            break
        if on_case is not None:
            on_case(lambda done=list(results): _dataset(cfg, done))
    prog(1.0, "done")
    return _dataset(cfg, results)


def _dataset(cfg: StudyConfig, results: list[CaseResult]) -> xr.Dataset:
    t = results[0].t
    names = [r.name for r in results]

    def st(attr: str) -> Array:
        return np.stack([getattr(r, attr) for r in results])

    M = st("motion")
    ct, cj = ("case", "time"), ("case", "time", "joint")
    data: dict[str, Any] = {
        "wave_elevation": (ct, st("wave_elevation"), {
            "units": "m", "long_name": "wave elevation at the ship origin (midship, waterline)"}),
    }
    for j, dof in enumerate(DOF_NAMES):
        lin = j < 3
        data[dof] = (ct, M[:, :, j], {
            "units": "m" if lin else "rad",
            "long_name": f"ship {dof}" + (" of the centre of gravity" if lin else ""),
            "frame": "paper 001 Z-up: x forward, y to port, z up"})
    data["ship_velocity"] = (("case", "time", "dof"), st("velocity"), {
        "units": "m s-1 (surge, sway, heave); rad s-1 (roll, pitch, yaw)",
        "long_name": "ship velocity (Z-up, about the centre of gravity)"})
    data["ship_acceleration"] = (("case", "time", "dof"), st("acceleration"), {
        "units": "m s-2 (surge, sway, heave); rad s-2 (roll, pitch, yaw)",
        "long_name": "ship acceleration (Z-up, about the centre of gravity)"})
    data["mount_displacement"] = (("case", "time", "axis"), st("mount_displacement"), {
        "units": "m", "long_name": "displacement of the arm's mounting point (Z-up world)"})
    data["mount_acceleration"] = (("case", "time", "axis"), st("mount_acceleration"), {
        "units": "m s-2", "long_name": "acceleration of the arm's mounting point (Z-up world)"})
    data["joint_angle"] = (cj, st("q"), {"units": "rad", "long_name": "joint angle"})
    data["joint_speed"] = (cj, st("qd"), {"units": "rad s-1", "long_name": "joint speed"})
    data["joint_acceleration"] = (cj, st("qdd"), {"units": "rad s-2",
                                                  "long_name": "joint acceleration"})
    data["joint_torque"] = (cj, st("tau"), {"units": "N m", "long_name": "joint torque"})
    data["torque_term"] = (("case", "time", "joint", "term"), st("terms"), {
        "units": "N m", "long_name": "joint torque by term (seamanip.dynamics.terms)",
        "comment": "inertia/coriolis/centripetal: joint motion only; gravity in ship axes "
                   "(includes roll/pitch); base_*: ship-motion terms (body twist "
                   "components); the terms sum to joint_torque"})
    data["torque_group"] = (("case", "time", "joint", "group"), st("groups"), {
        "units": "N m", "long_name": "joint torque by paper 001 group (Figs. 8-9)",
        "comment": "ship-motion terms merged: inertia += base_acceleration, coriolis += "
                   "base_joint_coupling + base_coriolis, centripetal += base_centripetal"})
    cases = {c.name: c for c in cfg.cases}

    def cc(fn: Callable[[SeaCase], float]) -> Array:
        return np.array([fn(cases[n]) if n in cases else np.nan for n in names])

    coords = {
        "case": ("case", names, {"long_name": "case"}),
        "time": ("time", t, {"units": "s", "long_name": "time from the start of the joint "
                                                        "motions (after the lead-in)"}),
        "joint": ("joint", list(JOINTS), {"long_name": "joint"}),
        "dof": ("dof", list(DOF_NAMES), {"long_name": "ship degree of freedom"}),
        "axis": ("axis", ["x", "y", "z"], {"long_name": "Z-up world axis"}),
        "term": ("term", list(TERM_NAMES), {"long_name": "torque term"}),
        "group": ("group", list(GROUP_NAMES), {"long_name": "paper 001 torque group"}),
        "water_depth": ("case", cc(lambda c: c.depth_m), {
            "units": "m", "long_name": "water depth (NaN: undisturbed)"}),
        "significant_wave_height": ("case", cc(lambda c: c.hs_m), {
            "units": "m", "long_name": "significant wave height"}),
        "peak_frequency": ("case", cc(lambda c: c.peak_frequency_rad_s), {
            "units": "rad s-1", "long_name": "JONSWAP peak angular frequency"}),
        "peak_kh": ("case", cc(lambda c: c.peak_kh(cfg.g)), {
            "units": "1", "long_name": "k_p h of the peak component"}),
    }
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update(
        study="paper 001 depth study (Table 7)",
        wave_heading_deg=float(cfg.heading_deg),
        wave_heading_convention="direction of propagation, from +x towards +y (Z-up)",
        seed=int(cfg.seed), n_components=int(cfg.n_components),
        omega_band_rad_s=[cfg.omega_min_rad_s, cfg.omega_max_rad_s], jitter=int(cfg.jitter),
        jonswap_gamma=[c.gamma for c in cfg.cases],
        dt_s=cfg.dt_s, lead_in_s=cfg.lead_in_s, ramp_s=cfg.ramp_s,
        memory_time_s=cfg.memory_time_s, roll_damping_ratio=cfg.roll_damping_ratio,
        mount_zup_m=list(cfg.mount_zup_m), arm_variant=cfg.arm_variant,
        trajectory_duration_s=cfg.trajectory_duration_s,
        azimuth_deg=list(cfg.azimuth_deg), elevation_deg=list(cfg.elevation_deg),
        g=cfg.g,
    )
    return ds


def seed_statistics(
    cfg: StudyConfig,
    databases: Mapping[Any, DatabaseSource],
    seeds: Sequence[int],
    progress: Callable[[float, str], None] | None = None,
    should_stop: Callable[[], bool] | None = None,
    first: xr.Dataset | None = None,
) -> dict[str, dict[str, dict[str, Any]]]:
    """Peak joint torques of every disturbed case over independent sea realisations.

    The peak |torque| over one 30 s window of a random sea is itself random: with one seed
    it may fall anywhere, early in the window included (the shipped seed puts the azimuth
    peaks at 0.45 s in every depth, since every depth shares the phases). This runs the
    cases once per seed (same spectra, ship and arm; the Cummins models are built once)
    and reports the distribution of the peaks.

    Parameters
    ----------
    cfg : StudyConfig
    databases : mapping
        As :func:`depth_study`.
    seeds : sequence of int
        Seeds of the random phases, one realisation each.
    progress : callable, optional
        ``progress(fraction, message)``.
    should_stop : callable, optional
        Checked before each realisation and during its Cummins integrations; the seeds
        done so far are used (a realisation stopped midway is dropped whole).
    first : xarray.Dataset, optional
        A :func:`depth_study` result of ``cfg`` (its seed, ``cfg.seed``) counted as the
        first realisation without running it again.

    Returns
    -------
    dict
        ``{case: {joint: {"n_seeds", "peak_mean_Nm", "peak_std_Nm" (sample standard
        deviation, ddof 1), "peak_min_Nm", "peak_max_Nm", "increment_mean_percent" (of the
        mean peak over the undisturbed peak), "peaks_in_first_second" (how many seeds'
        peaks fall in the window's first second), "paper_exceedance_fraction" (fraction
        of seeds whose peak exceeds paper 001's Table 7 value, when it has one),
        "peaks_Nm" (per seed), "seeds"}}}``.
    """
    prog = progress or (lambda f, m="": None)
    base = np.max(np.abs(undisturbed_case(cfg).tau), axis=0)
    models: dict[int, CumminsModel] = {}
    peaks: dict[str, list[np.ndarray]] = {c.name: [] for c in cfg.cases}
    when: dict[str, list[np.ndarray]] = {c.name: [] for c in cfg.cases}
    done: list[int] = []
    if first is not None:
        t0 = first["time"].values
        for case in cfg.cases:
            if case.name in first["case"].values.tolist():
                a = np.abs(first["joint_torque"].sel(case=case.name).values)
                idx = np.argmax(a, axis=0)
                peaks[case.name].append(a[idx, np.arange(a.shape[1])])
                when[case.name].append(t0[idx] - t0[0])
        done.append(int(cfg.seed))
    n = len(seeds) * max(len(cfg.cases), 1)
    for i, seed in enumerate(seeds):
        if should_stop is not None and should_stop():
            break
        c_seed = replace(cfg, seed=int(seed))
        got: list[tuple[str, np.ndarray, np.ndarray]] = []
        try:
            for k, case in enumerate(cfg.cases):
                prog((i * len(cfg.cases) + k) / n, f"seed {seed}: {case.name}")
                db = _database_for(databases, case)
                if id(db) not in models:
                    models[id(db)] = cummins_model(cfg, db)
                r = disturbed_case(c_seed, case, db, models[id(db)], should_stop)
                a = np.abs(r.tau)
                idx = np.argmax(a, axis=0)
                got.append((case.name, a[idx, np.arange(a.shape[1])], r.t[idx] - r.t[0]))
        except SimulationStopped:
            break
        for name, p, tp in got:
            peaks[name].append(p)
            when[name].append(tp)
        done.append(int(seed))
    prog(1.0, "done")
    out: dict[str, dict[str, dict[str, Any]]] = {}
    for case in cfg.cases:
        if not peaks[case.name]:
            continue
        P = np.array(peaks[case.name])
        T = np.array(when[case.name])
        out[case.name] = {}
        for j, name in enumerate(JOINTS):
            p = P[:, j]
            paper = TABLE7_PAPER.get(case.name, {}).get(f"{name}_Nm")
            out[case.name][name] = {
                "n_seeds": int(p.size),
                "peak_mean_Nm": float(p.mean()),
                "peak_std_Nm": float(p.std(ddof=1)) if p.size > 1 else 0.0,
                "peak_min_Nm": float(p.min()),
                "peak_max_Nm": float(p.max()),
                "increment_mean_percent": float(100.0 * (p.mean() - base[j]) / base[j]),
                "peaks_in_first_second": int(np.sum(T[:, j] < 1.0)),
                "paper_exceedance_fraction": (float(np.mean(p > paper)) if paper is not None
                                              else None),
                "peaks_Nm": p.tolist(),
                "seeds": list(done),
            }
    return out


def table7(ds: xr.Dataset) -> dict[str, dict[str, dict[str, float]]]:
    """Paper 001's Table 7 from a :func:`depth_study` dataset.

    Parameters
    ----------
    ds : xarray.Dataset
        Must contain the ``undisturbed`` case.

    Returns
    -------
    dict
        ``{case: {joint: {"max_abs_torque_Nm", "max_abs_speed_deg_s",
        "time_of_max_torque_s", "increment_Nm", "increment_percent"}}}``; the increments
        are over the undisturbed case (0 for it).
    """
    if "undisturbed" not in ds["case"].values.tolist():
        raise ValueError("table7: the dataset has no 'undisturbed' case; cases: "
                         f"{ds['case'].values.tolist()}")
    tau = ds["joint_torque"]
    spd = ds["joint_speed"]
    t = ds["time"].values
    out: dict[str, dict[str, dict[str, float]]] = {}
    base = np.max(np.abs(tau.sel(case="undisturbed").values), axis=0)
    for c in ds["case"].values.tolist():
        a = np.abs(tau.sel(case=c).values)
        k = np.argmax(a, axis=0)
        out[c] = {}
        for j, name in enumerate(JOINTS):
            mx = float(a[k[j], j])
            out[c][name] = {
                "max_abs_torque_Nm": mx,
                "max_abs_speed_deg_s": float(np.degrees(np.max(np.abs(
                    spd.sel(case=c).values[:, j])))),
                "time_of_max_torque_s": float(t[k[j]]),
                "increment_Nm": mx - float(base[j]),
                "increment_percent": 100.0 * (mx - float(base[j])) / float(base[j]),
            }
    return out


# ---------------------------------------------------------------------------------------
# Checks and ensembles
# ---------------------------------------------------------------------------------------
def spectral_check(
    cfg: StudyConfig, case: SeaCase, db: HydroDatabase, record_s: float,
    model: CumminsModel | None = None,
) -> dict[str, dict[str, float]]:
    """Time-domain motion statistics against the RAO-based spectral ones (same hull).

    Simulates ``record_s`` after the lead-in and compares, per dof, the record's standard
    deviation of displacement (linear trend removed: surge/sway/yaw drift) and velocity
    (mean removed) with ``sigma^2 = int |X|^2 S dw`` and ``int w^2 |X|^2 S dw`` over the
    sea's band (:func:`seamanip.ship.rao.response_std` for the displacement, the same
    RAOs with the Cummins model's declared damping).

    With ``cfg.jitter = False``, component frequencies that are integer multiples of
    ``2 pi / record_s`` and a record of exactly that length, the record's variance equals
    the discrete sum ``sum a_i^2 |X_i|^2 / 2`` with no sampling noise (discrete
    orthogonality), so the comparison measures only the Cummins solution and the
    discretisation of the spectrum.

    Parameters
    ----------
    cfg : StudyConfig
    case : SeaCase
    db : HydroDatabase
    record_s : float
        Record length after the lead-in [s].
    model : CumminsModel, optional

    Returns
    -------
    dict
        ``{dof: {"std_time", "std_spectral", "std_discrete", "vel_std_time",
        "vel_std_spectral"}}``.
    """
    m = cummins_model(cfg, db) if model is None else model
    ds = simulate_case(cfg, case, db, model=m, window_s=record_s)
    n = int(round(record_s / cfg.dt_s))
    i0 = int(np.argmin(np.abs(ds["time"].values)))
    sl = slice(i0, i0 + n)  # n samples = one full record (no end-point duplicate)
    t = ds["time"].values[sl]
    X = ds["position"].values[sl]
    V = ds["velocity"].values[sl]
    Xd = X - np.polynomial.polynomial.polyval(
        t, np.polynomial.polynomial.polyfit(t, X, 1)).T
    spec = case.spectrum()
    w = np.linspace(cfg.omega_min_rad_s, cfg.omega_max_rad_s, 4001)
    Bx = m.damping_linear
    sd = response_std(db, spec, cfg.heading_rad, omega=w, damping_ext=Bx)
    H = rao(db, cfg.heading_rad, omega=w, damping_ext=Bx)
    S = np.asarray(spec(w))
    sv = np.sqrt(np.trapezoid(np.abs(H) ** 2 * (w**2 * S)[:, None], w, axis=0))
    sea = case_sea(cfg, case)
    Hi = rao(db, cfg.heading_rad, omega=sea.omega, damping_ext=Bx)
    sdisc = np.sqrt(0.5 * np.sum((sea.amplitude[:, None] * np.abs(Hi)) ** 2, axis=0))
    out = {}
    for j, dof in enumerate(DOF_NAMES):
        out[dof] = {"std_time": float(np.std(Xd[:, j])), "std_spectral": float(sd[j]),
                    "std_discrete": float(sdisc[j]),
                    "vel_std_time": float(np.std(V[:, j])), "vel_std_spectral": float(sv[j])}
    return out


def frequency_domain_std(
    cfg: StudyConfig, case: SeaCase, db: HydroDatabase, n_omega: int = 4001
) -> dict[str, float]:
    """Noise-free (spectral) standard deviations of the motions of one case.

    ``sigma^2 = int |H(w)|^2 S(w) dw`` over the sea's band with the study's declared roll
    damping: the six motions (:func:`seamanip.ship.rao.response_std`), the six
    accelerations (``w^4`` weighting) and the mounting point's acceleration per axis. Used to
    separate the effect of depth (same spectrum, different database) from the noise of
    one realisation.

    Parameters
    ----------
    cfg : StudyConfig
    case : SeaCase
    db : HydroDatabase
    n_omega : int
        Integration points.

    Returns
    -------
    dict
        ``{dof: std}`` [m, rad], ``{dof + "_acc": std}`` [m/s^2, rad/s^2] and
        ``{"mount_acc_x", "mount_acc_y", "mount_acc_z"}`` [m/s^2].
    """
    Bx = build_cummins_model(db, dt=cfg.dt_s, memory_time=cfg.memory_time_s,
                             roll_damping_ratio=cfg.roll_damping_ratio).damping_linear
    w = np.linspace(cfg.omega_min_rad_s, cfg.omega_max_rad_s, int(n_omega))
    spec = case.spectrum()
    S = np.asarray(spec(w))
    sd = response_std(db, spec, cfg.heading_rad, omega=w, damping_ext=Bx)
    H = rao(db, cfg.heading_rad, omega=w, damping_ext=Bx)
    sa = np.sqrt(np.trapezoid(np.abs(H) ** 2 * (w**4 * S)[:, None], w, axis=0))
    Hp = point_rao(H, cfg.mount_zup_m, db.rotation_center)
    sp = np.sqrt(np.trapezoid(np.abs(Hp) ** 2 * (w**4 * S)[:, None], w, axis=0))
    out = {d: float(sd[j]) for j, d in enumerate(DOF_NAMES)}
    out.update({f"{d}_acc": float(sa[j]) for j, d in enumerate(DOF_NAMES)})
    out.update({f"mount_acc_{a}": float(sp[j]) for j, a in enumerate("xyz")})
    return out


def seed_ensemble(
    cfg: StudyConfig, databases: Mapping[Any, DatabaseSource], seeds: Sequence[int],
    progress: Callable[[float, str], None] | None = None,
) -> xr.Dataset:
    """Table 7's maxima over an ensemble of seeds (how much of a depth difference is noise).

    Parameters
    ----------
    cfg : StudyConfig
    databases : mapping
        As for :func:`depth_study`.
    seeds : sequence of int
    progress : callable, optional

    Returns
    -------
    xarray.Dataset
        ``max_abs_torque`` (seed, case, joint) [N m].
    """
    dbs = {k: _as_database(v) for k, v in databases.items()}
    vals = []
    seeds = [int(s) for s in seeds]
    for i, s in enumerate(seeds):
        if progress is not None:
            progress(i / len(seeds), f"seed {s}")
        ds = depth_study(cfg.with_(seed=s), dbs)
        vals.append(np.max(np.abs(ds["joint_torque"].values), axis=1))
        cases = ds["case"].values.tolist()
    return xr.Dataset(
        {"max_abs_torque": (("seed", "case", "joint"), np.array(vals),
                            {"units": "N m", "long_name": "peak |joint torque| in the window"})},
        coords={"seed": ("seed", seeds, {"long_name": "seed of the wave phases"}),
                "case": cases, "joint": list(JOINTS)})
