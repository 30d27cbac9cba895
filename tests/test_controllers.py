"""Controller contracts over the registry, and each law on an analytic double integrator."""

import numpy as np
import pytest

from mjctl.controllers import CONTROLLERS, make
from mjctl.controllers.blocks import SlidingModeDisturbanceObserver
from mjctl.controllers.cascade import QuadrotorCascade
from mjctl.controllers.laws import APIDLaw, ASOCCLaw, SOCCLaw, STSMCLaw, TSMCLaw
from mjctl.registry import UnknownNameError
from mjctl.tasks.perch import load_vehicle_params

PARAMS = load_vehicle_params()
DT = 0.002


def _obs(rng, n, pitch=0.0):
    from mjctl import frames

    rpy = np.column_stack([rng.normal(0, 0.05, n), pitch + rng.normal(0, 0.05, n), rng.normal(0, 0.05, n)])
    return ({"position": rng.normal(0, 0.1, (n, 3)) + [0, 0, 1], "velocity": rng.normal(0, 0.1, (n, 3)),
             "quat": frames.rotmat_to_quat(frames.euler_zyx_to_rotmat(rpy)),
             "angular_velocity": rng.normal(0, 0.2, (n, 3))},
            _ref(n, pitch))


def _ref(n, pitch=0.0):
    return {"position": np.tile([0.0, 0.0, 1.0], (n, 1)), "velocity": np.zeros((n, 3)), "acceleration": np.zeros((n, 3)),
            "yaw": np.zeros((n, 1)), "pitch": np.full((n, 1), pitch), "pitch_rate": np.zeros((n, 1)),
            "pitch_acc": np.zeros((n, 1)), "perching": np.full((n, 1), float(pitch > 0))}


@pytest.mark.parametrize("name", CONTROLLERS.names("perch"))
def test_contract(name, rng):
    c = make(name, PARAMS, DT)
    assert isinstance(c, QuadrotorCascade) and c.dt == DT and c.name == name
    n = 7
    c.reset(n)
    for pitch in (0.0, np.deg2rad(30), np.pi / 2):  # the perching pitch includes the Euler singularity
        obs, ref = _obs(rng, n, pitch)
        thrust = c(0.0, obs, ref)
        assert thrust.shape == (n, 4) and np.all(np.isfinite(thrust))
        assert np.all(thrust >= 0) and np.all(thrust <= PARAMS["rotors"]["thrust_max_n"] + 1e-15)
        diag = c.diagnostics()
        assert diag and all(v.shape[0] == n and np.all(np.isfinite(v)) for v in diag.values())


@pytest.mark.parametrize("name", CONTROLLERS.names("perch"))
def test_batch_is_row_independent(name, rng):
    """Trial k of a batch gets exactly what it would get alone (lock-step Monte Carlo)."""
    obs, ref = _obs(rng, 5)
    full = make(name, PARAMS, DT)
    full.reset(5)
    one = make(name, PARAMS, DT)
    one.reset(1)
    for _ in range(3):
        a = full(0.0, obs, ref)
        b = one(0.0, {k: v[3:4] for k, v in obs.items()}, {k: v[3:4] for k, v in ref.items()})
        assert np.array_equal(a[3], b[0])


def test_hover_thrust_balances_nominal_weight():
    c = make("socc", PARAMS, DT)
    c.reset(1)
    obs = {"position": np.array([[0.0, 0.0, 1.0]]), "velocity": np.zeros((1, 3)),
           "quat": np.array([[1.0, 0, 0, 0]]), "angular_velocity": np.zeros((1, 3))}
    thrust = c(0.0, obs, _ref(1))
    v = PARAMS["vehicle"]
    np.testing.assert_allclose(thrust.sum(), v["mass_kg"] * v["gravity_mps2"], rtol=1e-12)
    np.testing.assert_allclose(thrust, thrust[0, 0])


def test_mixer_inverts_allocation_and_keeps_roll_pitch_under_saturation():
    c = make("socc", PARAMS, DT)
    tau = np.array([[2e-4, -3e-4, 1e-5]])
    t = c.mix(np.array([0.3]), tau)
    wrench = c.nominal.allocation @ t[0]
    np.testing.assert_allclose(wrench, [0.3, *tau[0]], rtol=1e-9, atol=1e-15)
    # a yaw demand far beyond authority is scaled down, roll/pitch survive
    t = c.mix(np.array([0.3]), np.array([[2e-4, -3e-4, 1.0]]))
    wrench = c.nominal.allocation @ t[0]
    np.testing.assert_allclose(wrench[1:3], [2e-4, -3e-4], rtol=1e-9)


def test_unknown_controller_lists_known():
    with pytest.raises(UnknownNameError, match="known controllers: apid, asocc"):
        make("pid2", PARAMS, DT)


@pytest.mark.parametrize("gains,match", [({"wn": "-1"}, "wn"), ({"zeta": 0}, "zeta"), ({"kp": 1}, "unknown gain"),
                                         ({"wn": "a,b"}, "expected numbers")])
def test_invalid_gains_raise(gains, match):
    with pytest.raises(ValueError, match=match):
        make("asocc", PARAMS, DT, gains)


@pytest.mark.parametrize("law", [lambda: SOCCLaw([1.0], [-2.0], DT), lambda: SOCCLaw([1.0], [2.0], DT, alpha2=1.2),
                                 lambda: TSMCLaw([1.0], [1.0], [0.1], DT, p_over_q=2.5),
                                 lambda: ASOCCLaw([1.0], [2.0], [1.0], [0.0], [0.1], DT),
                                 lambda: APIDLaw([1.0], [1.0], [1.0], 0.0)])
def test_invalid_law_constants_raise(law):
    with pytest.raises(ValueError):
        law()


def _simulate(law, d, t_end=8.0, e0=1.0, dt=1e-3):
    """e'' = v + d(t) with the law sampled every dt (exact integration of the held input)."""
    law.reset(1)
    e, de = np.array([[e0]]), np.array([[0.0]])
    out = []
    for k in range(int(t_end / dt)):
        t = k * dt
        v = law(e, de)
        law.advance(v, np.ones_like(v, bool))
        acc = v + d(t)
        e = e + dt * de + 0.5 * dt * dt * acc
        de = de + dt * acc
        out.append((t, e[0, 0], de[0, 0]))
    return np.array(out)


def test_socc_converges_in_finite_time():
    """Bhat-Bernstein: the homogeneous law settles exactly; a linear PD with the same k1, k2
    would still be at ~1e-4 after 6 s (e ~ (1 + 2t) exp(-2t) for wn = 2)."""
    wn = 2.0
    traj = _simulate(SOCCLaw([wn**2], [2 * wn], 1e-3), lambda t: 0.0)
    late = traj[traj[:, 0] > 6.0]
    assert np.max(np.abs(late[:, 1])) < 1e-6
    linear_pd_at_6s = (1 + wn * 6) * np.exp(-wn * 6)
    assert linear_pd_at_6s > 1e-5


def test_asocc_rejects_matched_disturbance_and_observer_converges():
    d = lambda t: 0.6 + 0.3 * np.sin(1.5 * t)  # noqa: E731
    wn, D, wo = 2.0, 1.5, 8.0
    law = ASOCCLaw([wn**2], [2 * wn], gamma=[2 * wo], k_max=[2 * D], eps=[2 * D / wo], dt=1e-3)
    law.reset(1)
    e, de = np.array([[1.0]]), np.array([[0.0]])
    errs, dist_err = [], []
    dt = 1e-3
    for k in range(int(10 / dt)):
        t = k * dt
        v = law(e, de)
        law.advance(v, np.ones_like(v, bool))
        acc = v + d(t)
        e, de = e + dt * de + 0.5 * dt * dt * acc, de + dt * acc
        if t > 6:
            errs.append(abs(e[0, 0]))
            dist_err.append(abs(law.observer.d_hat[0, 0] - d(t)))
    assert max(dist_err) < 0.1  # estimate within the layer's lag of the true disturbance
    assert max(errs) < 5e-3
    # SOCC alone keeps a steady error under the same disturbance
    socc = _simulate(SOCCLaw([wn**2], [2 * wn], 1e-3), d, t_end=10.0)
    assert np.max(np.abs(socc[socc[:, 0] > 6, 1])) > 10 * max(errs)


def test_super_twisting_reaches_sliding_surface():
    d = lambda t: 0.5 * np.sin(t)  # noqa: E731  |d'| <= 0.5 <= C
    C = 1.0
    law = STSMCLaw([2.0], [1.5 * np.sqrt(C)], [1.1 * C], 1e-3)
    traj = _simulate(law, d, t_end=10.0)
    s = traj[:, 2] + 2.0 * traj[:, 1]
    assert np.max(np.abs(s[traj[:, 0] > 5])) < 2e-3
    assert np.max(np.abs(traj[traj[:, 0] > 8, 1])) < 5e-3


def test_nonsingular_tsm_converges_to_its_boundary_layer():
    d = lambda t: 0.4 * np.sin(2 * t)  # noqa: E731
    law = TSMCLaw([2.0 ** (5 / 3)], [1.5], [0.005], 1e-3)  # switching gain 1.5 > max abs(d) = 0.4
    traj = _simulate(law, d, t_end=10.0)
    assert np.max(np.abs(traj[traj[:, 0] > 6, 1])) < 0.01


def test_apid_integral_removes_constant_disturbance():
    law = APIDLaw([4.0], [0.8], [4.0], 1e-3, i_limit=[10.0])
    traj = _simulate(law, lambda t: 0.5, t_end=30.0)
    assert np.max(np.abs(traj[traj[:, 0] > 25, 1])) < 2e-3


def test_observer_alone_tracks_disturbance():
    obs = SlidingModeDisturbanceObserver(gamma=[20.0], k_max=[2.0], eps=[0.2], dt=1e-3)
    obs.reset(1)
    de = np.zeros((1, 1))
    v = np.zeros((1, 1))
    errs = []
    for k in range(6000):
        t = k * 1e-3
        d = 0.5 + 0.3 * np.sin(2 * t)
        obs.estimate(de)
        obs.advance(v, True)
        de = de + 1e-3 * (v + d)
        if t > 3:
            errs.append(abs(obs.d_hat[0, 0] - d))
    assert max(errs) < 0.1
    assert 0 < obs.k_hat[0, 0] <= 2.0  # gain rose from zero and stayed capped
