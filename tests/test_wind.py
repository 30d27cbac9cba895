"""Wind library: exact deterministic fields, Dryden statistics, the carrier airwake's curves."""

import numpy as np
import pytest
import scipy.signal

from mjctl.wind import CarrierAirwake, DrydenTurbulence, OneMinusCosineGust, ShapedNoise, SteadyWind, SumOfFields
from mjctl.wind.airwake import load_curves
from mjctl.wind.base import FT

POS = np.zeros((2, 3))


def _rngs(*seeds):
    return [np.random.default_rng(s) for s in seeds]


def test_steady_wind_is_exact_everywhere():
    w = SteadyWind([-10.0, 0.5, 0.0])
    out = w(3.7, np.random.default_rng(0).normal(size=(5, 3)))
    np.testing.assert_array_equal(out, np.tile([-10.0, 0.5, 0.0], (5, 1)))


def test_one_minus_cosine_gust_shape():
    g = OneMinusCosineGust(peak_world=[4.0, -4.0, 2.0], start_s=15.0, duration_s=[2.0, 2.0, 4.0])
    np.testing.assert_array_equal(g(14.99, POS), 0.0)
    np.testing.assert_allclose(g(16.0, POS)[0], [4.0, -4.0, 2 * 0.5 * (1 - np.cos(np.pi / 2))], atol=1e-12)
    np.testing.assert_allclose(g(17.0, POS)[0], [0.0, 0.0, 2.0], atol=1e-12)  # x, y over; z at its peak
    t = 15.3
    np.testing.assert_allclose(g(t, POS)[0, 0], 2.0 * (1 - np.cos(2 * np.pi * 0.3 / 2.0)), atol=1e-12)
    np.testing.assert_array_equal(g(19.01, POS), 0.0)
    with pytest.raises(ValueError, match="duration_s"):
        OneMinusCosineGust([1, 1, 1], 0.0, 0.0)


def test_shaped_noise_discretisation_is_exact_in_variance():
    """First order sigma sqrt(2 tau)/(tau s + 1), S0 = 1: the sampled process' stationary
    variance is sigma^2 at any dt (Van Loan), not only for dt << tau."""
    sigma, tau = 1.7, 0.8
    for dt in (0.001, 0.1, 2.0):
        f = ShapedNoise([sigma * np.sqrt(2 * tau)], [tau, 1.0], 1.0, dt)
        assert f.variance == pytest.approx(sigma**2, rel=1e-9)
        assert f.ad[0, 0] == pytest.approx(np.exp(-dt / tau), rel=1e-12)


def test_dryden_low_altitude_parameters_follow_mil_f_8785c():
    d = DrydenTurbulence(altitude_m=100 * FT, airspeed_mps=68.0, w20_mps=10.0)
    k = 0.177 + 0.000823 * 100
    assert d.params["L_w"] == pytest.approx(100 * FT)
    assert d.params["L_u"] == pytest.approx(100 / k**1.2 * FT)
    assert d.params["sigma_w"] == pytest.approx(1.0)
    assert d.params["sigma_u"] == pytest.approx(1.0 / k**0.4)
    np.testing.assert_allclose(d.sigmas, [d.params["sigma_u"], d.params["sigma_v"], d.params["sigma_w"]], rtol=1e-9)


def test_dryden_sample_variance_and_spectrum_match_the_spec():
    """A long sample: variance within 5 % of sigma^2, Welch PSD within 25 % of the analytic
    one-sided PSD 2 S0 |H(j 2 pi f)|^2 in bands below the Nyquist frequency."""
    dt, duration = 0.02, 4000.0
    d = DrydenTurbulence(altitude_m=60.0, airspeed_mps=68.0, w20_mps=12.0, dt=dt)
    d.reset(_rngs(1, 2), duration)
    n = int(duration / dt)
    samples = np.stack([d(k * dt, POS) for k in range(n)])  # (n, 2, 3) world
    u, v, w = samples[:, :, 0], -samples[:, :, 1], -samples[:, :, 2]  # heading 0: u = +x, v right = -y, w down
    for comp, sigma in zip((u, v, w), d.sigmas, strict=True):
        assert comp.var() == pytest.approx(sigma**2, rel=0.05)
    from mjctl.wind.dryden import dryden_filters

    for comp, (num, den) in zip((u, w), [dryden_filters(**d.params, airspeed=68.0)[i] for i in (0, 2)], strict=True):
        f, pxx = scipy.signal.welch(comp, fs=1 / dt, nperseg=4096, axis=0)
        pxx = pxx.mean(axis=1)
        _, h = scipy.signal.freqs(num, den, worN=2 * np.pi * f)
        analytic = 2 * np.pi * np.abs(h) ** 2
        for lo, hi in ((0.05, 0.2), (0.2, 1.0), (1.0, 5.0)):
            band = (f >= lo) & (f < hi)
            assert pxx[band].mean() == pytest.approx(analytic[band].mean(), rel=0.25)


def test_same_seed_same_field_and_different_seeds_differ():
    def run(seeds):
        d = DrydenTurbulence(50.0, 68.0)
        d.reset(_rngs(*seeds), 2.0)
        return np.stack([d(k * 0.01, np.zeros((len(seeds), 3))) for k in range(200)])

    a, b = run([7, 8]), run([7, 9])
    np.testing.assert_array_equal(a[:, 0], b[:, 0])  # trial 0 alike, whatever its neighbours
    assert not np.allclose(a[:, 1], b[:, 1])
    np.testing.assert_array_equal(run([7])[:, 0], a[:, 0])  # alone or in a batch


def test_fields_refuse_to_run_backwards():
    d = DrydenTurbulence(50.0, 68.0)
    d.reset(_rngs(0), 1.0)
    d(0.5, np.zeros((1, 3)))
    with pytest.raises(ValueError, match="backwards"):
        d(0.2, np.zeros((1, 3)))


def _airwake(**kw):
    args = dict(wind_over_deck_mps=13.0, aircraft_speed_mps=68.0, ship_position_m=(0.0, 0.0, 0.0))
    args.update(kw)
    return CarrierAirwake(**args)


def test_airwake_free_air_intensities_are_the_specs():
    """3.7.4.1: sigma_u1^2 = pi, sigma_v1 = 4.24, sigma_w1 = 1.06 ft/s (REFERENCE 1.4 [D])."""
    aw = _airwake()
    sig = [np.sqrt(ax.variance) for ax in aw.free_air]
    np.testing.assert_allclose(sig, [np.sqrt(np.pi), 4.2415, 1.0605], rtol=1e-3)


def test_airwake_steady_and_periodic_components_reproduce_their_source():
    """u2, w2 equal V_wod times Figure 12 at its digitised vertices; u3, w3 follow 3.7.4.3
    and vanish aft of their cut-offs."""
    aw = _airwake(ship_pitch_amp_rad=np.deg2rad(1.0), ship_pitch_freq_radps=0.6)
    aw.reset(_rngs(3), 1.0)
    curves = load_curves()
    for name, idx in (("u2_over_Vwod", 0), ("w2_over_Vwod", 1)):
        xs, ys = curves[name]
        got = aw.steady_wake(xs)[idx]
        np.testing.assert_allclose(got, ys * aw.v_wod, atol=1e-12)
    assert curves["u2_over_Vwod"][1].max() == pytest.approx(0.145)  # the peak tailwind at X = -420 ft
    x = np.array([-3000.0, -2400.0, -1000.0, 0.0])
    t = 2.0
    u3, w3 = aw.periodic(t, x)
    vw, v = aw.v_wod, aw.v
    c = np.cos(0.6 * (t * (1 + (v - vw) / (0.85 * vw)) + x / (0.85 * vw)) + aw.phase[0])
    theta = np.deg2rad(1.0)
    np.testing.assert_allclose(u3, np.where(x >= -2236, theta * vw * (2.22 + 0.0009 * x) * c, 0.0))
    np.testing.assert_allclose(w3, np.where(x >= -2536, theta * vw * (4.98 + 0.0018 * x) * c, 0.0))
    assert u3[0] == 0.0 and w3[0] == 0.0 and w3[1] != 0.0 and u3[1] == 0.0


def test_airwake_in_the_world_frame_and_along_a_moving_ship():
    """X follows the moving ship (negative aft, growing in magnitude as it sails away); the
    total is the sum of the components, rotated to the world: u forward, v right, w down."""
    aw = _airwake(ship_position_m=(500.0, 0.0, 0.0), ship_velocity_mps=(10.0, 0.0, 0.0), ship_pitch_amp_rad=0.01)
    pos = np.array([[0.0, 0.0, 50.0], [300.0, 0.0, 20.0]])
    assert aw.range_ft(0.0, pos) == pytest.approx(np.array([-500.0, -200.0]) / FT)
    assert aw.range_ft(10.0, pos) == pytest.approx(np.array([-600.0, -300.0]) / FT)
    aw.reset(_rngs(4, 5), 5.0)
    for k in range(300):
        out = aw(k * 0.01, pos)
    c = aw.components
    np.testing.assert_allclose(out[:, 0], c["u1"] + c["u2"] + c["u3"] + c["u4"], atol=1e-12)
    np.testing.assert_allclose(out[:, 1], -(c["v1"] + c["v4"]), atol=1e-12)
    np.testing.assert_allclose(out[:, 2], -(c["w1"] + c["w2"] + c["w3"] + c["w4"]), atol=1e-12)
    # the random wake u4 exists only where Figure 13's sigma does (forward of -2530 ft, aft of -425 ft)
    assert c["u4"][1] != 0.0  # X = -984 ft
    far = _airwake(ship_position_m=(2000.0, 0.0, 0.0))
    far.reset(_rngs(6), 1.0)
    for k in range(100):
        far(k * 0.01, pos[:1])
    assert far.components["u4"][0] == 0.0 and far.components["u2"][0] == 0.0


def test_sum_of_fields_gives_each_component_its_own_stream():
    total = SumOfFields([SteadyWind([10.0, 0, 0]), DrydenTurbulence(50.0, 68.0)])
    total.reset(_rngs(0), 1.0)
    out = total(0.5, np.zeros((1, 3)))
    assert out[0, 0] != 10.0 and np.isfinite(out).all()
    alone = DrydenTurbulence(50.0, 68.0)
    alone.reset([np.random.default_rng(0).spawn(2)[1]], 1.0)  # the child stream the sum gave it
    np.testing.assert_allclose(out - [10.0, 0.0, 0.0], alone(0.5, np.zeros((1, 3))), atol=1e-12)
