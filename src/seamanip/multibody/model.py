"""Model parameters of a serial chain on a (possibly moving) base (issue 2, "Dynamics").

A :class:`Chain` is a tuple of joints (:class:`~seamanip.multibody.joints.DHJoint` rows or
:class:`~seamanip.multibody.joints.GeneralJoint` origin-and-axis joints, mixed freely), the
:class:`Link` bodies they move and optional :class:`JointLimits`. Link ``i`` (1-based in
the text, 0-based in arrays) is rigidly attached to the child frame of joint ``i``; its
centre of mass, inertia and optional added mass are given in that frame. Frames:

* base frame ``B``: the vehicle (ship or ROV hull) body frame, FRD by default;
* frame 0: joint 1's parent frame, pose ``chain.base`` in ``B`` (constant);
* frame ``i``: link ``i``'s frame, pose ``A_1(q_1) ... A_i(q_i)`` in frame 0;
* tool frame: pose ``chain.tool`` in frame ``n`` (constant).

Added mass: ``Link.added_mass`` is the symmetric 6x6 ideal-fluid added-mass matrix
``M_A`` of the link, ordered [linear; angular], about the link-frame origin in link axes
(a matrix given in another frame, e.g. about the centre of buoyancy, is moved there with
:func:`transform_spatial_inertia`).
The dynamics replaces the rigid inertia ``I`` by ``I + M_A`` in every recursion (exact
for ideal-fluid added mass constant in the body frame and a fluid at rest; Kirchhoff's
equations, Fossen 2011 ch. 6, Lamb 1932 ch. 6) and applies gravity to ``I`` only.

Parameters are immutable (frozen dataclasses with read-only arrays); state arrays are
passed separately to the algorithms.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from seamanip import frames as fr
from seamanip.multibody.joints import DHJoint, JointModel

Array = NDArray[np.float64]

_SYM_RTOL = 1e-9


def _readonly(a: ArrayLike, shape: tuple[int, ...], name: str, owner: str) -> Array:
    arr = np.array(a, dtype=float)
    if arr.shape != shape:
        raise ValueError(f"{owner}: {name} must have shape {shape}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{owner}: {name} must be finite, got {arr!r}")
    arr.setflags(write=False)
    return arr


def _check_symmetric(M: Array, name: str, owner: str) -> None:
    scale = max(float(np.max(np.abs(M))), 1e-300)
    asym = float(np.max(np.abs(M - M.T)))
    if asym > _SYM_RTOL * scale:
        raise ValueError(
            f"{owner}: {name} must be symmetric; max |M - M^T| = {asym:.3e} "
            f"(allowed {_SYM_RTOL:.0e} x max|M| = {_SYM_RTOL * scale:.3e})"
        )


def transform_spatial_inertia(M: ArrayLike, R: ArrayLike, p: ArrayLike) -> Array:
    """Express a 6x6 spatial inertia (or added mass) given in frame C in frame L.

    ``M_L = X* M_C X*^T`` with ``X* = force_transform(R, p)`` (Featherstone 2008, ch. 2),
    where frame C has orientation ``R`` (C-to-L) and origin ``p`` in L.

    Parameters
    ----------
    M : array_like, shape (6, 6)
        Inertia about C's origin in C axes, [linear; angular].
    R : array_like, shape (3, 3)
        Orientation of C in L.
    p : array_like, shape (3,)
        Origin of C in L [m].

    Returns
    -------
    ndarray, shape (6, 6)
    """
    M = np.asarray(M, float)
    if M.shape != (6, 6):
        raise ValueError(f"transform_spatial_inertia: M must be (6, 6), got {M.shape}")
    X = fr.force_transform(R, p)
    return X @ M @ X.T


@dataclass(frozen=True, eq=False)
class Link:
    """Rigid link with optional hydrodynamic added mass.

    Parameters
    ----------
    mass : float
        Mass [kg], > 0.
    com : array_like, shape (3,)
        Centre of mass in the link frame [m].
    inertia : array_like, shape (3, 3)
        Rotational inertia about the centre of mass in link axes [kg m^2]; symmetric,
        positive definite, principal moments satisfying the triangle inequality
        ``I1 + I2 >= I3``.
    added_mass : array_like, shape (6, 6), optional
        Symmetric positive semi-definite added-mass matrix ``M_A``, [linear; angular],
        about the link-frame origin in link axes [kg, kg m, kg m^2].
    name : str
        Optional label.
    """

    mass: float
    com: Array
    inertia: Array
    added_mass: Array | None = None
    name: str = field(default="")

    def __post_init__(self) -> None:
        owner = f"Link {self.name!r}" if self.name else "Link"
        try:
            m = float(self.mass)
        except (TypeError, ValueError) as exc:
            raise TypeError(f"{owner}: mass must be a real number, got {self.mass!r}") from exc
        if not (np.isfinite(m) and m > 0.0):
            raise ValueError(f"{owner}: mass must be finite and > 0 kg, got {m!r}")
        object.__setattr__(self, "mass", m)
        object.__setattr__(self, "com", _readonly(self.com, (3,), "com", owner))
        J = _readonly(self.inertia, (3, 3), "inertia", owner)
        _check_symmetric(J, "inertia", owner)
        ev = np.linalg.eigvalsh(0.5 * (J + J.T))
        tol = 1e-12 * max(float(np.max(np.abs(ev))), 1e-300)
        if ev[0] <= 0.0:
            raise ValueError(
                f"{owner}: inertia must be positive definite; principal moments {ev} kg m^2"
            )
        if ev[0] + ev[1] < ev[2] - tol:
            raise ValueError(
                f"{owner}: inertia violates the triangle inequality I1 + I2 >= I3 required of "
                f"a physical body; principal moments {ev} kg m^2"
            )
        object.__setattr__(self, "inertia", J)
        if self.added_mass is not None:
            MA = _readonly(self.added_mass, (6, 6), "added_mass", owner)
            _check_symmetric(MA, "added_mass", owner)
            evA = np.linalg.eigvalsh(0.5 * (MA + MA.T))
            tolA = 1e-12 * max(float(np.max(np.abs(evA))), 1e-300)
            if evA[0] < -tolA:
                raise ValueError(
                    f"{owner}: added_mass must be positive semi-definite; eigenvalues {evA}"
                )
            object.__setattr__(self, "added_mass", MA)
        if not isinstance(self.name, str):
            raise TypeError(f"Link: name must be a str, got {self.name!r}")

    def rigid_inertia(self) -> Array:
        """Rigid-body 6x6 spatial inertia about the link origin, link axes, [lin; ang].

        Returns
        -------
        ndarray, shape (6, 6)
            ``[[m 1, -m c^], [m c^, I_o]]`` [kg, kg m, kg m^2].
        """
        return fr.spatial_inertia(self.mass, self.com, self.inertia)

    def spatial_inertia(self) -> Array:
        """Total 6x6 spatial inertia ``I_rigid + M_A`` about the link origin, link axes.

        Returns
        -------
        ndarray, shape (6, 6)
            Rigid inertia plus the symmetric part of the added mass (if any).
        """
        I6 = self.rigid_inertia()
        if self.added_mass is not None:
            I6 = I6 + 0.5 * (self.added_mass + self.added_mass.T)
        return I6

    def with_added_mass(self, added_mass: ArrayLike | None) -> Link:
        """Copy of this link with another added-mass matrix (``None`` removes it).

        Parameters
        ----------
        added_mass : array_like, shape (6, 6), or None
            Added-mass matrix about the link origin, link axes, [lin; ang].

        Returns
        -------
        Link
            New link with the same rigid properties and name.
        """
        return Link(self.mass, self.com, self.inertia, added_mass, self.name)


@dataclass(frozen=True, eq=False)
class JointLimits:
    """Position, velocity and effort limits of every joint of a chain (URDF ``<limit>``).

    Kept as data for controllers, checks and outputs; the dynamics does not enforce them.

    Parameters
    ----------
    lower, upper : array_like, shape (n,)
        Position limits [rad or m]; ``-inf`` / ``+inf`` where unbounded (continuous
        joints). ``lower <= upper``.
    velocity : array_like, shape (n,)
        Speed limits [rad/s or m/s], > 0 (``inf`` where none is given).
    effort : array_like, shape (n,)
        Torque / force limits [N m or N], > 0 (``inf`` where none is given).
    """

    lower: Array
    upper: Array
    velocity: Array
    effort: Array

    def __post_init__(self) -> None:
        arrs = {}
        for nm in ("lower", "upper", "velocity", "effort"):
            a = np.array(getattr(self, nm), dtype=float)
            if a.ndim != 1:
                raise ValueError(f"JointLimits: {nm} must be 1-D, got shape {a.shape}")
            if np.any(np.isnan(a)):
                raise ValueError(f"JointLimits: {nm} must not contain NaN, got {a!r}")
            arrs[nm] = a
        n = arrs["lower"].size
        for nm, a in arrs.items():
            if a.size != n:
                raise ValueError(
                    f"JointLimits: {nm} has {a.size} entries, lower has {n}; need one per joint"
                )
        if np.any(arrs["lower"] > arrs["upper"]):
            raise ValueError(
                f"JointLimits: need lower <= upper; got lower {arrs['lower']}, "
                f"upper {arrs['upper']}"
            )
        for nm in ("velocity", "effort"):
            if np.any(arrs[nm] <= 0.0):
                raise ValueError(f"JointLimits: {nm} must be > 0 (inf for none); got {arrs[nm]}")
        for nm, a in arrs.items():
            a.setflags(write=False)
            object.__setattr__(self, nm, a)

    @classmethod
    def unbounded(cls, n: int) -> JointLimits:
        """No limits on ``n`` joints (all infinite).

        Parameters
        ----------
        n : int
            Number of joints.

        Returns
        -------
        JointLimits
        """
        inf = np.full(n, np.inf)
        return cls(-inf, inf, inf, inf)

    @property
    def n(self) -> int:
        """Number of joints."""
        return int(self.lower.size)


def _check_transform(T: ArrayLike, name: str) -> Array:
    A = _readonly(T, (4, 4), name, "Chain")
    if not fr.is_rotation(A[:3, :3], tol=1e-9) or not np.allclose(A[3], [0, 0, 0, 1]):
        raise ValueError(
            f"Chain: {name} must be a homogeneous transform [[R, p], [0, 0, 0, 1]] with R a "
            f"rotation (orthonormal, det +1 within 1e-9); got\n{A}"
        )
    return A


@dataclass(frozen=True, eq=False)
class Chain:
    """Serial kinematic chain: joints, the links they move, base and tool transforms.

    Parameters
    ----------
    joints : sequence of DHJoint or GeneralJoint
        Joint ``i`` moves link ``i`` relative to link ``i-1`` (link 0 = frame 0).
    links : sequence of Link
        One per joint, each in its joint's child frame.
    base : array_like, shape (4, 4), optional
        Pose of frame 0 (joint 1's parent frame) in the base / vehicle frame. Identity by
        default.
    tool : array_like, shape (4, 4), optional
        Pose of the tool frame in the last link frame. Identity by default.
    name : str
        Label.
    limits : JointLimits, optional
        Joint position, velocity and effort limits; unbounded by default.
    """

    joints: tuple[JointModel, ...]
    links: tuple[Link, ...]
    base: Array = field(default_factory=lambda: np.eye(4))
    tool: Array = field(default_factory=lambda: np.eye(4))
    name: str = ""
    limits: JointLimits | None = None

    def __post_init__(self) -> None:
        joints = tuple(self.joints)
        links = tuple(self.links)
        if len(joints) == 0:
            raise ValueError("Chain: joints must contain at least one DHJoint, got none")
        for i, j in enumerate(joints):
            if not isinstance(j, JointModel):
                raise TypeError(
                    f"Chain: joints[{i}] must be a DHJoint or GeneralJoint, got "
                    f"{type(j).__name__}"
                )
        for i, lk in enumerate(links):
            if not isinstance(lk, Link):
                raise TypeError(f"Chain: links[{i}] must be a Link, got {type(lk).__name__}")
        if len(links) != len(joints):
            raise ValueError(
                f"Chain: need one Link per joint; got {len(joints)} joints and "
                f"{len(links)} links"
            )
        object.__setattr__(self, "joints", joints)
        object.__setattr__(self, "links", links)
        object.__setattr__(self, "base", _check_transform(self.base, "base"))
        object.__setattr__(self, "tool", _check_transform(self.tool, "tool"))
        if not isinstance(self.name, str):
            raise TypeError(f"Chain: name must be a str, got {self.name!r}")
        lim = JointLimits.unbounded(len(joints)) if self.limits is None else self.limits
        if not isinstance(lim, JointLimits):
            raise TypeError(f"Chain: limits must be JointLimits, got {type(lim).__name__}")
        if lim.n != len(joints):
            raise ValueError(
                f"Chain: limits cover {lim.n} joints, the chain has {len(joints)}"
            )
        object.__setattr__(self, "limits", lim)

    @property
    def n(self) -> int:
        """Number of joints (degrees of freedom)."""
        return len(self.joints)

    @property
    def dof(self) -> int:
        """Alias of :attr:`n`."""
        return len(self.joints)

    def spatial_inertias(self) -> Array:
        """Total (rigid + added) 6x6 inertias of all links, shape (n, 6, 6).

        Returns
        -------
        ndarray, shape (n, 6, 6)
            Each link's ``I_rigid + M_A`` about its origin, link axes.
        """
        return np.stack([lk.spatial_inertia() for lk in self.links])

    def rigid_inertias(self) -> Array:
        """Rigid 6x6 inertias of all links (no added mass), shape (n, 6, 6).

        Returns
        -------
        ndarray, shape (n, 6, 6)
            Each link's rigid spatial inertia about its origin, link axes [kg, kg m, kg m^2].
        """
        return np.stack([lk.rigid_inertia() for lk in self.links])

    def motion_subspaces(self) -> Array:
        """Joint motion subspaces in link coordinates, shape (n, 6).

        Returns
        -------
        ndarray, shape (n, 6)
            ``S_i`` [lin; ang] of each joint in its link frame.
        """
        return np.stack([j.motion_subspace for j in self.joints])

    @property
    def has_added_mass(self) -> bool:
        """Whether any link carries added mass."""
        return any(lk.added_mass is not None for lk in self.links)

    def replace(self, **changes: object) -> Chain:
        """Copy with some fields replaced (any of the constructor's fields).

        Parameters
        ----------
        **changes
            New values for any of ``joints``, ``links``, ``base``, ``tool``, ``name``,
            ``limits`` (limits are reset to unbounded when the joint count changes and no
            new limits are given).

        Returns
        -------
        Chain
            A new, validated chain (this one is unchanged).
        """
        kw: dict[str, object] = dict(
            joints=self.joints, links=self.links, base=self.base, tool=self.tool, name=self.name,
            limits=self.limits,
        )
        unknown = set(changes) - set(kw)
        if unknown:
            raise TypeError(
                f"Chain.replace: unknown field(s) {sorted(unknown)}; allowed {list(kw)}"
            )
        kw.update(changes)
        if "limits" not in changes and len(tuple(kw["joints"])) != self.n:  # type: ignore[arg-type]
            kw["limits"] = None
        return Chain(**kw)  # type: ignore[arg-type]


def make_link(
    mass: float,
    com: ArrayLike = (0.0, 0.0, 0.0),
    inertia: ArrayLike | None = None,
    *,
    ixx: float | None = None,
    iyy: float | None = None,
    izz: float | None = None,
    ixy: float = 0.0,
    ixz: float = 0.0,
    iyz: float = 0.0,
    products_sign: float = -1.0,
    added_mass: ArrayLike | None = None,
    name: str = "",
) -> Link:
    """Build a :class:`Link` from a full tensor or from moments and products of inertia.

    Parameters
    ----------
    mass : float
        Mass [kg].
    com : array_like, shape (3,)
        Centre of mass in the link frame [m].
    inertia : array_like, shape (3, 3), optional
        Inertia tensor about the COM; exclusive with ``ixx ...``.
    ixx, iyy, izz : float, optional
        Moments of inertia about the COM [kg m^2].
    ixy, ixz, iyz : float
        Products of inertia [kg m^2].
    products_sign : {-1.0, +1.0}
        The tensor's off-diagonal entries are ``products_sign * I_xy`` etc. The default
        -1 is the usual definition ``I_xy = int x y dm`` (tensor entry ``-I_xy``); use
        +1 when a table lists the tensor entries themselves.
    added_mass : array_like, shape (6, 6), optional
        Added-mass matrix about the link origin, link axes.
    name : str
        Label.

    Returns
    -------
    Link
    """
    if inertia is not None and any(v is not None for v in (ixx, iyy, izz)):
        raise ValueError("make_link: give either inertia or ixx/iyy/izz, not both")
    if products_sign not in (-1.0, 1.0):
        raise ValueError(f"make_link: products_sign must be -1 or +1, got {products_sign!r}")
    if inertia is None:
        if any(v is None for v in (ixx, iyy, izz)):
            raise ValueError("make_link: need inertia or all of ixx, iyy, izz")
        s = products_sign
        inertia = np.array(
            [[ixx, s * ixy, s * ixz], [s * ixy, iyy, s * iyz], [s * ixz, s * iyz, izz]],
            dtype=float,
        )
    return Link(float(mass), np.asarray(com, float), np.asarray(inertia, float), added_mass, name)


def with_point_mass(link: Link, mass: float, position: ArrayLike, name: str = "") -> Link:
    """The link with a point mass (a payload) rigidly fixed to it.

    The combined body's mass, centre of mass and inertia about that centre follow from the
    parallel-axis theorem: ``m = m_l + m_p``, ``c = (m_l c_l + m_p p) / m``,
    ``I = I_l + m_l (|d_l|^2 1 - d_l d_l^T) + m_p (|d_p|^2 1 - d_p d_p^T)`` with
    ``d_l = c_l - c``, ``d_p = p - c``. The link's added mass (if any) is kept; the payload
    adds none (a point has no displaced volume to accelerate).

    Parameters
    ----------
    link : Link
        The link.
    mass : float
        Payload mass [kg], >= 0 (0 returns the link unchanged).
    position : array_like, shape (3,)
        Payload position in the link frame [m].
    name : str
        Label of the result (default: the link's).

    Returns
    -------
    Link
    """
    m_p = float(mass)
    p = np.asarray(position, float).reshape(3)
    if not (np.isfinite(m_p) and m_p >= 0.0) or not np.all(np.isfinite(p)):
        raise ValueError(f"with_point_mass: mass = {mass!r}, position = {position!r}; need a "
                         "finite mass >= 0 and a finite position")
    if m_p == 0.0:
        return link
    m_l, c_l = float(link.mass), np.asarray(link.com, float)
    m = m_l + m_p
    c = (m_l * c_l + m_p * p) / m

    def shift(mm: float, d: np.ndarray) -> np.ndarray:
        return mm * (float(d @ d) * np.eye(3) - np.outer(d, d))

    inertia = np.asarray(link.inertia, float) + shift(m_l, c_l - c) + shift(m_p, p - c)
    return Link(m, c, inertia, link.added_mass, name or link.name)


def dh_chain(
    rows: Sequence[Mapping[str, object] | Sequence[float]],
    links: Sequence[Link],
    convention: str = "standard",
    joint_types: str | Sequence[str] = "revolute",
    *,
    base: ArrayLike | None = None,
    tool: ArrayLike | None = None,
    name: str = "",
) -> Chain:
    """Build a :class:`Chain` from a DH table.

    Parameters
    ----------
    rows : sequence
        One row per joint, either a mapping of :class:`DHJoint` field names (``a``,
        ``alpha``, ``d``, ``theta``, ``offset``, ``beta``, ``joint_type``, ``name``) or a
        sequence of numbers in the convention's usual order: ``(a, alpha, d, theta)`` for
        ``"standard"`` and ``"modified"`` (``a_{i-1}, alpha_{i-1}, d_i, theta_i``),
        ``(alpha, beta, d, a)`` for ``"paper000"`` (paper 000's ``DH_i``), optionally
        followed by ``offset``. Angles in rad.
    links : sequence of Link
        One per row.
    convention : {"standard", "modified", "paper000"}
        DH convention of every row.
    joint_types : str or sequence of str
        ``"revolute"`` / ``"prismatic"``, one for all or one per row (a mapping row's own
        ``joint_type`` wins).
    base, tool : array_like, shape (4, 4), optional
        Fixed transforms (see :class:`Chain`).
    name : str
        Label.

    Returns
    -------
    Chain
    """
    n = len(rows)
    types = [joint_types] * n if isinstance(joint_types, str) else list(joint_types)
    if len(types) != n:
        raise ValueError(f"dh_chain: joint_types has {len(types)} entries for {n} rows")
    joints = []
    for i, (row, jt) in enumerate(zip(rows, types, strict=True)):
        if isinstance(row, Mapping):
            kw = dict(row)
            kw.setdefault("joint_type", jt)
            kw["convention"] = convention
            joints.append(DHJoint(**kw))  # type: ignore[arg-type]
            continue
        vals = [float(v) for v in row]  # type: ignore[union-attr]
        if len(vals) not in (4, 5):
            raise ValueError(f"dh_chain: rows[{i}] must have 4 or 5 numbers, got {len(vals)}")
        off = vals[4] if len(vals) == 5 else 0.0
        if convention == "paper000":
            al, be, d, a = vals[:4]
            joints.append(DHJoint.paper000(al, be, d, a, jt, off))  # type: ignore[arg-type]
        else:
            a, al, d, th = vals[:4]
            joints.append(DHJoint(a, al, d, th, convention, jt, off))  # type: ignore[arg-type]
    return Chain(
        tuple(joints),
        tuple(links),
        np.eye(4) if base is None else np.asarray(base, float),
        np.eye(4) if tool is None else np.asarray(tool, float),
        name,
    )
