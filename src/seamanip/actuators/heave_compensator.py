"""Passive heave compensator (PHC): a gas spring and a damper in series with the line.

Issue 14's second winch mode. A hydraulic cylinder between the overboarding point (crane
or A-frame tip) and the umbilical, its rod pulled out by the line tension and held by a
gas accumulator: the compensator stroke ``s`` takes up part of the tip's heave so that the
line sees a soft spring instead of the ship's motion. This is the classic in-line
(passive) compensator of offshore lifting: a spring-damper in series with the crane wire
(DNV-RP-H103, 2011, "Modelling and analysis of marine operations", Sec. 5 "Deepwater
lowering operations", where heave compensation is treated; Woodacre, Bauer & Irani 2015,
"A review of vertical motion heave compensation systems", Ocean Engineering 104,
140-154, for the passive, active and combined types and the gas-spring principle).

Model (NED, z down; the stroke ``s`` is the rod extension, ``0 <= s <= s_max``)
-----------------------------------------------------------------------------
The line's top point hangs ``s`` below the tip: ``z_top = z_tip + s``,
``v_top = v_tip + s'``. Gas of a precharge pressure ``p_0`` and volume ``V_0`` at
``s = 0`` is compressed by the piston of area ``A`` as the rod extends, **polytropically**
with exponent ``n`` (``n = 1`` isothermal, ``n = 1.4`` adiabatic for air/nitrogen; the
default ``n = 1.3`` is a declared choice between the two for an accumulator cycling at
wave periods of 5-15 s: neither isothermal nor fully adiabatic)::

    p(s)    = p_0 (V_0 / (V_0 - A s))^n,        F_gas(s) = p(s) A
    k_gas(s) = dF_gas/ds = n p(s) A^2 / (V_0 - A s)

(gauge pressure: the rod side is taken at ambient pressure, which only shifts the
precharge). A linear damper ``c s'`` (the orifice losses of the hydraulic circuit,
linearised) acts in parallel with the gas spring. The piston and rod of mass ``m_c`` (with
whatever rides on them) move with the tip::

    m_c (z_tip'' + s'') = m_c g + T_line - F_gas(s) - c s' + F_stop(s, s')

``T_line >= 0`` is the line's pull on the rod (downwards, e.g. ``|F_0|`` of the tether at
its top node). **End stops (declared):** the stroke limits ``s = 0`` (fully retracted)
and ``s = s_max`` are hard stops, modelled as a stiff unilateral spring-damper
(penalty) ``F_stop = k_stop * penetration - c_stop s'`` active only beyond the limits
(default ``k_stop = 1e8 N/m``: 0.3 mm under 30 kN; ``c_stop`` 20 % of critical with
``m_c``): a cylinder
bottoming out transmits the tip's motion to the line, which is what the stop models;
:func:`at_end_stop` reports it.

Analytic checks (``tests/actuators/test_heave_compensator.py``): the static stroke under
a constant load ``W`` is the root of ``F_gas(s) = W``,
``s_eq = (V_0 / A) (1 - (p_0 A / W)^(1/n))``; the natural period about it with a mass
``M`` on the rod is ``T_n = 2 pi sqrt(M / k_gas(s_eq))``.

State layout: ``x = [s, s']`` [m, m/s].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seamanip.frames import G_PAPERS

Array = NDArray[np.float64]

__all__ = ["PassiveHeaveCompensator", "gas_force", "gas_stiffness", "static_stroke",
           "natural_period", "end_stop_force", "at_end_stop", "phc_rhs", "phc_rhs_scalar",
           "top_kinematics",
           "max_stable_step"]


@dataclass(frozen=True)
class PassiveHeaveCompensator:
    """Parameters of an in-line gas-spring heave compensator (module docstring).

    Attributes
    ----------
    piston_area : float
        Piston area ``A`` [m^2], > 0.
    gas_volume : float
        Gas volume ``V_0`` at ``s = 0`` [m^3]; must exceed ``A s_max``.
    precharge_pressure : float
        Gas pressure ``p_0`` at ``s = 0`` [Pa] (gauge), > 0.
    stroke : float
        Stroke ``s_max`` [m], > 0.
    polytropic_exponent : float
        ``n`` of ``p V^n = const``, in [1, 1.67] (default 1.3).
    damping : float
        Linear damping ``c`` [N s/m], >= 0.
    piston_mass : float
        Moving mass ``m_c`` (piston, rod, sheave) [kg], > 0.
    stop_stiffness : float
        End-stop penalty stiffness [N/m] (default 1e8); it sets the explicit step limit
        (:func:`max_stable_step`).
    stop_damping_ratio : float
        End-stop damping as a fraction of critical with ``m_c`` (default 0.2).
    g : float
        Gravity [m/s^2].
    """

    piston_area: float
    gas_volume: float
    precharge_pressure: float
    stroke: float
    polytropic_exponent: float = 1.3
    damping: float = 0.0
    piston_mass: float = 50.0
    stop_stiffness: float = 1.0e8
    stop_damping_ratio: float = 0.2
    g: float = G_PAPERS

    def __post_init__(self) -> None:
        w = "PassiveHeaveCompensator"
        for n in ("piston_area", "gas_volume", "precharge_pressure", "stroke", "piston_mass",
                  "stop_stiffness"):
            v = getattr(self, n)
            if not (np.isfinite(v) and v > 0):
                unit = {"piston_area": " m^2", "gas_volume": " m^3", "stroke": " m",
                        "precharge_pressure": " Pa", "piston_mass": " kg",
                        "stop_stiffness": " N/m"}[n]
                raise ValueError(f"{w}: {n} = {v!r}{unit}; allowed: finite and > 0.")
        for n in ("damping", "stop_damping_ratio", "g"):
            v = getattr(self, n)
            if not (np.isfinite(v) and v >= 0):
                raise ValueError(f"{w}: {n} = {v!r}; allowed: finite and >= 0.")
        if not 1.0 <= self.polytropic_exponent <= 1.67:
            raise ValueError(f"{w}: polytropic_exponent = {self.polytropic_exponent!r}; "
                             "allowed: 1 (isothermal) to 1.67 (adiabatic, monatomic gas).")
        if not self.gas_volume > self.piston_area * self.stroke:
            raise ValueError(f"{w}: gas_volume = {self.gas_volume!r} m^3 is not above the "
                             f"swept volume piston_area * stroke = "
                             f"{self.piston_area * self.stroke!r} m^3; allowed: larger.")

    @classmethod
    def from_design(cls, static_load: float, mass: float, natural_period: float,
                    stroke: float, *, piston_area: float = 0.02, mid_stroke: float = 0.5,
                    polytropic_exponent: float = 1.3, damping_ratio: float = 0.1,
                    piston_mass: float = 50.0) -> PassiveHeaveCompensator:
        """Size the gas spring for a load: static position and natural period prescribed.

        With ``s_eq = mid_stroke * stroke`` and ``k = M (2 pi / T_n)^2``:
        ``V_eq = n W A / k``, ``V_0 = V_eq + A s_eq``, ``p_0 = (W / A) (V_eq / V_0)^n``.

        Parameters
        ----------
        static_load : float
            Static line pull ``W`` [N] (the submerged weight hanging below), > 0.
        mass : float
            Mass ``M`` the spring carries [kg] (payload with added mass, plus ``m_c``).
        natural_period : float
            Target natural period ``T_n`` [s] (well above the wave periods).
        stroke : float
            ``s_max`` [m].
        piston_area : float
            ``A`` [m^2].
        mid_stroke : float
            Static position as a fraction of the stroke, in (0, 1).
        polytropic_exponent : float
            ``n``.
        damping_ratio : float
            Damper ``c = 2 zeta sqrt(k M)``.
        piston_mass : float
            ``m_c`` [kg].

        Returns
        -------
        PassiveHeaveCompensator
        """
        for n_, v in (("static_load", static_load), ("mass", mass),
                      ("natural_period", natural_period), ("stroke", stroke)):
            if not (np.isfinite(v) and v > 0):
                raise ValueError(f"PassiveHeaveCompensator.from_design: {n_} = {v!r}; "
                                 "allowed: finite and > 0.")
        if not 0.0 < mid_stroke < 1.0:
            raise ValueError(f"PassiveHeaveCompensator.from_design: mid_stroke = "
                             f"{mid_stroke!r}; allowed: 0 < mid_stroke < 1.")
        k = mass * (2.0 * np.pi / natural_period) ** 2
        n = polytropic_exponent
        s_eq = mid_stroke * stroke
        V_eq = n * static_load * piston_area / k
        V0 = V_eq + piston_area * s_eq
        p0 = static_load / piston_area * (V_eq / V0) ** n
        return cls(piston_area=piston_area, gas_volume=V0, precharge_pressure=p0,
                   stroke=stroke, polytropic_exponent=n,
                   damping=2.0 * damping_ratio * np.sqrt(k * mass), piston_mass=piston_mass)


def gas_force(phc: PassiveHeaveCompensator, s: ArrayLike) -> Array:
    """Gas-spring force ``F_gas(s) = p_0 (V_0 / (V_0 - A s))^n A`` [N] (retracting).

    Parameters
    ----------
    phc : PassiveHeaveCompensator
    s : array_like
        Stroke [m] (evaluated for ``s < V_0 / A``; beyond the stops too).

    Returns
    -------
    ndarray
    """
    s = np.asarray(s, dtype=float)
    V = phc.gas_volume - phc.piston_area * s
    return phc.precharge_pressure * (phc.gas_volume / V) ** phc.polytropic_exponent \
        * phc.piston_area


def gas_stiffness(phc: PassiveHeaveCompensator, s: ArrayLike) -> Array:
    """``k_gas(s) = n F_gas(s) A / (V_0 - A s)`` [N/m].

    Parameters
    ----------
    phc : PassiveHeaveCompensator
    s : array_like
        Stroke [m].

    Returns
    -------
    ndarray
    """
    s = np.asarray(s, dtype=float)
    return phc.polytropic_exponent * gas_force(phc, s) * phc.piston_area \
        / (phc.gas_volume - phc.piston_area * s)


def static_stroke(phc: PassiveHeaveCompensator, load: float) -> float:
    """Static stroke under a constant pull: ``s_eq = (V_0/A) (1 - (p_0 A / W)^(1/n))``.

    Parameters
    ----------
    phc : PassiveHeaveCompensator
    load : float
        Total static pull on the rod ``W`` [N] (line tension plus ``m_c g``).

    Returns
    -------
    float
        [m]; outside ``[0, s_max]`` the compensator sits on a stop (ValueError).
    """
    s = phc.gas_volume / phc.piston_area * (
        1.0 - (phc.precharge_pressure * phc.piston_area / load) ** (1.0 / phc.polytropic_exponent))
    if not 0.0 <= s <= phc.stroke:
        raise ValueError(f"PassiveHeaveCompensator: a static load of {load!r} N puts the rod "
                         f"at s = {s:.4g} m, outside the stroke [0, {phc.stroke!r}] m "
                         "(on an end stop); allowed: a load the gas spring holds in stroke.")
    return float(s)


def natural_period(phc: PassiveHeaveCompensator, load: float, mass: float) -> float:
    """Small-oscillation period ``2 pi sqrt(M / k_gas(s_eq))`` [s] about the static stroke.

    Parameters
    ----------
    phc : PassiveHeaveCompensator
    load : float
        Static pull [N] (sets ``s_eq``).
    mass : float
        Oscillating mass [kg].

    Returns
    -------
    float
    """
    return float(2.0 * np.pi * np.sqrt(mass / gas_stiffness(phc, static_stroke(phc, load))))


def end_stop_force(phc: PassiveHeaveCompensator, s: ArrayLike, s_dot: ArrayLike) -> Array:
    """End-stop force on the rod (+ extends) beyond ``[0, s_max]`` [N], else 0.

    Parameters
    ----------
    phc : PassiveHeaveCompensator
    s, s_dot : array_like
        Stroke [m] and its rate [m/s].

    Returns
    -------
    ndarray
    """
    s = np.asarray(s, dtype=float)
    sd = np.asarray(s_dot, dtype=float)
    c = 2.0 * phc.stop_damping_ratio * np.sqrt(phc.stop_stiffness * phc.piston_mass)
    lo = np.where(s < 0.0, -phc.stop_stiffness * s - c * sd, 0.0)
    hi = np.where(s > phc.stroke, -phc.stop_stiffness * (s - phc.stroke) - c * sd, 0.0)
    return lo + hi


def at_end_stop(phc: PassiveHeaveCompensator, s: ArrayLike) -> Array:
    """Where the rod is on a stop: -1 retracted stop, +1 extended stop, 0 in stroke.

    Parameters
    ----------
    phc : PassiveHeaveCompensator
    s : array_like
        Stroke [m].

    Returns
    -------
    ndarray of int
    """
    s = np.asarray(s, dtype=float)
    return np.where(s <= 0.0, -1, np.where(s >= phc.stroke, 1, 0))


def phc_rhs(phc: PassiveHeaveCompensator, x: ArrayLike, tip_acc_z: ArrayLike,
            line_tension: ArrayLike) -> Array:
    """State derivative ``[s', s'']`` (vectorised over a leading axis).

    Parameters
    ----------
    phc : PassiveHeaveCompensator
    x : array_like, shape (..., 2)
        ``[s, s']``.
    tip_acc_z : array_like
        Vertical acceleration of the tip ``z_tip''`` [m/s^2], NED (down positive).
    line_tension : array_like
        The line's downward pull on the rod ``T_line`` [N] (>= 0).

    Returns
    -------
    ndarray, shape (..., 2)
    """
    x = np.asarray(x, dtype=float)
    s, sd = x[..., 0], x[..., 1]
    m = phc.piston_mass
    f = (m * phc.g + np.asarray(line_tension, dtype=float) - gas_force(phc, s)
         - phc.damping * sd + end_stop_force(phc, s, sd))
    return np.stack([sd, f / m - np.asarray(tip_acc_z, dtype=float)], axis=-1)


def phc_rhs_scalar(phc: PassiveHeaveCompensator, s: float, s_dot: float, tip_acc_z: float,
                   line_tension: float) -> tuple[float, float]:
    """:func:`phc_rhs` for one state with python floats (the sub-cycle of a chain).

    The same terms as :func:`phc_rhs` (gas force, damper, end stops), evaluated without
    numpy's per-call overhead; tested equal to it.

    Parameters
    ----------
    phc : PassiveHeaveCompensator
    s, s_dot : float
        Stroke [m] and its rate [m/s].
    tip_acc_z : float
        Vertical acceleration of the tip [m/s^2], NED.
    line_tension : float
        The line's downward pull on the rod [N].

    Returns
    -------
    (float, float)
        ``(s', s'')``.
    """
    m = phc.piston_mass
    f_gas = phc.precharge_pressure * (phc.gas_volume / (phc.gas_volume - phc.piston_area * s)
                                      ) ** phc.polytropic_exponent * phc.piston_area
    f = m * phc.g + line_tension - f_gas - phc.damping * s_dot
    if s < 0.0 or s > phc.stroke:
        c = 2.0 * phc.stop_damping_ratio * math.sqrt(phc.stop_stiffness * m)
        pen = s if s < 0.0 else s - phc.stroke
        f += -phc.stop_stiffness * pen - c * s_dot
    return s_dot, f / m - tip_acc_z


def top_kinematics(x: ArrayLike, tip_pos: ArrayLike, tip_vel: ArrayLike) -> tuple[Array, Array]:
    """Position and velocity of the line's top point hanging from the rod (NED).

    Parameters
    ----------
    x : array_like, shape (..., 2)
        Compensator state ``[s, s']``.
    tip_pos, tip_vel : array_like, shape (..., 3)
        Tip position [m] and velocity [m/s], NED.

    Returns
    -------
    pos, vel : ndarray, shape (..., 3)
        ``tip + s e_z``, ``v_tip + s' e_z``.
    """
    x = np.asarray(x, dtype=float)
    p = np.array(tip_pos, dtype=float)
    v = np.array(tip_vel, dtype=float)
    p[..., 2] = p[..., 2] + x[..., 0]
    v[..., 2] = v[..., 2] + x[..., 1]
    return p, v


def max_stable_step(phc: PassiveHeaveCompensator) -> float:
    """Largest classical-RK4 step that keeps the end-stop contact stable [s].

    The stiffest mode is the rod on a stop, ``w_s = sqrt(k_stop / m_c)`` (the gas spring
    is orders of magnitude softer); RK4's stability interval on the imaginary axis is
    ``|h w| <= 2 sqrt(2)``, taken with a 0.9 margin.

    Parameters
    ----------
    phc : PassiveHeaveCompensator

    Returns
    -------
    float
    """
    return float(0.9 * 2.0 * np.sqrt(2.0) / np.sqrt(phc.stop_stiffness / phc.piston_mass))
