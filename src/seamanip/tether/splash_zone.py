"""Wave kinematics on the tether's nodes: the splash zone (issue 14's umbilical near the surface).

A tether from a crane tip to a vehicle crosses the free surface; its top nodes then feel
the waves. This module gives the lumped-mass line (:mod:`seamanip.tether.lumped_mass`, and
its compiled twin :mod:`seamanip.tether.kernels`) the incident wave field as an **input**
(no global state): a :class:`WaveField` of linear Airy components in the world NED frame,
evaluated at the nodes at the time of each evaluation.

What a node sees (implemented in ``lumped_mass.node_forces`` and ``kernels._forces``)
------------------------------------------------------------------------------------
For a **wet** node (below the instantaneous free surface, see below) with fluid velocity
``u_w`` and local fluid acceleration ``a_w`` at the node, tangent ``q``, node length
``l_i``, cross-section ``A`` and diameter ``d``:

* Morison drag on the **relative** velocity ``u = U_current + u_w - v`` (split normal /
  tangential with the same coefficients as in still water);
* Morison inertia on the fluid acceleration, Froude-Krylov plus added mass, i.e.
  ``C_M = 1 + C_a`` per direction::

      F_I = rho A l_i [(1 + Ca_n) (a_w - (q.a_w) q) + (1 + Ca_t) (q.a_w) q]

  (DNV-RP-H103, 2011, Sec. 3, lifting through the wave zone: inertia force
  ``rho V (1 + C_A) a_w`` plus drag on the relative velocity; DNV-RP-C205, 2010, sec. 6
  for slender members; MoorDyn v2's ``Line.cpp`` splits it normal/tangential the same way);
  a free-end clump body adds ``rho V_b (1 + Ca_b) a_w`` (isotropic);
* buoyancy ``rho A g l_i`` and the added mass ``rho A l_i Ca`` on the node's own
  acceleration, as in still water.

A **dry** node (above the surface) carries its weight in air ``w g l_i`` and its mass
``w l_i`` only: no buoyancy, no drag (not even from the current), no added mass, no
inertia force. The node is wet or dry as a whole: partial submergence of its length is not
modelled (declared; the surface-crossing node switches within one step).

Which surface, and the kinematics above still water (declared choice)
---------------------------------------------------------------------
Wet means **below the instantaneous linear free surface**: ``z > -eta(x, y, t)`` (NED,
``eta`` the elevation, up positive). This is what makes the splash zone: a node near
``z = 0`` is wetted by crests and left dry in troughs, so buoyancy, drag and inertia
switch on and off with the wave (the cause of the tension cycling and slack-snatch risk
of a line through the surface). Linear theory defines the kinematics only below
``z = 0``; in a crest (``-eta < z < 0``) they are taken **at z = 0** (constant vertical
extrapolation above the still-water level, the simplest of the stretching methods that
DNV-RP-C205, 2010, lists beside Wheeler's). Wheeler
stretching is not implemented (optional in the brief); for the short-period seas where
the difference matters the errors stay within a crest height. Below the seabed depth the
kinematics are taken at the seabed.

Airy kinematics (finite depth, :mod:`seamanip.waves.kinematics`, written in NED)
-------------------------------------------------------------------------------
For component ``i`` with amplitude ``a``, frequency ``w``, wavenumber ``k``, phase
``phi`` and horizontal propagation direction ``(c_x, c_y)`` (NED, unit),
``theta = w t - k (x c_x + y c_y) + phi``, ``zu = -z`` (height above still water)::

    eta = a cos(theta)
    u_h = a w ch cos(theta),      u_z(NED) = +a w sh sin(theta)
    a_h = -a w^2 ch sin(theta),   a_z(NED) = +a w^2 sh cos(theta)

with ``ch = cosh(k(zu+h))/sinh(kh)``, ``sh = sinh(k(zu+h))/sinh(kh)`` (deep water: both
``exp(k zu)``), summed over components. The same sea as
:class:`seamanip.waves.sea.WaveComponents` (Z-up: ``c = (cos beta, -sin beta)`` in NED)
through :meth:`WaveField.from_sea`, so the ship's excitation and the tether's kinematics
come from one set of components and phases.
Sampled kinematics over a macro step (:class:`SampledWaves`, declared)
---------------------------------------------------------------------
Summing the Airy components at every node at every RK4 stage of the tether's sub-cycle
(``4 m_sub`` evaluations per macro step of the coupled vehicle) costs nearly all of a
chain run's time, while the wave field changes on the scale of the wave periods (seconds)
and a macro step is ~10 ms. A caller that steps the line in macro steps ``H`` may instead
**sample** the field: elevation, velocity and acceleration at each node at the step's start
(positions ``r_0``) and at its end (the positions predicted to first order,
``r_0 + H v_0``), linear in time between. A node is wet when its *current* depth is below
the interpolated elevation, so a node crossing the surface switches at the right instant.
The error is second order in the step: ``O((w H)^2)`` in time (``7e-5`` relative for
``w = 2.4 rad/s``, ``H = 10 ms``) and ``O(k |a| H^2)`` from the predicted positions; the
chain's tests compare it with the evaluation at every stage
(``tests/systems/test_ship_rov_chain.py``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numba as nb
import numpy as np
from numpy.typing import ArrayLike, NDArray

from seamanip.waves.dispersion import wavenumber

Array = NDArray[np.float64]

__all__ = ["WaveField", "SampledWaves", "wave_kinematics_ned", "airy_points"]


@dataclass(frozen=True)
class WaveField:
    """Linear incident wave field in the world NED frame (frozen component arrays).

    Attributes
    ----------
    amplitude, omega, k, phase : ndarray, shape (M,)
        Component amplitudes [m], frequencies [rad/s] (> 0), wavenumbers [rad/m]
        (finite-depth dispersion) and phases [rad] of ``a cos(w t - k s + phi)``.
    direction : ndarray, shape (M, 2)
        Unit horizontal propagation directions ``(c_x, c_y)`` in NED (north, east).
    depth : float
        Water depth [m] (``np.inf``: deep water).
    """

    amplitude: Array
    omega: Array
    k: Array
    phase: Array
    direction: Array
    depth: float = np.inf

    def __post_init__(self) -> None:
        a, w, k, p = (np.ascontiguousarray(np.atleast_1d(getattr(self, n)), dtype=float)
                      for n in ("amplitude", "omega", "k", "phase"))
        d = np.ascontiguousarray(np.atleast_2d(self.direction), dtype=float)
        if not (a.ndim == 1 and a.shape == w.shape == k.shape == p.shape
                and d.shape == (a.size, 2)):
            raise ValueError(f"WaveField: amplitude, omega, k, phase must be 1-D of one length "
                             f"M and direction (M, 2); got {a.shape}, {w.shape}, {k.shape}, "
                             f"{p.shape}, {d.shape}.")
        if np.any(~np.isfinite(w)) or np.any(w <= 0) or np.any(k <= 0) or np.any(a < 0):
            raise ValueError("WaveField: omega and k must be finite and > 0, amplitude >= 0.")
        if not np.allclose(np.hypot(d[:, 0], d[:, 1]), 1.0, rtol=1e-9):
            raise ValueError("WaveField: direction rows must be unit vectors (c_x, c_y).")
        if not self.depth > 0:
            raise ValueError(f"WaveField: depth = {self.depth!r} m; allowed > 0 (inf: deep).")
        for n, v in (("amplitude", a), ("omega", w), ("k", k), ("phase", p), ("direction", d)):
            v.setflags(write=False)
            object.__setattr__(self, n, v)

    @classmethod
    def from_sea(cls, sea) -> WaveField:  # noqa: ANN001 - WaveComponents
        """The same sea as a :class:`seamanip.waves.sea.WaveComponents` (Z-up), in NED.

        Parameters
        ----------
        sea : WaveComponents
            Long-crested sea, heading ``beta`` counter-clockwise from +x in the Z-up frame.

        Returns
        -------
        WaveField
            Direction ``(cos beta, -sin beta)`` for every component (NED y = -Z-up y).
        """
        n = sea.n_components
        d = np.tile([np.cos(sea.heading), -np.sin(sea.heading)], (n, 1))
        return cls(np.asarray(sea.amplitude), np.asarray(sea.omega), np.asarray(sea.k),
                   np.asarray(sea.phase), d, float(sea.depth))

    @classmethod
    def regular(cls, amplitude: float, omega: float, direction_ned: float = 0.0,
                depth: float = np.inf, phase: float = 0.0, g: float = 9.81) -> WaveField:
        """One regular Airy wave ``a cos(w t - k s + phi)``.

        Parameters
        ----------
        amplitude : float
            [m].
        omega : float
            [rad/s].
        direction_ned : float
            Compass direction of propagation [rad], clockwise from north.
        depth : float
            [m] (inf: deep).
        phase : float
            [rad].
        g : float
            [m/s^2].

        Returns
        -------
        WaveField
        """
        k = float(wavenumber(np.array([omega]), depth, g)[0])
        return cls(np.array([amplitude]), np.array([omega]), np.array([k]),
                   np.array([phase]), np.array([[np.cos(direction_ned),
                                                 np.sin(direction_ned)]]), depth)

    def packed(self) -> Array:
        """Components as one (M, 6) array ``[a, w, k, phi, c_x, c_y]`` for the kernels.

        Returns
        -------
        ndarray, shape (M, 6)
        """
        c = self.__dict__.get("_packed")
        if c is None:
            c = np.ascontiguousarray(np.column_stack(
                [self.amplitude, self.omega, self.k, self.phase, self.direction]))
            c.setflags(write=False)
            object.__setattr__(self, "_packed", c)
        return c


def airy_points(field: WaveField, t: float, r: ArrayLike) -> tuple[Array, Array, Array]:
    """Elevation and fluid kinematics at points, wet or not (numpy reference).

    Parameters
    ----------
    field : WaveField
    t : float
        Time [s].
    r : array_like, shape (P, 3)
        Points [m], NED.

    Returns
    -------
    eta : ndarray, shape (P,)
        Elevation above each point's (x, y) [m], up positive.
    u, a : ndarray, shape (P, 3)
        Fluid velocity [m/s] and local acceleration [m/s^2], NED, at the point's depth
        (taken at ``z = 0`` above still water, at the seabed below it); not zeroed above
        the surface.
    """
    r = np.atleast_2d(np.asarray(r, dtype=float))
    W = field.packed()
    amp, w, k, ph, cx, cy = (W[:, j] for j in range(6))
    h = field.depth
    th = w[None, :] * t - k[None, :] * (r[:, 0:1] * cx[None, :] + r[:, 1:2] * cy[None, :]) \
        + ph[None, :]
    c, s = np.cos(th), np.sin(th)
    eta = c @ amp
    zu = np.minimum(-r[:, 2], 0.0)
    if np.isfinite(h):
        zu = np.maximum(zu, -h)
        e1 = np.exp(k[None, :] * zu[:, None])
        e2 = np.exp(-k[None, :] * (zu[:, None] + 2.0 * h))
        dm = -np.expm1(-2.0 * k * h)[None, :]
        ch, sh = (e1 + e2) / dm, (e1 - e2) / dm
    else:
        ch = np.exp(k[None, :] * zu[:, None])
        sh = ch
    aw, aw2 = amp * w, amp * w * w
    u = np.empty((r.shape[0], 3))
    a = np.empty((r.shape[0], 3))
    u[:, 0] = (c * ch) @ (aw * cx)
    u[:, 1] = (c * ch) @ (aw * cy)
    u[:, 2] = (s * sh) @ aw
    a[:, 0] = -((s * ch) @ (aw2 * cx))
    a[:, 1] = -((s * ch) @ (aw2 * cy))
    a[:, 2] = (c * sh) @ aw2
    return eta, u, a


def wave_kinematics_ned(field: WaveField | SampledWaves, t: float, r: ArrayLike
                        ) -> tuple[Array, Array, Array, Array]:
    """Elevation, wetness, fluid velocity and acceleration at points (numpy reference).

    Parameters
    ----------
    field : WaveField or SampledWaves
        The wave field, or its samples over a step (then ``r`` are the nodes it was
        sampled at, in the same order).
    t : float
        Time [s].
    r : array_like, shape (P, 3)
        Points [m], NED.

    Returns
    -------
    eta : ndarray, shape (P,)
        Elevation above each point's (x, y) [m], up positive.
    wet : ndarray of bool, shape (P,)
        ``z > -eta`` (below the instantaneous surface).
    u, a : ndarray, shape (P, 3)
        Fluid velocity [m/s] and local acceleration [m/s^2], NED; zero at dry points.
    """
    r = np.atleast_2d(np.asarray(r, dtype=float))
    if isinstance(field, SampledWaves):
        eta, u, a = field.at(t)
    else:
        eta, u, a = airy_points(field, t, r)
    wet = r[:, 2] > -eta
    u[~wet] = 0.0
    a[~wet] = 0.0
    return eta, wet, u, a


@dataclass(frozen=True)
class SampledWaves:
    """A wave field sampled at a line's nodes at the start and end of a step (module doc).

    Attributes
    ----------
    t0 : float
        Start of the step [s].
    duration : float
        Step length ``H`` [s], > 0.
    samples : ndarray, shape (2, P, 7)
        ``[eta, u_x, u_y, u_z, a_x, a_y, a_z]`` at each node at ``t0`` and ``t0 + H``
        (elevation [m], up positive; velocity [m/s], acceleration [m/s^2], NED; not zeroed
        above the surface).
    """

    t0: float
    duration: float
    samples: Array

    def __post_init__(self) -> None:
        k = np.ascontiguousarray(self.samples, dtype=float)
        if k.ndim != 3 or k.shape[0] != 2 or k.shape[2] != 7:
            raise ValueError(f"SampledWaves: samples has shape {k.shape}; allowed (2, P, 7)")
        if not (np.isfinite(self.duration) and self.duration > 0):
            raise ValueError(f"SampledWaves: duration = {self.duration!r} s; allowed > 0")
        k.setflags(write=False)
        object.__setattr__(self, "samples", k)

    @classmethod
    def sample(cls, field: WaveField, t0: float, duration: float, r0: ArrayLike,
               v0: ArrayLike) -> SampledWaves:
        """Sample ``field`` at ``r0`` (time ``t0``) and ``r0 + duration v0`` (at the end).

        Parameters
        ----------
        field : WaveField
        t0, duration : float
            Step start and length [s].
        r0, v0 : array_like, shape (P, 3)
            Node positions [m] and velocities [m/s] at ``t0``, NED.

        Returns
        -------
        SampledWaves
        """
        r0 = np.atleast_2d(np.asarray(r0, dtype=float))
        r1 = r0 + float(duration) * np.atleast_2d(np.asarray(v0, dtype=float))
        k = np.empty((2, r0.shape[0], 7))
        for j, (tt, rr) in enumerate(((t0, r0), (t0 + duration, r1))):
            eta, u, a = airy_points(field, tt, rr)
            k[j, :, 0] = eta
            k[j, :, 1:4] = u
            k[j, :, 4:7] = a
        return cls(float(t0), float(duration), k)

    def at(self, t: float) -> tuple[Array, Array, Array]:
        """Elevation, velocity and acceleration at the nodes at time ``t`` (linear).

        Parameters
        ----------
        t : float
            Time [s], within the step (not checked: a stage at the step's end may round
            past it).

        Returns
        -------
        eta : ndarray (P,)
        u, a : ndarray (P, 3)
        """
        f = (float(t) - self.t0) / self.duration
        k = (1.0 - f) * self.samples[0] + f * self.samples[1]
        return k[:, 0].copy(), k[:, 1:4].copy(), k[:, 4:7].copy()


@nb.njit(cache=True)
def wave_nodes_kernel(W, depth, t, r, wet, u, a):  # noqa: ANN001, ANN201
    """Compiled :func:`wave_kinematics_ned`: wetness and fluid kinematics at the nodes.

    Parameters
    ----------
    W : ndarray (M, 6)
        :meth:`WaveField.packed` components ``[a, w, k, phi, c_x, c_y]``.
    depth : float
        Water depth [m] (inf: deep).
    t : float
        Time [s].
    r : ndarray (P, 3)
        Node positions [m], NED.
    wet : ndarray (P,)
        Filled with 1.0 (below the free surface) or 0.0.
    u, a : ndarray (P, 3)
        Filled with the fluid velocity [m/s] and local acceleration [m/s^2] (zero if dry).

    Returns
    -------
    None
    """
    P = r.shape[0]
    k7 = np.empty(7)
    DC = _depth_constants(W, depth)
    for i in range(P):
        _airy_point(W, DC, depth, t, r[i, 0], r[i, 1], r[i, 2], k7)
        if r[i, 2] > -k7[0]:
            wet[i] = 1.0
            for kk in range(3):
                u[i, kk] = k7[1 + kk]
                a[i, kk] = k7[4 + kk]
        else:
            wet[i] = 0.0
            for kk in range(3):
                u[i, kk] = 0.0
                a[i, kk] = 0.0


@nb.njit(cache=True)
def _depth_constants(W, depth):  # noqa: ANN001, ANN202
    """Per component ``[exp(-2kh), 1 / (1 - exp(-2kh))]`` (finite depth ``h``)."""
    M = W.shape[0]
    DC = np.zeros((M, 2))
    if np.isfinite(depth):
        for j in range(M):
            DC[j, 0] = np.exp(-2.0 * W[j, 2] * depth)
            DC[j, 1] = 1.0 / (-np.expm1(-2.0 * W[j, 2] * depth))
    return DC


@nb.njit(cache=True)
def _airy_point(W, DC, depth, t, x, y, z, out):  # noqa: ANN001, ANN202
    """``[eta, u (3), a (3)]`` at one point into ``out`` (as :func:`airy_points`)."""
    M = W.shape[0]
    finite = np.isfinite(depth)
    zu = -z
    if zu > 0.0:
        zu = 0.0
    if finite and zu < -depth:
        zu = -depth
    eta = 0.0
    ux = uy = uz = 0.0
    ax = ay = az = 0.0
    for j in range(M):
        amp = W[j, 0]
        w = W[j, 1]
        k = W[j, 2]
        th = w * t - k * (x * W[j, 4] + y * W[j, 5]) + W[j, 3]
        c = np.cos(th)
        s = np.sin(th)
        eta += amp * c
        e1 = np.exp(k * zu)
        if finite:
            # cosh(k(zu+h))/sinh(kh) = (e1 + C/e1) / (1 - C), C = exp(-2kh) per component
            e2 = DC[j, 0] / e1 if DC[j, 0] > 0.0 else 0.0
            ch = (e1 + e2) * DC[j, 1]
            sh = (e1 - e2) * DC[j, 1]
        else:
            ch = e1
            sh = e1
        aw = amp * w
        aw2 = aw * w
        ux += c * ch * (aw * W[j, 4])
        uy += c * ch * (aw * W[j, 5])
        uz += s * sh * aw
        ax -= s * ch * (aw2 * W[j, 4])
        ay -= s * ch * (aw2 * W[j, 5])
        az += c * sh * aw2
    out[0] = eta
    out[1] = ux
    out[2] = uy
    out[3] = uz
    out[4] = ax
    out[5] = ay
    out[6] = az


@nb.njit(cache=True)
def sample_nodes_kernel(W, depth, t0, H, r, v, K):  # noqa: ANN001, ANN201
    """Compiled :meth:`SampledWaves.sample`: fills ``K`` (2, P, 7) from ``r``, ``v`` (P, 3).

    Parameters
    ----------
    W : ndarray (M, 6)
        :meth:`WaveField.packed`.
    depth : float
        Water depth [m].
    t0, H : float
        Step start and length [s].
    r, v : ndarray (P, 3)
        Node positions [m] and velocities [m/s] at ``t0``, NED.
    K : ndarray (2, P, 7)
        Filled with the samples at ``t0`` (at ``r``) and ``t0 + H`` (at ``r + H v``).

    Returns
    -------
    None
    """
    DC = _depth_constants(W, depth)
    for i in range(r.shape[0]):
        _airy_point(W, DC, depth, t0, r[i, 0], r[i, 1], r[i, 2], K[0, i])
        _airy_point(W, DC, depth, t0 + H, r[i, 0] + H * v[i, 0], r[i, 1] + H * v[i, 1],
                    r[i, 2] + H * v[i, 2], K[1, i])


@nb.njit(cache=True)
def sampled_nodes_kernel(K, f, r, wet, u, a):  # noqa: ANN001, ANN201
    """Compiled :meth:`SampledWaves.at` with the wetness of :func:`wave_kinematics_ned`.

    Parameters
    ----------
    K : ndarray (2, P, 7)
        :attr:`SampledWaves.samples`.
    f : float
        Fraction of the step, ``(t - t0) / H``.
    r : ndarray (P, 3)
        Current node positions [m], NED.
    wet : ndarray (P,)
        Filled with 1.0 (below the interpolated surface) or 0.0.
    u, a : ndarray (P, 3)
        Filled with the interpolated fluid kinematics (zero if dry).

    Returns
    -------
    None
    """
    g = 1.0 - f
    for i in range(r.shape[0]):
        eta = g * K[0, i, 0] + f * K[1, i, 0]
        if r[i, 2] > -eta:
            wet[i] = 1.0
            for kk in range(3):
                u[i, kk] = g * K[0, i, 1 + kk] + f * K[1, i, 1 + kk]
                a[i, kk] = g * K[0, i, 4 + kk] + f * K[1, i, 4 + kk]
        else:
            wet[i] = 0.0
            for kk in range(3):
                u[i, kk] = 0.0
                a[i, kk] = 0.0
