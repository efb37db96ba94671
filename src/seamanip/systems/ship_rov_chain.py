"""The chain ship -> crane tip -> winch and umbilical -> ROV -> camera as one ``System``.

Issue 14's chain, assembled from the validated blocks of ``docs/ship_rov_chain.md``:

* **ship** (paper 001's hull, shipped database, JONSWAP sea, Cummins motions with the
  declared station keeping of :mod:`seamanip.ship.station_keeping`) computed **up front**
  for the whole run (:func:`ship_tip_record`): the Cummins memory needs the velocity
  history and the hull does not depend on the rest of the chain. **One-way coupling,
  declared**: the umbilical's pull (kN) on the ~600 t ship is neglected;
* **crane tip** (:mod:`seamanip.ship.crane`): its NED motion from the ship's with the
  lever arm, sampled at the ship's step and interpolated with the cubic Hermite of the
  samples (position and velocity; :func:`seamanip.tether.kernels.hermite_coefficients`),
  the acceleration linearly between samples (for the compensator's rod);
* **winch at the tip** (declared: no sheave, no deck winch): paper 000's TW block
  (:mod:`seamanip.actuators.winch`) in the hull's macro step, in one of three modes:
  ``"fixed"`` (the winch keeps the free length: paper 000 case 2's winch), ``"passive"``
  (the same winch with a gas-spring heave compensator in series at the tip,
  :mod:`seamanip.actuators.heave_compensator`: the line's top is ``tip + s e_z``),
  ``"active"`` (the winch's speed loop takes the drum-speed input ``winch_speed`` that a
  controller in the run loop writes,
  :class:`seamanip.control.heave_compensation.WinchSpeedController`, from the tip's
  measured vertical velocity, a motion-sensor model with noise, bias and delay); the
  speed input also serves the lowering phase (payout);
* **umbilical**: the lumped-mass tether (:mod:`seamanip.tether`) from the line's top
  (on the tip) to the vehicle, with the **same wave components** as the ship in its
  Morison loads (splash zone, :mod:`seamanip.tether.splash_zone`; nodes above the
  instantaneous surface are dry). Seabed contact is not modelled in the scenarios (the
  vehicle stays far above the 750 m seabed);
* **vehicle and camera**: paper 000's hull + platform (:class:`RovPlant`'s blocks,
  unchanged), with its servo or voltage inputs. The hull sees no wave kinematics
  (declared: at 60 m depth the Airy velocity of an 8-s sea is ~2 % of the surface's).

Integration: the scheme of :class:`seamanip.systems.rov_plant.RovPlant` (one explicit
multirate macro step ``H``: hull, platform, thrusters, servo and winch by RK4 at ``H``;
the tether sub-cycled at its stable step with the vehicle's attachment point extrapolated
to second order and the end loads exchanged at ``H/2`` and ``H``,
:mod:`seamanip.sim.multirate`), with the top of the tether moving along the tip's Hermite
polynomial over the macro step. With the passive compensator its rod ``[s, s']`` is
integrated **with the tether** in the sub-cycle (one RK4 on ``[tether; rod]``, the rod
driven by the line's end load ``|F_0|`` at every stage), at a sub-step no larger than the
end stop's RK4 bound (:func:`seamanip.actuators.heave_compensator.max_stable_step`).

Two implementations of the same scheme: ``"fast"`` (the compiled right-hand side of the
hull and platform, :meth:`RovPlant.mech_rhs`, and the compiled tether kernel
:func:`seamanip.tether.kernels.integrate_rk4_fixed` with the top polynomial and the
waves; with the compensator the compiled right-hand side per stage) and ``"reference"``
(:func:`seamanip.systems.rov_system.evaluate` and the tether's numpy functions); tested
equal to rounding. A calm sea with the ship held still reduces exactly to paper 000's
case 2 on a fixed top (tested against :class:`RovPlant`).

Tensions are recorded at every half macro step (:attr:`ShipRovChain.tension_log`): the
top end load ``|F_0|`` (the load at the tip), the vehicle's end load, and the first and
last segment tensions (slack when zero), so that peaks between output samples are kept.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seamanip.sim import multirate as mr
from seamanip.sim.sanity import SanityChecked
from seamanip.sim.stability import StepBound
from seamanip.sim.system import Block, Input, StateLayout
from seamanip.systems import rov_system as rs
from seamanip.systems.rov_plant import RovPlant, rov_outputs
from seamanip.tether import lumped_mass as tl
from seamanip.tether.splash_zone import SampledWaves

Array = NDArray[np.float64]

__all__ = ["TopMotion", "ShipRovChain", "ship_tip_record", "WINCH_MODES"]

#: the winch modes of the chain
WINCH_MODES = ("fixed", "passive", "active")


@dataclass(frozen=True)
class TopMotion:
    """Sampled motion of the crane tip (NED), interpolated by cubic Hermite pieces.

    Parameters
    ----------
    time : ndarray (T,)
        Sample times [s], increasing, uniformly spaced.
    position, velocity, acceleration : ndarray (T, 3)
        Tip position [m], velocity [m/s] and acceleration [m/s^2], NED.
    """

    time: Array
    position: Array
    velocity: Array
    acceleration: Array

    def __post_init__(self) -> None:
        t = np.asarray(self.time, float)
        if t.ndim != 1 or t.size < 2 or not np.all(np.diff(t) > 0):
            raise ValueError("TopMotion: time must be 1-D, increasing, with >= 2 samples")
        for n in ("position", "velocity", "acceleration"):
            a = np.asarray(getattr(self, n), float)
            if a.shape != (t.size, 3) or not np.all(np.isfinite(a)):
                raise ValueError(f"TopMotion: {n} must be finite with shape ({t.size}, 3), "
                                 f"got {a.shape}")
            object.__setattr__(self, n, a)
        object.__setattr__(self, "time", t)
        dt = np.diff(t)
        p0, p1 = self.position[:-1], self.position[1:]
        v0, v1 = self.velocity[:-1], self.velocity[1:]
        h = dt[:, None]
        dp = p1 - p0
        c2 = (3.0 * dp / h - 2.0 * v0 - v1) / h
        c3 = (-2.0 * dp / h + v0 + v1) / h**2
        object.__setattr__(self, "_c", np.stack([p0, v0, c2, c3], axis=1))  # (T-1, 4, 3)
        object.__setattr__(self, "_dt", float(np.mean(dt)))

    @classmethod
    def fixed(cls, point: ArrayLike, duration: float) -> TopMotion:
        """A tip at rest at ``point`` (a ship held still), over ``[0, duration]``.

        Parameters
        ----------
        point : array_like (3,)
            NED [m].
        duration : float
            [s], > 0.

        Returns
        -------
        TopMotion
        """
        p = np.asarray(point, float).reshape(3)
        t = np.array([0.0, float(duration) + 1.0])
        z = np.zeros((2, 3))
        return cls(t, np.tile(p, (2, 1)), z, z.copy())

    def state(self, t: float) -> tuple[Array, Array, Array]:
        """Position, velocity and acceleration at ``t`` (Hermite; acceleration linear).

        Parameters
        ----------
        t : float
            Time [s] within the record.

        Returns
        -------
        p, v, a : ndarray (3,)
        """
        T = self.time
        if not (T[0] - 1e-9 <= t <= T[-1] + 1e-9):
            raise ValueError(f"TopMotion: t = {t!r} s outside the ship record "
                             f"[{T[0]:g}, {T[-1]:g}] s")
        i = min(max(int((t - T[0]) / self._dt), 0), T.size - 2)  # type: ignore[attr-defined]
        while i > 0 and t < T[i]:
            i -= 1
        while i < T.size - 2 and t >= T[i + 1]:
            i += 1
        s = t - T[i]
        c = self._c[i]  # type: ignore[attr-defined]
        p = c[0] + s * (c[1] + s * (c[2] + s * c[3]))
        v = c[1] + s * (2.0 * c[2] + 3.0 * s * c[3])
        w = s / (T[i + 1] - T[i])
        a = (1.0 - w) * self.acceleration[i] + w * self.acceleration[i + 1]
        return p, v, a

    def positions_velocities(self, t: ArrayLike) -> tuple[Array, Array]:
        """Position and velocity at many times (:meth:`state`'s Hermite, vectorised).

        Parameters
        ----------
        t : array_like (n,)
            Times [s] within the record.

        Returns
        -------
        p, v : ndarray (n, 3)
        """
        T = self.time
        t = np.atleast_1d(np.asarray(t, float))
        if t.size and not (T[0] - 1e-9 <= t.min() and t.max() <= T[-1] + 1e-9):
            bad = t[(t < T[0] - 1e-9) | (t > T[-1] + 1e-9)][0]
            raise ValueError(f"TopMotion: t = {bad!r} s outside the ship record "
                             f"[{T[0]:g}, {T[-1]:g}] s")
        i = np.clip(np.searchsorted(T, t, side="right") - 1, 0, T.size - 2)
        s = (t - T[i])[:, None]
        c = self._c[i]  # type: ignore[attr-defined]
        p = c[:, 0] + s * (c[:, 1] + s * (c[:, 2] + s * c[:, 3]))
        v = c[:, 1] + s * (2.0 * c[:, 2] + 3.0 * s * c[:, 3])
        return p, v

    def coefficients_many(self, t: float, H: float, n: int) -> Array:
        """:meth:`coefficients` of ``n`` consecutive steps ``[t + k H, t + (k + 1) H]``.

        Parameters
        ----------
        t : float
            Start of the first step [s].
        H : float
            Step [s], > 0.
        n : int
            Steps.

        Returns
        -------
        ndarray (n, 4, 3)
        """
        if not H > 0:
            raise ValueError(f"TopMotion.coefficients_many: H = {H!r}; allowed > 0.")
        p, v = self.positions_velocities(t + H * np.arange(n + 1))
        p0, v0, p1, v1 = p[:-1], v[:-1], p[1:], v[1:]
        dp = p1 - p0
        c2 = (3.0 * dp / H - 2.0 * v0 - v1) / H
        c3 = (-2.0 * dp / H + v0 + v1) / H**2
        return np.ascontiguousarray(np.stack([p0, v0, c2, c3], axis=1))

    def coefficients(self, t: float, H: float) -> Array:
        """Cubic Hermite of the tip over ``[t, t + H]`` in the local time ``s`` (rows c0..c3).

        Inside one sample interval this is the sample interval's own cubic.

        Parameters
        ----------
        t : float
            Start [s].
        H : float
            Length [s].

        Returns
        -------
        ndarray (4, 3)
        """
        from seamanip.tether.kernels import hermite_coefficients

        p0, v0, _ = self.state(t)
        p1, v1, _ = self.state(t + H)
        return hermite_coefficients(p0, v0, p1, v1, H)


def _poly(c: Array, s: float) -> tuple[Array, Array]:
    p = c[0] + s * (c[1] + s * (c[2] + s * c[3]))
    v = c[1] + s * (2.0 * c[2] + 3.0 * s * c[3])
    return p, v


def ship_tip_record(db, sea, tip, duration: float, *, lead_in: float = 100.0,
                    dt: float = 0.05, roll_damping_ratio: float = 0.05,
                    station_keeping=None, ramp_time: float = 30.0,  # noqa: ANN001
                    should_stop: Callable[[], bool] | None = None):  # noqa: ANN201
    """The ship's Cummins motion up front and the crane tip's motion from it.

    Station keeping (:class:`seamanip.ship.station_keeping.StationKeeping`, default
    periods) acts as external stiffness and damping matrices (exact). The record is
    shifted so that the chain's ``t = 0`` is the ship's ``t = lead_in`` (past the ramp and
    the start transient); the wave field's phases are shifted by ``omega * lead_in`` so
    that the tether sees the same sea at the same instant.

    Parameters
    ----------
    db : HydroDatabase
        The ship's database (:func:`seamanip.ship.rao.load_hydro_database`).
    sea : WaveComponents
        The sea (:func:`seamanip.waves.sea.synthesise`).
    tip : CraneTip
        The overboarding point.
    duration : float
        Chain run length [s].
    lead_in : float
        Ship time discarded before the chain starts [s] (> ``ramp_time``).
    dt : float
        Cummins step [s].
    roll_damping_ratio : float
        Added linear roll damping (fraction of critical).
    station_keeping : StationKeeping, optional
        Default ``StationKeeping()``.
    ramp_time : float
        Ramp of the wave excitation [s].
    should_stop : callable, optional
        Polled during the Cummins integration (Ctrl-C).

    Returns
    -------
    top : TopMotion
        Tip motion on ``[-dt, duration + 1 s]`` (chain time).
    field : WaveField
        The same components in NED, phases shifted to chain time.
    ship : xarray.Dataset
        The ship motion (NED/FRD, chain time).

    Raises
    ------
    seamanip.ship.cummins.SimulationStopped
        When ``should_stop()`` turned True during the ship motion.
    """
    from seamanip.ship.crane import tip_motion
    from seamanip.ship.cummins import build_cummins_model, simulate, to_ned_frd
    from seamanip.ship.station_keeping import StationKeeping, station_keeping_matrices
    from seamanip.tether.splash_zone import WaveField

    if not lead_in > ramp_time:
        raise ValueError(f"ship_tip_record: lead_in = {lead_in!r} s; allowed > ramp_time = "
                         f"{ramp_time!r} s")
    K, D = station_keeping_matrices(station_keeping or StationKeeping(), db)
    model = build_cummins_model(db, dt=dt, roll_damping_ratio=roll_damping_ratio,
                                stiffness_ext=K, damping_ext=D)
    ds = to_ned_frd(simulate(model, lead_in + duration + 2.0, sea, ramp_time=ramp_time,
                             should_stop=should_stop))
    ds = ds.assign_coords(time=ds["time"].values - lead_in)
    ds = ds.sel(time=ds["time"] >= -dt - 1e-9)
    tm = tip_motion(tip, ds)
    top = TopMotion(tm.time, tm.position, tm.velocity, tm.acceleration)
    f = WaveField.from_sea(sea)
    field = WaveField(f.amplitude, f.omega, f.k, np.mod(f.phase + f.omega * lead_in,
                                                        2 * np.pi), f.direction, f.depth)
    return top, field, ds


class ShipRovChain(SanityChecked, StepBound):
    """Paper 000's tethered ROV hanging from a moving crane tip (module docstring).

    Parameters
    ----------
    system : ROVSystem
        Vehicle, platform, tether and winch (a winch and a tether are required); its
        ``tether_top`` must be the tip at ``t = 0`` (the initial state and the step bound
        use it). With ``winch_input`` build it with a speed-mode ``winch_command`` (the
        step bound then holds the speed loop).
    top : TopMotion
        The crane tip's motion.
    waves : WaveField, optional
        Incident waves on the tether (None: still water on every node, paper 000's case).
    compensator : PassiveHeaveCompensator, optional
        In series at the tip (winch mode ``"passive"``).
    winch_input : bool
        The winch takes the input ``winch_speed`` (drum speed reference, rad/s; modes
        ``"active"`` and payout); else it runs its own command (``system.winch_command``,
        default: keep the initial length).
    q_ref, u0 : optional
        As :class:`RovPlant`.
    implementation : {"fast", "reference"}
        See the module docstring.
    tether_courant : float
        Tether sub-step as a fraction of its stable step.
    x_ref : array_like, optional
        Reference state of the step bound (the vehicle part).
    wave_kinematics : {"sampled", "every_stage"}
        How the umbilical's nodes see the waves: sampled at the start and the end of each
        macro step, linear in time between (:class:`seamanip.tether.splash_zone.SampledWaves`,
        second order in the step; the default), or the Airy sum at every RK4 stage of the
        sub-cycle (about 20 times the cost at a 10 ms macro step).
    """

    def __init__(self, system: rs.ROVSystem, top: TopMotion, *, waves=None,  # noqa: ANN001
                 compensator=None, winch_input: bool = False,  # noqa: ANN001
                 q_ref: Callable | None = None, u0: ArrayLike | None = None,
                 implementation: str = "fast", tether_courant: float = 1.0,
                 x_ref: ArrayLike | None = None, wave_kinematics: str = "sampled") -> None:
        if system.tether is None or system.winch is None:
            raise ValueError("ShipRovChain: the chain needs a tether and a winch at the tip")
        if wave_kinematics not in ("sampled", "every_stage"):
            raise ValueError(f"ShipRovChain: wave_kinematics = {wave_kinematics!r}; allowed "
                             "'sampled' or 'every_stage'")
        self.wave_kinematics = wave_kinematics
        if implementation not in ("fast", "reference"):
            raise ValueError(f"ShipRovChain: implementation = {implementation!r}; allowed "
                             "'fast' or 'reference'")
        self.rov = RovPlant(system, q_ref, u0, implementation=implementation,
                            tether_courant=tether_courant, x_ref=x_ref)
        self.model = system
        self.L = system.layout
        self.top = top
        self.waves = waves
        self.compensator = compensator
        self.winch_input = bool(winch_input)
        self.fast = self.rov.fast
        self.q_ref = self.rov.q_ref
        self.voltage_mode = self.rov.voltage_mode
        n = self.L.size
        blocks = list(self.rov.layout.blocks)
        self._ic = slice(n, n)
        if compensator is not None:
            blocks.append(Block("compensator", 2, "mixed",
                                "heave compensator rod [stroke s (m), rate (m s-1)]"))
            self._ic = slice(n, n + 2)
            from seamanip.actuators.heave_compensator import max_stable_step

            self._h_phc = max_stable_step(compensator)
        self.layout = StateLayout(blocks)
        ins = list(self.rov.inputs)
        if self.winch_input:
            from seamanip.control.heave_compensation import ActiveHeaveCompensation, _omega_lim

            lim = _omega_lim(ActiveHeaveCompensation(), system.winch)
            ins.append(Input("winch_speed", (1,), "rad s-1", -lim, lim, 0.0,
                             "winch drum speed reference (positive pays out)"))
        self.inputs = tuple(ins)
        #: per macro step: end time, max and min of the tip's end load, max and min of the
        #: vehicle's end load, min of the first and of the last segment tension [s, N]
        self.tension_log: list[tuple[float, ...]] = []
        self.last_advance_info: dict[str, int] = {}
        # compiled stretches (the run loop's fixed mode): the vehicle's kernel with the
        # tip's cubic per step and the sampled waves; the compensator's rod and the
        # every-stage waves run one macro step at a time (advance)
        spans = self.fast and compensator is None and (waves is None
                                                       or wave_kinematics == "sampled")
        self.advance_span = self._advance_span if spans else None
        if waves is not None:
            self._W = np.array(waves.packed())  # writable: one compiled specialisation
            self._wdepth = float(waves.depth)
        else:
            self._W = np.zeros((0, 6))
            self._wdepth = np.inf

    # ------------------------------------------------------------------ protocol
    def initial_state(self, x_rov: ArrayLike, compensator_state: ArrayLike | None = None
                      ) -> Array:
        """The chain's state from the vehicle system's state (and the rod's).

        Parameters
        ----------
        x_rov : array_like
            State of ``system`` (:func:`seamanip.systems.rov_system.initial_state`).
        compensator_state : array_like (2,), optional
            ``[s, s']`` (default: the static stroke under the initial top tension, at rest).

        Returns
        -------
        ndarray
        """
        x = np.asarray(x_rov, float)
        if self.compensator is None:
            return x.copy()
        if compensator_state is None:
            # the rod where the static shape put the line's top: tether_top = tip + s e_z
            s_top = float(self.model.tether_top[2] - self.top.state(0.0)[0][2])
            if not 0.0 <= s_top <= self.compensator.stroke:
                raise ValueError(f"ShipRovChain: the tether's top is {s_top:.4g} m below the "
                                 f"tip at t = 0; allowed: within the compensator's stroke "
                                 f"[0, {self.compensator.stroke:g}] m (build the system with "
                                 "tether_top = tip + s_static e_z)")
            compensator_state = (s_top, 0.0)
        return np.concatenate([x, np.asarray(compensator_state, float)])

    def _top(self, t: float, xc: Array | None) -> tuple[Array, Array]:
        p, v, _ = self.top.state(t)
        if xc is not None:
            p = p.copy()
            v = v.copy()
            p[2] += xc[0]
            v[2] += xc[1]
        return p, v

    def _end_loads(self, t: float, x: Array, xc: Array | None) -> tl.EndLoads:
        s = self.model
        L = self.L
        from seamanip import frames as fr

        p_top, v_top = self._top(t, xc)
        R = fr.quat_to_matrix(x[L.quat])
        inp = rs._tether_inputs(s, x[L.pos], R, x[L.nu], x=x)
        inp = tl.TetherInputs(p_top, v_top, inp.bottom_pos, inp.bottom_vel, inp.current,
                              inp.length, inp.length_rate, self.waves, float(t))
        return tl.end_loads(s.tether, x[L.tether], inp)

    def rhs(self, t: float, x: Array, u: Mapping[str, Array]) -> Array:  # pragma: no cover
        """Not provided: the chain runs in the fixed (multirate) mode only.

        Parameters
        ----------
        t : float
            Time [s].
        x : ndarray
            State.
        u : mapping
            Inputs.

        Returns
        -------
        ndarray
        """
        raise NotImplementedError("ShipRovChain runs with method='fixed' (its advance)")

    def outputs(self, t: float, x: Array, u: Mapping[str, Array]) -> dict[str, Array]:
        """The vehicle's signals (:func:`rov_outputs`) and the tip's and winch's.

        Parameters
        ----------
        t : float
            Time [s].
        x : ndarray
            State.
        u : mapping
            Inputs (unused).

        Returns
        -------
        dict
            :func:`rov_outputs`, ``tip_position``, ``tip_velocity`` (NED),
            ``tip_velocity_z`` (1,), ``winch_length`` (1,) [m], ``winch_line_speed`` (1,)
            [m/s].
        """
        out = rov_outputs(self.model, x)
        p, v, _ = self.top.state(t)
        w = x[self.L.winch]
        out.update({"tip_position": p, "tip_velocity": v, "tip_velocity_z": v[2:3].copy(),
                    "winch_length": w[1:2].copy(),
                    "winch_line_speed": np.array([self.model.winch.drum_radius * w[0]])})
        return out

    def normalise(self, x: Array) -> Array:
        """Unit hull quaternion.

        Parameters
        ----------
        x : ndarray
            State after a step.

        Returns
        -------
        ndarray
        """
        x[self.L.quat] /= np.linalg.norm(x[self.L.quat])
        return x

    def _stability(self) -> tuple[float, str]:
        return self.rov._stability()

    def prepare(self, method: str) -> None:
        """Before a timed run: the vehicle's kernels loaded (or compiled, saying so).

        Parameters
        ----------
        method : str
            The run loop's mode.

        Returns
        -------
        None
        """
        self.rov.prepare(method)

    # ------------------------------------------------------------------ winch
    def winch_command(self, u: Mapping[str, Array]):  # noqa: ANN201
        """The winch's command under the held inputs.

        Parameters
        ----------
        u : mapping
            Held inputs.

        Returns
        -------
        WinchCommand
        """
        from seamanip.actuators.winch import WinchCommand

        if self.winch_input:
            return WinchCommand("speed", float(np.asarray(u["winch_speed"]).reshape(-1)[0]))
        return rs._winch_cmd(self.model)

    # ------------------------------------------------------------------ macro step
    def advance(self, t: float, x: Array, u: Mapping[str, Array], H: float) -> Array:
        """One multirate macro step with the inputs held (module docstring).

        Parameters
        ----------
        t : float
            Step start [s].
        x : ndarray
            State at ``t``.
        u : mapping
            Held inputs.
        H : float
            Macro step [s].

        Returns
        -------
        ndarray
            State at ``t + H`` (quaternion not yet normalised).
        """
        from seamanip import frames as fr
        from seamanip.actuators.winch import winch_rhs

        s = self.model
        L = self.L
        tm = s.tether
        rp = self.rov
        nm = L.mech.stop
        xm = x[:nm]
        y = x[L.tether]
        phc = self.compensator
        xc = x[self._ic].copy() if phc is not None else None
        commands = rp._commands(u)
        Vh = u["V_joint"] if self.voltage_mode else None
        wcmd = self.winch_command(u) if self.winch_input else None
        winch = s.winch
        Lw, Lwd = rs._length(s, x)
        m_sub, h = rp._m_sub(H, Lw)
        if phc is not None and h > self._h_phc:
            m_sub = int(np.ceil(H / self._h_phc))
            m_sub += m_sub % 2
            h = H / m_sub
        cur = rs._current_ned(s, float(x[2]))
        topc = self.top.coefficients(t, H)
        R = fr.quat_to_matrix(x[L.quat])
        r_T = s.hull.rov.tether_point
        nu = x[L.nu]
        vp = nu[:3] + rs._cross(nu[3:], r_T)
        p_a = x[L.pos] + R @ r_T
        v_a = R @ vp
        waves = self.waves
        fast = self.fast
        from seamanip.tether import kernels as kern

        def tinp(p_top: Array, v_top: Array, pb: Array, vb: Array, Lc: float, Ldc: float,
                 tt: float) -> tl.TetherInputs:
            return tl.TetherInputs(p_top, v_top, pb, vb, cur, Lc, Ldc, waves, tt)

        p_top0, v_top0 = _poly(topc, 0.0)
        if xc is not None:
            p_top0 = p_top0 + np.array([0.0, 0.0, xc[0]])
            v_top0 = v_top0 + np.array([0.0, 0.0, xc[1]])
        if waves is not None and self.wave_kinematics == "sampled":
            r0, v0 = tl.node_state(tm, y, tinp(p_top0, v_top0, p_a, v_a, Lw, Lwd, t))
            waves = SampledWaves.sample(waves, t, H, r0, v0)
        inp0 = tinp(p_top0, v_top0, p_a, v_a, Lw, Lwd, t)
        el = kern.end_loads_fast(tm, y, inp0) if fast else tl.end_loads(tm, y, inp0)
        TF0 = (el.bottom_force, el.bottom_mass, el.top_tension)
        M_end = el.bottom_mass

        if fast:
            u_thr = np.asarray(u["u"], dtype=float)

            def mech(tt: float, xm_: Array, TF: tuple | None, V: Array | None = None
                     ) -> tuple[Array, Array, Array | None]:
                d, VV, ie = rp.mech_rhs(tt, xm_, u_thr, V, TF)
                if wcmd is not None and TF is not None:
                    d[L.winch] = winch_rhs(winch, xm_[L.winch], wcmd, TF[2])
                return d, VV, ie
        else:
            def mech(tt: float, xm_: Array, TF: tuple | None, V: Array | None = None
                     ) -> tuple[Array, Array, Array | None]:
                xf = x.copy()
                xf[:nm] = xm_
                ev = rs.evaluate(s, tt, xf, commands, voltage=V, tether_force=TF)
                d = ev.dx[:nm]
                if wcmd is not None and TF is not None:
                    d[L.winch] = winch_rhs(winch, xm_[L.winch], wcmd, TF[2])
                return d, ev.voltage, (ev.dx[L.ie] if not self.voltage_mode else None)

        k1, V, ie_rate = mech(t, xm, TF0, Vh)
        nud = k1[L.nu]
        a0 = R @ (nud[:3] + rs._cross(nud[3:], r_T) + rs._cross(nu[3:], vp))
        log = []
        xc_new = None
        if phc is None and fast:
            bot = np.array([p_a, v_a, 0.5 * a0])
            lc = np.array([Lw, Lwd])
            hr = kern.integrate_rk4_fixed(tm, y, m_sub // 2, h, top=topc, bottom=bot,
                                          length=lc, current=cur, waves=waves, t0=t)
            er = kern.integrate_rk4_fixed(tm, hr.y, m_sub - m_sub // 2, h, top=topc,
                                          bottom=bot, length=lc, current=cur,
                                          s0=(m_sub // 2) * h, waves=waves, t0=t)
            for e in (hr.loads, er.loads):
                log.append((e.top_end_load, e.bottom_end_load, e.first_segment_tension,
                            e.last_segment_tension))
            loads = mr.SubcycledLoads(er.y, (hr.loads.bottom_force, M_end,
                                             hr.loads.top_tension),
                                      (er.loads.bottom_force, M_end, er.loads.top_tension))
        else:
            yy, xc_new, lh, le, log = self._subcycle(t, y, xc, topc, p_a, v_a, a0, cur, Lw,
                                                     Lwd, h, m_sub, M_end, H, waves)
            loads = mr.SubcycledLoads(yy, lh, le)
        self.last_advance_info = {"tether_substeps": m_sub}

        def slow(tt: float, xm_: Array, TF: tuple | None) -> Array:
            return mech(tt, xm_, TF, V)[0]

        xm_new, _ = mr.exchange_step(slow, t, xm, H, k1, loads)
        if ie_rate is not None and not self.voltage_mode:
            xm_new[L.ie] = xm[L.ie] + H * ie_rate  # the servo's discrete integrator
        out = x.copy()
        out[:nm] = xm_new
        out[L.tether] = loads.y
        if xc_new is not None:
            out[self._ic] = xc_new
        if log:
            a = np.array(log)
            self.tension_log.append((t + H, float(a[:, 0].max()), float(a[:, 0].min()),
                                     float(a[:, 1].max()), float(a[:, 1].min()),
                                     float(a[:, 2].min()), float(a[:, 3].min())))
        return out

    def _top_coefficients(self, t: float, H: float, n: int) -> Array:
        """The tip's cubics of ``n`` steps from ``t``, from blocks of 1000 steps on the grid.

        The run loop's stretches are short (two steps between the camera's samples); the
        cubics of the steps ``k H`` are formed a block at a time (one vectorised call) and
        sliced, off the grid (or past the record's end) they are formed for the stretch.
        """
        k = t / H
        k0 = int(round(k))
        c = self.__dict__.get("_topc")
        if abs(k - k0) <= 1e-9 * max(1.0, abs(k)) and k0 >= 0:
            if c is None or c[0] != H or not c[1] <= k0 <= c[1] + c[2].shape[0] - n:
                n_rec = int(np.floor((self.top.time[-1] - k0 * H) / H + 1e-9))
                m = min(max(1000, n), n_rec)
                if m >= n:
                    c = (H, k0, self.top.coefficients_many(k0 * H, H, m))
                    self._topc = c
            if c is not None and c[0] == H and c[1] <= k0 <= c[1] + c[2].shape[0] - n:
                return c[2][k0 - c[1]:k0 - c[1] + n]
        return self.top.coefficients_many(t, H, n)

    def _advance_span(self, t: float, x: Array, u: Mapping[str, Array], H: float,
                      n_steps: int, per_out: int | None = None) -> Array:
        """``n_steps`` macro steps with the inputs held, in one compiled call.

        :meth:`advance`'s scheme through
        :func:`seamanip.vehicles.coupled_kernels.run_multirate` with the tip's cubic per
        step, the waves sampled at the nodes per step and the end loads logged
        (``plant.advance_span``; None with the compensator or every-stage waves).

        Parameters
        ----------
        t : float
            Time of the first step [s].
        x : ndarray
            State at ``t``.
        u : mapping
            Inputs held over the stretch.
        H : float
            Macro step [s].
        n_steps : int
            Macro steps (>= 1).
        per_out : int, optional
            Return the state every ``per_out`` steps (default: only the last).

        Returns
        -------
        ndarray (n_steps // per_out, size)
            As :meth:`RovPlant.advance_span` (a diverged tether: NaN rows from there on).
        """
        rp = self.rov
        TOPC = self._top_coefficients(t, H, n_steps)
        LOG = np.full((n_steps, 8), np.nan)
        args = None
        if self.winch_input:
            from seamanip.actuators.kernels import pack_winch

            la = list(rp._pk.loop_args)
            wp = pack_winch(self.model.winch, self.winch_command(u))
            wp.flags.writeable = False
            la[7] = wp
            args = tuple(la)
        X = rp._advance_span(t, x, u, H, n_steps, per_out,
                             chain=(TOPC, self._W, self._wdepth, float(t), LOG),
                             loop_args=args)
        self.last_advance_info = dict(rp.last_advance_info)
        ok = np.all(np.isfinite(LOG), axis=1)
        T = t + H * np.arange(1, n_steps + 1)
        for k in np.flatnonzero(ok):
            r = LOG[k]
            self.tension_log.append((float(T[k]), max(r[0], r[1]), min(r[0], r[1]),
                                     max(r[2], r[3]), min(r[2], r[3]), min(r[4], r[5]),
                                     min(r[6], r[7])))
        return X

    def _subcycle(self, t: float, y: Array, xc: Array | None, topc: Array, p_a: Array,
                  v_a: Array, a0: Array, cur: Array, Lw: float, Lwd: float, h: float,
                  m_sub: int, M_end: Array, H: float, waves):  # noqa: ANN001, ANN202
        """RK4 sub-steps of the tether (with the rod ``[s, s']`` when ``xc`` is given).

        The stages are those of :func:`seamanip.systems.rov_system.subcycle_tether`; with
        the compensator one RK4 on ``[tether; rod]``, the rod driven by ``|F_0|`` at every
        stage and by the tip's vertical acceleration, linear over the macro step. Returns
        the states, the loads at ``H/2`` and ``H`` and the end loads at every sub-step
        boundary.
        """
        from seamanip.actuators.heave_compensator import phc_rhs_scalar

        s = self.model
        tm = s.tether
        phc = self.compensator
        fast = self.fast
        from seamanip.tether import kernels as kern

        az0 = float(self.top.state(t)[2][2])
        daz = (float(self.top.state(t + H)[2][2]) - az0) / H

        def f(sub: float, yy: Array, xcc: Array | None, loads: bool
              ) -> tuple[Array, Array | None, tl.EndLoads | None]:
            pt, vt = _poly(topc, sub)
            if xcc is not None:
                pt = pt.copy()
                vt = vt.copy()
                pt[2] += xcc[0]
                vt[2] += xcc[1]
            inp = tl.TetherInputs(pt, vt, p_a + v_a * sub + 0.5 * a0 * sub * sub,
                                  v_a + a0 * sub, cur, Lw + Lwd * sub, Lwd, waves, t + sub)
            if fast:
                dy, el = kern.rhs_and_end_loads_fast(tm, yy, inp)
            elif loads or xcc is not None:
                dy, el = tl.rhs(tm, yy, inp), tl.end_loads(tm, yy, inp)
            else:
                dy, el = tl.rhs(tm, yy, inp), None
            if xcc is None:
                return dy, None, el
            dc = phc_rhs_scalar(phc, float(xcc[0]), float(xcc[1]), az0 + daz * sub,
                                el.top_end_load)
            return dy, np.array(dc), el

        def entry(el: tl.EndLoads) -> tuple[float, float, float, float]:
            return (el.top_end_load, el.bottom_end_load, el.first_segment_tension,
                    el.last_segment_tension)

        yy, cc = y, xc
        log = []
        lh = None
        for j in range(m_sub):
            s0 = j * h
            d1, e1, el1 = f(s0, yy, cc, True)
            if j > 0 and el1 is not None:
                log.append(entry(el1))  # the loads at this sub-step boundary
            d2, e2, _ = f(s0 + 0.5 * h, yy + 0.5 * h * d1,
                          None if cc is None else cc + 0.5 * h * e1, False)
            d3, e3, _ = f(s0 + 0.5 * h, yy + 0.5 * h * d2,
                          None if cc is None else cc + 0.5 * h * e2, False)
            d4, e4, _ = f(s0 + h, yy + h * d3, None if cc is None else cc + h * e3, False)
            if cc is not None:
                cc = cc + h / 6.0 * (e1 + 2.0 * e2 + 2.0 * e3 + e4)
            yy = yy + h / 6.0 * (d1 + 2.0 * d2 + 2.0 * d3 + d4)
            if j + 1 == m_sub // 2:
                el = f(s0 + h, yy, cc, True)[2]
                lh = (el.bottom_force, M_end, el.top_tension)
        el = f(m_sub * h, yy, cc, True)[2]
        log.append(entry(el))
        le = (el.bottom_force, M_end, el.top_tension)
        return yy, cc, lh, le, log


def _norm(v: Array) -> float:
    return float(np.sqrt(float(v[0]) ** 2 + float(v[1]) ** 2 + float(v[2]) ** 2))

