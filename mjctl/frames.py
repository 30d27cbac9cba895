"""The one place where MuJoCo's z-up world meets aerospace attitude conventions.

World frame: MuJoCo's, x forward (toward the wall in the perching scene), y left, z up.
Body frame: FLU (x forward, y left, z up = thrust axis).  Euler angles are Z-Y-X (yaw psi,
pitch theta, roll phi) with R = Rz(psi) Ry(theta) Rx(phi) mapping body to world.  A positive
pitch rotates the nose down and tilts the thrust toward +x; this is the convention of the
standard quadrotor model that P4 Eq. (3) uses (x-acceleration (c phi s theta c psi + s phi s psi) u1/m).

All functions take a leading batch axis: quaternions (n, 4) as w, x, y, z; rotation
matrices (n, 3, 3); angles in radians.  They are written with element-wise numpy only (no
BLAS matmul), so row k of a batch is bit-identical to the same row computed alone.
"""

from __future__ import annotations

import numpy as np


def quat_to_rotmat(q: np.ndarray) -> np.ndarray:
    """Body-to-world rotation matrices (n, 3, 3) from unit quaternions (n, 4), w first."""
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    r = np.empty((q.shape[0], 3, 3))
    r[:, 0, 0] = 1 - 2 * (y * y + z * z)
    r[:, 0, 1] = 2 * (x * y - w * z)
    r[:, 0, 2] = 2 * (x * z + w * y)
    r[:, 1, 0] = 2 * (x * y + w * z)
    r[:, 1, 1] = 1 - 2 * (x * x + z * z)
    r[:, 1, 2] = 2 * (y * z - w * x)
    r[:, 2, 0] = 2 * (x * z - w * y)
    r[:, 2, 1] = 2 * (y * z + w * x)
    r[:, 2, 2] = 1 - 2 * (x * x + y * y)
    return r


def euler_zyx_to_rotmat(rpy: np.ndarray) -> np.ndarray:
    """R = Rz(yaw) Ry(pitch) Rx(roll) (n, 3, 3) from (n, 3) roll, pitch, yaw in rad.

    Well defined at every attitude, pitch = +-90 deg included (only the inverse map is singular).
    """
    cr, sr = np.cos(rpy[:, 0]), np.sin(rpy[:, 0])
    cp, sp = np.cos(rpy[:, 1]), np.sin(rpy[:, 1])
    cy, sy = np.cos(rpy[:, 2]), np.sin(rpy[:, 2])
    r = np.empty((rpy.shape[0], 3, 3))
    r[:, 0, 0] = cy * cp
    r[:, 0, 1] = cy * sp * sr - sy * cr
    r[:, 0, 2] = cy * sp * cr + sy * sr
    r[:, 1, 0] = sy * cp
    r[:, 1, 1] = sy * sp * sr + cy * cr
    r[:, 1, 2] = sy * sp * cr - cy * sr
    r[:, 2, 0] = -sp
    r[:, 2, 1] = cp * sr
    r[:, 2, 2] = cp * cr
    return r


def euler_zyx_to_quat(rpy: np.ndarray) -> np.ndarray:
    """Unit quaternions (n, 4), w first, of R = Rz(yaw) Ry(pitch) Rx(roll), from (n, 3) rad."""
    cr, sr = np.cos(0.5 * rpy[:, 0]), np.sin(0.5 * rpy[:, 0])
    cp, sp = np.cos(0.5 * rpy[:, 1]), np.sin(0.5 * rpy[:, 1])
    cy, sy = np.cos(0.5 * rpy[:, 2]), np.sin(0.5 * rpy[:, 2])
    q = np.empty((rpy.shape[0], 4))
    q[:, 0] = cr * cp * cy + sr * sp * sy
    q[:, 1] = sr * cp * cy - cr * sp * sy
    q[:, 2] = cr * sp * cy + sr * cp * sy
    q[:, 3] = cr * cp * sy - sr * sp * cy
    return q


def quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product a b (n, 4), w first: the rotation b followed by a (R_a R_b)."""
    aw, ax, ay, az = a[:, 0], a[:, 1], a[:, 2], a[:, 3]
    bw, bx, by, bz = b[:, 0], b[:, 1], b[:, 2], b[:, 3]
    q = np.empty(np.broadcast_shapes(a.shape, b.shape))
    q[:, 0] = aw * bw - ax * bx - ay * by - az * bz
    q[:, 1] = aw * bx + ax * bw + ay * bz - az * by
    q[:, 2] = aw * by - ax * bz + ay * bw + az * bx
    q[:, 3] = aw * bz + ax * by - ay * bx + az * bw
    return q


def rotmat_to_euler_zyx(r: np.ndarray) -> np.ndarray:
    """(n, 3) roll, pitch, yaw in rad from body-to-world matrices (n, 3, 3).

    At pitch = +-90 deg roll and yaw are not separable (gimbal lock); this returns a valid
    pair (roll absorbs the difference).  Controllers here never difference Euler angles near
    that point: they use :func:`attitude_error`, which is singularity-free.
    """
    pitch = np.arcsin(np.clip(-r[:, 2, 0], -1.0, 1.0))
    roll = np.arctan2(r[:, 2, 1], r[:, 2, 2])
    yaw = np.arctan2(r[:, 1, 0], r[:, 0, 0])
    locked = np.hypot(r[:, 2, 1], r[:, 2, 2]) < 1e-9
    if np.any(locked):
        yaw = np.where(locked, 0.0, yaw)
        roll = np.where(locked, np.arctan2(-r[:, 0, 1], r[:, 1, 1]), roll)
    return np.stack([roll, pitch, yaw], axis=1)


def quat_to_euler_zyx(q: np.ndarray) -> np.ndarray:
    """(n, 3) roll, pitch, yaw in rad from quaternions (n, 4), w first."""
    return rotmat_to_euler_zyx(quat_to_rotmat(q))


def mat_t_mat(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a^T b for stacks of 3x3 matrices, element-wise (no BLAS): (n, 3, 3)."""
    # written out over the inner index: numpy reductions over a length-3 axis are slow
    return a[:, 0, :, None] * b[:, 0, None, :] + a[:, 1, :, None] * b[:, 1, None, :] + a[:, 2, :, None] * b[:, 2, None, :]


def rotate(r: np.ndarray, v: np.ndarray) -> np.ndarray:
    """r v for (n, 3, 3) matrices and (n, 3) vectors."""
    return r[:, :, 0] * v[:, 0:1] + r[:, :, 1] * v[:, 1:2] + r[:, :, 2] * v[:, 2:3]


def rotate_t(r: np.ndarray, v: np.ndarray) -> np.ndarray:
    """r^T v for (n, 3, 3) matrices and (n, 3) vectors (world to body for body-to-world r)."""
    return r[:, 0, :] * v[:, 0:1] + r[:, 1, :] * v[:, 1:2] + r[:, 2, :] * v[:, 2:3]


def attitude_error(r: np.ndarray, r_des: np.ndarray) -> np.ndarray:
    """Rotation-vector attitude error log(R_des^T R) in the body frame, (n, 3) rad.

    Components are the roll, pitch and yaw errors about the body axes.  For a rotation about
    a single axis they equal the Euler-angle error exactly; unlike Euler differences they stay
    defined at pitch = 90 deg, which the perching manoeuvre reaches.
    """
    e = mat_t_mat(r_des, r)
    vee = np.stack([e[:, 2, 1] - e[:, 1, 2], e[:, 0, 2] - e[:, 2, 0], e[:, 1, 0] - e[:, 0, 1]], axis=1)
    cos_angle = np.clip((e[:, 0, 0] + e[:, 1, 1] + e[:, 2, 2] - 1.0) * 0.5, -1.0, 1.0)
    angle = np.arccos(cos_angle)
    sin_angle = np.sin(angle)
    # angle / (2 sin angle) -> 1/2 as angle -> 0
    scale = np.where(sin_angle > 1e-9, angle / np.maximum(2.0 * sin_angle, 1e-300), 0.5)
    return vee * scale[:, None]


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b over the last axis (..., 3), written out (numpy's cross is slow for small arrays)."""
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


def sig(x: np.ndarray, a: float | np.ndarray) -> np.ndarray:
    """sig(x)^a = |x|^a sign(x), element-wise."""
    return np.abs(x) ** a * np.sign(x)


def solve3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """x with a x = b for (n, 3, 3) matrices and (n, 3) vectors, by Cramer's rule written out
    element-wise: each row's result is the same bit for bit whatever n (LAPACK's batched solve
    and BLAS products need not be), which keeps batch trials equal to single episodes."""
    c0 = cross(a[:, :, 1], a[:, :, 2])  # columns' cross products
    c1 = cross(a[:, :, 2], a[:, :, 0])
    c2 = cross(a[:, :, 0], a[:, :, 1])
    det = a[:, 0, 0] * c0[:, 0] + a[:, 1, 0] * c0[:, 1] + a[:, 2, 0] * c0[:, 2]
    x = np.empty_like(b, dtype=float)
    x[:, 0] = (b[:, 0] * c0[:, 0] + b[:, 1] * c0[:, 1] + b[:, 2] * c0[:, 2]) / det
    x[:, 1] = (b[:, 0] * c1[:, 0] + b[:, 1] * c1[:, 1] + b[:, 2] * c1[:, 2]) / det
    x[:, 2] = (b[:, 0] * c2[:, 0] + b[:, 1] * c2[:, 1] + b[:, 2] * c2[:, 2]) / det
    return x


def dot3(a: np.ndarray, v: np.ndarray) -> np.ndarray:
    """a . v (n,) for (n, 3) rows and a (3,) or (n, 3) vector, written out (no BLAS)."""
    v = np.asarray(v, float)
    return a[:, 0] * v[..., 0] + a[:, 1] * v[..., 1] + a[:, 2] * v[..., 2]


def mat_mat(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a b for stacks of 3x3 matrices, element-wise (no BLAS): (n, 3, 3)."""
    return a[:, :, 0, None] * b[:, None, 0, :] + a[:, :, 1, None] * b[:, None, 1, :] + a[:, :, 2, None] * b[:, None, 2, :]


def rotmat_to_quat(r: np.ndarray) -> np.ndarray:
    """Unit quaternions (n, 4), w first and w >= 0, from rotation matrices (n, 3, 3)."""
    n = r.shape[0]
    tr = r[:, 0, 0] + r[:, 1, 1] + r[:, 2, 2]
    cand = np.stack([1 + tr, 1 + 2 * r[:, 0, 0] - tr, 1 + 2 * r[:, 1, 1] - tr, 1 + 2 * r[:, 2, 2] - tr], axis=1)
    k = np.argmax(cand, axis=1)
    q = np.empty((n, 4))
    s = np.sqrt(np.maximum(cand[np.arange(n), k], 1e-300)) * 2.0  # 4 * |q_k|
    m = {
        0: (s / 4, (r[:, 2, 1] - r[:, 1, 2]) / s, (r[:, 0, 2] - r[:, 2, 0]) / s, (r[:, 1, 0] - r[:, 0, 1]) / s),
        1: ((r[:, 2, 1] - r[:, 1, 2]) / s, s / 4, (r[:, 0, 1] + r[:, 1, 0]) / s, (r[:, 0, 2] + r[:, 2, 0]) / s),
        2: ((r[:, 0, 2] - r[:, 2, 0]) / s, (r[:, 0, 1] + r[:, 1, 0]) / s, s / 4, (r[:, 1, 2] + r[:, 2, 1]) / s),
        3: ((r[:, 1, 0] - r[:, 0, 1]) / s, (r[:, 0, 2] + r[:, 2, 0]) / s, (r[:, 1, 2] + r[:, 2, 1]) / s, s / 4),
    }
    for case, comps in m.items():
        sel = k == case
        if np.any(sel):
            q[sel] = np.stack(comps, axis=1)[sel]
    q *= np.where(q[:, :1] < 0, -1.0, 1.0)
    return q / np.sqrt((q * q).sum(axis=1, keepdims=True))


NED_FROM_WORLD = np.array([1.0, -1.0, -1.0])  # world (x, y left, z up) -> (north = x, east = -y, down)


def wind_axes_state(rotmat: np.ndarray, vel_world: np.ndarray, omega_flu: np.ndarray,
                    wind_world: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """Aerospace flight state (n,) of bodies with FLU rotations ``rotmat`` (body to world),
    world velocities and FLU body rates, in the local NED frame (north = world x):

    V airspeed (m/s); alpha, beta (rad); gamma flight-path angle (climb positive), chi course
    (from north toward east), mu bank about the air-relative velocity (right wing down positive);
    p, q, r body rates in FRD (rad/s).  With ``wind_world`` the angles are air-relative.
    """
    air = vel_world if wind_world is None else vel_world - wind_world
    v_ned = air * NED_FROM_WORLD
    speed = np.sqrt((v_ned * v_ned).sum(axis=1))
    safe = np.maximum(speed, 1e-9)
    gamma = -np.arcsin(np.clip(v_ned[:, 2] / safe, -1.0, 1.0))
    chi = np.arctan2(v_ned[:, 1], v_ned[:, 0])
    # body FRD in NED: R_nb = T R T with T = diag(1, -1, -1)
    r_nb = rotmat * NED_FROM_WORLD[None, :, None] * NED_FROM_WORLD[None, None, :]
    v_body = rotate_t(r_nb, v_ned)
    alpha = np.arctan2(v_body[:, 2], v_body[:, 0])
    beta = np.arcsin(np.clip(v_body[:, 1] / safe, -1.0, 1.0))
    # wind axes in NED: R_nw = R_nb C_bw, C_bw the wind-to-body rotation Ry(alpha) Rz(-beta)
    ca, sa, cb, sb = np.cos(alpha), np.sin(alpha), np.cos(beta), np.sin(beta)
    c_bw = np.empty((rotmat.shape[0], 3, 3))
    c_bw[:, 0, 0], c_bw[:, 0, 1], c_bw[:, 0, 2] = ca * cb, -ca * sb, -sa
    c_bw[:, 1, 0], c_bw[:, 1, 1], c_bw[:, 1, 2] = sb, cb, 0.0
    c_bw[:, 2, 0], c_bw[:, 2, 1], c_bw[:, 2, 2] = sa * cb, -sa * sb, ca
    r_nw = mat_mat(r_nb, c_bw)
    mu = np.arctan2(r_nw[:, 2, 1], r_nw[:, 2, 2])
    rates = omega_flu * NED_FROM_WORLD
    return {"V": speed, "alpha": alpha, "beta": beta, "gamma": gamma, "chi": chi, "mu": mu,
            "p": rates[:, 0], "q": rates[:, 1], "r": rates[:, 2]}
