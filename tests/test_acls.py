"""The ACLS cascade's nominal model (work in progress, see controllers/acls.py): trimmed on the
glide slope, with P0's servos, it holds the path: any sign or model error in its five
inversions would move it."""

import tomllib

import mujoco
import numpy as np

from mjctl import assets, frames
from mjctl.actuators import ServoBank, p0_servos
from mjctl.aero.fixedwing import FixedWingCoefficients, aero_wrench, trim_glide
from mjctl.controllers.acls import ACLSCascade


def test_the_trimmed_a4_holds_its_glide_path_under_the_cascade():
    with open(assets.path("a4", "params.toml"), "rb") as f:
        a4 = tomllib.load(f)
    k = FixedWingCoefficients.from_dict(a4["aero"])
    v0, gamma, flap = 68.0, np.deg2rad(-3.5), np.deg2rad(15.0)
    trim = trim_glide(k, a4["vehicle"]["mass_kg"], v0, gamma, flap, a4["vehicle"]["thrust_max_n"])
    spec = mujoco.MjSpec.from_file(str(assets.path("a4", "model.xml")))
    spec.option.timestep, spec.option.density, spec.option.viscosity = 0.001, 0.0, 0.0
    model = spec.compile()
    data = mujoco.MjData(model)
    data.qpos[2] = 300.0
    data.qpos[3:7] = [np.cos(-trim["pitch"] / 2), 0.0, np.sin(-trim["pitch"] / 2), 0.0]
    data.qvel[0:3] = [v0 * np.cos(gamma), 0.0, v0 * np.sin(gamma)]
    trim_cmd = np.array([[flap, trim["elevator"], 0.0, 0.0, trim["throttle"]]])
    ctrl = ACLSCascade("ptc", a4, 0.01)
    ctrl.reset(1, commands=trim_cmd)
    servos = ServoBank(p0_servos(), 0.001)
    servos.reset(1, initial=trim_cmd[:, :4])
    cmd = trim_cmd
    for step in range(5000):
        t = step * 0.001
        if step % 10 == 0:
            st = frames.wind_axes_state(frames.quat_to_rotmat(data.qpos[None, 3:7]), data.qvel[None, :3],
                                        data.qvel[None, 3:6])
            obs = {**st, "altitude": data.qpos[None, 2].copy(), "cross_track": -data.qpos[None, 1].copy()}
            ref = {"h": np.array([300.0 + v0 * np.sin(gamma) * t]), "h_rate": np.array([v0 * np.sin(gamma)]),
                   "cross_rate": np.zeros(1), "chi_path": np.zeros(1), "V": np.array([v0]),
                   "alpha": np.array([trim["alpha"]])}
            cmd = ctrl(t, obs, ref)
        surfaces = servos.step(cmd[:, :4])
        rot = frames.quat_to_rotmat(data.qpos[None, 3:7])
        w = aero_wrench(k, rot, data.qvel[None, :3].copy(), data.qvel[None, 3:6].copy(), surfaces)
        w[0, :3] += a4["vehicle"]["thrust_max_n"] * cmd[0, 4] * rot[0, :, 0]
        data.xfrc_applied[model.body("a4").id] = w[0]
        mujoco.mj_step(model, data)
    h_ref = 300.0 + v0 * np.sin(gamma) * data.time
    assert abs(data.qpos[2] - h_ref) < 0.05 and abs(data.qpos[1]) < 0.01
    np.testing.assert_allclose(cmd, trim_cmd, atol=1e-3)
