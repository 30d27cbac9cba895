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
    # ``time`` and ``err/<channel>`` at every control sample, for metrics; ``arrays`` may be
    # logged at a lower rate (``log_every``)
    metric_arrays: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def length(self) -> int:
        """Control samples the trial ran (its logged arrays may hold fewer)."""
        return int((self.metric_arrays or self.arrays)["time"].shape[0])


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
                # np.zeros (calloc), not np.empty (scripts/recorder_alloc_check.py): the pages numpy's empty
                # madvises as huge pages cost ~8x more to fault in, sample by sample
                self.buffers[key] = np.zeros((self.capacity, self.n) + v.shape[1:])
        for key, v in sample.items():
            self.buffers[key][self.k] = v
        self.k += 1

    def trial(self, i: int, length: int) -> dict[str, np.ndarray]:
        return {k: v[:length, i] for k, v in self.buffers.items()}


def _sample(scenario, draws, time_now, state, sensordata, obs, ref, cmd, diag) -> dict[str, np.ndarray]:
    """Sample k of the recorded channels, (n, ...) arrays, copied from the live state views so
    that the sample outlives the step.  Channels that are functions of these (errors,
    geometric and contact truth) are derived once at the end (``_errors``, ``_derive``);
    truth that is not (a stateful wind field's value) the scenario hands over live
    (``recorded_truth``)."""
    out = {"time": np.array(time_now, float), "qpos": state["qpos"].copy(), "qvel": state["qvel"].copy(),
           "act": state["act"].copy(), "ctrl": cmd, "sensordata": np.array(sensordata, float)}
    out.update({f"obs/{key}": v for key, v in obs.items()})
    out.update({f"ref/{key}": v for key, v in ref.items()})
    out[scenario.command_channel] = cmd
    out.update({f"diag/{key}": v for key, v in diag.items()})
    out.update(scenario.recorded_truth(draws))
    return out


def _flat(recorder: _Recorder) -> dict[str, np.ndarray]:
    """The recorder's filled rows as (K * n, ...) arrays, sample-major."""
    k, n = recorder.k, recorder.n
    return {key: v[:k].reshape((k * n,) + v.shape[2:]) for key, v in recorder.buffers.items()}


def _in_chunks(fn, m: int, chunk: int = 4096) -> dict[str, np.ndarray]:
    """``fn(slice)`` over row blocks of ``chunk``, concatenated: element-wise functions give the
    same values, and blocks that fit in cache are several times faster than one huge call."""
    parts = [fn(slice(i, min(i + chunk, m))) for i in range(0, m, chunk)]
    return {key: np.concatenate([p[key] for p in parts]) for key in parts[0]}


def _errors(scenario, recorder: _Recorder) -> np.ndarray:
    """Tracking errors (K, n, channels) of every row of a recorder holding the scenario's
    ``metric_keys``, in cache-sized chunks (element-wise: each value as if computed at its step)."""
    flat = _flat(recorder)
    rows = recorder.k * recorder.n
    err = _in_chunks(lambda r: {"err": scenario.metric_errors({key: v[r] for key, v in flat.items()})}, rows)["err"]
    return err.reshape(recorder.k, recorder.n, -1)


def _derive(scenario, recorder: _Recorder, draws: dict[str, np.ndarray], sample_k: np.ndarray) -> None:
    """Add the scenario's derived truth channels (``truth/...``) to ``recorder``'s rows,
    whose control-period index is ``sample_k`` (rows, n) (or (rows,) for all trials alike),
    in one vectorised call (element-wise, so each value is bit-identical to computing it at its
    own step), and drop the raw sensordata."""
    k, n = recorder.k, recorder.n
    if k == 0:
        return
    flat = _flat(recorder)
    sample_index = np.broadcast_to(np.asarray(sample_k).reshape(k, -1), (k, n)).reshape(-1)
    trial_index = np.tile(np.arange(n), k)
    derived = _in_chunks(lambda rows: scenario.derived_channels(
        {key: v[rows] for key, v in flat.items()}, sample_index[rows], trial_index[rows], draws), k * n)
    for key, v in derived.items():
        full = np.zeros((recorder.capacity, n) + v.shape[1:])
        full[:k] = v.reshape((k, n) + v.shape[1:])
        recorder.buffers[key] = full
    del recorder.buffers["sensordata"]


def episode_meta(task_name: str, scenario, controller, seed: int, status: str, outcome: dict | None = None) -> dict:
    """Metadata for a trajectory file (self-contained: the compiled scene's MJCF included);
    ``outcome`` is the scenario's summary of the trial (e.g. where it touched down)."""
    from mjctl.config import to_dict

    return {"outcome": outcome or {}, "task": task_name, "controller": controller.name, "gains": getattr(controller, "gains", {}),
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
        recorder.add(_sample(sc, task.draws, np.array([d.time]), task.state(physics), d.sensordata[None], obs, ref,
                             cmd, controller.diagnostics()))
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
    errors = _errors(sc, recorder)
    _derive(sc, recorder, task.draws, np.arange(recorder.k))
    arrays = recorder.trial(0, recorder.k)
    arrays.update({f"err/{ch}": errors[:, 0, j] for j, ch in enumerate(sc.error_channels)})
    meta = episode_meta(task_name, sc, controller, seed, status, sc.outcome(task.draws, 0))
    return TrialResult(seed, status, arrays, meta,
                       {key: v for key, v in arrays.items() if key == "time" or key.startswith("err/")})


def run_batch(scenario, controller, seeds, task_name: str = "", nthread: int = 0,
              on_step: Callable[[int], None] | None = None, log_every: int = 1) -> list[TrialResult]:
    """Trials with ``seeds`` in lock-step on one ``mujoco.batch.Batch``; results in seed order.

    ``arrays`` keep every ``log_every``-th control sample and each trial's last one;
    ``metric_arrays`` (time and errors) keep every sample.  With ``log_every = 1`` trial k is
    bit-identical to a dm-control episode with seed k.
    """
    if log_every < 1:
        raise ValueError(f"log_every must be >= 1, got {log_every}")
    seeds = np.asarray(seeds, dtype=np.int64)
    n = seeds.shape[0]
    model = scenario.build_model()
    batch = mujoco.batch.Batch(model, nsim=n, nthread=nthread)
    draws = scenario.sample(seeds)
    bid = scenario.body_id
    scenario.perturb_batch(batch, draws)  # per-trial model fields (e.g. the true inertia)
    batch.set_const()
    batch.reset()
    qpos, qvel, act, ctrl = (batch.bind(f) for f in ("qpos", "qvel", "act", "ctrl"))
    xfrc, time_now, sensordata = batch.bind("xfrc_applied"), batch.bind("time"), batch.bind("sensordata")
    qpos[:], qvel[:] = scenario.initial_state(draws)
    batch.forward()
    state = scenario.state_views(qpos, qvel, act)
    controller.reset(n)
    n_control = scenario.n_control
    log = _Recorder(n, -(-n_control // log_every))  # samples k = 0, L, 2L, ...
    metric = _Recorder(n, n_control)  # what the errors need, every sample
    final = _Recorder(n, 1)  # each trial's last sample, where it falls between logged ones
    final_k = np.zeros(n, dtype=np.int64)
    status = np.full(n, "running", dtype=object)
    length = np.full(n, n_control)
    active = np.ones(n, bool)
    ids = None  # the simulations still running (None: all)
    dt = scenario.cfg.sim.control_dt_s
    for k in range(n_control):
        t = k * dt
        obs = scenario.observe(k, state, draws, sensordata)
        ref = scenario.reference(t, draws)
        cmd = controller(t, obs, ref)
        sample = _sample(scenario, draws, time_now, state, sensordata, obs, ref, cmd, controller.diagnostics())
        metric.add({key: sample[key] for key in ("time", *scenario.metric_keys)})
        logged = k % log_every == 0
        if logged:
            log.add(sample)
        all_active = ids is None
        actuators = scenario.actuate(cmd, draws)  # MuJoCo ctrl, or None where force models act
        if actuators is not None:
            if all_active:  # the common case: plain copies, no boolean indexing
                ctrl[:] = actuators
            else:
                ctrl[active] = actuators[active]
        every = scenario.force_every
        for _ in range(scenario.n_sub // every):
            wrench = scenario.wrench(time_now.copy(), k, state, draws)
            if all_active:
                xfrc[:, bid] = wrench
            else:
                xfrc[active, bid] = wrench[active]
            batch.step(ids=ids, nstep=every)
            scenario.refresh_state(state)
        contact = scenario.contact(sensordata)
        scenario.update_mission((k + 1) * dt, state, contact, draws)
        now = scenario.status((k + 1) * dt, state, time_now, contact, draws, last=k + 1 >= n_control)
        ended = active & (now != "running")
        status[ended] = now[ended]
        length[ended] = k + 1
        if not logged and ended.any():
            if not final.buffers:
                final.add(sample)  # allocates; only the ended trials' rows are used
            for key, buf in final.buffers.items():
                buf[0, ended] = np.asarray(sample[key])[ended]
            final_k[ended] = k
        if on_step is not None:
            on_step(k)
        if ended.any():
            active &= ~ended
            if not active.any():
                break
            ids = np.flatnonzero(active)
    _derive(scenario, log, draws, np.arange(log.k) * log_every)
    errors = _errors(scenario, metric)
    if final.buffers:
        _derive(scenario, final, draws, final_k[None])
    results = []
    for i in range(n):
        last = int(length[i]) - 1
        arrays = log.trial(i, last // log_every + 1)
        kept = np.arange(0, last + 1, log_every)
        if last % log_every:
            arrays = {key: np.concatenate([v, final.buffers[key][:1, i]]) for key, v in arrays.items()}
            kept = np.r_[kept, last]
        # the logged samples' errors are rows of the full-rate ones, not computed again
        arrays.update({f"err/{ch}": errors[kept, i, j] for j, ch in enumerate(scenario.error_channels)})
        m = {"time": metric.buffers["time"][:last + 1, i]}
        m.update({f"err/{ch}": errors[:last + 1, i, j] for j, ch in enumerate(scenario.error_channels)})
        meta = {**episode_meta(task_name, scenario, controller, int(seeds[i]), str(status[i]),
                               scenario.outcome(draws, i)), "log_every": log_every}
        results.append(TrialResult(int(seeds[i]), str(status[i]), arrays, meta, m))
    return results
