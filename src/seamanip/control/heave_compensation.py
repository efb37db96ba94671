"""Active heave compensation (AHC): the winch pays out and hauls in against the tip's heave.

Issue 14's third winch mode. A motion reference unit (MRU) at the crane tip measures the
tip's vertical velocity; the winch's speed loop (:mod:`seamanip.actuators.winch`, paper
000's TW block with its DC motor, :mod:`seamanip.actuators.dc_motor`) is given the line
speed that cancels it, so that the top of the cable, as the cable sees it, stays still::

    z_seen = z_tip + (L - L_ref)          (NED, z down; L the paid-out free length)

    L'_ref = -v_meas - k_L (L - L_ref)          line speed reference [m/s]
    omega_ref = clip(L'_ref / R, +-omega_lim)   drum speed reference [rad/s]

* ``v_meas`` is the measured vertical tip velocity (NED, down positive) from a
  :class:`seamanip.control.sensors.Sensor` (white noise, constant bias, transport delay,
  quantisation; reused, not re-modelled). Velocity feed-forward is the standard AHC
  structure for a winch-based system (Woodacre, Bauer & Irani 2015, "A review of vertical
  motion heave compensation systems", Ocean Engineering 104, 140-154, sec. 4).
* ``k_L`` [1/s] is a slow length-hold loop (default 1/30 s). Without it a constant
  velocity bias ``b`` of the sensor would integrate into a payout drift ``-b t``; with it
  the drift settles at ``-b / k_L`` and the compensation is a high-pass of corner ``k_L``:
  at the wave frequency ``w`` the residual is ``~ k_L / w`` of the tip motion (4 % at
  ``T = 8 s``), plus ``~ w tau`` from the sensor delay ``tau``.
* ``omega_lim`` (default: the winch's full-voltage no-load speed) caps the reference;
  the motor's voltage (bridge) and current limits act in the drive itself. Every limit
  that acts is **reported** per sample (:func:`~seamanip.actuators.winch.winch_limits`),
  never silently clipped.

The controller is discrete: it samples the sensor every ``sample_time`` and holds the
speed reference (zero-order hold) in between.

:func:`simulate_prescribed` runs this controller, the sensor model and the winch + motor
on a **prescribed** tip motion and line tension (fixed-step classical RK4 on
:func:`~seamanip.actuators.winch.winch_rhs`): the validation driver of the block (the
chain assembles the same functions, :func:`ahc_drum_speed` and the winch's right-hand
side, in the system run loop). It also integrates the winch's power terms for the energy
bookkeeping: electrical input = copper loss + friction loss + change of kinetic energy
+ mechanical work done on the cable.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from seamanip.actuators.winch import Winch, WinchCommand, winch_limits, winch_power, winch_rhs
from seamanip.control.sensors import Sensor, SensorBank

Array = NDArray[np.float64]

__all__ = ["ActiveHeaveCompensation", "ahc_drum_speed", "simulate_prescribed",
           "seen_motion_amplitude", "WinchSpeedController"]


@dataclass(frozen=True)
class ActiveHeaveCompensation:
    """Parameters of the AHC controller (module docstring).

    Attributes
    ----------
    sample_time : float
        Controller period [s], > 0 (default 0.01 s: a 100 Hz MRU).
    length_gain : float
        ``k_L`` of the length-hold loop [1/s], >= 0 (default 1/30).
    length_ref : float or None
        ``L_ref`` [m]; None: the free length at the start.
    speed_limit : float or None
        ``omega_lim`` [rad/s] on the drum speed reference; None: the winch's ideal
        no-load full-voltage drum speed ``V_s / (n k)``.
    signal : str
        Name of the sensor reading the controller uses (default ``"tip_velocity_z"``).
    """

    sample_time: float = 0.01
    length_gain: float = 1.0 / 30.0
    length_ref: float | None = None
    speed_limit: float | None = None
    signal: str = "tip_velocity_z"

    def __post_init__(self) -> None:
        if not (np.isfinite(self.sample_time) and self.sample_time > 0):
            raise ValueError(f"ActiveHeaveCompensation: sample_time = {self.sample_time!r} s; "
                             "allowed: finite and > 0.")
        if not (np.isfinite(self.length_gain) and self.length_gain >= 0):
            raise ValueError(f"ActiveHeaveCompensation: length_gain = {self.length_gain!r} "
                             "1/s; allowed: finite and >= 0.")
        if self.speed_limit is not None and not (np.isfinite(self.speed_limit)
                                                 and self.speed_limit > 0):
            raise ValueError(f"ActiveHeaveCompensation: speed_limit = {self.speed_limit!r} "
                             "rad/s; allowed: finite and > 0 (or None).")


def _omega_lim(ahc: ActiveHeaveCompensation, winch: Winch) -> float:
    if ahc.speed_limit is not None:
        return float(ahc.speed_limit)
    return winch.motor.V_supply / (winch.gear_ratio * winch.motor.k)


def ahc_drum_speed(ahc: ActiveHeaveCompensation, winch: Winch, v_meas: float, L: float,
                   L_ref: float) -> tuple[float, bool]:
    """Drum speed reference of the AHC and whether it was cut at the speed limit.

    Parameters
    ----------
    ahc : ActiveHeaveCompensation
    winch : Winch
    v_meas : float
        Measured vertical tip velocity [m/s], NED (down positive).
    L : float
        Free (paid-out) length [m].
    L_ref : float
        Length the slow loop holds [m].

    Returns
    -------
    omega_ref : float
        [rad/s] (positive pays out).
    limited : bool
        True when ``|omega_ref|`` was cut to the speed limit.
    """
    w = (-float(v_meas) - ahc.length_gain * (float(L) - float(L_ref))) / winch.drum_radius
    lim = _omega_lim(ahc, winch)
    wc = float(np.clip(w, -lim, lim))
    return wc, wc != w


def _rk4(f: Callable[[float, Array], Array], t: float, x: Array, h: float) -> Array:
    k1 = f(t, x)
    k2 = f(t + 0.5 * h, x + 0.5 * h * k1)
    k3 = f(t + 0.5 * h, x + 0.5 * h * k2)
    k4 = f(t + h, x + h * k3)
    return x + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


def simulate_prescribed(winch: Winch, ahc: ActiveHeaveCompensation, sensor: Sensor,
                        tip_z: Callable[[float], float], tip_vz: Callable[[float], float],
                        tension: Callable[[float], float], duration: float, *,
                        L0: float = 100.0, substeps: int = 2, seed: int = 0,
                        compensate: bool = True) -> xr.Dataset:
    """AHC on a prescribed tip heave and line tension (validation driver; module docstring).

    Parameters
    ----------
    winch : Winch
        Winch and motor.
    ahc : ActiveHeaveCompensation
        Controller.
    sensor : Sensor
        MRU model; its ``signal`` must be ``"tip_velocity_z"`` and its key ``ahc.signal``.
    tip_z, tip_vz : callable
        True tip height ``z_tip(t)`` [m] and vertical velocity [m/s], NED.
    tension : callable
        Line tension at the drum ``F_1(t)`` [N] (>= 0).
    duration : float
        [s].
    L0 : float
        Initial free length [m] (the winch starts at rest).
    substeps : int
        RK4 steps per controller period (the winch's speed loop needs
        ``sample_time / substeps`` below ~10 ms).
    seed : int
        Seed of the sensor noise.
    compensate : bool
        False: the winch holds its length (speed reference 0): the uncompensated case.

    Returns
    -------
    xarray.Dataset
        Over ``time`` (controller instants): ``tip_z``, ``length``, ``seen_z``
        (``z_tip + L - L_ref``), ``drum_speed``, ``omega_ref``, ``v_meas``, ``u``,
        ``current``, the limit flags ``voltage_saturated``, ``current_limited``,
        ``bridge_saturated``, ``speed_limited``; powers ``p_electrical``, ``p_copper``,
        ``p_friction``, ``p_load``; and attrs with the integrated energies [J]
        (``E_electrical``, ``E_copper``, ``E_friction``, ``E_kinetic_change``,
        ``W_on_cable`` = work done on the cable ``-int F_1 dL``) and the shares of time each
        limit acted.
    """
    if sensor.signal != "tip_velocity_z" or sensor.key != ahc.signal:
        raise ValueError(f"simulate_prescribed: sensor must measure 'tip_velocity_z' under "
                         f"the key {ahc.signal!r}; got signal {sensor.signal!r}, key "
                         f"{sensor.key!r}.")
    Ts = ahc.sample_time
    n = int(round(duration / Ts))
    h = Ts / int(substeps)
    bank = SensorBank([sensor], seed=seed)
    L_ref = float(L0) if ahc.length_ref is None else float(ahc.length_ref)
    x = np.array([0.0, float(L0), 0.0])
    names = ("tip_z", "length", "seen_z", "drum_speed", "omega_ref", "v_meas", "u", "current",
             "p_electrical", "p_copper", "p_friction", "p_load")
    flags = ("voltage_saturated", "current_limited", "bridge_saturated", "speed_limited")
    rec = {k: np.empty(n + 1) for k in names}
    frec = {k: np.zeros(n + 1, dtype=bool) for k in flags}
    # power quadrature on the RK4 sub-steps (trapezoid)
    E = dict.fromkeys(("electrical", "copper", "friction"), 0.0)
    W_cable = 0.0
    t = 0.0
    cmd = WinchCommand("speed", 0.0)
    bank.record(0.0, {"tip_velocity_z": tip_vz(0.0)})

    def powers(tt: float, xx: Array, c: WinchCommand) -> dict:
        return winch_power(winch, xx, c, float(tension(tt)))

    for k in range(n + 1):
        t = k * Ts
        meas = float(bank.read(t)[ahc.signal])
        if compensate:
            w_ref, cut = ahc_drum_speed(ahc, winch, meas, x[1], L_ref)
        else:
            w_ref, cut = 0.0, False
        cmd = WinchCommand("speed", w_ref)
        lim = winch_limits(winch, x, cmd, float(tension(t)))
        pw = powers(t, x, cmd)
        for key, val in (("tip_z", tip_z(t)), ("length", x[1]),
                         ("seen_z", tip_z(t) + x[1] - L_ref), ("drum_speed", x[0]),
                         ("omega_ref", w_ref), ("v_meas", meas), ("u", lim["u"]),
                         ("current", lim["current"]), ("p_electrical", pw["electrical"]),
                         ("p_copper", pw["copper"]), ("p_friction", pw["friction"]),
                         ("p_load", pw["load"])):
            rec[key][k] = val
        for f in flags[:3]:
            frec[f][k] = lim[f]
        frec["speed_limited"][k] = cut
        if k == n:
            break

        def f(tt: float, xx: Array, c: WinchCommand = cmd) -> Array:
            return winch_rhs(winch, xx, c, float(tension(tt)))

        p_prev = pw
        for j in range(int(substeps)):
            ts = t + j * h
            x_new = _rk4(f, ts, x, h)
            p_new = powers(ts + h, x_new, cmd)
            for key in E:
                E[key] += 0.5 * h * (p_prev[key] + p_new[key])
            T_mid = float(tension(ts + 0.5 * h))
            W_cable -= T_mid * (x_new[1] - x[1])
            x, p_prev = x_new, p_new
            bank.record(ts + h, {"tip_velocity_z": tip_vz(ts + h)})
    time = np.arange(n + 1) * Ts
    data = {k: ("time", v) for k, v in rec.items()}
    data.update({k: ("time", v) for k, v in frec.items()})
    ds = xr.Dataset(data, coords={"time": time})
    for k, u in (("tip_z", "m"), ("length", "m"), ("seen_z", "m"), ("drum_speed", "rad/s"),
                 ("omega_ref", "rad/s"), ("v_meas", "m/s"), ("u", "1"), ("current", "A"),
                 ("p_electrical", "W"), ("p_copper", "W"), ("p_friction", "W"),
                 ("p_load", "W")):
        ds[k].attrs["units"] = u
    dKE = 0.5 * winch.inertia * (x[0] ** 2 - 0.0)
    ds.attrs.update(E_electrical=E["electrical"], E_copper=E["copper"],
                    E_friction=E["friction"], E_kinetic_change=float(dKE),
                    W_on_cable=float(W_cable), length_ref=L_ref,
                    **{f"share_{f}": float(np.mean(frec[f])) for f in flags})
    return ds


def seen_motion_amplitude(t: Array, z: Array, omega: float) -> float:
    """Amplitude of the component of ``z(t)`` at ``omega`` (least-squares sine fit).

    Parameters
    ----------
    t : ndarray
        Times [s] (whole periods for an unbiased estimate).
    z : ndarray
        Signal.
    omega : float
        Angular frequency [rad/s].

    Returns
    -------
    float
        ``sqrt(a^2 + b^2)`` of the fit ``a cos(w t) + b sin(w t) + c``.
    """
    M = np.column_stack([np.cos(omega * t), np.sin(omega * t), np.ones_like(t)])
    coef = np.linalg.lstsq(M, z, rcond=None)[0]
    return float(np.hypot(coef[0], coef[1]))


@dataclass
class WinchSpeedController:
    """The winch's drum-speed reference in the run loop: payout and (optionally) AHC.

    A controller of :func:`seamanip.sim.loop.simulate` for a system with the input
    ``winch_speed`` (e.g. :class:`seamanip.systems.ship_rov_chain.ShipRovChain`), every
    ``ahc.sample_time``::

        L_ref(t) = L0 + int_0^t v_pay,     v_pay = payout_speed while L_ref < L_final
        omega_ref = clip((v_pay - c v_meas - k_L (L - L_ref(t))) / R, +-omega_lim)

    with ``c = 1`` when compensating (:func:`ahc_drum_speed`'s law plus the payout feed-
    forward) and ``c = 0`` otherwise (payout with the length hold alone). Reads the
    sensors ``ahc.signal`` (the tip's vertical velocity, NED) and ``winch_length``; writes
    ``winch_speed`` and the internal signals ``length_ref`` and ``speed_cut`` (1 when the
    reference was cut at ``omega_lim``).

    Parameters
    ----------
    winch : Winch
        The winch (drum radius, speed limit).
    ahc : ActiveHeaveCompensation
        Gains, sample time, speed limit.
    initial_length : float
        ``L0`` [m].
    compensate : bool
        Cancel the measured tip velocity (active heave compensation).
    payout_speed : float
        Line speed of the payout [m/s] (>= 0; 0: hold the length).
    final_length : float or None
        Length at which the payout stops [m] (None: ``L0``).
    name : str
        Controller name.
    """

    winch: Winch
    ahc: ActiveHeaveCompensation
    initial_length: float
    compensate: bool = True
    payout_speed: float = 0.0
    final_length: float | None = None
    name: str = "winch"

    def __post_init__(self) -> None:
        if not (np.isfinite(self.payout_speed) and self.payout_speed >= 0):
            raise ValueError(f"WinchSpeedController: payout_speed = {self.payout_speed!r} "
                             "m/s; allowed: finite and >= 0")
        self.rate_hz = 1.0 / self.ahc.sample_time

    def reset(self) -> None:
        """Nothing to forget: the law has no state besides the time."""

    def length_reference(self, t: float) -> tuple[float, float]:
        """``L_ref(t)`` [m] and its rate [m/s].

        Parameters
        ----------
        t : float
            Time [s] since the start.

        Returns
        -------
        (float, float)
        """
        L0 = float(self.initial_length)
        L1 = L0 if self.final_length is None else float(self.final_length)
        v = self.payout_speed
        if v == 0.0 or L1 <= L0:
            return L0, 0.0
        t_end = (L1 - L0) / v
        return (L0 + v * t, v) if t < t_end else (L1, 0.0)

    def step(self, t: float, m: Mapping[str, Array]) -> dict[str, Array]:
        """One sample.

        Parameters
        ----------
        t : float
            Sampling instant [s].
        m : mapping
            ``ahc.signal`` (1,) [m/s] and ``winch_length`` (1,) [m].

        Returns
        -------
        dict
            ``winch_speed`` (1,) [rad/s], ``length_ref`` (1,) [m], ``speed_cut`` (1,).
        """
        L_ref, v_pay = self.length_reference(t)
        v = float(np.ravel(m[self.ahc.signal])[0]) if self.compensate else 0.0
        L = float(np.ravel(m["winch_length"])[0])
        # ahc_drum_speed's law with the payout's feed-forward added before the limit
        w_raw = (v_pay - v - self.ahc.length_gain * (L - L_ref)) / self.winch.drum_radius
        lim = _omega_lim(self.ahc, self.winch)
        wc = min(max(w_raw, -lim), lim)  # np.clip of a float, without its overhead
        cut = wc != w_raw
        return {"winch_speed": np.array([wc]), "length_ref": np.array([L_ref]),
                "speed_cut": np.array([float(cut)])}
