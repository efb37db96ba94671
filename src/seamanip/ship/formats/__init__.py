"""Hydrodynamic databases from and to other codes: WAMIT, Nemoh, WEC-Sim BEMIO, netCDF.

One entry point per direction:

* :func:`read_database` ``(path, **overrides) -> xarray.Dataset``: any supported file (or
  Nemoh case directory) into the internal database -- Capytaine's dataset layout in
  Capytaine's Z-up frame with ``exp(-i omega t)`` amplitudes, exactly what
  :func:`seamanip.ship.bem.build_database` produces and :mod:`seamanip.ship.rao` /
  :mod:`seamanip.ship.cummins` consume (the FRD/NED conversion, ``T = diag(1, -1, -1, 1,
  -1, -1)``, is applied by those consumers: :func:`seamanip.ship.bem.rao_matrices`,
  :func:`seamanip.ship.cummins.to_ned_frd`). Every conversion made is listed in
  ``attrs["conventions_applied"]``; see ``docs/interop.md`` for the tables.
* :func:`write_database` ``(ds, path, format=None, **options)``: WAMIT ``.1/.3/.hst/.mmx``,
  BEMIO ``.h5`` or netCDF, written atomically.

Formats (``format=`` names; detected from the path and contents when not given):

``wamit``  ``stem.1`` with ``.3`` (or ``.2``) and ``.hst`` beside (:mod:`.wamit`)
``nemoh``  a Nemoh case directory or its ``Nemoh.cal`` (:mod:`.nemoh`; read only)
``bemio``  WEC-Sim BEMIO ``.h5`` (:mod:`.bemio`)
``netcdf`` seamanip's / Capytaine's ``.nc`` (:func:`seamanip.ship.bem.load_database`)

Bad files raise :class:`FormatError` (one line: file, line, what is wrong).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import xarray as xr

from seamanip.ship.formats._common import FormatError

#: Format names accepted by ``format=`` / ``--from`` / ``--to``.
FORMATS = ("wamit", "nemoh", "bemio", "netcdf")
#: Formats that can be written.
WRITABLE = ("wamit", "bemio", "netcdf")

_HDF5_MAGIC = b"\x89HDF\r\n\x1a\n"


def detect_format(path: str | Path, *, for_writing: bool = False) -> str:
    """The format of ``path`` from its extension and, for reading, its contents.

    Parameters
    ----------
    path : str or Path
        File, stem or directory.
    for_writing : bool
        Detect from the name only (the file need not exist).

    Returns
    -------
    str
        One of :data:`FORMATS`.

    Raises
    ------
    FormatError
        If the format cannot be told.
    """
    from seamanip.ship.formats.wamit import EXTENSIONS, wamit_stem

    p = Path(path)
    suf = p.suffix.lower()
    if not for_writing and p.is_dir():
        if (p / "Nemoh.cal").is_file():
            return "nemoh"
        raise FormatError("directory without Nemoh.cal", p,
                          allowed="a Nemoh case directory, or a WAMIT/BEMIO/netCDF file")
    if p.name.lower() == "nemoh.cal":
        return "nemoh"
    if suf in EXTENSIONS or (not suf and wamit_stem(p).with_name(p.name + ".1").is_file()):
        return "wamit"
    if suf == ".h5" or suf == ".hdf5":
        if not for_writing and p.is_file():
            with open(p, "rb") as f:
                head = f.read(8)
            if head != _HDF5_MAGIC:
                raise FormatError("not an HDF5 file", p, allowed="a WEC-Sim BEMIO .h5 file")
        return "bemio"
    if suf in (".nc", ".netcdf", ".cdf"):
        return "netcdf"
    if for_writing and not suf:
        return "wamit"
    raise FormatError("cannot tell the format", p,
                      allowed="WAMIT .1/.3/.hst, a Nemoh case directory, BEMIO .h5, netCDF "
                      ".nc; or give the format (--from / --to)")


def read_database(path: str | Path, format: str | None = None, **overrides: Any
                  ) -> xr.Dataset:
    """Read a hydrodynamic database of any supported format into the internal layout.

    This is the function the scenario layer calls for a database given by path.

    Parameters
    ----------
    path : str or Path
        WAMIT file (or stem), Nemoh case directory (or ``Nemoh.cal``), BEMIO ``.h5`` or
        netCDF ``.nc``.
    format : str, optional
        Force the format (:data:`FORMATS`); default :func:`detect_format`.
    **overrides
        Values the format cannot carry or that the user wants to impose, passed to the
        reader: WAMIT ``rho``, ``g``, ``ulen``, ``water_depth``, ``rotation_center``,
        ``inertia_matrix``; BEMIO ``body``, ``scaled``, ``inertia_matrix``; Nemoh
        ``inertia_matrix``; all ``symmetry_tol``, ``negative_damping_tol``. For netCDF,
        ``rho``/``g`` must agree with the file.

    Returns
    -------
    xarray.Dataset
        The internal database (see the package docstring); loadable by
        :func:`seamanip.ship.rao.load_hydro_database`.

    Raises
    ------
    FormatError
        Unreadable or inconsistent file, unknown units, unknown override.
    """
    fmt = format or detect_format(path)
    if fmt not in FORMATS:
        raise FormatError("unknown format", path, value=fmt, allowed=", ".join(FORMATS))
    allowed = {
        "wamit": {"rho", "g", "ulen", "water_depth", "rotation_center", "inertia_matrix",
                  "symmetry_tol", "negative_damping_tol"},
        "bemio": {"body", "scaled", "inertia_matrix", "symmetry_tol", "negative_damping_tol"},
        "nemoh": {"inertia_matrix", "symmetry_tol", "negative_damping_tol"},
        "netcdf": {"rho", "g"},
    }[fmt]
    given = {k: v for k, v in overrides.items() if v is not None}
    bad = sorted(set(given) - allowed)
    if bad:
        raise FormatError(f"option {bad[0]!r} does not apply to the {fmt} format", path,
                          allowed=", ".join(sorted(allowed)))
    if fmt == "wamit":
        from seamanip.ship.formats.wamit import read_wamit

        return read_wamit(path, **given)
    if fmt == "bemio":
        from seamanip.ship.formats.bemio import read_bemio

        return read_bemio(path, **given)
    if fmt == "nemoh":
        from seamanip.ship.formats.nemoh import read_nemoh

        return read_nemoh(path, **given)
    return _read_netcdf(Path(path), given)


def _read_netcdf(path: Path, given: dict[str, Any]) -> xr.Dataset:
    import numpy as np

    from seamanip.ship.bem import load_database

    if not path.is_file():
        raise FormatError("file not found", path)
    try:
        ds = load_database(path)
    except (OSError, ValueError) as e:
        raise FormatError(f"not a readable netCDF database ({e})", path) from None
    for k, v in given.items():
        have = float(np.asarray(ds[k].values).reshape(-1)[0]) if k in ds.variables else None
        if have is not None and not np.isclose(have, float(v), rtol=1e-12):
            raise FormatError(f"{k} = {v!r} given but the file has {have!r}", path, field=k,
                              allowed="the file's value (netCDF databases carry their units)")
    missing = [v for v in ("added_mass", "radiation_damping", "hydrostatic_stiffness")
               if v not in ds]
    if missing:
        raise FormatError(f"lacks {missing}", path,
                          allowed="a Capytaine/seamanip database (added_mass, ...)")
    return ds


def write_database(ds: xr.Dataset, path: str | Path, format: str | None = None,
                   **options: Any) -> list[Path]:
    """Write a database as WAMIT, BEMIO or netCDF files (each written atomically).

    Parameters
    ----------
    ds : xarray.Dataset
        Internal database.
    path : str or Path
        Output file (WAMIT: the stem or ``stem.1``).
    format : str, optional
        :data:`WRITABLE` name; default from the extension (no extension: WAMIT).
    **options
        WAMIT ``ulen``, ``header``, ``digits``; BEMIO ``scaled``.

    Returns
    -------
    list of Path
        Files written.
    """
    fmt = format or detect_format(path, for_writing=True)
    if fmt not in WRITABLE:
        raise FormatError(f"cannot write the {fmt} format", path,
                          allowed=", ".join(WRITABLE))
    given = {k: v for k, v in options.items() if v is not None}
    allowed = {"wamit": {"ulen", "header", "digits"}, "bemio": {"scaled"}, "netcdf": set()}[fmt]
    bad = sorted(set(given) - allowed)
    if bad:
        raise FormatError(f"option {bad[0]!r} does not apply to writing {fmt}", path,
                          allowed=", ".join(sorted(allowed)) or "none")
    if fmt == "wamit":
        from seamanip.ship.formats.wamit import write_wamit

        return write_wamit(ds, path, **given)
    if fmt == "bemio":
        from seamanip.ship.formats.bemio import write_bemio

        return [write_bemio(ds, path, **given)]
    from seamanip.ship.bem import save_database

    return [save_database(ds, path)]


__all__ = ["FORMATS", "WRITABLE", "FormatError", "detect_format", "read_database",
           "write_database"]
