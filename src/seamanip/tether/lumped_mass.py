"""Lumped-mass tether (paper 000, Fig. 2 block T, its eq. 5 and the T_T formula after it).

Paper 000 divides the tether into ``n`` elements whose nodes obey ``m r_i'' = F_i(r_{i-1},
r_i, r_{i+1}, r_i', L_T)`` (its eq. 5) and returns to the vehicle the wrench
``T_T = [-F_n; -r_T x F_n]``. It refers to its ref. [2] for the force model; we use the
standard lumped-mass line model of MoorDyn (Hall & Goupee 2015, "Validation of a
lumped-mass mooring line model with DeepCwind semisubmersible model test data", Ocean
Engineering 104; MoorDyn v2 ``Line.cpp``), written in numpy so that the line is part of a
seamanip system state (MoorDyn itself is used as the test oracle, not as the model, because
a coupled ROV system needs the tether's state, Jacobian and energies inside its own state
vector and integrator).

Geometry and frames
-------------------
World frame NED (z down, :mod:`seamanip.frames`). Nodes ``0..N`` with ``N`` segments; node
0 is the **top (winch) end**, node ``N`` the **running end** on the vehicle (paper 000's
``F_1`` is the tension at node 0, ``F_n`` at node ``N``). Both ends are kinematic boundary
conditions given in :class:`TetherInputs` (fixed, prescribed or taken from a vehicle); the
running end may instead be **free** with a clump body (:class:`EndBody`, e.g. a weight).

Forces on the nodes (all vectorised over nodes)
-----------------------------------------------
With unstretched segment lengths ``l_j`` (from the free length ``L`` and its rate, which are
inputs: all equal ``L/N`` as in MoorDyn, or, for a winch, all ``l_ref`` but the winch-end
one, see :attr:`TetherModel.payout`), stretched length
``lstr_j``, unit vector ``e_j`` from node ``j`` to ``j+1``, strain ``eps = lstr/l - 1`` and
strain rate ``eps' = lstr'/l - lstr l'/l^2``:

* axial tension, **tension only**: ``T_j = max(EA eps + BA eps', 0)`` if ``eps > 0`` else 0
  (a slack segment carries neither elastic nor damping force; MoorDyn keeps the damping
  term in slack segments, the only intended difference);
* internal damping ``BA`` [N s] or, MoorDyn-style, a damping ratio ``zeta`` of the segment
  axial mode, ``BA = zeta l sqrt(EA w)`` (MoorDyn's ``BA = -zeta`` input);
* submerged weight ``(w - rho A) g l_i`` with node length ``l_i`` (half segments at ends);
* Morison drag on the velocity relative to the current ``u = U - v``, split with the node
  tangent ``q_i`` (unit ``r_{i+1} - r_{i-1}``): normal ``1/2 rho Cd_n d l_i |u_p| u_p``,
  tangential ``1/2 rho Cd_t pi d l_i |u_q| u_q`` (MoorDyn's reference areas);
* node mass ``w l_i`` plus added mass ``rho A l_i (Ca_n (I - q q^T) + Ca_t q q^T)``;
* optional bending stiffness ``EI``: discrete elastica energy ``EI/l_i (1 - e_{j-1}.e_j)``
  per interior node of length ``l_i`` (``= EI kappa^2 l_i / 2`` for small angles), forces
  its exact gradient;
* optional seabed: vertical spring-damper per unit contact area ``(k_b pen + c_b v_z) d l_i``
  (MoorDyn's ``kbot``/``cbot``), no friction.

Waves (the splash zone): with ``TetherInputs.waves`` (a
:class:`~seamanip.tether.splash_zone.WaveField`) and ``TetherInputs.time``, wet nodes see
the wave particle velocity in the drag and the wave acceleration through Froude-Krylov +
added mass (``C_M = 1 + C_a``), and nodes above the instantaneous free surface carry no
buoyancy, drag or added mass (:mod:`seamanip.tether.splash_zone` for the model and its
declared choices). Without waves (``waves=None``, the default) the forces are computed by
exactly the same operations as before waves existed.

Not modelled (declared): fluid acceleration (Froude-Krylov) terms of an unsteady current,
seabed friction, torsion. :func:`energy` is the still-water energy (it ignores waves).

The running end: paper 000's ``T_T``
------------------------------------
``F_n`` is the force the vehicle exerts on the end node to keep it on the attachment point;
in the quasi-static limit it is the tension vector ``T_N e_N`` of the last segment plus the
half-segment weight and drag. The tether's force on the vehicle is ``F_T = -F_n`` and its
moment about the body origin ``M_T = r_T x F_T = -r_T x F_n``, both in body (FRD) axes with
``r_T`` the attachment point in the body frame (:func:`tether_wrench_on_body`). The end
node's own inertia ``M_N a_N`` is returned separately (:func:`end_loads`) so a coupled system
adds ``M_N`` to the body's mass at the attachment point instead of lagging it.

Fast path
---------
The functions here are the numpy **reference**. :mod:`seamanip.tether.kernels` has the
same model compiled with numba (checked equal to 1e-12): ``rhs_fast``,
``end_loads_fast`` (drop-in, same signatures) and ``integrate_rk4_fixed`` (whole stretches
of RK4 steps with polynomial end motion in one call; see its module docstring).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seamanip.frames import G_PAPERS
from seamanip.tether.splash_zone import SampledWaves, WaveField, wave_kinematics_ned

Array = NDArray[np.float64]

__all__ = [
    "LineProperties",
    "EndBody",
    "TetherModel",
    "TetherInputs",
    "NodeForces",
    "EndLoads",
    "TetherEnergy",
    "node_state",
    "pack_state",
    "node_forces",
    "rhs",
    "end_loads",
    "tether_wrench_on_body",
    "energy",
    "dissipation_rates",
    "axial_frequency",
]


def _check(name: str, value: float, *, lo: float = 0.0, strict: bool = True,
           where: str = "LineProperties") -> None:
    ok = np.isfinite(value) and (value > lo if strict else value >= lo)
    if not ok:
        rule = f"> {lo}" if strict else f">= {lo}"
        raise ValueError(f"{where}: {name} = {value!r} is invalid; allowed: finite and {rule}.")


@dataclass(frozen=True)
class LineProperties:
    """Material and hydrodynamic properties of a cable (per unit length).

    Defaults describe a 15 mm ROV umbilical (steel-armoured light work-class type): mass
    0.25 kg/m in air (wet weight 0.68 N/m in sea water), ``EA = 5e5 N`` (of order of a
    15 mm cable with aramid/steel strength members, as the brief asks: 1e5-1e6 N).
    Paper 000 gives only the tether length (100 m). ``Cd_n = 1.2`` is the usual cylinder
    drag coefficient at sub-critical Reynolds number; ``Cd_t = 0.008`` (on the area
    ``pi d``) a skin-friction value; ``Ca_n = 1`` the potential-flow added mass of a
    circular cylinder (DNV-RP-C205, 2010, sec. 6.9 and 6.2).

    Attributes
    ----------
    diameter : float
        Hydrodynamic (and buoyancy) diameter ``d`` [m].
    mass_per_length : float
        Mass per unit length in air ``w`` [kg/m].
    EA : float
        Axial stiffness [N].
    damping_ratio : float or None
        MoorDyn-style internal damping: damping ratio of a segment's axial mode; gives
        ``BA = zeta l sqrt(EA w)`` with the initial segment length. Ignored if ``BA`` given.
    BA : float or None
        Internal (axial) damping coefficient [N s] (force = ``BA * strain rate``).
    EI : float
        Bending stiffness [N m^2] (0: no bending).
    Cd_n, Cd_t : float
        Normal drag coefficient (area ``d l``) and tangential one (area ``pi d l``).
    Ca_n, Ca_t : float
        Normal and tangential added-mass coefficients (volume ``pi d^2/4 l``).
    """

    diameter: float = 0.015
    mass_per_length: float = 0.25
    EA: float = 5.0e5
    damping_ratio: float | None = 0.8
    BA: float | None = None
    EI: float = 0.0
    Cd_n: float = 1.2
    Cd_t: float = 0.008
    Ca_n: float = 1.0
    Ca_t: float = 0.0

    def __post_init__(self) -> None:
        _check("diameter", self.diameter)
        _check("mass_per_length", self.mass_per_length)
        _check("EA", self.EA)
        for n in ("EI", "Cd_n", "Cd_t", "Ca_n", "Ca_t"):
            _check(n, getattr(self, n), strict=False)
        if self.BA is not None:
            _check("BA", self.BA, strict=False)
        elif self.damping_ratio is not None:
            _check("damping_ratio", self.damping_ratio, strict=False)

    @property
    def area(self) -> float:
        """Cross-section area ``pi d^2 / 4`` [m^2]."""
        return 0.25 * np.pi * self.diameter**2


@dataclass(frozen=True)
class EndBody:
    """A clump body on a **free** running end (e.g. a depressor weight).

    Attributes
    ----------
    mass : float
        Mass in air [kg].
    volume : float
        Displaced volume [m^3].
    CdA : float
        Drag coefficient times area [m^2] (isotropic quadratic drag).
    Ca : float
        Added-mass coefficient on the displaced volume (isotropic).
    """

    mass: float
    volume: float = 0.0
    CdA: float = 0.0
    Ca: float = 0.0

    def __post_init__(self) -> None:
        _check("mass", self.mass, where="EndBody")
        for n in ("volume", "CdA", "Ca"):
            _check(n, getattr(self, n), strict=False, where="EndBody")


@dataclass(frozen=True)
class TetherModel:
    """Parameters of a lumped-mass tether (immutable model; state is a separate array).

    Attributes
    ----------
    line : LineProperties
        Cable properties.
    n_segments : int
        Number of segments ``N`` (``N + 1`` nodes); at least 2.
    length : float
        Nominal unstretched free length [m] (paper 000: 100 m); sets the damping
        coefficient from ``damping_ratio`` and the default free length of the inputs.
    rho_water : float
        Water density [kg/m^3].
    g : float
        Gravity [m/s^2].
    seabed_depth : float or None
        Depth of a flat seabed (NED z, positive down) [m]; None: no seabed.
    seabed_stiffness : float
        Seabed stiffness per unit contact area ``k_b`` [Pa/m] (MoorDyn default 3e6).
    seabed_damping : float
        Seabed damping per unit contact area ``c_b`` [Pa s/m] (MoorDyn default 3e5).
    end_body : EndBody or None
        If given, the running end (node N) is free and carries this body; otherwise node
        N follows ``TetherInputs.bottom_pos/bottom_vel``.
    payout : {"uniform", "winch"}
        How a change of the free length ``L`` is distributed: ``"uniform"`` scales all
        rest lengths (``l = L/N``, MoorDyn's way); ``"winch"`` puts it into the winch-end
        segment only (``l_0 = L - (N-1) l_ref``, the others ``l_ref``), so that cable
        enters and leaves the span at the drum, as on a real winch (with
        :func:`seamanip.tether.payout.remesh_winch_end` splitting/merging that segment).
    segment_length : float or None
        ``l_ref`` for ``payout="winch"`` [m] (default ``length / n_segments``).
    damping_in_slack : bool
        MoorDyn compatibility: apply the internal damping force ``BA eps'`` in every
        segment, slack or not, and allow it to push (MoorDyn v2 ``Line.cpp``). Default
        False: a slack segment carries no force at all.

    State layout
    ------------
    ``y = [r_1..r_m (m x 3, flattened), v_1..v_m (m x 3)]`` for the ``m`` free nodes
    (interior nodes ``1..N-1``, plus node ``N`` if the end is free), world NED [m, m/s].
    """

    line: LineProperties = field(default_factory=LineProperties)
    n_segments: int = 50
    length: float = 100.0
    rho_water: float = 1025.0
    g: float = G_PAPERS
    seabed_depth: float | None = None
    seabed_stiffness: float = 3.0e6
    seabed_damping: float = 3.0e5
    end_body: EndBody | None = None
    payout: str = "uniform"
    segment_length: float | None = None
    damping_in_slack: bool = False

    def __post_init__(self) -> None:
        if self.payout not in ("uniform", "winch"):
            raise ValueError(f"TetherModel: payout = {self.payout!r}; allowed: 'uniform', "
                             "'winch'.")
        if self.segment_length is not None:
            _check("segment_length", self.segment_length, where="TetherModel")
        if not isinstance(self.n_segments, int | np.integer) or self.n_segments < 2:
            raise ValueError(
                f"TetherModel: n_segments = {self.n_segments!r}; allowed: integer >= 2."
            )
        _check("length", self.length, where="TetherModel")
        _check("rho_water", self.rho_water, strict=False, where="TetherModel")
        _check("g", self.g, strict=False, where="TetherModel")
        _check("seabed_stiffness", self.seabed_stiffness, strict=False, where="TetherModel")
        _check("seabed_damping", self.seabed_damping, strict=False, where="TetherModel")

    @property
    def n_free(self) -> int:
        """Number of free (integrated) nodes ``m``."""
        return self.n_segments - 1 + (self.end_body is not None)

    @property
    def n_state(self) -> int:
        """Length of the state vector ``6 m``."""
        return 6 * self.n_free

    @property
    def l_ref(self) -> float:
        """Reference (nominal) segment rest length [m]."""
        if self.segment_length is not None:
            return float(self.segment_length)
        return self.length / self.n_segments

    def rest_lengths(self, L: float, L_rate: float = 0.0) -> tuple[Array, Array]:
        """Segment rest lengths ``l_j`` and their rates for free length ``L`` and ``dL/dt``.

        Parameters
        ----------
        L : float
            Unstretched free length [m].
        L_rate : float
            Its rate [m/s].

        Returns
        -------
        l, l_dot : ndarray (N,)

        Raises
        ------
        ValueError
            If the winch-end segment would have a non-positive length.
        """
        N = self.n_segments
        if self.payout == "uniform":
            return np.full(N, L / N), np.full(N, L_rate / N)
        l = np.full(N, self.l_ref)
        l[0] = L - (N - 1) * self.l_ref
        if not l[0] > 0:
            raise ValueError(
                f"TetherModel: free length L = {L!r} m leaves the winch-end segment "
                f"{l[0]!r} m <= 0 with {N} segments of {self.l_ref!r} m; remesh first."
            )
        ld = np.zeros(N)
        ld[0] = L_rate
        return l, ld

    @property
    def BA(self) -> float:
        """Internal damping coefficient [N s] (from ``BA`` or ``damping_ratio``)."""
        ln = self.line
        if ln.BA is not None:
            return float(ln.BA)
        if ln.damping_ratio is None:
            return 0.0
        return float(ln.damping_ratio * self.l_ref * np.sqrt(ln.EA * ln.mass_per_length))

    @property
    def wet_weight_per_length(self) -> float:
        """Submerged weight per unit length ``(w - rho A) g`` [N/m]."""
        return (self.line.mass_per_length - self.rho_water * self.line.area) * self.g


@dataclass(frozen=True)
class TetherInputs:
    """Boundary conditions and environment for one evaluation of the tether.

    Attributes
    ----------
    top_pos, top_vel : array_like, shape (3,)
        Winch-end (node 0) position [m] and velocity [m/s], NED.
    bottom_pos, bottom_vel : array_like, shape (3,)
        Running-end (node N) position and velocity (ignored when the end is free).
    current : array_like, shape (3,) or (N+1, 3)
        Current velocity at the nodes [m/s], NED (uniform or per node).
    length : float or None
        Unstretched free length ``L`` [m]; None: ``model.length``.
    length_rate : float
        ``dL/dt`` [m/s] (winch payout rate, positive paying out).
    waves : WaveField, SampledWaves or None
        Incident waves (:class:`seamanip.tether.splash_zone.WaveField`, NED), or their
        samples at the nodes over a step (:class:`~seamanip.tether.splash_zone.SampledWaves`);
        None: still water (default).
    time : float
        Time [s] at which the waves are evaluated.
    """

    top_pos: ArrayLike
    top_vel: ArrayLike = (0.0, 0.0, 0.0)
    bottom_pos: ArrayLike = (0.0, 0.0, 0.0)
    bottom_vel: ArrayLike = (0.0, 0.0, 0.0)
    current: ArrayLike = (0.0, 0.0, 0.0)
    length: float | None = None
    length_rate: float = 0.0
    waves: WaveField | SampledWaves | None = None
    time: float = 0.0


class NodeForces(NamedTuple):
    """Everything :func:`node_forces` computes (arrays over nodes or segments)."""

    r: Array          # (N+1, 3) node positions
    v: Array          # (N+1, 3) node velocities
    e: Array          # (N, 3) segment unit vectors, node j -> j+1
    lstr: Array       # (N,) stretched segment lengths
    l: Array          # (N,) unstretched segment lengths
    tension: Array    # (N,) axial force (elastic + damping, >= 0 unless damping_in_slack)
    t_elastic: Array  # (N,) elastic part
    strain_rate: Array  # (N,) d eps / dt
    active: Array     # (N,) bool, segment taut and in tension
    q: Array          # (N+1, 3) node tangents
    l_node: Array     # (N+1,) node lengths
    mass: Array       # (N+1,) structural node mass (incl. end body)
    add_n: Array      # (N+1,) normal added mass
    add_t: Array      # (N+1,) tangential added mass
    drag: Array       # (N+1, 3) drag force
    force: Array      # (N+1, 3) net force without inertia
    wet: Array | None = None            # (N+1,) bool below the free surface (waves only)
    fluid_inertia: Array | None = None  # (N+1, 3) Froude-Krylov + added-mass force (waves)


def node_state(model: TetherModel, y: ArrayLike, inputs: TetherInputs) -> tuple[Array, Array]:
    """All node positions and velocities ``(N+1, 3)`` from the state and the end inputs.

    Parameters
    ----------
    model : TetherModel
    y : array_like, shape (6 m,)
        State vector (layout in :class:`TetherModel`).
    inputs : TetherInputs

    Returns
    -------
    r, v : ndarray, shape (N+1, 3)
    """
    N, m = model.n_segments, model.n_free
    y = np.asarray(y, dtype=float)
    if y.shape != (6 * m,):
        raise ValueError(f"tether state y has shape {y.shape}; allowed: ({6 * m},) for "
                         f"{m} free nodes.")
    r = np.empty((N + 1, 3))
    v = np.empty((N + 1, 3))
    r[0] = inputs.top_pos
    v[0] = inputs.top_vel
    r[1:1 + m] = y[:3 * m].reshape(m, 3)
    v[1:1 + m] = y[3 * m:].reshape(m, 3)
    if model.end_body is None:
        r[N] = inputs.bottom_pos
        v[N] = inputs.bottom_vel
    return r, v


def pack_state(model: TetherModel, r: ArrayLike, v: ArrayLike | None = None) -> Array:
    """State vector from node positions (and velocities).

    Parameters
    ----------
    model : TetherModel
    r : array_like, shape (N+1, 3) or (m, 3)
        All node positions, or only the ``m`` free nodes'.
    v : array_like, same shape as ``r``, optional (zero)

    Returns
    -------
    ndarray, shape (6 m,)
    """
    r = np.asarray(r, dtype=float)
    m = model.n_free
    full = (model.n_segments + 1, 3)
    if r.shape not in (full, (m, 3)):
        raise ValueError(f"pack_state: r has shape {r.shape}; allowed {full} (all nodes) or "
                         f"({m}, 3) (free nodes).")
    v = np.zeros_like(r) if v is None else np.asarray(v, dtype=float)
    if v.shape != r.shape:
        raise ValueError(f"pack_state: v has shape {v.shape}; allowed {r.shape} (as r).")
    if r.shape == (m, 3) and r.shape != full:
        return np.concatenate([r.ravel(), v.ravel()])
    return np.concatenate([r[1:1 + m].ravel(), v[1:1 + m].ravel()])


def _norm(a: Array) -> Array:
    return np.sqrt(np.einsum("ij,ij->i", a, a))


class _LengthTerms(NamedTuple):
    l: Array
    ldot: Array
    inv_l: Array
    rate_term: Array   # ldot / l^2
    l_node: Array
    mass: Array
    add_n: Array
    add_t: Array
    wz: Array          # submerged weight per node (NED z)
    kp: Array
    kq: Array
    inv_mn: Array      # 1 / (mass + normal added mass)
    d_inv: Array       # 1/(mass + tangential added mass) - 1/(mass + normal added mass)
    BA: float


def _length_terms(model: TetherModel, L: float, L_rate: float) -> _LengthTerms:
    """Per-node constants for a free length; the last one is cached on the model."""
    cache = model.__dict__.get("_lt_cache")
    key = (L, L_rate)
    if cache is not None and cache[0] == key:
        return cache[1]
    ln = model.line
    N = model.n_segments
    l, ldot = model.rest_lengths(L, L_rate)
    l_node = np.empty(N + 1)
    l_node[:-1] = 0.5 * l
    l_node[-1] = 0.0
    l_node[1:] += 0.5 * l
    A = ln.area
    rho = model.rho_water
    mass = ln.mass_per_length * l_node
    add_n = rho * ln.Ca_n * A * l_node
    add_t = rho * ln.Ca_t * A * l_node
    wz = (ln.mass_per_length - rho * A) * model.g * l_node
    eb = model.end_body
    if eb is not None:
        a_b = rho * eb.Ca * eb.volume
        mass[N] += eb.mass
        add_n[N] += a_b
        add_t[N] += a_b
        wz[N] += (eb.mass - rho * eb.volume) * model.g
    kp = 0.5 * rho * ln.Cd_n * ln.diameter * l_node
    kq = 0.5 * rho * ln.Cd_t * np.pi * ln.diameter * l_node
    inv_mn = 1.0 / (mass + add_n)
    lt = _LengthTerms(l, ldot, 1.0 / l, ldot / l**2, l_node, mass, add_n, add_t, wz, kp, kq,
                      inv_mn, 1.0 / (mass + add_t) - inv_mn, model.BA)
    for a in lt[:-1]:
        a.flags.writeable = False
    object.__setattr__(model, "_lt_cache", (key, lt))
    return lt


def node_forces(model: TetherModel, y: ArrayLike, inputs: TetherInputs) -> NodeForces:
    """Forces on every node (without inertia) and the quantities they are built from.

    Parameters
    ----------
    model : TetherModel
    y : array_like, shape (6 m,)
    inputs : TetherInputs

    Returns
    -------
    NodeForces
        ``mass`` includes the end body's mass; ``drag`` its drag.
    """
    ln = model.line
    N = model.n_segments
    r, v = node_state(model, y, inputs)
    L = model.length if inputs.length is None else float(inputs.length)
    if not L > 0:
        raise ValueError(f"TetherInputs.length = {L!r}; allowed > 0.")
    lt = _length_terms(model, L, float(inputs.length_rate))
    l = lt.l

    d = r[1:] - r[:-1]
    lstr = np.sqrt((d * d).sum(axis=1))
    e = d / lstr[:, None]
    lsdot = (e * (v[1:] - v[:-1])).sum(axis=1)
    eps = lstr * lt.inv_l - 1.0
    eps_dot = lsdot * lt.inv_l - lstr * lt.rate_term
    taut = eps > 0.0
    t_el = np.where(taut, ln.EA * eps, 0.0)
    if model.damping_in_slack:
        t_tot = t_el + lt.BA * eps_dot
        active = taut | (t_tot != 0.0)
    else:
        t_tot = np.where(taut, np.maximum(t_el + lt.BA * eps_dot, 0.0), 0.0)
        active = t_tot > 0.0

    F = np.zeros((N + 1, 3))
    tv = t_tot[:, None] * e
    F[:-1] += tv
    F[1:] -= tv
    waves = inputs.waves
    if waves is None:
        F[:, 2] += lt.wz  # weight and buoyancy (NED: +z is down)
    else:
        _, wet, uw, aw = wave_kinematics_ned(waves, float(inputs.time), r)
        F[:, 2] += np.where(wet, lt.wz, lt.mass * model.g)  # dry: weight in air only

    # node tangents
    q = np.empty((N + 1, 3))
    q[0] = e[0]
    q[N] = e[-1]
    dq = r[2:] - r[:-2]
    q[1:-1] = dq / np.sqrt((dq * dq).sum(axis=1))[:, None]

    # Morison drag on the relative velocity
    u = np.asarray(inputs.current, dtype=float) - v
    if waves is not None:
        u = u + uw
    uq = (u * q).sum(axis=1)
    up = u - uq[:, None] * q
    drag = (lt.kp * np.sqrt((up * up).sum(axis=1)))[:, None] * up \
        + (lt.kq * np.abs(uq) * uq)[:, None] * q
    fi = None
    if waves is not None:
        drag[~wet] = 0.0
        # Froude-Krylov + added mass on the fluid acceleration: (rho V + a_n) a_w + ...
        fk = model.rho_water * ln.area * lt.l_node
        if model.end_body is not None:
            fk = fk.copy()
            fk[N] += model.rho_water * model.end_body.volume
        aq = (aw * q).sum(axis=1)
        fi = (fk + lt.add_n)[:, None] * aw + ((lt.add_t - lt.add_n) * aq)[:, None] * q
        fi[~wet] = 0.0
        F += fi
    F += drag

    # bending (discrete elastica)
    if ln.EI > 0.0:
        ea, eb = e[:-1], e[1:]
        c = np.einsum("ij,ij->i", ea, eb)
        ga = (eb - c[:, None] * ea) / lstr[:-1, None]
        gb = (ea - c[:, None] * eb) / lstr[1:, None]
        k = (ln.EI / lt.l_node[1:-1])[:, None]
        F[:-2] -= k * ga
        F[1:-1] += k * (ga - gb)
        F[2:] += k * gb

    # seabed spring-damper
    if model.seabed_depth is not None:
        pen = r[:, 2] - model.seabed_depth
        hit = pen > 0.0
        if np.any(hit):
            fb = (model.seabed_stiffness * pen + model.seabed_damping * v[:, 2]) \
                * ln.diameter * lt.l_node
            F[:, 2] -= np.where(hit, fb, 0.0)

    # drag of a clump on a free running end (its weight and mass are in the length terms)
    eb_ = model.end_body
    if eb_ is not None and eb_.CdA > 0 and (waves is None or wet[N]):
        un = u[N]
        fd = 0.5 * model.rho_water * eb_.CdA * np.sqrt(un @ un) * un
        F[N] += fd
        drag[N] += fd

    if waves is None:
        return NodeForces(r, v, e, lstr, l, t_tot, t_el, eps_dot, active, q, lt.l_node,
                          lt.mass, lt.add_n, lt.add_t, drag, F)
    return NodeForces(r, v, e, lstr, l, t_tot, t_el, eps_dot, active, q, lt.l_node, lt.mass,
                      np.where(wet, lt.add_n, 0.0), np.where(wet, lt.add_t, 0.0), drag, F,
                      wet, fi)


def _accel(nf: NodeForces, sl: slice) -> Array:
    mn = nf.mass[sl] + nf.add_n[sl]
    mt = nf.mass[sl] + nf.add_t[sl]
    F = nf.force[sl]
    q = nf.q[sl]
    qF = (q * F).sum(axis=1)
    return F / mn[:, None] + (qF * (1.0 / mt - 1.0 / mn))[:, None] * q


def _accel_lt(model: TetherModel, nf: NodeForces, inputs: TetherInputs, sl: slice) -> Array:
    """Node accelerations with the cached inverse masses (same as :func:`_accel`)."""
    L = model.length if inputs.length is None else float(inputs.length)
    lt = _length_terms(model, L, float(inputs.length_rate))
    F = nf.force[sl]
    q = nf.q[sl]
    qF = (q * F).sum(axis=1)
    if nf.wet is None:
        return F * lt.inv_mn[sl, None] + (qF * lt.d_inv[sl])[:, None] * q
    # dry nodes: structural mass only (no added mass)
    wet = nf.wet[sl]
    inv_mn = np.where(wet, lt.inv_mn[sl], 1.0 / lt.mass[sl])
    d_inv = np.where(wet, lt.d_inv[sl], 0.0)
    return F * inv_mn[:, None] + (qF * d_inv)[:, None] * q


def rhs(model: TetherModel, y: ArrayLike, inputs: TetherInputs) -> Array:
    """State derivative ``dy/dt = [v_free; a_free]`` (paper 000 eq. 5).

    Parameters
    ----------
    model : TetherModel
    y : array_like, shape (6 m,)
        State (layout in :class:`TetherModel`).
    inputs : TetherInputs
        End kinematics, current, free length and its rate.

    Returns
    -------
    ndarray, shape (6 m,)
    """
    nf = node_forces(model, y, inputs)
    m = model.n_free
    out = np.empty(6 * m)
    out[:3 * m] = np.asarray(y, dtype=float)[3 * m:]
    out[3 * m:] = _accel_lt(model, nf, inputs, slice(1, 1 + m)).ravel()
    return out


class EndLoads(NamedTuple):
    """Loads at the two ends (world NED).

    Two different quantities are easily confused and are named apart here:

    * the **end load** ``|force|``: what the winch drum or the vehicle's attachment feels,
      the support reaction (tension of the first segment plus the end node's own lumped
      half-segment weight, drag and added-mass reaction); in a hanging 100 m catenary
      the top end load is 1.1 % above the first segment's tension;
    * the **segment tension**: the axial force ``EA (l/l_0 - 1)`` of the first or last
      segment, i.e. the cable tension at that segment's midpoint.

    Attributes
    ----------
    top_force : ndarray (3,)
        Force of the tether on the winch/top attachment (inertia of node 0 excluded).
    bottom_force : ndarray (3,)
        Force of the tether on the running-end attachment, ``F_T = -F_n`` (inertia of
        node N excluded; zero for a free end).
    first_segment_tension, last_segment_tension : float
        Axial force of the first (top) and of the last segment [N] (paper 000's ``F_1`` is
        the first).
    top_mass, bottom_mass : ndarray (3, 3)
        Mass matrices (incl. added mass) of the end nodes: the attached body must carry
        them (force on the body = ``force - M a_end``).
    """

    top_force: Array
    bottom_force: Array
    first_segment_tension: float
    last_segment_tension: float
    top_mass: Array
    bottom_mass: Array

    @property
    def top_end_load(self) -> float:
        """``|top_force|`` [N]: the load on the winch drum / top attachment."""
        f = self.top_force
        return float(np.sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]))

    @property
    def bottom_end_load(self) -> float:
        """``|bottom_force|`` [N]: the load on the running-end attachment (0 if free)."""
        f = self.bottom_force
        return float(np.sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]))

    @property
    def top_tension(self) -> float:
        """Old name of :attr:`first_segment_tension`, a segment tension (not the end load).

        Kept so that existing callers' results do not change; the load on the drum is
        :attr:`top_end_load`.
        """
        return self.first_segment_tension

    @property
    def bottom_tension(self) -> float:
        """Old name of :attr:`last_segment_tension` (see :attr:`top_tension`)."""
        return self.last_segment_tension


def _mass_matrix(nf: NodeForces, i: int) -> Array:
    q = nf.q[i]
    Q = np.outer(q, q)
    return (nf.mass[i] + nf.add_n[i]) * np.eye(3) + (nf.add_t[i] - nf.add_n[i]) * Q


def end_loads(model: TetherModel, y: ArrayLike, inputs: TetherInputs) -> EndLoads:
    """Forces the tether applies to its end attachments (the coupling API).

    A coupled system passes the attachment-point kinematics in ``inputs`` and gets the
    end forces here, and the node accelerations from :func:`rhs`.

    Parameters
    ----------
    model : TetherModel
    y : array_like, shape (6 m,)
    inputs : TetherInputs

    Returns
    -------
    EndLoads
    """
    nf = node_forces(model, y, inputs)
    N = model.n_segments
    bottom = np.zeros(3) if model.end_body is not None else nf.force[N].copy()
    return EndLoads(nf.force[0].copy(), bottom, float(nf.tension[0]), float(nf.tension[-1]),
                    _mass_matrix(nf, 0), _mass_matrix(nf, N))


def tether_wrench_on_body(force_world: ArrayLike, R_body_to_world: ArrayLike,
                          r_T_body: ArrayLike) -> Array:
    """Paper 000's ``T_T = [-F_n; -r_T x F_n]``: the tether's wrench on the vehicle.

    Parameters
    ----------
    force_world : array_like, shape (..., 3)
        Force of the tether on the attachment point, world NED (``EndLoads.bottom_force``
        = ``-F_n``).
    R_body_to_world : array_like, shape (..., 3, 3)
        Vehicle attitude (``v_world = R v_body``).
    r_T_body : array_like, shape (3,)
        Attachment point in the body frame (FRD) [m]; paper 000 Table 2 gives
        {-0.25, 0.15, 0} in its Y-up frame = [-0.25, 0, -0.15] in FRD.

    Returns
    -------
    ndarray, shape (..., 6)
        ``[F_T; M_T]`` in body axes about the body origin, ``F_T = R^T f``,
        ``M_T = r_T x F_T``.
    """
    R = np.asarray(R_body_to_world, dtype=float)
    f = np.asarray(force_world, dtype=float)
    Fb = np.einsum("...ji,...j->...i", R, f)
    Mb = np.cross(np.asarray(r_T_body, dtype=float), Fb)
    return np.concatenate([Fb, Mb], axis=-1)


class TetherEnergy(NamedTuple):
    """Mechanical energy of the tether [J]."""

    kinetic: float    # 1/2 v^T M v over free nodes (added mass included)
    potential: float  # -sum W_i z_i (submerged weight), zero at z = 0
    elastic: float    # sum EA/(2 l) (lstr - l)^2 over taut segments
    bending: float    # sum EI/l_i (1 - e_{j-1} . e_j), l_i the node length
    seabed: float     # 1/2 k_b d l_i pen^2

    @property
    def total(self) -> float:
        """Sum of all parts."""
        return self.kinetic + self.potential + self.elastic + self.bending + self.seabed


def energy(model: TetherModel, y: ArrayLike, inputs: TetherInputs) -> TetherEnergy:
    """Energy of the tether (all nodes; ends included with their own velocity).

    Parameters
    ----------
    model : TetherModel
    y : array_like
    inputs : TetherInputs

    Returns
    -------
    TetherEnergy
    """
    nf = node_forces(model, y, inputs)
    ln = model.line
    v, q = nf.v, nf.q
    vq = np.einsum("ij,ij->i", v, q)
    vv = np.einsum("ij,ij->i", v, v)
    ke = 0.5 * np.sum((nf.mass + nf.add_n) * (vv - vq**2) + (nf.mass + nf.add_t) * vq**2)
    wz = (ln.mass_per_length - model.rho_water * ln.area) * model.g * nf.l_node
    if model.end_body is not None:
        wz = wz.copy()
        wz[-1] += (model.end_body.mass - model.rho_water * model.end_body.volume) * model.g
    pe = -float(np.sum(wz * nf.r[:, 2]))
    st = nf.lstr - nf.l
    el = float(np.sum(np.where(st > 0, 0.5 * ln.EA / nf.l * st**2, 0.0)))
    be = 0.0
    if ln.EI > 0:
        be = float(np.sum(ln.EI / nf.l_node[1:-1]
                          * (1.0 - np.einsum("ij,ij->i", nf.e[:-1], nf.e[1:]))))
    sb = 0.0
    if model.seabed_depth is not None:
        pen = np.maximum(nf.r[:, 2] - model.seabed_depth, 0.0)
        sb = float(np.sum(0.5 * model.seabed_stiffness * ln.diameter * nf.l_node * pen**2))
    return TetherEnergy(float(ke), pe, el, be, sb)


def dissipation_rates(model: TetherModel, y: ArrayLike, inputs: TetherInputs) -> dict:
    """Power balance terms of the tether [W].

    Parameters
    ----------
    model : TetherModel
    y : array_like
    inputs : TetherInputs

    Returns
    -------
    dict
        ``drag``: power dissipated by drag, ``-sum D_i . v_i`` (>= 0 in still water; with
        waves it also contains the work the waves do on the line);
        ``damping``: internal damping dissipation ``sum (T - T_el) eps' l`` (>= 0);
        ``seabed_damping``: ``sum c_b d l_i v_z^2`` over nodes in contact.
    """
    nf = node_forces(model, y, inputs)
    ln = model.line
    drag = -float(np.sum(nf.drag * nf.v))
    damp = float(np.sum((nf.tension - nf.t_elastic) * nf.strain_rate * nf.l))
    sbd = 0.0
    if model.seabed_depth is not None:
        hit = nf.r[:, 2] > model.seabed_depth
        sbd = float(np.sum(np.where(hit, model.seabed_damping * ln.diameter * nf.l_node
                                    * nf.v[:, 2] ** 2, 0.0)))
    return {"drag": drag, "damping": damp, "seabed_damping": sbd}


def axial_frequency(model: TetherModel, length: float | None = None) -> float:
    """Highest axial frequency of the discretised line, ``omega_n = 2 (N/L) sqrt(EA/w)``.

    ``w`` is the mass per length that moves axially (structure plus tangential added mass).
    This is the stability limit of explicit schemes (MoorDyn documentation; DESIGN.md).

    Parameters
    ----------
    model : TetherModel
    length : float, optional
        Free length [m] (default ``model.length``).

    Returns
    -------
    float
        [rad/s]
    """
    L = model.length if length is None else float(length)
    ln = model.line
    w = ln.mass_per_length + model.rho_water * ln.Ca_t * ln.area
    return 2.0 * model.n_segments / L * np.sqrt(ln.EA / w)
