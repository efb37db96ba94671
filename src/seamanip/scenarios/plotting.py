"""Re-making the figures of a results directory from its ``results.nc`` (``seamanip plot``).

The kind named in the file's ``kind`` attribute is asked for its figures through its
optional ``plot(dataset) -> dict[str, Figure]``; a kind without one gets a generic figure
of every time series (one panel per variable, labelled with long_name and units).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import xarray as xr

from seamanip.scenarios.load import ScenarioError
from seamanip.scenarios.registry import KINDS, kind_module

__all__ = ["generic_figures", "replot"]


def generic_figures(ds: xr.Dataset, max_panels: int = 12) -> dict[str, Any]:
    """One figure with a panel per time-series variable of ``ds`` (the first ``max_panels``).

    Parameters
    ----------
    ds : xarray.Dataset
    max_panels : int

    Returns
    -------
    dict
        ``{"time_series": Figure}`` or ``{}`` if ``ds`` has no time series.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = [n for n, v in ds.data_vars.items() if v.dims[:1] == ("time",) and v.ndim <= 2]
    names = names[:max_panels]
    if not names or "time" not in ds.coords:
        return {}
    fig, axes = plt.subplots(len(names), 1, sharex=True, squeeze=False,
                             figsize=(8, 1.8 * len(names) + 0.6), constrained_layout=True)
    t = ds["time"].values
    import textwrap

    for ax, n in zip(axes[:, 0], names, strict=True):
        v = ds[n]
        ax.plot(t, v.values)
        if v.ndim == 2:
            other = v.dims[1]
            labels = ds[other].values if other in ds.coords else range(v.shape[1])
            ax.legend([str(x) for x in labels], fontsize=7, loc="upper right",
                      ncol=min(v.shape[1], 6))
        label = textwrap.fill(str(v.attrs.get("long_name", n)), 28)
        ax.set_ylabel(f"{label}\n[{v.attrs.get('units', '?')}]", fontsize=7)
    axes[-1, 0].set_xlabel(f"time [{ds['time'].attrs.get('units', 's')}]")
    return {"time_series": fig}


def _plain_text(ds: xr.Dataset) -> xr.Dataset:
    """Attributes of an untrusted file made safe as figure labels.

    ``$`` is escaped (matplotlib reads ``$...$`` as mathtext, and bad mathtext raises when
    the figure is drawn), control characters are escaped, and labels are cut at 200
    characters.
    """
    from seamanip.scenarios.load import escape

    def clean(attrs: dict[str, Any]) -> dict[str, Any]:
        out = {}
        for k, v in attrs.items():
            if isinstance(v, str) and k in ("long_name", "units", "title", "standard_name"):
                v = escape(v)[:200].replace("$", r"\$")
            out[k] = v
        return out

    ds = ds.copy()
    for v in ds.variables.values():
        v.attrs = clean(dict(v.attrs))
    return ds


def replot(directory: Path, *, allow_large: bool = False) -> list[Path]:
    """Rewrite the PNG figures of a results directory from its ``results.nc``.

    The file is treated as untrusted (it may come from anywhere): it is opened through
    :func:`seamanip.scenarios.output.open_results` (size bounds before loading), its
    labels are made plain text, and a file that lacks what the kind's figures need gives
    one line instead of a traceback.

    Parameters
    ----------
    directory : Path
        A directory written by ``seamanip run`` (or its ``.partial`` sibling).
    allow_large : bool
        Lift the size bounds of :func:`~seamanip.scenarios.output.open_results`.

    Returns
    -------
    list of Path
        Figures written.

    Raises
    ------
    ScenarioError
        If the directory holds no readable ``results.nc``, or one the figures cannot use.
    """
    from seamanip.scenarios.output import open_results, output_error, write_figure

    f = directory / "results.nc"
    if not f.is_file():
        raise ScenarioError("no results.nc here", file=directory,
                            allowed="a directory written by `seamanip run`")
    ds = _plain_text(open_results(f, allow_large=allow_large))
    kind = ds.attrs.get("kind")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figures: dict[str, Any] = {}
    written = []
    try:
        if isinstance(kind, str) and kind in KINDS:
            module = kind_module(kind)
            if hasattr(module, "plot"):
                figures = dict(module.plot(ds) or {})
        if not figures:
            figures = generic_figures(ds)
        for name, fig in figures.items():
            if not (isinstance(name, str) and name.replace("_", "").replace("-", "").isalnum()):
                continue
            write_figure(fig, directory / f"{name}.png")
            written.append(directory / f"{name}.png")
    except OSError as e:
        raise output_error(e, directory, "cannot write the figures") from None
    except (KeyError, ValueError, TypeError, IndexError, AttributeError) as e:
        what = f"{type(e).__name__}: {e}"
        if isinstance(e, KeyError) and e.args:
            name = str(e.args[0])
            # xarray's KeyError text is "No variable named 'x'. Variables on the dataset ..."
            m = re.match(r"No variable named (.+?)\. ", name)
            what = f"variable {m.group(1) if m else repr(name)} missing"
        raise ScenarioError(f"results.nc cannot be plotted: {what}", file=f,
                            allowed=f"a results.nc written by seamanip for kind {kind!r}"
                            ) from None
    finally:
        for fig in figures.values():
            plt.close(fig)
    return written
