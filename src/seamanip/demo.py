"""``seamanip demo``: the headline results, one function per section.

Sections so far (paper 001, the ship-mounted 2-DoF arm):

* :func:`section_paper001_equations` -- the closed-form Lagrange-Euler joint torques of the
  arm (Tables 1 and 6), grouped as the paper's Tables 4 and 5, printed in the terminal; the
  LaTeX tables and the exact equations (earth-fixed coordinates, Euler rates, all Table 6
  parameters) are written to files.
* :func:`section_paper001_undisturbed` -- the undisturbed case (quintic 0->360 deg azimuth,
  0->60 deg elevation over 30 s): peak joint speeds and torques against Table 7.

Sections that run the ready-made scenario files (``scenarios/*.toml``) in their quick
form, each into ``OUT/<scenario>/`` exactly as ``seamanip run FILE --quick`` would
(``results.nc``, ``summary.json``, the paper's figures as PNG):

* :func:`section_paper001_depths` -- the depth study (JONSWAP seas at 50/750/3000 m, Cummins
  ship motions from the shipped Capytaine databases, arm torques): our Table 7.
* :func:`section_paper000_case1` -- paper 000's ROV with the camera platform panning, no
  disturbances (its Fig. 4).
* :func:`section_paper000_case2` -- the same under tether disturbance (its Fig. 6).

Each section takes the output directory and the ``quiet`` flag, prints its part and returns
a JSON-serialisable summary; :func:`run_demo` runs them in order, writes ``summary.json``
and says where everything went.
"""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

Section = Callable[[Path, bool], dict[str, Any]]


def _say(quiet: bool, *lines: str) -> None:
    if not quiet:
        for line in lines:
            print(line)


def section_paper001_equations(out: Path, quiet: bool) -> dict[str, Any]:
    """Print paper 001's closed-form joint torques (grouped as its Tables 4-5).

    The terminal shows the derivation for the parameters that Tables 4-5 use, at level
    attitude, with the ship's rates read as ship-frame quasi-velocities -- the form in which
    the paper prints (docs/paper001_lagrange.md). Files written to ``out``:

    * ``paper001_tables4_5.tex``: the same as LaTeX tables;
    * ``paper001_torques_exact.txt``: the exact equations for every Table 6 parameter, in
      earth-fixed coordinates and Euler rates, as the numerics use them.

    Parameters
    ----------
    out : Path
        Output directory (created).
    quiet : bool
        Print nothing but errors.

    Returns
    -------
    dict
        Timing, file names and the term-by-term agreement with the printed tables.
    """
    from seamanip.dynamics.lagrange import derive
    from seamanip.systems import paper001_arm as pa

    t0 = time.perf_counter()
    model = derive(pa.symbolic_chain("paper"))
    shown = model.at_level_attitude("factor", rates="body")
    t_derive = time.perf_counter() - t0
    _say(
        quiet,
        "",
        "== Paper 001: closed-form joint torques of the 2-DoF ship-mounted arm ==",
        "Lagrange-Euler on a 6-DoF moving base (Tables 1 and 6), grouped as Tables 4-5.",
        "Shown: the parameters the paper's tables use (m_2, r_x2, diagonal inertias), at level",
        "attitude, ship rates as ship-frame quasi-velocities (X_S dot.. = u, v, w; φ̇, θ̇, ψ̇ =",
        "body rates p, q, r); roll φ, pitch θ, yaw ψ (the paper writes roll ϕ, pitch φ).",
        "",
        shown.text(0, "Table 4 -- azimuth joint θ_l1 [N m]"),
        "",
        shown.text(1, "Table 5 -- elevation joint θ_l2 [N m]"),
    )
    cmp = pa.compare_with_printed_tables("body")
    n_ok = sum(r.agrees for r in cmp)
    _say(quiet, "", f"Term-by-term against the printed Tables 4-5: {n_ok} of {len(cmp)} rows "
                    "agree (after the typographic corrections listed in "
                    "docs/paper001_lagrange.md).")
    out.mkdir(parents=True, exist_ok=True)
    tex = out / "paper001_tables4_5.tex"
    tex.write_text(
        "% Paper 001 Tables 4-5 as derived by seamanip (level attitude, body rates)\n"
        + shown.latex(0) + "\n\n" + shown.latex(1) + "\n", encoding="utf-8")
    t1 = time.perf_counter()
    full = derive(pa.symbolic_chain("full"))
    exact = out / "paper001_torques_exact.txt"
    exact.write_text(
        "Paper 001 arm, every Table 6 parameter symbolic; exact joint torques in earth-fixed\n"
        "coordinates X_S, Y_S, Z_S (Z up) and ZYX Euler angles φ, θ, ψ (eq. 3) and their\n"
        "time derivatives. Coefficients expanded.\n\n"
        + full.text(0, "azimuth θ_l1 [N m]") + "\n\n" + full.text(1, "elevation θ_l2 [N m]")
        + "\n", encoding="utf-8")
    t_full = time.perf_counter() - t1
    return {
        "derivation_time_s": round(t_derive, 3),
        "full_derivation_time_s": round(t_full, 3),
        "printed_rows_agreeing": n_ok,
        "printed_rows": len(cmp),
        "files": [str(tex), str(exact)],
    }


def section_paper001_undisturbed(out: Path, quiet: bool) -> dict[str, Any]:
    """Undisturbed arm: peak |speed| and |torque| per joint against paper 001's Table 7.

    Parameters
    ----------
    out : Path
        Output directory (unused: the numbers go into ``summary.json``).
    quiet : bool
        Print nothing but errors.

    Returns
    -------
    dict
        Per joint: ours (paper's parameter subset and all of Table 6), Table 7, the
        relative difference, and whether it is within 1 %.
    """
    from seamanip.systems import paper001_arm as pa

    ours = pa.undisturbed_maxima("paper", dt=1e-3)
    full = pa.undisturbed_maxima("full", dt=1e-3)
    tab = pa.TABLE7_UNDISTURBED
    rows = {}
    lines = [
        "",
        "== Paper 001: undisturbed arm (fixed level base), Table 7 ==",
        "Quintic rest-to-rest, 30 s: azimuth 0 -> 360 deg, elevation 0 -> 60 deg "
        "(docs/paper001_trajectory.md).",
        f"{'joint':<10} {'quantity':<16} {'seamanip':>11} {'Table 7':>10} {'diff':>8}   "
        f"{'all Table 6':>11}",
    ]
    for joint in ("azimuth", "elevation"):
        rows[joint] = {}
        for key, label in (("max_abs_speed_deg_s", "|speed| deg/s"),
                           ("max_abs_torque_Nm", "|torque| N m")):
            a, ref, f = ours[joint][key], tab[joint][key], full[joint][key]
            rel = a / ref - 1.0
            rows[joint][key] = {"seamanip": a, "table7": ref, "relative_difference": rel,
                                "within_1_percent": abs(rel) <= 0.01, "all_table6": f}
            lines.append(f"{joint:<10} {label:<16} {a:>11.4f} {ref:>10.3f} {100 * rel:>7.3f}%"
                         f"   {f:>11.4f}")
    lines.append("(speeds: Table 7's digits are those of a 0.4 s sampling of the same "
                 "quintic; 'all Table 6' adds the COM offsets and products of inertia the "
                 "paper's tables omit)")
    _say(quiet, *lines)
    return rows


def scenario_directory() -> Path:
    """Folder holding the ready-made scenario files (``scenarios/`` at the repository root).

    Returns
    -------
    Path

    Raises
    ------
    FileNotFoundError
        If seamanip is not run from a source checkout (the demo's scenarios live there).
    """
    here = Path(__file__).resolve()
    for parent in here.parents:
        cand = parent / "scenarios"
        if (cand / "ship_arm_depths.toml").is_file():
            return cand
    raise FileNotFoundError(
        "seamanip demo: the ready-made scenario files (scenarios/*.toml) were not found "
        f"above {here.parent}; run the demo from a source checkout (pip install -e .)"
    )


def _run_scenario(name: str, out: Path, quiet: bool) -> dict[str, Any]:
    """Run ``scenarios/<name>.toml`` quickly into ``out/<name>`` and return its summary."""
    from seamanip.scenarios.load import load_scenario
    from seamanip.scenarios.run import run_to_directory

    scenario = load_scenario(scenario_directory() / f"{name}.toml")
    bar = None
    progress = None
    if not quiet and sys.stderr.isatty():  # carriage-return redraws only on a terminal
        from tqdm import tqdm

        bar = tqdm(total=1000, desc=f"  {name}", unit="‰", leave=False, file=sys.stderr,
                   bar_format="{desc}: {percentage:3.0f}%|{bar}| {elapsed}")

        def progress(fraction: float, message: str = "") -> None:
            bar.n = int(1000 * min(max(fraction, 0.0), 1.0))
            bar.refresh()

    try:
        outcome = run_to_directory(scenario, out / name, force=True, quick=True,
                                   progress=progress)
    finally:
        if bar is not None:
            bar.close()
    figures = sorted(str(f) for f in (out / name).glob("*.png"))
    return {"directory": str(out / name), "figures": figures,
            "wall_time_s": outcome.summary.get("wall_time_s"),
            "results": outcome.summary["results"]}


def section_paper001_depths(out: Path, quiet: bool) -> dict[str, Any]:
    """Paper 001's depth study (quick run): our Table 7 beside the paper's.

    Parameters
    ----------
    out : Path
        Output directory; the run goes to ``out/ship_arm_depths``.
    quiet : bool
        Print nothing but errors.

    Returns
    -------
    dict
        Where the results went and the per-case maxima (``summary.json`` of the run).
    """
    from seamanip.systems.ship_arm_study import TABLE7_PAPER

    _say(quiet, "", "== Paper 001: depth study (Hs 2 m JONSWAP, Cummins ship motions from the "
                    "shipped Capytaine databases) ==")
    res = _run_scenario("ship_arm_depths", out, quiet)
    lines = [f"{'case':<13} {'azimuth N m':>12} {'(paper)':>9} {'elevation N m':>14} "
             f"{'(paper)':>9}"]
    for case in ("undisturbed", "shallow", "intermediate", "deep"):
        r = res["results"].get(case)
        if not isinstance(r, dict):
            continue
        pa_az = TABLE7_PAPER[case]["azimuth_Nm"]
        pa_el = TABLE7_PAPER[case]["elevation_Nm"]
        lines.append(f"{case:<13} {r['azimuth']['max_abs_torque_Nm']:>12.3f} {pa_az:>9.3f} "
                     f"{r['elevation']['max_abs_torque_Nm']:>14.3f} {pa_el:>9.3f}")
    lines.append("(our hull, heading and sea realisation are not the paper's: see "
                 "docs/paper001_table7.md)")
    _say(quiet, *lines)
    return res


def _paper000_section(name: str, title: str, out: Path, quiet: bool) -> dict[str, Any]:
    """Run one of paper 000's camera-platform scenarios quickly and print its headline."""
    _say(quiet, "", title)
    res = _run_scenario(name, out, quiet)
    r = res["results"]
    deg = 180.0 / 3.141592653589793
    _say(
        quiet,
        f"camera roll / trim: max |θ_TE| {r['max_abs_TE_roll_rad'] * deg:.3g} deg, "
        f"max |ψ_TE| {r['max_abs_TE_trim_rad'] * deg:.3g} deg",
        f"hull roll / trim: max {r['max_abs_PMP_roll_rad'] * deg:.3g} / "
        f"{r['max_abs_PMP_trim_rad'] * deg:.3g} deg; depth change "
        f"{r['depth_change_m']:+.3f} m (+ = deeper);"
        f" peak tether tension {r['max_tether_tension_N']:.1f} N",
        f"platform wrench on the hull: max |F| {r['max_abs_T_RMP_force_N']:.1f} N, "
        f"max |M| {r['max_abs_T_RMP_moment_Nm']:.1f} N m; q1 tracking error "
        f"{r['max_abs_q1_tracking_error_rad']:.2e} rad",
    )
    return res


def section_paper000_case1(out: Path, quiet: bool) -> dict[str, Any]:
    """Paper 000 case 1 (quick run): camera panning on the ROV, no disturbances (Fig. 4).

    Parameters
    ----------
    out : Path
        Output directory; the run goes to ``out/rov_camera_pan``.
    quiet : bool
        Print nothing but errors.

    Returns
    -------
    dict
        Where the results went and the run's summary.
    """
    return _paper000_section(
        "rov_camera_pan",
        "== Paper 000 case 1: q = [(π/6) sin(0.5 t), 0, 0], u_PMP = [0.2, -0.2, 0], "
        "hull roll and trim locked ==", out, quiet)


def section_paper000_case2(out: Path, quiet: bool) -> dict[str, Any]:
    """Paper 000 case 2 (quick run): the same commands with the tether disturbing the hull.

    Parameters
    ----------
    out : Path
        Output directory; the run goes to ``out/rov_camera_pan_tether``.
    quiet : bool
        Print nothing but errors.

    Returns
    -------
    dict
        Where the results went and the run's summary.
    """
    return _paper000_section(
        "rov_camera_pan_tether",
        "== Paper 000 case 2: the same commands, vehicle on its 100 m tether (Fig. 6) ==",
        out, quiet)


SECTIONS: tuple[tuple[str, Section], ...] = (
    ("paper001_equations", section_paper001_equations),
    ("paper001_undisturbed", section_paper001_undisturbed),
    ("paper001_depths", section_paper001_depths),
    ("paper000_case1", section_paper000_case1),
    ("paper000_case2", section_paper000_case2),
)


def run_demo(out: str, quiet: bool, force: bool = False) -> int:
    """Run every demo section, write ``OUT/summary.json`` and report where things went.

    Parameters
    ----------
    out : str
        Output directory; must not exist (as for ``seamanip run``) unless ``force``.
    quiet : bool
        Print only the final summary.
    force : bool
        Replace ``out`` if it is a directory seamanip wrote (its marker file); anything
        else is refused with one line (:class:`~seamanip.scenarios.load.ScenarioError`).

    Returns
    -------
    int
        0 when every section ran and every checked number is within its tolerance,
        1 otherwise.
    """
    import shutil

    import seamanip
    from seamanip.scenarios import output

    real = output.check_out_dir(out, force)
    if real.exists():  # force, and check_out_dir found seamanip's marker in it
        shutil.rmtree(real)
    outdir = Path(out)
    outdir.mkdir(parents=True)
    output.write_marker(outdir, {"seamanip_version": seamanip.__version__, "kind": "demo"})
    summary: dict[str, Any] = {}
    t0 = time.perf_counter()
    ok = True
    for name, fn in SECTIONS:
        summary[name] = fn(outdir, quiet)
    und = summary.get("paper001_undisturbed", {})
    checks = [v["within_1_percent"] for j in und.values() for v in j.values()]
    ok = all(checks)
    eq = summary.get("paper001_equations", {})
    if eq and eq["printed_rows_agreeing"] != eq["printed_rows"]:
        ok = False
    summary["wall_time_s"] = round(time.perf_counter() - t0, 2)
    path = outdir / "summary.json"
    path.write_text(json.dumps(summary, indent=2, ensure_ascii=False), encoding="utf-8")
    files = [f for s in summary.values() if isinstance(s, dict) for f in s.get("files", [])]
    runs = [s["directory"] for s in summary.values() if isinstance(s, dict) and "directory" in s]
    print("")
    print(f"seamanip demo: {'OK' if ok else 'CHECK FAILED'} in {summary['wall_time_s']} s; "
          f"Table 7 undisturbed values within 1 %: {sum(checks)}/{len(checks)}.")
    print(f"Wrote {path}" + "".join(f"\n      {f}" for f in files))
    if runs:
        print("Scenario results (results.nc, summary.json and figures as PNG) in:"
              + "".join(f"\n      {d}/" for d in runs))
    return 0 if ok else 1
