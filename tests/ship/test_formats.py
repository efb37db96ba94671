"""Hydrodynamic databases to and from WAMIT, BEMIO and Nemoh files.

* Round trips: a database Capytaine computes here (coarse paper-001 hull, 6 frequencies,
  finite depth, cached for the session) and the box-barge test database (Capytaine's own
  export layout, with omega = 0 and omega = inf) written as WAMIT and BEMIO files and read
  back equal the original (1e-6 relative required; lossless writing measured ~1e-16), and
  the Cummins motions from the read-back files equal the original's to 1e-9.
* Oracles: Capytaine's own WAMIT exporter (``capytaine.io.wamit``) read by our reader;
  WEC-Sim's public sphere example (WAMIT 7.2 and Nemoh 2.3 runs of one body) against the
  sphere's analytic hydrostatics and against each other (convention check: the two codes'
  excitation phases agree only with WAMIT's amplitudes conjugated and Nemoh's not).
* Bad files: one FormatError line naming the file, the line and what is wrong.
"""

from __future__ import annotations

import shutil
import warnings
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from seamanip.ship.cummins import build_cummins_model, simulate
from seamanip.ship.formats import FormatError, detect_format, read_database, write_database
from seamanip.ship.rao import load_hydro_database
from seamanip.waves.sea import regular_wave

DATA = Path(__file__).parent / "data"
SPHERE = DATA / "wecsim_sphere"
BARGE = DATA / "box_barge_deep.nc"
FIELDS = ("omega", "added_mass", "damping", "excitation", "excitation_omega",
          "wave_direction", "added_mass_inf", "stiffness", "mass_matrix", "rotation_center")


@pytest.fixture(scope="session")
def capy_db() -> xr.Dataset:
    """A database Capytaine computes now: coarse paper-001 hull (128 panels with its
    reflection symmetry), 6 frequencies, 3 headings, 50 m depth (about 15 s)."""
    from seamanip.ship.bem import build_database
    from seamanip.ship.hull import HullParams, MeshParams

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # coarse-mesh resolution warning
        return build_database(HullParams.paper001(), omegas=np.linspace(0.4, 1.9, 6),
                              water_depth=50.0, wave_directions=np.deg2rad([0, 45, 180]),
                              mesh=MeshParams(nx=16, nz=4, ny_lid=2), progress=False,
                              verbose=False)


@pytest.fixture(scope="module")
def barge() -> xr.Dataset:
    if not BARGE.is_file():
        import runpy

        runpy.run_path(str(BARGE.with_name("make_test_database.py")), run_name="__main__")
    with xr.open_dataset(BARGE) as f:
        ds = f.load()
    # above 3.3 rad/s the lid leaves irregular-frequency spikes (see test_cummins.py): A and
    # B are not reciprocal there (A15 vs A51 1.7 % apart at 3.4 rad/s) and our readers
    # refuse such data; the tests use the clean range
    return ds.sel(omega=ds.omega[(ds.omega <= 3.2 + 1e-9) | ~np.isfinite(ds.omega)])


def rel_err(a, b) -> float:
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape:
        return np.inf
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(a)), 1e-300))


def assert_same_database(orig: xr.Dataset, back: xr.Dataset, tol: float) -> dict[str, float]:
    a, b = load_hydro_database(orig), load_hydro_database(back)
    errs = {f: rel_err(getattr(a, f), getattr(b, f)) for f in FIELDS}
    for f, e in errs.items():
        assert e <= tol, f"{f}: relative difference {e:.3g} > {tol:g}"
    assert (a.water_depth == b.water_depth) and a.rho == b.rho and a.g == b.g
    return errs


def test_detect_format(tmp_path):
    assert detect_format(SPHERE / "sphere.1") == "wamit"
    assert detect_format(SPHERE / "sphere") == "wamit"
    assert detect_format(SPHERE / "nemoh") == "nemoh"
    assert detect_format(tmp_path / "x.h5", for_writing=True) == "bemio"
    assert detect_format(BARGE) == "netcdf"
    (tmp_path / "fake.h5").write_text("not hdf5")
    with pytest.raises(FormatError, match="fake.h5: not an HDF5 file"):
        detect_format(tmp_path / "fake.h5")


@pytest.mark.parametrize("fmt", ["wamit", "bemio", "bemio_dimensional"])
def test_round_trip_capytaine_database(capy_db, tmp_path, fmt):
    opts = {"scaled": True} if fmt == "bemio_dimensional" else {}
    out = tmp_path / ("db.1" if fmt == "wamit" else "db.h5")
    written = write_database(capy_db, out, **opts)
    assert all(p.is_file() for p in written)
    assert not list(tmp_path.glob(".*tmp"))  # no temporaries left
    back = read_database(out)
    errs = assert_same_database(capy_db, back, 1e-6)
    assert max(errs.values()) < 1e-13  # lossless (17 significant digits, float64 in HDF5)
    # the read-back dataset has the internal layout of seamanip.ship.bem
    for v in ("added_mass", "radiation_damping", "excitation_force", "hydrostatic_stiffness",
              "inertia_matrix", "added_mass_infinite_frequency", "Froude_Krylov_force",
              "diffraction_force"):
        assert back[v].dims == capy_db[v].dims, v
        np.testing.assert_allclose(back[v].values, capy_db[v].values, rtol=1e-12,
                                   atol=1e-12 * float(np.max(np.abs(capy_db[v].values))))
    assert "complex conjugate" in back.attrs["conventions_applied"]  # JSON list


def test_round_trip_with_zero_frequency(barge, tmp_path):
    """Capytaine's own layout with omega = 0 (PER = -1) and omega = inf (PER = 0)."""
    write_database(barge, tmp_path / "barge")
    back = read_database(tmp_path / "barge.1")
    assert back.omega.values[0] == 0.0 and np.all(np.isnan(back.excitation_force[0]))
    assert_same_database(barge, back, 1e-13)
    with pytest.warns(UserWarning, match="omega = 0"):
        write_database(barge, tmp_path / "barge.h5")
    # BEMIO cannot hold omega = 0: the rest is identical
    a = load_hydro_database(barge)
    b = load_hydro_database(read_database(tmp_path / "barge.h5"))
    assert rel_err(a.added_mass[1:], b.added_mass) < 1e-13
    assert rel_err(a.excitation, b.excitation) < 1e-13


def test_round_trip_at_wamit_precision(capy_db, tmp_path):
    """With WAMIT's own 7 significant digits the data still agree to 1e-6."""
    write_database(capy_db, tmp_path / "w6", digits=6)
    errs = assert_same_database(capy_db, read_database(tmp_path / "w6.1"), 1e-6)
    assert max(errs.values()) > 1e-9  # really rounded


@pytest.mark.parametrize("fmt", ["wamit", "bemio"])
def test_cummins_motions_from_read_back_file(capy_db, tmp_path, fmt):
    out = tmp_path / ("db.1" if fmt == "wamit" else "db.h5")
    write_database(capy_db, out)
    runs = []
    for ds in (capy_db, read_database(out)):
        model = build_cummins_model(load_hydro_database(ds), dt=0.1, memory_time=20.0,
                                    roll_damping_ratio=0.05)
        sea = regular_wave(1.0, 0.9, heading=np.deg2rad(45.0), depth=50.0)
        runs.append(simulate(model, 40.0, sea, x0=[0, 0, 0.2, 0.05, 0, 0], ramp_time=5.0))
    x0, x1 = runs[0].position.values, runs[1].position.values
    assert np.max(np.abs(x0)) > 0.1
    for j in range(6):
        scale = max(np.max(np.abs(x0[:, j])), 1e-300)
        assert np.max(np.abs(x1[:, j] - x0[:, j])) / scale <= 1e-9, j


def test_capytaine_wamit_exporter_is_read(capy_db, tmp_path):
    """Capytaine's exporter (6 significant digits, no header, PER=-1/0 convention, its own
    conjugation of the excitation) read by our reader: the same database to 1e-5."""
    from capytaine.io.wamit import export_wamit_1, export_wamit_3, export_wamit_hst

    stem = tmp_path / "capy"
    ds = capy_db.copy()
    export_wamit_1(ds, f"{stem}.1")
    export_wamit_3(ds, f"{stem}.3")
    export_wamit_hst(ds, f"{stem}.hst")
    rc = ds.rotation_center.values
    back = read_database(f"{stem}.1", rho=1025.0, g=9.81, ulen=1.0, water_depth=50.0,
                         rotation_center=rc, inertia_matrix=ds.inertia_matrix.values)
    a, b = load_hydro_database(capy_db), load_hydro_database(back)
    for f in ("added_mass", "damping", "excitation", "stiffness"):
        assert rel_err(getattr(a, f), getattr(b, f)) < 1e-5, f
    # Capytaine's exporter does not write A_inf: our reader reports none
    assert b.added_mass_inf is None
    with pytest.raises(FormatError, match=r"capy.1: water density rho cannot be inferred"):
        read_database(f"{stem}.1")


def test_wecsim_sphere_wamit_hydrostatics():
    """WEC-Sim's WAMIT sphere (r = 5 m, centre on the free surface, rotations about
    (0, 0, -2) m): hydrostatics of a floating hemisphere, rho = 1000 (Nemoh.cal of the
    same example) since WAMIT files do not carry rho."""
    rho, g, r = 1000.0, 9.81, 5.0
    ds = read_database(SPHERE / "sphere.1", rho=rho)
    C = ds.hydrostatic_stiffness.values
    V = float(ds.disp_mass) / rho
    awp = np.pi * r**2
    assert C[2, 2] == pytest.approx(rho * g * awp, rel=1e-3)  # 0.07 % (waterline panels)
    assert V == pytest.approx(2 / 3 * np.pi * r**3, rel=2e-3)  # 0.17 % (faceted sphere)
    zb = float(ds.center_of_buoyancy.values[2])
    assert zb == pytest.approx(-3 * r / 8, rel=2e-3)  # hemisphere centroid
    zg = float(ds.rotation_center.values[2])  # centre of gravity = body origin
    assert zg == -2.0 and float(ds.water_depth) == 50.0
    # C44 = rho g (I_wp + V (z_b - z_g)), I_wp = pi r^4 / 4 (circle); freely floating
    assert C[3, 3] == pytest.approx(rho * g * (np.pi * r**4 / 4 + V * (zb - zg)), rel=3e-3)
    assert C[3, 3] == pytest.approx(C[4, 4], rel=1e-6)
    M = ds.inertia_matrix.values
    assert M[0, 0] == pytest.approx(rho * V, rel=1e-6)  # .mmx: mass = rho V (floating)
    # zero-frequency surge added mass = half the sphere-in-unbounded-fluid value
    # (double body): 1/2 rho V_hemisphere (Lamb 1932, sec. 92)
    A0 = ds.added_mass.values[0]
    assert float(ds.omega[0]) == 0.0
    assert A0[0, 0] == pytest.approx(0.5 * rho * V, rel=3e-3)
    # long waves (omega = 0.2 rad/s, ka = 0.02): the body follows the surface, heave force
    # (C33 - w^2 (rho V + A33)) in phase with the crest; surge force ~ (rho V + A11) times
    # the fluid acceleration, a quarter period ahead: Capytaine's exp(-i w t) phase -pi/2
    w1 = float(ds.omega[1])
    F = ds.excitation_force.values[1, 0]
    A1 = ds.added_mass.values[1]
    assert abs(F[2]) == pytest.approx(C[2, 2] - w1**2 * (rho * V + A1[2, 2]), rel=5e-3)
    assert abs(np.angle(F[2])) < 0.01
    assert np.angle(F[0]) == pytest.approx(-np.pi / 2, abs=0.01)


def test_wecsim_sphere_nemoh_agrees_with_wamit():
    """The same sphere from Nemoh 2.3 (exp(-i w t), no conjugation) and WAMIT 7.2
    (exp(+i w t), conjugated by the reader): A, B, F agree to a few percent (different
    meshes and panel methods), the complex excitation ratio is ~1 (a missing or extra
    conjugation would make surge's ratio ~ -1)."""
    w = read_database(SPHERE / "sphere.1", rho=1000.0)
    n = read_database(SPHERE / "nemoh")
    np.testing.assert_allclose(n.omega.values, w.omega.values[1:], rtol=1e-5)
    np.testing.assert_allclose(n.rotation_center.values, w.rotation_center.values)
    assert float(n.water_depth) == 50.0 and float(n.rho) == 1000.0
    for i in (0, 2, 4):
        assert rel_err(w.added_mass.values[1:, i, i], n.added_mass.values[:, i, i]) < 0.03
    assert rel_err(w.radiation_damping.values[1:, 2, 2], n.radiation_damping.values[:, 2, 2]) < 0.03
    ratio = n.excitation_force.values[:, 0, [0, 2, 4]] / w.excitation_force.values[1:, 0, [0, 2, 4]]
    assert np.max(np.abs(ratio - 1)) < 0.03
    assert n.hydrostatic_stiffness.values[2, 2] == pytest.approx(
        w.hydrostatic_stiffness.values[2, 2], rel=1e-5)
    # Nemoh has no A_inf: the Cummins model then estimates it (Ogilvie)
    assert "added_mass_infinite_frequency" not in n


# ---------------------------------------------------------------------------------------
# Bad files
# ---------------------------------------------------------------------------------------
@pytest.fixture()
def wamit_copy(tmp_path) -> Path:
    for f in SPHERE.glob("sphere.*"):
        shutil.copy(f, tmp_path / f.name)
    return tmp_path / "sphere"


def _lines(p: Path) -> list[str]:
    return p.read_text().splitlines(keepends=True)


def test_truncated_file(wamit_copy):
    p = wamit_copy.with_suffix(".1")
    text = p.read_text()
    p.write_text(text[: len(text) - 30])  # cut inside the last line
    with pytest.raises(FormatError) as e:
        read_database(p, rho=1000.0)
    msg = str(e.value)
    assert msg.startswith(f"{p}:433: ") and "columns" in msg, msg
    # cut at a line boundary inside the last period's block
    p.write_text("".join(_lines(p)[:-10]))
    with pytest.raises(FormatError, match=r"sphere.1:\d+: PER = 3.1416 lacks 10 of the 36"):
        read_database(p, rho=1000.0)


def test_wrong_column_count(wamit_copy):
    p = wamit_copy.with_suffix(".3")
    ln = _lines(p)
    ln[5] = " ".join(ln[5].split()[:6]) + "\n"
    p.write_text("".join(ln))
    with pytest.raises(FormatError, match=r"sphere.3:6: 6 columns; allowed: 7 columns"):
        read_database(p, rho=1000.0)
    ln = _lines(p)
    t = ln[5].split() + ["0"]
    t[3], t[5] = t[5], t[3]  # |X| and Re swapped: columns inconsistent
    ln[5] = " ".join(t[:7]) + "\n"
    p.write_text("".join(ln))
    with pytest.raises(FormatError, match=r"sphere.3:6: \|X\| = .* but hypot"):
        read_database(p, rho=1000.0)


def test_missing_frequencies(wamit_copy):
    p = wamit_copy.with_suffix(".3")
    p.write_text("".join(_lines(p)[:-6]))  # the last period removed entirely
    with pytest.raises(FormatError, match=r"sphere.3: frequencies differ from sphere.1: 1 "
                                          r"periods of sphere.1 missing, e.g. 3.1416"):
        read_database(p, rho=1000.0)
    p1 = wamit_copy.with_suffix(".3")
    ln = _lines(p1)
    p1.write_text("".join(ln[:1] + ln[2:]))  # one mode of one period missing
    with pytest.raises(FormatError, match=r"sphere.3:\d+: PER = 31.4159, BETA = 0 deg: modes "
                                          r"\[1\] missing"):
        read_database(p1, rho=1000.0)


def test_asymmetric_and_negative_damping(wamit_copy):
    p = wamit_copy.with_suffix(".1")
    ln = _lines(p)
    k = next(i for i, s in enumerate(ln) if s.split()[:3] == ["6.283188E+00", "1", "5"])
    t = ln[k].split()
    ln[k] = f"{t[0]} {t[1]} {t[2]} {2 * float(t[3]):.6E} {t[4]}\n"
    p.write_text("".join(ln))
    with pytest.raises(FormatError, match=rf"sphere.1:{k + 1}: added_mass \(1,5\): added_mass "
                                          r"is not symmetric at omega=1 rad/s"):
        read_database(p, rho=1000.0)
    ln[k] = f"{t[0]} {t[1]} {t[2]} {t[3]} {t[4]}\n"
    k3 = next(i for i, s in enumerate(ln) if s.split()[:3] == ["6.283188E+00", "3", "3"])
    t = ln[k3].split()
    ln[k3] = f"{t[0]} {t[1]} {t[2]} {t[3]} {-float(t[4]):.6E}\n"
    p.write_text("".join(ln))
    with pytest.raises(FormatError, match=rf"sphere.1:{k3 + 1}: radiation_damping \(3,3\): "
                                          r"negative radiation damping B\(3,3\)"):
        read_database(p, rho=1000.0)


def test_units_that_cannot_be_inferred(wamit_copy, capy_db, tmp_path):
    p = wamit_copy.with_suffix(".1")
    with pytest.raises(FormatError, match=r"sphere.1: water density rho cannot be inferred; "
                                          r"allowed: rho=\.\.\. \(--rho\)"):
        read_database(p)
    wamit_copy.with_suffix(".mmx").unlink()
    with pytest.raises(FormatError, match=r"gravity g cannot be inferred"):
        read_database(p, rho=1000.0)
    # BEMIO without the 'scaled' flag
    import h5py

    h = tmp_path / "db.h5"
    write_database(capy_db, h)
    with h5py.File(h, "a") as f:
        del f["simulation_parameters/scaled"]
    with pytest.raises(FormatError, match=r"db.h5: simulation_parameters/scaled: units cannot "
                                          r"be inferred"):
        read_database(h)
    assert_same_database(capy_db, read_database(h, scaled=False), 1e-13)
    with pytest.raises(FormatError, match="option 'ulen' does not apply to the bemio format"):
        read_database(h, ulen=2.0)


def test_bemio_bad_shapes(capy_db, tmp_path):
    import h5py

    h = tmp_path / "db.h5"
    write_database(capy_db, h)
    with h5py.File(h, "a") as f:
        a = f["body1/hydro_coeffs/radiation_damping/all"][()]
        del f["body1/hydro_coeffs/radiation_damping/all"]
        f["body1/hydro_coeffs/radiation_damping/all"] = a[:, :, :-1]
    with pytest.raises(FormatError, match=r"db.h5: body1/hydro_coeffs/radiation_damping/all: "
                                          r"shape \(6, 6, 5\); allowed: shape \(6, 6, 6\)"):
        read_database(h)


def test_nemoh_truncated_zone(tmp_path):
    case = tmp_path / "nemoh"
    shutil.copytree(SPHERE / "nemoh", case)
    p = case / "Results" / "RadiationCoefficients.tec"
    ln = _lines(p)
    p.write_text("".join(ln[:-1]))
    with pytest.raises(FormatError, match=r"RadiationCoefficients.tec:\d+: zone has 9 lines but "
                                          r"declares I=10"):
        read_database(case)


def test_writes_are_atomic(capy_db, tmp_path):
    out = tmp_path / "db"
    write_database(capy_db, out)
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    bad = capy_db.copy(deep=True)
    bad["excitation_force"][2, 0, 0] = np.nan
    with pytest.raises(FormatError, match="db.3: excitation is not finite"):
        write_database(bad, out)
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before
    moved = capy_db.copy(deep=True)
    moved = moved.assign_coords(rotation_center=("space_coordinate", [1.0, 0.0, 0.0]))
    with pytest.raises(FormatError, match="x.h5: BEMIO/WEC-Sim needs the coefficients about the centre of gravity"):
        write_database(moved, tmp_path / "x.h5")
    assert not (tmp_path / "x.h5").exists() and not list(tmp_path.glob(".*tmp"))


def test_cli_convert(capy_db, tmp_path, capsys):
    from seamanip.cli import main
    from seamanip.ship.bem import save_database

    nc = save_database(capy_db, tmp_path / "db.nc")
    assert main(["convert", str(nc), str(tmp_path / "out.1")]) == 0
    assert main(["convert", str(tmp_path / "out.1"), str(tmp_path / "out.h5")]) == 0
    assert main(["convert", str(tmp_path / "out.h5"), str(tmp_path / "back.nc")]) == 0
    assert_same_database(capy_db, read_database(tmp_path / "back.nc"), 1e-13)
    capsys.readouterr()
    assert main(["convert", str(SPHERE / "sphere.1"), str(tmp_path / "s.nc")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "sphere.1: water density rho cannot be inferred" in err[0]
    assert main(["convert", str(SPHERE / "sphere.1"), str(tmp_path / "s.nc"),
                 "--rho", "1000"]) == 0
    assert main(["convert", str(SPHERE / "nemoh"), str(tmp_path / "n.h5")]) == 0
    n = read_database(tmp_path / "n.h5")  # Nemoh has no A_inf: BEMIO gets none either
    assert "added_mass_infinite_frequency" not in n and n.sizes["omega"] == 10


def test_length_scale_against_capytaine_exporter(capy_db, tmp_path):
    """ULEN: Capytaine's .1 exporter with length_scale = 2.5 (A / rho L^k, B / rho w L^k,
    k = 3, 4, 5) read back with ulen = 2.5; and our own writer/reader at ULEN = 2.5."""
    from capytaine.io.wamit import export_wamit_1

    L = 2.5
    export_wamit_1(capy_db, str(tmp_path / "c.1"), length_scale=L)
    write_database(capy_db, tmp_path / "ours", ulen=L)  # .3 and .hst for the set
    for ext in (".3", ".hst", ".mmx"):
        shutil.copy(tmp_path / f"ours{ext}", tmp_path / f"c{ext}")
    back = read_database(tmp_path / "c.1", rho=1025.0, g=9.81, ulen=L, water_depth=50.0,
                         rotation_center=capy_db.rotation_center.values)
    a, b = load_hydro_database(capy_db), load_hydro_database(back)
    assert rel_err(a.added_mass, b.added_mass) < 1e-5 and rel_err(a.damping, b.damping) < 1e-5
    assert_same_database(capy_db, read_database(tmp_path / "ours.1"), 1e-13)
    # the non-dimensional numbers really depend on ULEN: A33 / (rho L^3)
    ln = next(s for s in (tmp_path / "ours.1").read_text().splitlines()[1:]
              if s.split()[1:3] == ["3", "3"] and float(s.split()[0]) > 0)
    assert float(ln.split()[3]) == pytest.approx(a.added_mass[0, 2, 2] / (1025.0 * L**3),
                                                 rel=1e-12)


def test_units_from_a_wamit_out_file(wamit_copy):
    """g, ULEN, depth and XBODY from a .out (its lines as WAMIT 7.2 writes them, taken from
    WEC-Sim's sphere.out) when there is no .mmx/.pot; IPEROUT = 2 (frequency column) from a
    .cfg; Haskind .2 when there is no .3."""
    ref = read_database(wamit_copy.with_suffix(".1"), rho=1000.0)
    wamit_copy.with_suffix(".mmx").unlink()
    wamit_copy.with_suffix(".pot").unlink()
    wamit_copy.with_suffix(".out").write_text(
        " Gravity:     9.81000                Length scale:        1.00000\n"
        " Water depth:        50.00000\n"
        " XBODY =    0.0000 YBODY =    0.0000 ZBODY =   -2.0000 PHIBODY =   0.0\n")
    ds = read_database(wamit_copy.with_suffix(".1"), rho=1000.0)
    for v in ("added_mass", "radiation_damping", "excitation_force", "hydrostatic_stiffness"):
        np.testing.assert_allclose(ds[v].values, ref[v].values, rtol=1e-12)
    assert "sphere.out" in ds.attrs["conventions_applied"]
    # frequencies instead of periods in the first column
    for ext in (".1", ".3"):
        p = wamit_copy.with_suffix(ext)
        out = []
        for s in _lines(p):
            t = s.split()
            if t and t[0][0] in "0123456789" and float(t[0]) > 0:
                t[0] = f"{2 * np.pi / float(t[0]):.6E}"
            out.append(" ".join(t) + "\n")
        p.write_text("".join(out))
    wamit_copy.with_suffix(".cfg").write_text(" IPEROUT=2\n")
    ds2 = read_database(wamit_copy.with_suffix(".1"), rho=1000.0)
    np.testing.assert_allclose(ds2.omega.values, ref.omega.values, rtol=1e-6)
    np.testing.assert_allclose(ds2.added_mass.values, ref.added_mass.values, rtol=1e-6)
    wamit_copy.with_suffix(".cfg").write_text(" IPEROUT=3\n")
    with pytest.raises(FormatError, match=r"IPEROUT = 3 \(in sphere.cfg\)"):
        read_database(wamit_copy.with_suffix(".1"), rho=1000.0)
    wamit_copy.with_suffix(".cfg").unlink()
    # Haskind exciting forces (.2) when there is no .3
    for ext in (".1", ".3"):
        shutil.copy(SPHERE / f"sphere{ext}", wamit_copy.with_suffix(ext))
    wamit_copy.with_suffix(".3").rename(wamit_copy.with_suffix(".2"))
    ds3 = read_database(wamit_copy.with_suffix(".1"), rho=1000.0)
    np.testing.assert_allclose(ds3.excitation_force.values[1:], ref.excitation_force.values[1:])
    assert "(Haskind)" in ds3.attrs["conventions_applied"]


def test_multibody_files_are_refused(wamit_copy):
    p = wamit_copy.with_suffix(".1")
    ln = _lines(p)
    t = ln[40].split()
    ln[40] = f"{t[0]} 7 {t[2]} {t[3]}\n"
    p.write_text("".join(ln))
    with pytest.raises(FormatError, match=r"sphere.1:41: mode index out of range; got 7.0; "
                                          r"allowed: 1-6 \(one rigid body"):
        read_database(p, rho=1000.0)


def test_last_line_without_end_of_line(wamit_copy):
    """A file whose last line lacks its end-of-line is read if that line is complete
    (numbers as wide as the line before) and refused if a number was cut."""
    p = wamit_copy.with_suffix(".hst")
    text = p.read_text()
    p.write_text(text.rstrip("\n"))
    ref = read_database(SPHERE / "sphere.1", rho=1000.0)
    ds = read_database(p, rho=1000.0)
    np.testing.assert_array_equal(ds.hydrostatic_stiffness.values,
                                  ref.hydrostatic_stiffness.values)
    p.write_text(text.rstrip("\n")[:-2])  # "0.000000E+00" -> "0.000000E+"... cut
    with pytest.raises(FormatError, match=r"sphere.hst:37: (the last line is incomplete|not a number)"):
        read_database(p, rho=1000.0)


def test_nemoh_zone_directions_checked(tmp_path):
    case = tmp_path / "nemoh"
    shutil.copytree(SPHERE / "nemoh", case)
    p = case / "Results" / "ExcitationForce.tec"
    p.write_text(p.read_text().replace("beta =   0.000 deg", "beta =  90.000 deg"))
    with pytest.raises(FormatError, match=r"ExcitationForce.tec:8: zone 1 is for beta = 90.000 "
                                          r"deg; allowed: the directions of Nemoh.cal"):
        read_database(case)


def _matlab_layout(src: Path, dst: Path) -> None:
    """Copy a BEMIO file as WEC-Sim's MATLAB writer lays it out: vectors (n, 1), scalars
    (1, 1), fixed-length byte strings (``writeBEMIOH5.m`` with MATLAB's reversed order)."""
    import h5py

    with h5py.File(src, "r") as a, h5py.File(dst, "w") as b:
        def copy(name: str, obj) -> None:  # noqa: ANN001
            if not isinstance(obj, h5py.Dataset):
                return
            v = obj[()]
            if isinstance(v, bytes | str):
                v = np.bytes_(v.encode() if isinstance(v, str) else v)
            elif np.ndim(v) == 0:
                v = np.reshape(v, (1, 1))
            elif np.ndim(v) == 1:
                v = np.reshape(v, (-1, 1))
            b.create_dataset(name, data=v)
        a.visititems(copy)


def test_bemio_matlab_layout_and_rao_frame(capy_db, tmp_path):
    from seamanip.ship.bem import rao_matrices

    write_database(capy_db, tmp_path / "py.h5")
    _matlab_layout(tmp_path / "py.h5", tmp_path / "mat.h5")
    back = read_database(tmp_path / "mat.h5")
    assert_same_database(capy_db, back, 1e-13)
    # the consumers' FRD conversion gives the same matrices from the read-back file
    a, b = rao_matrices(capy_db, frame="frd"), rao_matrices(back, frame="frd")
    for k in ("M", "A", "B", "A_inf", "C", "F", "rotation_center"):
        assert rel_err(a[k], b[k]) < 1e-13, k


def test_wamit_without_header_needs_overrides(capy_db, tmp_path):
    write_database(capy_db, tmp_path / "bare", header=False)
    first = (tmp_path / "bare.1").read_text().splitlines()[0]
    assert first.split()[1:3] == ["1", "1"]  # numbers from the first line on
    with pytest.raises(FormatError, match="water density rho cannot be inferred"):
        read_database(tmp_path / "bare.1")
    with pytest.raises(FormatError, match="water depth cannot be inferred"):
        read_database(tmp_path / "bare.1", rho=1025.0)  # g, ULEN from the .mmx
    back = read_database(tmp_path / "bare.1", rho=1025.0, water_depth=50.0,
                         rotation_center=capy_db.rotation_center.values)
    assert_same_database(capy_db, back, 1e-13)


def test_nemoh_v3_frequency_line(tmp_path):
    """Nemoh v3's frequency line 'type n min max' (type 1 rad/s, 3 period)."""
    case = tmp_path / "nemoh"
    shutil.copytree(SPHERE / "nemoh", case)
    cal = case / "Nemoh.cal"
    v2 = cal.read_text()
    cal.write_text(v2.replace("10\t0.2\t2.0", "1 10 0.2 2.0"))
    ref = read_database(SPHERE / "nemoh")
    ds = read_database(case)
    np.testing.assert_allclose(ds.omega.values, ref.omega.values)
    cal.write_text(v2.replace("10\t0.2\t2.0", "3 10 0.2 2.0"))  # periods: not the .tec's
    with pytest.raises(FormatError, match=r"RadiationCoefficients.tec:8: frequencies differ "
                                          r"from Nemoh.cal"):
        read_database(case)
    cal.write_text(v2.replace("10\t0.2\t2.0", "7 10 0.2 2.0"))
    with pytest.raises(FormatError, match=r"Nemoh.cal:27: unknown frequency type; got 7"):
        read_database(case)


def test_hydrostatics_from_the_out_file_when_no_hst(wamit_copy):
    ref = read_database(wamit_copy.with_suffix(".1"), rho=1000.0)
    wamit_copy.with_suffix(".hst").unlink()
    with pytest.raises(FormatError, match=r"sphere.hst: file not found"):
        read_database(wamit_copy.with_suffix(".1"), rho=1000.0)
    # the restoring block as WAMIT 7.2 prints it (lines of WEC-Sim's sphere.out)
    wamit_copy.with_suffix(".out").write_text(
        " Hydrostatic and gravitational restoring coefficients: \n"
        " C(3,3),C(3,4),C(3,5):   78.488      0.32305E-07  0.29057E-06\n"
        " C(4,4),C(4,5),C(4,6):                522.92      0.11391E-05   0.0000    \n"
        "        C(5,5),C(5,6):                             522.92       0.0000    \n")
    ds = read_database(wamit_copy.with_suffix(".1"), rho=1000.0)
    np.testing.assert_allclose(ds.hydrostatic_stiffness.values,
                               ref.hydrostatic_stiffness.values, rtol=1e-4, atol=1e-3)
    assert "sphere.out (5 significant digits)" in ds.attrs["conventions_applied"]


def test_third_party_databases_drive_rao_and_cummins():
    """WEC-Sim's sphere read from WAMIT and from Nemoh (with the WAMIT .mmx mass matrix)
    drives seamanip's RAO and Cummins models: heave RAO -> 1 in long waves, the two codes'
    RAOs within 3 %, heave free decay at the natural period sqrt(C33 / (M + A33(w_n))), and
    the Nemoh-based Cummins run (A_inf estimated by the Ogilvie relation, Nemoh has none)
    within 1.5 % of the WAMIT-based one."""
    from seamanip.ship.cummins import natural_frequency
    from seamanip.ship.rao import rao

    w = read_database(SPHERE / "sphere.1", rho=1000.0)
    n = read_database(SPHERE / "nemoh", inertia_matrix=w.inertia_matrix.values)
    dw, dn = load_hydro_database(w), load_hydro_database(n)
    Xw, Xn = rao(dw, 0.0)[:, 2], rao(dn, 0.0)[:, 2]
    assert abs(Xw[0]) == pytest.approx(1.0, abs=2e-3) and abs(np.angle(Xw[0])) < 1e-3
    assert np.max(np.abs(Xw / Xn - 1)) < 0.03
    runs = []
    for db in (dw, dn):
        model = build_cummins_model(db, dt=0.05, memory_time=30.0)
        runs.append(simulate(model, 60.0, x0=[0, 0, 0.1, 0, 0, 0]))
    assert runs[1].attrs["added_mass_inf_source"].startswith("Ogilvie")
    z, t = runs[0].position.values[:, 2], runs[0].time.values
    up = t[1:][(z[:-1] < 0) & (z[1:] >= 0)]
    period = 2 * np.pi / natural_frequency(dw, 2)
    assert np.mean(np.diff(up)) == pytest.approx(period, rel=0.02)
    assert np.max(np.abs(runs[1].position.values[:, 2] - z)) < 0.015 * 0.1


@pytest.mark.parametrize("umask", [0o022, 0o077, 0o002])
def test_written_files_honour_the_umask(barge, tmp_path, umask):
    """WAMIT, BEMIO and netCDF files get mode 0o666 minus the umask, as any file a program
    creates (they were 0o600, the mode of tempfile.mkstemp's temporaries)."""
    import os
    import stat

    old = os.umask(umask)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # BEMIO drops omega = 0
            files = (write_database(barge, tmp_path / "w") + write_database(barge, tmp_path
                                                                             / "b.h5")
                     + write_database(barge, tmp_path / "n.nc"))
    finally:
        os.umask(old)
    assert len(files) >= 6
    for f in files:
        assert stat.S_IMODE(f.stat().st_mode) == 0o666 & ~umask, (f.name, oct(umask))
    assert not list(tmp_path.glob(".*tmp"))
    assert_same_database(barge, read_database(tmp_path / "n.nc"), 1e-13)
    assert_same_database(barge, read_database(tmp_path / "w.1"), 1e-6)
    a = load_hydro_database(barge)
    b = load_hydro_database(read_database(tmp_path / "b.h5"))  # the in-memory HDF5 file
    assert rel_err(a.added_mass[1:], b.added_mass) < 1e-13


def test_a_full_disk_leaves_every_file_of_a_set_untouched(barge, tmp_path, monkeypatch):
    """ENOSPC while the third WAMIT file is written: the files of the previous write are
    unchanged (none replaced, although two new ones were complete), no temporary file is
    left, and the error is the OSError."""
    import errno
    import os

    import seamanip.sim.results as results

    out = tmp_path / "db"
    first = write_database(barge, out, digits=6)
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    opened = []
    real_write, real_open = os.write, os.open

    def open_(path, flags, mode=0o777):
        fd = real_open(path, flags, mode)
        opened.append(fd)
        return fd

    def write(fd, data):  # the third temporary file hits the full disk
        if len(opened) == 3:
            raise OSError(errno.ENOSPC, "No space left on device")
        return real_write(fd, data)

    monkeypatch.setattr(results.os, "open", open_)
    monkeypatch.setattr(results.os, "write", write)
    with pytest.raises(OSError) as e:
        write_database(barge, out)  # 16 digits: every file would change
    assert e.value.errno == errno.ENOSPC
    monkeypatch.undo()
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before
    assert len(first) >= 3 and len(opened) == 3 and not list(tmp_path.glob(".*tmp"))
