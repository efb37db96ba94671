"""Discrete PID with anti-windup, filtered derivative on measurement, set-point weights.

Issue 8, "ready controllers: PID with anti-windup and derivative filtering". The algorithm
is the standard sampled PID of Åström & Murray (*Feedback Systems*, Princeton 2008,
ch. 10 "PID control": §10.4 integrator windup, §10.5 implementation, whose computer code
has exactly these update laws) and Åström & Hägglund (*Advanced PID Control*, ISA 2006,
ch. 3), at sampling period ``h``::

    P_k = Kp (b r_k - y_k)                                          set-point weight b
    D_k = Tf/(Tf + h) D_{k-1} - Kd/(Tf + h) ((y_k - c r_k) - (y_{k-1} - c r_{k-1}))
    v_k = P_k + I_k + D_k + u_ff                                    unsaturated output
    u_k = sat(v_k, u_min, u_max)                                    actuator limits
    I_{k+1} = I_k + Ki h e_k + (h / Tt) (u_k - v_k)                 back-calculation

Discretisation (stated): the **derivative filter** ``Kd s / (1 + Tf s)`` by **backward
Euler** (stable and non-ringing for every ``Tf >= 0``; Tustin's pole ``(2Tf-h)/(2Tf+h)``
turns negative for ``Tf < h/2`` and rings); the **integral** by **forward Euler** by
default (``integral_rule="forward"``: ``I_k`` holds the errors up to ``k-1``, the
textbook form, no algebraic loop with the anti-windup), with ``"backward"`` (``I`` includes
``e_k``) and ``"tustin"`` (trapezoidal) available. The transfer functions for the tests and
the linear analysis are given by :meth:`PID.transfer_functions`.

Anti-windup against the *actual* actuator limits:

* ``"back_calculation"`` — the integrator is driven back by ``(u - v)/Tt`` where ``u`` is
  the value the actuator really applied. Pass it to :meth:`PID.update` when it differs from
  the PID's own saturation (e.g. after thrust allocation scaled the demand, or a drive
  current limit acted). Default ``Tt = sqrt(Ti Td)`` (or ``Ti`` without derivative), the
  rule of thumb of Åström & Murray §10.4.
* ``"clamping"`` — conditional integration: the integral increment is skipped while the
  output is saturated and the error drives it further into saturation.
* ``"none"``.

Bumpless operation: :meth:`PID.reset` with ``u0`` initialises the integrator so the first
output equals ``u0`` (manual-to-auto transfer); :meth:`PID.set_gains` changes gains and
set-point weight while adjusting ``I`` so that the output does not jump (Åström & Murray
§10.5, bumpless parameter changes).

Angles: with ``wrap=True`` errors and measurement differences are wrapped to ``[-pi, pi)``
(heading control across north); the proportional set-point weight is then 1.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]

__all__ = ["PID", "PIDGains", "PIDLoop", "wrap_angle"]


def wrap_angle(a: float | Array) -> float | Array:
    """Wrap an angle to ``[-pi, pi)`` [rad].

    Parameters
    ----------
    a : float or ndarray
        Angle(s) [rad].

    Returns
    -------
    float or ndarray
        ``a`` shifted by a multiple of ``2 pi`` into ``[-pi, pi)``.
    """
    return (np.asarray(a) + np.pi) % (2.0 * np.pi) - np.pi


def _sign(x: float) -> float:
    """``np.sign`` of a float (NaN for NaN)."""
    return 1.0 if x > 0.0 else -1.0 if x < 0.0 else 0.0 if x == 0.0 else float("nan")


@dataclass(frozen=True)
class PIDGains:
    """Parallel-form gains ``u = Kp e + Ki int e + Kd de/dt``.

    Parameters
    ----------
    kp, ki, kd : float
        Proportional, integral [1/s] and derivative [s] gains (units of output/input).
    tf : float
        Derivative filter time constant [s], >= 0 (0 = unfiltered difference).
    b : float
        Set-point weight of the proportional term (1 = error feedback).
    c : float
        Set-point weight of the derivative term (0 = derivative on measurement).
    """

    kp: float = 0.0
    ki: float = 0.0
    kd: float = 0.0
    tf: float = 0.0
    b: float = 1.0
    c: float = 0.0

    def __post_init__(self) -> None:
        for n in ("kp", "ki", "kd", "tf", "b", "c"):
            v = getattr(self, n)
            if not np.isfinite(v):
                raise ValueError(f"PIDGains: {n} = {v!r}; must be finite.")
        if self.tf < 0:
            raise ValueError(f"PIDGains: tf = {self.tf!r}; allowed >= 0 s.")

    @classmethod
    def from_standard(cls, K: float, Ti: float = np.inf, Td: float = 0.0, N: float = 10.0,
                      b: float = 1.0, c: float = 0.0) -> PIDGains:
        """Gains from the standard (ISA) form ``K (e + 1/Ti int e + Td de/dt)``, Tf = Td/N.

        Parameters
        ----------
        K : float
            Proportional gain.
        Ti : float
            Integral time [s] (``inf``: no integral action).
        Td : float
            Derivative time [s].
        N : float
            Derivative filter ratio, ``Tf = Td / N``.
        b, c : float
            Set-point weights of the proportional and derivative terms.

        Returns
        -------
        PIDGains
            Parallel-form gains ``kp, ki, kd, tf``.
        """
        return cls(kp=K, ki=0.0 if np.isinf(Ti) else K / Ti, kd=K * Td,
                   tf=Td / N if Td > 0 else 0.0, b=b, c=c)


@dataclass
class PID:
    """Sampled PID controller (see the module docstring for the algorithm).

    Parameters
    ----------
    gains : PIDGains
    dt : float
        Sampling period h [s], > 0.
    u_min, u_max : float
        Actuator limits (``-inf``/``inf`` = none).
    anti_windup : {"back_calculation", "clamping", "none"}
    tt : float, optional
        Tracking time constant of back-calculation [s] (default ``sqrt(Ti Td)`` or ``Ti``).
    integral_rule : {"forward", "backward", "tustin"}
    wrap : bool
        Wrap errors to ``[-pi, pi)`` (angles).
    """

    gains: PIDGains
    dt: float
    u_min: float = -np.inf
    u_max: float = np.inf
    anti_windup: Literal["back_calculation", "clamping", "none"] = "back_calculation"
    tt: float | None = None
    integral_rule: Literal["forward", "backward", "tustin"] = "forward"
    wrap: bool = False
    I: float = field(default=0.0, init=False)
    D: float = field(default=0.0, init=False)
    _yd_prev: float | None = field(default=None, init=False, repr=False)
    _e_prev: float = field(default=0.0, init=False, repr=False)
    _pending: tuple | None = field(default=None, init=False, repr=False)

    def __post_init__(self) -> None:
        if not (np.isfinite(self.dt) and self.dt > 0):
            raise ValueError(f"PID: dt = {self.dt!r}; allowed > 0 s.")
        if not self.u_min < self.u_max:
            raise ValueError(f"PID: u_min = {self.u_min!r} must be < u_max = {self.u_max!r}.")
        if self.anti_windup not in ("back_calculation", "clamping", "none"):
            raise ValueError(f"PID: anti_windup = {self.anti_windup!r}; allowed "
                             "'back_calculation', 'clamping' or 'none'.")
        if self.integral_rule not in ("forward", "backward", "tustin"):
            raise ValueError(f"PID: integral_rule = {self.integral_rule!r}; allowed "
                             "'forward', 'backward' or 'tustin'.")
        if self.tt is not None and not (np.isfinite(self.tt) and self.tt > 0):
            raise ValueError(f"PID: tt = {self.tt!r}; allowed > 0 s.")

    # ------------------------------------------------------------------ parameters
    @property
    def tracking_time(self) -> float:
        """Back-calculation time constant Tt [s]."""
        if self.tt is not None:
            return float(self.tt)
        g = self.gains
        if g.ki > 0 and g.kp > 0:
            Ti = g.kp / g.ki
            Td = g.kd / g.kp
            return float(np.sqrt(Ti * Td)) if Td > 0 else float(Ti)
        return max(self.dt, 1.0)

    def _err(self, a: float) -> float:
        # scalar wrap_angle: Python's float % is numpy's remainder (fmod, then the sign of
        # the divisor), so the result is the same to the bit, without the array round trip
        return (float(a) + np.pi) % (2.0 * np.pi) - np.pi if self.wrap else float(a)

    def _p_term(self, r: float, y: float) -> float:
        """Proportional term ``Kp (b r - y)`` (``Kp wrap(r - y)`` for angles)."""
        g = self.gains
        return g.kp * (self._err(r - y) if self.wrap else g.b * r - y)

    def reset(self, u0: float = 0.0, r0: float = 0.0, y0: float | None = None) -> None:
        """Clear the state; bumpless start: the first output with ``(r0, y0)`` is ``u0``.

        Parameters
        ----------
        u0 : float
            Output to start from (e.g. the manual value in force) [output units].
        r0, y0 : float
            Set-point and measurement at the transfer (``y0 = None``: unknown, then
            ``I = u0`` and the derivative starts at the first measurement).
        """
        self.D = 0.0
        self._e_prev = 0.0 if y0 is None else self._err(r0 - y0)
        self._pending = None
        if y0 is None:
            self.I = float(u0)
            self._yd_prev = None
        else:
            g = self.gains
            self.I = float(u0) - self._p_term(r0, y0)
            self._yd_prev = float(y0 - g.c * r0)

    def set_gains(self, gains: PIDGains, r: float, y: float) -> None:
        """Change the gains without a jump of the output (bumpless parameter change).

        Parameters
        ----------
        gains : PIDGains
        r, y : float
            Current set-point and measurement.
        """
        old = self.gains
        p_old = self._p_term(r, y)
        self.gains = gains
        self.I += p_old - self._p_term(r, y)
        if old.kd != 0.0 and gains.kd != 0.0:
            self.D *= gains.kd / old.kd

    # ------------------------------------------------------------------ algorithm
    def output(self, r: float, y: float, u_ff: float = 0.0) -> float:
        """Compute the saturated output of this sample (call :meth:`update` afterwards).

        Parameters
        ----------
        r : float
            Set-point.
        y : float
            Measurement.
        u_ff : float
            Feed-forward added before saturation.

        Returns
        -------
        float
            ``u_k = sat(v_k)``.
        """
        g, h = self.gains, self.dt
        e = self._err(r - y)
        p = self._p_term(r, y)
        yd = y - g.c * r
        if self._yd_prev is None:
            self._yd_prev = yd
        dy = self._err(yd - self._yd_prev) if self.wrap else yd - self._yd_prev
        D = (g.tf * self.D - g.kd * dy) / (g.tf + h) if (g.tf + h) > 0 else 0.0
        rule = self.integral_rule
        inc = g.ki * h * (0.0 if rule == "forward" else e if rule == "backward"
                          else 0.5 * (e + self._e_prev))
        v = p + self.I + inc + D + u_ff
        u = float(min(max(v, self.u_min), self.u_max))  # np.clip on a scalar, cheaper
        self._pending = (e, yd, D, inc, v, u)
        return u

    def update(self, u_applied: float | None = None) -> None:
        """Advance the state after :meth:`output` (``u_applied`` = what the actuator did).

        Parameters
        ----------
        u_applied : float, optional
            The actually applied actuator value (default: this PID's own saturated output).
        """
        if self._pending is None:
            raise RuntimeError("PID.update called without a preceding PID.output.")
        e, yd, D, inc, v, u = self._pending
        if u_applied is not None:
            u = float(u_applied)
        g, h = self.gains, self.dt
        rule_inc = g.ki * h * e if self.integral_rule == "forward" else inc
        windup = u != v
        if self.anti_windup == "clamping" and windup and _sign(e * g.ki) == _sign(v - u):
            rule_inc = 0.0
        self.I += rule_inc
        if self.anti_windup == "back_calculation" and windup:
            self.I += h / self.tracking_time * (u - v)
        self.D = D
        self._yd_prev = yd
        self._e_prev = e
        self._pending = None

    def step(self, r: float, y: float, u_ff: float = 0.0) -> float:
        """:meth:`output` followed by :meth:`update` with the PID's own saturation.

        Parameters
        ----------
        r : float
            Set-point.
        y : float
            Measurement.
        u_ff : float
            Feed-forward added before saturation.

        Returns
        -------
        float
            Saturated output of this sample.
        """
        u = self.output(r, y, u_ff)
        self.update()
        return u

    # ------------------------------------------------------------------ analysis
    def transfer_functions(self) -> tuple:
        """Discrete transfer functions of the unsaturated controller (python-control).

        Returns
        -------
        C_r, C_y : control.TransferFunction
            ``U(z) = C_r(z) R(z) - C_y(z) Y(z)`` (sampling time ``dt``).
        """
        import control

        g, h = self.gains, self.dt
        integ = {"forward": control.tf([h], [1, -1], h),
                 "backward": control.tf([h, 0], [1, -1], h),
                 "tustin": control.tf([h / 2, h / 2], [1, -1], h)}[self.integral_rule]
        der = control.tf([1, -1], [g.tf + h, -g.tf], h) * g.kd  # backward-Euler filter
        C_y = g.kp + g.ki * integ + der
        C_r = g.kp * g.b + g.ki * integ + g.c * der
        return C_r, C_y


@dataclass
class PIDLoop:
    """A :class:`PID` as a :class:`~seamanip.control.interface.Controller`.

    Parameters
    ----------
    pid : PID
        Its ``dt`` sets the rate.
    measurement : str
        Sensor name; element ``index`` of its value is used.
    command : str
        Command name written (a scalar command, or element ``command_index`` of a vector
        held in ``command_size`` elements).
    setpoint : float, callable or str
        Constant, ``t -> r`` or the name of an internal signal / sensor.
    index : int
        Element of the measurement.
    feedforward : callable, optional
        ``t -> u_ff``.
    initial : (u0, r0, y0)
        Passed to :meth:`PID.reset` before a run; ``y0 = None`` (default) starts the
        derivative from the first measurement (no start-up kick), ``y0 = 0, r0 = 0`` gives
        the zero initial conditions of :meth:`PID.transfer_functions`.
    name : str
    """

    pid: PID
    measurement: str
    command: str
    setpoint: float | Callable[[float], float] | str = 0.0
    index: int = 0
    feedforward: Callable[[float], float] | None = None
    initial: tuple[float, float, float | None] = (0.0, 0.0, None)
    name: str = "pid"

    @property
    def rate_hz(self) -> float:
        """Sampling rate = 1 / pid.dt."""
        return 1.0 / self.pid.dt

    def reset(self) -> None:
        """Reset the PID with ``initial = (u0, r0, y0)`` (see :meth:`PID.reset`)."""
        self.pid.reset(*self.initial)

    def _r(self, t: float, m: Mapping[str, Array]) -> float:
        sp = self.setpoint
        if isinstance(sp, str):
            return float(np.asarray(m[sp]).reshape(-1)[0])
        return float(sp(t)) if callable(sp) else float(sp)

    def step(self, t: float, measurements: Mapping[str, Array]) -> dict[str, Array]:
        """One sample.

        Parameters
        ----------
        t : float
            Sampling instant [s].
        measurements : mapping
            Sensor readings; ``measurements[measurement][index]`` is the controlled variable.

        Returns
        -------
        dict
            ``{command: array([u])}``.
        """
        y = float(np.asarray(measurements[self.measurement]).reshape(-1)[self.index])
        uff = 0.0 if self.feedforward is None else float(self.feedforward(t))
        return {self.command: np.array([self.pid.step(self._r(t, measurements), y, uff)])}
