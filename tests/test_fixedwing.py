"""Fixed-wing aerodynamics: analytic values, signs of the data set, trim held open loop in MuJoCo."""

import tomllib

import mujoco
import numpy as np
import pytest

from mjctl import assets, frames
from mjctl.aero.fixedwing import FixedWingCoefficients, aero_wrench, air_data, at_body_com, body_forces_frd, trim_glide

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


def test_trim_exists_and_holds_open_loop_in_mujoco():
    """At 25 m/s the Aerosonde trims (alpha ~ 3 deg, elevator up, thrust ~ 10 N) and, with the
    trim inputs held and MuJoCo integrating the rigid body, stays level for 3 s."""
    va = 25.0
    trim = trim_glide(K, PARAMS["vehicle"]["mass_kg"], va, 0.0, 0.0, thrust_max_n=100.0)
    assert 0.0 < trim["alpha"] < 0.15 and trim["elevator"] < 0.0 and 0.0 < trim["thrust"] < 60.0
    model = mujoco.MjModel.from_xml_path(str(assets.path("scenes", "sky.xml")))
    _hold(model, "aerosonde", K, trim, va, 0.0, flap=0.0)


def _hold(model, body_name, k, trim, va, gamma, flap, seconds=3.0):
    """Fly the trim open loop in MuJoCo; assert the path, speed and attitude hold."""
    data = mujoco.MjData(model)
    body = model.body(body_name).id
    q = model.jnt_qposadr[model.body(body_name).jntadr[0]]
    dof = model.jnt_dofadr[model.body(body_name).jntadr[0]]
    pitch = trim["pitch"]
    data.qpos[q + 3:q + 7] = [np.cos(-pitch / 2), 0.0, np.sin(-pitch / 2), 0.0]  # nose up: about FLU +y by -pitch
    data.qvel[dof:dof + 3] = [va * np.cos(gamma), 0.0, va * np.sin(gamma)]
    surfaces = np.array([[flap, trim["elevator"], 0.0, 0.0]])
    p0 = data.qpos[q:q + 3].copy()
    for _ in range(int(seconds / model.opt.timestep)):
        rot = frames.quat_to_rotmat(data.qpos[None, q + 3:q + 7])
        w = aero_wrench(k, rot, data.qvel[None, dof:dof + 3].copy(), data.qvel[None, dof + 3:dof + 6].copy(), surfaces)
        w[0, :3] += trim["thrust"] * rot[0, :, 0]
        data.xfrc_applied[body] = at_body_com(w, rot, model.body_ipos[body])[0]
        mujoco.mj_step(model, data)
    t = data.time
    expected = p0 + t * va * np.array([np.cos(gamma), 0.0, np.sin(gamma)])
    rpy = frames.quat_to_euler_zyx(data.qpos[None, q + 3:q + 7])[0]
    assert np.linalg.norm(data.qpos[q:q + 3] - expected) < 0.5
    assert np.linalg.norm(data.qvel[dof:dof + 3]) == pytest.approx(va, abs=0.3)
    assert abs(rpy[1] + pitch) < np.deg2rad(0.5) and abs(rpy[0]) < 1e-6 and abs(rpy[2]) < 1e-6


def test_the_a4_trims_on_p0s_approach_and_holds_it():
    """P0's approach: 68 m/s on a 3.5 deg glide slope with flaps (25 deg) -> the JSBSim A-4
    trims at about 8 deg angle of attack, elevator and throttle inside their limits, and
    MuJoCo holds the glide path open loop for 3 s."""
    with open(assets.path("a4", "params.toml"), "rb") as f:
        a4 = tomllib.load(f)
    k = FixedWingCoefficients.from_dict(a4["aero"])
    gamma, flap = np.deg2rad(-3.5), np.deg2rad(25.0)
    trim = trim_glide(k, a4["vehicle"]["mass_kg"], 68.0, gamma, flap, a4["vehicle"]["thrust_max_n"])
    assert np.rad2deg(trim["alpha"]) == pytest.approx(8.0, abs=1.5)
    lo, hi = a4["surfaces"]["elevator"]
    assert lo < trim["elevator"] < hi and 0.05 < trim["throttle"] < 0.6
    spec = mujoco.MjSpec.from_file(str(assets.path("a4", "model.xml")))
    spec.option.timestep, spec.option.density, spec.option.viscosity = 0.001, 0.0, 0.0
    _hold(spec.compile(), "a4", k, trim, 68.0, gamma, flap)


def test_unknown_coefficients_are_named():
    with pytest.raises(ValueError, match="unknown aerodynamic coefficient.*CLzz"):
        FixedWingCoefficients.from_dict({"S": 1, "b": 1, "c": 1, "CLzz": 3})
