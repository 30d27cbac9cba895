"""P0's blocks on analytic plants: predefined-time field, reference model, observer, sliding
mode, and the FFRLS AR predictor."""

import numpy as np
import pytest

from mjctl.controllers.blocks.ffrls import FFRLSPredictor
from mjctl.controllers.blocks.predefined_time import (
    PredefinedTimeDisturbanceObserver,
    PredefinedTimeReferenceModel,
    PredefinedTimeSlidingMode,
    pt_field,
    settling_time,
)

RHO = 0.4  # P0 Sec. 5.1


def _settle(e0, period, dt=1e-4, tol=1e-4):
    """Integrate e' = -phi(e) (RK4) until |e| < tol; returns that time."""
    e, t = np.array([[e0]], float), 0.0
    f = lambda x: -pt_field(x, period, RHO)  # noqa: E731
    while abs(e[0, 0]) >= tol and t < 2 * period:
        k1 = f(e); k2 = f(e + 0.5 * dt * k1); k3 = f(e + 0.5 * dt * k2); k4 = f(e + dt * k3)  # noqa: E702
        e = e + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        t += dt
    return t


@pytest.mark.parametrize("e0", [0.5, 3.0, 100.0, 1e6])
def test_the_predefined_time_field_settles_at_its_analytic_time_and_before_the_bound(e0):
    period = 2.0
    t_exact = settling_time(np.array([[e0]]), period, RHO)[0]
    assert t_exact < period
    # the integration stops at |e| = 1e-4, which the field reaches settling_time(1e-4) early
    t_tail = settling_time(np.array([[1e-4]]), period, RHO)[0]
    assert _settle(e0, period) == pytest.approx(t_exact - t_tail, abs=1e-3 * period)


def test_reference_model_reaches_a_step_and_a_moving_command_within_its_time():
    """P0 Sec. 5.1: T_r = 3 s. Steps of 1..1000 are reached to 1e-3 inside 3 s; a sinusoidal
    command whose rate stays below k_r is then followed within a small band."""
    dt, period = 0.001, 3.0
    for step in (1.0, 30.0, 1000.0):
        rm = PredefinedTimeReferenceModel(period, RHO, k_r=0.0, dt=dt)
        rm.reset(np.zeros((1, 1)))
        for _ in range(int(period / dt)):
            x, _ = rm(np.full((1, 1), step))
        assert abs(x[0, 0] - step) < 1e-3 * step
    rm = PredefinedTimeReferenceModel(period, RHO, k_r=1.0, eps=0.01, dt=dt)
    rm.reset(np.array([[5.0, -5.0]]))
    ts = np.arange(int(10.0 / dt)) * dt
    errs = []
    for t in ts:
        xd = np.array([[np.sin(0.5 * t), 0.8 * np.cos(0.5 * t)]])
        x, _ = rm(xd)
        errs.append(np.abs(x - xd).max())
    errs = np.array(errs)
    assert errs[ts >= period].max() < 0.02


def test_disturbance_observer_recovers_a_time_varying_disturbance_within_its_time():
    """x' = u + d(t) with d = 2 + sin(3 t): after T_d = 3 s the estimate is within 0.05."""
    dt, period = 0.001, 3.0
    obs = PredefinedTimeDisturbanceObserver(period, RHO, k_d=5.0, eps=0.05, dt=dt, aggregation=14 ** (RHO / 2))
    x = np.zeros((1, 1))
    obs.reset(x)
    err = []
    for k in range(int(8.0 / dt)):
        t = k * dt
        u = np.array([[np.cos(t)]])
        d = 2.0 + np.sin(3.0 * t)
        d_hat = obs.update(x, u)
        err.append(abs(d_hat[0, 0] - d))
        x = x + dt * (u + d)
    err = np.array(err)
    assert err[int(period / dt):].max() < 0.05


def test_sliding_mode_drives_the_error_to_zero_within_its_predefined_time():
    """x' = f + g u + d with f = -x^3, g = 2, d known through an exact observer: e settles
    within T_c; with a 30 % wrong disturbance estimate it stays in a small band."""
    dt, tc, ts = 0.001, 6.0, 4.0
    for miss in (0.0, 0.3):
        smc = PredefinedTimeSlidingMode(tc, ts, RHO, k=2.0, dt=dt)
        x = np.array([[3.0]])
        smc.reset(np.zeros((1, 1)) - x)
        err = []
        for k in range(int(10.0 / dt)):
            t = k * dt
            xd, xd_rate = np.array([[np.sin(t)]]), np.array([[np.cos(t)]])
            f, g, d = -x**3, 2.0, 0.5 * np.sin(2 * t)
            u = smc(xd - x, xd_rate, f, g, np.full((1, 1), (1 - miss) * d))
            x = x + dt * (f + g * u + d)
            err.append(abs(np.sin(t + dt) - x[0, 0]))  # against the command at the new time
        err = np.array(err)
        assert err[int(tc / dt):].max() < (1e-3 if miss == 0 else 0.05)


def test_ffrls_recovers_a_known_ar_process_and_fuses_its_predictions():
    rng = np.random.default_rng(5)
    a_true = np.array([0.6, -0.2, 0.15, 0.05, -0.1])
    n_samples = 4000
    d = np.zeros(n_samples)
    for t in range(5, n_samples):
        d[t] = a_true @ d[t - 5:t][::-1] + 0.1 * rng.standard_normal()
    pred = FFRLSPredictor(order=5, horizon=10, forgetting=0.999)
    pred.reset(2, 1)  # two trials, the second a scaled copy
    for t in range(n_samples):
        cp = pred.update(np.array([[d[t]], [3.0 * d[t]]]))
    np.testing.assert_allclose(pred.a[0, 0], a_true, atol=0.05)
    np.testing.assert_allclose(pred.a[1, 0], a_true, atol=0.05)
    w = 1.0 / pred.err_var[0, 0]
    w /= w.sum()
    assert np.all(np.diff(pred.err_var[0, 0]) > -1e-3)  # farther steps are less certain
    assert cp[0, 0] == pytest.approx((w * pred.predictions[0, 0]).sum(), rel=1e-12)  # inverse-variance fusion
    assert w[0] > w[-1]
    assert cp[1, 0] == pytest.approx(3.0 * cp[0, 0], abs=0.05 * 3.0 * d.std())  # scale-equivariant
    one_step = pred.predictions[0, 0, 0]
    assert one_step == pytest.approx(a_true @ d[-5:][::-1], abs=0.05)


def test_bad_block_parameters_are_errors():
    with pytest.raises(ValueError, match="rho"):
        PredefinedTimeReferenceModel(3.0, rho=1.5)
    with pytest.raises(ValueError, match="predefined time"):
        PredefinedTimeDisturbanceObserver(0.0)
    with pytest.raises(ValueError, match="forgetting"):
        FFRLSPredictor(forgetting=1.5)


def test_floor_caps_the_gain_near_zero_and_the_rate_limit_shapes_the_reference():
    """With a floor the field is linear inside it (a boundary layer); without, its gain grows
    without bound as e -> 0.  The reference model's rate never exceeds its limit."""
    small = np.array([[1e-4], [1e-3]])
    exact = pt_field(small, 3.0, RHO)[:, 0] / small[:, 0]
    floored = pt_field(small, 3.0, RHO, floor=0.01)[:, 0] / small[:, 0]
    assert exact[0] > exact[1] and floored[0] == pytest.approx(floored[1], rel=1e-3)
    np.testing.assert_allclose(pt_field(np.array([[0.5]]), 3.0, RHO, floor=0.01), pt_field(np.array([[0.5]]), 3.0, RHO))
    rm = PredefinedTimeReferenceModel(3.0, RHO, dt=0.01, rate_limit=0.2)
    rm.reset(np.zeros((1, 1)))
    rates = [rm(np.ones((1, 1)))[1][0, 0] for _ in range(800)]  # 1 at 0.2 /s: 5 s, then settles
    assert max(np.abs(rates)) <= 0.2 + 1e-12 and rm.x[0, 0] == pytest.approx(1.0, abs=1e-3)
