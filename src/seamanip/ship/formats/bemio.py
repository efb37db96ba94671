"""WEC-Sim BEMIO HDF5 (``.h5``) hydrodynamic databases, read and written with h5py.

The layout is that of WEC-Sim's ``writeBEMIOH5.m`` / ``readBEMIOH5.m`` (WEC-Sim
repository, ``source/functions/BEMIO``), which python bemio's ``write_hdf5`` also used.
Arrays as seen from h5py (C order; MATLAB writes them reversed):

* ``body1/hydro_coeffs/added_mass/all`` (6, 6, W) ``[i, j, w]``, ``added_mass/inf_freq``
  (6, 6), ``radiation_damping/all`` (6, 6, W); ``i`` the force (influenced) mode, ``j`` the
  motion (radiating) mode, as WAMIT's ``A_ij``.
* ``body1/hydro_coeffs/excitation/re|im|mag|phase`` (6, D, W) ``[i, d, w]``; optional
  ``froude-krylov/...`` and ``scattering/...`` (diffraction) groups alike.
* ``body1/hydro_coeffs/linear_restoring_stiffness`` (6, 6).
* ``body1/properties``: ``name``, ``body_number``, ``cg``, ``cb``, ``disp_vol``, ``dof``,
  ``dof_start``, ``dof_end``.
* ``simulation_parameters``: ``scaled``, ``g``, ``rho``, ``w`` [rad/s], ``T`` [s],
  ``water_depth`` [m] or the string ``infinite``, ``wave_dir`` [deg].

Conventions
-----------
* ``scaled = 0`` (what WEC-Sim writes and its ``bodyClass`` expects): values divided as
  WAMIT's with ``ULEN = 1``: ``A / rho``, ``B / (rho omega)``, ``X / (rho g)``,
  ``C / (rho g)``; ``scaled = 1``: dimensional (python bemio's "scaled by rho g",
  ``bemio.io.nemoh.read_kh``). A file without ``scaled`` is refused (units unknown)
  unless ``scaled=`` is given.
* Excitation: WAMIT's ``exp(+i omega t)`` convention (WEC-Sim's ``readCAPYTAINE.m``
  negates Capytaine's imaginary parts, ``readNEMOH.m`` negates Nemoh's phases): the
  **complex conjugate** of Capytaine's amplitudes. ``phase`` [rad] is
  ``angle(re + i im)``.
* ``wave_dir`` in degrees (WEC-Sim; python bemio labelled it ``rad`` but stored WAMIT's /
  Nemoh's degrees), direction of propagation from +x towards +y.
* Reference point: WEC-Sim requires the coefficients about the centre of gravity
  (WEC-Sim docs, ``docs/user/workflow.rst``: "the origin of the body coordinate system ...
  must be at the center of gravity"): the reader takes ``cg`` as ``rotation_center``; the
  writer refuses a database whose rotation centre is not its centre of mass.
* ``omega = 0`` cannot be stored (``B / (rho omega)``): the writer drops it with a warning.
* The rigid-body inertia matrix is not part of BEMIO's layout; the writer stores it as
  ``body1/properties/inertia_matrix`` (dimensional, ignored by WEC-Sim), the reader uses it
  when present.
"""

from __future__ import annotations

import io
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from seamanip.ship.formats._common import (
    NEGATIVE_DAMPING_TOL,
    SYMMETRY_TOL,
    FormatError,
    check_physics,
    export_arrays,
    make_dataset,
    write_files,
)


def _get(f: Any, key: str, path: Path, required: bool = True) -> Any:
    if key not in f:
        if required:
            raise FormatError("dataset missing", path, field=key,
                              allowed="a WEC-Sim BEMIO .h5 file (writeBEMIOH5 layout)")
        return None
    v = f[key][()]
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.ndarray) and v.dtype.kind in "SO":
        x = v.reshape(-1)[0]
        return x.decode() if isinstance(x, bytes) else str(x)
    return v


def _arr(f: Any, key: str, path: Path, shape: tuple[int, ...] | None,
         required: bool = True) -> np.ndarray | None:
    v = _get(f, key, path, required)
    if v is None:
        return None
    a = np.asarray(v, dtype=float)
    if shape is not None and a.shape != shape:
        # a 1-D vector may be stored as (n, 1) or (1, n) by MATLAB
        if a.size == int(np.prod(shape)) and len(shape) == 1:
            a = a.reshape(shape)
        else:
            raise FormatError(f"shape {a.shape}", path, field=key, allowed=f"shape {shape}")
    if not np.all(np.isfinite(a)):
        raise FormatError("non-finite values", path, field=key, allowed="finite numbers")
    return a


def read_bemio(
    path: str | Path,
    *,
    body: int = 1,
    scaled: bool | None = None,
    inertia_matrix: Any = None,
    symmetry_tol: float = SYMMETRY_TOL,
    negative_damping_tol: float = NEGATIVE_DAMPING_TOL,
) -> xr.Dataset:
    """Read a BEMIO ``.h5`` file into the internal database.

    Parameters
    ----------
    path : str or Path
        The ``.h5`` file.
    body : int
        Body number (1-based) to read; files with coupled bodies (``added_mass/all`` wider
        than 6) are refused.
    scaled : bool, optional
        Override of ``simulation_parameters/scaled`` (0: normalised, 1: dimensional).
    inertia_matrix : array_like, shape (6, 6), optional
        Rigid-body mass matrix about the centre of gravity [SI] (default: the file's
        ``properties/inertia_matrix`` if present).
    symmetry_tol, negative_damping_tol : float
        Tolerances of :func:`seamanip.ship.formats._common.check_physics`.

    Returns
    -------
    xarray.Dataset
        The internal database; ``attrs["conventions_applied"]`` lists the conversions.

    Raises
    ------
    FormatError
        Missing datasets, wrong shapes, unknown units, unphysical data.
    """
    import h5py

    path = Path(path)
    if not path.is_file():
        raise FormatError("file not found", path)
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise FormatError(f"not an HDF5 file ({e})", path,
                          allowed="a WEC-Sim BEMIO .h5 file") from None
    with f:
        b = f"body{int(body)}"
        if b not in f:
            raise FormatError("group missing", path, field=b,
                              allowed=", ".join(k for k in f if k.startswith("body")) or "body1")
        sp = "simulation_parameters"
        w = _arr(f, f"{sp}/w", path, None).reshape(-1)
        nw = w.size
        if nw == 0 or np.any(w <= 0) or np.any(np.diff(w) == 0):
            raise FormatError("frequencies must be > 0 and distinct", path, field=f"{sp}/w",
                              value=w.tolist())
        sc = _get(f, f"{sp}/scaled", path, required=False) if scaled is None else scaled
        if sc is None:
            raise FormatError("units cannot be inferred (no simulation_parameters/scaled)",
                              path, field=f"{sp}/scaled",
                              allowed="scaled=0 (normalised by rho, g) or 1 (dimensional); "
                              "pass scaled=... to read the file")
        sc = bool(int(np.asarray(sc).reshape(-1)[0]))
        rho = float(_arr(f, f"{sp}/rho", path, None).reshape(-1)[0])
        g = float(_arr(f, f"{sp}/g", path, None).reshape(-1)[0])
        wd = _get(f, f"{sp}/water_depth", path)
        if isinstance(wd, str):
            if not wd.strip().lower().startswith("inf"):
                raise FormatError("water depth is text other than 'infinite'", path,
                                  field=f"{sp}/water_depth", value=wd)
            depth = np.inf
        else:
            depth = float(np.asarray(wd).reshape(-1)[0])
        beta_deg = _arr(f, f"{sp}/wave_dir", path, None).reshape(-1)
        nd = beta_deg.size
        h = f"{b}/hydro_coeffs"
        Aall = _arr(f, f"{h}/added_mass/all", path, None)
        if Aall.ndim != 3 or Aall.shape[0] != 6 or Aall.shape[2] != nw:
            raise FormatError(f"shape {Aall.shape}", path, field=f"{h}/added_mass/all",
                              allowed=f"(6, 6, {nw}) [force mode, motion mode, frequency]")
        if Aall.shape[1] != 6:
            raise FormatError(f"{Aall.shape[1] // 6} coupled bodies", path,
                              field=f"{h}/added_mass/all", allowed="one body (6 x 6 blocks)")
        Ball = _arr(f, f"{h}/radiation_damping/all", path, (6, 6, nw))
        Ainf = _arr(f, f"{h}/added_mass/inf_freq", path, (6, 6), required=False)
        C = _arr(f, f"{h}/linear_restoring_stiffness", path, (6, 6))

        def excitation(grp: str, required: bool = True) -> np.ndarray | None:
            re_ = _arr(f, f"{grp}/re", path, (6, nd, nw), required)
            im_ = _arr(f, f"{grp}/im", path, (6, nd, nw), required)
            if re_ is None or im_ is None:
                return None
            return np.transpose(re_ + 1j * im_, (2, 1, 0))  # (w, d, i)

        X = excitation(f"{h}/excitation")
        Xfk = excitation(f"{h}/excitation/froude-krylov", required=False)
        Xsc = excitation(f"{h}/excitation/scattering", required=False)
        cg = _arr(f, f"{b}/properties/cg", path, (3,))
        cb = _arr(f, f"{b}/properties/cb", path, (3,), required=False)
        vol = _get(f, f"{b}/properties/disp_vol", path, required=False)
        name = _get(f, f"{b}/properties/name", path, required=False)
        M = (np.asarray(inertia_matrix, dtype=float).reshape(6, 6)
             if inertia_matrix is not None else
             _arr(f, f"{b}/properties/inertia_matrix", path, (6, 6), required=False))
        ainf_src = f[f"{h}/added_mass/inf_freq"].attrs.get("source", b"") \
            if Ainf is not None else b""
        if isinstance(ainf_src, bytes):
            ainf_src = ainf_src.decode()

    A = np.transpose(Aall, (2, 0, 1))
    B = np.transpose(Ball, (2, 0, 1))
    kr, kx = (1.0, 1.0) if sc else (rho, rho * g)
    A = A * kr
    B = B * (kr * w[:, None, None] if not sc else 1.0)
    Ainf = None if Ainf is None or "highest frequency" in str(ainf_src) else Ainf * kr
    C = C * (1.0 if sc else rho * g)

    def conj(x: np.ndarray | None) -> np.ndarray | None:
        return None if x is None else np.conj(x) * kx

    def where(var: str, k: int, i: int, j: int) -> tuple[None, str]:
        grp = "added_mass" if var == "added_mass" else "radiation_damping"
        return None, f"{h}/{grp}/all[{i},{j},{k}]"

    check_physics(path, w, A, B, where, symmetry_tol=symmetry_tol,
                  negative_damping_tol=negative_damping_tol)
    order = np.argsort(w)
    conv = [
        ("dimensional values (scaled = 1)" if sc else
         f"normalised values (scaled = 0) x rho={rho:g}, g={g:g}: A x rho, B x rho omega, "
         "X x rho g, C x rho g"),
        "arrays [mode, mode|heading, frequency] -> Capytaine (omega, influenced, radiating)",
        "excitation: complex conjugate (BEMIO/WAMIT exp(+i omega t) -> Capytaine exp(-i omega t))",
        "wave_dir [deg] -> wave_direction [rad], same definition",
        f"rotation_center = cg = {cg.tolist()} (WEC-Sim: coefficients about the centre of "
        "gravity)",
    ]
    return make_dataset(
        omega=w[order], added_mass=A[order], radiation_damping=B[order],
        excitation_force=conj(X)[order], wave_direction=np.deg2rad(beta_deg),
        hydrostatic_stiffness=C, rotation_center=cg, rho=rho, g=g, water_depth=depth,
        added_mass_inf=Ainf, inertia_matrix=M,
        froude_krylov_force=None if Xfk is None else conj(Xfk)[order],
        diffraction_force=None if Xsc is None else conj(Xsc)[order],
        center_of_mass=cg, center_of_buoyancy=cb,
        displaced_volume=None if vol is None else float(np.asarray(vol).reshape(-1)[0]),
        body_name=str(name) if name else f"body{body}",
        attrs={"source": str(path), "source_format": "BEMIO", "conventions_applied": conv},
    )


def write_bemio(ds: xr.Dataset, path: str | Path, *, scaled: bool = False) -> Path:
    """Write a database as a WEC-Sim BEMIO ``.h5`` file (atomically).

    Parameters
    ----------
    ds : xarray.Dataset
        Internal database, rotation centre = centre of mass (WEC-Sim's requirement).
    path : str or Path
        Output ``.h5`` file.
    scaled : bool
        False (default, WEC-Sim's ``scaled = 0``): values normalised by rho, g, omega;
        True: dimensional.

    Returns
    -------
    Path
    """
    import h5py

    a = export_arrays(ds)
    path = Path(path)
    if a.center_of_mass is not None and not np.allclose(a.center_of_mass, a.rotation_center,
                                                       rtol=0, atol=1e-9):
        raise FormatError(
            f"BEMIO/WEC-Sim needs the coefficients about the centre of gravity; the database's "
            f"rotation centre is {a.rotation_center.tolist()} and its centre of mass "
            f"{a.center_of_mass.tolist()}", path,
            allowed="a database whose rotation_center is its centre of mass")
    keep = a.omega > 0
    if not np.all(keep):
        warnings.warn("BEMIO cannot store omega = 0 (damping is divided by omega): dropped",
                      stacklevel=2)
    w = a.omega[keep]
    A, B, F = a.A[keep], a.B[keep], a.F[keep]
    if not np.all(np.isfinite(F)):
        raise FormatError("excitation is not finite at some omega > 0", path,
                          allowed="finite excitation at every omega > 0")
    kr = 1.0 if scaled else a.rho
    kx = 1.0 if scaled else a.rho * a.g
    ainf, ainf_src = a.A_inf, "omega = inf radiation problems"
    if ainf is None:
        ainf, ainf_src = A[-1], "highest frequency (no omega = inf data), as WEC-Sim's normalizeBEM"

    def put(f: Any, key: str, data: Any, desc: str, units: str = "", **extra: str) -> None:
        d = f.create_dataset(key, data=data)
        d.attrs["description"] = desc
        d.attrs["units"] = units
        for k, v in extra.items():
            d.attrs[k] = v

    def exc(f: Any, grp: str, X: np.ndarray) -> None:
        Xw = np.transpose(np.conj(X), (2, 1, 0)) / kx  # (i, d, w), exp(+i omega t)
        put(f, f"{grp}/re", Xw.real, "Real component of excitation force")
        put(f, f"{grp}/im", Xw.imag, "Imaginary component of excitation force")
        put(f, f"{grp}/mag", np.abs(Xw), "Magnitude of excitation force")
        put(f, f"{grp}/phase", np.angle(Xw), "Phase angle of excitation force", "rad")

    norm = "" if scaled else " (normalized by rho, rho*w, rho*g)"
    buf = io.BytesIO()  # HDF5 writes into memory; the bytes go to disk atomically
    with h5py.File(buf, "w") as f:
        b = "body1"
        h = f"{b}/hydro_coeffs"
        f.create_dataset("bem_data/code", data="seamanip (Capytaine)")
        f.create_dataset(f"{b}/properties/name", data=a.name)
        put(f, f"{b}/properties/body_number", 1, "Number of rigid body from the BEM simulation")
        put(f, f"{b}/properties/cg", a.rotation_center, "Center of gravity", "m")
        cb = a.center_of_buoyancy if a.center_of_buoyancy is not None else np.full(3, np.nan)
        put(f, f"{b}/properties/cb", cb, "Center of buoyancy", "m")
        put(f, f"{b}/properties/disp_vol", a.volume if a.volume is not None else np.nan,
            "Displaced volume", "m^3")
        put(f, f"{b}/properties/dof", 6, "Degrees of freedom")
        put(f, f"{b}/properties/dof_start", 1, "Degrees of freedom")
        put(f, f"{b}/properties/dof_end", 6, "Degrees of freedom")
        if a.M is not None:
            put(f, f"{b}/properties/inertia_matrix", a.M,
                "Rigid-body inertia matrix about cg (seamanip; not read by WEC-Sim)",
                "kg, kg m, kg m^2")
        put(f, f"{h}/linear_restoring_stiffness", a.C / (1.0 if scaled else a.rho * a.g),
            "Hydrostatic stiffness matrix" + norm)
        put(f, f"{h}/added_mass/all", np.transpose(A, (1, 2, 0)) / kr, "Added mass" + norm)
        put(f, f"{h}/added_mass/inf_freq", ainf / kr, "Infinite frequency added mass" + norm,
            source=ainf_src)
        Bw = np.transpose(B, (1, 2, 0)) / (1.0 if scaled else a.rho * w[None, None, :])
        put(f, f"{h}/radiation_damping/all", Bw, "Radiation damping" + norm)
        exc(f, f"{h}/excitation", F)
        if a.FK is not None and a.DF is not None:
            exc(f, f"{h}/excitation/froude-krylov", a.FK[keep])
            exc(f, f"{h}/excitation/scattering", a.DF[keep])
        sp = "simulation_parameters"
        put(f, f"{sp}/scaled", int(bool(scaled)),
            "0: normalised by rho, g (WEC-Sim's default); 1: dimensional")
        put(f, f"{sp}/g", a.g, "Gravitational acceleration", "m/s^2")
        put(f, f"{sp}/rho", a.rho, "Water density", "kg/m^3")
        put(f, f"{sp}/T", 2 * np.pi / w, "Wave periods", "s")
        put(f, f"{sp}/w", w, "Wave frequencies", "rad/s")
        if np.isfinite(a.water_depth):
            put(f, f"{sp}/water_depth", a.water_depth, "Water depth", "m")
        else:
            f.create_dataset(f"{sp}/water_depth", data="infinite")
        put(f, f"{sp}/wave_dir", np.rad2deg(a.beta), "Wave direction", "deg")
    return write_files({path: buf.getbuffer()})[0]


__all__ = ["read_bemio", "write_bemio"]
