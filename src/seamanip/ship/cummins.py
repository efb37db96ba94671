"""Time-domain 6-DoF ship motion from the Cummins equation (paper 001 eq. 24).

Paper 001 block: the ship-motion time series that excite the arm (Sec. II.C.3; the paper
integrated its eq. (24) with ANSYS Aqwa)::

    (M + A_inf) x'' + B_v x' + C x + int_0^t K(t - tau) x'(tau) d tau = F_exc(t)

in Capytaine's / paper 001's Z-up frame, about the database's ``rotation_center``
(:mod:`seamanip.ship.rao` for the database and the frequency-domain counterpart).

Retardation kernel (radiation memory)
-------------------------------------
``K(t) = (2/pi) int_0^inf B(w) cos(w t) dw`` (Cummins 1962; Ogilvie 1964). ``B`` is taken
piecewise linear between the database frequencies (with ``B(0) = 0`` prepended when the
database starts above 0: for a 3-D body the radiated power vanishes as ``w -> 0``) and the
cosine integral of that interpolant is evaluated **exactly** (Filon-type closed form, no
aliasing in t). Above the last frequency ``w_N`` a tail decaying as ``w^-2`` is added in
closed form (sine/cosine integrals): ``B ~ w^-2`` is the decay of a kernel with finite
``K(0)`` and finite slope, i.e. a radiation transfer function of relative degree 1 (Perez
& Fossen 2008, Modeling Identification and Control 29(1), 1-19). Default (``"fit"`` when
the database has ``A_inf``): ``B(w_N) u^2 + d (u^2 - u^4)``, ``u = w_N/w``, continuous at
``w_N``, with ``d`` per entry from a least-squares fit of the Ogilvie relation to the
database's ``A(w) - A_inf`` (Kramers-Kronig consistency); this matters when the database
ends before the damping has decayed (for the paper hull at 2 rad/s it cut the error of the
reconstructed A in surge/sway/roll/yaw from 4-6 % to < 1 %, see ``docs/ship_motion.md``).
``"inverse_square"``: ``B(w_N) (w_N/w)^2``; ``"none"``: truncation at ``w_N``. The kernel
is **truncated at** ``memory_time`` (default 60 s); :func:`ogilvie` quantifies these
choices by reconstructing ``A(w)`` and ``B(w)``::

    B(w) = int_0^T K(t) cos(w t) dt,    A(w) = A_inf - (1/w) int_0^T K(t) sin(w t) dt

Memory term: direct convolution, not a state-space fit
------------------------------------------------------
The convolution is evaluated with the trapezoidal rule on the stored velocity history,
the current-velocity term ``(dt/2) K(0) x'_{n+1}`` implicitly, so the only model errors
are the stated truncation and tail; a fitted state-space model would add a fitting error
per matrix entry and an order-selection step, in exchange for speed that is not needed
here (a 60-s memory at dt = 0.05 s is 1200 6x6 products per step, ~20 us).

Integrator
----------
Newmark's average-acceleration scheme (beta = 1/4, gamma = 1/2; trapezoidal rule),
unconditionally stable and second-order accurate for linear systems, with the constant
6x6 effective matrix ``M + A_inf + dt/2 (B_v + dt/2 K(0)) + dt^2/4 C`` factorised once.
The optional quadratic roll damping is resolved by fixed-point iteration within the step.

Viscous roll damping (declared model, not from potential flow)
--------------------------------------------------------------
Potential flow gives almost no roll damping for a ship (the database's ``B44`` is often a
fraction of a percent of critical). The model adds ``B44_v = 2 zeta sqrt((I44 + A44(w_n))
C44)`` with ``zeta = roll_damping_ratio`` (default 0: none) at the roll natural frequency
``w_n`` (solved iteratively), and optionally a quadratic term ``B44_q |p| p``. Values of a
few percent of critical are the usual order of equivalent linear roll damping of hulls with
bilge keels (Himeno 1981, Univ. Michigan NAME report 239; ITTC Recommended Procedure
7.5-02-07-04.5); the scenario must state the value it uses.

External forces
---------------
``external_force`` is a force time series given in advance; ``force_feedback`` is a hook
``f(t, x, v)`` for forces that depend on the ship's own motion (station keeping,
:mod:`seamanip.ship.station_keeping`; a cable's reaction), evaluated once per step at the
Newmark predictors (explicit in the fed-back force; :func:`simulate`). Without either the
integration is exactly the one above.

Stop requests
-------------
With ``should_stop`` (a run's Ctrl-C flag), :func:`simulate` polls it between blocks of
4096 samples of the excitation and the elevation (about 0.4 s of wall time for the
shipped 280 components; the blocks of :meth:`~seamanip.waves.sea.WaveComponents.response`,
so the series are bit for bit those of one call) and every :data:`STOP_POLL_STEPS` steps
of the integration (about 20 ms at 0.6 ms a step); once it turns True it raises
:class:`SimulationStopped` carrying the samples computed so far (the prefix of the whole
run, bit for bit). An exception rather than a shorter dataset: a
caller that needs the whole record (a lead-in then a window) cannot use a part of it by
mistake.

Excitation
----------
``F(t) = Re sum_i c_i F_exc(w_i, beta) exp(-i w_i t)`` with the sea's complex amplitudes
(:meth:`seamanip.waves.sea.WaveComponents.response`): the same components and phases as
the elevation, referred to the database origin. An optional cosine ramp over
``ramp_time`` removes the start-up transient.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import CubicSpline
from scipy.special import sici

from seamanip.frames import zup_to_frd_rpy, zup_to_frd_vec
from seamanip.ship.rao import HydroDatabase
from seamanip.waves.sea import _TIME_CHUNK as _SEA_BLOCK  # sea.response's blocks
from seamanip.waves.sea import WaveComponents

Array = NDArray[np.float64]

#: Newmark steps between two polls of ``simulate``'s ``should_stop``.
STOP_POLL_STEPS = 32


class SimulationStopped(Exception):  # noqa: N818  (a requested stop, not an error)
    """:func:`simulate` was asked to stop (``should_stop()`` turned True) before the end.

    Parameters
    ----------
    t : float
        Time of the last sample computed [s] (NaN: stopped before the integration).
    partial : xarray.Dataset or None
        :func:`simulate`'s dataset of the samples ``0 .. t`` (a prefix of the whole run);
        None when stopped while the excitation was computed.
    """

    def __init__(self, t: float, partial: xr.Dataset | None) -> None:
        super().__init__(f"Cummins integration stopped at t = {t:.6g} s")
        self.t = t
        self.partial = partial


#: Lower-case dof names used in the outputs (paper 001's names).
DOF_NAMES = ("surge", "sway", "heave", "roll", "pitch", "yaw")
_UNITS6 = "m (surge, sway, heave); rad (roll, pitch, yaw)"


# ---------------------------------------------------------------------------------------
# Exact Fourier integrals of piecewise-linear functions (Filon-type)
# ---------------------------------------------------------------------------------------
def filon_cos(x: ArrayLike, f: ArrayLike, y: ArrayLike) -> Array:
    """``int_{x_0}^{x_N} f(x) cos(y x) dx`` for ``f`` piecewise linear between samples.

    Exact for the interpolant, for any ``y`` (no aliasing).

    Parameters
    ----------
    x : array_like, shape (N,)
        Increasing abscissae.
    f : array_like, shape (N, ...)
        Samples.
    y : array_like, shape (M,)
        Transform variable (>= 0).

    Returns
    -------
    ndarray, shape (M, ...)
    """
    return _filon(x, f, y, "cos")


def filon_sin(x: ArrayLike, f: ArrayLike, y: ArrayLike) -> Array:
    """``int_{x_0}^{x_N} f(x) sin(y x) dx`` for ``f`` piecewise linear (exact).

    Parameters
    ----------
    x : array_like, shape (N,)
        Increasing abscissae.
    f : array_like, shape (N, ...)
        Samples.
    y : array_like, shape (M,)
        Transform variable (>= 0).

    Returns
    -------
    ndarray, shape (M, ...)
    """
    return _filon(x, f, y, "sin")


def _filon(x: ArrayLike, f: ArrayLike, y: ArrayLike, kind: str) -> Array:
    x = np.asarray(x, dtype=float)
    f = np.asarray(f, dtype=float)
    y = np.atleast_1d(np.asarray(y, dtype=float))
    tail_shape = f.shape[1:]
    F = f.reshape(f.shape[0], -1)
    dx = np.diff(x)
    s = np.diff(F, axis=0) / dx[:, None]  # slopes, (N-1, P)
    out = np.empty((y.size, F.shape[1]))
    zero = y == 0.0
    if np.any(zero):
        out[zero] = np.sum(0.5 * (F[1:] + F[:-1]) * dx[:, None], axis=0) if kind == "cos" else 0
    yy = y[~zero]
    if yy.size:
        mid = 0.5 * (x[1:] + x[:-1])
        half = np.sin(np.outer(yy, 0.5 * dx))  # (M, N-1)
        if kind == "cos":
            # [f sin(yx)/y] + sum s (cos(y x_{j+1}) - cos(y x_j)) / y^2
            bnd = (np.outer(np.sin(yy * x[-1]), F[-1]) - np.outer(np.sin(yy * x[0]), F[0]))
            dtrig = -2.0 * np.sin(np.outer(yy, mid)) * half
            out[~zero] = bnd / yy[:, None] + (dtrig @ s) / (yy**2)[:, None]
        else:
            # [-f cos(yx)/y] + sum s (sin(y x_{j+1}) - sin(y x_j)) / y^2
            bnd = -(np.outer(np.cos(yy * x[-1]), F[-1]) - np.outer(np.cos(yy * x[0]), F[0]))
            dtrig = 2.0 * np.cos(np.outer(yy, mid)) * half
            out[~zero] = bnd / yy[:, None] + (dtrig @ s) / (yy**2)[:, None]
    return out.reshape((y.size,) + tail_shape)


# ---------------------------------------------------------------------------------------
# Retardation kernel and the Ogilvie relations
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True)
class RetardationKernel:
    """Sampled retardation (memory) kernel ``K(t_k)``, ``t_k = k dt``, ``0 <= t_k <= T``.

    Attributes
    ----------
    t : ndarray, shape (N,)
        Times [s].
    K : ndarray, shape (N, 6, 6)
        Kernel [SI: kg/s^2 for translation pairs, ...].
    omega_max : float
        Last database frequency [rad/s] (start of the tail).
    tail : str
        ``"inverse_square"``, ``"fit"`` or ``"none"`` (the one used).
    """

    t: Array
    K: Array
    omega_max: float
    tail: str

    @property
    def dt(self) -> float:
        """Sample step [s]."""
        return float(self.t[1] - self.t[0])


def _damping_grid(db: HydroDatabase) -> tuple[Array, Array]:
    w, B = db.omega, db.damping
    if w[0] > 0.0:
        w = np.concatenate([[0.0], w])
        B = np.concatenate([np.zeros((1, 6, 6)), B], axis=0)
    return w, B


def _tail_integrals(a: float, t: Array, n_max: int = 4) -> dict[int, Array]:
    """``I_n(t) = int_a^inf w^-n cos(w t) dw`` for ``n = 2..n_max`` (closed form).

    Recursion by parts from ``I_1 = -Ci(a t)``, ``S_1 = pi/2 - Si(a t)``:
    ``I_n = a^(1-n) cos(a t)/(n-1) - t S_(n-1)/(n-1)``,
    ``S_n = a^(1-n) sin(a t)/(n-1) + t I_(n-1)/(n-1)``; at ``t = 0``,
    ``I_n = a^(1-n)/(n-1)``.
    """
    t = np.asarray(t, dtype=float)
    pos = t > 0
    tp = t[pos]
    si, ci = sici(a * tp)
    In, Sn = -ci, 0.5 * np.pi - si
    out: dict[int, Array] = {}
    for n in range(2, n_max + 1):
        In, Sn = (
            (a ** (1 - n) * np.cos(a * tp) - tp * Sn) / (n - 1),
            (a ** (1 - n) * np.sin(a * tp) + tp * In) / (n - 1),
        )
        full = np.empty_like(t)
        full[pos] = In
        full[~pos] = a ** (1 - n) / (n - 1)
        out[n] = full
    return out


def _tail_kernels(wN: float, t: Array) -> tuple[Array, Array]:
    """Kernels of the unit tails ``(wN/w)^2`` and ``(wN/w)^2 - (wN/w)^4`` beyond ``wN``."""
    I = _tail_integrals(wN, t, 4)
    k2 = (2.0 / np.pi) * wN**2 * I[2]
    k4 = (2.0 / np.pi) * wN**4 * I[4]
    return k2, k2 - k4


def retardation_kernel(
    db: HydroDatabase, dt: float, memory_time: float = 60.0, tail: str = "auto"
) -> RetardationKernel:
    """Retardation kernel ``K(t) = (2/pi) int_0^inf B(w) cos(w t) dw`` (module docstring).

    Parameters
    ----------
    db : HydroDatabase
    dt : float
        Sample step [s] (use the simulation step).
    memory_time : float
        Truncation time ``T`` [s]; ``K = 0`` beyond.
    tail : {"auto", "inverse_square", "fit", "none"}
        High-frequency continuation of ``B`` beyond the last database frequency ``w_N``.
        ``"auto"`` (default): ``"fit"`` if the database has ``A_inf``, else
        ``"inverse_square"``. ``"inverse_square"``: ``B(w_N) (w_N/w)^2``; ``"fit"``:
        ``B(w_N) u^2 + d (u^2 - u^4)``, ``u = w_N/w`` (continuous at ``w_N``, decaying
        as ``w^-2``), with ``d`` per matrix entry chosen by least squares so that the
        Ogilvie relation reproduces the database's ``A(w) - A_inf`` (needs ``A_inf``;
        on the diagonal ``d >= -B(w_N)`` so that the tail stays >= 0) -- for databases
        whose damping has not decayed at ``w_N``; ``"none"``: truncation at ``w_N``.

    Returns
    -------
    RetardationKernel
    """
    if not (dt > 0 and memory_time > dt):
        raise ValueError(f"need 0 < dt < memory_time; got dt={dt!r}, memory_time={memory_time!r}")
    if tail not in ("auto", "inverse_square", "fit", "none"):
        raise ValueError(
            f"tail must be 'auto', 'inverse_square', 'fit' or 'none'; got {tail!r}"
        )
    if tail == "auto":
        tail = "fit" if db.added_mass_inf is not None else "inverse_square"
    w, B = _damping_grid(db)
    n = int(round(memory_time / dt)) + 1
    t = np.arange(n) * dt
    K = (2.0 / np.pi) * filon_cos(w, B, t)
    wN = float(w[-1])
    if tail in ("inverse_square", "fit"):
        k2, k24 = _tail_kernels(wN, t)
        K = K + k2[:, None, None] * B[-1][None]
    if tail == "fit":
        if db.added_mass_inf is None:
            raise ValueError("tail='fit' needs the database's A_inf (omega = inf)")
        wf = db.omega[db.omega > 0]
        # A_rec(w) = A_inf - (1/w) int (K + d k24) sin(w t) dt is linear in d
        r0 = -filon_sin(t, K, wf) / wf[:, None, None]  # (W, 6, 6)
        u = -filon_sin(t, k24, wf) / wf  # (W,)
        target = db.added_mass[db.omega > 0] - db.added_mass_inf[None]
        d = np.einsum("w,wij->ij", u, target - r0) / np.dot(u, u)
        ii = np.arange(6)
        d[ii, ii] = np.maximum(d[ii, ii], -B[-1][ii, ii])
        K = K + k24[:, None, None] * d[None]
    return RetardationKernel(t=t, K=K, omega_max=wN, tail=tail)


def ogilvie(
    kernel: RetardationKernel, omega: ArrayLike, added_mass_inf: ArrayLike
) -> tuple[Array, Array]:
    """``A(w)`` and ``B(w)`` reconstructed from the kernel (Ogilvie 1964).

    Parameters
    ----------
    kernel : RetardationKernel
    omega : array_like, shape (M,)
        Frequencies [rad/s], > 0.
    added_mass_inf : array_like, shape (6, 6)

    Returns
    -------
    A, B : ndarray, shape (M, 6, 6)
    """
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    if np.any(w <= 0):
        raise ValueError(f"omega must be > 0 rad/s; got min {w.min()!r}")
    Bc = filon_cos(kernel.t, kernel.K, w)
    As = filon_sin(kernel.t, kernel.K, w)
    return np.asarray(added_mass_inf)[None] - As / w[:, None, None], Bc


def estimate_added_mass_inf(db: HydroDatabase, kernel: RetardationKernel) -> Array:
    """``A_inf`` from the Ogilvie relation when the database lacks it.

    Least-squares (mean over the database's non-zero frequencies) of
    ``A(w) + (1/w) int K(t) sin(w t) dt``.

    Parameters
    ----------
    db : HydroDatabase
    kernel : RetardationKernel
        Built without the fitted tail (that one needs ``A_inf``).

    Returns
    -------
    ndarray, shape (6, 6)
    """
    w = db.omega[db.omega > 0]
    A_rec0, _ = ogilvie(kernel, w, np.zeros((6, 6)))  # = -(1/w) int K sin
    return np.mean(db.added_mass[db.omega > 0] - A_rec0, axis=0)


# ---------------------------------------------------------------------------------------
# The model
# ---------------------------------------------------------------------------------------
def natural_frequency(db: HydroDatabase, dof: int, extra_stiffness: float = 0.0) -> float:
    """Undamped natural frequency ``w_n = sqrt(C_ii / (M_ii + A_ii(w_n)))`` (fixed point).

    Parameters
    ----------
    db : HydroDatabase
    dof : int
        Index 0-5 (2 heave, 3 roll, 4 pitch).
    extra_stiffness : float
        Added to ``C_ii``.

    Returns
    -------
    float
        [rad/s]; raises if ``C_ii <= 0`` or the fixed point leaves the database range.
    """
    c = db.stiffness[dof, dof] + extra_stiffness
    if not c > 0:
        raise ValueError(f"dof {DOF_NAMES[dof]}: stiffness C_ii = {c!r} must be > 0")
    spl = CubicSpline(db.omega, db.added_mass[:, dof, dof])
    m = db.mass_matrix[dof, dof]
    a_ref = db.added_mass_inf[dof, dof] if db.added_mass_inf is not None else spl(db.omega[-1])
    wn = np.sqrt(c / (m + a_ref))
    for _ in range(200):
        if not (db.omega[0] <= wn <= db.omega[-1]):
            raise ValueError(
                f"natural frequency of {DOF_NAMES[dof]} ({wn:.4g} rad/s) is outside the "
                f"database range [{db.omega[0]:.4g}, {db.omega[-1]:.4g}]"
            )
        new = float(np.sqrt(c / (m + spl(wn))))
        if abs(new - wn) < 1e-13 * wn:
            return new
        wn = new
    return float(wn)


@dataclass(frozen=True)
class CumminsModel:
    """Frozen parameters of the Cummins equation (Z-up frame, about ``rotation_center``).

    Attributes
    ----------
    mass_rigid, added_mass_inf, damping_linear, stiffness : ndarray, shape (6, 6)
        ``M``, ``A_inf``, viscous/external ``B_v``, ``C`` (hydrostatics + external).
    damping_quadratic : ndarray, shape (6,)
        Coefficients ``b_q`` of ``b_q |x'| x'`` per dof (roll only by default).
    kernel : RetardationKernel
    db : HydroDatabase
        For the excitation transfer functions.
    info : dict
        What was chosen (roll damping ratio, natural frequencies, A_inf source, ...).
    """

    mass_rigid: Array
    added_mass_inf: Array
    damping_linear: Array
    damping_quadratic: Array
    stiffness: Array
    kernel: RetardationKernel
    db: HydroDatabase
    info: dict = field(default_factory=dict)

    @property
    def dt(self) -> float:
        """Time step [s] (that of the kernel)."""
        return self.kernel.dt


def build_cummins_model(
    db: HydroDatabase,
    dt: float = 0.05,
    memory_time: float = 60.0,
    *,
    tail: str = "auto",
    roll_damping_ratio: float = 0.0,
    roll_quadratic_damping: float = 0.0,
    damping_ext: ArrayLike | None = None,
    stiffness_ext: ArrayLike | None = None,
) -> CumminsModel:
    """Assemble the Cummins model from a hydrodynamic database.

    Parameters
    ----------
    db : HydroDatabase
    dt : float
        Time step [s] of the kernel and of :func:`simulate`.
    memory_time : float
        Kernel truncation [s].
    tail : {"auto", "inverse_square", "fit", "none"}
        High-frequency continuation of ``B`` (:func:`retardation_kernel`).
    roll_damping_ratio : float
        Linear viscous roll damping as a fraction of critical at the roll natural
        frequency (declared model; default 0).
    roll_quadratic_damping : float
        ``b_q`` [N m s^2] of ``b_q |p| p`` in roll (default 0).
    damping_ext, stiffness_ext : array_like, shape (6, 6), optional
        Further linear damping / stiffness (e.g. moorings, the paper's ``c``).

    Returns
    -------
    CumminsModel
    """
    if roll_damping_ratio < 0 or roll_quadratic_damping < 0:
        raise ValueError(
            f"roll damping must be >= 0; got roll_damping_ratio={roll_damping_ratio!r}, "
            f"roll_quadratic_damping={roll_quadratic_damping!r}"
        )
    kernel = retardation_kernel(db, dt, memory_time, tail)
    info: dict = {"tail": kernel.tail, "memory_time_s": float(memory_time), "dt_s": float(dt)}
    if db.added_mass_inf is not None:
        A_inf = np.asarray(db.added_mass_inf, dtype=float)
        info["added_mass_inf_source"] = "database (omega = inf)"
    else:
        A_inf = estimate_added_mass_inf(db, kernel)
        info["added_mass_inf_source"] = "Ogilvie relation (least squares over the database)"
    Bv = np.zeros((6, 6)) if damping_ext is None else np.array(damping_ext, dtype=float)
    C = db.stiffness + (np.zeros((6, 6)) if stiffness_ext is None else np.asarray(stiffness_ext))
    if roll_damping_ratio > 0:
        wn = natural_frequency(db, 3, extra_stiffness=C[3, 3] - db.stiffness[3, 3])
        a44 = float(CubicSpline(db.omega, db.added_mass[:, 3, 3])(wn))
        b44 = 2.0 * roll_damping_ratio * np.sqrt((db.mass_matrix[3, 3] + a44) * C[3, 3])
        Bv[3, 3] += b44
        info.update(roll_natural_frequency=wn, roll_damping_ratio=roll_damping_ratio,
                    roll_linear_damping_Nms=b44)
    bq = np.zeros(6)
    bq[3] = roll_quadratic_damping
    return CumminsModel(
        mass_rigid=np.asarray(db.mass_matrix, dtype=float),
        added_mass_inf=A_inf,
        damping_linear=Bv,
        damping_quadratic=bq,
        stiffness=C,
        kernel=kernel,
        db=db,
        info=info,
    )


def excitation_force(
    model: CumminsModel, sea: WaveComponents, t: ArrayLike, *, energy_warn: float = 0.01,
    should_stop: Callable[[], bool] | None = None,
) -> Array:
    """Wave excitation force time series ``F(t)`` [N, N m], shape (T, 6).

    Parameters
    ----------
    model : CumminsModel
    sea : WaveComponents
        Heading must be one of the database's and depth equal to the database's.
    t : array_like, shape (T,)
    energy_warn : float
        Warn when more than this fraction of the sea's variance lies outside the
        database's frequency range (its excitation is set to zero).
    should_stop : callable, optional
        Polled between blocks of samples (module docstring, "Stop requests").

    Returns
    -------
    ndarray, shape (T, 6)

    Raises
    ------
    SimulationStopped
        When ``should_stop()`` turned True (``partial`` None).
    """
    db = model.db
    same = (np.isinf(sea.depth) and np.isinf(db.water_depth)) or np.isclose(
        sea.depth, db.water_depth, rtol=1e-9
    )
    if not same:
        raise ValueError(
            f"sea.depth = {sea.depth!r} m differs from the database water_depth = "
            f"{db.water_depth!r} m"
        )
    X = db.excitation_at(sea.omega, sea.heading)
    we = db.excitation_omega
    out = (sea.omega < we[0]) | (sea.omega > we[-1])
    frac = float(np.sum(sea.amplitude[out] ** 2) / max(np.sum(sea.amplitude**2), 1e-300))
    if frac > energy_warn:
        warnings.warn(
            f"{100 * frac:.2f} % of the sea's variance lies outside the database range "
            f"[{we[0]:.3g}, {we[-1]:.3g}] rad/s and gets no excitation",
            stacklevel=2,
        )
    return _blocks(lambda tb: sea.response(X, tb), np.atleast_1d(np.asarray(t, float)),
                   should_stop)


def _blocks(fn: Callable[[Array], Array], t: Array,
            should_stop: Callable[[], bool] | None) -> Array:
    """``fn(t)`` by blocks of ``fn``'s own time chunks, polling ``should_stop`` between."""
    if should_stop is None:
        return fn(t)
    parts = []
    for i0 in range(0, t.size, _SEA_BLOCK):
        if should_stop():
            raise SimulationStopped(float("nan"), None)
        parts.append(fn(t[i0:i0 + _SEA_BLOCK]))
    return np.concatenate(parts, axis=0)


def simulate(
    model: CumminsModel,
    duration: float,
    sea: WaveComponents | None = None,
    *,
    x0: ArrayLike | None = None,
    v0: ArrayLike | None = None,
    ramp_time: float = 0.0,
    external_force: ArrayLike | None = None,
    force_feedback: Callable[[float, Array, Array], ArrayLike] | None = None,
    quad_iterations: int = 4,
    should_stop: Callable[[], bool] | None = None,
) -> xr.Dataset:
    """Integrate the Cummins equation (Newmark average acceleration, module docstring).

    Parameters
    ----------
    model : CumminsModel
    duration : float
        Simulated time [s]; samples ``t = 0, dt, ..., duration``.
    sea : WaveComponents, optional
        Incident sea (None: free motion).
    x0, v0 : array_like, shape (6,), optional
        Initial displacement / velocity (Z-up frame, about ``rotation_center``); the
        body is taken to be at rest before ``t = 0`` (empty memory).
    ramp_time : float
        Length [s] of the cosine ramp ``(1 - cos(pi t / T_r)) / 2`` applied to the wave
        excitation (0: none).
    external_force : array_like, shape (T, 6), optional
        Additional force at the sample times (e.g. a reaction from equipment on board).
    force_feedback : callable, optional
        State-dependent external force ``f(t_next, x_pred, v_pred) -> (6,)`` [N, N m] in
        the Z-up frame about ``rotation_center`` (e.g. a station-keeping controller,
        :func:`seamanip.ship.station_keeping.station_keeping_force`, or the reaction of a
        cable). It is evaluated once per step at the Newmark predictors
        ``x_pred = x_i + dt v_i + dt^2/4 a_i``, ``v_pred = v_i + dt/2 a_i`` of step
        ``i -> i+1`` and added to the force at ``t_{i+1}``: explicit in the fed-back
        force (stable while its stiffness and damping are small against the ship's
        inertia over a step, ``w_n dt << 1``; a linear feedback can instead be made
        implicit by passing it as ``stiffness_ext`` / ``damping_ext`` to
        :func:`build_cummins_model`). ``None`` (default): the step is unchanged,
        bit for bit. The force applied at each sample is returned as ``feedback_force``.
    quad_iterations : int
        Fixed-point iterations per step for the quadratic damping.
    should_stop : callable, optional
        A run's Ctrl-C flag, polled while the excitation is computed and every
        :data:`STOP_POLL_STEPS` steps (module docstring, "Stop requests"); once it
        returns True the integration ends.

    Returns
    -------
    xarray.Dataset
        ``position``, ``velocity``, ``acceleration`` (time, dof), ``excitation_force``
        (time, dof), ``wave_elevation`` (time; at the database origin) with units attrs;
        with ``force_feedback`` also ``feedback_force`` (time, dof).

    Raises
    ------
    SimulationStopped
        When ``should_stop()`` turned True, with the samples computed so far.
    """
    dt = model.dt
    if not duration > dt:
        raise ValueError(f"duration must exceed dt = {dt!r} s; got {duration!r}")
    n = int(round(duration / dt)) + 1
    t = np.arange(n) * dt
    F = np.zeros((n, 6))
    eta = np.zeros(n)
    if sea is not None:
        F = excitation_force(model, sea, t, should_stop=should_stop)
        eta = _blocks(sea.elevation, t, should_stop)
        if ramp_time > 0:
            r = np.where(t < ramp_time, 0.5 * (1.0 - np.cos(np.pi * t / ramp_time)), 1.0)
            F = F * r[:, None]
    if external_force is not None:
        Fe = np.asarray(external_force, dtype=float)
        if Fe.shape != (n, 6):
            raise ValueError(f"external_force must have shape {(n, 6)}; got {Fe.shape}")
        F = F + Fe
    Mt = model.mass_rigid + model.added_mass_inf
    K = model.kernel.K
    nk = K.shape[0]
    Dp = model.damping_linear + 0.5 * dt * K[0]
    C = model.stiffness
    S = Mt + 0.5 * dt * Dp + 0.25 * dt * dt * C
    S_inv = np.linalg.inv(S)
    bq = model.damping_quadratic
    has_q = bool(np.any(bq != 0))
    Kr = K[1:][::-1]  # Kr[-m:] = K_m, ..., K_1
    X = np.zeros((n, 6))
    V = np.zeros((n, 6))
    Acc = np.zeros((n, 6))
    X[0] = 0.0 if x0 is None else np.asarray(x0, dtype=float)
    V[0] = 0.0 if v0 is None else np.asarray(v0, dtype=float)
    Acc[0] = np.linalg.solve(
        Mt, F[0] - model.damping_linear @ V[0] - C @ X[0] - bq * np.abs(V[0]) * V[0]
    )
    Vw = V.copy()  # velocity history with trapezoidal weights (first sample halved)
    Vw[0] *= 0.5
    Ffb = None
    if force_feedback is not None:
        Ffb = np.zeros((n, 6))
        Ffb[0] = _feedback(force_feedback, t[0], X[0], V[0])
        Acc[0] = np.linalg.solve(
            Mt, F[0] + Ffb[0] - model.damping_linear @ V[0] - C @ X[0]
            - bq * np.abs(V[0]) * V[0]
        )
    for i in range(n - 1):
        if should_stop is not None and i % STOP_POLL_STEPS == 0 and should_stop():
            k = i + 1  # samples 0 .. i are complete
            part = _dataset(model, t[:k], X[:k], V[:k], Acc[:k], F[:k], eta[:k], sea,
                            ramp_time)
            if Ffb is not None:
                part["feedback_force"] = (("time", "dof"), Ffb[:k], _FEEDBACK_ATTRS)
            raise SimulationStopped(float(t[i]), part)
        m = min(i + 1, nk - 1)
        hist = dt * np.tensordot(Kr[nk - 1 - m :], Vw[i + 1 - m : i + 1], axes=([0, 2], [0, 1]))
        vs = V[i] + 0.5 * dt * Acc[i]
        xs = X[i] + dt * V[i] + 0.25 * dt * dt * Acc[i]
        rhs = F[i + 1] - Dp @ vs - C @ xs - hist
        if Ffb is not None:
            Ffb[i + 1] = _feedback(force_feedback, t[i + 1], xs, vs)
            rhs = rhs + Ffb[i + 1]
        a = S_inv @ rhs
        if has_q:
            for _ in range(quad_iterations):
                v_new = vs + 0.5 * dt * a
                a = S_inv @ (rhs - bq * np.abs(v_new) * v_new)
        Acc[i + 1] = a
        V[i + 1] = vs + 0.5 * dt * a
        X[i + 1] = xs + 0.25 * dt * dt * a
        Vw[i + 1] = V[i + 1]
    ds = _dataset(model, t, X, V, Acc, F, eta, sea, ramp_time)
    if Ffb is not None:
        ds["feedback_force"] = (("time", "dof"), Ffb, _FEEDBACK_ATTRS)
    return ds


_FEEDBACK_ATTRS = {"units": "N (surge-heave); N m (roll-yaw)",
                   "long_name": "state-dependent external force (force_feedback)"}


def _feedback(fn: Callable[[float, Array, Array], ArrayLike], t: float, x: Array,
              v: Array) -> Array:
    f = np.asarray(fn(float(t), x.copy(), v.copy()), dtype=float)
    if f.shape != (6,) or not np.all(np.isfinite(f)):
        raise ValueError(f"force_feedback must return 6 finite values [N, N m]; got shape "
                         f"{f.shape} at t = {t!r} s")
    return f


def _dataset(model, t, X, V, A, F, eta, sea, ramp_time) -> xr.Dataset:  # noqa: ANN001
    coords = {"time": ("time", t, {"units": "s"}), "dof": ("dof", list(DOF_NAMES))}
    ds = xr.Dataset(
        {
            "position": (("time", "dof"), X, {"units": _UNITS6,
                                              "long_name": "6-DoF displacement"}),
            "velocity": (("time", "dof"), V, {"units": "m/s; rad/s"}),
            "acceleration": (("time", "dof"), A, {"units": "m/s^2; rad/s^2"}),
            "excitation_force": (("time", "dof"), F, {"units": "N (surge-heave); N m (roll-yaw)"}),
            "wave_elevation": ("time", eta, {"units": "m",
                                             "long_name": "wave elevation at x = y = 0"}),
        },
        coords=coords,
    )
    ds.attrs.update(
        frame="Z-up (Capytaine / paper 001): x forward, y to port, z up; "
        "rotations small (linear), about rotation_center",
        rotation_center=list(map(float, model.db.rotation_center)),
        equation="Cummins (paper 001 eq. 24), direct convolution, Newmark average acceleration",
        wave_heading_rad=float(sea.heading) if sea is not None else float("nan"),
        water_depth_m=float(model.db.water_depth),
        ramp_time_s=float(ramp_time),
        **{k: (float(v) if isinstance(v, (int, float, np.floating)) else str(v))
           for k, v in model.info.items()},
    )
    return ds


# ---------------------------------------------------------------------------------------
# Outputs: motion of any point, NED/FRD conversion
# ---------------------------------------------------------------------------------------
def point_motion(ds: xr.Dataset, point: ArrayLike) -> xr.Dataset:
    """Position, velocity and acceleration of a point fixed on the ship (Z-up frame).

    Linearised rigid-body kinematics, consistent with the linear motions:
    ``p(t) = p0 + xi(t) + theta(t) x r``, ``r = p0 - rotation_center``, and likewise for
    the derivatives.

    Parameters
    ----------
    ds : xarray.Dataset
        Output of :func:`simulate`.
    point : array_like, shape (3,)
        Point on the ship in the database frame at rest [m].

    Returns
    -------
    xarray.Dataset
        ``position``, ``velocity``, ``acceleration`` (time, axis) in the Z-up frame.
    """
    p0 = np.asarray(point, dtype=float).reshape(3)
    r = p0 - np.asarray(ds.attrs["rotation_center"], dtype=float)
    out = {}
    for name, unit in (("position", "m"), ("velocity", "m/s"), ("acceleration", "m/s^2")):
        q = ds[name].values
        v = q[:, :3] + np.cross(q[:, 3:], r)
        if name == "position":
            v = v + p0
        out[name] = (("time", "axis"), v, {"units": unit, "frame": "Z-up"})
    return xr.Dataset(out, coords={"time": ds["time"], "axis": ["x", "y", "z"]},
                      attrs={"point_zup_m": p0.tolist()})


def to_ned_frd(ds: xr.Dataset) -> xr.Dataset:
    """The 6-DoF outputs of :func:`simulate` in the internal NED world / FRD body convention.

    Translations and angular rates through :func:`seamanip.frames.zup_to_frd_vec`
    (``x, -y, -z``), angles through :func:`seamanip.frames.zup_to_frd_rpy` (roll kept,
    pitch and yaw negated). The NED x axis is the Z-up x axis (the ship's heading at rest).

    Parameters
    ----------
    ds : xarray.Dataset
        Output of :func:`simulate` (Z-up, y-to-port frames).

    Returns
    -------
    xarray.Dataset
        A copy with ``position``, ``velocity``, ``acceleration``, ``excitation_force`` in
        NED/FRD and ``wave_elevation`` replaced by ``wave_elevation_down``.
    """
    out = ds.copy()
    for name in ("position", "velocity", "acceleration", "excitation_force"):
        q = ds[name].values
        lin = zup_to_frd_vec(q[:, :3])
        ang = zup_to_frd_rpy(q[:, 3:]) if name == "position" else zup_to_frd_vec(q[:, 3:])
        out[name] = (("time", "dof"), np.concatenate([lin, ang], axis=1), ds[name].attrs)
    out["wave_elevation_down"] = -ds["wave_elevation"]
    out["wave_elevation_down"].attrs = {"units": "m", "long_name": "free surface z (NED, down)"}
    out = out.drop_vars("wave_elevation")
    out.attrs["frame"] = "NED world / FRD body (seamanip internal), about rotation_center"
    return out


def kernel_check(
    model: CumminsModel, band: tuple[float, float] = (0.2, 2.5)
) -> dict[str, dict[str, float]]:
    """Ogilvie check of a model's kernel against its database, per dof.

    Parameters
    ----------
    model : CumminsModel
    band : (float, float)
        Frequency band [rad/s] (database nodes inside it are used).

    Returns
    -------
    dict
        ``{dof: {"A": err_A, "B": err_B}}``: max over the band of ``|A_rec - A|`` and
        ``|B_rec - B|`` of the diagonal entry, relative to the entry's max in the band.
    """
    db = model.db
    sel = (db.omega >= band[0]) & (db.omega <= band[1]) & (db.omega > 0)
    if not np.any(sel):
        raise ValueError(f"band {band!r} contains no database frequency")
    A, B = ogilvie(model.kernel, db.omega[sel], model.added_mass_inf)
    out = {}
    for i, name in enumerate(DOF_NAMES):
        a_ref, b_ref = db.added_mass[sel, i, i], db.damping[sel, i, i]
        out[name] = {
            "A": float(np.max(np.abs(A[:, i, i] - a_ref)) / max(np.max(np.abs(a_ref)), 1e-300)),
            "B": float(np.max(np.abs(B[:, i, i] - b_ref)) / max(np.max(np.abs(b_ref)), 1e-300)),
        }
    return out
