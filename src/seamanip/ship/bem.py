"""Hydrodynamic database of the ship with Capytaine (paper 001, Sec. II.C.2-3, inputs of eq. 24).

Paper 001 obtains its ship's hydrodynamics from ANSYS Aqwa (commercial). Here the same
frequency-domain quantities come from the open BEM solver Capytaine (v3 API), for the
parametric hull of :mod:`seamanip.ship.hull`:

* added mass ``A(omega)``, radiation damping ``B(omega)`` (6 x 6, rotation centre at G),
* excitation force = Froude-Krylov + diffraction for each wave heading,
* ``A_inf`` (Capytaine's ``omega = inf`` radiation problems) for the Cummins equation,
* hydrostatic stiffness (Capytaine, rigid-body formula with the given mass and G) and the
  rigid-body inertia from Table 2's mass and radii of gyration (not from the mesh),

at a **finite** water depth, with ``rho = 1025`` and ``g = 9.81`` passed explicitly
(Capytaine's default rho is 1000), using the hull's port/starboard reflection symmetry
(about half the cost, see ``benchmarks/bench_bem.py``) and a lid on the interior waterplane
against irregular frequencies.

The raw Capytaine output is checked and cleaned (:func:`check_and_clean`): A and B are
symmetrised, couplings that port/starboard symmetry forbids are zeroed, tiny negative
damping is clipped (eigenvalues of the scaled matrix), and everything done is reported in
the dataset attributes (``cleaning_report``, JSON) and printed.

A_inf
-----
``added_mass_infinite_frequency`` comes from the ``omega = inf`` radiation problems solved in
**infinite depth** for every database. Capytaine's finite-depth Green function at
``omega = inf`` (its large-``kh`` Prony fit) was not usable for this hull: heave A_inf at
50 m was -1.8 %, -1.6 %, -2.9 % below deep water on the 40x8, 60x12, 80x16 meshes (no
convergence), and -0.13 % at 750 m where the bottom's true effect is ~1e-6. The deep-water
value converges (0.7 %, 0.35 % steps). The physical bottom effect at high frequency is
small: A33 at omega = 2 rad/s differs by 0.14 % between 50 m and deep water.

Conventions of the stored database (Capytaine's own, so that its tools read it):

* frame: x forward, y to port, z up, origin on the calm waterline at midship;
  ``rotation_center`` = centre of gravity; dofs Surge, Sway, Heave, Roll, Pitch, Yaw;
* complex amplitudes with time factor ``exp(-i omega t)``: ``x(t) = Re(X exp(-i omega t))``
  (Capytaine's convention, see its documentation "conventions"); the excitation is per unit
  wave amplitude, wave phase zero at the origin;
* ``wave_direction`` beta [rad]: direction the waves propagate *to*, from +x towards +y
  (0 = following seas, pi = head seas, pi/2 = waves travelling to port = from starboard).

Command to (re)generate the shipped databases (a few minutes per depth on one core)::

    python -m seamanip.ship.bem build --depth 50 --depth 750 --depth 3000 \
        --out src/seamanip/data/
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
import warnings
from dataclasses import asdict, dataclass
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike, NDArray

from seamanip.ship.hull import (
    HullParams,
    MeshParams,
    make_hull_mesh,
    make_lid_mesh,
)

Array = NDArray[np.float64]
LOG = logging.getLogger(__name__)

#: Capytaine's names of the six rigid-body dofs, in [linear; angular] order.
DOFS = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
#: Dofs even / odd under the port-starboard reflection y -> -y.
SYMMETRIC_DOFS = ("Surge", "Heave", "Pitch")
ANTISYMMETRIC_DOFS = ("Sway", "Roll", "Yaw")

#: Capytaine's finite-depth Green function (Prony decomposition) fails for k h < 0.1.
MIN_KH = 0.1

#: Default study frequencies [rad/s]: 0.2-3.5 in 67 equal steps of 0.05 rad/s.
#: * 0.2 rad/s: k h = 0.45 at 50 m (Capytaine's limit k h >= 0.1 is at 0.044 rad/s); the
#:   JONSWAP spectra of Table 3 (peaks 0.46-0.50 rad/s) carry < 1e-6 of their energy below.
#: * 3.5 rad/s: well above the heave, pitch (1.67-1.70 rad/s) and roll (1.36 rad/s)
#:   natural frequencies of this hull, as far into the damping tail needed by the Cummins
#:   kernel K(t) = 2/pi int B cos(omega t) d omega as the production mesh allows (panel
#:   radius <= wavelength/8: 0.62 m vs 0.63 m). B has not decayed there (heave 0.36, roll
#:   0.71 of its peak): the kernel needs a tail model beyond 3.5 rad/s.
#: * step 0.05 rad/s: 7 points across each spectral peak region 0.3-0.65 rad/s and a
#:   repetition time 2 pi / d_omega = 126 s for the kernel (decayed within ~30 s).
DEFAULT_OMEGAS = np.round(np.arange(0.2, 3.5 + 1e-9, 0.05), 10)
#: Default headings [deg]: following, stern-quartering, beam, bow-quartering, head seas.
DEFAULT_HEADINGS_DEG = (0.0, 45.0, 90.0, 135.0, 180.0)
DEFAULT_HEADINGS = tuple(float(b) for b in np.deg2rad(DEFAULT_HEADINGS_DEG))
#: Default production mesh (convergence check in docs/ship_hydrodynamics.md).
DEFAULT_MESH = MeshParams(nx=60, nz=12, ny_lid=6, lid_z=0.0)
#: Water depths of paper 001 Table 3 [m].
PAPER001_DEPTHS = (50.0, 750.0, 3000.0)


# ---------------------------------------------------------------------------------------
# Dispersion (local helper: the database must not depend on the waves package)
# ---------------------------------------------------------------------------------------
def wavenumber(omega: ArrayLike, water_depth: float, g: float = 9.81) -> Array:
    """Wavenumber from the finite-depth dispersion relation ``omega^2 = g k tanh(k h)``.

    Parameters
    ----------
    omega : array_like
        Angular frequencies [rad/s], > 0.
    water_depth : float
        ``h`` [m], > 0 or ``inf``.
    g : float
        Gravity [m/s^2].

    Returns
    -------
    ndarray
        ``k`` [rad/m], same shape as ``omega``; Newton iterations to machine precision.
    """
    w = np.asarray(omega, dtype=float)
    k0 = w**2 / g
    if not np.isfinite(water_depth):
        return k0
    h = float(water_depth)
    # Initial guess (Fenton & McKee 1990 explicit approximation), then Newton on
    # f(k) = g k tanh(kh) - w^2.
    k = k0 / np.tanh((k0 * h) ** 0.75) ** (2.0 / 3.0)
    for _ in range(50):
        t = np.tanh(k * h)
        f = g * k * t - w**2
        df = g * t + g * k * h * (1.0 - t**2)
        dk = f / df
        k = k - dk
        if np.all(np.abs(dk) <= 1e-15 * np.abs(k)):
            break
    return k


def min_omega_for_depth(water_depth: float, g: float = 9.81) -> float:
    """Lowest angular frequency with ``k h >= 0.1`` (Capytaine's finite-depth limit) [rad/s].

    Parameters
    ----------
    water_depth : float
        Water depth ``h`` [m] (``inf``: deep water, no limit).
    g : float
        Gravity [m/s^2].

    Returns
    -------
    float
        ``omega = sqrt(g k tanh(k h))`` at ``k h = MIN_KH``.
    """
    if not np.isfinite(water_depth):
        return 0.0
    k = MIN_KH / water_depth
    return float(np.sqrt(g * k * np.tanh(MIN_KH)))


def _validate(omegas: ArrayLike, water_depth: float, wave_directions: ArrayLike, rho: float,
              g: float) -> tuple[Array, Array]:
    w = np.asarray(omegas, dtype=float).ravel()
    if w.size == 0 or not np.all(np.isfinite(w)) or np.any(w <= 0):
        raise ValueError(f"omegas must be finite and > 0 rad/s, got {w!r}")
    if np.any(np.diff(np.sort(w)) == 0):
        raise ValueError(f"omegas must be distinct, got {w!r}")
    if not (water_depth > 0):
        raise ValueError(f"water_depth must be > 0 m (or inf), got {water_depth!r}")
    for n, v in (("rho", rho), ("g", g)):
        if not (np.isfinite(v) and v > 0):
            raise ValueError(f"{n} must be finite and > 0, got {v!r}")
    kh = wavenumber(w, water_depth, g) * water_depth
    bad = w[kh < MIN_KH]
    if bad.size:
        raise ValueError(
            f"omegas {bad.tolist()} rad/s give k*h < {MIN_KH} at water_depth={water_depth} m; "
            "Capytaine's finite-depth Green function returns NaN there. Allowed: omega >= "
            f"{min_omega_for_depth(water_depth, g):.4f} rad/s at this depth."
        )
    beta = np.asarray(wave_directions, dtype=float).ravel()
    if beta.size == 0 or not np.all(np.isfinite(beta)) or np.any(np.abs(beta) > 2 * np.pi + 1e-9):
        raise ValueError(
            f"wave_directions must be angles in radians within [-2 pi, 2 pi], got {beta!r}"
        )
    return np.sort(w), beta


# ---------------------------------------------------------------------------------------
# Body
# ---------------------------------------------------------------------------------------
def _dof_matrix(M: ArrayLike, name: str) -> xr.DataArray:
    return xr.DataArray(
        np.asarray(M, dtype=float),
        dims=("influenced_dof", "radiating_dof"),
        coords={"influenced_dof": list(DOFS), "radiating_dof": list(DOFS)},
        name=name,
    )


@dataclass(frozen=True)
class BodyMass:
    """Mass properties of a floating body given by its own mesh (no ship dimensions).

    Parameters
    ----------
    mass : float
        Mass [kg] (for a freely floating body: the displaced mass of its mesh).
    center_of_gravity : array_like, shape (3,)
        Centre of gravity in the mesh's (Capytaine's) frame: x forward, y to port, z up,
        z = 0 on the calm waterline [m].
    inertia_cg : array_like, shape (3, 3)
        Rotational inertia about the centre of gravity, the same axes [kg m^2]
        (symmetric positive definite).
    name : str
        A name for the body.
    """

    mass: float
    center_of_gravity: Array
    inertia_cg: Array
    name: str = "body"

    def __post_init__(self) -> None:
        if not (np.isfinite(self.mass) and self.mass > 0):
            raise ValueError(f"BodyMass: mass = {self.mass!r}; allowed finite and > 0 kg.")
        c = np.asarray(self.center_of_gravity, dtype=float).reshape(-1)
        if c.shape != (3,) or not np.all(np.isfinite(c)):
            raise ValueError(f"BodyMass: center_of_gravity = {self.center_of_gravity!r}; "
                             "allowed 3 finite values [m].")
        inertia = np.asarray(self.inertia_cg, dtype=float)
        if (inertia.shape != (3, 3) or not np.allclose(inertia, inertia.T)
                or np.any(np.linalg.eigvalsh(inertia) <= 0)):
            raise ValueError(f"BodyMass: inertia_cg = {self.inertia_cg!r}; allowed a symmetric "
                             "positive-definite 3x3 matrix [kg m^2].")
        object.__setattr__(self, "center_of_gravity", c)
        object.__setattr__(self, "inertia_cg", inertia)

    @classmethod
    def from_hull(cls, hull: HullParams) -> BodyMass:
        """Mass, CoG and diagonal inertia (radii of gyration) of a parametric hull.

        Parameters
        ----------
        hull : HullParams
            The parametric hull (its CoG from ``cog_z`` or the Table-2 reading).

        Returns
        -------
        BodyMass
        """
        k = np.asarray(hull.radii_of_gyration, dtype=float)
        return cls(float(hull.mass), hull.cog, hull.mass * np.diag(k**2), hull.name)

    @property
    def port_starboard_symmetric(self) -> bool:
        """CoG on the centre plane and no roll-pitch / pitch-yaw products of inertia."""
        scale = float(np.max(np.abs(self.inertia_cg)))
        return (abs(self.center_of_gravity[1]) <= 1e-12 * max(1.0, float(
            np.max(np.abs(self.center_of_gravity))))
                and abs(self.inertia_cg[0, 1]) <= 1e-12 * scale
                and abs(self.inertia_cg[1, 2]) <= 1e-12 * scale)

    def mass_matrix(self) -> Array:
        """6x6 rigid-body mass matrix about the centre of gravity, [linear; angular].

        Returns
        -------
        ndarray, shape (6, 6)
        """
        from seamanip.frames import spatial_inertia

        return spatial_inertia(self.mass, np.zeros(3), self.inertia_cg)


def is_port_starboard_symmetric_mesh(mesh) -> bool:
    """Whether a Capytaine mesh *declares* port/starboard reflection symmetry (plane xOz).

    Parameters
    ----------
    mesh : capytaine mesh
        Any Capytaine mesh.

    Returns
    -------
    bool
        True for a ``ReflectionSymmetricMesh`` about the plane ``xOz`` (y -> -y). A plain
        mesh is not assumed symmetric, whatever its shape.
    """
    import capytaine as cpt

    return isinstance(mesh, cpt.ReflectionSymmetricMesh) and str(
        getattr(mesh, "plane", "")) == "xOz"


def make_body(
    hull: HullParams | None,
    mesh: MeshParams | None = None,
    *,
    symmetric: bool = True,
    lid: bool = True,
    rho: float = 1025.0,
    g: float = 9.81,
    hull_mesh=None,
    mass_properties: BodyMass | None = None,
):
    """Capytaine floating body of the ship, rigid-body dofs about the centre of gravity.

    Parameters
    ----------
    hull : HullParams or None
        Parametric hull (mesh, mass, radii of gyration, CoG). ``None`` with ``hull_mesh``.
    mesh : MeshParams, optional
        Panel counts for the parametric hull (default :data:`DEFAULT_MESH`); with
        ``hull_mesh`` only its ``lid_z`` is used.
    symmetric : bool
        Solve with the port/starboard reflection-symmetric mesh. With ``hull_mesh`` it
        must then be a ``ReflectionSymmetricMesh`` about ``xOz`` (else ``ValueError``);
        ``False`` merges a symmetric mesh into a plain one.
    lid : bool
        Add the waterplane lid (irregular-frequency removal).
    rho, g : float
        Water density [kg/m^3] and gravity [m/s^2] for the hydrostatic stiffness.
    hull_mesh : capytaine mesh, optional
        A mesh (e.g. from :func:`seamanip.ship.hull.load_hull_mesh`) used instead of the
        parametric one; its lid is then generated by Capytaine's ``generate_lid``.
    mass_properties : BodyMass, optional
        Mass, CoG and inertia; required with ``hull_mesh`` (default with a parametric hull:
        :meth:`BodyMass.from_hull`).

    Returns
    -------
    capytaine.FloatingBody
        With ``hydrostatic_stiffness`` (Capytaine) and ``inertia_matrix`` (from the given
        mass properties, not from the mesh) attached, so that ``assemble_dataset`` stores
        these two.
    """
    import capytaine as cpt

    mp = DEFAULT_MESH if mesh is None else mesh
    if hull_mesh is None:
        if hull is None:
            raise ValueError("make_body: give a parametric hull (HullParams) or hull_mesh.")
        mprops = BodyMass.from_hull(hull) if mass_properties is None else mass_properties
        hm = make_hull_mesh(hull, mp, symmetric=symmetric)
        lm = make_lid_mesh(hull, mp, symmetric=symmetric) if lid else None
    else:
        if mass_properties is None:
            raise ValueError("make_body: a hull_mesh needs mass_properties=BodyMass(mass, "
                             "center_of_gravity, inertia_cg); ship dimensions are not used.")
        mprops = mass_properties
        declared = is_port_starboard_symmetric_mesh(hull_mesh)
        if symmetric and not declared:
            raise ValueError(
                f"make_body: symmetric=True but hull_mesh {type(hull_mesh).__name__} "
                f"{getattr(hull_mesh, 'name', '')!r} does not declare port/starboard "
                "symmetry; allowed: a capytaine.ReflectionSymmetricMesh(half, plane='xOz'), "
                "or symmetric=False for a general mesh.")
        hm = hull_mesh if (symmetric or not declared) else hull_mesh.merged()
        lm = hm.generate_lid(z=mp.lid_z) if lid else None
    cog = mprops.center_of_gravity
    body = cpt.FloatingBody(
        mesh=hm,
        lid_mesh=lm,
        dofs=cpt.rigid_body_dofs(rotation_center=cog),
        center_of_mass=cog,
        mass=mprops.mass,
        name=mprops.name,
    )
    # Hydrostatics on a lid-less twin: same hull and dofs, but Capytaine does not have to
    # re-join the lid to the hull for every immersed copy it makes (several seconds).
    twin = cpt.FloatingBody(mesh=hm, dofs=cpt.rigid_body_dofs(rotation_center=cog),
                            center_of_mass=cog, mass=mprops.mass, name=mprops.name)
    body.hydrostatic_stiffness = twin.compute_hydrostatic_stiffness(rho=rho, g=g)
    body.inertia_matrix = _dof_matrix(mprops.mass_matrix(), "inertia_matrix")
    return body


# ---------------------------------------------------------------------------------------
# Checks and cleaning
# ---------------------------------------------------------------------------------------
def _forbidden_mask() -> NDArray[np.bool_]:
    even = np.array([d in SYMMETRIC_DOFS for d in DOFS])
    return even[:, None] != even[None, :]


def check_and_clean(
    ds: xr.Dataset,
    *,
    port_starboard_symmetric: bool = True,
    negative_tol: float = 1e-2,
    verbose: bool = True,
) -> tuple[xr.Dataset, list[dict]]:
    """Check A, B (and the excitation) for symmetry and passivity; clean and report.

    Steps (all on the ``Surge..Yaw`` dofs, per frequency):

    1. NaN anywhere in ``added_mass``, ``radiation_damping`` or ``excitation_force``:
       ``ValueError`` (nothing is cleaned silently).
    2. Reciprocity: ``A`` and ``B`` are symmetric in exact theory (Newman 1977, sec. 6.17).
       The relative asymmetry ``max|M - M^T| / max|M|`` is recorded and ``M`` replaced by
       ``(M + M^T)/2``.
    3. Port/starboard symmetry (if the hull has it): A, B and the hydrostatic stiffness
       cannot couple {Surge, Heave, Pitch} with {Sway, Roll, Yaw}; for head and following
       seas (beta = 0, pi) the excitation of Sway, Roll and Yaw vanishes. Such entries are
       zeroed and their largest relative size recorded.
    4. Passivity: ``B(omega)`` must be positive semi-definite (radiated power >= 0).
       Negative diagonal terms and negative eigenvalues of the scaled matrix
       ``B_ij / sqrt(p_i p_j)``, ``p_i = max_omega B_ii``, are recorded; eigenvalues in
       ``[-negative_tol, 0)`` are clipped to 0 (and negative diagonal terms smaller than
       ``negative_tol p_i`` set to 0). Larger violations are kept, recorded as
       ``significant`` and warned about.

    Parameters
    ----------
    ds : xarray.Dataset
        Capytaine dataset (complex values merged) with ``omega`` as a dimension.
    port_starboard_symmetric : bool
        Whether step 3 applies.
    negative_tol : float
        Relative size of negative damping regarded as numerical noise.
    verbose : bool
        Print the report lines.

    Returns
    -------
    ds_clean : xarray.Dataset
        Copy with cleaned values and attrs ``cleaning_report`` (JSON list) and
        ``cleaning_summary`` (text).
    report : list of dict
        One entry per check: ``check``, ``variable``, ``max_relative``, ``action``, and
        where useful ``omega`` / ``count``.
    """
    ds = ds.copy(deep=True)
    report: list[dict] = []
    dofs = list(DOFS)
    for var in ("added_mass", "radiation_damping", "excitation_force"):
        if var in ds and bool(np.isnan(ds[var]).any()):
            where = np.argwhere(np.isnan(np.asarray(ds[var].values)))
            raise ValueError(
                f"Capytaine returned NaN in {var} at {len(where)} entries (first index "
                f"{where[0].tolist()} of dims {ds[var].dims}); check k*h >= {MIN_KH} and the mesh."
            )
    forb = _forbidden_mask()

    for var in ("added_mass", "radiation_damping", "added_mass_infinite_frequency"):
        if var not in ds:
            continue
        da = ds[var].sel(influenced_dof=dofs, radiating_dof=dofs)
        has_w = "omega" in da.dims
        da = da.transpose(*(("omega",) if has_w else ()), "influenced_dof", "radiating_dof")
        M = np.asarray(da.values, dtype=float).reshape(-1, 6, 6)
        wv = np.asarray(da.omega.values, dtype=float).reshape(-1) if has_w else np.array([np.inf])
        scale = np.max(np.abs(M), axis=(1, 2), keepdims=True)
        scale = np.where(scale > 0, scale, 1.0)
        asym = np.max(np.abs(M - np.swapaxes(M, 1, 2)) / scale, axis=(1, 2))
        i = int(np.argmax(asym))
        M = 0.5 * (M + np.swapaxes(M, 1, 2))
        report.append(dict(check="reciprocity (M == M^T)", variable=var,
                           max_relative=float(asym[i]), omega=float(wv[i]),
                           action="symmetrised (M + M^T)/2"))
        if port_starboard_symmetric:
            rel = np.max(np.abs(M[:, forb]) / scale[:, :, 0], axis=1)
            j = int(np.argmax(rel))
            M[:, forb] = 0.0
            report.append(dict(check="port/starboard symmetry: no even-odd dof coupling",
                               variable=var, max_relative=float(rel[j]),
                               omega=float(wv[j]), action="zeroed"))
        if var == "radiation_damping":
            M, rep = _clip_negative_damping(M, wv, negative_tol)
            report.extend(rep)
        ds[var] = da.copy(data=M.reshape(da.shape))

    if port_starboard_symmetric and "hydrostatic_stiffness" in ds:
        C = ds["hydrostatic_stiffness"]
        extra = [d for d in C.dims if d not in ("influenced_dof", "radiating_dof")]
        Cs = C.sel(influenced_dof=dofs, radiating_dof=dofs).transpose(
            *extra, "influenced_dof", "radiating_dof")
        Cv = np.array(Cs.values, dtype=float)
        sc = np.max(np.abs(Cv))
        rel = float(np.max(np.abs(Cv[..., forb])) / sc) if sc > 0 else 0.0
        Cv[..., forb] = 0.0
        ds["hydrostatic_stiffness"] = Cs.copy(data=Cv)
        report.append(dict(check="port/starboard symmetry: no even-odd dof coupling",
                           variable="hydrostatic_stiffness", max_relative=rel,
                           action="zeroed"))

    if port_starboard_symmetric and "excitation_force" in ds:
        beta = np.asarray(ds.wave_direction.values, dtype=float)
        longi = np.isclose(np.mod(beta, np.pi), 0.0, atol=1e-9) | np.isclose(
            np.mod(beta, np.pi), np.pi, atol=1e-9)
        if np.any(longi):
            odd = list(ANTISYMMETRIC_DOFS)
            for var in ("excitation_force", "Froude_Krylov_force", "diffraction_force"):
                if var not in ds:
                    continue
                F = ds[var]
                sel = dict(wave_direction=ds.wave_direction.values[longi])
                fmax = float(np.max(np.abs(F.sel(**sel).values))) or 1.0
                rel = float(np.max(np.abs(F.sel(**sel, influenced_dof=odd).values))) / fmax
                vals = F.values.copy()
                ib = np.where(longi)[0]
                idof = [list(F.influenced_dof.values).index(d) for d in odd]
                ax_b = F.dims.index("wave_direction")
                ax_d = F.dims.index("influenced_dof")
                idx = [slice(None)] * F.ndim
                for b_ in ib:
                    for d_ in idof:
                        idx[ax_b], idx[ax_d] = b_, d_
                        vals[tuple(idx)] = 0.0
                ds[var] = F.copy(data=vals)
                report.append(dict(
                    check="head/following seas: no Sway/Roll/Yaw excitation", variable=var,
                    max_relative=rel,
                    action=f"zeroed at wave_direction={ds.wave_direction.values[longi].tolist()}"))

    summary = "\n".join(_format_entry(e) for e in report)
    ds.attrs["cleaning_report"] = json.dumps(report)
    ds.attrs["cleaning_summary"] = summary
    if verbose:
        print("Hydrodynamic database checks and cleaning:")
        print(summary)
    if any(e.get("significant") for e in report):
        warnings.warn("Significant negative radiation damping found (see cleaning_report); "
                      "refine the mesh.", RuntimeWarning, stacklevel=2)
    return ds, report


def _clip_negative_damping(B: Array, omega: Array, tol: float) -> tuple[Array, list[dict]]:
    rep: list[dict] = []
    B = B.copy()
    diag = np.einsum("kii->ki", B)
    peak = np.max(np.abs(diag), axis=0)
    peak = np.where(peak > 0, peak, 1.0)
    neg = diag < 0
    rel_diag = np.where(neg, -diag / peak, 0.0)
    worst = float(rel_diag.max()) if neg.any() else 0.0
    tiny = neg & (rel_diag <= tol)
    n_tiny, n_big = int(tiny.sum()), int((neg & ~tiny).sum())
    for k, i in zip(*np.nonzero(tiny), strict=True):
        B[k, i, i] = 0.0
    rep.append(dict(check="B_ii >= 0", variable="radiation_damping", max_relative=worst,
                    count=int(neg.sum()), significant=bool(n_big),
                    action=f"{n_tiny} tiny negative diagonal values set to 0"
                    + (f"; {n_big} larger ones kept" if n_big else "")))
    # Passivity on B scaled by each dof's peak damping over the frequencies,
    # S_ij = B_ij / sqrt(peak_i peak_j): unit-consistent, and noise in a dof whose damping is
    # ~0 at some frequency (surge, yaw at long waves) is measured against that dof's typical
    # damping rather than against its own near-zero value.
    dsc = np.sqrt(peak)
    lam_min_all = 0.0
    n_clip = n_big_eig = 0
    w_at = float("nan")
    for k in range(B.shape[0]):
        S = B[k] / np.outer(dsc, dsc)
        lam, V = np.linalg.eigh(0.5 * (S + S.T))
        if lam.min() < lam_min_all:
            lam_min_all, w_at = float(lam.min()), float(omega[k])
        if lam.min() < 0:
            if lam.min() >= -tol:
                S = (V * np.clip(lam, 0.0, None)) @ V.T
                Bk = S * np.outer(dsc, dsc)
                B[k] = 0.5 * (Bk + Bk.T)
                n_clip += 1
            else:
                n_big_eig += 1
    rep.append(dict(check="B(omega) positive semi-definite (eigenvalues of "
                          "B_ij/sqrt(peak_i peak_j), peak = max over omega of B_ii)",
                    variable="radiation_damping", max_relative=-lam_min_all, omega=w_at,
                    significant=bool(n_big_eig),
                    action=f"eigenvalues clipped to 0 at {n_clip} frequencies"
                    + (f"; {n_big_eig} frequencies with larger negative eigenvalues kept"
                       if n_big_eig else "")))
    return B, rep


def _format_entry(e: dict) -> str:
    s = f"  [{e['variable']}] {e['check']}: max relative {e['max_relative']:.3e}"
    if "omega" in e and np.isfinite(e["omega"]):
        s += f" (omega={e['omega']:.3f} rad/s)"
    if "count" in e:
        s += f", {e['count']} entries"
    s += f" -> {e['action']}"
    if e.get("significant"):
        s += "  [SIGNIFICANT]"
    return s


# ---------------------------------------------------------------------------------------
# Build, store, load
# ---------------------------------------------------------------------------------------
#: Boundary integral formulation. "direct" (potential formulation) converges much faster
#: than Capytaine's default "indirect" (source) one on this hull: heave A33 at omega = 0.5
#: rad/s, deep water, meshes 40x8 / 60x12 / 80x16: direct 2.0969 / 2.0973 / 2.0974e6 kg,
#: indirect 2.1188 / 2.1103 / 2.1064e6 kg (see docs/ship_hydrodynamics.md).
BEM_METHOD = "direct"


def solve_problems(body, problems, *, progress: bool = True, desc: str = "BEM",
                   method: str = BEM_METHOD) -> list:
    """Solve Capytaine problems one by one with a tqdm progress bar.

    Problems should be ordered by frequency: Capytaine's engine caches the influence
    matrices and their LU decomposition of the last frequency, so all radiation and
    diffraction problems of one frequency share one assembly and factorisation.

    Parameters
    ----------
    body : capytaine.FloatingBody
        Only used for the description.
    problems : list
        Capytaine ``RadiationProblem`` / ``DiffractionProblem`` objects.
    progress : bool
        Show the progress bar.
    desc : str
        Progress-bar label.
    method : {"direct", "indirect"}
        Capytaine's boundary integral formulation (default :data:`BEM_METHOD`).

    Returns
    -------
    list
        Capytaine results, same order.
    """
    import capytaine as cpt
    from tqdm.auto import tqdm

    solver = cpt.BEMSolver(method=method)
    out = []
    bar_off = not progress or not sys.stderr.isatty()  # no carriage returns into a pipe
    for pb in tqdm(problems, desc=desc, disable=bar_off, unit="pb", file=sys.stderr):
        # The wavelength checks are done once by the caller (_warn_mesh_resolution);
        # Capytaine's per-problem checks would repeat the same warning for each problem.
        out.append(solver.solve(pb, keep_details=False, _check_wavelength=False))
    return out


def _warn_mesh_resolution(body, omegas: Array, water_depth: float, g: float) -> float:
    lam_min = float(2 * np.pi / wavenumber(np.max(omegas), water_depth, g))
    rmax = float(body.mesh_including_lid.faces_radiuses.max())
    if rmax > lam_min / 8:
        warnings.warn(
            f"largest panel radius {rmax:.2f} m > shortest wavelength/8 = {lam_min / 8:.2f} m: "
            "refine the mesh or lower omega_max", RuntimeWarning, stacklevel=3)
    return lam_min


def build_database(
    hull: HullParams | None = None,
    *,
    omegas: ArrayLike = DEFAULT_OMEGAS,
    water_depth: float = 50.0,
    wave_directions: ArrayLike = DEFAULT_HEADINGS,
    mesh: MeshParams | None = None,
    rho: float = 1025.0,
    g: float = 9.81,
    symmetric: bool | None = None,
    lid: bool = True,
    infinite_frequency: bool = True,
    clean: bool = True,
    progress: bool = True,
    verbose: bool = True,
    hull_mesh=None,
    mass_properties: BodyMass | None = None,
) -> xr.Dataset:
    """Solve the radiation and diffraction problems and assemble the database.

    Parameters
    ----------
    hull : HullParams, optional
        The parametric hull (default :meth:`HullParams.paper001`). Must be ``None`` with
        ``hull_mesh``: a user's mesh needs no ship dimensions.
    omegas : array_like
        Angular frequencies [rad/s] (sorted inside); each must satisfy ``k h >= 0.1``.
    water_depth : float
        Finite water depth [m] (``inf`` allowed).
    wave_directions : array_like
        Wave headings beta [rad] (Capytaine convention, see the module docstring).
    mesh : MeshParams, optional
        Panel counts (default :data:`DEFAULT_MESH`).
    rho, g : float
        Water density [kg/m^3] and gravity [m/s^2] (paper 001 Table 2: 1025, 9.81).
    symmetric : bool, optional
        Solve with the port/starboard reflection symmetry. Default: True for the
        parametric hull; for ``hull_mesh`` True exactly when the mesh is a
        ``ReflectionSymmetricMesh`` about ``xOz`` (``symmetric=True`` with any other mesh
        is a ``ValueError``; ``False`` merges a symmetric mesh and solves it whole).
    lid : bool
        Use the waterplane lid.
    infinite_frequency : bool
        Also solve the ``omega = inf`` radiation problems; stored as
        ``added_mass_infinite_frequency`` (dims influenced_dof, radiating_dof).
    clean : bool
        Run :func:`check_and_clean` (the raw dataset is returned if False). Couplings that
        port/starboard symmetry forbids are zeroed only when the body has that symmetry:
        the parametric hull, or a mesh declaring it, with the CoG on the centre plane and
        no I_xy, I_yz products (dataset attr ``port_starboard_symmetric``).
    progress, verbose : bool
        tqdm progress bar; printed cleaning report.
    hull_mesh : capytaine mesh, optional
        See :func:`make_body`; needs ``mass_properties``.
    mass_properties : BodyMass, optional
        Mass, centre of gravity and inertia. Required with ``hull_mesh`` (never taken from
        a Wigley formula); with the parametric hull default :meth:`BodyMass.from_hull`.

    Returns
    -------
    xarray.Dataset
        Capytaine's variables (``added_mass``, ``radiation_damping``, ``excitation_force``,
        ``Froude_Krylov_force``, ``diffraction_force``, ``hydrostatic_stiffness``,
        ``inertia_matrix``) and coords (``omega``, ``radiating_dof``, ``influenced_dof``,
        ``wave_direction``, ``water_depth``, ``rho``, ``g``, ...), plus
        ``added_mass_infinite_frequency`` and ``inertia_matrix_from_mesh`` (homogeneous-solid
        estimate, for reference only), with metadata attrs.
    """
    import capytaine as cpt

    import seamanip

    if hull_mesh is None:
        hull = HullParams.paper001() if hull is None else hull
        mprops = BodyMass.from_hull(hull) if mass_properties is None else mass_properties
        symmetric = True if symmetric is None else bool(symmetric)
        geometry_symmetric = True  # the parametric hull is port/starboard symmetric
    else:
        if hull is not None:
            raise ValueError("build_database: hull (ship dimensions) is not used with "
                             "hull_mesh; allowed: hull=None and "
                             "mass_properties=BodyMass(mass, center_of_gravity, inertia_cg).")
        if mass_properties is None:
            raise ValueError("build_database: hull_mesh needs mass_properties=BodyMass(mass, "
                             "center_of_gravity, inertia_cg) (the centre of gravity is not "
                             "guessed from a Wigley formula).")
        mprops = mass_properties
        geometry_symmetric = is_port_starboard_symmetric_mesh(hull_mesh)
        symmetric = geometry_symmetric if symmetric is None else bool(symmetric)
    port_starboard = bool(geometry_symmetric and mprops.port_starboard_symmetric)
    mp = DEFAULT_MESH if mesh is None else mesh
    w, beta = _validate(omegas, water_depth, wave_directions, rho, g)
    body = make_body(hull, mp, symmetric=symmetric, lid=lid, rho=rho, g=g, hull_mesh=hull_mesh,
                     mass_properties=mprops)
    lam_min = _warn_mesh_resolution(body, w, water_depth, g)

    common = dict(body=body, water_depth=water_depth, rho=rho, g=g)
    problems = []
    for om in w:
        problems += [cpt.RadiationProblem(radiating_dof=d, omega=om, **common) for d in DOFS]
        problems += [cpt.DiffractionProblem(wave_direction=b, omega=om, **common) for b in beta]
    # A_inf is solved in infinite depth (see the module docstring, "A_inf"): Capytaine's
    # finite-depth Green function at omega = inf is not mesh-consistent for this hull.
    inf_problems = ([cpt.RadiationProblem(body=body, radiating_dof=d, omega=np.inf,
                                          water_depth=np.inf, rho=rho, g=g) for d in DOFS]
                    if infinite_frequency else [])
    t0 = datetime.now(UTC)
    results = solve_problems(body, problems + inf_problems, progress=progress,
                             desc=f"Capytaine h={water_depth:g} m")
    wall = (datetime.now(UTC) - t0).total_seconds()
    res_fin, res_inf = results[: len(problems)], results[len(problems):]
    # hydrostatics=False: Capytaine would recompute the hull's hydrostatics on the body with
    # its lid (slow); the same variables are added here from the body and the hull mesh.
    ds = cpt.assemble_dataset(res_fin, hydrostatics=False)
    hmesh = body.mesh
    ds["hydrostatic_stiffness"] = _dof_matrix(
        body.hydrostatic_stiffness.sel(influenced_dof=list(DOFS), radiating_dof=list(DOFS)),
        "hydrostatic_stiffness")
    ds["inertia_matrix"] = _dof_matrix(body.inertia_matrix, "inertia_matrix")
    ds["center_of_buoyancy"] = ("space_coordinate", np.asarray(hmesh.center_of_buoyancy))
    ds["disp_mass"] = float(hmesh.disp_mass(rho=rho))
    ds["draught"] = float(-hmesh.vertices[:, 2].min())
    ds.coords["center_of_mass"] = ("space_coordinate",
                                   np.asarray(mprops.center_of_gravity, dtype=float))
    for v, (ln, un) in {"hydrostatic_stiffness": ("Hydrostatic stiffness", "N/m, N, N m"),
                        "inertia_matrix": ("Rigid-body inertia matrix", "kg, kg m, kg m^2"),
                        "disp_mass": ("Displaced mass of the mesh", "kg"),
                        "center_of_buoyancy": ("Centre of buoyancy of the mesh", "m")}.items():
        ds[v].attrs.update(long_name=ln, units=un)
    if res_inf:
        dsi = cpt.assemble_dataset(res_inf, hydrostatics=False)
        ainf = dsi["added_mass"].squeeze(drop=True).sel(
            influenced_dof=list(DOFS), radiating_dof=list(DOFS))
        ds["added_mass_infinite_frequency"] = (("influenced_dof", "radiating_dof"),
                                               np.real(np.asarray(ainf.values, dtype=complex)))
        ds["added_mass_infinite_frequency"].attrs = {
            "long_name": "Added mass at infinite frequency (omega = inf problems)",
            "units": "kg, kg m, kg m^2 by dof pair",
            "water_depth": "inf (deep-water omega = inf problem, see seamanip.ship.bem)"}
    ds["inertia_matrix_from_mesh"] = (
        ("influenced_dof", "radiating_dof"),
        np.asarray(body.compute_rigid_body_inertia(rho=rho).sel(
            influenced_dof=list(DOFS), radiating_dof=list(DOFS)).values, dtype=float))
    ds["inertia_matrix_from_mesh"].attrs = {
        "long_name": "Rigid-body inertia of a homogeneous solid filling the hull, scaled "
                     "to the ship mass (reference only; inertia_matrix uses Table 2's radii)"}
    ds["inertia_matrix"].attrs["source"] = (
        "mass and radii of gyration of the parametric hull (paper 001 Table 2 by default), "
        "principal axes along the ship axes, about rotation_center" if hull_mesh is None else
        "mass_properties given with the mesh (BodyMass), about rotation_center")

    hull_mesh_used = body.mesh
    nb_hull = int(hull_mesh_used.nb_faces)
    nb_lid = int(body.lid_mesh.nb_faces) if body.lid_mesh is not None else 0
    ds.attrs.update({
        "title": f"seamanip hydrodynamic database, {mprops.name}, water depth "
                 f"{water_depth:g} m",
        "hull_params": json.dumps(asdict(hull)) if hull is not None else "mesh from file",
        "mass_properties": json.dumps({"mass": mprops.mass,
                                       "center_of_gravity": mprops.center_of_gravity.tolist(),
                                       "inertia_cg": mprops.inertia_cg.tolist()}),
        "port_starboard_symmetric": int(port_starboard),
        "mesh_params": json.dumps(asdict(mp)) if hull_mesh is None else "mesh from file",
        "water_depth_m": float(water_depth),
        "rho": float(rho),
        "g": float(g),
        "omega_min": float(w.min()),
        "omega_max": float(w.max()),
        "n_omega": int(w.size),
        "wave_directions_deg": json.dumps(np.rad2deg(beta).round(6).tolist()),
        "nb_hull_panels": nb_hull,
        "nb_lid_panels": nb_lid,
        "max_panel_radius_m": float(body.mesh_including_lid.faces_radiuses.max()),
        "horizontal_radius_m": float(np.max(np.hypot(hmesh.vertices[:, 0],
                                                      hmesh.vertices[:, 1]))),
        "shortest_wavelength_m": lam_min,
        "reflection_symmetry": int(bool(symmetric)),
        "irregular_frequency_lid": int(bool(lid)),
        "center_of_gravity": json.dumps(mprops.center_of_gravity.tolist()),
        "frame": "Capytaine: x forward, y to port, z up; origin on the calm waterline at "
                 "midship; rotations about rotation_center (= centre of gravity)",
        "time_convention": "complex amplitudes X with x(t) = Re(X exp(-i omega t)) (Capytaine)",
        "wave_direction_convention": "beta: direction of propagation, from +x towards +y "
                                     "(0 following, pi/2 travelling to port, pi head seas)",
        "capytaine_version": cpt.__version__,
        "bem_method": BEM_METHOD,
        "seamanip_version": seamanip.__version__,
        "date": datetime.now(UTC).isoformat(timespec="seconds"),
        "solve_wall_time_s": float(wall),
        "generated_by": "python -m seamanip.ship.bem build (seamanip.ship.bem.build_database)",
    })
    # drop Capytaine's creation attrs that duplicate ours or are not netCDF-friendly
    for k in list(ds.attrs):
        if not isinstance(ds.attrs[k], (str, int, float, np.integer, np.floating)):
            ds.attrs[k] = str(ds.attrs[k])
    if clean:
        ds, _ = check_and_clean(ds, port_starboard_symmetric=port_starboard, verbose=verbose)
    return ds


def save_database(ds: xr.Dataset, path: str | Path) -> Path:
    """Write a database to netCDF4 (h5netcdf engine), complex values split re/im.

    Serialised in memory and written atomically, honouring the umask
    (:func:`seamanip.sim.results.write_bytes_atomic`, as ``results.nc``).

    Parameters
    ----------
    ds : xarray.Dataset
        As returned by :func:`build_database`.
    path : str or Path
        Output file (``.nc``); parent directories are created.

    Returns
    -------
    Path
    """
    from capytaine.io.xarray import separate_complex_values

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    out = separate_complex_values(ds)
    for c in ("radiating_dof", "influenced_dof"):
        if c in out.coords:
            out[c] = out[c].astype(str)
    for c in list(out.coords):
        if out[c].dtype == object:
            out[c] = out[c].astype(str)
    enc = {v: {"zlib": True, "complevel": 4} for v in out.data_vars
           if np.issubdtype(out[v].dtype, np.number)}
    from seamanip.sim.results import write_bytes_atomic

    return write_bytes_atomic(path, memoryview(out.to_netcdf(engine="h5netcdf", encoding=enc)))


def load_database(path: str | Path) -> xr.Dataset:
    """Load a database written by :func:`save_database` (complex values recombined).

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    xarray.Dataset
        Loaded into memory (file closed); ``radiating_dof`` / ``influenced_dof`` as str.
    """
    from capytaine.io.xarray import merge_complex_values

    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"hydrodynamic database not found: {path}")
    with xr.open_dataset(path, engine="h5netcdf") as f:
        ds = f.load()
    return merge_complex_values(ds)


def database_filename(water_depth: float, name: str = "paper001_ship") -> str:
    """File name used for a shipped database, e.g. ``paper001_ship_h50m.nc``.

    Parameters
    ----------
    water_depth : float
        Water depth [m] (``inf`` allowed).
    name : str
        Database name prefix.

    Returns
    -------
    str
        ``<name>_h<depth>m.nc``.
    """
    d = "inf" if not np.isfinite(water_depth) else f"{water_depth:g}"
    return f"{name}_h{d}m.nc"


def shipped_database_path(water_depth: float, name: str = "paper001_ship") -> Path:
    """Path of a database shipped in ``seamanip/data`` (paper 001 depths: 50, 750, 3000 m).

    Parameters
    ----------
    water_depth : float
        Water depth [m] (``inf`` allowed).
    name : str
        Database name prefix.

    Returns
    -------
    Path
        An existing file in the package data directory.

    Raises
    ------
    FileNotFoundError
        If no database is shipped for that depth (lists the available ones).
    """
    data = Path(__file__).resolve().parent.parent / "data"
    p = data / database_filename(water_depth, name)
    if not p.is_file():
        avail = sorted(x.name for x in data.glob(f"{name}_h*m.nc"))
        raise FileNotFoundError(
            f"no shipped database for water_depth={water_depth!r} m ({p.name}); available: "
            f"{avail}. Build one with `python -m seamanip.ship.bem build --depth "
            f"{water_depth:g} --out DIR`.")
    return p


def load_shipped_database(water_depth: float, name: str = "paper001_ship") -> xr.Dataset:
    """Load the shipped database for ``water_depth`` (see :func:`shipped_database_path`).

    Parameters
    ----------
    water_depth : float
        Water depth [m] (``inf`` allowed).
    name : str
        Database name prefix.

    Returns
    -------
    xarray.Dataset
        The database as returned by :func:`load_database`.
    """
    return load_database(shipped_database_path(water_depth, name))


# ---------------------------------------------------------------------------------------
# RAO-ready matrices
# ---------------------------------------------------------------------------------------
def rao_matrices(ds: xr.Dataset, frame: str = "capytaine") -> dict[str, object]:
    """Matrices for the equation of motion, from a database, in Capytaine's or our FRD frame.

    ``[-omega^2 (M + A(omega)) - i omega B(omega) + C] X = F(omega, beta)`` in Capytaine's
    ``exp(-i omega t)`` convention (the sign of the ``i omega B`` term flips with
    ``exp(+i omega t)``).

    Parameters
    ----------
    ds : xarray.Dataset
        A database (:func:`load_database`).
    frame : {"capytaine", "frd"}
        ``"capytaine"``: x forward, y port, z up (the database's frame). ``"frd"``: our
        internal body frame x forward, y starboard, z down (:mod:`seamanip.frames`):
        6x6 matrices ``T6 M T6^T`` (:func:`seamanip.frames.zup_to_frd_6`), vectors
        ``T6 F``, points ``T r``. The heading measured in FRD is ``-beta``.

    Returns
    -------
    dict
        ``omega`` (n,), ``wave_direction`` (m,) [rad, Capytaine's beta, unchanged],
        ``M`` (6,6) rigid-body mass (Table 2 radii), ``A`` (n,6,6), ``B`` (n,6,6),
        ``A_inf`` (6,6) or None, ``C`` (6,6), ``F`` (n,m,6) complex excitation per unit
        wave amplitude, ``rotation_center`` (3,), ``frame``, ``dofs``.
    """
    from seamanip.frames import T6_FLU_TO_FRD, T_FLU_TO_FRD, zup_to_frd_6

    if frame not in ("capytaine", "frd"):
        raise ValueError(f"frame must be 'capytaine' or 'frd', got {frame!r}")
    d = list(DOFS)

    def mat(v: str) -> Array:
        da = ds[v].sel(influenced_dof=d, radiating_dof=d)
        da = da.squeeze([x for x in da.dims if x not in ("omega", "influenced_dof",
                                                         "radiating_dof")], drop=True)
        if "omega" in da.dims:
            da = da.transpose("omega", "influenced_dof", "radiating_dof")
        return np.real(np.asarray(da.values))

    if "rotation_center" in ds.coords:
        rc = np.asarray(ds.rotation_center.values, dtype=float)
    else:
        rc = np.asarray(json.loads(ds.attrs["center_of_gravity"]), dtype=float)
    F = ds["excitation_force"].sel(influenced_dof=d).transpose(
        "omega", "wave_direction", "influenced_dof").values
    out: dict[str, object] = {
        "omega": np.asarray(ds.omega.values, dtype=float),
        "wave_direction": np.asarray(ds.wave_direction.values, dtype=float),
        "M": mat("inertia_matrix"),
        "A": mat("added_mass"),
        "B": mat("radiation_damping"),
        "A_inf": mat("added_mass_infinite_frequency")
        if "added_mass_infinite_frequency" in ds else None,
        "C": mat("hydrostatic_stiffness"),
        "F": np.asarray(F, dtype=complex),
        "rotation_center": rc,
        "frame": frame,
        "dofs": d,
    }
    if frame == "frd":
        for k in ("M", "A", "B", "A_inf", "C"):
            if out[k] is not None:
                out[k] = zup_to_frd_6(out[k])
        out["F"] = out["F"] @ T6_FLU_TO_FRD.T
        out["rotation_center"] = T_FLU_TO_FRD @ out["rotation_center"]
    return out


# ---------------------------------------------------------------------------------------
# Command line
# ---------------------------------------------------------------------------------------
def main(argv: list[str] | None = None) -> int:
    """``python -m seamanip.ship.bem build --depth 50 --depth 750 --depth 3000 --out DIR``.

    Parameters
    ----------
    argv : list of str, optional
        Command-line arguments without the program name; ``None`` reads ``sys.argv``.

    Returns
    -------
    int
        Exit code (0 on success).
    """
    ap = argparse.ArgumentParser(prog="python -m seamanip.ship.bem",
                                 description="Build ship hydrodynamic databases with Capytaine.")
    sub = ap.add_subparsers(dest="cmd", required=True)
    b = sub.add_parser("build", help="solve and store one netCDF database per depth")
    b.add_argument("--depth", type=float, action="append", required=True,
                   help="water depth [m]; repeat for several")
    b.add_argument("--out", type=Path, required=True, help="output directory")
    b.add_argument("--heading-deg", type=float, action="append", default=None,
                   help=f"wave heading beta [deg]; repeatable (default {DEFAULT_HEADINGS_DEG})")
    b.add_argument("--omega-min", type=float, default=float(DEFAULT_OMEGAS[0]))
    b.add_argument("--omega-max", type=float, default=float(DEFAULT_OMEGAS[-1]))
    b.add_argument("--n-omega", type=int, default=int(DEFAULT_OMEGAS.size))
    b.add_argument("--nx", type=int, default=DEFAULT_MESH.nx)
    b.add_argument("--nz", type=int, default=DEFAULT_MESH.nz)
    b.add_argument("--ny-lid", type=int, default=DEFAULT_MESH.ny_lid)
    b.add_argument("--no-symmetry", action="store_true")
    b.add_argument("--no-lid", action="store_true")
    b.add_argument("--mesh-file", type=Path, default=None,
                   help="hull mesh file instead of the parametric hull (STL, GDF, ...)")
    b.add_argument("--name", default="paper001_ship")
    b.add_argument("--mass-kg", type=float, default=None,
                   help="with --mesh-file: body mass [kg] (required)")
    b.add_argument("--cog-m", type=float, nargs=3, default=None, metavar=("X", "Y", "Z"),
                   help="with --mesh-file: centre of gravity, mesh frame (z up) [m] (required)")
    b.add_argument("--radii-of-gyration-m", type=float, nargs=3, default=None,
                   metavar=("KXX", "KYY", "KZZ"),
                   help="with --mesh-file: radii of gyration about the CoG [m] (required)")
    args = ap.parse_args(argv)
    if args.mesh_file is not None and None in (args.mass_kg, args.cog_m,
                                               args.radii_of_gyration_m):
        ap.error("--mesh-file needs --mass-kg, --cog-m X Y Z and --radii-of-gyration-m KXX KYY "
                 "KZZ (the mesh's own mass properties; ship dimensions are not used)")

    import capytaine as cpt

    cpt.set_logging("ERROR")
    hull = HullParams.paper001(name=args.name)
    mp = MeshParams(nx=args.nx, nz=args.nz, ny_lid=args.ny_lid)
    omegas = np.round(np.linspace(args.omega_min, args.omega_max, args.n_omega), 10)
    heads = DEFAULT_HEADINGS_DEG if args.heading_deg is None else tuple(args.heading_deg)
    hm = mprops = None
    if args.mesh_file is not None:
        from seamanip.ship.hull import load_hull_mesh

        hm = load_hull_mesh(args.mesh_file)
        k = np.asarray(args.radii_of_gyration_m, dtype=float)
        mprops = BodyMass(args.mass_kg, np.asarray(args.cog_m, dtype=float),
                          args.mass_kg * np.diag(k**2), args.name)
        hull = None
    for depth in args.depth:
        ds = build_database(hull, omegas=omegas, water_depth=depth,
                            wave_directions=np.deg2rad(heads), mesh=mp,
                            symmetric=(False if args.no_symmetry else None),
                            lid=not args.no_lid, hull_mesh=hm, mass_properties=mprops)
        p = save_database(ds, args.out / database_filename(depth, args.name))
        print(f"wrote {p} ({p.stat().st_size / 1e6:.2f} MB, "
              f"solve {ds.attrs['solve_wall_time_s']:.0f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
