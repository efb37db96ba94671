"""Under tests/scenarios, a kind returning variables without units/long_name fails the test.

The ``check_figure`` fixture gives the figure checks (tests/scenarios/test_figures.py) to
every test here: a title on every panel (or a figure title), a y label on every panel and an
x label on every bottom panel, units in brackets in every axis label, and every artist's
extent (titles, labels, legends, tick labels) inside the figure's canvas.
"""

import re
from pathlib import Path

import pytest

_HERE = Path(__file__).parent


def pytest_collection_modifyitems(config, items):
    for item in items:
        if _HERE in Path(item.path).parents:
            item.add_marker(pytest.mark.filterwarnings(
                "error::seamanip.scenarios.run.CFWarning"))


def _check_figure(fig, name: str) -> None:
    """Fail the test if ``fig`` is untitled, unlabelled or overflows its canvas.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        A figure a kind's ``plot`` drew.
    name : str
        For the messages.
    """
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    W, H = fig.bbox.width, fig.bbox.height
    sup = fig._suptitle.get_text() if fig._suptitle is not None else ""
    axes = [a for a in fig.axes if a.get_visible()]
    assert axes, name
    bottom = {}
    for a in axes:
        if a.get_label() == "<colorbar>":
            continue
        if not a.get_title() and not sup:
            pytest.fail(f"{name}: a panel without a title and no figure title")
        twin = a.get_ylabel() == "" and any(
            b is not a and b.bbox.bounds == a.bbox.bounds for b in axes)
        shared = any(b is not a and b.get_ylabel()
                     for b in a.get_shared_y_axes().get_siblings(a))
        if not twin and not shared:  # a row sharing its y axis is labelled once
            assert a.get_ylabel(), f"{name}: panel {a.get_title()!r} has no y label"
        x0 = round(a.get_position().x0, 3)
        if x0 not in bottom or a.get_position().y0 < bottom[x0].get_position().y0:
            bottom[x0] = a
    for a in bottom.values():
        assert a.get_xlabel(), f"{name}: bottom panel {a.get_title()!r} has no x label"
    labels = [a.get_ylabel() for a in axes] + [a.get_xlabel() for a in axes]
    for lab in labels:
        if lab and not re.search(r"\[.+\]|number of", lab) and "index" not in lab:
            pytest.fail(f"{name}: axis label {lab!r} without units in brackets")
    tol = 2.0
    for a in fig.axes:
        bb = a.get_tightbbox(renderer)
        if bb is None:
            continue
        assert bb.x0 >= -tol and bb.y0 >= -tol and bb.x1 <= W + tol and bb.y1 <= H + tol, \
            f"{name}: panel {a.get_title()!r} extends outside the figure ({bb} vs {W}x{H})"
    if fig._suptitle is not None:
        bb = fig._suptitle.get_window_extent(renderer)
        assert bb.x0 >= -tol and bb.x1 <= W + tol, f"{name}: figure title clipped"


@pytest.fixture
def check_figure():
    """The figure check: ``check_figure(fig, name)`` fails the test on a bad figure.

    Returns
    -------
    callable
    """
    return _check_figure
