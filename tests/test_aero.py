"""Rotor aerodynamics: analytic values of the ground-effect and drag models."""

import numpy as np
import pytest

from mjctl import frames
from mjctl.aero.rotor import RotorGeometry, rotor_induced_drag, surface_effect

GEOM = RotorGeometry(positions_body=np.array([[0.03, -0.03, 0], [-0.03, -0.03, 0], [-0.03, 0.03, 0], [0.03, 0.03, 0]]),
                     radius=0.0231, kf=2.88e-8, drag_xy=9.1785e-7, drag_z=10.311e-7)
LEVEL = np.eye(3)[None]
FLOOR = (np.zeros((1, 3)), np.array([[0.0, 0.0, 1.0]]))


def test_ground_effect_matches_cheeseman_bennett_when_level():
    t = np.full((1, 4), 0.07)
    for z in (0.03, 0.05, 0.2):
        w = surface_effect(GEOM, np.array([[0.0, 0.0, z]]), LEVEL, t, *FLOOR)
        expected = 4 * 0.07 * (1 / (1 - (GEOM.radius / (4 * max(z, GEOM.radius / 2))) ** 2) - 1)
        assert w[0, 2] == pytest.approx(expected, rel=1e-12)
        np.testing.assert_allclose(w[0, [0, 1, 3, 4, 5]], 0.0, atol=1e-15)  # symmetric: no side force, no moment
    far = surface_effect(GEOM, np.array([[0.0, 0.0, 5.0]]), LEVEL, t, *FLOOR)
    assert far[0, 2] < 1e-4 * 0.28


def test_uneven_ground_effect_pitches_away_from_the_surface_and_plane_behind_downwash_does_nothing():
    t = np.full((1, 4), 0.07)
    # a wall in front (normal -x): a level rotor's downwash (-z) never meets it
    wall = (np.array([[0.1, 0.0, 0.0]]), np.array([[-1.0, 0.0, 0.0]]))
    np.testing.assert_allclose(surface_effect(GEOM, np.zeros((1, 3)), LEVEL, t, *wall), 0.0)
    # pitched nose-down (+y rotation) over the floor: the front rotors are lower and gain more thrust
    th = 0.3
    r = np.array([[[np.cos(th), 0, np.sin(th)], [0, 1, 0], [-np.sin(th), 0, np.cos(th)]]])
    w = surface_effect(GEOM, np.array([[0.0, 0.0, 0.04]]), r, t, *FLOOR)
    assert w[0, 4] < 0  # moment about +y negative: the ground cushion pushes the nose back up


def test_drag_opposes_airspeed_and_scales_with_rotor_speed():
    v = np.array([[1.0, -0.5, 0.2]])
    w1 = rotor_induced_drag(GEOM, LEVEL, v, np.full((1, 4), 0.07))
    w4 = rotor_induced_drag(GEOM, LEVEL, v, np.full((1, 4), 0.28))
    assert np.dot(w1[0, :3], v[0]) < 0
    np.testing.assert_allclose(w4[0, :3], 2.0 * w1[0, :3])  # sum of speeds ~ sqrt(thrust)
    omega = 4 * np.sqrt(0.07 / GEOM.kf)
    assert w1[0, 0] == pytest.approx(-GEOM.drag_xy * omega * 1.0)


def test_surface_effect_wrench_is_the_sum_of_per_rotor_forces_at_the_hubs():
    """Brute force: each rotor's thrust gain from each plane, applied at its hub."""
    rng = np.random.default_rng(3)
    n = 50
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    rot = frames.quat_to_rotmat(q)
    pos = rng.uniform(0.0, 0.15, (n, 3))
    thrust = rng.uniform(0.0, 0.15, (n, 4))
    points = np.array([[0.0, 0.0, 0.0], [0.2, 0.0, 0.1]])
    normals = np.array([[0.0, 0.0, 1.0], [-np.cos(0.2), 0.0, np.sin(0.2)]])
    w = surface_effect(GEOM, pos, rot, thrust, points, normals)
    for i in range(n):
        axis = rot[i][:, 2]
        force, torque = np.zeros(3), np.zeros(3)
        for j in range(4):
            arm = rot[i] @ GEOM.positions_body[j]
            gain = 0.0
            for p, nrm in zip(points, normals, strict=True):
                toward, height = axis @ nrm, (pos[i] + arm - p) @ nrm
                if toward > 1e-6 and height > 0:
                    s = max(height / toward, GEOM.radius / 2)
                    gain += 1 / (1 - (GEOM.radius / (4 * s)) ** 2) - 1
            f = gain * thrust[i, j] * axis
            force += f
            torque += np.cross(arm, f)
        np.testing.assert_allclose(w[i, :3], force, atol=1e-14)
        np.testing.assert_allclose(w[i, 3:], torque, atol=1e-15)
