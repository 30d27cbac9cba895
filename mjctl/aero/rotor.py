"""Multirotor aerodynamics that MuJoCo does not know: rotor drag and surface (ground/wall) effect.

Every function takes arrays with a leading batch axis and returns a world-frame wrench
(n, 6) = (force N, torque N m) about the vehicle's centre of mass, ready for ``xfrc_applied``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mjctl import frames


@dataclass(frozen=True)
class RotorGeometry:
    """Rotor layout in the body frame (FLU, m) and the constants the force models need."""

    positions_body: np.ndarray  # (4, 3) rotor hubs relative to the CoM
    radius: float  # propeller radius, m
    kf: float  # thrust coefficient, N / (rad/s)^2
    drag_xy: float  # rotor-induced drag, N s/m per rad/s (Foerster 2015)
    drag_z: float


def rotor_induced_drag(geom: RotorGeometry, rotmat: np.ndarray, air_vel_world: np.ndarray,
                       rotor_thrust: np.ndarray) -> np.ndarray:
    """Blade-flapping / induced drag, linear in airspeed and in the sum of rotor speeds.

    F_body = -diag(k_xy, k_xy, k_z) * sum_i(omega_i) * v_air_body, omega_i = sqrt(T_i / kF)
    (Foerster 2015, the Crazyflie identification).  Returns the world wrench (n, 6).
    """
    omega_sum = np.sqrt(np.maximum(rotor_thrust, 0.0) / geom.kf).sum(axis=1)
    v_body = frames.rotate_t(rotmat, air_vel_world)
    k = np.array([geom.drag_xy, geom.drag_xy, geom.drag_z])
    f_body = -k[None, :] * omega_sum[:, None] * v_body
    wrench = np.zeros((rotmat.shape[0], 6))
    wrench[:, :3] = frames.rotate(rotmat, f_body)
    return wrench


def surface_effect(geom: RotorGeometry, pos: np.ndarray, rotmat: np.ndarray, rotor_thrust: np.ndarray,
                   plane_points: np.ndarray, plane_normals: np.ndarray) -> np.ndarray:
    """Thrust gain of rotors whose downwash meets a surface (ground effect, wall effect).

    Image-rotor result of Cheeseman & Bennett (1955): T/T_inf = 1 / (1 - (R / 4s)^2), with s
    the distance from the rotor hub to the surface along the downwash (-thrust axis).  The
    same law is applied to the floor and to the wall: a surface that the downwash does not
    point at has no effect.  s is clamped at R/2 (gain <= 4/3), below which the formula is
    outside its validity.  Each rotor's extra thrust acts at its hub, so a surface under one
    side of the vehicle also produces a moment.

    Args:
        pos: (n, 3) CoM positions, world.  rotmat: (n, 3, 3) body-to-world.
        rotor_thrust: (n, 4) rotor thrusts, N.
        plane_points, plane_normals: (m, 3) a point on each plane and its unit normal toward
            the free side.
    Returns:
        (n, 6) world wrench about the CoM.
    """
    axis = rotmat[:, :, 2]  # thrust direction, world (n, 3)
    # rotor hubs relative to the CoM, world (n, 4, 3), element-wise (no BLAS)
    p = geom.positions_body
    arm_world = (rotmat[:, None, :, 0] * p[None, :, 0:1] + rotmat[:, None, :, 1] * p[None, :, 1:2]
                 + rotmat[:, None, :, 2] * p[None, :, 2:3])
    hub = pos[:, None, :] + arm_world
    # all planes at once: toward (n, m, 1) > 0 where the downwash (-axis) heads into plane m;
    # height (n, m, 4) of each hub above it
    nx, ny, nz = (plane_normals[None, :, j, None] for j in range(3))  # (1, m, 1)
    toward = axis[:, None, 0:1] * nx + axis[:, None, 1:2] * ny + axis[:, None, 2:3] * nz
    offset = (plane_points * plane_normals).sum(axis=1)[None, :, None]  # n.p
    height = hub[:, None, :, 0] * nx + hub[:, None, :, 1] * ny + hub[:, None, :, 2] * nz - offset
    hits = (toward > 1e-6) & (height > 0.0)
    s = np.maximum(np.where(hits, height / np.maximum(toward, 1e-6), np.inf), 0.5 * geom.radius)
    gain = (1.0 / (1.0 - (geom.radius / (4.0 * s)) ** 2) - 1.0).sum(axis=1)  # (n, 4)
    extra = gain * np.maximum(rotor_thrust, 0.0)  # (n, 4) N
    wrench = np.empty((pos.shape[0], 6))
    wrench[:, :3] = axis * extra.sum(axis=1)[:, None]
    # every extra force is along the thrust axis: sum_i r_i x (e_i a) = (sum_i e_i r_i) x a
    lever = (arm_world * extra[:, :, None]).sum(axis=1)
    wrench[:, 3:] = frames.cross(lever, axis)
    return wrench
