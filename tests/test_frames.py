import mujoco
import numpy as np
import pytest

from mjctl import frames


def _random_quats(rng, n):
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return q * np.sign(q[:, :1])


def test_quat_to_rotmat_matches_mujoco(rng):
    q = _random_quats(rng, 200)
    ours = frames.quat_to_rotmat(q)
    for i in range(len(q)):
        m = np.zeros(9)
        mujoco.mju_quat2Mat(m, q[i])
        np.testing.assert_allclose(ours[i].ravel(), m, atol=1e-14)


def test_round_trips(rng):
    q = _random_quats(rng, 500)
    r = frames.quat_to_rotmat(q)
    np.testing.assert_allclose(frames.rotmat_to_quat(r), q, atol=1e-12)
    np.testing.assert_allclose(frames.euler_zyx_to_rotmat(frames.rotmat_to_euler_zyx(r)), r, atol=1e-12)


def test_positive_pitch_tilts_thrust_toward_plus_x():
    r = frames.euler_zyx_to_rotmat(np.array([[0.0, np.deg2rad(30), 0.0]]))[0]
    thrust_axis = r[:, 2]
    assert thrust_axis[0] > 0.49 and abs(thrust_axis[1]) < 1e-12  # sin 30 deg toward +x
    assert r[2, 0] < 0  # nose (body x) points down


def test_attitude_error_is_exact_for_single_axis_and_defined_at_pitch_90():
    for pitch in (0.3, np.pi / 2, np.deg2rad(89.999)):
        r_des = frames.euler_zyx_to_rotmat(np.array([[0.0, pitch, 0.0]]))
        r = frames.euler_zyx_to_rotmat(np.array([[0.0, pitch + 0.05, 0.0]]))
        e = frames.attitude_error(r, r_des)[0]
        np.testing.assert_allclose(e, [0.0, 0.05, 0.0], atol=1e-12)
    # the Euler map itself is singular there; the error stays finite for any yaw/roll mix
    r_des = frames.euler_zyx_to_rotmat(np.array([[0.0, np.pi / 2, 0.0]]))
    r = frames.euler_zyx_to_rotmat(np.array([[0.2, np.pi / 2, -0.2]]))  # same attitude as roll-yaw = 0.4
    e = frames.attitude_error(r, r_des)
    assert np.all(np.isfinite(e)) and np.linalg.norm(e) < 0.5


def test_batch_rows_equal_single_rows(rng):
    """Element-wise implementations: row k of a batch equals the same row alone (bitwise)."""
    q = _random_quats(rng, 64)
    r = frames.quat_to_rotmat(q)
    rd = frames.quat_to_rotmat(_random_quats(rng, 64))
    full = frames.attitude_error(r, rd)
    for k in (0, 17, 63):
        assert np.array_equal(full[k], frames.attitude_error(r[k:k + 1], rd[k:k + 1])[0])


def test_cross_matches_numpy(rng):
    a, b = rng.normal(size=(50, 4, 3)), rng.normal(size=(50, 4, 3))
    np.testing.assert_allclose(frames.cross(a, b), np.cross(a, b), atol=1e-15)


def test_quaternion_product_and_euler_quat_agree_with_matrices(rng):
    a, b = _random_quats(rng, 100), _random_quats(rng, 100)
    np.testing.assert_allclose(frames.quat_to_rotmat(frames.quat_mul(a, b)),
                               frames.mat_mat(frames.quat_to_rotmat(a), frames.quat_to_rotmat(b)), atol=1e-12)
    rpy = rng.uniform(-3.0, 3.0, (100, 3)) * np.array([1.0, 0.5, 1.0])
    q = frames.euler_zyx_to_quat(rpy)
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(frames.quat_to_rotmat(q), frames.euler_zyx_to_rotmat(rpy), atol=1e-12)


def test_wind_axes_state_of_known_flights():
    """Level flight north at 50 m/s pitched up 5 deg: alpha 5, gamma 0; a 3-deg descent on a
    course 30 deg east of north, wings level, no sideslip; a 20-deg coordinated bank."""
    def body(yaw_east, pitch_up, roll_right):
        # FLU attitude: yaw toward east = negative about world z, nose up = negative about y,
        # right wing down = positive about x (FLU x forward)
        return frames.euler_zyx_to_rotmat(np.array([[roll_right, -pitch_up, -yaw_east]]))

    s = frames.wind_axes_state(body(0.0, np.deg2rad(5), 0.0), np.array([[50.0, 0, 0]]), np.zeros((1, 3)))
    assert np.rad2deg(s["alpha"][0]) == pytest.approx(5.0) and abs(s["gamma"][0]) < 1e-12 and abs(s["beta"][0]) < 1e-12
    chi, gam = np.deg2rad(30), np.deg2rad(-3)
    vel = 60 * np.array([[np.cos(gam) * np.cos(chi), -np.cos(gam) * np.sin(chi), np.sin(gam)]])  # east = -y
    s = frames.wind_axes_state(body(chi, gam, 0.0), vel, np.zeros((1, 3)))
    assert s["chi"][0] == pytest.approx(chi) and s["gamma"][0] == pytest.approx(gam)
    assert abs(s["alpha"][0]) < 1e-9 and abs(s["beta"][0]) < 1e-9 and abs(s["mu"][0]) < 1e-9
    s = frames.wind_axes_state(body(0.0, 0.0, np.deg2rad(20)), np.array([[50.0, 0, 0]]), np.array([[0.1, 0.2, 0.3]]))
    assert s["mu"][0] == pytest.approx(np.deg2rad(20))
    np.testing.assert_allclose([s["p"][0], s["q"][0], s["r"][0]], [0.1, -0.2, -0.3])
