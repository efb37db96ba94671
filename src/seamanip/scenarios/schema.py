"""Reusable pydantic field types for scenario ``Config`` classes.

Every kind's ``Config`` (see :mod:`seamanip.scenarios.base`) builds its sections from these
types, so that range checks and their messages are uniform across kinds. Each type's
violation message names what is allowed; the scenario loader
(:mod:`seamanip.scenarios.load`) turns it into one line ``file: field.path: got X;
allowed: ...``.

Usage
-----
>>> from pydantic import Field
>>> from seamanip.scenarios.base import ScenarioModel
>>> from seamanip.scenarios.schema import PositiveFloat, DampingRatio, param
>>> class Tether(ScenarioModel):
...     EA_N: PositiveFloat = param(5.0e6, unit="N", description="axial stiffness EA")
...     damping_ratio: DampingRatio = param(0.5, unit="1", description="axial damping ratio")

``param`` is :func:`pydantic.Field` plus a ``unit`` that ``seamanip init`` writes into the
commented template. Units are SI (radians inside; ``_deg`` names for degrees at the edge).

Types
-----
Scalars: :data:`PositiveFloat`, :data:`NonNegativeFloat`, :data:`FiniteFloat`,
:data:`DampingRatio` (>= 0), :data:`Probability` ([0, 1]), :data:`Fraction` (the same),
:data:`TimeStep` (> 0), :data:`Duration` (> 0), :data:`NonNegativeDuration`,
:data:`AngleDeg`, :data:`HeadingDeg` ([0, 360)), :data:`Seed` (0 .. 2**32-1),
:data:`PositiveInt`, :data:`NonNegativeInt`, :data:`RelativeTolerance` ((0, 0.01]),
:data:`AbsoluteTolerance` ((0, 1e-3], mixed-unit states).

Arrays (TOML arrays; stored as tuples so configs stay hashable and immutable):
:data:`Vector3`, :data:`NonZeroVector3`, :data:`UnitVector3` (normalised on input),
:data:`SPDMatrix3`, :data:`SPDMatrix6` (symmetric positive-definite, checked with a
Cholesky factorisation; a 3- or 6-element array is read as the diagonal),
:data:`SymmetricPSDMatrix6` (symmetric positive semi-definite: damping, stiffness),
:data:`InertiaMatrix3` (an inertia tensor: positive-definite and its principal moments
obeying the triangle inequality).

Shared rules for validators
---------------------------
:func:`step_within_duration` (a time step no longer than the duration, optionally a whole
number of steps) and :func:`principal_moments_problem` (the triangle inequality of an
inertia tensor). A kind calls them from a ``model_validator`` through
:func:`check_step_within_duration` / :data:`InertiaMatrix3`; the scenario layer applies
the first to every section with a ``duration_s`` (:mod:`seamanip.scenarios.limits`).
"""

from __future__ import annotations

import math
from typing import Annotated, Any

import numpy as np
from pydantic import AfterValidator, Field
from pydantic_core import PydanticCustomError

__all__ = [
    "AbsoluteTolerance",
    "AngleDeg",
    "DampingRatio",
    "Duration",
    "FiniteFloat",
    "Fraction",
    "HeadingDeg",
    "InertiaMatrix3",
    "NonNegativeDuration",
    "NonNegativeFloat",
    "NonNegativeInt",
    "NonZeroVector3",
    "PositiveFloat",
    "PositiveInt",
    "Probability",
    "RelativeTolerance",
    "SPDMatrix3",
    "SPDMatrix6",
    "Seed",
    "SymmetricPSDMatrix6",
    "TimeStep",
    "UnitVector3",
    "Vector3",
    "check_step_within_duration",
    "param",
    "principal_moments_problem",
    "scenario_error",
    "step_within_duration",
]


def scenario_error(
    message: str, allowed: str, field: str | None = None, value: Any = None
) -> PydanticCustomError:
    """Build the error a validator raises for a bad value.

    Parameters
    ----------
    message : str
        What is wrong, e.g. ``"matrix is not symmetric"``.
    allowed : str
        What is allowed, e.g. ``"a symmetric positive-definite 3x3 matrix"``; the loader
        prints it after ``allowed:``.
    field : str, optional
        For a check across fields made in a ``model_validator``: the dotted path (relative
        to the model validated) of the field to blame, e.g. ``"integration.dt_s"``.
    value : Any, optional
        With ``field``: the value to report.

    Returns
    -------
    pydantic_core.PydanticCustomError
        Raise it from a pydantic validator.
    """
    ctx: dict[str, Any] = {"message": message, "allowed": allowed}
    if field is not None:
        ctx["field"] = field
        ctx["value"] = value
    return PydanticCustomError("seamanip", "{message}", ctx)


def param(
    default: Any = ...,
    *,
    unit: str | None = None,
    description: str = "",
    examples: list[Any] | None = None,
    **constraints: Any,
) -> Any:
    """A pydantic ``Field`` with a unit, for scenario parameters.

    Parameters
    ----------
    default : Any
        Default value; omit (``...``) for a required field, then give ``examples`` so that
        ``seamanip init`` can write a template that validates.
    unit : str, optional
        Unit symbol (UDUNITS style: ``"m"``, ``"N m"``, ``"m s-1"``, ``"1"`` for
        dimensionless). Shown in the template and ``seamanip info``.
    description : str
        One line saying what the parameter is.
    examples : list, optional
        Example values; the first is used by ``seamanip init`` for required fields.
    **constraints
        Passed to :func:`pydantic.Field` (``gt``, ``ge``, ``lt``, ``le``, ...).

    Returns
    -------
    pydantic.fields.FieldInfo
        Use as the field's default.
    """
    extra = {"unit": unit} if unit is not None else None
    return Field(
        default, description=description, examples=examples, json_schema_extra=extra, **constraints
    )


# --- scalars -------------------------------------------------------------------------------

PositiveFloat = Annotated[float, Field(gt=0, allow_inf_nan=False)]
"""A finite number > 0 (masses, lengths, stiffnesses, areas, ...)."""

NonNegativeFloat = Annotated[float, Field(ge=0, allow_inf_nan=False)]
"""A finite number >= 0."""

FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]
"""Any finite number (no inf, no nan)."""

DampingRatio = Annotated[float, Field(ge=0, allow_inf_nan=False)]
"""A damping ratio zeta >= 0 (1 = critical; > 1 overdamped is allowed)."""

Probability = Annotated[float, Field(ge=0, le=1, allow_inf_nan=False)]
"""A probability in [0, 1]."""

Fraction = Probability
"""A fraction in [0, 1]."""

TimeStep = Annotated[float, Field(gt=0, allow_inf_nan=False)]
"""An integration or sampling time step > 0 [s]."""

Duration = Annotated[float, Field(gt=0, allow_inf_nan=False)]
"""A duration > 0 [s]."""

NonNegativeDuration = Annotated[float, Field(ge=0, allow_inf_nan=False)]
"""A duration or start time >= 0 [s]."""

AngleDeg = Annotated[float, Field(ge=-360.0, le=360.0, allow_inf_nan=False)]
"""An angle in degrees within [-360, 360]."""

HeadingDeg = Annotated[float, Field(ge=0.0, lt=360.0, allow_inf_nan=False)]
"""A heading (direction the waves travel towards, or the vehicle points) in [0, 360) deg."""

Seed = Annotated[int, Field(ge=0, le=2**32 - 1)]
"""A random seed: an integer in [0, 2**32 - 1] (numpy ``default_rng``)."""

PositiveInt = Annotated[int, Field(gt=0)]
"""An integer > 0 (counts: segments, samples, ...)."""

NonNegativeInt = Annotated[int, Field(ge=0)]
"""An integer >= 0."""

RelativeTolerance = Annotated[float, Field(gt=0, le=1e-2, allow_inf_nan=False)]
"""Relative tolerance of an adaptive integrator, in (0, 0.01]: a larger one lets each step's
error be a percent or more of the solution, compounding over the run (``rtol = atol = 1``
gave a 36 m error on a 0.1 m oscillator, silently)."""

AbsoluteTolerance = Annotated[float, Field(gt=0, le=1e-3, allow_inf_nan=False)]
"""Absolute tolerance of an adaptive integrator on a state of mixed units (m, rad, m/s,
A...), in (0, 1e-3]: a millimetre or a milliradian per step at most."""


# --- vectors -------------------------------------------------------------------------------


def _finite_vector(v: tuple[float, ...]) -> tuple[float, ...]:
    if not all(math.isfinite(x) for x in v):
        raise scenario_error("vector has a non-finite component", "finite numbers")
    return v


def _nonzero(v: tuple[float, float, float]) -> tuple[float, float, float]:
    if math.hypot(*v) == 0.0:
        raise scenario_error("vector is zero", "a 3-vector of length > 0")
    return v


def _normalise(v: tuple[float, float, float]) -> tuple[float, float, float]:
    n = math.hypot(*_nonzero(v))
    return (v[0] / n, v[1] / n, v[2] / n)


Vector3 = Annotated[tuple[float, float, float], AfterValidator(_finite_vector)]
"""A 3-vector ``[x, y, z]`` of finite numbers (a position, a force, ...)."""

NonZeroVector3 = Annotated[Vector3, AfterValidator(_nonzero)]
"""A 3-vector of length > 0."""

UnitVector3 = Annotated[Vector3, AfterValidator(_normalise)]
"""A direction: any non-zero 3-vector, normalised to length 1 on input."""


# --- matrices ------------------------------------------------------------------------------


def _all_numbers(value: Any) -> bool:
    if isinstance(value, list | tuple):
        return all(_all_numbers(v) for v in value)
    return isinstance(value, int | float | np.floating | np.integer) and not isinstance(value, bool)


def _matrix(value: Any, n: int, what: str) -> np.ndarray:
    allowed = f"a {what} {n}x{n} matrix (array of {n} arrays of {n} numbers) or its diagonal"
    if not _all_numbers(value):
        raise scenario_error("not a numeric matrix", allowed)
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise scenario_error("not a numeric matrix", allowed) from None
    if a.shape == (n,):
        a = np.diag(a)
    if a.shape != (n, n):
        raise scenario_error(f"matrix has shape {a.shape}", allowed)
    if not np.all(np.isfinite(a)):
        raise scenario_error("matrix has a non-finite entry", allowed)
    scale = max(float(np.max(np.abs(a))), 1e-300)
    if np.max(np.abs(a - a.T)) > 1e-9 * scale:
        i, j = np.unravel_index(np.argmax(np.abs(a - a.T)), a.shape)
        raise scenario_error(
            f"matrix is not symmetric (entry [{i}][{j}] = {a[i, j]:g} but [{j}][{i}] = "
            f"{a[j, i]:g})",
            allowed,
        )
    return 0.5 * (a + a.T)


def _as_tuple(a: np.ndarray) -> tuple[tuple[float, ...], ...]:
    return tuple(tuple(float(x) for x in row) for row in a)


def _spd(n: int):
    def check(value: Any) -> tuple[tuple[float, ...], ...]:
        a = _matrix(value, n, "symmetric positive-definite")
        try:
            np.linalg.cholesky(a)
        except np.linalg.LinAlgError:
            ev = np.linalg.eigvalsh(a)
            raise scenario_error(
                f"matrix is not positive-definite (smallest eigenvalue {ev[0]:g})",
                f"a symmetric positive-definite {n}x{n} matrix (all eigenvalues > 0)",
            ) from None
        return _as_tuple(a)

    return check


def _psd(n: int):
    def check(value: Any) -> tuple[tuple[float, ...], ...]:
        a = _matrix(value, n, "symmetric positive semi-definite")
        ev = np.linalg.eigvalsh(a)
        if ev[0] < -1e-12 * max(abs(ev[-1]), 1e-300):
            raise scenario_error(
                f"matrix is not positive semi-definite (smallest eigenvalue {ev[0]:g})",
                f"a symmetric positive semi-definite {n}x{n} matrix (all eigenvalues >= 0)",
            )
        return _as_tuple(a)

    return check


SPDMatrix3 = Annotated[Any, AfterValidator(_spd(3))]
"""Symmetric positive-definite 3x3 matrix (an inertia tensor [kg m2]); 3 numbers = diagonal."""

SPDMatrix6 = Annotated[Any, AfterValidator(_spd(6))]
"""Symmetric positive-definite 6x6 matrix (rigid-body or rigid+added mass, [linear;
angular] order); 6 numbers = diagonal."""

SymmetricPSDMatrix6 = Annotated[Any, AfterValidator(_psd(6))]
"""Symmetric positive semi-definite 6x6 matrix (linear damping, hydrostatic stiffness)."""


# --- inertia ---------------------------------------------------------------------------------


def principal_moments_problem(matrix: Any, rtol: float = 1e-9) -> str | None:
    """Why a symmetric 3x3 matrix cannot be a rigid body's inertia tensor (None if it can).

    The principal moments of any mass distribution obey the triangle inequality
    ``I1 + I2 >= I3`` for every ordering (``I3 = int(x^2 + y^2) dm <= I1 + I2 =
    int(x^2 + y^2 + 2 z^2) dm``); equality is a flat (planar) body.

    Parameters
    ----------
    matrix : array_like, shape (3, 3)
        Symmetric positive-definite matrix [kg m2].
    rtol : float
        Relative tolerance on the inequality.

    Returns
    -------
    str or None
        A description of the violated inequality.
    """
    ev = np.sort(np.linalg.eigvalsh(np.asarray(matrix, dtype=float)))
    if ev[0] + ev[1] < ev[2] * (1.0 - rtol):
        return (f"principal moments {ev[0]:g}, {ev[1]:g}, {ev[2]:g} violate the triangle "
                f"inequality ({ev[0]:g} + {ev[1]:g} < {ev[2]:g}): no body has this inertia")
    return None


def _inertia(value: Any) -> tuple[tuple[float, ...], ...]:
    a = _spd(3)(value)
    problem = principal_moments_problem(a)
    if problem is not None:
        raise scenario_error(problem, "an inertia tensor whose principal moments satisfy "
                             "I1 + I2 >= I3 for every ordering")
    return a


InertiaMatrix3 = Annotated[Any, AfterValidator(_inertia)]
"""An inertia tensor [kg m2]: symmetric positive-definite 3x3 (3 numbers = diagonal) whose
principal moments satisfy the triangle inequality (:func:`principal_moments_problem`)."""


# --- time steps ------------------------------------------------------------------------------


def step_within_duration(
    step: float, duration: float, *, require_multiple: bool = False, rtol: float = 1e-9
) -> tuple[str, str] | None:
    """Why a time step does not fit a duration (None if it does).

    Parameters
    ----------
    step : float
        Time step [s] (> 0; 0 is read as "automatic" and accepted).
    duration : float
        Simulated duration [s].
    require_multiple : bool
        Also require ``duration / step`` to be a whole number (within ``rtol``), for kinds
        that run ``round(duration / step)`` steps.
    rtol : float
        Relative tolerance.

    Returns
    -------
    (message, allowed) or None
        For :func:`scenario_error` or a :class:`~seamanip.scenarios.load.ScenarioError`.
    """
    if step <= 0 or not math.isfinite(step):
        return None
    if step > duration * (1.0 + rtol):
        return (f"step longer than the duration ({step:g} s > duration_s = {duration:g} s)",
                f"a step <= duration_s = {duration:g} s")
    if require_multiple:
        n = duration / step
        if abs(n - round(n)) > rtol * max(1.0, n):
            return (f"duration_s = {duration:g} s is not a whole number of steps "
                    f"({n:.6g})", f"a step that divides duration_s = {duration:g} s")
    return None


def check_step_within_duration(
    model: Any, step_field: str, duration_field: str = "duration_s", *,
    require_multiple: bool = False, prefix: str = "",
) -> None:
    """Raise :func:`scenario_error` from a ``model_validator`` if a step does not fit.

    Usage::

        @model_validator(mode="after")
        def _steps(self):
            check_step_within_duration(self, "dt_s", require_multiple=True)
            return self

    Parameters
    ----------
    model : pydantic.BaseModel
        The model being validated.
    step_field, duration_field : str
        Field names of the step and the duration in ``model``.
    require_multiple : bool
        See :func:`step_within_duration`.
    prefix : str
        Dotted path of ``model`` relative to the model validated (for the message).
    """
    step = float(getattr(model, step_field))
    problem = step_within_duration(step, float(getattr(model, duration_field)),
                                   require_multiple=require_multiple)
    if problem is not None:
        raise scenario_error(problem[0], problem[1], prefix + step_field, step)
