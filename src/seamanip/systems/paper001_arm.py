"""Paper 001's ship-mounted 2-DoF azimuth/elevation manipulator (its Tables 1 and 6).

Kinematics (Table 1, Craig's modified DH, eq. 5)::

    i   theta_i   alpha_{i-1}   a_{i-1}   d_i
    1   theta_l1  0             0         0        azimuth, about the ship's vertical
    2   theta_l2  90 deg        0         0        elevation, about a horizontal axis
    3   0         0             0         r        tool frame

so ``0_1T = Rz(theta_l1)`` (eq. 6) and ``1_2T = Rx(90 deg) Rz(theta_l2)`` (eq. 7): the
elevation axis ``z_2`` is ``-y_1`` (horizontal) and the arm's ``x_2`` axis is raised by
``theta_l2`` above the horizontal. Row 3 puts the tool frame at ``r`` along ``z_2`` (the
elevation axis, as printed); the paper gives no value of ``r`` and the frame is massless, so
it does not enter the dynamics. We keep ``r`` as a parameter (default 0 m).

Mass properties (Table 6): masses ``m1 = 150 kg, m2 = 128 kg``; centres of mass
``r_1 = (0, 0.19, 0) m``, ``r_2 = (0.64, 0.45, 0.40) m``; inertias about the COM
``I_xx, I_yy, I_zz`` and products ``I_xy, I_yz, I_xz``; ``g_z = 9.81``.

Interpretation of Table 6 (not stated by the paper; our reading and its evidence)
----------------------------------------------------------------------------------
* **Frames.** ``r_i`` and ``I_i`` are in link ``i``'s own DH frame ``{i}`` (Craig's
  convention, which the paper follows for its DH table), the inertia about the COM with
  axes parallel to ``{i}``. Evidence: Tables 4-5 contain ``m2 g r_x2 cos(theta_l2)`` as the
  elevation gravity torque, i.e. ``r_x2`` lies along ``x_2``, the axis raised by
  ``theta_l2``; and ``I_zz1`` (about ``z_1``, the azimuth axis) and ``I_zz2 + m2 r_x2^2``
  (about ``z_2``, the elevation axis) are the joint-axis inertias there.
* **Products of inertia.** ``I_xy = int x y dm`` etc. (Craig's definition; tensor entries
  ``-I_xy``), selectable with ``products_sign``. The paper's own tables use none of them,
  so no printed result can decide the sign.
* **Which parameters the paper's results use.** Tables 4-5 keep only ``m2``, ``r_x2`` and
  the diagonal inertias ``I_xx1, I_yy1, I_zz1, I_xx2, I_yy2, I_zz2``: ``m1``, ``r_y1``,
  ``r_y2``, ``r_z2`` and every product of inertia are absent. Table 7's undisturbed maxima
  (2.895 N m, 803.943 N m) are reproduced by that reduced model to 0.06 % and 0.00002 %,
  and *not* by the full Table 6 model (see ``docs/paper001_trajectory.md``). Both variants
  are available: ``variant="full"`` (everything in Table 6) and ``variant="paper"`` (the
  subset used in Tables 4-5).

Frame conversion to the internal convention (FRD / NED, :mod:`seamanip.frames`)
-------------------------------------------------------------------------------
Paper 001's ship frame is x forward, y to port, z up (FLU), its world Z-up, gravity
``-9.81 z``. The DH frame 0 of the arm is that Z-up ship frame placed at the mounting point.
The numeric :class:`~seamanip.dynamics.model.Chain` is built in the internal FRD ship body
frame, so its ``base`` transform is ``[[T, p_mount_FRD], [0, 1]]`` with
``T = diag(1, -1, -1)`` (rotation of pi about x, :data:`seamanip.frames.T_FLU_TO_FRD`):
frame 0's z axis points up, i.e. along -z of FRD. Gravity is then ``+9.81`` along NED z.
"""

from __future__ import annotations

import unicodedata
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike

from seamanip import frames as fr
from seamanip.dynamics.lagrange import SymbolicChain, SymbolicJoint, SymbolicLink

if TYPE_CHECKING:
    from seamanip.control.trajectory import TrajectorySample
    from seamanip.dynamics.model import Chain

Variant = Literal["full", "paper"]
VARIANTS: tuple[str, ...] = ("full", "paper")

#: Table 6 of paper 001, SI units. Products of inertia are ``I_xy = int x y dm`` (see
#: module docstring).
TABLE6: dict[str, float] = {
    "m_1": 150.0, "m_2": 128.0,
    "r_x1": 0.00, "r_y1": 0.19, "r_z1": 0.00,
    "r_x2": 0.64, "r_y2": 0.45, "r_z2": 0.40,
    "I_xx1": 4.25, "I_yy1": 5.45, "I_zz1": 5.98,
    "I_xy1": 0.043, "I_yz1": 0.553, "I_xz1": 0.012,
    "I_xx2": 0.108, "I_yy2": 14.745, "I_zz2": 14.74,
    "I_xy2": 0.083, "I_yz2": 0.002, "I_xz2": 0.019,
    "g": 9.81,
}

#: Parameters kept by paper 001's Tables 4-5 (the others are set to zero in "paper").
PAPER_SUBSET: tuple[str, ...] = (
    "m_1", "m_2", "r_x2", "I_xx1", "I_yy1", "I_zz1", "I_xx2", "I_yy2", "I_zz2", "g",
)

#: Joint ranges from paper 001 Sect. II [rad]: azimuth 360 deg, elevation -20..60 deg.
AZIMUTH_RANGE = (-2.0 * np.pi, 2.0 * np.pi)
ELEVATION_RANGE = (np.radians(-20.0), np.radians(60.0))

JOINT_NAMES = ("θ_l1", "θ_l2")
JOINT_LATEX = (r"\theta_{l_1}", r"\theta_{l_2}")


def _check_variant(variant: str) -> None:
    if variant not in VARIANTS:
        raise ValueError(f"variant = {variant!r}; allowed {VARIANTS}")


def parameters(variant: Variant = "full") -> dict[str, float]:
    """Table 6 values, all (``"full"``) or with the ones Tables 4-5 drop set to zero.

    Parameters
    ----------
    variant : {'full', 'paper'}

    Returns
    -------
    dict
        Symbol name -> value (SI).
    """
    _check_variant(variant)
    if variant == "full":
        return dict(TABLE6)
    return {k: (v if k in PAPER_SUBSET else 0.0) for k, v in TABLE6.items()}


def _inertia(ixx: object, iyy: object, izz: object, ixy: object, iyz: object, ixz: object,
             products_sign: float) -> sp.Matrix:
    s = products_sign
    return sp.Matrix([[ixx, s * ixy, s * ixz], [s * ixy, iyy, s * iyz],
                      [s * ixz, s * iyz, izz]])


def symbolic_chain(
    variant: Variant = "full", numeric: bool = False, products_sign: float = -1.0,
    base: ArrayLike | None = None,
) -> SymbolicChain:
    """The arm as a :class:`~seamanip.dynamics.lagrange.SymbolicChain` (Z-up frames).

    Parameters
    ----------
    variant : {'full', 'paper'}
        ``'full'``: every Table 6 parameter (COMs in three axes, full inertia tensors);
        ``'paper'``: only those in Tables 4-5 (``m2, r_x2``, diagonal inertias).
    numeric : bool
        Put Table 6's numbers in (True) or keep named symbols ``m_2, r_x2, I_xx2, ...``
        (False).
    products_sign : {-1.0, +1.0}
        Tensor off-diagonal entries are ``products_sign * I_xy`` etc.
    base : array_like, shape (4, 4), optional
        Pose of DH frame 0 in the Z-up ship frame (default: the ship origin, as paper 001
        eq. 2).

    Returns
    -------
    SymbolicChain
    """
    _check_variant(variant)
    if products_sign not in (-1.0, 1.0):
        raise ValueError(f"products_sign = {products_sign!r}; allowed -1.0 or +1.0")
    vals = parameters(variant)

    sign = sp.Integer(int(products_sign))

    def p(name: str) -> object:
        if variant == "paper" and name not in PAPER_SUBSET:
            return sp.Integer(0)
        if numeric:
            return sp.Float(vals[name])
        return sp.Symbol(name, real=True) if not name.startswith(("m_", "I_")) \
            else sp.Symbol(name, positive=True)

    links = []
    for i in (1, 2):
        com = sp.Matrix([p(f"r_x{i}"), p(f"r_y{i}"), p(f"r_z{i}")])
        J = _inertia(p(f"I_xx{i}"), p(f"I_yy{i}"), p(f"I_zz{i}"), p(f"I_xy{i}"),
                     p(f"I_yz{i}"), p(f"I_xz{i}"), sign)
        links.append(SymbolicLink(p(f"m_{i}"), com, J))
    joints = (SymbolicJoint.modified_dh(0, 0, 0, 0),
              SymbolicJoint.modified_dh(0, sp.pi / 2, 0, 0))
    g = sp.Float(TABLE6["g"]) if numeric else sp.Symbol("g", positive=True)
    B = sp.eye(4) if base is None else sp.Matrix(np.asarray(base, dtype=float))
    return SymbolicChain(joints, tuple(links), sp.ImmutableMatrix(B),
                         sp.ImmutableMatrix([0, 0, -g]), JOINT_NAMES, JOINT_LATEX,
                         f"paper001 arm ({variant})")


@dataclass(frozen=True)
class MountPoint:
    """Where DH frame 0 of the arm sits on the ship.

    Attributes
    ----------
    position_zup : tuple of float
        Mounting point in the Z-up ship frame (x fwd, y port, z up) [m], relative to the
        ship's reference origin (paper 001 Table 2: its centre of gravity).
    """

    position_zup: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def base_zup(self) -> np.ndarray:
        """Pose of frame 0 in the Z-up ship frame (pure translation).

        Returns
        -------
        ndarray, shape (4, 4)
        """
        return fr.homogeneous(np.eye(3), np.asarray(self.position_zup, float))

    def base_frd(self) -> np.ndarray:
        """Pose of frame 0 in the FRD ship body frame: ``[[T, T p], [0, 1]]``.

        Returns
        -------
        ndarray, shape (4, 4)
            ``T = diag(1, -1, -1)`` maps the Z-up mount axes to FRD.
        """
        p = np.asarray(self.position_zup, float)
        return fr.homogeneous(fr.T_FLU_TO_FRD, fr.T_FLU_TO_FRD @ p)


@dataclass(frozen=True)
class LinkMass:
    """A user's mass properties for one link of the arm (None: keep Table 6's value).

    Attributes
    ----------
    mass_kg : float, optional
        Link mass [kg].
    com_m : tuple of float, optional
        Centre of mass in the link's DH frame ``{i}`` [m] (Table 6's ``r_i``).
    inertia_kg_m2 : tuple of tuple of float, optional
        Inertia tensor about the centre of mass, axes of ``{i}`` [kg m^2] (tensor entries,
        i.e. ``-I_xy`` off the diagonal for Craig's products).
    """

    mass_kg: float | None = None
    com_m: tuple[float, float, float] | None = None
    inertia_kg_m2: tuple[tuple[float, float, float], ...] | None = None


@dataclass(frozen=True)
class Payload:
    """A point-mass payload carried by the elevation link (link 2).

    Attributes
    ----------
    mass_kg : float
        Payload mass [kg] (>= 0).
    position_m : tuple of float
        Its position in link 2's DH frame ``{2}`` [m] (``x_2`` along the arm, raised by the
        elevation angle; ``z_2`` the elevation axis).
    """

    mass_kg: float = 0.0
    position_m: tuple[float, float, float] = (0.0, 0.0, 0.0)


def chain(
    variant: Variant = "full", mount: MountPoint | None = None, tool_offset_m: float = 0.0,
    products_sign: float = -1.0, links: tuple[LinkMass | None, LinkMass | None] = (None, None),
    payload: Payload | None = None,
) -> Chain:
    """The arm as a numeric :class:`~seamanip.dynamics.model.Chain` in the FRD ship frame.

    Parameters
    ----------
    variant : {'full', 'paper'}
        See :func:`symbolic_chain`.
    mount : MountPoint, optional
        Mounting point (default: ship origin, paper 001 eq. 2).
    tool_offset_m : float
        Table 1's ``r``: tool frame at ``r`` along ``z_2`` (no value in the paper).
    products_sign : {-1.0, +1.0}
        Sign convention of the products of inertia (see module docstring).
    links : (LinkMass or None, LinkMass or None)
        A user's mass, centre of mass and inertia of the azimuth and elevation links, each
        field replacing the variant's value (None keeps it).
    payload : Payload, optional
        A point mass fixed to the elevation link
        (:func:`seamanip.multibody.model.with_point_mass`).

    Returns
    -------
    Chain
    """
    from seamanip.dynamics.model import Chain, make_link
    from seamanip.kinematics.dh import DHJoint
    from seamanip.multibody.model import Link, with_point_mass

    _check_variant(variant)
    if not np.isfinite(tool_offset_m):
        raise ValueError(f"tool_offset_m = {tool_offset_m!r}; must be finite")
    v = parameters(variant)
    base_links = tuple(
        make_link(
            v[f"m_{i}"],
            (v[f"r_x{i}"], v[f"r_y{i}"], v[f"r_z{i}"]),
            ixx=v[f"I_xx{i}"], iyy=v[f"I_yy{i}"], izz=v[f"I_zz{i}"],
            ixy=v[f"I_xy{i}"], ixz=v[f"I_xz{i}"], iyz=v[f"I_yz{i}"],
            products_sign=products_sign, name=nm,
        )
        for i, nm in ((1, "azimuth"), (2, "elevation"))
    )
    if len(links) != 2:
        raise ValueError(f"links: need 2 entries (azimuth, elevation), got {len(links)}")
    built = []
    for link, user in zip(base_links, links, strict=True):
        if user is not None:
            link = Link(link.mass if user.mass_kg is None else float(user.mass_kg),
                        link.com if user.com_m is None else np.asarray(user.com_m, float),
                        link.inertia if user.inertia_kg_m2 is None
                        else np.asarray(user.inertia_kg_m2, float), None, link.name)
        built.append(link)
    if payload is not None:
        built[1] = with_point_mass(built[1], payload.mass_kg, payload.position_m)
    links_out = tuple(built)
    joints = (DHJoint.modified(0.0, 0.0, 0.0, 0.0, name="azimuth"),
              DHJoint.modified(0.0, np.pi / 2, 0.0, 0.0, name="elevation"))
    mount = mount or MountPoint()
    tool = fr.homogeneous(np.eye(3), [0.0, 0.0, float(tool_offset_m)])
    name = f"paper001 arm ({variant})" + (" with user mass properties"
                                           if any(links) or payload else "")
    return Chain(joints, links_out, mount.base_frd(), tool, name)


# ---------------------------------------------------------------------------------------
# The undisturbed case (paper 001 Sect. III, Fig. 6, Table 7)
# ---------------------------------------------------------------------------------------
#: Duration of the joint motions [s] (Fig. 6: 30 s).
DURATION_S = 30.0
#: Azimuth start/end [deg]: a full turn, 1.875 * 360 / 30 = 22.5 deg/s peak (Table 7:
#: 22.492 deg/s; see docs/paper001_trajectory.md).
AZIMUTH_DEG = (0.0, 360.0)
#: Elevation start/end [deg]: 60 deg of travel from the horizontal, 3.75 deg/s peak
#: (Table 7: 3.749 deg/s); the start angle 0 deg is the one that reproduces Table 7's
#: 803.943 N m (docs/paper001_trajectory.md lists the rejected alternatives).
ELEVATION_DEG = (0.0, 60.0)

#: Table 7, undisturbed column.
TABLE7_UNDISTURBED: dict[str, dict[str, float]] = {
    "azimuth": {"max_abs_speed_deg_s": 22.492, "max_abs_torque_Nm": 2.895},
    "elevation": {"max_abs_speed_deg_s": 3.749, "max_abs_torque_Nm": 803.943},
}


def undisturbed_trajectory(
    t: ArrayLike, azimuth_deg: tuple[float, float] = AZIMUTH_DEG,
    elevation_deg: tuple[float, float] = ELEVATION_DEG, duration_s: float = DURATION_S,
) -> TrajectorySample:
    """Rest-to-rest quintic joint trajectories of paper 001's Fig. 6.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times [s]; after ``duration_s`` the joints rest at the end angles.
    azimuth_deg, elevation_deg : (float, float)
        Start and end angles [deg].
    duration_s : float
        Motion time [s].

    Returns
    -------
    TrajectorySample
        ``q, qd, qdd`` in rad, rad/s, rad/s^2, columns (azimuth, elevation).
    """
    from seamanip.control.trajectory import rest_to_rest

    lo, hi = ELEVATION_RANGE
    for e in elevation_deg:
        if not (np.degrees(lo) - 1e-9 <= e <= np.degrees(hi) + 1e-9):
            raise ValueError(
                f"elevation_deg = {elevation_deg}: {e} deg is outside the arm's range "
                f"[{np.degrees(lo):.0f}, {np.degrees(hi):.0f}] deg (paper 001 Sect. II)"
            )
    q0 = np.radians([azimuth_deg[0], elevation_deg[0]])
    q1 = np.radians([azimuth_deg[1], elevation_deg[1]])
    return rest_to_rest(q0, q1, duration_s, t)


def undisturbed_maxima(
    variant: Variant = "paper", dt: float = 1e-3, products_sign: float = -1.0,
    azimuth_deg: tuple[float, float] = AZIMUTH_DEG,
    elevation_deg: tuple[float, float] = ELEVATION_DEG,
) -> dict[str, dict[str, float]]:
    """Peak |speed| and |torque| per joint for the undisturbed arm (fixed, level base).

    Computed with the recursive Newton-Euler inverse dynamics
    (:func:`seamanip.dynamics.rnea.rnea`) on the grid ``0, dt, ..., 30 s``.

    Parameters
    ----------
    variant : {'full', 'paper'}
        Parameter set (see module docstring).
    dt : float
        Sampling step [s].
    products_sign : {-1.0, +1.0}
        Products-of-inertia convention.
    azimuth_deg, elevation_deg : (float, float)
        Start/end angles [deg].

    Returns
    -------
    dict
        ``{"azimuth": {"max_abs_speed_deg_s", "max_abs_torque_Nm", "time_of_max_torque_s"},
        "elevation": {...}}``.
    """
    from seamanip.dynamics.rnea import rnea

    if not (np.isfinite(dt) and 0.0 < dt <= DURATION_S):
        raise ValueError(f"dt = {dt!r} s; need 0 < dt <= {DURATION_S}")
    t = np.arange(0.0, DURATION_S + 0.5 * dt, dt)
    s = undisturbed_trajectory(t, azimuth_deg, elevation_deg)
    tau = rnea(chain(variant, products_sign=products_sign), s.q, s.qd, s.qdd).tau
    out = {}
    for j, name in enumerate(("azimuth", "elevation")):
        k = int(np.argmax(np.abs(tau[:, j])))
        out[name] = {
            "max_abs_speed_deg_s": float(np.degrees(np.max(np.abs(s.qd[:, j])))),
            "max_abs_torque_Nm": float(abs(tau[k, j])),
            "time_of_max_torque_s": float(t[k]),
        }
    return out


# ---------------------------------------------------------------------------------------
# Paper 001's printed Tables 4 and 5, transcribed for term-by-term comparison
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True)
class PrintedRow:
    """One row of paper 001's Table 4 or 5 as printed, and how we read it.

    Attributes
    ----------
    group : str
        "Inertia", "Coriolis", "Centripetal" or "Gravity".
    printed_variable : str
        The variable as it appears in our copy of the paper (a text extraction).
    variable : str
        Our reading: product of the coordinates' text names (``"1"`` for gravity).
    coefficient : sympy expression
        The printed coefficient, with the notes' corrections applied.
    note : str
        What was corrected or resolved, empty if the row is taken literally.
    """

    group: str
    printed_variable: str
    variable: str
    coefficient: sp.Expr
    note: str = ""


def printed_tables() -> dict[str, list[PrintedRow]]:
    """Paper 001's Tables 4 (azimuth) and 5 (elevation), transcribed row by row.

    Symbols have the names of :func:`symbolic_chain` (``variant="paper"``) and of the
    coordinates in :mod:`seamanip.dynamics.lagrange` (roll ``φ``, pitch ``θ``, yaw ``ψ``).
    Our copy of the paper is a text extraction in which the paper's roll glyph and pitch
    glyph (ϕ, φ) are not reliably distinct, ``X_S``/``Y_S`` are sometimes read as ``χ_S``
    and ``ψ_S``; where the printed variable is ambiguous it is resolved by the row's
    position in the table (the rows follow the order X, Y, Z, roll, pitch, yaw) and noted.

    Returns
    -------
    dict
        ``{"azimuth": [PrintedRow, ...], "elevation": [...]}``.
    """
    S = {n: sp.Symbol(n, positive=True) for n in
         ("m_2", "I_xx1", "I_yy1", "I_zz1", "I_xx2", "I_yy2", "I_zz2", "g")}
    rx = sp.Symbol("r_x2", real=True)
    t1, t2 = (sp.Symbol(n, real=True) for n in JOINT_NAMES)
    ph, th = sp.Symbol("φ", real=True), sp.Symbol("θ", real=True)
    m2, g = S["m_2"], S["g"]
    s1, c1, s2, c2 = sp.sin(t1), sp.cos(t1), sp.sin(t2), sp.cos(t2)
    K = S["I_xx2"] - S["I_yy2"] - m2 * rx**2
    J = S["I_zz1"] + S["I_xx2"] * s2**2 + (S["I_yy2"] + m2 * rx**2) * c2**2
    B = S["I_xx1"] - S["I_yy1"] - S["I_zz2"] - m2 * rx**2 \
        + (S["I_yy2"] + m2 * rx**2) * s2**2 + S["I_xx2"] * c2**2
    L2 = S["I_zz2"] + m2 * rx**2
    half = sp.Rational(1, 2)
    pos = "pitch by position (roll/pitch glyphs not distinct in our copy)"
    typo_r = "printed m_2 r^2: r read as r_x2 (the only length in the table)"
    nodot = "printed without the dot: a velocity squared"
    az = [
        PrintedRow("Inertia", "θ̈_l1", "θ̈_l1", J),
        PrintedRow("Inertia", "Ẍ_S", "Ẍ_S", -m2 * rx * s1 * c2),
        PrintedRow("Inertia", "Ÿ_S", "Ÿ_S", m2 * rx * c1 * c2),
        PrintedRow("Inertia", "φ̈", "φ̈", half * K * c1 * sp.sin(2 * t2)),
        PrintedRow("Inertia", "ψ̈", "θ̈", half * K * s1 * sp.sin(2 * t2), pos),
        PrintedRow("Inertia", "ψ̈", "ψ̈", J),
        PrintedRow("Coriolis", "θ̇_l1 θ̇_l2", "θ̇_l1*θ̇_l2", K * sp.sin(2 * t2)),
        PrintedRow("Coriolis", "θ̇_l2 φ̇", "θ̇_l2*φ̇",
                   (K * sp.cos(2 * t2) - S["I_zz2"] - m2 * rx**2) * c1),
        PrintedRow("Coriolis", "θ̇_l2 ψ̇", "θ̇_l2*θ̇",
                   (K * sp.cos(2 * t2) - S["I_zz2"] - m2 * rx**2) * s1, pos),
        PrintedRow("Coriolis", "θ̇_l2 ψ̇", "θ̇_l2*ψ̇", K * sp.sin(2 * t2)),
        PrintedRow("Coriolis", "Ẋ_S ψ̇", "Ẋ_S*ψ̇", m2 * rx * c1 * c2),
        PrintedRow("Coriolis", "Ẏ_S ψ̇", "Ẏ_S*ψ̇", m2 * rx * s1 * c2),
        PrintedRow("Coriolis", "Ż_S φ̇", "Ż_S*φ̇", -m2 * rx * c1 * c2),
        PrintedRow("Coriolis", "Ż_S ψ̇", "Ż_S*θ̇", -m2 * rx * s1 * c2, pos),
        PrintedRow("Coriolis", "φ̇ ψ̇", "φ̇*θ̇", -B * sp.cos(2 * t1),
                   pos + "; " + typo_r),
        PrintedRow("Coriolis", "φ̇ ψ̇", "φ̇*ψ̇", half * K * s1 * sp.sin(2 * t2)),
        PrintedRow("Coriolis", "φ̇ ψ̇", "θ̇*ψ̇", -half * K * c1 * sp.sin(2 * t2), pos),
        PrintedRow("Centripetal", "φ̇²", "φ̇**2", half * B * sp.sin(2 * t1)),
        PrintedRow("Centripetal", "ψ̇²", "θ̇**2", -half * B * sp.sin(2 * t1), pos),
        PrintedRow("Gravity", "", "1", m2 * g * rx * c2 * (s1 * sp.sin(th)
                                                        + c1 * sp.sin(ph) * sp.cos(th))),
    ]
    el = [
        PrintedRow("Inertia", "θ̈_l2", "θ̈_l2", L2),
        PrintedRow("Inertia", "χ̈_S", "Ẍ_S", -m2 * rx * c1 * s2, "χ_S read as X_S"),
        PrintedRow("Inertia", "ψ̈_S", "Ÿ_S", -m2 * rx * s1 * s2, "ψ_S read as Y_S"),
        PrintedRow("Inertia", "Z̈_S", "Z̈_S", m2 * rx * c2),
        PrintedRow("Inertia", "φ̈", "φ̈", L2 * s1),
        PrintedRow("Inertia", "ψ̈", "θ̈", -L2 * c1, pos),
        PrintedRow("Coriolis", "θ̇_l1 φ̇", "θ̇_l1*φ̇",
                   (-K * sp.cos(2 * t2) + S["I_zz2"] + m2 * rx**2) * c1),
        PrintedRow("Coriolis", "θ̇_l1 ψ̇", "θ̇_l1*θ̇",
                   (-K * sp.cos(2 * t2) + S["I_zz2"] + m2 * rx**2) * s1, pos + "; " + typo_r),
        PrintedRow("Coriolis", "θ̇_l1 ψ̇", "θ̇_l1*ψ̇", -K * sp.sin(2 * t2)),
        PrintedRow("Coriolis", "χ̇_S φ̇", "Ẋ_S*θ̇", -m2 * rx * c2, "χ_S read as X_S; " + pos),
        PrintedRow("Coriolis", "χ̇_S ψ̇", "Ẋ_S*ψ̇", -m2 * rx * s1 * s2, "χ_S read as X_S"),
        PrintedRow("Coriolis", "ψ̇_S φ̇", "Ẏ_S*φ̇", m2 * rx * c2, "ψ_S read as Y_S"),
        PrintedRow("Coriolis", "ψ̇_S ψ̇", "Ẏ_S*ψ̇", m2 * rx * c1 * s2, "ψ_S read as Y_S"),
        PrintedRow("Coriolis", "Ż_S φ̇", "Ż_S*φ̇", m2 * rx * s1 * s2),
        PrintedRow("Coriolis", "Ż_S ψ̇", "Ż_S*θ̇", -m2 * rx * c1 * s2, pos),
        PrintedRow("Coriolis", "φ̇ ψ̇", "φ̇*θ̇", half * K * sp.sin(2 * t1) * sp.sin(2 * t2), pos),
        PrintedRow("Coriolis", "φ̇ ψ̇", "φ̇*ψ̇", -K * c1 * sp.cos(2 * t2)),
        PrintedRow("Coriolis", "ψ̇ ψ̇", "θ̇*ψ̇", -K * s1 * sp.cos(2 * t2), pos),
        PrintedRow("Centripetal", "θ_l1²", "θ̇_l1**2", -half * K * sp.sin(2 * t2), nodot),
        PrintedRow("Centripetal", "φ²", "φ̇**2", half * K * c1**2 * sp.sin(2 * t2), nodot),
        PrintedRow("Centripetal", "ψ²", "θ̇**2", half * K * s1**2 * sp.sin(2 * t2),
                   nodot + "; " + pos),
        PrintedRow("Centripetal", "ψ²", "ψ̇**2", -half * K * sp.sin(2 * t2), nodot),
        PrintedRow("Gravity", "", "1", m2 * g * rx * (
            s2 * (c1 * sp.sin(th) - s1 * sp.sin(ph) * sp.cos(th))
            + c2 * sp.cos(ph) * sp.cos(th))),
    ]
    return {"azimuth": az, "elevation": el}


def _nfd(name: str) -> str:
    """Unicode-decomposed form, so that precomposed and combining dots compare equal."""
    return unicodedata.normalize("NFD", name)


@dataclass(frozen=True)
class RowComparison:
    """A printed row against our derivation (see :func:`compare_with_printed_tables`).

    Attributes
    ----------
    joint : str
        "azimuth" or "elevation".
    row : PrintedRow or None
        The paper's row (None for a term we derive that the paper does not print).
    ours : sympy expression
        Our coefficient of the same variable (0 if we have none).
    difference : sympy expression
        ``printed - ours`` in canonical trig-polynomial form; 0 when they agree.
    """

    joint: str
    row: PrintedRow | None
    ours: sp.Expr
    difference: sp.Expr

    @property
    def agrees(self) -> bool:
        """Whether the printed and derived coefficients are identical."""
        return self.difference == 0


def compare_with_printed_tables(rates: str = "body") -> list[RowComparison]:
    """Compare :func:`printed_tables` with our Lagrange-Euler derivation, term by term.

    Our derivation is done for the ``"paper"`` parameter subset, evaluated at level
    attitude (paper 001 prints no ship angle outside the gravity rows) and, for
    ``rates="body"``, re-expressed in ship-frame quasi-velocities (see
    :meth:`seamanip.dynamics.lagrange.LagrangeModel.at_level_attitude`).

    Parameters
    ----------
    rates : {'body', 'euler'}
        Reading of the paper's base velocities.

    Returns
    -------
    list of RowComparison
        One per printed row, then one per derived term the paper does not print.
    """
    from seamanip.dynamics.lagrange import canonical_trig, derive

    model = derive(symbolic_chain("paper")).at_level_attitude("expand", rates=rates)
    out: list[RowComparison] = []
    for j, joint in enumerate(("azimuth", "elevation")):
        terms = model.terms[j]
        ours: dict[str, sp.Expr] = {}
        for v, k in terms.inertia.items():
            ours[_nfd(v.name)] = k
        for (a, b), k in terms.coriolis.items():
            ours["*".join(sorted((_nfd(a.name), _nfd(b.name))))] = k
        for v, k in terms.centripetal.items():
            ours[f"{_nfd(v.name)}**2"] = k
        ours["1"] = terms.gravity
        seen = set()
        for row in printed_tables()[joint]:
            var = _nfd(row.variable)
            key = var if "*" not in var or "**" in var else "*".join(sorted(var.split("*")))
            seen.add(key)
            mine = ours.get(key, sp.Integer(0))
            diff = canonical_trig(row.coefficient - mine)
            out.append(RowComparison(joint, row, mine, diff))
        for key, mine in ours.items():
            if key not in seen and canonical_trig(mine) != 0:
                out.append(RowComparison(joint, None, mine, -mine))
    return out


def printed_tables_torques(
    q: ArrayLike, qd: ArrayLike, qdd: ArrayLike, base_rates: ArrayLike,
    base_rates_dot: ArrayLike, rpy: ArrayLike, values: dict[str, float] | None = None,
) -> np.ndarray:
    """Evaluate paper 001's Tables 4-5 as transcribed (:func:`printed_tables`).

    Parameters
    ----------
    q, qd, qdd : array_like, shape (n, 2)
        Joint angles, rates, accelerations (azimuth, elevation).
    base_rates : array_like, shape (n, 6)
        What is substituted for ``(X_S_dot, Y_S_dot, Z_S_dot, phi_dot, theta_dot,
        psi_dot)``: the ship-frame twist ``(u, v, w, p, q, r)`` for the exact reading
        (docs/paper001_lagrange.md), or earth-fixed rates and Euler-angle rates to
        reproduce a direct use of a motion solver's outputs.
    base_rates_dot : array_like, shape (n, 6)
        What is substituted for the double-dotted symbols.
    rpy : array_like, shape (n, 3)
        Roll, pitch, yaw (Z-up) for the gravity rows.
    values : dict, optional
        Parameters (default: Table 6 as used by the tables).

    Returns
    -------
    ndarray, shape (n, 2)
        Torques [N m].
    """
    vals = parameters("paper") if values is None else dict(values)
    arrays = {name: np.atleast_2d(np.asarray(x, dtype=float)) for name, x in
              (("q", q), ("qd", qd), ("qdd", qdd), ("base_rates", base_rates),
               ("base_rates_dot", base_rates_dot), ("rpy", rpy))}
    widths = {"q": 2, "qd": 2, "qdd": 2, "base_rates": 6, "base_rates_dot": 6, "rpy": 3}
    n = max(a.shape[0] for a in arrays.values())
    for name, a in arrays.items():
        if a.shape[1] != widths[name] or a.shape[0] not in (1, n):
            raise ValueError(f"printed_tables_torques: {name} has shape {a.shape}; need "
                             f"({n}, {widths[name]})")
    cols: dict[str, np.ndarray] = {}
    for i, jn in enumerate(JOINT_NAMES):
        cols[_nfd(jn)] = arrays["q"][:, i]
        cols[_nfd(jn[0] + "\u0307" + jn[1:])] = arrays["qd"][:, i]
        cols[_nfd(jn[0] + "\u0308" + jn[1:])] = arrays["qdd"][:, i]
    for i, bn in enumerate(("X_S", "Y_S", "Z_S", "φ", "θ", "ψ")):
        cols[_nfd(bn[0] + "\u0307" + bn[1:])] = arrays["base_rates"][:, i]
        cols[_nfd(bn[0] + "\u0308" + bn[1:])] = arrays["base_rates_dot"][:, i]
    cols[_nfd("φ")], cols[_nfd("θ")] = arrays["rpy"][:, 0], arrays["rpy"][:, 1]
    subs = {sp.Symbol(k, positive=True): v for k, v in vals.items() if k.startswith(("m_", "I_"))}
    subs[sp.Symbol("g", positive=True)] = vals["g"]
    subs[sp.Symbol("r_x2", real=True)] = vals["r_x2"]
    names = list(cols)
    syms = [sp.Symbol(k, real=True) for k in names]
    sym_of = dict(zip(names, syms, strict=True))
    out = np.zeros((n, 2))
    for j, joint in enumerate(("azimuth", "elevation")):
        total = sp.Integer(0)
        for row in printed_tables()[joint]:
            var = sp.Integer(1)
            if row.variable != "1":
                for part in row.variable.replace("**2", "^2").split("*"):
                    base, k = (part[:-2], 2) if part.endswith("^2") else (part, 1)
                    var = var * sym_of[_nfd(base)] ** k
            total += row.coefficient * var
        # the table's own symbols (NFC/NFD variants) -> ours, parameters -> numbers
        total = total.xreplace(subs)
        total = total.xreplace({s: sym_of[_nfd(s.name)] for s in total.free_symbols
                                if _nfd(s.name) in sym_of})
        f = sp.lambdify(syms, total, "numpy")
        out[:, j] = np.broadcast_to(f(*(np.broadcast_to(cols[k], (n,)) for k in names)), (n,))
    return out
