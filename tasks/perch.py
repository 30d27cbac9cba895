"""P4 perching study: staging, approach and perching against a wall, Cases I and II.

The scenario logic lives in :class:`PerchScenario`, written batch-first: it samples each
trial's disturbances and model perturbation from that trial's seed, produces the reference,
the observation, the physical force models (drag, ground/wall effect, P4's disturbances) and
the episode status for n trials at once.  The dm-control task (:class:`PerchTask`, n = 1)
and the lock-step batch runner (:mod:`mjctl.runner`, n = N) both call it, so there is one
code path and trial k of a batch equals a single episode with seed k.

Phase timing and set points (P4 Case I/II text lost the numbers; ours, documented in the
README): staging 0-4 s climbs from the floor to (0, 0, 1 m); approach 4-8 s flies to the
stand-off where the arm tip is ``gap_m`` from the wall; perching 8-14 s creeps the tip onto
the wall and, from the first touch, brings the pitch reference from level to the perching
angle (critically damped, 95 % in ``pitch_ramp_s``) while the thrust presses the arm on.
Set-point changes are quintic ramps.  The controllers' perching mode (how the cascade hands
the position over to the wall) is in :mod:`mjctl.controllers.cascade`.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from functools import cached_property

import mujoco
import numpy as np
from dm_control.rl import control
from dm_control.utils import rewards

from mjctl import assets, frames, metrics
from mjctl.aero.rotor import RotorGeometry, rotor_induced_drag, surface_effect
from mjctl.config import ConfigError, check_rates
from mjctl.scenario_task import ScenarioTask
from mjctl.scenario_task import make_environment as make_scenario_environment

SCENE = ("scenes", "perch_wall.xml")
VEHICLE_PARAMS = ("quadrotor", "params.toml")

STATUS_RUNNING = "running"
STATUS_COMPLETED = "completed"  # time limit reached with the arm tip on the wall
STATUS_TIME_LIMIT = "time_limit"  # time limit reached without being perched
STATUS_CRASHED = "crashed"  # airframe (not the arm tip) touched the wall or the floor
STATUS_DIVERGED = "diverged"  # non-finite or runaway state, or MuJoCo reset an unstable step

ERROR_CHANNELS = ("x", "y", "z", "roll", "pitch", "yaw")

# In the perching phase the x set point creeps up to this far past the touch point, so that a
# law without integral action still reaches the wall against P4's disturbance offsets.
PRESS_DEPTH_M = 0.05
PITCH_RAMP_95 = 4.7439  # (1 + x) exp(-x) = 0.05: a critically damped step is 95 % done at x


@dataclass(frozen=True)
class WallConfig:
    """The perching surface."""

    distance_m: float = 1.5  # horizontal distance from the start point to the wall face at perch altitude
    inclination_deg: float = 90.0  # face angle from the floor on the approach side; 90 vertical, < 90 leans away
    friction: float = 1.0  # sliding friction of the wall (the arm tip is rubber, 1.0)


@dataclass(frozen=True)
class PerchConfig:
    """Phase timing and set points."""

    altitude_m: float = 1.0
    angle_deg: float = 25.0  # desired perching pitch (positive = nose down, thrust toward the wall)
    gap_m: float = 0.02  # arm-tip clearance to the wall at the end of the approach
    staging_end_s: float = 4.0
    approach_end_s: float = 8.0
    duration_s: float = 14.0
    pitch_ramp_s: float = 2.0
    climb_ramp_s: float = 2.5  # set-point changes are C2 quintic ramps, not steps
    touch_speed_mps: float = 0.05  # creep speed toward the wall until the arm touches
    approach_ramp_s: float = 3.0


@dataclass(frozen=True)
class DisturbanceConfig:
    """P4's disturbances, in the acceleration units of P4 Eq. (3): m/s^2 and rad/s^2.

    d_j(t) = a_j sin(w_j t + phase_j) + offset_j with random phase and offset per trial; the
    translational ones act as world forces m_true * d, the rotational ones as body torques
    J_true * d.  Case II adds white Gaussian noise (std ``noise_std``, held one control period)
    and inertia uncertainty J_true = J (1 + u), u ~ U(-r, r) per axis.
    """

    enabled: bool = True
    translational_amp: float = 0.5
    rotational_amp: float = 5.0
    translational_offset: float = 0.1  # bound of the uniform constant offset
    rotational_offset: float = 0.5
    frequencies: tuple = (0.5, 0.6, 0.4, 1.0, 1.2, 0.8)  # rad/s for x, y, z, roll, pitch, yaw
    noise_std: float = 0.0
    inertia_uncertainty: float = 0.0


@dataclass(frozen=True)
class SensorConfig:
    """Observation noise (the truth is never noisy): white Gaussian, per control sample."""

    position_std_m: float = 0.0
    velocity_std_mps: float = 0.0
    attitude_std_rad: float = 0.0
    rate_std_radps: float = 0.0


@dataclass(frozen=True)
class AeroConfig:
    drag: bool = True
    surface_effect: bool = True


@dataclass(frozen=True)
class SimConfig:
    # 500 Hz, the Crazyflie firmware's attitude rate.  P4's experiment samples at 100 Hz, but its
    # simulation rate is lost; at 100 Hz the finite-time laws' sampled limit cycle on this
    # vehicle's motor lag reaches tenths of a radian (README, "Control rate").
    control_dt_s: float = 0.002
    physics_dt_s: float = 0.001
    # Force models (rotor drag, ground/wall effect, disturbances) are evaluated at this rate and
    # held over the physics steps in between.  Default: the control period, 500 Hz (RotorPy runs
    # its aerodynamics at the controller rate too).  Every signal they depend on moves on time
    # scales of >= 10 ms here (motor lag 12.5 ms, disturbance periods >= 5 s); `--set
    # sim.force_dt_s=0.001` evaluates them every physics step (README, "Speed" measures both).
    force_dt_s: float = 0.002


@dataclass(frozen=True)
class PerchTaskConfig:
    """Everything a perching episode depends on; ``--set section.key=value`` overrides it."""

    wall: WallConfig = field(default_factory=WallConfig)
    perch: PerchConfig = field(default_factory=PerchConfig)
    disturbance: DisturbanceConfig = field(default_factory=DisturbanceConfig)
    sensor: SensorConfig = field(default_factory=SensorConfig)
    aero: AeroConfig = field(default_factory=AeroConfig)
    sim: SimConfig = field(default_factory=SimConfig)

    def validate(self) -> None:
        if not 30.0 <= self.wall.inclination_deg <= 90.0:
            raise ConfigError(f"wall.inclination_deg={self.wall.inclination_deg}: expected 30..90 (90 = vertical)")
        if not 0.0 <= self.perch.angle_deg <= 90.0:
            raise ConfigError(f"perch.angle_deg={self.perch.angle_deg}: expected 0..90")
        if self.wall.distance_m < 0.5:
            raise ConfigError(f"wall.distance_m={self.wall.distance_m}: expected >= 0.5 m")
        p = self.perch
        if not 0 < p.staging_end_s < p.approach_end_s < p.duration_s:
            raise ConfigError("perch: expected 0 < staging_end_s < approach_end_s < duration_s")
        check_rates(self.sim.control_dt_s, self.sim.physics_dt_s, self.sim.force_dt_s)


def default_case1() -> PerchTaskConfig:
    """P4 Case I: bounded time-varying disturbances, exact sensing, nominal inertia."""
    return PerchTaskConfig()


def default_case2() -> PerchTaskConfig:
    """P4 Case II: Case I plus Gaussian noise on the disturbances, sensor noise, inertia +-20 %."""
    return PerchTaskConfig(
        disturbance=DisturbanceConfig(noise_std=0.01, inertia_uncertainty=0.2),
        sensor=SensorConfig(position_std_m=0.002, velocity_std_mps=0.01, attitude_std_rad=0.003,
                            rate_std_radps=0.02),
    )


def load_vehicle_params() -> dict:
    """The quadrotor's params.toml (nominal values a controller may know)."""
    with open(assets.path(*VEHICLE_PARAMS), "rb") as f:
        return tomllib.load(f)


def quintic_ramp(t: float, duration: float) -> tuple[float, float, float]:
    """0 -> 1 over ``duration`` s with zero slope and curvature at both ends (C2), and its
    first and second time derivatives (1/s, 1/s^2)."""
    s = min(max(float(t) / duration, 0.0), 1.0)
    inside = 0.0 < float(t) < duration
    value = s**3 * (10.0 - 15.0 * s + 6.0 * s * s)
    rate = 30.0 * s * s * (1.0 - s) ** 2 / duration if inside else 0.0
    acc = 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s) / duration**2 if inside else 0.0
    return value, rate, acc


class PerchScenario:
    """Batch-first perching scenario for one config (see the module docstring)."""

    error_channels = ERROR_CHANNELS
    command_channel = "cmd/rotor_thrust"
    ok_statuses = (STATUS_COMPLETED,)  # a study counts every other status as failed
    metric_statuses = (STATUS_COMPLETED, STATUS_TIME_LIMIT)  # ran the whole episode: its metrics count
    table_channels = ERROR_CHANNELS
    table_metrics = metrics.METRICS

    def __init__(self, cfg: PerchTaskConfig):
        cfg.validate()
        self.cfg = cfg
        self.params = load_vehicle_params()
        r = self.params["rotors"]
        self.rotors = RotorGeometry(
            positions_body=np.asarray(r["positions_m"], float),
            radius=float(r["radius_m"]),
            kf=float(r["kf_n_per_rads2"]),
            drag_xy=float(self.params["drag"]["k_xy"]),
            drag_z=float(self.params["drag"]["k_z"]),
        )
        self.tip_body = np.asarray(self.params["arm"]["tip_body_m"], float)
        self.tip_half_size = np.asarray(self.params["arm"]["tip_half_size_m"], float)
        self.n_sub = int(round(cfg.sim.control_dt_s / cfg.sim.physics_dt_s))
        self.force_every = int(round(cfg.sim.force_dt_s / cfg.sim.physics_dt_s))  # physics steps per force update
        self.n_control = int(round(cfg.perch.duration_s / cfg.sim.control_dt_s))
        dist = cfg.disturbance
        self._dist_amp = np.repeat([dist.translational_amp, dist.rotational_amp], 3)
        self._dist_w = np.asarray(dist.frequencies, float)
        inc = np.deg2rad(cfg.wall.inclination_deg)
        self.wall_normal = np.array([-np.sin(inc), 0.0, np.cos(inc)])  # toward the vehicle
        self.wall_point = np.array([cfg.wall.distance_m, 0.0, cfg.perch.altitude_m])
        self._plane_points = np.stack([np.zeros(3), self.wall_point])  # floor, wall
        self._plane_normals = np.stack([np.array([0.0, 0.0, 1.0]), self.wall_normal])
        self.x_approach = float(self.perch_x(0.0, clearance=cfg.perch.gap_m))
        self.x_touch = float(self.perch_x(0.0, clearance=-PRESS_DEPTH_M))
        self.x_perch = float(self.perch_x(np.deg2rad(cfg.perch.angle_deg)))

    # ---------------------------------------------------------------- the model
    @cached_property
    def asset_hashes(self) -> dict[str, str]:
        """SHA-256 of the scene, the vehicle model and its params.toml (for trajectory files)."""
        return assets.hashes(assets.scene_files(*SCENE) + [assets.path(*VEHICLE_PARAMS)])

    @cached_property
    def spec_xml(self) -> str:
        """The compiled scene's MJCF (wall placed and tilted), for trajectory files."""
        spec, _ = self._build()
        return spec.to_xml()

    def _build(self) -> tuple[mujoco.MjSpec, mujoco.MjModel]:
        spec = mujoco.MjSpec.from_file(str(assets.path(*SCENE)))
        spec.option.timestep = self.cfg.sim.physics_dt_s
        wall = spec.geom("wall")
        half_thickness = wall.size[0]
        rho = np.pi / 2 - np.deg2rad(self.cfg.wall.inclination_deg)  # rotation about +y
        wall.pos = self.wall_point - half_thickness * self.wall_normal
        wall.quat = [np.cos(rho / 2), 0.0, np.sin(rho / 2), 0.0]
        wall.friction[0] = self.cfg.wall.friction
        return spec, spec.compile()

    def build_model(self) -> mujoco.MjModel:
        """Compile the scene for this config (wall distance and inclination via MjSpec)."""
        _, model = self._build()
        self.body_id = model.body("quadrotor").id
        self.inertia_nominal_model = model.body_inertia[self.body_id].copy()
        self.mass_true = float(model.body_subtreemass[self.body_id])
        s = {name: (model.sensor(name).adr[0], model.sensor(name).dim[0])
             for name in ("tip_wall", "body_wall", "legs_wall", "body_floor", "gyro", "accelerometer")}
        self.sensor_slices = {k: slice(a, a + d) for k, (a, d) in s.items()}
        return model

    def tip_support(self, pitch: np.ndarray) -> np.ndarray:
        """Extent (n,) m of the tip box along the wall normal at ``pitch`` (no roll, no yaw)."""
        c, s = np.cos(pitch), np.sin(pitch)
        n = self.wall_normal
        # body axes x = (c, 0, -s), z = (s, 0, c) in the world at this pitch
        h = self.tip_half_size
        return h[0] * np.abs(c * n[0] - s * n[2]) + h[1] * abs(n[1]) + h[2] * np.abs(s * n[0] + c * n[2])

    # ---------------------------------------------------------------- per-trial draws
    def sample(self, seeds: np.ndarray) -> dict[str, np.ndarray]:
        """Per-trial random draws, each from its own stream of that trial's seed.

        Streams (SeedSequence(seed).spawn): 0 disturbance phases/offsets, 1 disturbance noise,
        2 sensor noise, 3 model perturbation; adding a source never shifts another.  The dict
        also carries the run's mission state (``touch_time``), so it is per run, not shared.
        """
        cfg = self.cfg
        seeds = np.asarray(seeds, dtype=np.int64)
        n = seeds.shape[0]
        phase = np.zeros((n, 6))
        offset = np.zeros((n, 6))
        noise = np.zeros((n, self.n_control + 1, 6))
        sensor = np.zeros((n, self.n_control + 1, 12))
        inertia_scale = np.ones((n, 3))
        sens = cfg.sensor
        sensor_std = np.repeat([sens.position_std_m, sens.velocity_std_mps, sens.attitude_std_rad,
                                sens.rate_std_radps], 3)
        dist = cfg.disturbance
        offset_bound = np.repeat([dist.translational_offset, dist.rotational_offset], 3)
        for i, seed in enumerate(seeds):
            streams = [np.random.default_rng(s) for s in np.random.SeedSequence(int(seed)).spawn(4)]
            phase[i] = streams[0].uniform(0.0, 2 * np.pi, 6)
            offset[i] = streams[0].uniform(-1.0, 1.0, 6) * offset_bound
            noise[i] = streams[1].standard_normal((self.n_control + 1, 6)) * dist.noise_std
            sensor[i] = streams[2].standard_normal((self.n_control + 1, 12)) * sensor_std
            inertia_scale[i] = 1.0 + streams[3].uniform(-1.0, 1.0, 3) * dist.inertia_uncertainty
        return {"seed": seeds, "phase": phase, "offset": offset, "noise": noise, "sensor": sensor,
                "inertia_true": inertia_scale * self.inertia_nominal_model[None, :],
                "touch_time": np.full(n, np.nan), "touch_tip_z": np.full(n, cfg.perch.altitude_m + self.tip_body[2])}

    def perturb_batch(self, batch, draws: dict[str, np.ndarray]) -> None:
        """Each trial's true inertia (Case II: +-20 %) on its simulation in ``batch``."""
        batch.expand("body_inertia")[:, self.body_id] = draws["inertia_true"]

    def perturb_physics(self, model, draws: dict[str, np.ndarray]) -> None:
        """The one-trial form of :meth:`perturb_batch` on a dm-control physics' model."""
        model.body_inertia[self.body_id] = draws["inertia_true"][0]

    def initial_state(self, draws: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        """(qpos, qvel) of each trial at t = 0: on the floor, at rest."""
        n = draws["seed"].shape[0]
        return self.initial_qpos(n), np.zeros((n, 6))

    def hold_command(self, n: int) -> np.ndarray:
        """Hover thrust on every rotor (n, 4) N: what ``mjctl bench``'s bare physics runs with."""
        return np.full((n, 4), self.mass_true * 9.81 / 4)

    def actuate(self, cmd: np.ndarray, draws: dict[str, np.ndarray]) -> np.ndarray:
        """The rotor thrust commands (n, 4) N go to the MuJoCo motor actuators as they are."""
        return cmd

    def recorded_truth(self, draws: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        """Nothing live: every truth channel derives from the recorded state (derived_channels)."""
        return {}

    def outcome(self, draws: dict[str, np.ndarray], i: int) -> dict:
        """Trial i's summary for its trajectory file: when the arm first touched the wall."""
        touch = float(draws["touch_time"][i])
        return {"touch_time_s": touch if np.isfinite(touch) else None}

    def trial_metrics(self, time: np.ndarray, errors: dict[str, np.ndarray], outcome: dict) -> dict:
        """P4's indices (IAE, ISE, ITAE, MSE, RMSE) of each error channel over the whole trial."""
        return {ch: metrics.tracking_metrics(time, errors[ch]) for ch in self.error_channels}

    def reward(self, state: dict[str, np.ndarray], ref: dict[str, np.ndarray], draws) -> np.ndarray:
        """dm-control reward (n,): 1 within 2 cm and 0.02 rad of the reference, fading over 0.5."""
        err = self.errors(state, ref)
        pos = rewards.tolerance(np.linalg.norm(err[:, :3], axis=1), bounds=(0.0, 0.02), margin=0.5)
        att = rewards.tolerance(np.linalg.norm(err[:, 3:], axis=1), bounds=(0.0, 0.02), margin=0.5)
        return pos * att

    def initial_qpos(self, n: int) -> np.ndarray:
        """Resting on the legs on the floor at the origin, level (P4: start on the ground)."""
        q = np.zeros((n, 7))
        q[:, 2] = 0.0319
        q[:, 3] = 1.0
        return q

    # ---------------------------------------------------------------- signals
    def phase_index(self, t: float) -> int:
        p = self.cfg.perch
        return 0 if t < p.staging_end_s else (1 if t < p.approach_end_s else 2)

    def reference(self, t: float, draws: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        """Task reference at time t, (n, k) arrays, with its first two time derivatives.

        Staging climbs to the perch altitude, approach flies to the stand-off, and perching
        first flies the arm tip onto the wall (x set PRESS_DEPTH_M past the touch point,
        level, creeping at ``touch_speed_mps``); from the first touch of each trial (``draws["touch_time"]``) the pitch goes to
        the perching angle and ``perching`` = 1 hands the translational loops over to the wall.
        Keys: position, velocity, acceleration (n, 3); yaw, pitch, pitch_rate, pitch_acc,
        perching (n, 1).
        """
        p = self.cfg.perch
        n = draws["touch_time"].shape[0]
        phase = self.phase_index(t)
        pos, vel, acc = np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3))
        z0 = self.initial_qpos(1)[0, 2]
        s, ds, dds = quintic_ramp(t, p.climb_ramp_s)
        pos[:, 2], vel[:, 2], acc[:, 2] = z0 + (p.altitude_m - z0) * s, (p.altitude_m - z0) * ds, (p.altitude_m - z0) * dds
        if phase >= 1:
            s, ds, dds = quintic_ramp(t - p.staging_end_s, p.approach_ramp_s)
            pos[:, 0], vel[:, 0], acc[:, 0] = self.x_approach * s, self.x_approach * ds, self.x_approach * dds
        touched = np.isfinite(draws["touch_time"])
        if phase == 2:
            # creep toward the wall at touch_speed until the tip touches (a slow, soft touch),
            # and keep the set point past the wall so the fading x loop presses the arm on
            creep = self.x_approach + p.touch_speed_mps * (t - p.approach_end_s)
            moving = ~touched & (creep < self.x_touch)
            pos[:, 0] = np.where(touched, self.x_touch, np.minimum(creep, self.x_touch))
            vel[:, 0] = np.where(moving, p.touch_speed_mps, 0.0)
            acc[:, 0] = 0.0
        # first-order approach to the perching angle (time constant pitch_ramp_s / 3): it tilts
        # the thrust toward the wall at once, so the arm is pressed on from the first touch
        # a critically damped second-order approach from level to the perching angle (95 % in
        # pitch_ramp_s): it starts at zero rate, since a fast start would rotate the body about
        # its CoM, lifting the tip off, instead of about the tip
        w = PITCH_RAMP_95 / p.pitch_ramp_s
        x = w * np.where(touched, t - draws["touch_time"], 0.0)
        decay = np.exp(-x)
        span = np.where(touched, np.deg2rad(p.angle_deg), 0.0)
        pitch = span * (1.0 - (1.0 + x) * decay)
        pitch_rate = span * w * x * decay
        # while pivoting about the tip the CoM rises with the pitch; z follows that height
        z_perch, dz_dpitch = self.perch_height(pitch, draws["touch_tip_z"])
        pos[:, 2] = np.where(touched, z_perch, pos[:, 2])
        vel[:, 2] = np.where(touched, dz_dpitch * pitch_rate, vel[:, 2])
        acc[:, 2] = np.where(touched, 0.0, acc[:, 2])
        return {"position": pos, "velocity": vel, "acceleration": acc, "yaw": np.zeros((n, 1)),
                "pitch": pitch[:, None], "pitch_rate": pitch_rate[:, None],
                "pitch_acc": (span * w * w * (1.0 - x) * decay)[:, None],
                "perching": touched[:, None].astype(float)}

    def perch_height(self, pitch: np.ndarray, tip_z: np.ndarray | float | None = None) -> tuple[np.ndarray, np.ndarray]:
        """CoM height (n,) m, and its derivative in pitch, of a vehicle pivoting about its arm
        tip held at height ``tip_z`` (default: where the level approach puts it)."""
        x_t, z_t = self.tip_body[0], self.tip_body[2]
        if tip_z is None:
            tip_z = self.cfg.perch.altitude_m + z_t
        return tip_z - (z_t * np.cos(pitch) - x_t * np.sin(pitch)), x_t * np.cos(pitch) + z_t * np.sin(pitch)

    def perch_x(self, pitch: np.ndarray | float, tip_z: np.ndarray | float | None = None,
                clearance: float = 0.0) -> np.ndarray:
        """CoM x (n,) m at which the arm tip box, its centre at height ``tip_z`` (default: where
        the level approach puts it), is ``clearance`` from the wall plane at ``pitch``."""
        pitch = np.asarray(pitch, float)
        if tip_z is None:
            tip_z = self.cfg.perch.altitude_m + self.tip_body[2]
        n, w = self.wall_normal, self.wall_point
        tip_dx = self.tip_body[0] * np.cos(pitch) + self.tip_body[2] * np.sin(pitch)  # tip centre - CoM, world x
        # n . (tip centre - w) = support + clearance, tip centre = (x + tip_dx, 0, tip_z)
        return (self.tip_support(pitch) + clearance + n @ w - n[2] * tip_z - n[0] * tip_dx) / n[0]

    def update_mission(self, t: float, state: dict[str, np.ndarray], contact: dict[str, np.ndarray],
                       draws: dict[str, np.ndarray]) -> None:
        """Latch each trial's first arm-tip contact in the perching phase: time and tip height."""
        if self.phase_index(t) == 2:
            new = ~np.isfinite(draws["touch_time"]) & contact["arm_contact"][:, 0]
            if np.any(new):
                draws["touch_time"][new] = t
                rot = state["rotmat"][new]
                tip = state["pos"][new] + frames.rotate(rot, np.broadcast_to(self.tip_body, rot.shape[:2]))
                draws["touch_tip_z"][new] = tip[:, 2]

    def disturbance(self, t: np.ndarray, k: int | np.ndarray, draws: dict[str, np.ndarray],
                    trials: slice | np.ndarray = slice(None)) -> np.ndarray:
        """P4 disturbance accelerations (n, 6): m/s^2 (x, y, z world), rad/s^2 (body axes), at
        times ``t`` (n,) s in control period ``k``, for ``trials`` (default: all, in order; or
        an index per row, with ``k`` an index per row too)."""
        dist = self.cfg.disturbance
        if not dist.enabled:
            return np.zeros((np.asarray(t).reshape(-1).shape[0], 6))
        t = np.asarray(t, float).reshape(-1, 1)
        return self._dist_amp * np.sin(self._dist_w * t + draws["phase"][trials]) + draws["offset"][trials] \
            + draws["noise"][trials, k]

    # what the tracking errors depend on: recorded at every control sample for the metrics
    metric_keys = ("qpos", "ref/position", "ref/pitch", "ref/yaw", "ref/perching")

    def metric_errors(self, samples: dict[str, np.ndarray]) -> np.ndarray:
        """Errors (m, 6) of m rows of ``metric_keys`` samples."""
        q = samples["qpos"]
        state = self.state_views(q, np.zeros((q.shape[0], 6)), np.zeros((q.shape[0], 4)))
        ref = {key[4:]: v for key, v in samples.items() if key.startswith("ref/")}
        return self.errors(state, ref)

    def derived_channels(self, samples: dict[str, np.ndarray], k: np.ndarray, trial: np.ndarray,
                         draws: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        """Channels that are functions of the recorded ones, for m samples at once: ``samples``
        holds (m, ...) rows (qpos, qvel, act, sensordata), ``k`` and ``trial`` each row's
        control period and trial index.  The truth: the injected disturbance, the arm's contact
        flag and force, the tip gap (the errors come from :meth:`metric_errors`)."""
        state = self.state_views(samples["qpos"], samples["qvel"], samples["act"])
        contact = self.contact(samples["sensordata"])
        return {"truth/disturbance": self.disturbance(k * self.cfg.sim.control_dt_s, k, draws, trial),
                "truth/arm_contact": contact["arm_contact"][:, 0].astype(float),
                "truth/contact_force": contact["contact_force"],
                "truth/tip_gap": self.tip_gap(state)}

    def wrench(self, t: np.ndarray, k: int, state: dict[str, np.ndarray], draws: dict[str, np.ndarray]) -> np.ndarray:
        """World wrench (n, 6) on the airframe's CoM this physics step: aero + disturbances."""
        rot = state["rotmat"]
        thrust = state["act"]
        total = np.zeros((rot.shape[0], 6))
        if self.cfg.aero.drag:
            total += rotor_induced_drag(self.rotors, rot, state["vel"], thrust)
        if self.cfg.aero.surface_effect:
            total += surface_effect(self.rotors, state["pos"], rot, thrust, self._plane_points, self._plane_normals)
        d = self.disturbance(t, k, draws)
        total[:, :3] += self.mass_true * d[:, :3]
        total[:, 3:] += frames.rotate(rot, draws["inertia_true"] * d[:, 3:])
        return total

    def observe(self, k: int, state: dict[str, np.ndarray], draws: dict[str, np.ndarray],
                sensordata: np.ndarray) -> dict[str, np.ndarray]:
        """What the autopilot sees at control sample k: the true state plus sensor noise, and
        the arm tip's touch switch (the contact sensor's found flag)."""
        noise = draws["sensor"][:, k]
        # attitude noise as a body-frame rotation Rz Ry Rx(noise): R_obs = R R_noise
        return {
            "position": state["pos"] + noise[:, 0:3],
            "velocity": state["vel"] + noise[:, 3:6],
            "quat": frames.quat_mul(state["quat"], frames.euler_zyx_to_quat(noise[:, 6:9])),
            "angular_velocity": state["omega"] + noise[:, 9:12],
            "arm_contact": self.contact(sensordata)["arm_contact"].astype(float),
        }

    def errors(self, state: dict[str, np.ndarray], ref: dict[str, np.ndarray]) -> np.ndarray:
        """True tracking errors (n, 6): x, y, z (m) and roll, pitch, yaw (rad, body-axis
        rotation-vector error against the reference attitude (0, ref pitch, ref yaw)).

        While perched, x is measured from the perch point (the CoM position with the arm on
        the wall at the reference pitch, :meth:`perch_x`), not from the pressing set point past
        the wall.
        """
        n = state["pos"].shape[0]
        rpy_ref = np.concatenate([np.zeros((n, 1)), ref["pitch"], ref["yaw"]], axis=1)
        att = frames.attitude_error(state["rotmat"], frames.euler_zyx_to_rotmat(rpy_ref))
        target = ref["position"].copy()
        pitch = ref["pitch"][:, 0]
        tip_z = ref["position"][:, 2] + self.tip_body[2] * np.cos(pitch) - self.tip_body[0] * np.sin(pitch)
        target[:, 0] = np.where(ref["perching"][:, 0] > 0.5, self.perch_x(pitch, tip_z), target[:, 0])
        return np.concatenate([state["pos"] - target, att], axis=1)

    def tip_gap(self, state: dict[str, np.ndarray]) -> np.ndarray:
        """Distance (n,) m from the arm tip box to the wall plane (< 0: penetrating).

        Geometric truth, independent of MuJoCo's contact list (which flickers at the 0.1 mm
        scale of soft-contact penetration): the box's support function along the wall normal,
        n.(p + R c - w) - sum_j |(R^T n)_j| h_j, which is the minimum over its eight corners.
        """
        rot = state["rotmat"]
        normal_body = frames.rotate_t(rot, np.broadcast_to(self.wall_normal, state["pos"].shape))
        centre = ((state["pos"] - self.wall_point) * self.wall_normal + normal_body * self.tip_body).sum(axis=1)
        return centre - (np.abs(normal_body) * self.tip_half_size).sum(axis=1)

    def contact(self, sensordata: np.ndarray) -> dict[str, np.ndarray]:
        """True contact channels from the scene's contact sensors."""
        tip = sensordata[:, self.sensor_slices["tip_wall"]]
        return {
            "arm_contact": tip[:, 0:1] > 0.5,
            "contact_force": tip[:, 1:4].copy(),  # contact frame: normal, tangent1, tangent2 (N)
            "body_wall": (sensordata[:, self.sensor_slices["body_wall"]] > 0.5)
            | (sensordata[:, self.sensor_slices["legs_wall"]] > 0.5),
            "body_floor": sensordata[:, self.sensor_slices["body_floor"]] > 0.5,
        }

    def status(self, t: float, state: dict[str, np.ndarray], time_now: np.ndarray, contact: dict, draws: dict,
               last: bool) -> np.ndarray:
        """Per-trial status after a control period (object array of STATUS_* strings)."""
        n = state["pos"].shape[0]
        out = np.full(n, STATUS_RUNNING, dtype=object)
        finite = np.isfinite(state["qpos"]).all(axis=1) & np.isfinite(state["qvel"]).all(axis=1)
        runaway = (np.abs(state["pos"]) > 50.0).any(axis=1) | (np.abs(state["omega"]) > 200.0).any(axis=1)
        # MuJoCo resets an unstable simulation to its initial state: its clock jumps back
        reset = np.abs(time_now - t) > 0.5 * self.cfg.sim.physics_dt_s
        crashed = contact["body_wall"][:, 0] | contact["body_floor"][:, 0]
        if last:
            out[:] = np.where(contact["arm_contact"][:, 0], STATUS_COMPLETED, STATUS_TIME_LIMIT)
        out[crashed] = STATUS_CRASHED
        out[~finite | runaway | reset] = STATUS_DIVERGED
        return out

    @staticmethod
    def state_views(qpos: np.ndarray, qvel: np.ndarray, act: np.ndarray) -> dict[str, np.ndarray]:
        """Named views of the free-joint state (n, ...): world pos/vel, quat, body rates, and
        the body-to-world ``rotmat`` (n, 3, 3) derived from quat; after the state moves,
        :meth:`refresh_state` brings ``rotmat`` up to date (computed once, used by all)."""
        state = {"qpos": qpos, "qvel": qvel, "pos": qpos[:, 0:3], "quat": qpos[:, 3:7],
                 "vel": qvel[:, 0:3], "omega": qvel[:, 3:6], "act": act[:, 0:4]}
        PerchScenario.refresh_state(state)
        return state

    @staticmethod
    def refresh_state(state: dict[str, np.ndarray]) -> None:
        """Recompute the derived entries of ``state`` (``rotmat``) after its views moved."""
        state["rotmat"] = frames.quat_to_rotmat(state["quat"])



PerchTask = ScenarioTask  # the dm-control task over PerchScenario (mjctl.scenario_task)


def make_environment(cfg: PerchTaskConfig, seed: int = 0) -> control.Environment:
    """A dm-control Environment for ``cfg`` (FlightPhysics, plain mj_step stepping)."""
    return make_scenario_environment(PerchScenario(cfg), seed=seed)


# P4 Tables 1 and 2 (Case II comparison, 100 Monte Carlo trials), as printed.
PAPER_METRICS_P4: dict[str, dict[str, tuple[float, float, float, float, float]]] = {
    # controller: channel: (IAE, ISE, ITAE, MSE, RMSE)
    "socc": {"x": (1.802, 0.163, 1.153, 0.097, 0.193), "y": (1.583, 0.291, 0.985, 0.098, 0.140),
             "z": (2.316, 1.928, 0.891, 0.019, 0.297), "roll": (1.217, 0.110, 1.912, 0.064, 0.233),
             "pitch": (1.365, 0.201, 1.927, 0.092, 0.317), "yaw": (1.113, 0.304, 1.925, 0.091, 0.443)},
    "stsmc": {"x": (0.209, 0.120, 1.711, 0.011, 0.093), "y": (0.516, 0.512, 0.672, 0.013, 0.130),
              "z": (0.991, 0.981, 0.981, 0.073, 0.519), "roll": (0.291, 0.090, 1.761, 0.011, 0.104),
              "pitch": (0.293, 0.092, 1.982, 0.008, 0.088), "yaw": (0.391, 0.131, 0.931, 0.009, 0.097)},
    "tsmc": {"x": (0.418, 0.104, 1.095, 0.019, 0.093), "y": (0.564, 0.542, 0.451, 0.013, 0.131),
             "z": (1.714, 1.136, 1.052, 0.193, 0.528), "roll": (0.311, 0.092, 1.602, 0.010, 0.092),
             "pitch": (0.493, 0.091, 1.495, 0.008, 0.085), "yaw": (0.695, 0.109, 0.927, 0.009, 0.082)},
    "apid": {"x": (0.901, 0.084, 2.112, 0.018, 0.123), "y": (0.886, 0.712, 0.985, 0.098, 0.140),
             "z": (1.244, 1.311, 0.891, 0.192, 0.264), "roll": (1.061, 0.081, 1.392, 0.010, 0.023),
             "pitch": (0.913, 0.110, 1.991, 0.012, 0.076), "yaw": (0.811, 0.081, 1.211, 0.010, 0.074)},
    "asocc": {"x": (0.209, 0.037, 0.979, 0.011, 0.043), "y": (0.497, 0.177, 0.296, 0.009, 0.094),
              "z": (0.899, 0.647, 0.585, 0.032, 0.180), "roll": (0.232, 0.010, 0.991, 0.001, 0.023),
              "pitch": (0.211, 0.021, 1.461, 0.001, 0.033), "yaw": (0.320, 0.044, 0.319, 0.002, 0.047)},
}


def perch_acceptance(scenario: PerchScenario, arrays: dict[str, np.ndarray], status: str) -> dict:
    """The perching acceptance checks of one trial (the issue's criteria).

    Touched once and stayed (tip gap below 0.5 mm, soft-contact penetration scale, from the
    first touch to the end), final pitch error in degrees, tip displacement on the wall since
    the first touch in metres, and ``ok`` when completed, stayed, |pitch error| < 1 deg and
    slide < 1 cm.
    """
    touching = arrays["truth/tip_gap"] < 5e-4
    if not touching.any():
        return {"touched": False, "stayed": False, "pitch_error_deg": float("nan"), "slide_m": float("nan"), "ok": False}
    first = int(np.argmax(touching))
    rot = frames.quat_to_rotmat(arrays["qpos"][:, 3:7])
    tip = arrays["qpos"][:, :3] + frames.rotate(rot, np.broadcast_to(scenario.tip_body, rot.shape[:2]))
    out = {"touched": True, "first_touch_s": float(arrays["time"][first]), "stayed": bool(touching[first:].all()),
           "pitch_error_deg": float(np.rad2deg(arrays["err/pitch"][-1])),
           "slide_m": float(np.linalg.norm(tip[first:] - tip[first], axis=1).max())}
    out["ok"] = (status == STATUS_COMPLETED and out["stayed"] and abs(out["pitch_error_deg"]) < 1.0
                 and out["slide_m"] < 0.01)
    return out
