"""Compiled twin of :func:`seamanip.systems.rov_plant.rov_outputs` (the vehicle's signals).

The run loop reads a system's outputs at every controller and sensor sample (50 Hz for the
camera stabiliser); the numpy reference (:func:`~seamanip.systems.rov_plant.
rov_outputs_reference`, about 50 small numpy calls) then costs more than the compiled
physics between two samples. This module computes the same signals in one compiled call:
the hull quaternion (unit, ``w >= 0``: :func:`seamanip.frames.quat_normalize`), its matrix
and ZYX angles (:func:`seamanip.frames.matrix_to_rpy`, with its gimbal-lock rule), the
platform's tool pose through the compiled link poses
(:func:`seamanip.dynamics.kernels.joint_poses`), the camera's quaternion (Shepperd's
method, :func:`seamanip.frames.matrix_to_quat`), angles and position. Tested equal to the
reference to 1e-14 (``tests/systems/test_rov_system_fast.py``).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from numpy.typing import NDArray

from seamanip.dynamics.kernels import joint_poses
from seamanip.vehicles.kernels import quat_matrix

Array = NDArray[np.float64]

__all__ = ["rov_signals"]

_GIMBAL_EPS = 1e-9  # as seamanip.frames


@nb.njit(cache=True)
def _rpy(R, out, o):  # noqa: ANN001, ANN202
    """``frames.matrix_to_rpy`` of one matrix into ``out[o:o + 3]``."""
    s = -R[2, 0]
    if s > 1.0:
        s = 1.0
    elif s < -1.0:
        s = -1.0
    out[o + 1] = math.asin(s)
    c = math.hypot(R[0, 0], R[1, 0])
    if c > _GIMBAL_EPS:
        out[o] = math.atan2(R[2, 1], R[2, 2])
        out[o + 2] = math.atan2(R[1, 0], R[0, 0])
    else:
        out[o] = 0.0
        out[o + 2] = math.atan2(-R[0, 1], R[1, 1])


@nb.njit(cache=True)
def _quat(M, out, o):  # noqa: ANN001, ANN202
    """``frames.matrix_to_quat`` (Shepperd, then unit with ``w >= 0``) into ``out[o:o+4]``."""
    tr = M[0, 0] + M[1, 1] + M[2, 2]
    k = 0
    best = tr
    for j in range(3):
        if M[j, j] > best:  # np.argmax: the first of equal maxima
            best = M[j, j]
            k = j + 1
    if k == 0:
        s = 2.0 * math.sqrt(1.0 + tr)
        w, x, y, z = 0.25 * s, (M[2, 1] - M[1, 2]) / s, (M[0, 2] - M[2, 0]) / s, \
            (M[1, 0] - M[0, 1]) / s
    elif k == 1:
        s = 2.0 * math.sqrt(1.0 + M[0, 0] - M[1, 1] - M[2, 2])
        w, x, y, z = (M[2, 1] - M[1, 2]) / s, 0.25 * s, (M[0, 1] + M[1, 0]) / s, \
            (M[0, 2] + M[2, 0]) / s
    elif k == 2:
        s = 2.0 * math.sqrt(1.0 + M[1, 1] - M[0, 0] - M[2, 2])
        w, x, y, z = (M[0, 2] - M[2, 0]) / s, (M[0, 1] + M[1, 0]) / s, 0.25 * s, \
            (M[1, 2] + M[2, 1]) / s
    else:
        s = 2.0 * math.sqrt(1.0 + M[2, 2] - M[0, 0] - M[1, 1])
        w, x, y, z = (M[1, 0] - M[0, 1]) / s, (M[0, 2] + M[2, 0]) / s, \
            (M[1, 2] + M[2, 1]) / s, 0.25 * s
    nq = math.sqrt(w * w + x * x + y * y + z * z)
    sg = -1.0 if w / nq < 0.0 else 1.0
    out[o] = sg * w / nq
    out[o + 1] = sg * x / nq
    out[o + 2] = sg * y / nq
    out[o + 3] = sg * z / nq


@nb.njit(cache=True)
def rov_signals(cp: Array, tool: Array, x: Array, i_pos: int, i_quat: int, i_nu: int,
                i_q: int, i_qd: int, out: Array) -> None:
    """The signals of ``rov_outputs`` at state ``x`` into ``out`` (layout below).

    Parameters
    ----------
    cp : ndarray (n, 117)
        The platform chain (:func:`seamanip.dynamics.kernels.pack_chain`).
    tool : ndarray (4, 4)
        The chain's tool transform (last link to tool).
    x : ndarray
        State of the assembled system.
    i_pos, i_quat, i_nu, i_q, i_qd : int
        Start of the hull position, quaternion, body velocity, joint angles and joint rates
        in ``x``.
    out : ndarray (23 + 2 n,)
        Filled with ``hull_quat (4), hull_rpy (3), hull_rate (3), position_ned (3),
        camera_quat (4), camera_rpy (3), camera_position (3), q (n), qd (n)``.

    Returns
    -------
    None
    """
    n = cp.shape[0]
    w, a, b, c = x[i_quat], x[i_quat + 1], x[i_quat + 2], x[i_quat + 3]
    nq = math.sqrt(w * w + a * a + b * b + c * c)
    sg = -1.0 if w / nq < 0.0 else 1.0
    qt = np.empty(4)
    qt[0] = sg * w / nq
    qt[1] = sg * a / nq
    qt[2] = sg * b / nq
    qt[3] = sg * c / nq
    R = np.empty((3, 3))
    quat_matrix(qt, R)
    for k in range(4):
        out[k] = qt[k]
    _rpy(R, out, 4)
    for k in range(3):
        out[7 + k] = x[i_nu + 3 + k]
        out[10 + k] = x[i_pos + k]
    Rs = np.empty((n, 3, 3))
    ps = np.empty((n, 3))
    joint_poses(cp, x[i_q:i_q + n].copy(), Rs, ps)
    Rc = np.eye(3)
    pc = np.zeros(3)
    for i in range(n):
        for r in range(3):
            pc[r] += Rc[r, 0] * ps[i, 0] + Rc[r, 1] * ps[i, 1] + Rc[r, 2] * ps[i, 2]
        Rn = np.empty((3, 3))
        for r in range(3):
            for s in range(3):
                Rn[r, s] = Rc[r, 0] * Rs[i, 0, s] + Rc[r, 1] * Rs[i, 1, s] \
                    + Rc[r, 2] * Rs[i, 2, s]
        Rc = Rn
    # tool pose T = [Rc pc] tool; camera in NED: R T
    Rt = np.empty((3, 3))
    pt = np.empty(3)
    for r in range(3):
        for s in range(3):
            Rt[r, s] = Rc[r, 0] * tool[0, s] + Rc[r, 1] * tool[1, s] + Rc[r, 2] * tool[2, s]
        pt[r] = Rc[r, 0] * tool[0, 3] + Rc[r, 1] * tool[1, 3] + Rc[r, 2] * tool[2, 3] + pc[r]
    Rw = np.empty((3, 3))
    for r in range(3):
        for s in range(3):
            Rw[r, s] = R[r, 0] * Rt[0, s] + R[r, 1] * Rt[1, s] + R[r, 2] * Rt[2, s]
        out[20 + r] = x[i_pos + r] + R[r, 0] * pt[0] + R[r, 1] * pt[1] + R[r, 2] * pt[2]
    _quat(Rw, out, 13)
    _rpy(Rw, out, 17)
    for k in range(n):
        out[23 + k] = x[i_q + k]
        out[23 + n + k] = x[i_qd + k]
