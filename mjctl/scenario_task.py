"""The dm-control side of a scenario: one trial as a ``dm_control.rl.control.Task``.

A scenario (``tasks/perch.py``, ``tasks/carrier.py``) is written batch-first for n trials; this
task runs it with n = 1 through dm-control, calling the same scenario methods in the same order
as the lock-step batch runner (:mod:`mjctl.runner`), so that a single episode with seed k equals
trial k of a batch bit for bit.  What a scenario provides:

    sample(seeds) -> draws;  perturb_physics(model, draws);  initial_state(draws) -> (qpos, qvel)
    state_views / refresh_state;  reference(t, draws);  observe(k, state, draws, sensordata)
    actuate(cmd, draws) -> ctrl or None;  wrench(t, k, state, draws) (world, on ``body_id``)
    contact(sensordata);  update_mission(t, state, contact, draws)
    status(t, state, time_now, contact, draws, last);  reward(state, ref, draws)
"""

from __future__ import annotations

import collections

import mujoco
import numpy as np
from dm_control.mujoco import action_spec as mujoco_action_spec
from dm_control.mujoco import wrapper as dm_wrapper
from dm_control.rl import control

from mjctl.physics import FlightPhysics

STATUS_RUNNING = "running"


class ScenarioTask(control.Task):
    """dm-control task over a batch-first scenario with n = 1.

    Action: the scenario's command (the perching rotor thrusts, N; the carrier aircraft's
    surfaces, rad, and throttle).  Episode i of a task built with ``seed`` S uses seed S + i.
    ``self.status`` is the last episode's exit status.
    """

    def __init__(self, scenario, seed: int = 0):
        self.scenario = scenario
        self.seed = int(seed)
        self.episode = -1
        self.status = STATUS_RUNNING
        self.k = 0
        # draws exist before the first episode, so that dm_control can build the observation
        # spec from a physics that has not been reset yet
        self.draws: dict = scenario.sample(np.array([self.seed]))
        self._state: dict[str, np.ndarray] | None = None  # views of the physics' state
        self._state_time = np.nan  # physics time at which _state's derived entries were computed
        self._state_data = None  # the MjData the views are on
        self._ref: tuple[int, dict[str, np.ndarray]] | None = None  # (k, reference at k)

    # dm_control.rl.control.Task API -------------------------------------------------
    def initialize_episode(self, physics: FlightPhysics) -> None:
        sc = self.scenario
        self.episode += 1
        self.draws = sc.sample(np.array([self.seed + self.episode]))
        sc.perturb_physics(physics.model, self.draws)
        mujoco.mj_setConst(physics.model.ptr, physics.data.ptr)
        mujoco.mj_resetData(physics.model.ptr, physics.data.ptr)
        qpos, qvel = sc.initial_state(self.draws)
        physics.data.qpos[:], physics.data.qvel[:] = qpos[0], qvel[0]
        physics.force_hook = self._apply_forces
        physics.force_every = sc.force_every
        self.k = 0
        self.status = STATUS_RUNNING
        self._state, self._ref = None, None

    def state(self, physics) -> dict[str, np.ndarray]:
        """The physics' state as the scenario's (1, ...) views (see ``state_views``); the
        views are made once per episode and their derived entries refreshed when the physics'
        clock has moved (every step, or MuJoCo's reset of an unstable simulation, moves it)."""
        d = physics.data
        if self._state is None or self._state_data is not d.ptr:
            self._state = self.scenario.state_views(d.qpos[None], d.qvel[None], d.act[None])
            self._state_data, self._state_time = d.ptr, d.time
        elif d.time != self._state_time:
            self.scenario.refresh_state(self._state)
            self._state_time = d.time
        return self._state

    def reference(self) -> dict[str, np.ndarray]:
        """The scenario's reference at this control period (computed once per period)."""
        if self._ref is None or self._ref[0] != self.k:
            sc = self.scenario
            self._ref = (self.k, sc.reference(self.k * sc.cfg.sim.control_dt_s, self.draws))
        return self._ref[1]

    def _apply_forces(self, physics) -> None:
        d = physics.data
        wrench = self.scenario.wrench(np.array([d.time]), self.k, self.state(physics), self.draws)
        d.xfrc_applied[self.scenario.body_id] = wrench[0]

    def before_step(self, action, physics) -> None:
        ctrl = self.scenario.actuate(np.asarray(action, float)[None], self.draws)
        if ctrl is not None:
            physics.set_control(ctrl[0])

    def after_step(self, physics) -> None:
        self.k += 1
        sc = self.scenario
        sc.update_mission(self.k * sc.cfg.sim.control_dt_s, self.state(physics),
                          sc.contact(physics.data.sensordata[None]), self.draws)

    def action_spec(self, physics):
        return self.scenario.action_spec(physics) if hasattr(self.scenario, "action_spec") \
            else mujoco_action_spec(physics)

    def observation_dict(self, physics) -> dict[str, np.ndarray]:
        """The observation with its batch axis (1, k), as the controllers take it."""
        sc = self.scenario
        obs = sc.observe(self.k, self.state(physics), self.draws, physics.data.sensordata[None])
        ref = self.reference()
        return {**obs, **{"ref_" + key: v for key, v in ref.items()}, "time": np.array([[physics.data.time]])}

    def get_observation(self, physics):
        return collections.OrderedDict((k, np.array(v[0], float)) for k, v in self.observation_dict(physics).items())

    def get_reward(self, physics) -> float:
        return float(self.scenario.reward(self.state(physics), self.reference(), self.draws)[0])

    def get_termination(self, physics):
        sc = self.scenario
        t = self.k * sc.cfg.sim.control_dt_s
        contact = sc.contact(physics.data.sensordata[None])
        status = sc.status(t, self.state(physics), np.array([physics.data.time]), contact, self.draws,
                           last=self.k >= sc.n_control)[0]
        self.status = status
        if status == STATUS_RUNNING:
            return None
        return 1.0 if status in sc.metric_statuses else 0.0  # flew the task to its end (success among them)


def make_environment(scenario, seed: int = 0) -> control.Environment:
    """A dm-control Environment over ``scenario`` (FlightPhysics, plain mj_step stepping)."""
    physics = FlightPhysics.from_model(dm_wrapper.MjModel(scenario.build_model()))
    task = ScenarioTask(scenario, seed=seed)
    return control.Environment(physics, task, n_sub_steps=scenario.n_sub, legacy_step=False,
                               time_limit=float("inf"))
