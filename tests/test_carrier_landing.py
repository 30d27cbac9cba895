"""End to end, open loop: the A-4 trimmed on the glide slope touches down on the sailing
carrier, its hook catches a wire and the arresting gear stops it on the deck.

Every piece is the real one: the JSBSim A-4 data through mjctl.aero.fixedwing, the carrier
scene (a ship of 1e8 kg sailing at 10 m/s, gear contact through MuJoCo), the landing area and
arresting gear of mjctl.arresting_gear.  No controller: the approach starts 5 s out.
"""

import tomllib
from types import SimpleNamespace

import mujoco
import numpy as np
import pytest

from mjctl import assets, frames
from mjctl.aero.fixedwing import FixedWingCoefficients, aero_wrench, at_body_com, trim_glide
from mjctl.arresting_gear import ArrestingGear, CarrierGeometry

SHIP_SPEED = 10.0
AIRSPEED, GAMMA, FLAP = 68.0, np.deg2rad(-3.5), np.deg2rad(25.0)


def _scene():
    """The carrier_landing scene at t = 0: the ship sailing, the A-4's ids, its data set."""
    with open(assets.path("a4", "params.toml"), "rb") as f:
        a4 = tomllib.load(f)
    geometry = CarrierGeometry()
    spec = mujoco.MjSpec.from_file(str(assets.path("scenes", "carrier_landing.xml")))
    geometry.add_to_spec(spec)
    model = spec.compile()
    data = mujoco.MjData(model)
    jnt = model.body("a4").jntadr[0]
    sc = SimpleNamespace(a4=a4, k=FixedWingCoefficients.from_dict(a4["aero"]), geometry=geometry, model=model,
                         data=data, body=model.body("a4").id, hook=model.site("hook").id,
                         q=model.jnt_qposadr[jnt], dof=model.jnt_dofadr[jnt],
                         ship_q=model.jnt_qposadr[model.joint("ship_surge").id],
                         ship_dof=model.jnt_dofadr[model.joint("ship_surge").id],
                         wheels={model.geom(n).id for n in ("nose_gear", "left_main", "right_main")},
                         deck=model.geom("flight_deck").id, gear=ArrestingGear(geometry, a4["vehicle"]["mass_kg"]))
    data.qvel[sc.ship_dof] = SHIP_SPEED
    sc.gear.reset(1)
    return sc


def _step(sc, surfaces: np.ndarray, thrust: float) -> tuple[bool, np.ndarray]:
    """One physics step: aero and thrust at the CoM, the arresting gear at the hook.  Returns
    whether a wheel is on the deck and the hook's world position (before the step)."""
    model, data, q, dof = sc.model, sc.data, sc.q, sc.dof
    mujoco.mj_forward(model, data)
    r = frames.quat_to_rotmat(data.qpos[None, q + 3:q + 7])
    w = aero_wrench(sc.k, r, data.qvel[None, dof:dof + 3].copy(), data.qvel[None, dof + 3:dof + 6].copy(), surfaces)
    w[0, :3] += thrust * r[0, :, 0]
    data.xfrc_applied[sc.body] = at_body_com(w, r, model.body_ipos[sc.body])[0]
    on_deck = any({c.geom1, c.geom2} & sc.wheels and sc.deck in (c.geom1, c.geom2) for c in data.contact[:data.ncon])
    hook = data.site_xpos[sc.hook].copy()
    vel6 = np.zeros(6)
    mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_SITE, sc.hook, vel6, 0)
    ship = np.array([data.qpos[sc.ship_q], 0.0, 0.0])
    rel = vel6[3:] - np.array([data.qvel[sc.ship_dof], 0.0, 0.0])
    f = sc.gear((hook - ship)[None], rel[None], np.array([on_deck]))[0]
    data.qfrc_applied[:] = 0.0
    mujoco.mj_applyFT(model, data, f, np.zeros(3), hook, sc.body, data.qfrc_applied)
    mujoco.mj_step(model, data)
    return on_deck, hook


def test_a_trimmed_a4_lands_on_the_moving_deck_and_is_arrested():
    sc = _scene()
    geometry, data, q, dof, a4 = sc.geometry, sc.data, sc.q, sc.dof, sc.a4
    trim = trim_glide(sc.k, a4["vehicle"]["mass_kg"], AIRSPEED, GAMMA, FLAP, a4["vehicle"]["thrust_max_n"])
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

    surfaces = np.array([[FLAP, trim["elevator"], 0.0, 0.0]])
    touched = False
    for _ in range(int(10.0 / sc.model.opt.timestep)):
        on_deck, hook = _step(sc, surfaces, trim["thrust"])
        touched |= on_deck

    gear = sc.gear
    ship = np.array([data.qpos[sc.ship_q], 0.0, 0.0])
    s, lat, h = geometry.to_deck((data.qpos[q:q + 3] - ship)[None])[0]
    v_rel = data.qvel[dof:dof + 3] - np.array([data.qvel[sc.ship_dof], 0, 0])
    assert touched and gear.engaged[0] in (1, 2), gear.engaged  # wire 2 or 3, around the DTP
    # stopped along the landing axis on the deck, which sails on; across it this hand-rolled step
    # (no tyre side force: the task's wrench has one) lets the aircraft slide at ~1 m/s
    assert abs(v_rel @ geometry.axis) < 0.5 and abs(v_rel[2]) < 0.1
    assert 0.9 < h < 2.5 and abs(lat) < geometry.wire_half_span_m  # on its wheels, on the landing area
    # the hook ran out the gear's runout, lengthened by the trim thrust still pushing
    hook_s = geometry.to_deck((hook - ship)[None])[0, 0]
    pull = gear.pull[0]
    expected = geometry.runout_m * pull / (pull - trim["thrust"])
    assert hook_s - geometry.wires_m[gear.engaged[0]] == pytest.approx(expected, rel=0.1)
    assert abs(data.qvel[sc.ship_dof] - SHIP_SPEED) < 0.01  # the ship did not notice
