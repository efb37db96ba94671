"""WAMIT numeric output files ``.1``, ``.3`` (``.2``, ``.3fk``, ``.3sc``), ``.hst``, ``.mmx``.

Read and written by hand: no maintained Python library reads WAMIT's numeric files into
Capytaine's dataset with their units and conventions (Capytaine 3 has an exporter,
:mod:`capytaine.io.wamit`, used in the tests as an oracle of the file layout, but no reader;
python bemio is unmaintained Python 2).

Conventions (WAMIT User Manual v7.4, ch. 3 "Definition of quantities evaluated by WAMIT"
and ch. 4 "Output"; ``L`` = ULEN, ``A`` = wave amplitude)
----------------------------------------------------------------------------------------
* Non-dimensional values: ``Abar_ij = A_ij / (rho L^k)``,
  ``Bbar_ij = B_ij / (rho L^k omega)`` with ``k = 3, 4, 5`` for 0, 1, 2 rotational
  indices among (i, j); ``Xbar_i = X_i / (rho g A L^m)``, ``m = 2`` (forces), ``3``
  (moments); ``Cbar_ij = C_ij / (rho g L^k)``, ``k = 2, 3, 4`` (``C33``: L^2,
  ``C34, C35``: L^3, ``C44, C45, C46, C55, C56``: L^4). The mass matrix of ``.mmx`` is
  ``M_ij / rho``, taken here with the added-mass exponents (exact for ``ULEN = 1``, the
  usual case; WAMIT's manual does not state it for ``.mmx``).
* ``.1`` lines ``PER I J Abar [Bbar]``: ``PER = -1`` is the infinite period (zero
  frequency, added mass only), ``PER = 0`` the zero period (infinite frequency, added mass
  only), otherwise the period in seconds (``IPEROUT = 1``, WAMIT's default; ``IPEROUT = 2``,
  frequency in rad/s, is honoured when a ``.cfg`` says so).
* ``.3`` lines ``PER BETA I |Xbar| phase Re Im``; ``BETA`` [deg] is the direction of
  propagation from +x towards +y (as Capytaine's ``wave_direction``); complex amplitudes
  are defined by ``Re((U + iV) exp(+i omega t))`` with phase relative to the incident-wave
  elevation at ``X = Y = 0`` (manual eq. 3.1), i.e. the **complex conjugate** of
  Capytaine's ``exp(-i omega t)`` amplitudes: ``F_capytaine = conj(Xbar) rho g L^m``.
* Forces, moments and motions refer to the body coordinate system, whose origin is
  ``XBODY`` in the global system (``Z = 0`` on the free surface, ``Z`` up): that point is the
  database's ``rotation_center``; ``PHIBODY`` must be 0. Body axes are taken as the
  database axes (x forward, y to port, z up); WAMIT's body x axis is whatever the user
  modelled -- the usual x forward is assumed.
* ``rho`` is not in any WAMIT file (everything is divided by it): it must be given, unless
  the files carry a seamanip header (below). ``g`` and ``ULEN`` come from a ``.out`` or
  ``.mmx`` beside the files; water depth and ``XBODY`` from a ``.out`` or ``.pot``; the
  hydrostatic stiffness from the ``.hst`` or, without one, the ``.out``'s restoring block.

Files written by :func:`write_wamit` have one header line (as WAMIT's own with
``NUMHDR = 1``) carrying ``rho``, ``g``, ``ULEN``, the water depth and ``XBODY``, so that
they read back without overrides; ``header=False`` writes bare numeric files. Values are
written with 17 significant digits (lossless for float64) unless ``digits`` says otherwise.
"""

from __future__ import annotations

import re
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from seamanip.ship.formats._common import (
    DOFS,
    N_ROT,
    NEGATIVE_DAMPING_TOL,
    SYMMETRY_TOL,
    FormatError,
    check_physics,
    export_arrays,
    make_dataset,
    write_files,
)

#: Extensions of a WAMIT file set (numeric outputs and the side files read for units).
EXTENSIONS = (".1", ".2", ".3", ".3fk", ".3sc", ".hst", ".mmx", ".out", ".pot", ".cfg")
_NUM = re.compile(r"^[\s+\-.0-9EeDd]+$")
_KV = re.compile(r"(\w+)=(\S+)")
HEADER_TAG = "seamanip WAMIT-format numeric output"


def _f(stem: Path, ext: str) -> Path:
    return stem.with_name(stem.name + ext)


def wamit_stem(path: str | Path) -> Path:
    """The common stem of a WAMIT file set (``run.1`` -> ``run``; ``run`` stays ``run``).

    Parameters
    ----------
    path : str or Path
        Any file of the set, or the stem itself.

    Returns
    -------
    Path
    """
    p = Path(path)
    return p.with_suffix("") if p.suffix.lower() in EXTENSIONS else p


# ---------------------------------------------------------------------------------------
# Low-level parsing
# ---------------------------------------------------------------------------------------
def _float(tok: str) -> float:
    return float(tok.replace("D", "E").replace("d", "e"))


def _read_numeric(path: Path, ncols: tuple[int, ...], what: str
                  ) -> tuple[list[tuple[int, list[float]]], dict[str, str]]:
    """Lines of a numeric file as floats, checking the column count; header key=values."""
    try:
        text = path.read_text(encoding="utf-8", errors="strict")
    except UnicodeDecodeError as e:
        raise FormatError(f"not a text file (byte {e.start})", path,
                          allowed=f"a WAMIT {what} text file") from None
    rows: list[tuple[int, list[float]]] = []
    header: dict[str, str] = {}
    widths: list[list[int]] = []  # token widths of the last two data lines
    for n, line in enumerate(text.splitlines(), start=1):
        s = line.strip()
        if not s:
            continue
        if not _NUM.match(s):
            if rows:
                raise FormatError("text where numbers are expected", path, n,
                                  value=s[:40], allowed=f"{what} lines of {ncols} numbers")
            if HEADER_TAG in s:
                header.update(_KV.findall(s))
            continue
        toks = s.split()
        if len(toks) not in ncols:
            raise FormatError(f"{len(toks)} columns", path, n,
                              allowed=f"{' or '.join(map(str, ncols))} columns ({what})")
        try:
            rows.append((n, [_float(t) for t in toks]))
        except ValueError:
            raise FormatError("not a number", path, n, value=s[:40]) from None
        widths = [*widths[-1:], [len(t) for t in toks]]
    if not rows:
        raise FormatError("no data lines (empty or truncated file)", path,
                          allowed=f"{what} lines")
    # A last line without end-of-line may be cut inside a number ("1.2345E+0" for
    # "1.2345E+02"): accepted only if its numbers are as wide as the line before.
    if not text.endswith("\n") and (len(widths) < 2 or widths[0] != widths[1]):
        raise FormatError("the last line is incomplete (no end-of-line, numbers narrower "
                          "than the line before: truncated file?)", path, rows[-1][0],
                          allowed="a complete file")
    return rows, header


def _mode(path: Path, n: int, v: float) -> int:
    i = int(round(v))
    if i != v or not 1 <= i <= 6:
        raise FormatError("mode index out of range", path, n, value=v,
                          allowed="1-6 (one rigid body; multi-body and generalised-mode "
                          "files are not supported)")
    return i - 1


def _side_info(stem: Path) -> dict[str, Any]:
    """g, ULEN, water depth, XBODY, IPEROUT, mass data from .out/.mmx/.pot/.cfg beside."""
    info: dict[str, Any] = {}
    num = r"([-+]?[0-9.]+(?:[EeDd][-+]?\d+)?)"
    out = _f(stem, ".out")
    if out.is_file():
        with open(out, encoding="utf-8", errors="replace") as f:
            xb = []
            for line in f:
                if m := re.search(r"Gravity:\s*" + num + r"\s+Length scale:\s*" + num, line):
                    info["g"], info["ulen"] = _float(m[1]), _float(m[2])
                    info["g_from"] = info["ulen_from"] = out.name
                elif m := re.search(r"Water depth:\s*(\S+)", line):
                    v = m[1]
                    info["water_depth"] = np.inf if v.lower().startswith("inf") else _float(v)
                    info["water_depth_from"] = out.name
                elif m := re.search(r"XBODY =\s*" + num + r"\s+YBODY =\s*" + num
                                    + r"\s+ZBODY =\s*" + num + r"\s+PHIBODY =\s*" + num, line):
                    xb.append([_float(m[k]) for k in range(1, 5)])
                elif m := re.search(r"(C\(\d,\d\)(?:,C\(\d,\d\))*):\s*(.*)$", line):
                    # "C(3,3),C(3,4),C(3,5):  78.488  0.32E-07  0.29E-06" (upper triangle)
                    cb = info.setdefault("c_out", {})
                    for (i, j), v in zip(re.findall(r"C\((\d),(\d)\)", m[1]),
                                         m[2].split(), strict=False):
                        cb[(int(i) - 1, int(j) - 1)] = _float(v)
                    info["c_out_from"] = out.name
                elif "Output from  WAMIT" in line or "FORCE run date" in line:
                    break
            if len(xb) > 1:
                raise FormatError(f"{len(xb)} bodies (XBODY lines)", out,
                                  allowed="one body")
            if xb:
                info["xbody"], info["xbody_from"] = np.array(xb[0]), out.name
    pot = _f(stem, ".pot")
    if pot.is_file() and ("xbody" not in info or "water_depth" not in info):
        info.update({k: v for k, v in _read_pot(pot).items() if k not in info})
    cfg = _f(stem, ".cfg")
    if cfg.is_file():
        for line in cfg.read_text(encoding="utf-8", errors="replace").splitlines():
            if m := re.match(r"\s*IPEROUT\s*=\s*(\d+)", line, re.IGNORECASE):
                info["iperout"], info["iperout_from"] = int(m[1]), cfg.name
    mmx = _f(stem, ".mmx")
    if mmx.is_file():
        info.update({k: v for k, v in _read_mmx(mmx).items()
                     if k not in info or k not in ("g", "ulen", "g_from", "ulen_from")})
    return info


def _read_pot(pot: Path) -> dict[str, Any]:
    """HBOT and XBODY of a one-body ``.pot`` file (WAMIT manual sec. 4.2, standard form).

    Each line holds its numbers first; anything after them is a comment.
    """
    lines = pot.read_text(encoding="utf-8", errors="replace").splitlines()
    k = 1  # line 1 is a title

    def nums(count: int | None = None) -> list[float]:
        """Leading numbers of the next line(s): ``count`` of them (across lines)."""
        nonlocal k
        out: list[float] = []
        while True:
            if k >= len(lines):
                raise FormatError("file ends early", pot, len(lines),
                                  allowed="a WAMIT .pot file (standard form, one body)")
            got = []
            for t in lines[k].split():
                try:
                    got.append(_float(t))
                except ValueError:
                    break
            k += 1
            if not got and count is None:
                raise FormatError("no number where one is expected", pot, k,
                                  allowed="a WAMIT .pot file (standard form, one body)")
            out += got
            if count is None or len(out) >= count:
                return out

    hbot = nums()[0]
    nums()  # IRAD IDIFF
    nper = int(nums()[0])
    nums(2 if nper < 0 else nper)
    nbeta = int(nums()[0])
    nums(2 if nbeta < 0 else nbeta)
    nbody = int(nums()[0])
    if nbody != 1:
        raise FormatError(f"NBODY = {nbody}", pot, k, allowed="one body")
    k += 1  # GDF file name
    xb = np.array(nums(4)[:4])
    return {"water_depth": hbot if hbot > 0 else np.inf, "water_depth_from": pot.name,
            "xbody": xb, "xbody_from": pot.name}


def _read_mmx(mmx: Path) -> dict[str, Any]:
    """Gravity, length scale, volume, centres and ``MASS/RHO`` of a ``.mmx`` file."""
    num = r"([-+]?[0-9.]+(?:[EeDd][-+]?\d+)?)"
    info: dict[str, Any] = {}
    lines = mmx.read_text(encoding="utf-8", errors="replace").splitlines()
    mass = np.zeros((6, 6))
    in_mass = False
    count = 0
    for n, line in enumerate(lines, start=1):
        if HEADER_TAG in line:
            info["header"] = dict(_KV.findall(line))
        if m := re.search(r"Gravity:\s*" + num + r"\s+Length scale:\s*" + num, line):
            info["g"], info["ulen"] = _float(m[1]), _float(m[2])
            info["g_from"] = info["ulen_from"] = mmx.name
        elif m := re.search(r"Volumes \(VOLX,VOLY,VOLZ\):\s*" + num + r"\s+" + num + r"\s+"
                            + num, line):
            info["volume"] = float(np.mean([_float(m[k]) for k in (1, 2, 3)]))
        elif m := re.search(r"Center of Buoyancy \(Xb,Yb,Zb\):\s*" + num + r"\s+" + num
                            + r"\s+" + num, line):
            info["cob_body"] = np.array([_float(m[k]) for k in (1, 2, 3)])
        elif m := re.search(r"Center of Gravity:?\s*\(Xg,Yg,Zg\):?\s*" + num + r"\s+" + num
                            + r"\s+" + num, line):
            info["cog_body"] = np.array([_float(m[k]) for k in (1, 2, 3)])
        elif "MASS(I,J)/RHO" in line:
            in_mass = True
        elif in_mass:
            toks = line.split()
            if len(toks) != 3:
                if count:
                    in_mass = False
                continue
            try:
                i, j, v = int(toks[0]) - 1, int(toks[1]) - 1, _float(toks[2])
            except ValueError:
                in_mass = False
                continue
            if not (0 <= i < 6 and 0 <= j < 6):
                raise FormatError("mode index out of range", mmx, n,
                                  value=toks[:2], allowed="1-6 (one rigid body)")
            mass[i, j] = v
            count += 1
    if count:
        info["mass_over_rho"], info["mass_from"] = mass, mmx.name
    return info


# ---------------------------------------------------------------------------------------
# Reading
# ---------------------------------------------------------------------------------------
def _omega_of(per: float, iperout: int) -> float:
    return 2 * np.pi / per if iperout == 1 else per


def _read_1(path: Path, iperout: int):  # noqa: ANN202 - internal
    rows, header = _read_numeric(path, (4, 5), ".1 added mass/damping (PER I J A [B])")
    blocks: dict[float, dict[tuple[int, int], tuple[int, float, float]]] = {}
    order: list[float] = []
    for n, r in rows:
        per = r[0]
        if per < 0 and per != -1.0:
            raise FormatError("negative period other than -1", path, n, value=per,
                              allowed="PER > 0, PER = 0 (infinite frequency) or PER = -1 "
                              "(zero frequency)")
        if per > 0 and len(r) != 5:
            raise FormatError("4 columns for a finite period (damping missing)", path, n,
                              allowed="5 columns PER I J A B")
        i, j = _mode(path, n, r[1]), _mode(path, n, r[2])
        blk = blocks.setdefault(per, {})
        if not blk:
            order.append(per)
        if (i, j) in blk:
            raise FormatError(f"duplicate entry ({i + 1},{j + 1}) for PER = {per:g}", path, n,
                              allowed="one line per period and mode pair")
        blk[(i, j)] = (n, r[3], r[4] if len(r) == 5 else 0.0)
    finite = [p for p in order if p > 0]
    if not finite:
        raise FormatError("no finite period", path, allowed="PER > 0 lines")
    pattern = set().union(*(blocks[p].keys() for p in finite))
    for p in order:
        miss = sorted(pattern - set(blocks[p]))
        if miss:
            last = max(v[0] for v in blocks[p].values())
            raise FormatError(
                f"PER = {p:g} lacks {len(miss)} of the {len(pattern)} mode pairs the other "
                f"periods have, e.g. ({miss[0][0] + 1},{miss[0][1] + 1}) (truncated file or "
                "missing lines?)", path, last, allowed="every period with the same mode pairs")
    return blocks, finite, header, pattern


def _read_exc(path: Path):  # noqa: ANN202 - internal
    rows, header = _read_numeric(path, (7,), "excitation (PER BETA I |X| phase Re Im)")
    data: dict[tuple[float, float], dict[int, tuple[int, complex]]] = {}
    maxmod = max(abs(r[3]) for _, r in rows) or 1.0
    for n, r in rows:
        per, beta = r[0], r[1]
        if not per > 0:
            raise FormatError("excitation at PER <= 0", path, n, value=per,
                              allowed="finite periods > 0")
        i = _mode(path, n, r[2])
        mod, re_, im_ = r[3], r[5], r[6]
        if abs(mod - np.hypot(re_, im_)) > 2e-3 * abs(mod) + 1e-6 * maxmod:
            raise FormatError(f"|X| = {mod:.6g} but hypot(Re, Im) = {np.hypot(re_, im_):.6g} "
                              "(columns shifted or corrupted)", path, n,
                              allowed="PER BETA I |X| phase(deg) Re Im")
        blk = data.setdefault((per, beta), {})
        if i in blk:
            raise FormatError(f"duplicate mode {i + 1} for PER = {per:g}, BETA = {beta:g}",
                              path, n, allowed="one line per period, heading and mode")
        blk[i] = (n, complex(re_, im_))
    pers = sorted({k[0] for k in data}, reverse=True)
    betas = sorted({k[1] for k in data})
    modes = set().union(*(set(v) for v in data.values()))
    for p in pers:
        for b in betas:
            blk = data.get((p, b))
            if blk is None or set(blk) != modes:
                lines_p = [v[0] for (pp, _), bl in data.items() if pp == p for v in bl.values()]
                what = ("heading missing" if blk is None else
                        f"modes {sorted(m + 1 for m in modes - set(blk))} missing")
                raise FormatError(f"PER = {p:g}, BETA = {b:g} deg: {what} (truncated file or "
                                  "missing lines?)", path, max(lines_p),
                                  allowed="every period with every heading and mode")
    return data, pers, betas, header


def _missing(name: str, path: Path, hint: str) -> FormatError:
    return FormatError(f"{name} cannot be inferred", path,
                       allowed=f"{hint}")


def read_wamit(
    path: str | Path,
    *,
    rho: float | None = None,
    g: float | None = None,
    ulen: float | None = None,
    water_depth: float | None = None,
    rotation_center: Any = None,
    inertia_matrix: Any = None,
    symmetry_tol: float = SYMMETRY_TOL,
    negative_damping_tol: float = NEGATIVE_DAMPING_TOL,
) -> xr.Dataset:
    """Read a WAMIT file set (``stem.1``, ``stem.3`` or ``.2``, ``stem.hst``, ...) as a database.

    Parameters
    ----------
    path : str or Path
        Any file of the set or its stem.
    rho : float, optional
        Water density [kg/m^3] (required unless the files carry a seamanip header).
    g, ulen : float, optional
        Gravity [m/s^2] and WAMIT's length scale ULEN [m] (default: from ``.out``/``.mmx``,
        or the header).
    water_depth : float, optional
        [m], ``inf`` for deep water (default: from ``.out``/``.pot`` or the header).
    rotation_center : array_like, shape (3,), optional
        XBODY(1-3) [m] (default: from ``.out``/``.pot`` or the header).
    inertia_matrix : array_like, shape (6, 6), optional
        Rigid-body mass matrix about ``rotation_center`` [SI] (default: ``.mmx``).
    symmetry_tol, negative_damping_tol : float
        Tolerances of :func:`seamanip.ship.formats._common.check_physics`.

    Returns
    -------
    xarray.Dataset
        The internal database (:func:`seamanip.ship.formats._common.make_dataset`);
        ``attrs["conventions_applied"]`` lists every conversion made.

    Raises
    ------
    FormatError
        Missing file, bad line, missing frequencies, unknown units, unphysical data.
    """
    stem = wamit_stem(path)
    p1 = _f(stem, ".1")
    if not p1.is_file():
        raise FormatError("file not found", p1, allowed="a WAMIT .1 file beside the others")
    side = _side_info(stem)
    iperout = side.get("iperout", 1)
    if iperout not in (1, 2):
        raise FormatError(f"IPEROUT = {iperout} (in {side.get('iperout_from')})", p1,
                          allowed="IPEROUT = 1 (period, s) or 2 (frequency, rad/s)")
    blocks, finite, hdr, pattern = _read_1(p1, iperout)
    header = dict(side.get("header", {}))
    header.update(hdr)

    def pick(name: str, override: Any, key: str, conv=float):  # noqa: ANN001, ANN202
        if override is not None:
            return conv(override), "given"
        if key in header:
            return conv(header[key]), f"{p1.name} header"
        if name in side:
            return side[name], side.get(f"{name}_from", "side file")
        return None, None

    rho_v, rho_src = pick("rho", rho, "rho")
    if rho_v is None:
        raise _missing("water density rho", p1, "rho=... (--rho): WAMIT files are divided "
                       "by rho and do not store it")
    g_v, g_src = pick("g", g, "g")
    if g_v is None:
        raise _missing("gravity g", p1, "g=... (--g), or a .out/.mmx file beside the .1")
    L, L_src = pick("ulen", ulen, "ULEN")
    if L is None:
        raise _missing("length scale ULEN", p1, "ulen=... (--ulen), or a .out/.mmx beside")
    depth_v, depth_src = pick("water_depth", water_depth, "water_depth")
    if depth_v is None:
        raise _missing("water depth", p1, "water_depth=... (--water-depth), or a .out/.pot "
                       "beside")
    if rotation_center is not None:
        xb, xb_src = np.r_[np.asarray(rotation_center, dtype=float).reshape(3), 0.0], "given"
    elif "XBODY" in header:
        xb = np.r_[np.array([float(v) for v in header["XBODY"].split(",")]), 0.0]
        xb_src = f"{p1.name} header"
    elif "xbody" in side:
        xb, xb_src = np.asarray(side["xbody"], dtype=float), side["xbody_from"]
    else:
        raise _missing("rotation centre (XBODY)", p1, "rotation_center=... "
                       "(--rotation-center), or a .out/.pot beside")
    if abs(xb[3]) > 0:
        raise FormatError("PHIBODY (body yaw in the global system) is not 0", p1,
                          value=float(xb[3]), allowed="PHIBODY = 0")
    for n_, v_ in (("rho", rho_v), ("g", g_v), ("ULEN", L)):
        if not (np.isfinite(v_) and v_ > 0):
            raise FormatError(f"{n_} must be finite and > 0", p1, value=v_)

    # --- radiation ---
    w = np.array([_omega_of(p, iperout) for p in finite])
    has_zero = -1.0 in blocks
    order = np.argsort(w)
    pers = [finite[k] for k in order]
    w = w[order]
    if has_zero:
        pers = [-1.0] + pers
        w = np.r_[0.0, w]
    if np.any(np.diff(w) <= 0):
        raise FormatError("repeated frequency", p1, allowed="distinct periods")
    nw = w.size
    kA = 3.0 + N_ROT
    A = np.zeros((nw, 6, 6))
    B = np.zeros((nw, 6, 6))
    lines = np.zeros((nw, 6, 6), dtype=int)
    for k, p in enumerate(pers):
        for (i, j), (n, a, b) in blocks[p].items():
            A[k, i, j] = a * rho_v * L ** kA[i, j]
            B[k, i, j] = b * rho_v * L ** kA[i, j] * w[k]
            lines[k, i, j] = n
    A_inf = None
    if 0.0 in blocks:
        A_inf = np.zeros((6, 6))
        for (i, j), (_n, a, _b) in blocks[0.0].items():
            A_inf[i, j] = a * rho_v * L ** kA[i, j]

    def where(var: str, k: int, i: int, j: int) -> tuple[int | None, str]:
        n = int(lines[k, i, j])
        return (n or None), f"{var} ({i + 1},{j + 1})"

    check_physics(p1, w, A, B, where, symmetry_tol=symmetry_tol,
                  negative_damping_tol=negative_damping_tol)

    # --- excitation ---
    p3 = _f(stem, ".3")
    p2 = _f(stem, ".2")
    pex = p3 if p3.is_file() else p2
    if not pex.is_file():
        raise FormatError("file not found", p3, allowed="a WAMIT .3 (diffraction) or .2 "
                          "(Haskind) exciting-force file beside the .1")
    exc_parts = {"excitation": pex}
    for tag, ext in (("froude_krylov", ".3fk"), ("diffraction", ".3sc")):
        if _f(stem, ext).is_file():
            exc_parts[tag] = _f(stem, ext)
    wf = w[w > 0]
    exc: dict[str, np.ndarray] = {}
    betas_ref = None
    for tag, pth in exc_parts.items():
        data, epers, betas, _ = _read_exc(pth)
        ew = np.array([_omega_of(p, iperout) for p in epers])
        if ew.size != wf.size or not np.allclose(np.sort(ew), wf, rtol=1e-6, atol=0):
            extra = [p for p, x in zip(epers, ew, strict=True)
                     if not np.any(np.isclose(x, wf, rtol=1e-6))]
            lack = [2 * np.pi / x if iperout == 1 else x for x in wf
                    if not np.any(np.isclose(x, ew, rtol=1e-6))]
            first = (min(v[0] for (pp, _), bl in data.items() if pp == extra[0]
                         for v in bl.values()) if extra else None)
            raise FormatError(
                f"frequencies differ from {p1.name}: "
                + (f"period {extra[0]:g} not in {p1.name}" if extra else
                   f"{len(lack)} periods of {p1.name} missing, e.g. {lack[0]:g}"),
                pth, first, allowed=f"the finite periods of {p1.name}")
        if betas_ref is None:
            betas_ref = betas
        elif betas != betas_ref:
            raise FormatError(f"headings {betas} differ from {pex.name}'s {betas_ref}", pth)
        F = np.full((nw, len(betas), 6), np.nan + 0j)
        idx = {p: int(np.argmin(np.abs(w - _omega_of(p, iperout)))) for p in epers}
        for (p, b), blk in data.items():
            jb = betas.index(b)
            for i in range(6):
                xbar = blk[i][1] if i in blk else 0.0
                F[idx[p], jb, i] = np.conj(xbar) * rho_v * g_v * L ** (2 + (i >= 3))
        exc[tag] = F
    assert betas_ref is not None

    # --- hydrostatics ---
    ph = _f(stem, ".hst")
    C = np.zeros((6, 6))
    kC = 2.0 + N_ROT
    if ph.is_file():
        c_src = ph.name
        rows, _ = _read_numeric(ph, (3,), ".hst hydrostatics (I J C)")
        seen: set[tuple[int, int]] = set()
        for n, r in rows:
            i, j = _mode(ph, n, r[0]), _mode(ph, n, r[1])
            if (i, j) in seen:
                raise FormatError(f"duplicate entry ({i + 1},{j + 1})", ph, n)
            seen.add((i, j))
            C[i, j] = r[2] * rho_v * g_v * L ** kC[i, j]
    elif "c_out" in side:
        # the .out prints the upper triangle; C34, C35, C45 are symmetric (waterplane
        # moments), C46, C56 (gravity/buoyancy lever arms) have no lower counterpart
        c_src = f"{side['c_out_from']} (5 significant digits)"
        for (i, j), v in side["c_out"].items():
            C[i, j] = v * rho_v * g_v * L ** kC[i, j]
            if (i, j) in ((2, 3), (2, 4), (3, 4)):
                C[j, i] = C[i, j]
    else:
        raise FormatError("file not found", ph, allowed="a WAMIT .hst hydrostatics file, or "
                          "a .out with the restoring coefficients, beside the .1")

    # --- mass data ---
    M = None
    m_src = None
    if inertia_matrix is not None:
        M, m_src = np.asarray(inertia_matrix, dtype=float).reshape(6, 6), "given"
    elif "mass_over_rho" in side:
        M, m_src = side["mass_over_rho"] * rho_v * L ** kA, side["mass_from"]
    com = xb[:3] + side["cog_body"] if "cog_body" in side else None
    cob = xb[:3] + side["cob_body"] if "cob_body" in side else None
    vol = side.get("volume")
    conv = [
        f"non-dimensional values x rho={rho_v:g} ({rho_src}), g={g_v:g} ({g_src}), "
        f"ULEN={L:g} ({L_src}) with WAMIT's exponents (A, B: L^3/4/5, B also x omega; "
        "X: rho g L^2/3 per unit amplitude; C: rho g L^2/3/4)",
        "PER -> omega = 2 pi / PER" if iperout == 1 else "PER column is omega (IPEROUT=2)",
        "PER = -1 -> omega = 0 (added mass only); PER = 0 -> added_mass_infinite_frequency",
        "excitation: complex conjugate (WAMIT exp(+i omega t) -> Capytaine exp(-i omega t))",
        "BETA [deg] -> wave_direction [rad], same definition (propagation from +x to +y)",
        f"rotation_center = XBODY = {xb[:3].tolist()} ({xb_src}); body axes = database axes",
        f"water depth {depth_v:g} m ({depth_src})",
        f"hydrostatic stiffness from {c_src}",
        "excitation from " + pex.name + (" (Haskind)" if pex.suffix == ".2" else ""),
    ]
    absent = sorted(set(np.ndindex(6, 6)) - pattern)
    if absent:
        conv.append(f"{len(absent)} mode pairs absent from {p1.name} taken as 0")
    return make_dataset(
        omega=w, added_mass=A, radiation_damping=B, excitation_force=exc["excitation"],
        wave_direction=np.deg2rad(np.asarray(betas_ref)), hydrostatic_stiffness=C,
        rotation_center=xb[:3], rho=rho_v, g=g_v, water_depth=float(depth_v),
        added_mass_inf=A_inf, inertia_matrix=M, froude_krylov_force=exc.get("froude_krylov"),
        diffraction_force=exc.get("diffraction"), center_of_mass=com,
        center_of_buoyancy=cob, displaced_volume=vol * L**3 if vol is not None else None,
        body_name=str(header.get("body", stem.name)),
        attrs={"source": str(p1), "source_format": "WAMIT",
               "conventions_applied": conv,
               "inertia_matrix_source": m_src or "none (pass inertia_matrix=...)"},
    )


# ---------------------------------------------------------------------------------------
# Writing
# ---------------------------------------------------------------------------------------
def write_wamit(
    ds: xr.Dataset,
    path: str | Path,
    *,
    ulen: float = 1.0,
    header: bool = True,
    digits: int = 16,
) -> list[Path]:
    """Write a database as WAMIT ``stem.1``, ``stem.3``, ``stem.hst`` and ``stem.mmx``.

    Also ``stem.3fk`` / ``stem.3sc`` when the database has the Froude-Krylov and
    diffraction parts. Conventions in the module docstring; every file is written
    atomically (temporary file + rename), none is left half-written.

    Parameters
    ----------
    ds : xarray.Dataset
        Internal database (:func:`seamanip.ship.bem.load_database` or a reader here).
    path : str or Path
        Stem of the output files (an extension such as ``.1`` is dropped).
    ulen : float
        WAMIT length scale ULEN [m] used for the non-dimensionalisation.
    header : bool
        Write a first header line with rho, g, ULEN, water depth, XBODY.
    digits : int
        Digits after the decimal point of the E format (16: lossless; WAMIT writes 6).

    Returns
    -------
    list of Path
        The files written.
    """
    a = export_arrays(ds)
    stem = wamit_stem(path)
    L = float(ulen)
    if not (np.isfinite(L) and L > 0):
        raise FormatError("ULEN must be finite and > 0", _f(stem, ".1"), value=ulen)
    fmt = f"{{: .{int(digits)}E}}"
    date = datetime.now(UTC).isoformat(timespec="seconds")
    depth = "inf" if not np.isfinite(a.water_depth) else repr(float(a.water_depth))
    xb = ",".join(repr(float(x)) for x in a.rotation_center)

    def head(ext: str) -> list[str]:
        if not header:
            return []
        return [f" {HEADER_TAG} -- {stem.name}{ext} -- rho={a.rho!r} g={a.g!r} ULEN={L!r} "
                f"water_depth={depth} XBODY={xb} body={a.name.replace(' ', '_')} -- {date}\n"]

    kA = 3.0 + N_ROT
    lines1 = head(".1")
    zero = a.omega == 0
    if np.any(zero):
        k = int(np.argmax(zero))
        lines1 += [f"{fmt.format(-1.0)} {i + 1:5d} {j + 1:5d} "
                   f"{fmt.format(a.A[k, i, j] / (a.rho * L ** kA[i, j]))}\n"
                   for i in range(6) for j in range(6)]
    if a.A_inf is not None:
        lines1 += [f"{fmt.format(0.0)} {i + 1:5d} {j + 1:5d} "
                   f"{fmt.format(a.A_inf[i, j] / (a.rho * L ** kA[i, j]))}\n"
                   for i in range(6) for j in range(6)]
    pos = np.nonzero(a.omega > 0)[0]
    for k in pos:
        w = a.omega[k]
        per = 2 * np.pi / w
        for i in range(6):
            for j in range(6):
                s = a.rho * L ** kA[i, j]
                lines1.append(f"{fmt.format(per)} {i + 1:5d} {j + 1:5d} "
                              f"{fmt.format(a.A[k, i, j] / s)} "
                              f"{fmt.format(a.B[k, i, j] / (s * w))}\n")

    def exc_lines(F: np.ndarray, ext: str) -> list[str]:
        out = head(ext)
        for k in pos:
            per = 2 * np.pi / a.omega[k]
            for jb, b in enumerate(a.beta):
                for i in range(6):
                    f = F[k, jb, i]
                    if not np.isfinite(f):
                        raise FormatError(f"excitation is not finite at omega="
                                          f"{a.omega[k]:g} rad/s, beta={b:g} rad, dof {i + 1}",
                                          _f(stem, ext), allowed="finite values")
                    x = np.conj(f) / (a.rho * a.g * L ** (2 + (i >= 3)))
                    out.append(f"{fmt.format(per)} {fmt.format(np.rad2deg(b))} {i + 1:5d} "
                               f"{fmt.format(abs(x))} {fmt.format(np.rad2deg(np.angle(x)))} "
                               f"{fmt.format(x.real)} {fmt.format(x.imag)}\n")
        return out

    content: dict[str, list[str]] = {".1": lines1, ".3": exc_lines(a.F, ".3")}
    if a.FK is not None and a.DF is not None:
        content[".3fk"] = exc_lines(a.FK, ".3fk")
        content[".3sc"] = exc_lines(a.DF, ".3sc")
    hst = head(".hst")
    kC = 2.0 + N_ROT
    hst += [f"{i + 1:5d} {j + 1:5d} {fmt.format(a.C[i, j] / (a.rho * a.g * L ** kC[i, j]))}\n"
            for i in range(6) for j in range(6)]
    content[".hst"] = hst
    mmx = head(".mmx") or [f" {HEADER_TAG} -- {stem.name}.mmx\n"]
    mmx += ["\n", f" Gravity: {a.g!r}    Length scale: {L!r}\n", "\n", " NBODY =     1\n"]
    if a.volume is not None:
        v = a.volume / L**3
        mmx.append(f" Volumes (VOLX,VOLY,VOLZ): {v!r} {v!r} {v!r}\n")
    if a.center_of_buoyancy is not None:
        c = a.center_of_buoyancy - a.rotation_center
        mmx.append(" Center of Buoyancy (Xb,Yb,Zb): " + " ".join(map(repr, map(float, c))) + "\n")
    if a.center_of_mass is not None:
        c = a.center_of_mass - a.rotation_center
        mmx.append(" Center of Gravity:  (Xg,Yg,Zg) " + " ".join(map(repr, map(float, c))) + "\n")
    if a.M is not None:
        mmx += ["\n", " Normalized mass matrix:\n", "     I     J     MASS(I,J)/RHO\n"]
        mmx += [f"{i + 1:6d}{j + 1:6d}     {fmt.format(a.M[i, j] / (a.rho * L ** kA[i, j]))}\n"
                for i in range(6) for j in range(6)]
    content[".mmx"] = mmx
    targets = [stem.with_name(stem.name + ext) for ext in content]
    return write_files({t: "".join(lines).encode("utf-8")
                        for t, lines in zip(targets, content.values(), strict=True)})


__all__ = ["DOFS", "read_wamit", "wamit_stem", "write_wamit"]
