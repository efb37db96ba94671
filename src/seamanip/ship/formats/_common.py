"""Shared parts of the hydrodynamic-database readers and writers.

* :class:`FormatError`: one-line error naming the file, the line and what is wrong (a
  :class:`seamanip.scenarios.load.ScenarioError`, so the CLI reports it with exit code 2).
* :func:`make_dataset`: the internal database from plain SI arrays, in the layout of
  :func:`seamanip.ship.bem.build_database` (Capytaine's dataset, Capytaine's Z-up frame,
  ``exp(-i omega t)``), which :func:`seamanip.ship.rao.load_hydro_database` and
  :mod:`seamanip.ship.cummins` consume.
* :func:`check_physics`: reciprocity and passivity checks of read data (errors, not
  cleaning: a file is used as it is or refused).
* :func:`write_files`: a writer's files written atomically as a group, honouring the
  umask (the procedure of :func:`seamanip.sim.results.write_files_atomic`).
* :func:`export_arrays`: the SI arrays of a database, for the writers.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from seamanip.scenarios.load import ScenarioError

Array = NDArray[np.float64]
CArray = NDArray[np.complex128]

#: Capytaine's rigid-body dof names, [linear; angular] (WAMIT / Nemoh / BEMIO modes 1-6).
DOFS = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
#: Number of rotational indices of a dof pair (i, j), 0-based: 0, 1 or 2.
N_ROT = (np.arange(6)[:, None] >= 3).astype(int) + (np.arange(6)[None, :] >= 3).astype(int)
#: Default relative tolerances of :func:`check_physics`.
SYMMETRY_TOL = 0.1
NEGATIVE_DAMPING_TOL = 1e-2


class FormatError(ScenarioError):
    """A hydrodynamic-database file that cannot be read as it is: one line.

    ``file:line: field: what is wrong; got X; allowed: Y`` (the CLI prints it and exits with
    code 2, as for a bad scenario file).

    Parameters
    ----------
    message : str
        What is wrong.
    file : str or Path
        The file concerned.
    line : int, optional
        1-based line number in ``file``.
    field : str, optional
        Dataset path (HDF5), column or quantity concerned.
    value : Any, optional
        The bad value.
    allowed : str, optional
        What is allowed instead.
    """

    def __init__(self, message: str, file: str | Path, line: int | None = None, *,
                 field: str | None = None, value: Any = ScenarioError.NO_VALUE,
                 allowed: str | None = None) -> None:
        super().__init__(message, file=file, field=field, value=value, allowed=allowed,
                         line=line)


# ---------------------------------------------------------------------------------------
# Atomic writes
# ---------------------------------------------------------------------------------------
def write_files(contents: Mapping[Path, bytes | memoryview]) -> list[Path]:
    """Write a writer's files as a group, atomically, honouring the umask.

    The parent directories are created, then
    :func:`seamanip.sim.results.write_files_atomic` (the procedure of every file seamanip
    writes, ``results.nc`` included): each file through a temporary file of mode ``0o666``
    minus the umask, flushed, and all renamed onto their targets only once every one is on
    disk (a failure before leaves every target untouched and no temporary file); a full
    disk is refused before writing (``ENOSPC``).

    Parameters
    ----------
    contents : mapping of Path to bytes
        Target file -> content.

    Returns
    -------
    list of Path
        The files written, in the mapping's order.
    """
    from seamanip.sim.results import write_files_atomic

    for p in contents:
        p.parent.mkdir(parents=True, exist_ok=True)
    return write_files_atomic(contents)


# ---------------------------------------------------------------------------------------
# The internal dataset
# ---------------------------------------------------------------------------------------
def _dof_da(M: Array, name: str, attrs: dict | None = None) -> xr.DataArray:
    return xr.DataArray(np.asarray(M, dtype=float), dims=("influenced_dof", "radiating_dof"),
                        coords={"influenced_dof": list(DOFS), "radiating_dof": list(DOFS)},
                        name=name, attrs=attrs or {})


def make_dataset(
    *,
    omega: Array,
    added_mass: Array,
    radiation_damping: Array,
    excitation_force: CArray,
    wave_direction: Array,
    hydrostatic_stiffness: Array,
    rotation_center: Array,
    rho: float,
    g: float,
    water_depth: float,
    added_mass_inf: Array | None = None,
    inertia_matrix: Array | None = None,
    froude_krylov_force: CArray | None = None,
    diffraction_force: CArray | None = None,
    center_of_mass: Array | None = None,
    center_of_buoyancy: Array | None = None,
    displaced_volume: float | None = None,
    body_name: str = "body",
    attrs: Mapping[str, Any] | None = None,
) -> xr.Dataset:
    """The internal database from SI arrays (Capytaine's layout and frame, ``exp(-i w t)``).

    Parameters
    ----------
    omega : ndarray, shape (W,)
        Finite angular frequencies [rad/s], increasing (0 allowed).
    added_mass, radiation_damping : ndarray, shape (W, 6, 6)
        ``A``, ``B`` [influenced, radiating] in kg, kg m, kg m^2 (and per second for ``B``).
    excitation_force : ndarray, complex, shape (W, D, 6)
        Per unit wave amplitude, Capytaine's ``exp(-i w t)`` convention, wave phase zero at
        the origin; NaN where the source has no value (e.g. ``omega = 0``).
    wave_direction : ndarray, shape (D,)
        Direction of propagation [rad], from +x towards +y (Capytaine, WAMIT, Nemoh).
    hydrostatic_stiffness : ndarray, shape (6, 6)
        Hydrostatic and gravity stiffness about ``rotation_center``.
    rotation_center : ndarray, shape (3,)
        Reference point of rotations and moments [m], frame origin on the calm free surface.
    rho, g, water_depth : float
        [kg/m^3], [m/s^2], [m] (``inf``: deep water).
    added_mass_inf : ndarray, shape (6, 6), optional
        ``A(omega = inf)``.
    inertia_matrix : ndarray, shape (6, 6), optional
        Rigid-body mass matrix about ``rotation_center``.
    froude_krylov_force, diffraction_force : ndarray, complex, shape (W, D, 6), optional
        The two parts of the excitation, same convention.
    center_of_mass, center_of_buoyancy : ndarray, shape (3,), optional
        [m].
    displaced_volume : float, optional
        [m^3]; stored as ``disp_mass = rho V`` (Capytaine's name).
    body_name : str
        Capytaine's ``body`` coordinate.
    attrs : mapping, optional
        Dataset attributes (source, conventions applied).

    Returns
    -------
    xarray.Dataset
        Variables ``added_mass``, ``radiation_damping``, ``excitation_force`` (and
        ``Froude_Krylov_force``, ``diffraction_force`` when given),
        ``hydrostatic_stiffness``, ``inertia_matrix`` and ``added_mass_infinite_frequency``
        when known, ``center_of_buoyancy``, ``disp_mass``; coordinates ``omega``, ``period``,
        ``freq``, ``wavenumber``, ``wavelength``, ``influenced_dof``, ``radiating_dof``,
        ``wave_direction``, ``rotation_center``, ``center_of_mass``, ``rho``, ``g``,
        ``water_depth``, ``forward_speed``, ``body``.
    """
    from seamanip.ship.bem import wavenumber

    w = np.asarray(omega, dtype=float)
    beta = np.asarray(wave_direction, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.zeros_like(w)
        k[w > 0] = wavenumber(w[w > 0], water_depth, g)
        period = np.where(w > 0, 2 * np.pi / np.where(w > 0, w, 1.0), np.inf)
        wavelength = np.where(k > 0, 2 * np.pi / np.where(k > 0, k, 1.0), np.inf)
    coords: dict[str, Any] = {
        "omega": ("omega", w, {"long_name": "Angular frequency", "units": "rad/s"}),
        "freq": ("omega", w / (2 * np.pi), {"long_name": "Frequency", "units": "Hz"}),
        "period": ("omega", period, {"long_name": "Period", "units": "s"}),
        "wavenumber": ("omega", k, {"long_name": "Angular wavenumber", "units": "rad/m"}),
        "wavelength": ("omega", wavelength, {"long_name": "Wave length", "units": "m"}),
        "influenced_dof": ("influenced_dof", list(DOFS)),
        "radiating_dof": ("radiating_dof", list(DOFS)),
        "wave_direction": ("wave_direction", beta,
                           {"long_name": "Wave direction", "units": "rad"}),
        "space_coordinate": ("space_coordinate", ["x", "y", "z"]),
        "rotation_center": ("space_coordinate", np.asarray(rotation_center, dtype=float)),
        "body": body_name,
        "g": float(g),
        "rho": float(rho),
        "water_depth": float(water_depth),
        "forward_speed": 0.0,
    }
    if center_of_mass is not None:
        coords["center_of_mass"] = ("space_coordinate", np.asarray(center_of_mass, dtype=float))
    mat3 = ("omega", "influenced_dof", "radiating_dof")
    exc3 = ("omega", "wave_direction", "influenced_dof")
    data: dict[str, Any] = {
        "added_mass": (mat3, np.asarray(added_mass, dtype=float),
                       {"long_name": "Added mass"}),
        "radiation_damping": (mat3, np.asarray(radiation_damping, dtype=float),
                              {"long_name": "Radiation damping"}),
        "excitation_force": (exc3, np.asarray(excitation_force, dtype=complex),
                             {"long_name": "Excitation force per unit wave amplitude"}),
        "hydrostatic_stiffness": _dof_da(hydrostatic_stiffness, "hydrostatic_stiffness",
                                         {"long_name": "Hydrostatic stiffness",
                                          "units": "N/m, N, N m"}),
    }
    if froude_krylov_force is not None:
        data["Froude_Krylov_force"] = (exc3, np.asarray(froude_krylov_force, dtype=complex))
    if diffraction_force is not None:
        data["diffraction_force"] = (exc3, np.asarray(diffraction_force, dtype=complex))
    if inertia_matrix is not None:
        data["inertia_matrix"] = _dof_da(inertia_matrix, "inertia_matrix",
                                         {"long_name": "Rigid-body inertia matrix",
                                          "units": "kg, kg m, kg m^2"})
    if added_mass_inf is not None:
        data["added_mass_infinite_frequency"] = _dof_da(
            added_mass_inf, "added_mass_infinite_frequency",
            {"long_name": "Added mass at infinite frequency",
             "units": "kg, kg m, kg m^2 by dof pair"})
    if center_of_buoyancy is not None:
        data["center_of_buoyancy"] = ("space_coordinate",
                                      np.asarray(center_of_buoyancy, dtype=float),
                                      {"long_name": "Centre of buoyancy", "units": "m"})
    if displaced_volume is not None:
        data["disp_mass"] = ((), float(rho) * float(displaced_volume),
                             {"long_name": "Displaced mass", "units": "kg"})
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update({
        "frame": "Capytaine: x forward, y to port, z up; origin on the calm free surface; "
                 "rotations about rotation_center",
        "time_convention": "complex amplitudes X with x(t) = Re(X exp(-i omega t)) (Capytaine)",
        "wave_direction_convention": "beta: direction of propagation, from +x towards +y "
                                     "(0 following, pi/2 travelling to port, pi head seas)",
        "rho": float(rho),
        "g": float(g),
        "water_depth_m": float(water_depth),
    })
    if attrs:
        ds.attrs.update({k: (v if isinstance(v, (str, int, float)) else json.dumps(v))
                         for k, v in attrs.items()})
    return ds


# ---------------------------------------------------------------------------------------
# Arrays out of a database (for the writers)
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True)
class DatabaseArrays:
    """SI arrays of a database in Capytaine's conventions (input of the writers).

    Attributes
    ----------
    omega : ndarray, shape (W,)
        Finite frequencies [rad/s], increasing.
    A, B : ndarray, shape (W, 6, 6)
        Added mass and damping.
    F : ndarray, complex, shape (W, D, 6)
        Excitation (NaN where undefined).
    FK, DF : ndarray or None
        Froude-Krylov and diffraction parts.
    beta : ndarray, shape (D,)
        Wave directions [rad].
    A_inf, M : ndarray or None, shape (6, 6)
        Infinite-frequency added mass, rigid-body inertia.
    C : ndarray, shape (6, 6)
        Hydrostatic stiffness.
    rotation_center : ndarray, shape (3,)
    center_of_mass, center_of_buoyancy : ndarray or None, shape (3,)
    volume : float or None
        Displaced volume [m^3].
    rho, g, water_depth : float
    name : str
        Body name.
    """

    omega: Array
    A: Array
    B: Array
    F: CArray
    FK: CArray | None
    DF: CArray | None
    beta: Array
    A_inf: Array | None
    M: Array | None
    C: Array
    rotation_center: Array
    center_of_mass: Array | None
    center_of_buoyancy: Array | None
    volume: float | None
    rho: float
    g: float
    water_depth: float
    name: str


def _scalar(ds: xr.Dataset, name: str, default: float | None = None) -> float:
    if name in ds.variables:
        return float(np.asarray(ds[name].values).reshape(-1)[0])
    if name in ds.attrs:
        return float(ds.attrs[name])
    if default is None:
        raise ValueError(f"database has no {name!r}")
    return default


def export_arrays(ds: xr.Dataset) -> DatabaseArrays:
    """The SI arrays of a database (as read by :func:`seamanip.ship.bem.load_database`).

    ``omega = inf`` entries (Capytaine's own ``A_inf`` form) become ``A_inf``; complex values
    split along a ``complex`` dimension are merged.

    Parameters
    ----------
    ds : xarray.Dataset
        Internal database (Capytaine layout) of one body with the six rigid-body dofs.

    Returns
    -------
    DatabaseArrays
    """
    from seamanip.ship.rao import _merge_complex, _squeeze_scalar_dims

    ds = _squeeze_scalar_dims(_merge_complex(ds), None)
    d = list(DOFS)
    for c in ("radiating_dof", "influenced_dof"):
        ds = ds.assign_coords({c: ds[c].astype(str)})

    def mat3(v: str) -> Array:
        da = ds[v].sel(influenced_dof=d, radiating_dof=d).transpose(
            "omega", "influenced_dof", "radiating_dof")
        return np.real(np.asarray(da.values))

    def exc(v: str) -> CArray | None:
        if v not in ds:
            return None
        return np.asarray(ds[v].sel(influenced_dof=d).transpose(
            "omega", "wave_direction", "influenced_dof").values, dtype=complex)

    w_all = np.asarray(ds.omega.values, dtype=float)
    fin = np.isfinite(w_all)
    order = np.argsort(w_all[fin])
    A_all, B_all = mat3("added_mass"), mat3("radiation_damping")
    A_inf = None
    if np.any(~fin):
        A_inf = A_all[~fin][0]
    elif "added_mass_infinite_frequency" in ds:
        A_inf = np.real(np.asarray(ds["added_mass_infinite_frequency"].sel(
            influenced_dof=d, radiating_dof=d).values))
    F = exc("excitation_force")
    FK, DF = exc("Froude_Krylov_force"), exc("diffraction_force")
    if F is None:
        if FK is None or DF is None:
            raise ValueError("database has no excitation_force (nor Froude-Krylov + diffraction)")
        F = FK + DF

    def cut(x: Any) -> Any:
        return None if x is None else x[fin][order]

    def mat(v: str) -> Array | None:
        if v not in ds:
            return None
        return np.real(np.asarray(ds[v].sel(influenced_dof=d, radiating_dof=d).values))

    def vec(v: str) -> Array | None:
        return np.asarray(ds[v].values, dtype=float).reshape(3) if v in ds.variables else None

    rc = vec("rotation_center")
    com = vec("center_of_mass")
    if rc is None:
        if com is None:
            raise ValueError("database has neither rotation_center nor center_of_mass")
        rc = com
    rho = _scalar(ds, "rho")
    vol = float(ds["disp_mass"].values) / rho if "disp_mass" in ds else None
    name = str(ds["body"].values) if "body" in ds.variables else "body"
    return DatabaseArrays(
        omega=w_all[fin][order], A=cut(A_all), B=cut(B_all), F=cut(F), FK=cut(FK), DF=cut(DF),
        beta=np.atleast_1d(np.asarray(ds.wave_direction.values, dtype=float)),
        A_inf=A_inf, M=mat("inertia_matrix"), C=mat("hydrostatic_stiffness"),
        rotation_center=rc, center_of_mass=com, center_of_buoyancy=vec("center_of_buoyancy"),
        volume=vol, rho=rho, g=_scalar(ds, "g"),
        water_depth=_scalar(ds, "water_depth", np.inf), name=name,
    )


# ---------------------------------------------------------------------------------------
# Physics checks of read data
# ---------------------------------------------------------------------------------------
def _peaks(M: Array) -> Array:
    """Per-dof scale ``P_i = max_w |M_ii(w)|``, floored by kind (translation / rotation).

    The floor is 1e-6 of the largest ``P`` of the same kind: a dof with identically zero
    terms (yaw of an axisymmetric body) is measured against its kind's typical size, not
    against noise.
    """
    P = np.max(np.abs(np.einsum("kii->ki", M)), axis=0) if M.size else np.ones(6)
    for sl in (slice(0, 3), slice(3, 6)):
        ref = float(P[sl].max())
        P[sl] = np.maximum(P[sl], 1e-6 * ref if ref > 0 else 1.0)
    return P


def check_physics(
    path: Path,
    omega: Array,
    A: Array,
    B: Array,
    where: Any,
    *,
    symmetry_tol: float = SYMMETRY_TOL,
    negative_damping_tol: float = NEGATIVE_DAMPING_TOL,
) -> None:
    """Refuse asymmetric ``A``/``B`` and negative damping (Newman 1977, secs. 6.17, 6.12).

    ``A(w)`` and ``B(w)`` are symmetric (reciprocity) and ``B(w)`` is positive
    semi-definite (radiated power >= 0). With the unit-consistent per-dof scale
    ``P_i = max_w |M_ii(w)|`` (floored at 1e-6 of the largest of the same kind), refused
    are: a relative asymmetry ``|M_ij - M_ji| / sqrt(P_i P_j)`` above ``symmetry_tol``; a
    diagonal damping ``B_ii(w) < -negative_damping_tol * P_i`` (the scale of the cleaning
    in :func:`seamanip.ship.bem.check_and_clean`).

    Parameters
    ----------
    path : Path
        File named in the error.
    omega : ndarray, shape (W,)
    A, B : ndarray, shape (W, 6, 6)
        SI values.
    where : callable
        ``where(var, k, i, j) -> (line or None, field or None)``: source location of an
        entry, for the message.
    symmetry_tol, negative_damping_tol : float
        Relative tolerances.

    Raises
    ------
    FormatError
        On the worst violation, naming its frequency, dof pair and line.
    """
    for var, M in (("added_mass", A), ("radiation_damping", B)):
        P = _peaks(M)
        rel = np.abs(M - np.swapaxes(M, 1, 2)) / np.sqrt(np.outer(P, P))[None]
        if rel.size and rel.max() > symmetry_tol:
            k, i, j = np.unravel_index(int(np.argmax(rel)), rel.shape)
            line, field = where(var, int(k), int(i), int(j))
            raise FormatError(
                f"{var} is not symmetric at omega={omega[k]:.6g} rad/s: ({i + 1},{j + 1}) = "
                f"{M[k, i, j]:.6g} but ({j + 1},{i + 1}) = {M[k, j, i]:.6g} (relative "
                f"asymmetry {rel[k, i, j]:.3g})", path, line, field=field,
                allowed=f"reciprocal data, relative asymmetry <= {symmetry_tol:g}")
    diag = np.einsum("kii->ki", B)
    rel = -diag / _peaks(B)[None]
    if rel.size and rel.max() > negative_damping_tol:
        k, i = np.unravel_index(int(np.argmax(rel)), rel.shape)
        line, field = where("radiation_damping", int(k), int(i), int(i))
        raise FormatError(
            f"negative radiation damping B({i + 1},{i + 1}) = {diag[k, i]:.6g} at "
            f"omega={omega[k]:.6g} rad/s ({100 * rel[k, i]:.3g} % of its peak)", path, line,
            field=field, allowed=f"B_ii >= -{negative_damping_tol:g} x max B_ii (radiated "
            "power >= 0)")


def no_location(var: str, k: int, i: int, j: int) -> tuple[None, str]:
    """Location function for :func:`check_physics` when nothing finer than the file is known.

    Parameters
    ----------
    var : str
        Variable name.
    k, i, j : int
        Frequency and dof indices.

    Returns
    -------
    tuple
        ``(None, var)``.
    """
    return None, var
