"""Sensor models for controllers in the loop: noise, bias, transport delay, quantisation.

Issue 8 ("controllers in the loop ... reading sensor signals (with optional noise, bias and
delay models)"). A :class:`Sensor` turns a true plant output signal ``y(t)`` (one of the
names a :class:`seamanip.control.interface.Plant` returns from its ``outputs``) into the
value a discrete controller reads at its sampling instant ``t_k``::

    y_meas(t_k) = Q( y(t_k - delay) + bias + n_k ),     n_k ~ N(0, diag(noise_std^2))

* **Delay**: a pure transport delay. ``y(t_k - delay)`` is linearly interpolated in the
  history of true outputs that the scheduler records at every event time (the union of all
  controllers' ticks and the output grid), so a delay that is not a multiple of a sampling
  period is represented to the accuracy of linear interpolation on that grid (exact for
  delays that are multiples of the tick spacing). Before the start the initial value is
  returned (the plant is assumed at rest before ``t0``).
* **Noise**: white Gaussian per sample, from a ``numpy.random.Generator`` seeded from the
  run seed and the sensor's position in the sensor list (``SeedSequence.spawn``), so a run
  is reproducible and two sensors never share a stream.
* **Bias**: constant additive offset (e.g. a compass misalignment).
* **Quantisation** ``Q``: optional rounding to a resolution (e.g. an encoder step).

These are the classic instrument error terms (e.g. Fossen 2011, *Handbook of Marine Craft
Hydrodynamics and Motion Control*, ch. 11 on sensor and navigation models: white noise plus
bias); drifting (random-walk) biases are not modelled.
"""

from __future__ import annotations

from bisect import bisect_right
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

Array = NDArray[np.float64]

__all__ = ["Sensor", "SensorBank", "SignalHistory"]


@dataclass(frozen=True)
class Sensor:
    """Measurement of one plant output signal.

    Parameters
    ----------
    signal : str
        Name of the true output (a key of the plant's ``outputs`` dict).
    name : str, optional
        Name under which controllers read it (default ``signal``).
    noise_std : float or array_like
        Standard deviation of the white Gaussian noise per sample (same shape as the
        signal, or scalar), >= 0.
    bias : float or array_like
        Constant additive bias.
    delay_s : float
        Transport delay [s], >= 0.
    resolution : float
        Quantisation step (0 = none), >= 0.
    """

    signal: str
    name: str | None = None
    noise_std: float | tuple[float, ...] = 0.0
    bias: float | tuple[float, ...] = 0.0
    delay_s: float = 0.0
    resolution: float = 0.0

    def __post_init__(self) -> None:
        if not isinstance(self.signal, str) or not self.signal:
            raise ValueError(f"Sensor: signal = {self.signal!r}; need a non-empty output name.")
        ns = np.asarray(self.noise_std, dtype=float)
        if not np.all(np.isfinite(ns)) or np.any(ns < 0):
            raise ValueError(f"Sensor {self.signal!r}: noise_std = {self.noise_std!r}; "
                             "allowed finite values >= 0.")
        if not np.all(np.isfinite(np.asarray(self.bias, dtype=float))):
            raise ValueError(f"Sensor {self.signal!r}: bias = {self.bias!r}; need finite values.")
        if not (np.isfinite(self.delay_s) and self.delay_s >= 0):
            raise ValueError(f"Sensor {self.signal!r}: delay_s = {self.delay_s!r}; allowed "
                             "finite and >= 0 s.")
        if not (np.isfinite(self.resolution) and self.resolution >= 0):
            raise ValueError(f"Sensor {self.signal!r}: resolution = {self.resolution!r}; "
                             "allowed finite and >= 0.")

    @property
    def key(self) -> str:
        """Name under which the controllers read this sensor."""
        return self.name or self.signal


@dataclass
class SignalHistory:
    """Recorded true values of one output signal at increasing times (for delays).

    Attributes
    ----------
    t : list of float
    y : list of ndarray
    """

    t: list[float] = field(default_factory=list)
    y: list[Array] = field(default_factory=list)

    def append(self, t: float, y: ArrayLike) -> None:
        """Record ``y`` at time ``t`` (replaces the last sample if ``t`` repeats it).

        Parameters
        ----------
        t : float
            Time [s], not before the last recorded one.
        y : array_like
            Value at ``t``.
        """
        y = np.array(y, dtype=float)
        if self.t and t <= self.t[-1]:
            if t == self.t[-1]:
                self.y[-1] = y
                return
            raise ValueError(f"SignalHistory: time {t!r} is before the last sample "
                             f"{self.t[-1]!r}.")
        self.t.append(float(t))
        self.y.append(y)

    def forget_before(self, t: float) -> None:
        """Drop samples no reading at or after ``t`` can need (keeps one at or before ``t``).

        Parameters
        ----------
        t : float
            Earliest time [s] a later :meth:`at` will ask for.
        """
        k = bisect_right(self.t, t) - 1  # the last sample at or before t stays
        if k > 1024:  # in blocks: deleting the head of a list moves the rest
            del self.t[:k]
            del self.y[:k]

    def at(self, t: float) -> Array:
        """Value at ``t`` by linear interpolation (held at the ends).

        Parameters
        ----------
        t : float
            Time [s].

        Returns
        -------
        ndarray
            Interpolated value (a copy).
        """
        if not self.t:
            raise ValueError("SignalHistory: no samples recorded yet.")
        ts = self.t
        if t <= ts[0]:
            return self.y[0].copy()
        if t >= ts[-1]:
            return self.y[-1].copy()
        j = bisect_right(ts, t)  # O(log n) on the list (np.searchsorted copied it)
        t0, t1 = ts[j - 1], ts[j]
        w = (t - t0) / (t1 - t0)
        return (1.0 - w) * self.y[j - 1] + w * self.y[j]


class SensorBank:
    """A set of sensors with their random streams and signal histories (run-time state).

    Parameters
    ----------
    sensors : sequence of Sensor
    seed : int or None
        Run seed; each sensor gets its own child stream.
    """

    def __init__(self, sensors: tuple[Sensor, ...] | list[Sensor], seed: int | None = 0):
        self.sensors = tuple(sensors)
        keys = [s.key for s in self.sensors]
        if len(set(keys)) != len(keys):
            raise ValueError(f"SensorBank: sensor names must be unique, got {keys}.")
        self.seed = seed
        self._max_delay = self.max_delay
        # per sensor, once: bias and noise arrays, whether it is noisy (read every sample)
        self._consts = [(s.signal, s.key, s.delay_s, np.asarray(s.bias, dtype=float),
                         np.asarray(s.noise_std, dtype=float),
                         bool(np.any(np.asarray(s.noise_std, dtype=float) > 0)),
                         float(s.resolution)) for s in self.sensors]
        self.reset()

    def reset(self) -> None:
        """Restart the random streams and clear the histories."""
        children = np.random.SeedSequence(self.seed).spawn(len(self.sensors))
        self._rng = [np.random.default_rng(c) for c in children]
        self._hist: dict[str, SignalHistory] = {}

    @property
    def signals(self) -> set[str]:
        """Names of the true outputs the sensors need."""
        return {s.signal for s in self.sensors}

    @property
    def max_delay(self) -> float:
        """Largest transport delay [s]."""
        return max((s.delay_s for s in self.sensors), default=0.0)

    def record(self, t: float, outputs: dict[str, ArrayLike]) -> None:
        """Store the true outputs at time ``t`` (called by the scheduler at every event).

        Parameters
        ----------
        t : float
            Time [s] (non-decreasing between calls).
        outputs : dict
            True plant outputs by signal name.

        Raises
        ------
        KeyError
            If an output a sensor needs is missing.
        """
        for name in self.signals:
            if name not in outputs:
                raise KeyError(f"SensorBank: the plant outputs have no signal {name!r}; "
                               f"available: {sorted(outputs)}")
            h = self._hist.setdefault(name, SignalHistory())
            h.append(t, outputs[name])
            # readings come at or after t, delayed by at most max_delay: older samples are
            # never read again (a long run kept them all)
            h.forget_before(t - self._max_delay)

    def read(self, t: float) -> dict[str, Array]:
        """All sensor readings at time ``t`` (draws one noise sample per sensor).

        Parameters
        ----------
        t : float
            Sampling instant [s]; each sensor reads its signal at ``t - delay_s``.

        Returns
        -------
        dict
            Reading by sensor key: true value + bias + white noise, quantised to ``resolution``.
        """
        out: dict[str, Array] = {}
        for (signal, key, delay, bias, ns, noisy, res), rng in zip(self._consts, self._rng,
                                                                     strict=True):
            y = self._hist[signal].at(t - delay)
            y = y + bias
            if noisy:
                y = y + ns * rng.standard_normal(y.shape)
            if res > 0:
                y = res * np.round(y / res)
            out[key] = np.asarray(y, dtype=float)
        return out
