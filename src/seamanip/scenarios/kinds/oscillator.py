"""Scenario kind ``oscillator``: a damped mass-spring-damper with its exact solution.

    m x'' + c x' + k x = F(t),   c = 2 zeta sqrt(k m)

with no forcing, a harmonic force ``F0 cos(w t + phi)``, or a random force made of ``n``
harmonics with seeded random phases over a frequency band (the random-phase model used for
irregular seas, so a sweep over ``forcing.seed`` gives independent realisations for
extreme-value statistics). The system is linear, so the exact solution is the sum of the
steady-state response to each harmonic and the free response matching the initial
conditions (under-, critically and over-damped cases; e.g. Rao, *Mechanical Vibrations*,
6th ed., 2017, Sec. 2.6 and 3.3). The run integrates the ODE numerically (RK4 at fixed step
or an adaptive scipy method, :mod:`seamanip.sim.integrate`) and reports the numerical
solution beside the exact one and their difference: this kind validates the integrators and
the whole scenario pipeline (files, CLI, checkpoints, sweeps) and is the reference case for
tests and benchmarks. It is not one of the papers' systems.

Not a simplification of anything: the model is exactly this ODE. The one numerical choice:
for ``|zeta - 1| < 1e-7`` the critically damped formula is used (its error there is
O(|zeta - 1|) relative, below the integrators' own error).
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

import numpy as np
from pydantic import model_validator

from seamanip.scenarios.base import RunContext, RunResult, ScenarioModel
from seamanip.scenarios.catalogue import catalogue_ref, register
from seamanip.scenarios.schema import (
    DampingRatio,
    Duration,
    FiniteFloat,
    NonNegativeFloat,
    PositiveFloat,
    PositiveInt,
    RelativeTolerance,
    Seed,
    TimeStep,
    check_step_within_duration,
    param,
    scenario_error,
)
from seamanip.scenarios.vocabulary import Outputs as _Outputs
from seamanip.scenarios.vocabulary import Renamed
from seamanip.sim.results import time_series_dataset

_TWO_PI = 2.0 * math.pi


#: keys of earlier versions (:mod:`seamanip.scenarios.vocabulary`); the specific keys of the
#: old [integration] table first, then the table itself
RENAMED = {
    "integration.dt_s": Renamed("simulation.step_s"),
    "integration.output_every": Renamed("outputs.dt_s", "output_every x simulation.step_s"),
    "integration": Renamed("simulation"),
}


class System(ScenarioModel):
    """Mass, stiffness and damping ratio."""

    mass_kg: PositiveFloat = param(1.0, unit="kg", description="moving mass m")
    stiffness_N_m: PositiveFloat = param(
        _TWO_PI**2, unit="N m-1", description="spring stiffness k (default: 1 Hz with 1 kg)"
    )
    damping_ratio: DampingRatio = param(
        0.05, unit="1", description="zeta = c / (2 sqrt(k m)); 1 = critical, > 1 overdamped"
    )

    @property
    def omega_n(self) -> float:
        """Undamped natural frequency [rad/s]."""
        return math.sqrt(self.stiffness_N_m / self.mass_kg)

    @property
    def damping_N_s_m(self) -> float:
        """Viscous damping coefficient c [N s/m]."""
        return 2.0 * self.damping_ratio * math.sqrt(self.stiffness_N_m * self.mass_kg)


for _name, _zeta, _desc in [
    ("lightly_damped_1Hz", 0.02, "1 kg, 1 Hz, zeta = 0.02 (resonant, slow decay)"),
    ("critically_damped_1Hz", 1.0, "1 kg, 1 Hz, zeta = 1 (critical damping)"),
    ("overdamped_1Hz", 2.5, "1 kg, 1 Hz, zeta = 2.5 (overdamped: stiff for explicit RK4)"),
]:
    register(
        "oscillators",
        _name,
        {"mass_kg": 1.0, "stiffness_N_m": _TWO_PI**2, "damping_ratio": _zeta},
        _desc,
    )


class Initial(ScenarioModel):
    """Initial conditions."""

    x0_m: FiniteFloat = param(0.1, unit="m", description="initial displacement")
    v0_m_s: FiniteFloat = param(0.0, unit="m s-1", description="initial velocity")


class Forcing(ScenarioModel):
    """External force on the mass."""

    type: Literal["none", "harmonic", "random"] = param(
        "none",
        description="none | harmonic (F0 cos(w t + phi)) | random (n random-phase harmonics)",
    )
    amplitude_N: NonNegativeFloat = param(
        1.0, unit="N", description="harmonic: amplitude F0; random: standard deviation of F"
    )
    frequency_rad_s: PositiveFloat = param(
        _TWO_PI, unit="rad s-1", description="harmonic: forcing frequency w"
    )
    phase_rad: FiniteFloat = param(0.0, unit="rad", description="harmonic: phase phi")
    band_rad_s: tuple[PositiveFloat, PositiveFloat] = param(
        (3.0, 9.0), unit="rad s-1", description="random: [lowest, highest] frequency"
    )
    n_components: PositiveInt = param(
        64, unit="1", description="random: number of harmonics (equally spaced in the band)"
    )
    seed: Seed = param(0, unit="1", description="random: seed of the phases (numpy default_rng)")

    @model_validator(mode="after")
    def _band(self) -> Forcing:
        lo, hi = self.band_rad_s
        if not lo < hi:
            raise scenario_error(
                "band is empty", "[low, high] with 0 < low < high", "band_rad_s", [lo, hi]
            )
        return self

    def components(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return amplitudes [N], frequencies [rad/s] and phases [rad] of the harmonics.

        Returns
        -------
        amplitude, omega, phase : ndarray, shape (m,)
            ``F(t) = sum a_i cos(w_i t + phi_i)``; ``m = 0`` for no forcing, 1 for harmonic,
            ``n_components`` for random (midpoint frequencies of the band, seeded phases).
        """
        if self.type == "none":
            return np.zeros(0), np.zeros(0), np.zeros(0)
        if self.type == "harmonic":
            return (
                np.array([self.amplitude_N]),
                np.array([self.frequency_rad_s]),
                np.array([self.phase_rad]),
            )
        n = self.n_components
        lo, hi = self.band_rad_s
        dw = (hi - lo) / n
        w = lo + dw * (np.arange(n) + 0.5)  # midpoints: no component repeats exactly
        a = np.full(n, self.amplitude_N * math.sqrt(2.0 / n))  # var(F) = amplitude_N**2
        phi = np.random.default_rng(self.seed).uniform(0.0, _TWO_PI, n)
        return a, w, phi


#: Real-axis stability radius of scipy's explicit adaptive methods (a step needs |lambda| h
#: below it): where ``|R(-x)| = 1`` for the stability function ``R(z) = 1 + z b^T (I -
#: z A)^-1 1`` of scipy's own tableaux (``RK45.A, .B``; ``DOP853.A, .B``): 3.31 and 6.39.
_EXPLICIT_ADAPTIVE = {"rk45": 3.31, "dop853": 6.39}

#: Steps an explicit method may need before a stiff system is refused (each costs 7-12
#: evaluations of the python right-hand side: about 10 s; Radau takes few steps there).
_MAX_EXPLICIT_STEPS = 1e5


class Simulation(ScenarioModel):
    """Numerical integration."""

    duration_s: Duration = param(10.0, unit="s", description="simulated time")
    method: Literal["rk4", "dop853", "rk45", "radau"] = param(
        "rk4", description="rk4 (fixed step) or an adaptive scipy method"
    )
    step_s: TimeStep = param(1e-3, unit="s", description="rk4 step (adaptive methods: the "
                             "default output interval)")
    rtol: RelativeTolerance = param(1e-9, unit="1",
                                   description="adaptive methods: relative tol.")
    atol: PositiveFloat = param(1e-12, unit="m", description="adaptive methods: absolute tol.")


class Outputs(_Outputs):
    """What a run writes, and how often."""

    dt_s: TimeStep | None = param(None, unit="s", description="output sample interval "
                                  "(rk4: a multiple of simulation.step_s; default: the step)")


class Config(ScenarioModel):
    """Damped mass-spring-damper with exact solution (pipeline and integrator check)."""

    kind: Literal["oscillator"] = "oscillator"
    system: Annotated[System, catalogue_ref("oscillators")] = param(
        System(), description="mass, stiffness, damping (or a catalogue name)"
    )
    initial: Initial = Initial()
    forcing: Forcing = Forcing()
    simulation: Simulation = Simulation()
    outputs: Outputs = Outputs()

    @model_validator(mode="after")
    def _stable_step(self) -> Config:
        it, s = self.simulation, self.system
        # the run is round(duration_s / step_s) steps: a duration that is not a whole number
        # of steps would silently simulate another one
        check_step_within_duration(it, "step_s", require_multiple=True, prefix="simulation.")
        n = it.duration_s / it.step_s
        if n > 5e7:
            raise scenario_error(
                f"{n:.3g} steps is too many", "duration_s / step_s <= 5e7",
                "simulation.step_s", it.step_s,
            )
        out = self.outputs.dt_s
        if out is not None and it.method == "rk4":
            k = out / it.step_s
            if abs(k - round(k)) > 1e-9 * max(k, 1.0) or round(k) < 1:
                raise scenario_error("output interval not a multiple of the rk4 step",
                                     f"a multiple of simulation.step_s = {it.step_s:g}",
                                     "outputs.dt_s", out)
        # fastest eigenvalue of the homogeneous system
        z = s.damping_ratio
        lam = s.omega_n * (z + math.sqrt(z * z - 1.0) if z > 1.0 else 1.0)
        x_scale = max(abs(self.initial.x0_m), abs(self.initial.v0_m_s) / s.omega_n,
                      self.forcing.amplitude_N / s.stiffness_N_m if self.forcing.type != "none"
                      else 0.0)
        if it.method != "rk4" and x_scale > 0 and it.atol > 1e-3 * x_scale:
            raise scenario_error(
                f"absolute tolerance {it.atol:g} m is more than 0.1 % of the motion's scale "
                f"({x_scale:.3g} m: initial displacement, velocity / omega_n, static "
                "deflection under the forcing)",
                f"atol <= {1e-3 * x_scale:.3g} m", "simulation.atol", it.atol)
        if it.method in _EXPLICIT_ADAPTIVE:
            # an explicit method's step is bounded by |lambda| h < its stability radius
            # whatever the tolerance: count the steps before running them
            n_est = it.duration_s * lam / _EXPLICIT_ADAPTIVE[it.method]
            if n_est > _MAX_EXPLICIT_STEPS:
                raise scenario_error(
                    f"stiff for the explicit method {it.method!r}: at least {n_est:.3g} "
                    f"steps (|lambda| = {lam:.4g} 1/s over {it.duration_s:g} s)",
                    f"method = \"radau\" (implicit), or a system with |lambda| * duration_s "
                    f"<= {_MAX_EXPLICIT_STEPS * _EXPLICIT_ADAPTIVE[it.method]:.3g}",
                    "simulation.method", it.method)
        if it.method == "rk4":
            # fastest eigenvalue of the homogeneous system; RK4's real-axis stability limit is
            # |lambda| dt < 2.785, on the imaginary axis 2.828: require 2.5 (margin).
            z = s.damping_ratio
            lam = s.omega_n * (z + math.sqrt(z * z - 1.0) if z > 1.0 else 1.0)
            w_f = 0.0 if self.forcing.type == "none" else (
                self.forcing.frequency_rad_s if self.forcing.type == "harmonic"
                else self.forcing.band_rad_s[1]
            )
            # resolve the fastest of the system and the forcing with >= 2.5 steps per radian
            need = 2.5 / max(lam, w_f)
            if it.step_s > need:
                raise scenario_error(
                    f"step too large for rk4 (fastest rate {max(lam, w_f):.4g} rad/s)",
                    f"step_s <= {need:.4g} s (2.5 / fastest rate), or an adaptive method",
                    "simulation.step_s", it.step_s,
                )
        return self


def exact_solution(cfg: Config, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Exact displacement and velocity of the oscillator at times ``t``.

    Parameters
    ----------
    cfg : Config
    t : ndarray, shape (n,)
        Times [s] from the start (t = 0 holds the initial conditions).

    Returns
    -------
    x, v : ndarray, shape (n,)
        Displacement [m] and velocity [m/s].
    """
    s = cfg.system
    m, k, c, z, wn = s.mass_kg, s.stiffness_N_m, s.damping_N_s_m, s.damping_ratio, s.omega_n
    a, w, phi = cfg.forcing.components()
    t = np.asarray(t, dtype=float)
    # undamped exact resonance: particular solution a/(2 m w) t sin(w t + phi)
    res = (c == 0.0) & (np.abs(k - m * w**2) <= 1e-12 * k)
    ar, wr, pr = a[res], w[res], phi[res]
    a, w, phi = a[~res], w[~res], phi[~res]
    # steady state of each other harmonic: X cos(w t + phi - delta)
    X = a / np.hypot(k - m * w**2, c * w)
    delta = np.arctan2(c * w, k - m * w**2)
    arg = np.outer(t, w) + (phi - delta)
    # row-wise sums (not matrix products): a row's value must not depend on how many rows
    # there are (BLAS blocking), so a checkpoint's prefix equals the whole run's
    xp = (np.cos(arg) * X).sum(axis=1)
    vp = -(np.sin(arg) * (X * w)).sum(axis=1)
    xh0 = cfg.initial.x0_m - np.sum(X * np.cos(phi - delta))
    vh0 = cfg.initial.v0_m_s + np.sum(X * w * np.sin(phi - delta))
    if ar.size:
        Xr = ar / (2.0 * m * wr)
        argr = np.outer(t, wr) + pr
        xp = xp + (t[:, None] * np.sin(argr) * Xr).sum(axis=1)
        vp = vp + ((np.sin(argr) + t[:, None] * wr * np.cos(argr)) * Xr).sum(axis=1)
        vh0 -= np.sum(Xr * np.sin(pr))
    if abs(z - 1.0) < 1e-7:
        A, B = xh0, vh0 + wn * xh0
        e = np.exp(-wn * t)
        xh = e * (A + B * t)
        vh = e * (B - wn * (A + B * t))
    elif z < 1.0:
        wd = wn * math.sqrt(1.0 - z * z)
        A, B = xh0, (vh0 + z * wn * xh0) / wd
        e = np.exp(-z * wn * t)
        cs, sn = np.cos(wd * t), np.sin(wd * t)
        xh = e * (A * cs + B * sn)
        vh = e * ((B * wd - z * wn * A) * cs - (A * wd + z * wn * B) * sn)
    else:
        r = math.sqrt(z * z - 1.0)
        s1, s2 = -wn * (z - r), -wn * (z + r)
        C1 = (vh0 - s2 * xh0) / (s1 - s2)
        C2 = xh0 - C1
        xh = C1 * np.exp(s1 * t) + C2 * np.exp(s2 * t)
        vh = C1 * s1 * np.exp(s1 * t) + C2 * s2 * np.exp(s2 * t)
    return xh + xp, vh + vp


def force(cfg: Config, t: np.ndarray | float) -> np.ndarray:
    """External force F(t) [N] (vectorised over ``t``).

    Parameters
    ----------
    cfg : Config
        The scenario (its ``forcing`` section).
    t : float or ndarray
        Time(s) [s].

    Returns
    -------
    ndarray or float
        ``F(t)`` [N], shape of ``t``.
    """
    a, w, phi = cfg.forcing.components()
    tt = np.atleast_1d(np.asarray(t, dtype=float))
    f = (np.cos(np.outer(tt, w) + phi) * a).sum(axis=1) if a.size else np.zeros_like(tt)
    return f if np.ndim(t) else f[0]


def _dataset(cfg: Config, t: np.ndarray, y: np.ndarray):
    x_ex, v_ex = exact_solution(cfg, t)
    s = cfg.system
    F = force(cfg, t)
    return time_series_dataset(
        t,
        {
            "x": (y[:, 0], "m", "displacement"),
            "v": (y[:, 1], "m s-1", "velocity"),
            "F": (F, "N", "external force"),
            "x_exact": (x_ex, "m", "displacement, exact solution"),
            "v_exact": (v_ex, "m s-1", "velocity, exact solution"),
            "x_error": (y[:, 0] - x_ex, "m", "displacement error (numerical - exact)"),
            "F_transmitted": (
                s.stiffness_N_m * y[:, 0] + s.damping_N_s_m * y[:, 1],
                "N",
                "force transmitted to the support (spring + damper)",
            ),
        },
    )


def run(cfg: Config, ctx: RunContext) -> RunResult:
    """Integrate the oscillator and compare with the exact solution.

    Parameters
    ----------
    cfg : Config
    ctx : RunContext
        ``quick`` shortens the run to at most 2 s; ``checkpoint`` receives the samples
        computed so far every 2000 samples.

    Returns
    -------
    RunResult
        Dataset with ``x, v, F, x_exact, v_exact, x_error, F_transmitted`` over ``time``;
        summary with peaks, RMS and the error against the exact solution.
    """
    s, it = cfg.system, cfg.simulation
    m, k, c = s.mass_kg, s.stiffness_N_m, s.damping_N_s_m
    a, w, phi = cfg.forcing.components()

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        f = float(np.cos(w * t + phi) @ a) if a.size else 0.0
        return np.array([y[1], (f - c * y[1] - k * y[0]) / m])

    duration = min(it.duration_s, 2.0) if ctx.quick else it.duration_s
    n_steps = max(1, round(duration / it.step_s))
    dt_out = cfg.outputs.dt_s or it.step_s
    y0 = np.array([cfg.initial.x0_m, cfg.initial.v0_m_s])

    from seamanip.scenarios.kinds._common import run_loop
    from seamanip.sim.system import Block, FunctionSystem

    system = FunctionSystem(lambda t, y, u: rhs(t, y), 2, blocks=(
        Block("x", 1, "m", "displacement"), Block("v", 1, "m s-1", "velocity")),
        name="oscillator")

    def to_dataset(r):
        return _dataset(cfg, r.t, r.x)

    if it.method == "rk4":
        traj = run_loop(system, y0, n_steps * it.step_s, ctx, to_dataset,
                        step_field="simulation.step_s", step_value=it.step_s,
                        dt_out=dt_out, method="fixed", step=it.step_s,
                        record_outputs=False)
    else:
        method = {"dop853": "DOP853", "rk45": "RK45", "radau": "Radau"}[it.method]
        traj = run_loop(system, y0, n_steps * it.step_s, ctx, to_dataset,
                        dt_out=dt_out, rk_method=method, rtol=it.rtol, atol=it.atol,
                        record_outputs=False)
    ds = _dataset(cfg, traj.t, traj.x)
    x = ds["x"].values
    peak_exact = float(np.max(np.abs(ds["x_exact"].values)))
    summary = {
        "natural_frequency_rad_s": s.omega_n,
        "damping_ratio": s.damping_ratio,
        "max_abs_displacement_m": float(np.max(np.abs(x))),
        "rms_displacement_m": float(np.sqrt(np.mean(x**2))),
        "max_abs_velocity_m_s": float(np.max(np.abs(ds["v"].values))),
        "max_abs_transmitted_force_N": float(np.max(np.abs(ds["F_transmitted"].values))),
        "max_abs_error_m": float(np.max(np.abs(ds["x_error"].values))),
        "max_rel_error": float(np.max(np.abs(ds["x_error"].values)) / max(peak_exact, 1e-300)),
        "simulated_time_s": float(traj.t[-1]),
        "n_rhs_evaluations": int(traj.n_rhs),
        "forcing_seed": cfg.forcing.seed if cfg.forcing.type == "random" else None,
    }
    return RunResult(ds, summary, {}, complete=traj.complete)


def plot(dataset) -> dict:
    """Figures of a results dataset: displacement (numerical and exact) and the error.

    Parameters
    ----------
    dataset : xarray.Dataset
        As returned by :func:`run` (or read back from ``results.nc``).

    Returns
    -------
    dict
        ``{"displacement": Figure}``.
    """
    from seamanip.scenarios.kinds._common import headless_pyplot

    plt = headless_pyplot()

    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(8, 5), constrained_layout=True)
    t = dataset["time"].values
    ax1.plot(t, dataset["x"].values, label="numerical")
    ax1.plot(t, dataset["x_exact"].values, "--", label="exact")
    ax1.set_ylabel("displacement [m]")
    ax1.set_title("displacement: numerical and exact")
    ax1.legend(loc="upper right")
    ax2.plot(t, dataset["x_error"].values)
    ax2.set_ylabel("error [m]")
    ax2.set_title("numerical minus exact")
    ax2.set_xlabel("time [s]")
    return {"displacement": fig}
