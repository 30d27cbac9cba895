"""``mjctl bench``: throughput of our closed loop against bare MuJoCo, side by side.

Measured in one process, on the same compiled scene and the same N:
  (a) bare physics bound: ``Batch.step(nstep=K)`` open loop (the scenario's hold command, e.g.
      hover thrust, no Python per step);
  (b) our full closed loop through the lock-step batch runner (controller, force models,
      disturbances, noise, logging);
  (c) one episode through the dm-control environment.
Ratios b/a and c/a are what to compare across machines, never the absolute numbers.
"""

from __future__ import annotations

import resource
import time

import mujoco
import mujoco.batch
import numpy as np

from mjctl import runner, trajectory


def short_episode(duration_s: float, task: str = "perch.case2") -> list[str]:
    """``--set`` overrides for an episode of ``duration_s`` that still covers what the task does:
    perching's staging, approach and a little perching; the last ``duration_s`` of a carrier
    approach (in the free air, the winds on)."""
    p = duration_s
    if task.startswith("carrier."):
        return [f"approach.duration_s={p}", f"approach.time_to_touchdown_s={p + 2.0}"]
    return [f"perch.duration_s={p}", f"perch.staging_end_s={0.4 * p}", f"perch.approach_end_s={0.8 * p}",
            f"perch.climb_ramp_s={0.3 * p}", f"perch.approach_ramp_s={0.3 * p}"]


def bench(task: str = "perch.case2", trials: int = 100, controller: str = "asocc", duration_s: float = 3.0,
          overrides: list[str] | None = None) -> dict:
    """Run (a), (b), (c) and return the numbers (the ``--json`` contract plus details)."""
    from mjctl.controllers import make
    from mjctl.tasks import registry

    if trials < 1:
        raise ValueError(f"--trials must be >= 1, got {trials}")
    overrides = short_episode(duration_s, task) + list(overrides or [])
    cfg = registry.config(task, overrides)
    entry = registry.entry(task)
    scenario = entry.scenario(cfg)
    model = scenario.build_model()
    n_physics = scenario.n_control * scenario.n_sub

    # (a) bare physics: the same scene from the same start, the command that holds it (hover
    # thrust; a carrier's force models are not run), one call for all steps; the best of three
    # (the bound: a slow outlier on a shared machine would flatter the ratios)
    bare = 0.0
    for _ in range(3):
        batch = mujoco.batch.Batch(model, nsim=trials)
        batch.reset()
        draws = scenario.sample(np.arange(trials))
        batch.bind("qpos")[:], batch.bind("qvel")[:] = scenario.initial_state(draws)
        ctrl = scenario.actuate(scenario.hold_command(trials), draws)
        if ctrl is not None:
            batch.bind("ctrl")[:] = ctrl
        batch.forward()
        t0 = time.perf_counter()
        batch.step(nstep=n_physics)
        bare = max(bare, trials * n_physics / (time.perf_counter() - t0))

    # (b) our closed loop, N trials in lock-step
    ctrl = make(controller, scenario.params, cfg.sim.control_dt_s)
    t0 = time.perf_counter()
    results = runner.run_batch(scenario, ctrl, np.arange(trials), task_name=task)
    wall_b = time.perf_counter() - t0
    batch_rate = sum(r.length for r in results) * scenario.n_sub / wall_b
    # bytes written per trial: at the control rate, and at a study's default 100 Hz log rate
    size = len(trajectory.encode(results[0].arrays, results[0].meta))
    every = max(1, int(round(0.01 / cfg.sim.control_dt_s)))
    size_logged = len(trajectory.encode({k: v[::every] for k, v in results[0].arrays.items()}, results[0].meta))

    # (c) one episode through dm-control
    env = registry.load(task, seed=0, overrides=overrides)
    ctrl1 = make(controller, scenario.params, cfg.sim.control_dt_s)
    t0 = time.perf_counter()
    one = runner.run_episode(env, ctrl1, task)
    wall_c = time.perf_counter() - t0
    episode_rate = one.length * scenario.n_sub / wall_c

    dt = cfg.sim.physics_dt_s
    return {"task": task, "trials": trials, "bare_steps_per_s": bare, "batch_steps_per_s": batch_rate,
            "episode_steps_per_s": episode_rate, "batch_over_bare": batch_rate / bare,
            "episode_over_bare": episode_rate / bare, "controller": controller, "duration_s": duration_s,
            "physics_dt_s": dt, "control_dt_s": cfg.sim.control_dt_s,
            "realtime_factor": {"bare": bare * dt, "batch": batch_rate * dt, "episode": episode_rate * dt},
            "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
            "bytes_per_trial_full_rate": size, "bytes_per_trial_100hz": size_logged}


def format_report(r: dict) -> str:
    rtf = r["realtime_factor"]
    return "\n".join([
        f"{r['task']}, N = {r['trials']}, {r['duration_s']:g} s episodes, physics {1 / r['physics_dt_s']:.0f} Hz, "
        f"control {1 / r['control_dt_s']:.0f} Hz, controller {r['controller']}",
        f"  (a) bare Batch.step, open loop : {r['bare_steps_per_s']:12.0f} physics steps/s  (x{rtf['bare']:.0f} real time)",
        f"  (b) our closed loop, batch     : {r['batch_steps_per_s']:12.0f} physics steps/s  (x{rtf['batch']:.1f} real time)"
        f"   b/a = {r['batch_over_bare']:.3f}",
        f"  (c) one dm-control episode     : {r['episode_steps_per_s']:12.0f} physics steps/s  (x{rtf['episode']:.2f} real time)"
        f"   c/a = {r['episode_over_bare']:.4f}",
        f"  peak memory {r['peak_rss_mb']:.0f} MB; bytes written per trial: {r['bytes_per_trial_full_rate'] / 1e6:.2f} MB "
        f"at the control rate, {r['bytes_per_trial_100hz'] / 1e6:.2f} MB at a study's 100 Hz",
    ])
