"""One code path: a dm-control episode equals the same seed's trial in a lock-step batch."""

import numpy as np
import pytest

from mjctl import runner
from mjctl.config import ConfigError
from mjctl.controllers import make
from mjctl.tasks import registry


def _episode(task, seed, overrides, controller="asocc"):
    env = registry.load(task, seed=seed, overrides=overrides)
    sc = env.task.scenario
    return runner.run_episode(env, make(controller, sc.params, sc.cfg.sim.control_dt_s), task)


def _batch(task, seeds, overrides, controller="asocc"):
    cfg = registry.config(task, overrides)
    sc = registry.entry(task).scenario(cfg)
    return runner.run_batch(sc, make(controller, sc.params, cfg.sim.control_dt_s), seeds, task)


@pytest.mark.parametrize("task", ["perch.case1", "perch.case2"])
def test_trial_k_of_batch_equals_single_episode(task, short_overrides):
    batch = _batch(task, [5, 6, 7], short_overrides)
    single = _episode(task, 6, short_overrides)
    trial = batch[1]
    assert trial.seed == single.seed == 6 and trial.status == single.status
    assert set(trial.arrays) == set(single.arrays)
    for key, value in single.arrays.items():
        assert np.array_equal(value, trial.arrays[key]), key


def test_same_seed_same_trajectory_and_seeds_differ(short_overrides):
    a = _batch("perch.case2", [3], short_overrides)[0].arrays
    b = _batch("perch.case2", [3], short_overrides)[0].arrays
    c = _batch("perch.case2", [4], short_overrides)[0].arrays
    assert all(np.array_equal(a[k], b[k]) for k in a)
    assert not np.array_equal(a["qpos"], c["qpos"])


@pytest.mark.parametrize("force_dt, expected_calls", [(0.001, 4), (0.002, 2), (0.004, 1)])
def test_force_hook_runs_at_the_force_rate_inside_a_control_period(short_overrides, force_dt, expected_calls):
    """The hook runs inside physics.step (not once per env.step), every force_dt."""
    over = short_overrides + ["sim.control_dt_s=0.004", f"sim.force_dt_s={force_dt}"]
    env = registry.load("perch.case1", seed=0, overrides=over)
    calls = []
    env.reset()
    hook = env.physics.force_hook
    env.physics.force_hook = lambda p: (calls.append(round(p.data.time, 6)), hook(p))
    env.step(np.full(4, 0.07))
    assert len(calls) == expected_calls
    assert calls == [round(i * force_dt, 6) for i in range(expected_calls)]
    assert np.any(env.physics.data.xfrc_applied != 0)


def test_force_rate_must_divide_the_control_period():
    with pytest.raises(ConfigError, match="force_dt_s"):
        registry.config("perch.case1", ["sim.force_dt_s=0.003"])


def test_fluid_model_is_off():
    env = registry.load("perch.case1")
    assert env.physics.model.opt.density == 0 and env.physics.model.opt.viscosity == 0


def test_divergence_ends_the_trial_with_its_data_and_spares_the_others(short_overrides):
    """A trial whose physics blows up is 'diverged', keeps its samples, and the batch goes on."""
    cfg = registry.config("perch.case1", short_overrides)
    sc = registry.entry("perch.case1").scenario(cfg)
    real = sc.wrench

    def exploding(t, k, state, draws):
        w = real(t, k, state, draws)
        bad = (draws["seed"] == 1) & (t > 1.0)
        w[bad, 3:] = 1e12  # an absurd torque on trial seed 1 only
        return w

    sc.wrench = exploding
    results = runner.run_batch(sc, make("socc", sc.params, cfg.sim.control_dt_s), [0, 1, 2], "perch.case1")
    assert results[1].status == "diverged"
    assert 1.0 / cfg.sim.control_dt_s < results[1].length < sc.n_control
    assert np.all(np.isfinite(results[1].arrays["time"]))
    for r in (results[0], results[2]):
        assert r.status in ("completed", "time_limit") and r.length == sc.n_control


def test_logging_at_a_lower_rate_keeps_every_logged_sample_and_full_rate_errors(short_overrides):
    """log_every = 7 keeps samples 0, 7, 14, ... and each trial's last one, bit-identical to
    the full-rate run; the metric arrays still hold every control sample's error. A trial
    that ends between logged samples (diverged here) ends on its own last sample."""
    cfg = registry.config("perch.case1", short_overrides)

    def run(log_every):
        sc = registry.entry("perch.case1").scenario(cfg)
        real = sc.wrench

        def exploding(t, k, state, draws):
            w = real(t, k, state, draws)
            w[(draws["seed"] == 1) & (t > 1.0), 3:] = 1e12
            return w

        sc.wrench = exploding
        return runner.run_batch(sc, make("tsmc", sc.params, cfg.sim.control_dt_s), [0, 1], "perch.case1",
                                log_every=log_every)

    full, sparse = run(1), run(7)
    for a, b in zip(full, sparse, strict=True):
        assert a.status == b.status and a.length == b.length
        keep = np.unique(np.r_[np.arange(0, a.length, 7), a.length - 1])
        assert a.arrays.keys() == b.arrays.keys()
        for key in a.arrays:
            np.testing.assert_array_equal(a.arrays[key][keep], b.arrays[key], err_msg=key)
        for key in b.metric_arrays:
            np.testing.assert_array_equal(a.arrays[key], b.metric_arrays[key], err_msg=key)
    # both ends are between logged samples: the diverged trial's and the full episode's
    assert full[1].status == "diverged" and (full[1].length - 1) % 7 and (full[0].length - 1) % 7
