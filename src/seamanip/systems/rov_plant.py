"""Paper 000's assembled ROV (:class:`~seamanip.systems.rov_system.ROVSystem`) as a ``System``.

:class:`RovPlant` gives the run loop (:func:`seamanip.sim.loop.simulate`) what it needs of
the hull + platform + thrusters + tether + winch model (paper 000's Fig. 2):

* a named state layout (``hull.position``, ``hull.quaternion``, ``hull.twist``,
  ``thrusters``, ``joints.q``, ``joints.qd``, ``servo.integral``, ``joints.current``,
  ``winch``, ``tether.nodes``);
* inputs ``u`` (the paper's ``u_PMP``, each in [-1, 1]) and, when the platform has
  no servo (``ROVSystem.controller is None``), ``V_joint`` (joint-motor voltages within
  the drives' bus voltage), so a controller in the loop drives the joints;
* ``rhs`` (the coupled equations, :func:`~seamanip.systems.rov_system.evaluate`) for the
  adaptive mode, with the friction stick-band entries as events;
* ``advance(t, x, u, H)``: one macro step of the multirate scheme (hull, platform, thrusters
  and winch by RK4 at ``H``; the tether sub-cycled with the impulse exchange of
  :mod:`seamanip.sim.multirate`) through the reference functions
  (``implementation="reference"``), or through the compiled block kernels
  (``implementation="fast"``, :mod:`seamanip.vehicles.coupled_kernels`), which also give
  ``advance_span(t, x, u, H, n)``: ``n`` macro steps with the inputs held in one compiled
  call, which the run loop uses between controller ticks and output samples; both
  implementations are the same scheme, tested equal to 1e-9;
* ``max_stable_step()``: RK4's real-axis bound ``2.785 / |lambda|_max`` of the non-sub-cycled
  part, from a finite-difference Jacobian of its right-hand side at the reference state
  (voltages held, tether loads held), with :meth:`RovPlant.stability_limit` naming the block
  whose mode sets it.

The servo (``ROVSystem.controller``, a :class:`~seamanip.systems.rov_system.JointController`)
is a block of the plant: the drives' own position loop (continuous PID + model
feed-forward in the adaptive mode, sampled at the macro step in the multirate mode). Without
it the joints take voltages from controllers in the loop (e.g.
:class:`seamanip.control.stabilise.CameraStabiliser`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seamanip import frames as fr
from seamanip.kinematics.chain import tool_pose
from seamanip.sim import multirate as mr
from seamanip.sim.sanity import SanityChecked
from seamanip.sim.stability import StepBound, rk4_step_bound
from seamanip.sim.system import Block, Input, StateLayout
from seamanip.systems import rov_system as rs
from seamanip.tether import lumped_mass as tl
from seamanip.tether.integrate import auto_dt

Array = NDArray[np.float64]

__all__ = ["RovPlant", "rov_outputs"]

def rov_outputs(system: rs.ROVSystem, x: ArrayLike) -> dict[str, Array]:
    """True signals of the assembled system at state ``x`` (what sensors can measure).

    Computed in one compiled call (:func:`seamanip.systems.signal_kernels.rov_signals`;
    the numpy reference is :func:`rov_outputs_reference`, tested equal to 1e-14).

    Parameters
    ----------
    system : ROVSystem
        The assembled hull + platform (+ tether) system.
    x : array_like
        Its state vector (layout :attr:`ROVSystem.layout`).

    Returns
    -------
    dict
        ``hull_quat, hull_rpy (= "rpy"), hull_rate (body), position_ned, q, qd,
        camera_quat, camera_rpy`` (ZYX of the camera axes X optical / Y up / Z starboard in
        NED), ``camera_position`` (NED).
    """
    from seamanip.dynamics.kernels import pack_chain
    from seamanip.systems.signal_kernels import rov_signals

    L = system.layout
    chain = system.rmp.chain
    n = chain.n
    x = np.ascontiguousarray(x, dtype=float)
    out = np.empty(23 + 2 * n)
    rov_signals(pack_chain(chain), np.ascontiguousarray(chain.tool, dtype=float), x,
                L.pos.start, L.quat.start, L.nu.start, L.q.start, L.qd.start, out)
    rpy = out[4:7]
    return {"hull_quat": out[0:4], "hull_rpy": rpy, "rpy": rpy, "hull_rate": out[7:10],
            "position_ned": out[10:13], "q": out[23:23 + n], "qd": out[23 + n:],
            "camera_quat": out[13:17], "camera_rpy": out[17:20],
            "camera_position": out[20:23]}


def rov_outputs_reference(system: rs.ROVSystem, x: ArrayLike) -> dict[str, Array]:
    """Numpy reference of :func:`rov_outputs` (the same signals; tested equal).

    True signals of the assembled system at state ``x`` (what sensors can measure).

    Parameters
    ----------
    system : ROVSystem
        The assembled hull + platform (+ tether) system.
    x : array_like
        Its state vector (layout :attr:`ROVSystem.layout`).

    Returns
    -------
    dict
        ``hull_quat, hull_rpy (= "rpy"), hull_rate (body), position_ned, q, qd,
        camera_quat, camera_rpy`` (ZYX of the camera axes X optical / Y up / Z starboard in
        NED), ``camera_position`` (NED).
    """
    L = system.layout
    x = np.asarray(x, float)
    qt = fr.quat_normalize(x[L.quat])
    R = fr.quat_to_matrix(qt)
    q = x[L.q]
    T = tool_pose(system.rmp.chain, q)  # kinematics.chain: the numpy forward kinematics
    Rc = R @ T[:3, :3]
    rpy = fr.matrix_to_rpy(R)
    return {"hull_quat": qt, "hull_rpy": rpy, "rpy": rpy, "hull_rate": x[L.nu][3:].copy(),
            "position_ned": x[L.pos].copy(), "q": q.copy(), "qd": x[L.qd].copy(),
            "camera_quat": fr.matrix_to_quat(Rc), "camera_rpy": fr.matrix_to_rpy(Rc),
            "camera_position": x[L.pos] + R @ T[:3, 3]}


def _named_layout(system: rs.ROVSystem) -> StateLayout:
    L = system.layout
    spec = [
        ("hull.position", L.pos, "m", "hull origin, NED"),
        ("hull.quaternion", L.quat, "1", "hull attitude, scalar-first quaternion FRD->NED"),
        ("hull.twist", L.nu, "mixed", "hull body twist [u, v, w, p, q, r] (m s-1, rad s-1)"),
        ("thrusters", L.thr, "mixed", "thruster motor states (shaft speeds rad s-1, currents A)"),
        ("joints.q", L.q, "rad", "platform joint angles"),
        ("joints.qd", L.qd, "rad s-1", "platform joint rates"),
        ("servo.integral", L.ie, "rad s", "joint servo: integral of the position error"),
        ("joints.current", L.cur, "A", "joint motor currents (dynamic electrics)"),
        ("winch", L.winch, "mixed", "winch [drum speed rad s-1, free length m, integrator]"),
        ("tether.nodes", L.tether, "mixed", "free tether nodes [r (m), v (m s-1)], NED"),
    ]
    spec.sort(key=lambda s: s[1].start)
    return StateLayout([Block(n, s.stop - s.start, u, d) for n, s, u, d in spec])


class RovPlant(SanityChecked, StepBound):
    """The assembled ROV as a :class:`~seamanip.sim.system.System` (module docstring).

    Parameters
    ----------
    system : ROVSystem
        The model.
    q_ref : callable, optional
        ``t -> (q_d, qd_d, qdd_d)``: the servo's joint reference (needed with a servo).
    u0 : array_like, optional
        Thruster signals held until a controller writes ``u`` (default 0).
    implementation : {"fast", "reference"}
        Fixed-step mode: ``"fast"`` runs the macro steps through the compiled kernels of
        the blocks (:func:`seamanip.vehicles.coupled_kernels.run_multirate`, whole
        stretches per call, :meth:`advance_span`); ``"reference"`` through
        :func:`~seamanip.systems.rov_system.evaluate` and the tether's numpy functions,
        one macro step per call. Both are the same scheme (tested equal to 1e-9). The
        adaptive mode (:meth:`rhs`) always uses the reference functions.
    winch_subcycle : bool
        Integrate the winch with the tether in its sub-cycle (fast implementation) rather
        than in the macro step; removes the winch drum mode from the macro-step bound.
    tether_courant : float
        Tether sub-step as a fraction of its stable RK4 step (<= 1).
    x_ref : array_like, optional
        Reference state of :meth:`max_stable_step` (default: the system's initial state
        at the origin).
    """

    def __init__(self, system: rs.ROVSystem, q_ref: Callable | None = None,
                 u0: ArrayLike | None = None, *, implementation: str = "fast",
                 winch_subcycle: bool = False, tether_courant: float = 1.0,
                 x_ref: ArrayLike | None = None) -> None:
        if implementation not in ("fast", "reference"):
            raise ValueError(f"RovPlant: implementation = {implementation!r}; allowed 'fast' "
                             "or 'reference'")
        if system.controller is not None and q_ref is None:
            raise ValueError("RovPlant: a platform with a servo needs its joint reference "
                             "q_ref")
        self.model = system
        self.L = system.layout
        self.layout = _named_layout(system)
        zero3 = np.zeros(system.rmp.n)
        self.q_ref = q_ref or (lambda t: (zero3, zero3, zero3))
        self.has_reference = q_ref is not None
        n_thr = len(system.hull.rov.thrusters)
        u0 = np.zeros(n_thr) if u0 is None else np.asarray(u0, float)
        ins = [Input("u", (n_thr,), "1", -1.0, 1.0, u0,
                     "thruster control signals (paper 000's u_PMP)")]
        self.voltage_mode = system.controller is None
        if self.voltage_mode:
            V_sup = np.array([d.motor.V_supply for d in system.rmp.drives])
            ins.append(Input("V_joint", (system.rmp.n,), "V", -V_sup, V_sup, None,
                             "platform joint motor voltages"))
        self.inputs = tuple(ins)
        self.implementation = implementation
        self.fast = implementation == "fast"
        if winch_subcycle and not (self.fast and system.winch is not None):
            raise ValueError("RovPlant: winch_subcycle needs implementation 'fast' and a "
                             "winch")
        self.winch_subcycle = winch_subcycle
        if not 0.0 < tether_courant <= 1.0:
            raise ValueError(f"RovPlant: tether_courant = {tether_courant!r}; allowed "
                             "0 < tether_courant <= 1")
        self.courant = float(tether_courant)
        self._x_ref = None if x_ref is None else np.asarray(x_ref, float)
        self._bound: tuple[float, str] | None = None
        self.last_advance_info: dict[str, int] = {}
        self._ck: Any = None
        if self.fast:
            from seamanip.vehicles import coupled_kernels as ck

            self._ck = ck
            self._pk = ck.pack_rov_system(system)
            self._q_ref_vectorised = self.has_reference and _broadcasts(self.q_ref,
                                                                         system.rmp.n)
        # the run loop steps the reference path one macro step at a time
        self.advance_span = self._advance_span if self.fast else None

    # ------------------------------------------------------------------ protocol
    def prepare(self, method: str) -> None:
        """Before a timed run: load (or compile, saying so) the kernels; the step bound.

        Parameters
        ----------
        method : str
            The run loop's mode; the fixed mode uses the compiled kernels.

        Returns
        -------
        None
        """
        if method == "fixed":
            if self.fast:
                self._ck.ensure_loaded(self._pk, self.layout.size)
                if self.model.controller is not None:
                    # the kernels of the outputs (checkpoints, results) load now, not in
                    # the timed run
                    from seamanip.systems.rov_outputs import decompose_many

                    x = self._reference_state()
                    u0 = self.inputs[0].default
                    decompose_many(self.model, [0.0], x[None, :],
                                   rs.Commands(self.q_ref, lambda t: u0))
            self._stability()

    def _commands(self, u: Mapping[str, Array]) -> rs.Commands:
        uu = u["u"]
        return rs.Commands(self.q_ref, lambda t: uu)

    def rhs(self, t: float, x: Array, u: Mapping[str, Array]) -> Array:
        """The coupled equations (adaptive mode; the tether, if any, in the state).

        Parameters
        ----------
        t : float
            Time [s].
        x : ndarray
            State.
        u : mapping
            ``u`` (and ``V_joint`` without a servo).

        Returns
        -------
        ndarray
        """
        V = u["V_joint"] if self.voltage_mode else None
        return rs.evaluate(self.model, t, x, self._commands(u), voltage=V).dx

    def outputs(self, t: float, x: Array, u: Mapping[str, Array]) -> dict[str, Array]:
        """:func:`rov_outputs` at ``x``.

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
        """
        return rov_outputs(self.model, x)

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

    def events(self) -> list:
        """Entering a joint's friction stick band (the one discontinuity of the friction law).

        Returns
        -------
        list of callable
        """
        if not self.model.friction:
            return []
        evs = []
        i0 = self.L.qd.start
        for j, d in enumerate(self.model.rmp.drives):
            vt = d.friction.v_tol

            def ev(t: float, x: Array, j: int = j, vt: float = vt) -> float:
                return x[i0 + j] ** 2 - vt * vt

            ev.terminal = True  # type: ignore[attr-defined]
            ev.direction = -1.0  # type: ignore[attr-defined]
            evs.append(ev)
        return evs

    def on_event(self, t: float, x: Array, i: int) -> Array:
        """Restart strictly inside the stick band of every joint at its edge.

        Parameters
        ----------
        t : float
            Event time [s].
        x : ndarray
            State at the event.
        i : int
            Which event.

        Returns
        -------
        ndarray
        """
        x = np.array(x)
        for j, d in enumerate(self.model.rmp.drives):
            k = self.L.qd.start + j
            if abs(x[k]) <= d.friction.v_tol * (1 + 1e-6):
                x[k] *= 1.0 - 1e-9
        return x

    # ------------------------------------------------------------------ step bound
    def _mech_rhs_held(self, x: Array, V: Array, TF: tuple | None) -> Array:
        cmd = rs.Commands(self.q_ref, lambda t: np.zeros(len(self.model.hull.rov.thrusters)))
        return rs.evaluate(self.model, 0.0, x, cmd, voltage=V, tether_force=TF).dx

    def _reference_state(self) -> Array:
        if self._x_ref is not None:
            return self._x_ref.copy()
        return rs.initial_state(self.model, (0.0, 0.0, 10.0))

    def _stability(self) -> tuple[float, str]:
        if self._bound is not None:
            return self._bound
        s = self.model
        L = self.L
        x = self._reference_state()
        TF = None
        if s.tether is not None:
            inp = rs._tether_inputs(s, x[L.pos], fr.quat_to_matrix(x[L.quat]), x[L.nu], x=x)
            el = tl.end_loads(s.tether, x[L.tether], inp)
            TF = (el.bottom_force, el.bottom_mass, el.top_tension)
        V = np.zeros(s.rmp.n)
        # the macro step integrates everything but the tether (and the winch if sub-cycled)
        idx = [i for i in range(L.mech.stop) if not (L.ie.start <= i < L.ie.stop)]
        if self.winch_subcycle:
            idx = [i for i in idx if not (L.winch.start <= i < L.winch.stop)]
        bound, block, lmax = rk4_step_bound(lambda xx: self._mech_rhs_held(xx, V, TF), x, idx,
                                            lambda i: self.layout.block_of(i).name)
        self._bound = (bound, f"the {block} mode, |lambda| = {lmax:.0f} 1/s" if block else "")
        return self._bound



    # ------------------------------------------------------------------ macro step
    def _m_sub(self, H: float, length: float | None) -> tuple[int, float]:
        m = max(2, int(np.ceil(H / (auto_dt(self.model.tether, "rk4", length) * self.courant))))
        m += m % 2
        return m, H / m

    def advance(self, t: float, x: Array, u: Mapping[str, Array], H: float) -> Array:
        """One multirate macro step with the inputs held.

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
        if self.fast:
            return self._advance_span(t, x, u, H, 1)[0]
        return self._advance_reference(t, x, u, H)

    def _advance_span(self, t: float, x: Array, u: Mapping[str, Array], H: float,
                      n_steps: int, per_out: int | None = None, *,
                      chain: tuple | None = None, loop_args: tuple | None = None) -> Array:
        """``n_steps`` macro steps with the inputs held, in one compiled call.

        The scheme of :meth:`advance` through
        :func:`seamanip.vehicles.coupled_kernels.run_multirate` (the block kernels composed:
        hull, thrusters, platform CRBA + bias with the stick-slip solve, joint drives and
        servo, winch, the tether's compiled sub-cycle): ``plant.advance_span``, which is
        None for ``implementation="reference"``.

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
            Return the state every ``per_out`` steps (default: only the last); must divide
            ``n_steps``.
        chain : tuple, optional
            ``(TOPC, W, wdepth, t_start, LOG)`` of :func:`run_multirate` for a system
            composing this one (a moving tether top, waves on the tether, a load log);
            default :data:`~seamanip.vehicles.coupled_kernels.NO_CHAIN`.
        loop_args : tuple, optional
            The packed system (default: this plant's ``CoupledPack.loop_args``; a composing
            system may pass it with another winch command).

        Returns
        -------
        ndarray (n_steps // per_out, size)
            States after steps ``per_out, 2 per_out, ..., n_steps`` (quaternion
            normalised). If the tether's state became non-finite (a step above its
            stability limit), the rows from the failing step on carry the last finite
            state with the tether block set to NaN, for the run loop's blow-up check to
            report.

        Raises
        ------
        ValueError
            A thruster signal outside [-1, 1] or not finite.
        RuntimeError
            A singular coupled mass matrix.
        """
        ck, pk, s = self._ck, self._pk, self.model
        if chain is not None and self.winch_subcycle:
            # the winch's sub-cycle takes a fixed top in still water (run_multirate)
            raise ValueError("RovPlant: a moving top, waves or a load log need "
                             "winch_subcycle=False")
        per_out = n_steps if per_out is None else int(per_out)
        n_rows = n_steps // per_out
        m = 2 * n_steps + 1
        U = np.empty((m, pk.tp.shape[0]))
        U[:] = u["u"]
        QR = self._sample_q_ref(t, n_steps, H)
        n = s.rmp.n
        V_in = (np.array(u["V_joint"], dtype=float) if self.voltage_mode
                else np.zeros(n))
        X = np.empty((n_rows, x.size))
        st, done, _, n_teth = ck.run_multirate(
            *(pk.loop_args if loop_args is None else loop_args), np.array(x, dtype=float),
            int(n_steps), float(H), per_out,
            self.courant, self.winch_subcycle, U, QR, X, V_in, self.voltage_mode,
            *(ck.NO_CHAIN if chain is None else chain))
        self.last_advance_info = {"tether_substeps": int(n_teth)}
        if st == 0:
            return X
        t_fail = t + done * H
        if st < 100:
            th = s.hull.rov.thrusters[st - 1]
            raise ValueError(f"RovPlant: thruster '{th.name}' signal u = "
                             f"{U[2 * done, st - 1]!r} at t = {t_fail:.6g} s; allowed: "
                             "finite, -1 <= u <= 1")
        if st == 200:  # the tether diverged: hand the run loop a non-finite tether block
            k = done // per_out
            last = X[k - 1].copy() if k else np.array(x, dtype=float)
            last[self.L.tether] = np.nan
            X[k:] = last
            return X
        raise RuntimeError(f"RovPlant: singular coupled mass matrix at t = {t_fail:.6g} s "
                           f"(kernel status {st})")

    def mech_rhs(self, t: float, xm: Array, u_thr: Array, V: Array | None = None,
                 TF: tuple | None = None) -> tuple[Array, Array, Array | None]:
        """The coupled equations of the non-tether state (for systems composing this one).

        :func:`seamanip.vehicles.coupled_kernels.coupled_rhs` (compiled implementation) or
        :func:`~seamanip.systems.rov_system.evaluate` (reference), tested equal to 1e-12.

        Parameters
        ----------
        t : float
            Time [s] (the servo's joint reference is read at ``t``).
        xm : ndarray
            The state without the tether's nodes (``layout`` up to ``tether.nodes``).
        u_thr : ndarray
            Thruster signals.
        V : ndarray, optional
            Held joint voltages; None runs the servo.
        TF : tuple, optional
            Tether loads ``(force on the vehicle (NED), end mass matrix, top tension)``.

        Returns
        -------
        dx : ndarray
            Time derivative of ``xm``.
        V : ndarray
            The joint voltages used.
        ie_rate : ndarray or None
            The servo integrator's rate (None with held voltages).
        """
        s = self.model
        n = s.rmp.n
        if not self.fast:
            x = np.zeros(self.L.size)
            x[:xm.size] = xm
            cmd = rs.Commands(self.q_ref, lambda tt: u_thr)
            ev = rs.evaluate(s, t, x, cmd, voltage=V, tether_force=TF)
            return (ev.dx[:xm.size], ev.voltage,
                    None if V is not None else ev.dx[self.L.ie].copy())
        pk = self._pk
        dx = np.empty(xm.size)
        aux = np.empty(4 * n + 18)
        qref = np.array(self.q_ref(t), dtype=float).reshape(3, n)
        Vv = np.zeros(n) if V is None else np.array(V, dtype=float)
        if TF is None:
            F, M, T0, on = np.zeros(3), np.zeros((3, 3)), 0.0, False
        else:
            F, M, T0, on = (np.array(TF[0], dtype=float), np.array(TF[1], dtype=float),
                            float(TF[2]), True)
        st = self._ck.coupled_rhs(*pk.rhs_args, np.array(xm, dtype=float),
                                  np.array(u_thr, dtype=float), qref, Vv, V is None, F, M,
                                  T0, on, dx, aux)
        if st != 0:
            raise RuntimeError(f"RovPlant: the coupled right-hand side failed at t = {t:.6g} s "
                               f"(kernel status {st}: 1-99 a thruster signal outside [-1, 1], "
                               "100+ a singular mass matrix)")
        return dx, Vv, (aux[:n].copy() if V is None else None)

    def _sample_q_ref(self, t: float, n_steps: int, H: float) -> Array:
        """Joint references at the half-steps ``t + j H / 2`` (as the kernel reads them)."""
        m = 2 * n_steps + 1
        n = self.model.rmp.n
        QR = np.zeros((m, 3, n))
        if not self.has_reference:
            return QR
        T = self._ck.half_step_times(t, n_steps, H)
        if self._q_ref_vectorised:
            for r, v in enumerate(self.q_ref(T[:, None])):
                QR[:, r] = v
            return QR
        for j in range(m):
            QR[j] = self.q_ref(float(T[j]))
        return QR

    def _advance_reference(self, t: float, x: Array, u: Mapping[str, Array], H: float
                           ) -> Array:
        s = self.model
        L = self.L
        tm = s.tether
        ms = L.mech
        commands = self._commands(u)
        Vh = u["V_joint"] if self.voltage_mode else None
        TF0 = None
        ports = None
        if tm is not None:
            Lw, Lwd = rs._length(s, x)
            m_sub, h = self._m_sub(H, Lw)
            cur = rs._current_ned(s, float(x[2]))
            p_a, v_a, _ = rs._point_kinematics(s, x, np.zeros_like(x), L)

            def inputs(p: Array, v: Array, sub: float) -> tl.TetherInputs:
                return tl.TetherInputs(s.tether_top, bottom_pos=p, bottom_vel=v, current=cur,
                                       length=None if Lw is None else Lw + Lwd * sub,
                                       length_rate=Lwd)

            el = tl.end_loads(tm, x[L.tether], inputs(p_a, v_a, 0.0))
            TF0 = (el.bottom_force, el.bottom_mass, el.top_tension)
        ev0 = rs.evaluate(s, t, x, commands, voltage=Vh, tether_force=TF0)
        V = ev0.voltage
        ie_rate = ev0.dx[L.ie]

        def mech(tt: float, xm: Array, TF: tuple | None) -> Array:
            xf = x.copy()
            xf[ms] = xm
            return rs.evaluate(s, tt, xf, commands, voltage=V, tether_force=TF).dx[ms]

        if tm is not None:
            p0, v0, a0 = rs._point_kinematics(s, x, ev0.dx, L)

            def bc(sub: float) -> tl.TetherInputs:
                return inputs(p0 + v0 * sub + 0.5 * a0 * sub * sub, v0 + a0 * sub, sub)

            ports = mr.SubcycledLoads(*rs.subcycle_tether(tm, x[L.tether], bc, h, m_sub,
                                                          TF0[1]))
            self.last_advance_info = {"tether_substeps": m_sub}
        xm_new, _ = mr.exchange_step(mech, t, x[ms], H, ev0.dx[ms], ports)
        if not self.voltage_mode:
            xm_new[L.ie] = x[L.ie] + H * ie_rate  # the servo's discrete integrator
        x = x.copy()
        x[ms] = xm_new
        if ports is not None:
            x[L.tether] = ports.y
        return x


def _broadcasts(q_ref: Callable, n: int) -> bool:
    """Whether ``q_ref`` accepts a column of times and equals its scalar calls (1e-13)."""
    from seamanip.vehicles.coupled_kernels import on_times

    T = np.array([0.0, 0.37, 1.9, 7.3, 41.0])
    return on_times(q_ref, T, (3, n)) is not None
