"""Operability of the ship -> crane -> umbilical -> ROV chain from a ``ship_rov`` sweep.

A sweep of the ``ship_rov`` kind over ``sea.hs_m``, ``sea.heading_deg`` and ``winch.mode``
(``scenarios/ship_rov_operability.toml``) stores per case the verdict against the
scenario's ``[limits]`` (``operable`` and the four ``check_*`` values: tension below the
safe working load, no slack at the end segments, excursion and camera error within their
limits). This module reads the combined ``DIR/sweep.nc`` and gives

* the **limiting Hs** per heading and winch mode: the largest swept Hs up to which every
  case passes (a sea state above a failing one is not counted as workable, even if it
  passes: the envelope is what an operator can rely on); 0 when the smallest fails;
* which limit fails first at the next Hs (the reason);
* a markdown table and a polar plot of the limiting Hs per heading (one curve per mode).

Command line::

    python -m seamanip.studies.operability DIR --out FIGURE_DIR
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

__all__ = ["limiting_hs", "markdown_table", "case_table", "polar_figure", "main"]

_CHECKS = (("check_tension_below_swl", "tension >= SWL"), ("check_no_slack", "slack"),
           ("check_excursion_within_limit", "excursion"),
           ("check_camera_within_limit", "camera error"))


def limiting_hs(ds: xr.Dataset) -> dict[str, dict[float, tuple[float, str]]]:
    """Limiting Hs per winch mode and heading, and the reason at the next Hs.

    Parameters
    ----------
    ds : xarray.Dataset
        ``sweep.nc`` of a ``ship_rov`` sweep (dimensions ``sea.hs_m``, ``sea.heading_deg``,
        ``winch.mode``; variables ``operable`` and ``check_*``).

    Returns
    -------
    dict
        ``mode -> {heading_deg: (limiting Hs [m], reason)}``; the reason names the limits
        failed at the first failing Hs ("" when every Hs passes, "missing" for a case not
        computed).
    """
    hs = np.asarray(ds["sea.hs_m"].values, float)
    order = np.argsort(hs)
    out: dict[str, dict[float, tuple[float, str]]] = {}
    for mode in ds["winch.mode"].values:
        row: dict[float, tuple[float, str]] = {}
        for hd in ds["sea.heading_deg"].values:
            sel = ds.sel({"winch.mode": mode, "sea.heading_deg": hd})
            lim, why = 0.0, ""
            for i in order:
                ok = sel["operable"].values[i]
                if not np.isfinite(ok):
                    why = f"missing at Hs {hs[i]:g} m"
                    break
                if ok < 0.5:
                    failed = [name for key, name in _CHECKS if key in sel
                              and np.isfinite(sel[key].values[i]) and sel[key].values[i] < 0.5]
                    why = f"{', '.join(failed)} at Hs {hs[i]:g} m"
                    break
                lim = float(hs[i])
            row[float(hd)] = (lim, why)
        out[str(mode)] = row
    return out


def markdown_table(ds: xr.Dataset) -> str:
    """The operability table (limiting Hs per heading and mode, reasons) in markdown.

    Parameters
    ----------
    ds : xarray.Dataset
        ``sweep.nc`` of a ``ship_rov`` sweep.

    Returns
    -------
    str
    """
    lim = limiting_hs(ds)
    heads = [float(h) for h in ds["sea.heading_deg"].values]
    lines = ["| winch mode | " + " | ".join(f"{h:g} deg" for h in heads) + " |",
             "|---|" + "---|" * len(heads)]
    for mode, row in lim.items():
        cells = []
        for h in heads:
            v, why = row[h]
            cells.append(f"{v:g} m" + (f" ({why})" if why else ""))
        lines.append(f"| {mode} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def case_table(ds: xr.Dataset, keys: tuple[str, ...] = (
        "tension_tip_max_N", "tension_vehicle_max_N", "slack_events", "snap_load_max_N",
        "vehicle_slack_events", "excursion_held_max_m", "excursion_across_max_m",
        "camera_error_max_deg", "winch_line_speed_max_m_s", "operable")) -> str:
    """Every case's headline values as a markdown table.

    Parameters
    ----------
    ds : xarray.Dataset
        ``sweep.nc``.
    keys : tuple of str
        Summary variables to list.

    Returns
    -------
    str
    """
    keys = tuple(k for k in keys if k in ds)
    lines = ["| mode | heading [deg] | Hs [m] | " + " | ".join(keys) + " |",
             "|---|---|---|" + "---|" * len(keys)]
    for mode in ds["winch.mode"].values:
        for hd in ds["sea.heading_deg"].values:
            for hs in ds["sea.hs_m"].values:
                sel = ds.sel({"winch.mode": mode, "sea.heading_deg": hd, "sea.hs_m": hs})
                vals = []
                for k in keys:
                    v = float(sel[k].values)
                    vals.append("-" if not np.isfinite(v) else
                                (f"{v:.0f}" if k.endswith(("events", "operable")) else f"{v:.3g}"))
                lines.append(f"| {mode} | {float(hd):g} | {float(hs):g} | " + " | ".join(vals)
                             + " |")
    return "\n".join(lines)


def polar_figure(ds: xr.Dataset) -> Any:
    """Polar plot of the limiting Hs per wave heading, one curve per winch mode.

    Headings are relative to the bow (0 = following seas, 180 = head seas); the swept
    headings 0-180 deg are mirrored to port (the ship is taken symmetric for the plot).

    Parameters
    ----------
    ds : xarray.Dataset
        ``sweep.nc`` of a ``ship_rov`` sweep.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from seamanip.scenarios.kinds._common import headless_pyplot

    plt = headless_pyplot()
    lim = limiting_hs(ds)
    fig = plt.figure(figsize=(6.5, 6.0), constrained_layout=True)
    ax = fig.add_subplot(projection="polar")
    ax.set_theta_zero_location("N")
    ax.set_theta_direction(-1)
    hs_max = float(np.max(ds["sea.hs_m"].values))
    for i, (mode, row) in enumerate(lim.items()):
        h = np.array(sorted(row))
        v = np.array([row[x][0] for x in h])
        hh = np.concatenate([h, 360.0 - h[::-1]])
        vv = np.concatenate([v, v[::-1]])
        # heading of the waves relative to the bow: 180 = head seas, plotted at the bow
        ang = np.deg2rad(180.0 - hh)
        ax.plot(np.append(ang, ang[0]), np.append(vv, vv[0]), "o-", color=f"C{i}",
                label=mode, lw=1.5 + 0.6 * (2 - i), alpha=0.85)
    ax.set_rlim(0, hs_max * 1.05)
    ax.set_rlabel_position(100)
    ax.set_title("limiting Hs [m] per wave heading\n(bow up: head seas; starboard right)",
                 fontsize=10)
    ax.legend(loc="lower left", bbox_to_anchor=(-0.1, -0.1), fontsize=8)
    return fig


def main(argv: list[str] | None = None) -> int:
    """``python -m seamanip.studies.operability DIR --out FIGDIR``: table and polar plot.

    Parameters
    ----------
    argv : list of str, optional
        Arguments (default: the command line).

    Returns
    -------
    int
        Exit status.
    """
    p = argparse.ArgumentParser(prog="python -m seamanip.studies.operability",
                                description="operability table and polar plot of a "
                                "ship_rov sweep directory")
    p.add_argument("sweep_dir", help="directory written by seamanip sweep (with sweep.nc)")
    p.add_argument("--out", default=None, help="directory for operability_polar.png")
    a = p.parse_args(argv)
    f = Path(a.sweep_dir) / "sweep.nc"
    if not f.is_file():
        p.error(f"{f}: no sweep.nc (run seamanip sweep first)")
    ds = xr.load_dataset(f)
    print(markdown_table(ds))
    print()
    print(case_table(ds))
    if a.out:
        out = Path(a.out)
        out.mkdir(parents=True, exist_ok=True)
        polar_figure(ds).savefig(out / "operability_polar.png", dpi=120)
        print(f"\nfigure: {out / 'operability_polar.png'}")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
