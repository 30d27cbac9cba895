"""Actuators: exact discretisation, limits, faults, P0's servos and engine."""

import numpy as np
import pytest
import scipy.signal

from mjctl.actuators import P0_ENGINE_DEN, P0_ENGINE_NUM, ServoBank, ServoSpec, TransferFunction, p0_servos


def test_unlimited_servo_step_response_is_the_analytic_one():
    """w^2/(s + w)^2 to a unit step: 1 - (1 + w t) e^{-w t}, exactly at every sample."""
    w, dt = 30.0, 0.002
    bank = ServoBank({"a": ServoSpec(w)}, dt)
    bank.reset(1)
    t = dt * np.arange(1, 301)
    y = np.array([bank.step(np.ones((1, 1)))[0, 0] for _ in t])
    np.testing.assert_allclose(y, 1 - (1 + w * t) * np.exp(-w * t), atol=1e-12)


def test_servo_rate_and_position_limits_hold():
    specs = p0_servos()
    bank = ServoBank(specs, 0.01)
    bank.reset(2)
    cmd = np.tile(np.deg2rad([25.0, 30.0, -30.0, 10.0]), (2, 1))  # past the elevator and aileron stops
    prev = bank.position.copy()
    rates = np.array([s.rate_limit for s in specs.values()])
    for _ in range(200):
        pos = bank.step(cmd)
        assert np.all(np.abs(pos - prev) <= rates * 0.01 + 1e-12)
        prev = pos.copy()
    np.testing.assert_allclose(pos[0], np.deg2rad([25.0, 20.0, -20.0, 10.0]), atol=1e-9)
    lo = np.array([s.limits[0] for s in specs.values()])
    hi = np.array([s.limits[1] for s in specs.values()])
    assert np.all(pos >= lo - 1e-12) and np.all(pos <= hi + 1e-12)


def test_p0_table_a2_reading():
    s = p0_servos(radians=False)
    assert s["flap"].limits == (-15.0, 25.0) and s["elevator"].rate_limit == 100.0 and s["rudder"].omega == 40.0


def test_a_stuck_servo_stays_where_it_jammed():
    bank = ServoBank(p0_servos(), 0.01)
    bank.reset(1)
    bank.stick("aileron", np.deg2rad(20.0), t_start=0.5)
    for _ in range(100):
        pos = bank.step(np.zeros((1, 4)))
    assert pos[0, 2] == pytest.approx(np.deg2rad(20.0)) and pos[0, 1] == 0.0
    with pytest.raises(ValueError, match="known: flap"):
        bank.stick("canard", 0.0, 0.0)


def test_engine_transfer_function_matches_scipy_and_its_dc_gain():
    """P0 Eq. (85) discretised with ZOH equals scipy's own ZOH simulation; it settles at its
    DC gain 3.13 / 9.37 (as printed)."""
    dt = 0.01
    eng = TransferFunction(P0_ENGINE_NUM, P0_ENGINE_DEN, dt, input_limits=(0.0, 1.0))
    eng.reset(1, steady_input=0.2)
    u = np.where(np.arange(2000) * dt >= 0.5, 0.8, 0.2)
    ours = np.array([eng.step(np.array([[uk]]))[0, 0] for uk in u])
    a, b, c, d = scipy.signal.cont2discrete(scipy.signal.tf2ss(P0_ENGINE_NUM, P0_ENGINE_DEN), dt, method="zoh")[:4]
    _, ref, _ = scipy.signal.dlsim((a, b, c, d, dt), u, x0=np.linalg.solve(np.eye(4) - a, b[:, 0]) * 0.2)
    np.testing.assert_allclose(ours[:-1], ref[1:, 0], atol=1e-12)  # ours is the output after each period
    assert eng.dc_gain == pytest.approx(3.13 / 9.37)
    assert ours[-1] == pytest.approx(0.8 * 3.13 / 9.37, rel=1e-3)
    eng.reset(3, steady_input=0.5)
    np.testing.assert_allclose(eng.step(np.full((3, 1), 0.5)), 0.5 * eng.dc_gain, rtol=1e-9)


def test_bad_specs_are_one_line_errors():
    with pytest.raises(ValueError, match="omega"):
        ServoBank({"x": ServoSpec(-1.0)}, 0.01)
    with pytest.raises(ValueError, match="limits"):
        ServoBank({"x": ServoSpec(10.0, limits=(1.0, -1.0))}, 0.01)
