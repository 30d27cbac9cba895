"""Fixed-wing aerodynamics: analytic values, signs of the data set, trim held open loop in MuJoCo."""

import tomllib

import mujoco
import numpy as np
import pytest
import scipy.optimize

from mjctl import assets, frames
from mjctl.aero.fixedwing import FixedWingCoefficients, aero_wrench, air_data, body_forces_frd

with open(assets.path("aerosonde", "params.toml"), "rb") as f:
    PARAMS = tomllib.load(f)
K = FixedWingCoefficients.from_dict(PARAMS["aero"])
LEVEL = np.eye(3)[None]


def _flight(alpha, va=25.0):
    """World velocity of a level (R = I) body meeting the air at angle of attack alpha."""
    return np.array([[va * np.cos(alpha), 0.0, -va * np.sin(alpha)]])


def test_zero_airspeed_gives_zero_wrench():
    w = aero_wrench(K, LEVEL, np.zeros((1, 3)), np.array([[0.3, -0.2, 0.1]]), np.full((1, 4), 0.1))
    np.testing.assert_array_equal(w, 0.0)


def test_air_data_of_a_known_flow():
    va, alpha, beta, _ = air_data(LEVEL, _flight(0.1) + np.array([[0.0, -2.0, 0.0]]), np.zeros((1, 3)))
    assert alpha[0] == pytest.approx(0.1)
    # moving toward the body's right (world -y = FLU -y = FRD +y): positive sideslip
    assert beta[0] == pytest.approx(np.arcsin(2.0 / np.sqrt(25.0**2 + 4.0)))
    va_w, alpha_w, _, _ = air_data(LEVEL, np.array([[25.0, 0.0, 0.0]]), np.array([[-5.0, 0.0, 0.0]]))
    assert va_w[0] == pytest.approx(30.0) and alpha_w[0] == pytest.approx(0.0)  # headwind adds airspeed


def test_lift_and_drag_follow_the_linear_build_up():
    alpha = np.array([-0.05, 0.0, 0.05, 0.1])
    n = len(alpha)
    force, _ = body_forces_frd(K, np.full(n, 25.0), alpha, np.zeros(n), np.zeros((n, 3)), np.zeros((n, 4)))
    qs = 0.5 * K.rho * 25.0**2 * K.S
    lift = force[:, 0] * np.sin(alpha) - force[:, 2] * np.cos(alpha)
    drag = -force[:, 0] * np.cos(alpha) - force[:, 2] * np.sin(alpha)
    np.testing.assert_allclose(lift, qs * (K.CL0 + K.CLa * alpha), rtol=1e-12)
    np.testing.assert_allclose(drag, qs * (K.CD0 + K.CDa * alpha), rtol=1e-12)
    assert np.diff(lift).min() > 0  # lift slope positive


def test_moment_signs_match_the_data_set():
    """In MuJoCo's FLU frame: a positive alpha pitches the nose down (+y torque, Cma < 0),
    roll rate is damped (Clp < 0), sideslip weathercocks the nose into the wind (Cnb > 0)."""
    zero = np.zeros((1, 4))
    w = aero_wrench(K, LEVEL, _flight(0.15), np.zeros((1, 3)), zero)
    w0 = aero_wrench(K, LEVEL, _flight(0.0), np.zeros((1, 3)), zero)
    assert w[0, 4] > w0[0, 4] and w[0, 2] > 0  # nose-down moment grows with alpha; lift up
    roll = aero_wrench(K, LEVEL, _flight(0.0), np.array([[1.0, 0.0, 0.0]]), zero)
    assert roll[0, 3] < 0
    # air from the right (FRD beta > 0): the body moves toward its right, world -y
    side = aero_wrench(K, LEVEL, np.array([[25.0, -2.0, 0.0]]), np.zeros((1, 3)), zero)
    assert side[0, 5] < 0  # FRD n > 0 (nose right) is a negative torque about FLU +z


def test_rows_are_independent_of_the_batch():
    rng = np.random.default_rng(0)
    q = rng.normal(size=(6, 4))
    rot = frames.quat_to_rotmat(q / np.linalg.norm(q, axis=1, keepdims=True))
    vel, om, surf = rng.normal(20, 5, (6, 3)), rng.normal(0, 1, (6, 3)), rng.normal(0, 0.1, (6, 4))
    many = aero_wrench(K, rot, vel, om, surf)
    for i in range(6):
        np.testing.assert_array_equal(aero_wrench(K, rot[i:i + 1], vel[i:i + 1], om[i:i + 1], surf[i:i + 1]), many[i:i + 1])


def _trim(va):
    """Level flight: alpha, elevator, thrust with zero net force and pitching moment (FRD)."""
    m, g = PARAMS["vehicle"]["mass_kg"], PARAMS["vehicle"]["gravity_mps2"]

    def residual(x):
        alpha, de, thrust = x
        f, mo = body_forces_frd(K, np.array([va]), np.array([alpha]), np.zeros(1), np.zeros((1, 3)),
                                np.array([[0.0, de, 0.0, 0.0]]))
        theta = alpha  # level: pitch = alpha
        return [f[0, 0] + thrust - m * g * np.sin(theta), f[0, 2] + m * g * np.cos(theta), mo[0, 1]]

    sol, info, ok, msg = scipy.optimize.fsolve(residual, [0.05, -0.1, 10.0], full_output=True)
    assert ok == 1, msg
    return sol


def test_trim_exists_and_holds_open_loop_in_mujoco():
    """At 25 m/s the Aerosonde trims (alpha ~ 3 deg, elevator up, thrust ~ 10 N) and, with the
    trim inputs held and MuJoCo integrating the rigid body, stays level for 3 s."""
    va = 25.0
    alpha, de, thrust = _trim(va)
    assert 0.0 < alpha < 0.15 and de < 0.0 and 0.0 < thrust < 60.0
    model = mujoco.MjModel.from_xml_path(str(assets.path("scenes", "sky.xml")))
    data = mujoco.MjData(model)
    body = model.body("aerosonde").id
    # nose up by alpha: a rotation about FLU +y by -alpha
    data.qpos[3:7] = [np.cos(-alpha / 2), 0.0, np.sin(-alpha / 2), 0.0]
    data.qvel[0] = va  # level flight along world +x
    surfaces = np.array([[0.0, de, 0.0, 0.0]])
    z0 = data.qpos[2]
    for _ in range(3000):
        rot = frames.quat_to_rotmat(data.qpos[None, 3:7])
        w = aero_wrench(K, rot, data.qvel[None, :3].copy(), data.qvel[None, 3:6].copy(), surfaces)
        w[0, :3] += thrust * rot[0, :, 0]
        data.xfrc_applied[body] = w[0]
        mujoco.mj_step(model, data)
    rpy = frames.quat_to_euler_zyx(data.qpos[None, 3:7])[0]
    assert abs(data.qpos[2] - z0) < 0.5
    assert np.linalg.norm(data.qvel[:3]) == pytest.approx(va, abs=0.3)
    assert abs(rpy[1] + alpha) < np.deg2rad(0.5) and abs(rpy[0]) < 1e-6 and abs(rpy[2]) < 1e-6


def test_unknown_coefficients_are_named():
    with pytest.raises(ValueError, match="unknown aerodynamic coefficient.*CLzz"):
        FixedWingCoefficients.from_dict({"S": 1, "b": 1, "c": 1, "CLzz": 3})
