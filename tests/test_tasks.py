"""dm-control battery over every registered task, the model, and configuration errors."""

import mujoco
import numpy as np
import pytest

from mjctl import assets
from mjctl.config import ConfigError
from mjctl.registry import UnknownNameError
from mjctl.tasks import TASKS, registry


@pytest.mark.parametrize("name", TASKS.names())
def test_dm_control_battery(name, short_for):
    env = registry.load(name, seed=0, overrides=short_for(name))
    action_spec = env.action_spec()
    obs_spec = env.observation_spec()
    if name.startswith("perch."):  # four rotor thrusts, N
        assert action_spec.shape == (4,)
        np.testing.assert_allclose(action_spec.minimum, 0.0)
    else:  # flap, elevator, aileron, rudder (rad) within P0's limits, throttle 0..1
        assert action_spec.shape == (5,)
        np.testing.assert_allclose(action_spec.minimum[[0, 4]], [np.deg2rad(-15.0), 0.0])
        np.testing.assert_allclose(action_spec.maximum[[0, 4]], [np.deg2rad(25.0), 1.0])
    ts = env.reset()
    assert set(ts.observation) == set(obs_spec)
    previous = None
    rng = np.random.default_rng(0)
    for _ in range(20):
        action = rng.uniform(action_spec.minimum, action_spec.maximum)
        ts = env.step(action)
        for key, value in ts.observation.items():
            assert value.shape == obs_spec[key].shape and np.all(np.isfinite(value)), key
        assert 0.0 <= ts.reward <= 1.0
        if previous is not None:  # observations are copies, never views of physics or each other
            for key in ts.observation:
                assert not np.shares_memory(ts.observation[key], previous[key])
                assert not np.shares_memory(ts.observation[key], env.physics.data.qpos)
        previous = ts.observation


def test_episode_ends_with_a_status(short_overrides):
    env = registry.load("perch.case1", seed=0, overrides=short_overrides)
    env.reset()
    ts = None
    for _ in range(10000):
        ts = env.step(np.zeros(4))  # motors off: it sits on the floor until the time limit
        if ts.last():
            break
    assert ts.last() and env.task.status == "time_limit"


def test_hover_keyframe_balances_weight():
    model = mujoco.MjModel.from_xml_path(str(assets.path("scenes", "perch_wall.xml")))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("hover").id)
    mujoco.mj_forward(model, data)
    weight = model.body_subtreemass[model.body("quadrotor").id] * -model.opt.gravity[2]
    assert data.actuator_force.sum() == pytest.approx(weight, rel=1e-9)
    np.testing.assert_allclose(data.qacc, 0.0, atol=1e-9)


def test_unknown_task_and_set_key_are_clear_errors():
    with pytest.raises(UnknownNameError, match="known tasks: carrier.experiment1, carrier.experiment2, perch.case1, perch.case2"):
        registry.load("perch.case3")
    with pytest.raises(ConfigError, match="unknown --set key 'wall.angle'.*wall.inclination_deg"):
        registry.config("perch.case1", ["wall.angle=75"])
    with pytest.raises(ConfigError, match="expected a float"):
        registry.config("perch.case1", ["wall.distance_m=far"])
    with pytest.raises(ConfigError, match="inclination_deg"):
        registry.config("perch.case1", ["wall.inclination_deg=120"])


@pytest.mark.parametrize("inclination", [90.0, 75.0, 60.0])
def test_wall_placement_follows_config(inclination):
    cfg = registry.config("perch.case1", [f"wall.inclination_deg={inclination}", "wall.distance_m=2.0"])
    sc = registry.entry("perch.case1").scenario(cfg)
    model = sc.build_model()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    g = model.geom("wall")
    # the face toward the vehicle passes through (distance, 0, altitude) with normal n
    face_center = data.geom_xpos[g.id] + g.size[0] * sc.wall_normal
    np.testing.assert_allclose(face_center, [2.0, 0.0, cfg.perch.altitude_m], atol=1e-12)
    face_normal = -data.geom_xmat[g.id].reshape(3, 3)[:, 0]
    np.testing.assert_allclose(face_normal, sc.wall_normal, atol=1e-12)
    assert sc.wall_normal[2] == pytest.approx(np.cos(np.deg2rad(inclination)))
    # the perch set point puts the arm tip on that face at the perching pitch
    pitch = np.deg2rad(cfg.perch.angle_deg)
    z = sc.perch_height(np.array([pitch]))[0][0]
    state = sc.state_views(np.array([[sc.x_perch, 0.0, z, *_quat_pitch(cfg.perch.angle_deg)]]),
                           np.zeros((1, 6)), np.zeros((1, 4)))
    assert sc.tip_gap(state)[0] == pytest.approx(0.0, abs=1e-12)
    # and the approach stand-off leaves the configured gap, level, at the perch altitude
    state = sc.state_views(np.array([[sc.x_approach, 0.0, cfg.perch.altitude_m, 1.0, 0, 0, 0]]),
                           np.zeros((1, 6)), np.zeros((1, 4)))
    assert sc.tip_gap(state)[0] == pytest.approx(cfg.perch.gap_m, abs=1e-12)


def _quat_pitch(deg):
    h = np.deg2rad(deg) / 2
    return [np.cos(h), 0.0, np.sin(h), 0.0]


def test_tip_gap_is_the_nearest_corner_of_the_tip_box(rng):
    """The support-function gap equals the brute-force minimum over the box's eight corners."""
    cfg = registry.config("perch.case1", ["wall.inclination_deg=80"])
    sc = registry.entry("perch.case1").scenario(cfg)
    n = 200
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    qpos = np.concatenate([rng.uniform(-2.0, 2.0, (n, 3)), q], axis=1)
    state = sc.state_views(qpos, np.zeros((n, 6)), np.zeros((n, 4)))
    signs = np.array([[a, b, c] for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)], float)
    corners = sc.tip_body + signs * sc.tip_half_size  # (8, 3) body
    world = qpos[:, None, :3] + np.einsum("nij,cj->nci", state["rotmat"], corners)
    brute = ((world - sc.wall_point) @ sc.wall_normal).min(axis=1)
    np.testing.assert_allclose(sc.tip_gap(state), brute, atol=1e-12)
