"""Carrier deck and arresting gear: a hooked sled on the moving deck is caught and stopped
within the runout; with its hook up it bolters.  Real MuJoCo contact with the sailing ship."""

import mujoco
import numpy as np
import pytest

from mjctl import assets
from mjctl.arresting_gear import ArrestingGear, CarrierGeometry

SHIP_SPEED = 10.0  # P0 Table A1
MASS = 15000.0


def _scene(geometry: CarrierGeometry, hook_z: float):
    spec = mujoco.MjSpec.from_file(str(assets.path("scenes", "carrier_deck.xml")))
    geometry.add_to_spec(spec)
    sled = spec.worldbody.add_body(name="sled", pos=geometry.point(40.0) + [0, 0, 0.5])
    sled.add_freejoint()
    # low friction, and priority so that its friction (not the deck's larger one) applies
    sled.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[5.0, 4.0, 0.5], mass=MASS, friction=[0.02, 0.005, 0.0001],
                  priority=1)
    sled.add_site(name="hook", pos=[-5.0, 0.0, hook_z])
    model = spec.compile()
    data = mujoco.MjData(model)
    yaw = np.deg2rad(geometry.deck_angle_deg)
    sled_q = model.jnt_qposadr[model.joint(model.body("sled").jntadr[0]).id]
    data.qpos[sled_q + 3:sled_q + 7] = [np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)]  # aligned with the landing axis
    data.qvel[model.joint("ship_surge").dofadr[0]] = SHIP_SPEED
    dof = model.jnt_dofadr[model.body("sled").jntadr[0]]
    data.qvel[dof:dof + 3] = [SHIP_SPEED, 0, 0] + 60.0 * geometry.axis
    return model, data


def _run(hook_z: float, seconds: float = 6.0):
    geometry = CarrierGeometry()
    model, data = _scene(geometry, hook_z)
    gear = ArrestingGear(geometry, MASS)
    gear.reset(1)
    site, body = model.site("hook").id, model.body("sled").id
    ship_x = model.jnt_qposadr[model.joint("ship_surge").id]
    ship_v = model.jnt_dofadr[model.joint("ship_surge").id]
    vel6 = np.zeros(6)
    deck = model.geom("flight_deck").id
    log = []
    for _ in range(int(seconds / model.opt.timestep)):
        mujoco.mj_forward(model, data)
        mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_SITE, site, vel6, 0)
        ship_pos = np.array([data.qpos[ship_x], 0.0, 0.0])
        rel_v = vel6[3:] - np.array([data.qvel[ship_v], 0.0, 0.0])
        on_deck = any(deck in (c.geom1, c.geom2) for c in data.contact[:data.ncon])
        f = gear((data.site_xpos[site] - ship_pos)[None], rel_v[None], np.array([on_deck]))[0]
        data.qfrc_applied[:] = 0.0
        mujoco.mj_applyFT(model, data, f, np.zeros(3), data.site_xpos[site], body, data.qfrc_applied)
        mujoco.mj_step(model, data)
        s = geometry.to_deck((data.site_xpos[site] - ship_pos)[None])[0, 0]
        log.append((s, float((rel_v * geometry.axis).sum()), np.linalg.norm(f)))
    return gear, np.array(log)


def test_a_low_hook_catches_the_first_wire_and_stops_within_the_runout():
    gear, log = _run(hook_z=-0.4)  # hook 0.1 m above the deck
    assert gear.engaged[0] == 0 and not gear.bolter[0]
    s, v, f = log.T
    caught = np.argmax(f > 0)
    assert s[caught] == pytest.approx(55.0, abs=0.2)
    assert abs(v[-1]) < 0.5  # at rest on the deck, which sails on at 10 m/s
    assert s[-1] - 55.0 == pytest.approx(105.0 * (1 - 0.02 * 9.81 / (60.0**2 / 210.0)), rel=0.05)
    assert f.max() == pytest.approx(MASS * 60.0**2 / 210.0, rel=0.03)  # about 1.75 g on 15 t


def test_a_high_hook_bolters():
    gear, log = _run(hook_z=1.0, seconds=2.5)
    assert gear.engaged[0] == -1 and gear.bolter[0]
    assert np.all(log[:, 2] == 0.0)


def test_geometry_of_the_angled_deck():
    g = CarrierGeometry(deck_angle_deg=9.0)
    p = g.point(73.0, 2.0)
    np.testing.assert_allclose(g.to_deck(p[None])[0], [73.0, 2.0, 0.0], atol=1e-12)
    assert g.axis[1] > 0  # angled to port (+y)
