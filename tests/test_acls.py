"""The ACLS cascade (controllers/acls.py) flying the A-4 with P0's servos: trimmed on the glide
slope it holds the path (any sign or model error in its five inversions would move it), and
from P0's Experiment 1 errors it converges."""

import tomllib

import mujoco
import numpy as np

from mjctl import assets, frames
from mjctl.actuators import ServoBank, p0_servos
from mjctl.aero.fixedwing import FixedWingCoefficients, aero_wrench, at_body_com, trim_glide
from mjctl.controllers.acls import ACLSCascade


def _fly(variant: dict, seconds: float, errors: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The A-4 on the descending path from ``errors``; returns the error history (K, 5): h (m),
    cross-track (m), V (m/s), alpha (rad), beta (rad) every control period; the last command
    and the trim command (1, 5)."""
    with open(assets.path("a4", "params.toml"), "rb") as f:
        a4 = tomllib.load(f)
    k = FixedWingCoefficients.from_dict(a4["aero"])
    v0, gamma, flap = 68.0, np.deg2rad(-3.5), np.deg2rad(15.0)
    trim = trim_glide(k, a4["vehicle"]["mass_kg"], v0, gamma, flap, a4["vehicle"]["thrust_max_n"])
    spec = mujoco.MjSpec.from_file(str(assets.path("a4", "model.xml")))
    spec.option.timestep, spec.option.density, spec.option.viscosity = 0.001, 0.0, 0.0
    model = spec.compile()
    data = mujoco.MjData(model)
    pitch, yaw = trim["pitch"] + errors["alpha"], -errors["beta"]
    data.qpos[3:7] = frames.quat_mul(np.array([[np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)]]),
                                     np.array([[np.cos(-pitch / 2), 0, np.sin(-pitch / 2), 0]]))[0]
    data.qpos[0:3] = [0.0, -errors["y"], 300.0 + errors["h"]]
    speed = v0 + errors["V"]
    data.qvel[0:3] = [speed * np.cos(gamma), 0.0, speed * np.sin(gamma)]
    trim_cmd = np.array([[flap, trim["elevator"], 0.0, 0.0, trim["throttle"]]])
    ctrl = ACLSCascade("test", a4, 0.01, **variant)
    ctrl.reset(1, commands=trim_cmd)
    servos = ServoBank(p0_servos(), 0.001)
    servos.reset(1, initial=trim_cmd[:, :4])
    cmd, log = trim_cmd, []
    for step in range(int(seconds / 0.001)):
        t = step * 0.001
        rot = frames.quat_to_rotmat(data.qpos[None, 3:7])
        if step % 10 == 0:
            st = frames.wind_axes_state(rot, data.qvel[None, :3], data.qvel[None, 3:6])
            h_ref = 300.0 + v0 * np.sin(gamma) * t
            obs = {**st, "altitude": data.qpos[None, 2].copy(), "cross_track": -data.qpos[None, 1].copy()}
            ref = {"h": np.array([h_ref]), "h_rate": np.array([v0 * np.sin(gamma)]), "cross_rate": np.zeros(1),
                   "chi_path": np.zeros(1), "V": np.array([v0]), "alpha": np.array([trim["alpha"]])}
            cmd = ctrl(t, obs, ref)
            log.append([data.qpos[2] - h_ref, -data.qpos[1], st["V"][0] - v0, st["alpha"][0] - trim["alpha"],
                        st["beta"][0]])
        surfaces = servos.step(cmd[:, :4])
        w = aero_wrench(k, rot, data.qvel[None, :3].copy(), data.qvel[None, 3:6].copy(), surfaces)
        w[0, :3] += a4["vehicle"]["thrust_max_n"] * cmd[0, 4] * rot[0, :, 0]
        body = model.body("a4").id
        data.xfrc_applied[body] = at_body_com(w, rot, model.body_ipos[body])[0]
        mujoco.mj_step(model, data)
    return np.array(log), cmd, trim_cmd


NO_ERRORS = {"h": 0.0, "y": 0.0, "V": 0.0, "alpha": 0.0, "beta": 0.0}


def test_the_trimmed_a4_holds_its_glide_path_under_the_cascade():
    log, cmd, trim_cmd = _fly({}, 5.0, NO_ERRORS)
    assert np.abs(log[:, 0]).max() < 0.05 and np.abs(log[:, 1]).max() < 0.01
    np.testing.assert_allclose(cmd, trim_cmd, atol=1e-3)


def test_the_cascade_converges_from_p0s_experiment_1_errors_within_its_scaled_bounds():
    """P0 Experiment 1's errors (3 m in h and y, 3 m/s in V, 1 deg in alpha and beta): every
    error is under 5 % of its start from its loop's scaled predefined time on, or from 20 s,
    whichever is first (the scaled bounds are 30-60 s; P0's own 5-12 s are not reached)."""
    from mjctl.controllers.acls import TIMES

    log, _, _ = _fly({}, 25.0, {"h": 3.0, "y": 3.0, "V": 3.0, "alpha": np.deg2rad(1.0), "beta": np.deg2rad(1.0)})
    t = 0.01 * np.arange(len(log))
    start = np.abs(log[0])
    for j, key in enumerate(("h", "y", "V", "attitude", "attitude")):
        after = t >= min(TIMES[key], 20.0)
        assert np.abs(log[after, j]).max() < 0.05 * start[j], key
    assert np.isfinite(log).all()
