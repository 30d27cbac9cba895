"""The carrier landing tasks (P0): geometry of the path, batch == episode, closed-loop landings
on the sailing deck in MuJoCo contact, Experiment 1's convergence, crashes, and the study."""

import json

import numpy as np
import pytest

from mjctl import runner, study
from mjctl.config import ConfigError
from mjctl.controllers import make
from mjctl.controllers.acls import TIMES
from mjctl.tasks import registry

# a short Experiment 2: airwake and headwind, 8 s from the deck, 12 s in all (touchdown +
# arrest); the 4 m/s gust moved past the end: 10 s out it pushes FTC into the ramp (measured)
SHORT_LANDING = ["approach.time_to_touchdown_s=8.0", "approach.duration_s=12.0", "wind.gust_start_s=100.0"]
# with the gust, 10 s out, from 2 to 6 s
SHORT_GUSTY = ["approach.time_to_touchdown_s=10.0", "approach.duration_s=14.0", "wind.gust_start_s=2.0"]


def _scenario(task: str, overrides: list[str]):
    cfg = registry.config(task, overrides)
    return registry.entry(task).scenario(cfg)


def test_the_approach_starts_trimmed_on_the_path_with_its_initial_errors():
    sc = _scenario("carrier.experiment2", ["wind.enabled=false"])
    model = sc.build_model()
    draws = sc.sample(np.array([0]))
    qpos, qvel = sc.initial_state(draws)
    state = sc.state_views(qpos, qvel, np.zeros((1, 0)))
    obs = sc.observe(0, state, draws, np.zeros((1, model.nsensordata)))
    ref = sc.reference(0.0, draws)
    # P0 Experiment 2's 1 m errors in height above the DSP and across it; airspeed and alpha at trim
    assert obs["altitude"][0] - ref["h"][0] == pytest.approx(1.0, abs=1e-9)
    assert obs["cross_track"][0] == pytest.approx(1.0, abs=1e-9)
    assert obs["V"][0] == pytest.approx(68.0, abs=1e-9)
    assert obs["alpha"][0] == pytest.approx(sc.trim["alpha"], abs=1e-9)
    # the closing speed on the sailing deck: (c + W)^2 + (c tan slope)^2 = V^2, W = 10 cos 9 deg
    c, w = sc.closing_nominal, 10.0 * np.cos(np.deg2rad(9.0))
    assert (c + w) ** 2 + (c * np.tan(np.deg2rad(3.5))) ** 2 == pytest.approx(68.0**2, rel=1e-12)
    assert draws["closing"][0] == pytest.approx(c, rel=1e-9)
    # the path drifts right at V_ship sin(deck angle) (P0: the DTP's constant lateral velocity)
    assert ref["cross_rate"][0] == pytest.approx(10.0 * np.sin(np.deg2rad(9.0)), rel=1e-12)
    # the start is where the nominal approach reaches the DTP after time_to_touchdown_s
    assert draws["dist"][0] == pytest.approx(c * 28.0, rel=1e-9)


def test_a_batch_trial_equals_the_dm_control_episode_with_its_seed():
    """Wind (airwake, steady, gust), observers and predictor: trial 1 of a batch of two is the
    dm-control episode with seed 1, bit for bit."""
    task, over = "carrier.experiment2", ["approach.duration_s=2.0", "wind.gust_start_s=0.5", "wind.gust_duration_s=1"]
    sc = _scenario(task, over)
    batch = runner.run_batch(sc, make("ptc_dobp", sc.params, sc.cfg.sim.control_dt_s), [0, 1], task)[1]
    env = registry.load(task, seed=1, overrides=over)
    one = runner.run_episode(env, make("ptc_dobp", env.task.scenario.params, sc.cfg.sim.control_dt_s), task)
    assert batch.status == one.status and batch.length == one.length
    assert set(batch.arrays) == set(one.arrays)
    for key, value in one.arrays.items():
        np.testing.assert_array_equal(batch.arrays[key], value, err_msg=key)
    assert np.abs(one.arrays["truth/wind"]).max() > 1.0  # the wind really blew


@pytest.mark.parametrize("controller", ["ftc", "ptc", "ptc_dob", "ptc_dobp"])
def test_a_short_experiment_2_lands_on_the_sailing_deck_and_is_arrested(controller):
    """Airwake and 10 m/s headwind: the A-4 touches down (MuJoCo wheel contact on the moving
    deck) on the landing area and a wire stops it there."""
    task = "carrier.experiment2"
    sc = _scenario(task, SHORT_LANDING)
    r = runner.run_batch(sc, make(controller, sc.params, sc.cfg.sim.control_dt_s), [0], task)[0]
    out = r.meta["outcome"]
    assert r.status == "arrested", (r.status, out)
    assert out["wire"] in (1, 2, 3, 4)
    # on the landing area between the ramp and the last wire (FTC, the slowest, 32 m short)
    assert -73.0 < out["touchdown_long_m"] < 18.0 and abs(out["touchdown_lateral_m"]) < 3.0, out
    assert 7.0 < out["touchdown_time_s"] < 8.5
    a = r.arrays
    assert a["truth/on_deck"][-1] == 1.0
    # stopped on the deck, which sails on at 10 m/s
    v_ship = a["qvel"][-1, sc.ship_v]
    assert v_ship == pytest.approx(10.0, abs=0.01)
    # (the last sample is the start of the period whose end found it below STOPPED_MPS)
    v_rel = a["qvel"][:, sc.v0:sc.v0 + 3] - a["qvel"][:, [sc.ship_v]] * np.array([1.0, 0.0, 0.0])
    assert abs(v_rel[-1] @ sc.axis) < 1.0
    # the struts keep it on its wheels through the arrest, the tyres stop it sliding sideways
    after = a["time"] >= out["touchdown_time_s"]
    assert a["truth/on_deck"][after].mean() > 0.95
    assert abs(v_rel[-1] @ sc.right) < 0.2


def test_experiment_1_converges_within_the_predefined_times():
    """+3 of each state's error (seeds 6, 13, 20, 27, 34 of the sweep), no wind: every error
    converges (within 5 % of its start) before its loop's predefined time (ours: P0's x 5)."""
    task = "carrier.experiment1"
    sc = _scenario(task, [])
    seeds = [6, 13, 20, 27, 34]
    results = runner.run_batch(sc, make("ptc", sc.params, sc.cfg.sim.control_dt_s), seeds, task)
    bound = {"longitudinal": TIMES["h"], "lateral": TIMES["y"], "V": TIMES["V"], "alpha": TIMES["attitude"],
             "beta": TIMES["attitude"]}
    for r in results:
        ch, value = r.meta["outcome"]["sweep"]["channel"], r.meta["outcome"]["sweep"]["error"]
        assert value == 3.0 and r.status == "completed"
        e = r.metric_arrays[f"err/{ch}"]
        unit = np.deg2rad(1.0) if ch in ("alpha", "beta") else 1.0
        # the swept error (a beta error is a yaw of that angle: beta = asin(sin 3 deg cos alpha))
        assert e[0] == pytest.approx(3.0 * unit, rel=1e-6 if ch != "beta" else 0.01)
        m = sc.trial_metrics(r.metric_arrays["time"], {c: r.metric_arrays[f"err/{c}"] for c in sc.error_channels},
                             r.meta["outcome"])
        assert np.isfinite(m[ch]["Tc"]) and m[ch]["Tc"] < bound[ch], (ch, m[ch]["Tc"])


def test_an_approach_far_below_the_path_strikes_the_ship():
    """25 m low, 4 s out: the A-4 flies into the stern (airframe contact with the hull): crashed."""
    task = "carrier.experiment2"
    sc = _scenario(task, ["approach.time_to_touchdown_s=4.0", "approach.duration_s=8.0",
                          "approach.height_error_m=-25.0", "wind.enabled=false"])
    r = runner.run_batch(sc, make("ptc", sc.params, sc.cfg.sim.control_dt_s), [0], task)[0]
    assert r.status == "crashed"
    assert r.meta["outcome"]["wire"] is None and r.length < sc.n_control


def test_carrier_config_errors_name_the_key():
    with pytest.raises(ConfigError, match="gust_peak_mps.*three values"):
        registry.config("carrier.experiment2", ["wind.gust_peak_mps=4,4"])
    with pytest.raises(ConfigError, match="airwake needs wind over the deck"):
        registry.config("carrier.experiment2", ["wind.headwind_mps=-15"])
    with pytest.raises(ConfigError, match="ship.speed_mps"):
        registry.config("carrier.experiment2", ["ship.speed_mps=-3"])
    with pytest.raises(ValueError, match="unknown gain 'wn' for ptc; known gains: y, h"):
        make("ptc", _scenario("carrier.experiment2", []).params, 0.01, {"wn": 3.0})


def test_the_carrier_study_prints_p0s_tables_and_the_json_contract(tmp_path):
    task = "carrier.experiment2"
    summary = study.compare(task, ["ptc", "ptc_dobp"], trials=1, out_dir=tmp_path, overrides=SHORT_GUSTY,
                            progress=False)
    for c in ("ptc", "ptc_dobp"):
        res = summary["results"][c]
        assert set(res["metrics"]) == {"longitudinal", "lateral"}
        for ch in ("longitudinal", "lateral"):
            assert set(res["metrics"][ch]) == {"ME", "IAE", "ITAE", "PE"}
            assert np.isfinite(res["metrics"][ch]["IAE"]["mean"])
        assert res["failed"] == 0, res["status_counts"]
    table = (tmp_path / "table.md").read_text()
    assert "Table 1: longitudinal" in table and "5.44" in table and "62.90" in table  # P0's numbers beside
    for name in ("fig_paths.png", "fig_states.png", "fig_disturbance.png"):
        assert (tmp_path / name).stat().st_size > 10_000, name
    trials = json.loads((tmp_path / "trials.json").read_text())
    assert {t["status"] for t in trials} == {"arrested"}
