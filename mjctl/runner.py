"""The closed loop: one episode through dm-control, or N trials in lock-step on a Batch.

Both paths call the same scenario methods in the same order each control period k:

    obs_k = observe(k, state);  ref_k = reference(t_k);  cmd_k = controller(t_k, obs_k, ref_k)
    record sample k;  then n_sub / force_every times: xfrc_applied = wrench(t, k, state);
    force_every mj_steps
    status after the period (crashed / diverged / completed / time_limit ends the trial)

so trial k of a batch is bit-identical to a single episode with seed k (a test checks it).
A trial that ends early keeps its samples up to that point; the others go on.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import mujoco
import mujoco.batch
import numpy as np
from dm_control.rl.control import PhysicsError

from mjctl import __version__


@dataclass
class TrialResult:
    """One trial's samples at the control rate: name -> (K, ...) array; plus its status."""

    seed: int
    status: str
    arrays: dict[str, np.ndarray]
    meta: dict = field(default_factory=dict)

    @property
    def length(self) -> int:
        return int(self.arrays["time"].shape[0])


class _Recorder:
    """Control-rate samples of n trials in buffers allocated once: channel -> (K, n, ...).

    ``add`` copies sample k in place (one contiguous row per channel, no per-step allocation);
    ``trial(i, length)`` hands out views of trial i's first ``length`` samples.
    """

    def __init__(self, n: int, capacity: int):
        self.n, self.capacity, self.k = n, capacity, 0
        self.buffers: dict[str, np.ndarray] = {}

    def add(self, sample: dict[str, np.ndarray]) -> None:
        if not self.buffers:
            for key, v in sample.items():
                v = np.asarray(v, dtype=float)
                # np.zeros (calloc), not np.empty: measured here, the pages numpy's empty
                # madvises as huge pages cost ~8x more to fault in, sample by sample
                self.buffers[key] = np.zeros((self.capacity, self.n) + v.shape[1:])
        for key, v in sample.items():
            self.buffers[key][self.k] = v
        self.k += 1

    def trial(self, i: int, length: int) -> dict[str, np.ndarray]:
        return {k: v[:length, i] for k, v in self.buffers.items()}


def _sample(time_now, state, sensordata, obs, ref, cmd, diag) -> dict[str, np.ndarray]:
    """Sample k of the recorded channels, (n, ...) arrays.  Channels that are functions of
    these (errors, geometric and contact truth) are derived once at the end (``_derive``)."""
    out = {"time": time_now, "qpos": state["qpos"], "qvel": state["qvel"], "act": state["act"], "ctrl": cmd,
           "sensordata": sensordata}
    out.update({f"obs/{key}": v for key, v in obs.items()})
    out.update({f"ref/{key}": v for key, v in ref.items()})
    out["cmd/rotor_thrust"] = cmd
    out.update({f"diag/{key}": v for key, v in diag.items()})
    return out


def _derive(scenario, recorder: _Recorder, draws: dict[str, np.ndarray]) -> None:
    """Add the scenario's derived channels (``err/...``, ``truth/...``) to the recorded ones,
    computed over all K x n samples in one vectorised call (element-wise, so each value is
    bit-identical to computing it at its own step), and drop the raw sensordata."""
    k, n = recorder.k, recorder.n
    if k == 0:
        return
    flat = {key: v[:k].reshape((k * n,) + v.shape[2:]) for key, v in recorder.buffers.items()}
    sample_index = np.repeat(np.arange(k), n)
    trial_index = np.tile(np.arange(n), k)
    derived = scenario.derived_channels(flat, sample_index, trial_index, draws)
    for key, v in derived.items():
        full = np.zeros((recorder.capacity, n) + v.shape[1:])
        full[:k] = v.reshape((k, n) + v.shape[1:])
        recorder.buffers[key] = full
    del recorder.buffers["sensordata"]


def episode_meta(task_name: str, scenario, controller, seed: int, status: str) -> dict:
    """Metadata for a trajectory file (self-contained: the compiled scene's MJCF included)."""
    from mjctl.config import to_dict

    return {"task": task_name, "controller": controller.name, "gains": getattr(controller, "gains", {}),
            "seed": int(seed), "status": status, "config": to_dict(scenario.cfg),
            "control_dt_s": scenario.cfg.sim.control_dt_s, "physics_dt_s": scenario.cfg.sim.physics_dt_s,
            "versions": {"mjctl": __version__, "mujoco": mujoco.__version__},
            "error_channels": list(scenario.error_channels), "model_xml": scenario.spec_xml,
            "asset_hashes": getattr(scenario, "asset_hashes", {})}


def run_episode(env, controller, task_name: str = "",
                on_step: Callable[[int, np.ndarray], None] | None = None) -> TrialResult:
    """One episode through the dm-control Environment ``env`` with ``controller``;
    ``on_step(k, qpos)`` after each control period (the live viewer uses it)."""
    task, physics = env.task, env.physics
    sc = task.scenario
    controller.reset(1)
    timestep = env.reset()
    recorder = _Recorder(1, sc.n_control)
    status = "running"
    seed = int(task.draws["seed"][0])
    for k in range(sc.n_control):
        t = k * sc.cfg.sim.control_dt_s
        batched = {key: np.asarray(v, float)[None] for key, v in timestep.observation.items()}
        obs = {key: v for key, v in batched.items() if not key.startswith("ref_") and key != "time"}
        ref = {key[4:]: v for key, v in batched.items() if key.startswith("ref_")}
        cmd = controller(t, obs, ref)
        d = physics.data
        recorder.add(_sample(np.array([d.time]), task.state(physics), d.sensordata[None], obs, ref, cmd,
                             controller.diagnostics()))
        try:
            timestep = env.step(cmd[0])
        except PhysicsError:
            status = "diverged"
            break
        if on_step is not None:
            on_step(k, physics.data.qpos)
        if timestep.last():
            status = task.status
            break
    _derive(sc, recorder, task.draws)
    return TrialResult(seed, status, recorder.trial(0, recorder.k),
                       episode_meta(task_name, sc, controller, seed, status))


def run_batch(scenario, controller, seeds, task_name: str = "", nthread: int = 0,
              on_step: Callable[[int], None] | None = None) -> list[TrialResult]:
    """Trials with ``seeds`` in lock-step on one ``mujoco.batch.Batch``; results in seed order."""
    seeds = np.asarray(seeds, dtype=np.int64)
    n = seeds.shape[0]
    model = scenario.build_model()
    batch = mujoco.batch.Batch(model, nsim=n, nthread=nthread)
    draws = scenario.sample(seeds)
    bid = scenario.body_id
    batch.expand("body_inertia")[:, bid] = draws["inertia_true"]
    batch.set_const()
    batch.reset()
    qpos, qvel, act, ctrl = (batch.bind(f) for f in ("qpos", "qvel", "act", "ctrl"))
    xfrc, time_now, sensordata = batch.bind("xfrc_applied"), batch.bind("time"), batch.bind("sensordata")
    qpos[:] = scenario.initial_qpos(n)
    batch.forward()
    state = scenario.state_views(qpos, qvel, act)
    controller.reset(n)
    recorder = _Recorder(n, scenario.n_control)
    status = np.full(n, "running", dtype=object)
    length = np.full(n, scenario.n_control)
    active = np.ones(n, bool)
    dt = scenario.cfg.sim.control_dt_s
    for k in range(scenario.n_control):
        t = k * dt
        obs = scenario.observe(k, state, draws, sensordata)
        ref = scenario.reference(t, draws)
        cmd = controller(t, obs, ref)
        recorder.add(_sample(time_now, state, sensordata, obs, ref, cmd, controller.diagnostics()))
        ctrl[active] = cmd[active]
        ids = None if active.all() else np.flatnonzero(active)
        every = scenario.force_every
        for _ in range(scenario.n_sub // every):
            wrench = scenario.wrench(time_now.copy(), k, state, draws)
            xfrc[active, bid] = wrench[active]
            batch.step(ids=ids, nstep=every)
            scenario.refresh_state(state)
        contact = scenario.contact(sensordata)
        scenario.update_mission((k + 1) * dt, state, contact, draws)
        now = scenario.status((k + 1) * dt, state, time_now, contact, last=k + 1 >= scenario.n_control)
        ended = active & (now != "running")
        status[ended] = now[ended]
        length[ended] = k + 1
        active &= ~ended
        if on_step is not None:
            on_step(k)
        if not active.any():
            break
    _derive(scenario, recorder, draws)
    return [TrialResult(int(seeds[i]), str(status[i]), recorder.trial(i, int(length[i])),
                        episode_meta(task_name, scenario, controller, int(seeds[i]), str(status[i])))
            for i in range(n)]
