"""End to end, open loop: the A-4 trimmed on the glide slope touches down on the sailing
carrier, its hook catches a wire and the arresting gear stops it on the deck.

Every piece is the real one: the JSBSim A-4 data through mjctl.aero.fixedwing, the carrier
scene (a ship of 1e8 kg sailing at 10 m/s, gear contact through MuJoCo), the landing area and
arresting gear of mjctl.arresting_gear.  No controller: the approach starts 5 s out.
"""

import tomllib

import mujoco
import numpy as np
import pytest

from mjctl import assets, frames
from mjctl.aero.fixedwing import FixedWingCoefficients, aero_wrench, trim_glide
from mjctl.arresting_gear import ArrestingGear, CarrierGeometry

SHIP_SPEED = 10.0
AIRSPEED, GAMMA, FLAP = 68.0, np.deg2rad(-3.5), np.deg2rad(25.0)


def test_a_trimmed_a4_lands_on_the_moving_deck_and_is_arrested():
    with open(assets.path("a4", "params.toml"), "rb") as f:
        a4 = tomllib.load(f)
    k = FixedWingCoefficients.from_dict(a4["aero"])
    mass = a4["vehicle"]["mass_kg"]
    trim = trim_glide(k, mass, AIRSPEED, GAMMA, FLAP, a4["vehicle"]["thrust_max_n"])
    geometry = CarrierGeometry()
    spec = mujoco.MjSpec.from_file(str(assets.path("scenes", "carrier_landing.xml")))
    geometry.add_to_spec(spec)
    model = spec.compile()
    data = mujoco.MjData(model)
    body, hook = model.body("a4").id, model.site("hook").id
    q, dof = model.jnt_qposadr[model.body("a4").jntadr[0]], model.jnt_dofadr[model.body("a4").jntadr[0]]
    ship_q = model.jnt_qposadr[model.joint("ship_surge").id]
    ship_dof = model.jnt_dofadr[model.joint("ship_surge").id]
    data.qvel[ship_dof] = SHIP_SPEED

    # fly along the landing axis (world heading = deck angle), the hook reaching the deck 70 m
    # down the axis after 5 s, as the ship sails on: place the aircraft backward from there
    heading = np.deg2rad(geometry.deck_angle_deg)
    yaw = [np.cos(heading / 2), 0, 0, np.sin(heading / 2)]
    pitch = [np.cos(-trim["pitch"] / 2), 0, np.sin(-trim["pitch"] / 2), 0]
    quat = frames.quat_mul(np.array([yaw]), np.array([pitch]))[0]
    rot = frames.quat_to_rotmat(quat[None])[0]
    v_air = AIRSPEED * np.array([np.cos(GAMMA) * np.cos(heading), np.cos(GAMMA) * np.sin(heading), np.sin(GAMMA)])
    t_touch = 5.0
    hook_at_touch = geometry.point(70.0) + np.array([SHIP_SPEED * t_touch, 0.0, 0.0])
    data.qpos[q:q + 3] = hook_at_touch - v_air * t_touch - rot @ np.asarray(a4["hook"]["position_body_m"])
    data.qpos[q + 3:q + 7] = quat
    data.qvel[dof:dof + 3] = v_air

    gear = ArrestingGear(geometry, mass)
    gear.reset(1)
    surfaces = np.array([[FLAP, trim["elevator"], 0.0, 0.0]])
    wheels = {model.geom(n).id for n in ("nose_gear", "left_main", "right_main")}
    deck = model.geom("flight_deck").id
    vel6 = np.zeros(6)
    touched = False
    for _ in range(int(10.0 / model.opt.timestep)):
        mujoco.mj_forward(model, data)
        r = frames.quat_to_rotmat(data.qpos[None, q + 3:q + 7])
        w = aero_wrench(k, r, data.qvel[None, dof:dof + 3].copy(), data.qvel[None, dof + 3:dof + 6].copy(), surfaces)
        w[0, :3] += trim["thrust"] * r[0, :, 0]
        data.xfrc_applied[body] = w[0]
        ship = np.array([data.qpos[ship_q], 0.0, 0.0])
        mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_SITE, hook, vel6, 0)
        rel = vel6[3:] - np.array([data.qvel[ship_dof], 0.0, 0.0])
        on_deck = any({c.geom1, c.geom2} & wheels and deck in (c.geom1, c.geom2) for c in data.contact[:data.ncon])
        touched |= on_deck
        f = gear((data.site_xpos[hook] - ship)[None], rel[None], np.array([on_deck]))[0]
        data.qfrc_applied[:] = 0.0
        mujoco.mj_applyFT(model, data, f, np.zeros(3), data.site_xpos[hook], body, data.qfrc_applied)
        mujoco.mj_step(model, data)

    ship = np.array([data.qpos[ship_q], 0.0, 0.0])
    s, lat, h = geometry.to_deck((data.qpos[q:q + 3] - ship)[None])[0]
    v_rel = data.qvel[dof:dof + 3] - np.array([data.qvel[ship_dof], 0, 0])
    assert touched and gear.engaged[0] in (1, 2), gear.engaged  # wire 2 or 3, around the DTP
    # stopped along the landing axis on the deck, which sails on; across it the aircraft still
    # slides at ~1 m/s: sphere wheels have no cornering stiffness (a known limit of the gear model)
    assert abs(v_rel @ geometry.axis) < 0.5 and abs(v_rel[2]) < 0.1
    assert 0.9 < h < 2.5 and abs(lat) < geometry.wire_half_span_m  # on its wheels, on the landing area
    # the hook ran out the gear's runout, lengthened by the trim thrust still pushing
    hook_s = geometry.to_deck((data.site_xpos[hook] - ship)[None])[0, 0]
    pull = gear.pull[0]
    expected = geometry.runout_m * pull / (pull - trim["thrust"])
    assert hook_s - geometry.wires_m[gear.engaged[0]] == pytest.approx(expected, rel=0.1)
    assert abs(data.qvel[ship_dof] - SHIP_SPEED) < 0.01  # the ship did not notice
