"""P0 carrier landing: the A-4 flies the desired slope path (DSP) to the moving carrier's
desired touchdown point (DTP) through airwake, a steady wind and gusts; its hook catches a wire.

Batch-first like the perching scenario (:mod:`tasks.perch`): the same methods serve the
dm-control task (n = 1, :mod:`mjctl.scenario_task`) and the lock-step batch runner.

Geometry (world = the ship's frame at t = 0, z up; ``mjctl.arresting_gear.CarrierGeometry``):
the ship sails along +x at ``ship.speed_mps`` on its slide joint; the landing axis is
``ship.deck_angle_deg`` to port; the DSP is the line through the DTP along the axis rising
aft at ``approach.glide_slope_deg``, fixed to the ship, so it drifts sideways at
V_ship sin(deck angle) (1.56 m/s at P0's 10 m/s and 9 deg), as P0 describes.  The guided point
is the hook's position at the trim attitude (CoM + R_trim r_hook): the hook reaches the DTP
when the guided point does and the attitude is the trim one.

Errors (``err/...``): ``longitudinal`` = height of the guided point above the DSP (m),
``lateral`` = its cross-track distance, right of the axis positive (m), ``V`` airspeed (m/s),
``alpha`` and ``beta`` (rad) against the trim.  Observations are exact (P0 has no sensor model):
airspeed, alpha, beta, gamma, chi, mu air-relative (air data), body rates, and the guided
point's height above the deck plane and cross-track distance.

Wind (world, at the CoM, every force step): P0's composite of the MIL-F-8785C carrier airwake
(mjctl.wind.CarrierAirwake: free-air turbulence, steady wake, ship-pitch term off as in P0's
Assumption 3, random wake; wind over deck = the ship's speed along the axis + the headwind),
a steady ``wind.headwind_mps`` along the landing axis and 1-cos gusts of ``wind.gust_peak_mps``
(u tailwind, v from the left pushing right, w down: the directions that push the aircraft off
the path toward the deck; P0 gives only the 4 m/s magnitude) starting at ``wind.gust_start_s``.

Actuation: the controller's flap, elevator, aileron, rudder (rad) and throttle (0..1) go
through P0 Table A2's servos (mjctl.actuators) and an engine lag to the force models: aero
(mjctl.aero.fixedwing, wind-relative), thrust along body x, and the arresting gear on the hook;
all one world wrench at the CoM.  After touchdown the approach is over (P0's runs end there):
flaps up, elevator at trim, idle, the autopilot keeping the wings level (``actuate``).

Statuses: arrested (a wire caught and the aircraft stopped on deck), bolter (touched down, hook
past the last wire), crashed (airframe on the ship, the hook at deck height short of the ramp,
or in the sea; the cause is in the outcome), diverged, time_limit (no landing by the end),
completed (Experiment 1: flew the whole time).
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from functools import cached_property

import mujoco
import numpy as np
from dm_control.rl import control
from dm_control.utils import rewards
from dm_env import specs

from mjctl import assets, frames
from mjctl.actuators import P0_ENGINE_DEN, P0_ENGINE_NUM, ServoBank, TransferFunction, p0_servos
from mjctl.aero.fixedwing import FixedWingCoefficients, aero_wrench, at_body_com, trim_glide
from mjctl.arresting_gear import ArrestingGear, CarrierGeometry
from mjctl.config import ConfigError, check_rates
from mjctl.scenario_task import make_environment as make_scenario_environment
from mjctl.wind import CarrierAirwake, OneMinusCosineGust, SteadyWind, SumOfFields
from mjctl.wind.base import horizontal_axes

SCENE = ("scenes", "carrier_landing.xml")
VEHICLE_PARAMS = ("a4", "params.toml")

STATUS_RUNNING = "running"
STATUS_ARRESTED = "arrested"
STATUS_BOLTER = "bolter"
STATUS_CRASHED = "crashed"
STATUS_DIVERGED = "diverged"
STATUS_TIME_LIMIT = "time_limit"
STATUS_COMPLETED = "completed"

ERROR_CHANNELS = ("longitudinal", "lateral", "V", "alpha", "beta")
TABLE_CHANNELS = ("longitudinal", "lateral")
TABLE_METRICS = ("ME", "IAE", "ITAE", "PE")
# P0's predefined times of the h and y guidance loops (Sec. 5.1): ME is the largest error after them
ME_AFTER_S = {"longitudinal": 10.0, "lateral": 12.0}
# Experiment 1: each state's initial error over [-3, 3] step 1 (m, m, m/s, deg, deg), one at a time
SWEEP_VALUES = (-3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0)
SWEEP = tuple((ch, v) for ch in ERROR_CHANNELS for v in SWEEP_VALUES)
# converged: |e| stays within 5 % of its start, or within these (m, m, m/s, rad, rad), whichever is larger
CONVERGED_FLOOR = {"longitudinal": 0.05, "lateral": 0.05, "V": 0.05, "alpha": np.deg2rad(0.05),
                   "beta": np.deg2rad(0.05)}
WHEELS = ("nose_deck", "left_deck", "right_deck")
STRUTS = ("nose_strut", "left_strut", "right_strut")
# main-wheel side force: MuJoCo's friction on the sphere wheels is isotropic and low (0.05, so
# that they roll), a tyre resists sliding sideways: F = -mu N tanh(v_lat / v_slip) along the
# axle, N the strut's force; the nose wheel castors (no side force) [R: a saturating
# brush-tyre-like law, mu of a dry deck]
TYRE_MU = 0.7
TYRE_SLIP_MPS = 0.2
SEA_CLEARANCE_M = 3.0  # CoM this low over the sea: in the water
STOPPED_MPS = 0.5  # an engaged aircraft this slow along the deck is arrested

# P0 Tables 1 (longitudinal) and 2 (lateral), as printed: (ME m, IAE m s, ITAE m s^2, PE m)
PAPER_TABLES_P0 = {
    "ftc": {"longitudinal": (1.00, 7.41, 115.78, 7.14), "lateral": (1.14, 10.29, 138.28, 0.67)},
    "ptc": {"longitudinal": (0.96, 5.98, 92.36, 5.44), "lateral": (1.32, 9.13, 135.07, 0.58)},
    "ptc_dob": {"longitudinal": (0.57, 3.57, 48.15, 2.60), "lateral": (0.83, 6.52, 77.83, 0.29)},
    "ptc_dobp": {"longitudinal": (0.18, 1.84, 14.64, 1.13), "lateral": (0.69, 5.50, 62.90, 0.27)},
}


@dataclass(frozen=True)
class ShipConfig:
    speed_mps: float = 10.0  # P0 Table A1, V_c
    deck_angle_deg: float = 9.0  # landing axis to port of the ship's heading [R: Nimitz-class]


@dataclass(frozen=True)
class ApproachConfig:
    """The approach and its initial errors (P0 Table A1 and Sec. 5)."""

    airspeed_mps: float = 68.0  # P0 Table A1, V_0
    glide_slope_deg: float = 3.5  # the DSP's angle relative to the deck (P0: COA about -3.5 deg)
    flap_deg: float = 15.0  # the trim flap, the middle of the DLC range (P0 Table A2: -15..25 deg)
    # the nominal approach (no wind) reaches the DTP this long after the start.  P0 starts 2056 m
    # out and runs 30 s, which no approach at 68 m/s against a 10 m/s ship closes (35 s at least):
    # we start where the touchdown falls inside the run, and say so
    time_to_touchdown_s: float = 28.0
    height_error_m: float = 1.0  # P0 Experiment 2: initial altitude and lateral errors 1 m
    lateral_error_m: float = 1.0  # right of the axis positive
    airspeed_error_mps: float = 0.0
    alpha_error_deg: float = 0.0
    beta_error_deg: float = 0.0
    sweep: bool = False  # Experiment 1: trial seed s takes SWEEP[s % 35]'s error, the others zero
    duration_s: float = 34.0
    land: bool = True  # False: a free approach whose full length is success (Experiment 1)


@dataclass(frozen=True)
class WindConfig:
    enabled: bool = True
    airwake: bool = True
    headwind_mps: float = 10.0  # P0: steady wind along the longitudinal direction, 10 m/s (negative: tailwind)
    gust_peak_mps: tuple = (4.0, 4.0, 4.0)  # u (tailwind), v (to the right), w (down), approach axes
    gust_start_s: float = 15.0  # P0: "in about 15 s"
    gust_duration_s: float = 4.0  # [R] P0 does not give T_g


@dataclass(frozen=True)
class SimConfig:
    control_dt_s: float = 0.01  # 100 Hz autopilot [R: P0 does not give its rate]
    physics_dt_s: float = 0.001
    force_dt_s: float = 0.001  # aero, servos, engine, wind, arresting gear every physics step
    engine_lag_s: float = 0.4  # first-order throttle lag (REFERENCE 2.3: 0.3-0.5 s)
    p0_engine: bool = False  # P0 Eq. (85) as printed instead (its DC gain is 0.334: signs lost?)


@dataclass(frozen=True)
class CarrierTaskConfig:
    """Everything a carrier landing depends on; ``--set section.key=value`` overrides it."""

    ship: ShipConfig = field(default_factory=ShipConfig)
    approach: ApproachConfig = field(default_factory=ApproachConfig)
    wind: WindConfig = field(default_factory=WindConfig)
    sim: SimConfig = field(default_factory=SimConfig)

    def validate(self) -> None:
        a, s = self.approach, self.sim
        if not 0.0 <= self.ship.speed_mps <= 20.0:
            raise ConfigError(f"ship.speed_mps={self.ship.speed_mps}: expected 0..20 m/s")
        if not -20.0 <= self.ship.deck_angle_deg <= 20.0:
            raise ConfigError(f"ship.deck_angle_deg={self.ship.deck_angle_deg}: expected -20..20 deg")
        if not 40.0 <= a.airspeed_mps <= 100.0:
            raise ConfigError(f"approach.airspeed_mps={a.airspeed_mps}: expected 40..100 m/s (the A-4's approach)")
        if not 1.0 <= a.glide_slope_deg <= 6.0:
            raise ConfigError(f"approach.glide_slope_deg={a.glide_slope_deg}: expected 1..6 deg")
        if not 0.0 <= a.flap_deg <= 25.0:
            raise ConfigError(f"approach.flap_deg={a.flap_deg}: expected 0..25 deg (P0's flap limits)")
        if not (a.time_to_touchdown_s > 0 and a.duration_s > 0):
            raise ConfigError("approach.time_to_touchdown_s and approach.duration_s must be > 0 s")
        if len(self.wind.gust_peak_mps) != 3:
            raise ConfigError(f"wind.gust_peak_mps={self.wind.gust_peak_mps}: expected three values (u, v, w)")
        over_deck = self.ship.speed_mps * np.cos(np.deg2rad(self.ship.deck_angle_deg)) + self.wind.headwind_mps
        if self.wind.enabled and self.wind.airwake and over_deck <= 0:
            raise ConfigError(f"wind.headwind_mps={self.wind.headwind_mps}: the airwake needs wind over the deck "
                              f"(ship speed along the deck + headwind = {over_deck:.1f} m/s); expected > 0, or "
                              "wind.airwake=false")
        if self.wind.gust_duration_s <= 0:
            raise ConfigError(f"wind.gust_duration_s={self.wind.gust_duration_s}: expected > 0 s")
        check_rates(s.control_dt_s, s.physics_dt_s, s.force_dt_s)
        if s.engine_lag_s <= 0:
            raise ConfigError(f"sim.engine_lag_s={s.engine_lag_s}: expected > 0 s")


def default_experiment1() -> CarrierTaskConfig:
    """P0 Experiment 1: no disturbance, one state's initial error swept over [-3, 3], 30 s of
    free approach (started far enough out that the ship is never reached)."""
    return CarrierTaskConfig(
        approach=ApproachConfig(height_error_m=0.0, lateral_error_m=0.0, sweep=True, duration_s=30.0,
                                time_to_touchdown_s=60.0, land=False),
        wind=WindConfig(enabled=False))


def default_experiment2() -> CarrierTaskConfig:
    """P0 Experiment 2: airwake + 10 m/s headwind + 4 m/s gusts at 15 s; 1 m initial errors; to
    the deck."""
    return CarrierTaskConfig()


def load_vehicle_params() -> dict:
    with open(assets.path(*VEHICLE_PARAMS), "rb") as f:
        return tomllib.load(f)


class CarrierScenario:
    """Batch-first carrier landing for one config (see the module docstring)."""

    error_channels = ERROR_CHANNELS
    table_channels = TABLE_CHANNELS
    table_metrics = TABLE_METRICS
    command_channel = "cmd/surfaces_throttle"

    def __init__(self, cfg: CarrierTaskConfig):
        cfg.validate()
        self.cfg = cfg
        a4 = load_vehicle_params()
        self.coefficients = FixedWingCoefficients.from_dict(a4["aero"])
        self.mass = float(a4["vehicle"]["mass_kg"])
        self.thrust_max = float(a4["vehicle"]["thrust_max_n"])
        self.hook_body = np.asarray(a4["hook"]["position_body_m"], float)
        self.geometry = CarrierGeometry(deck_angle_deg=cfg.ship.deck_angle_deg)
        sim, ap = cfg.sim, cfg.approach
        self.n_sub = int(round(sim.control_dt_s / sim.physics_dt_s))
        self.force_every = int(round(sim.force_dt_s / sim.physics_dt_s))
        self.n_control = int(round(ap.duration_s / sim.control_dt_s))
        # success, and the statuses whose trials' metrics a study averages (they flew the approach)
        self.ok_statuses = (STATUS_ARRESTED,) if ap.land else (STATUS_COMPLETED,)
        self.metric_statuses = (STATUS_ARRESTED, STATUS_BOLTER) if ap.land else (STATUS_COMPLETED,)

        # the approach axes (world): along the landing axis, its right, and the path's lateral drift
        heading = np.deg2rad(cfg.ship.deck_angle_deg)
        self.axis, self.right = horizontal_axes(heading)
        self.ship_velocity = np.array([cfg.ship.speed_mps, 0.0, 0.0])
        self.path_drift = float(self.ship_velocity @ self.right)  # m/s, the DSP's rate to the right
        self.slope = np.tan(np.deg2rad(ap.glide_slope_deg))
        self.dtp = self.geometry.point(self.geometry.touchdown_m)  # ship frame
        # trim on the approach: air-relative speed V along the DSP, which closes on the deck at
        # c with (c + W)^2 + (c tan slope)^2 = V^2, W the wind over the deck along the axis
        v = ap.airspeed_mps
        headwind = cfg.wind.headwind_mps if cfg.wind.enabled else 0.0
        self.wind_over_deck = float(self.ship_velocity @ self.axis) + headwind
        w, s2 = self.wind_over_deck, 1.0 + self.slope**2
        self.closing_nominal = (-w + np.sqrt(w * w - s2 * (w * w - v * v))) / s2
        gamma_air = -np.arcsin(self.closing_nominal * self.slope / v)
        self.trim = trim_glide(self.coefficients, self.mass, v, gamma_air, np.deg2rad(ap.flap_deg), self.thrust_max)
        self.trim["gamma_air"] = float(gamma_air)
        # world: CoM -> guided point at the trim attitude (FLU: nose up is a negative pitch about +y)
        trim_rot = frames.euler_zyx_to_rotmat(np.array([[0.0, -self.trim["pitch"], heading]]))[0]
        self.guide_offset = trim_rot @ self.hook_body
        trim_cmd = [np.deg2rad(ap.flap_deg), self.trim["elevator"], 0.0, 0.0, self.trim["throttle"]]
        if sim.p0_engine:  # the command that holds the trim thrust through the engine's DC gain
            trim_cmd[4] = self.trim["throttle"] / TransferFunction(P0_ENGINE_NUM, P0_ENGINE_DEN, 1.0).dc_gain
        self.params = {**a4, "trim": {"command": trim_cmd, "alpha": self.trim["alpha"]}}

    # ---------------------------------------------------------------- the model
    @cached_property
    def asset_hashes(self) -> dict[str, str]:
        return assets.hashes(assets.scene_files(*SCENE) + [assets.path(*VEHICLE_PARAMS)])

    @cached_property
    def spec_xml(self) -> str:
        return self._spec().to_xml()

    def _spec(self) -> mujoco.MjSpec:
        spec = mujoco.MjSpec.from_file(str(assets.path(*SCENE)))
        spec.option.timestep = self.cfg.sim.physics_dt_s
        self.geometry.add_to_spec(spec)
        return spec

    def build_model(self) -> mujoco.MjModel:
        """The carrier scene with this config's landing area (deck angle) drawn on the ship."""
        model = self._spec().compile()
        self.body_id = model.body("a4").id
        root, ship = model.joint("root"), model.joint("ship_surge")
        self.q0, self.v0 = int(model.jnt_qposadr[root.id]), int(model.jnt_dofadr[root.id])
        self.ship_q, self.ship_v = int(model.jnt_qposadr[ship.id]), int(model.jnt_dofadr[ship.id])
        self.nq, self.nv = model.nq, model.nv
        self.sensor_index = {name: int(model.sensor(name).adr[0])
                             for name in (*WHEELS, "fuselage_ship", "wing_ship")}
        # the wrench is computed about the body origin (the aircraft's CG); MuJoCo applies
        # xfrc_applied at this body's own centre of mass, which the strut wheels' masses move off it
        self.body_com = model.body_ipos[self.body_id].copy()
        struts = [model.joint(name) for name in STRUTS]
        q, v = [int(model.jnt_qposadr[j.id]) for j in struts], [int(model.jnt_dofadr[j.id]) for j in struts]
        if q != list(range(q[0], q[0] + 3)) or v != list(range(v[0], v[0] + 3)):
            raise ValueError(f"the A-4's strut joints must be consecutive in qpos/qvel, got {q}, {v}")
        self.strut_q, self.strut_v = slice(q[0], q[0] + 3), slice(v[0], v[0] + 3)  # slices: views, not copies
        self.strut_k = np.array([model.jnt_stiffness[j.id] for j in struts])
        self.strut_c = np.array([model.dof_damping[model.jnt_dofadr[j.id]] for j in struts])
        # each wheel's contact point in the body frame at zero stroke: the strut's origin, one radius down
        self.wheel_body = np.array([model.body_pos[model.body(name).id] - [0.0, 0.0, model.geom_size[g][0]]
                                    for name, g in zip(STRUTS, (model.geom("nose_gear").id, model.geom("left_main").id,
                                                               model.geom("right_main").id), strict=True)])
        return model

    def perturb_batch(self, batch, draws: dict) -> None:
        """No per-trial model perturbation (P0 has none): the nominal A-4 in every trial."""

    def perturb_physics(self, model, draws: dict) -> None:
        """No per-trial model perturbation (see perturb_batch)."""

    # ---------------------------------------------------------------- per-trial draws
    def sweep_point(self, seed: int) -> tuple[str, float] | None:
        return SWEEP[int(seed) % len(SWEEP)] if self.cfg.approach.sweep else None

    def initial_errors(self, seeds: np.ndarray) -> np.ndarray:
        """(n, 5) initial errors: height (m), lateral (m), airspeed (m/s), alpha, beta (rad)."""
        ap = self.cfg.approach
        base = np.array([ap.height_error_m, ap.lateral_error_m, ap.airspeed_error_mps,
                         np.deg2rad(ap.alpha_error_deg), np.deg2rad(ap.beta_error_deg)])
        out = np.tile(base, (len(seeds), 1))
        for i, seed in enumerate(seeds):
            point = self.sweep_point(seed)
            if point is not None:
                ch, value = point
                j = ERROR_CHANNELS.index(ch)
                out[i] = 0.0
                out[i, j] = np.deg2rad(value) if ch in ("alpha", "beta") else value
        return out

    def _wind_field(self) -> SumOfFields:
        w = self.cfg.wind
        fields = []
        if w.enabled:
            fields.append(SteadyWind(-w.headwind_mps * self.axis))
            u, v, d = w.gust_peak_mps
            fields.append(OneMinusCosineGust(u * self.axis + v * self.right - d * np.array([0.0, 0.0, 1.0]),
                                             w.gust_start_s, w.gust_duration_s))
            if w.airwake:
                # X is measured from the ship's centre of pitch (the origin of the ship frame)
                fields.append(CarrierAirwake(self.wind_over_deck, self.cfg.approach.airspeed_mps,
                                             ship_velocity_mps=self.ship_velocity,
                                             approach_heading_rad=np.deg2rad(self.cfg.ship.deck_angle_deg),
                                             dt=self.cfg.sim.control_dt_s))
        return SumOfFields(fields)

    def sample(self, seeds: np.ndarray) -> dict:
        """Per-trial draws and the run's plant state (wind field, servos, engine, arresting gear,
        mission latches): one dict per run.  The wind field draws from stream 0 of each trial's
        SeedSequence."""
        seeds = np.asarray(seeds, dtype=np.int64)
        n = seeds.shape[0]
        sim = self.cfg.sim
        wind = self._wind_field()
        wind.reset([np.random.default_rng(np.random.SeedSequence(int(s)).spawn(1)[0]) for s in seeds],
                   self.cfg.approach.duration_s + 1.0)
        servos = ServoBank(p0_servos(), sim.force_dt_s)
        trim_cmd = np.tile(self.params["trim"]["command"], (n, 1))
        servos.reset(n, initial=trim_cmd[:, :4])
        if sim.p0_engine:
            engine = TransferFunction(P0_ENGINE_NUM, P0_ENGINE_DEN, sim.force_dt_s, input_limits=(0.0, 1.0))
        else:
            engine = TransferFunction([1.0], [sim.engine_lag_s, 1.0], sim.force_dt_s, input_limits=(0.0, 1.0))
        engine.reset(n, steady_input=trim_cmd[:, 4:5])
        gear = ArrestingGear(self.geometry, self.mass)
        gear.reset(n)
        return {"seed": seeds, "initial_error": self.initial_errors(seeds), "wind_field": wind, "servos": servos,
                "engine": engine, "gear": gear, "command": trim_cmd, "surfaces": trim_cmd[:, :4].copy(),
                "thrust": np.full(n, self.trim["thrust"]),
                "wind": np.zeros((n, 3)), "touchdown_time": np.full(n, np.nan), "touchdown": np.full((n, 2), np.nan),
                "ramp_strike": np.zeros(n, bool), "crash": np.full(n, "", dtype=object),
                "dist": np.zeros(n), "closing": np.full(n, self.closing_nominal)}

    def initial_state(self, draws: dict) -> tuple[np.ndarray, np.ndarray]:
        """(qpos, qvel): the ship at its origin sailing at its speed; the A-4 trimmed on the
        approach ``time_to_touchdown_s`` out, on the path's course (P0 Table A1: chi0 = 0),
        displaced by each trial's initial errors; its ground velocity = air velocity + the
        wind there at t = 0.  Also sets the draws' path state (distance, closing speed)."""
        n = draws["seed"].shape[0]
        err = draws["initial_error"]
        ap = self.cfg.approach
        heading = np.deg2rad(self.cfg.ship.deck_angle_deg)
        qpos, qvel = np.zeros((n, self.nq)), np.zeros((n, self.nv))
        qvel[:, self.ship_v] = self.cfg.ship.speed_mps
        d0 = self.closing_nominal * ap.time_to_touchdown_s
        guided = (self.dtp - d0 * self.axis + np.array([0.0, 0.0, d0 * self.slope]))[None] \
            + err[:, 0:1] * np.array([0.0, 0.0, 1.0]) + err[:, 1:2] * self.right
        gamma = self.trim["gamma_air"]
        # alpha error: pitch up at the same velocity; beta error: yaw left of the velocity
        rpy = np.stack([np.zeros(n), -(self.trim["pitch"] + err[:, 3]), heading + err[:, 4]], axis=1)
        qpos[:, self.q0:self.q0 + 3] = guided - self.guide_offset
        qpos[:, self.q0 + 3:self.q0 + 7] = frames.euler_zyx_to_quat(rpy)
        v_air = (ap.airspeed_mps + err[:, 2:3]) * (np.cos(gamma) * self.axis + np.sin(gamma) * np.array([0, 0, 1.0]))
        wind = draws["wind_field"](0.0, qpos[:, self.q0:self.q0 + 3])
        qvel[:, self.v0:self.v0 + 3] = v_air + wind
        draws["wind"] = wind
        state = self.state_views(qpos, qvel, np.zeros((n, 0)))
        self._path_state(state, draws)
        return qpos, qvel

    # ---------------------------------------------------------------- state
    def state_views(self, qpos: np.ndarray, qvel: np.ndarray, act: np.ndarray) -> dict[str, np.ndarray]:
        """Named views (n, ...): the A-4's world pos/vel, quat, FLU body rates, ``rotmat``; the
        ship's displacement and speed along x."""
        q0, v0 = self.q0, self.v0
        state = {"qpos": qpos, "qvel": qvel, "act": act, "pos": qpos[:, q0:q0 + 3], "quat": qpos[:, q0 + 3:q0 + 7],
                 "vel": qvel[:, v0:v0 + 3], "omega": qvel[:, v0 + 3:v0 + 6], "ship_x": qpos[:, self.ship_q],
                 "ship_u": qvel[:, self.ship_v], "strut_q": qpos[:, self.strut_q], "strut_v": qvel[:, self.strut_v]}
        self.refresh_state(state)
        return state

    @staticmethod
    def refresh_state(state: dict[str, np.ndarray]) -> None:
        state["rotmat"] = frames.quat_to_rotmat(state["quat"])

    def _ship_offset(self, ship_x: np.ndarray) -> np.ndarray:
        out = np.zeros((ship_x.shape[0], 3))
        out[:, 0] = ship_x
        return out

    def path_coordinates(self, point_world: np.ndarray, ship_x: np.ndarray) -> tuple[np.ndarray, ...]:
        """(distance to the DTP along the axis (positive: short of it), cross-track right, height
        above the deck plane) (n,) of world points, the ship displaced by ``ship_x`` (n,)."""
        rel = point_world - self._ship_offset(ship_x) - self.dtp
        return -frames.dot3(rel, self.axis), frames.dot3(rel, self.right), rel[:, 2]

    def _path_state(self, state: dict, draws: dict) -> None:
        """The guided point's distance to the DTP and closing speed on the deck (for the
        reference); the hook's (distance, cross-track, height) for the touchdown point."""
        dist, _, _ = self.path_coordinates(state["pos"] + self.guide_offset, state["ship_x"])
        draws["dist"] = dist
        rel_vel = state["vel"] - state["ship_u"][:, None] * np.array([1.0, 0.0, 0.0])
        draws["closing"] = frames.dot3(rel_vel, self.axis)
        hook = state["pos"] + frames.rotate(state["rotmat"], np.broadcast_to(self.hook_body, state["pos"].shape))
        draws["hook"] = np.stack(self.path_coordinates(hook, state["ship_x"]), axis=1)

    # ---------------------------------------------------------------- signals
    def reference(self, t: float, draws: dict) -> dict[str, np.ndarray]:
        """The DSP at the guided point's distance (n,) arrays: ``h`` its height above the deck
        plane (m), ``h_rate`` at the current closing speed, ``cross_rate`` the path's drift to
        the right (m/s), ``chi_path`` the axis' course (rad, NED), ``V`` and ``alpha`` the trim;
        ``position`` (n, 3) the DSP point in the world (for the viewer)."""
        n = draws["dist"].shape[0]
        dist = draws["dist"]
        ship = np.array([self.cfg.ship.speed_mps * t, 0.0, 0.0])
        position = (self.dtp + ship)[None] - dist[:, None] * self.axis + (dist * self.slope)[:, None] * np.array([0, 0, 1.0])
        return {"h": dist * self.slope, "h_rate": -draws["closing"] * self.slope,
                "cross_rate": np.full(n, self.path_drift), "chi_path": np.full(n, -np.deg2rad(self.cfg.ship.deck_angle_deg)),
                "V": np.full(n, self.cfg.approach.airspeed_mps), "alpha": np.full(n, self.trim["alpha"]),
                "position": position - self.guide_offset}

    def observe(self, k: int, state: dict, draws: dict, sensordata: np.ndarray) -> dict[str, np.ndarray]:
        """Air data and attitude (air-relative, exact), body rates, and the guided point's
        height above the deck plane and cross-track distance (m)."""
        t = k * self.cfg.sim.control_dt_s
        draws["wind"] = draws["wind_field"](t, state["pos"])
        st = frames.wind_axes_state(state["rotmat"], state["vel"], state["omega"], draws["wind"])
        _, cross, height = self.path_coordinates(state["pos"] + self.guide_offset, state["ship_x"])
        return {**st, "altitude": height, "cross_track": cross}

    def hold_command(self, n: int) -> np.ndarray:
        """The approach trim (n, 5): flap, elevator, aileron, rudder (rad), throttle."""
        return np.tile(self.params["trim"]["command"], (n, 1))

    def action_spec(self, physics=None) -> specs.BoundedArray:
        """The autopilot's command: flap, elevator, aileron, rudder (rad, P0 Table A2 limits)
        and throttle (0..1)."""
        lo = [s.limits[0] for s in p0_servos().values()] + [0.0]
        hi = [s.limits[1] for s in p0_servos().values()] + [1.0]
        return specs.BoundedArray((5,), float, lo, hi, name="flap,elevator,aileron,rudder,throttle")

    def actuate(self, cmd: np.ndarray, draws: dict) -> None:
        """The command goes to the servos and engine (force models); no MuJoCo actuators.  After
        touchdown the approach is over: flaps up (lift dumped, so it stays on its wheels),
        elevator held at the trim, idle; aileron and rudder stay the autopilot's (wings level
        and the centreline, so a one-wheel touchdown does not roll it onto a wing)."""
        cmd = np.asarray(cmd, float)
        landed = np.isfinite(draws["touchdown_time"])[:, None]
        rollout = np.concatenate([np.zeros((cmd.shape[0], 1)), np.full((cmd.shape[0], 1), self.trim["elevator"]),
                                  cmd[:, 2:4], np.zeros((cmd.shape[0], 1))], axis=1)
        draws["command"] = np.where(landed, rollout, cmd)
        return None

    def wrench(self, t: np.ndarray, k: int, state: dict, draws: dict) -> np.ndarray:
        """World wrench (n, 6) for ``xfrc_applied`` this force step: aero (wind-relative), thrust,
        the arresting gear's pull on the hook and the main tyres' side force, summed about the
        body origin (the CG) and moved to where MuJoCo applies it (``at_body_com``)."""
        now = float(np.max(t))  # trials that ended stopped their clocks; the running ones share this
        rot, pos, vel, omega = state["rotmat"], state["pos"], state["vel"], state["omega"]
        wind = draws["wind_field"](now, pos)
        surfaces = draws["servos"].step(draws["command"][:, :4])
        thrust = self.thrust_max * draws["engine"].step(draws["command"][:, 4:5])[:, 0]
        total = aero_wrench(self.coefficients, rot, vel, omega, surfaces, wind)
        total[:, :3] += thrust[:, None] * rot[:, :, 0]
        arm = frames.rotate(rot, np.broadcast_to(self.hook_body, pos.shape))
        hook_vel = vel + frames.rotate(rot, frames.cross(omega, np.broadcast_to(self.hook_body, omega.shape)))
        ship = self._ship_offset(state["ship_x"])
        ship_vel = state["ship_u"][:, None] * np.array([1.0, 0.0, 0.0])
        pull = draws["gear"](pos + arm - ship, hook_vel - ship_vel)
        total[:, :3] += pull
        total[:, 3:] += frames.cross(arm, pull)
        strut_force = np.maximum(self.strut_k * state["strut_q"] + self.strut_c * state["strut_v"], 0.0)  # (n, 3) N
        if np.any(strut_force[:, 1:] > 0.0):
            self._tyre_side_force(total, state, ship_vel, strut_force)
        total = at_body_com(total, rot, self.body_com)  # computed about the origin, applied at the body's CoM
        draws["wind"], draws["surfaces"], draws["thrust"] = wind, surfaces, thrust
        return total

    def _tyre_side_force(self, total: np.ndarray, state: dict, ship_vel: np.ndarray, normal: np.ndarray) -> None:
        """Add the main wheels' side force (TYRE_MU, TYRE_SLIP_MPS) to ``total`` (about the origin):
        along each axle (the body y axis in the deck plane), against the contact point's sideways
        velocity over the deck, with the strut's force (n, 3) N as the wheel's load.  Applied to
        the airframe: the strut carries it (its slide joint is along z only)."""
        rot, pos, vel, omega = state["rotmat"], state["pos"], state["vel"], state["omega"]
        axle = rot[:, :, 1].copy()
        axle[:, 2] = 0.0
        axle /= np.maximum(np.sqrt(axle[:, 0] ** 2 + axle[:, 1] ** 2), 1e-9)[:, None]
        for j in (1, 2):  # the main wheels
            point = np.broadcast_to(self.wheel_body[j], pos.shape)
            arm = frames.rotate(rot, point)
            v = vel + frames.rotate(rot, frames.cross(omega, point)) - ship_vel
            side = -TYRE_MU * normal[:, j] * np.tanh(frames.dot3(v, axle) / TYRE_SLIP_MPS)
            force = side[:, None] * axle
            total[:, :3] += force
            total[:, 3:] += frames.cross(arm, force)

    def recorded_truth(self, draws: dict) -> dict[str, np.ndarray]:
        """Live truth (not a function of the recorded state): the wind at the CoM (world, m/s),
        the servo deflections (rad) and the thrust (N) acting now."""
        return {"truth/wind": draws["wind"].copy(), "truth/surfaces": draws["surfaces"].copy(),
                "truth/thrust": np.array(draws["thrust"], float).copy()}

    def contact(self, sensordata: np.ndarray) -> dict[str, np.ndarray]:
        idx = self.sensor_index
        wheels = np.stack([sensordata[:, idx[w]] > 0.5 for w in WHEELS], axis=1)
        airframe = (sensordata[:, idx["fuselage_ship"]] > 0.5) | (sensordata[:, idx["wing_ship"]] > 0.5)
        return {"wheels": wheels, "on_deck": wheels.any(axis=1), "airframe": airframe}

    def update_mission(self, t: float, state: dict, contact: dict, draws: dict) -> None:
        """Path state for the next reference; latch the touchdown point, where the hook (the
        guided point) first reaches the deck plane (interpolated between control samples), or
        where it is at the first wheel contact if that comes first (its distance past the DTP
        and right of the axis, m); a hook at deck height short of the ramp is a ramp strike
        (the hook has no collision geom: this is its collision with the stern); the first wheel
        contact's time (the approach ends there); and tell the gear (bolters)."""
        before = draws["hook"]
        self._path_state(state, draws)
        after = draws["hook"]
        open_ = ~np.isfinite(draws["touchdown"][:, 0])
        crossed = open_ & (before[:, 2] > 0.0) & (after[:, 2] <= 0.0)
        frac = (before[:, 2] / np.maximum(before[:, 2] - after[:, 2], 1e-12))[:, None]
        point = before + frac * (after - before)
        # a hook that reaches the deck's height short of the ramp hits the stern (ramp strike)
        short = crossed & (self.geometry.touchdown_m - point[:, 0] < 0.0)
        draws["ramp_strike"] |= short
        crossed &= ~short
        wheels = open_ & ~crossed & contact["on_deck"]  # on its wheels with the hook still above the deck
        latch = crossed | wheels
        if np.any(latch):
            point = np.where(crossed[:, None], point, after)
            draws["touchdown"][latch] = np.stack([-point[:, 0], point[:, 1]], axis=1)[latch]
        new = contact["on_deck"] & ~np.isfinite(draws["touchdown_time"])
        draws["touchdown_time"][new] = t
        draws["gear"].touched_down |= contact["on_deck"]

    def status(self, t: float, state: dict, time_now: np.ndarray, contact: dict, draws: dict,
               last: bool) -> np.ndarray:
        n = state["pos"].shape[0]
        out = np.full(n, STATUS_RUNNING, dtype=object)
        finite = np.isfinite(state["qpos"]).all(axis=1) & np.isfinite(state["qvel"]).all(axis=1)
        runaway = (np.abs(state["omega"]) > 10.0).any(axis=1)
        reset = np.abs(time_now - t) > 0.5 * self.cfg.sim.physics_dt_s
        gear = draws["gear"]
        rel_vel = state["vel"] - state["ship_u"][:, None] * np.array([1.0, 0.0, 0.0])
        stopped = (gear.engaged >= 0) & (np.abs(frames.dot3(rel_vel, self.axis)) < STOPPED_MPS)
        in_sea = state["pos"][:, 2] < SEA_CLEARANCE_M
        crashed = contact["airframe"] | in_sea | draws["ramp_strike"]
        if np.any(crashed):  # why, for the trial's outcome
            landed = np.isfinite(draws["touchdown_time"])
            cause = np.where(draws["ramp_strike"], "ramp strike (hook at deck height short of the ramp)",
                             np.where(in_sea, "in the sea", np.where(landed, "airframe on the deck after touchdown",
                                                                     "airframe hit the ship")))
            draws["crash"] = np.where(crashed & (draws["crash"] == ""), cause, draws["crash"])
        if last:
            out[:] = STATUS_TIME_LIMIT if self.cfg.approach.land else STATUS_COMPLETED
        out[gear.bolter] = STATUS_BOLTER
        out[stopped] = STATUS_ARRESTED
        out[crashed] = STATUS_CRASHED
        out[~finite | runaway | reset] = STATUS_DIVERGED
        return out

    def outcome(self, draws: dict, i: int) -> dict:
        """Trial i's landing: the first wheel contact's time (s); the touchdown point (where the
        hook reached the deck plane: m past the DTP, m right of the axis); the wire caught (1-4)
        or None; its Experiment 1 sweep point."""
        td = float(draws["touchdown_time"][i])
        hook = draws["touchdown"][i]
        wire = int(draws["gear"].engaged[i])
        point = self.sweep_point(draws["seed"][i])
        out = {"touchdown_time_s": td if np.isfinite(td) else None,
               "touchdown_long_m": float(hook[0]) if np.isfinite(hook[0]) else None,
               "touchdown_lateral_m": float(hook[1]) if np.isfinite(hook[1]) else None,
               "wire": wire + 1 if wire >= 0 else None}
        if draws["crash"][i]:
            out["crash"] = str(draws["crash"][i])
        if point is not None:
            out["sweep"] = {"channel": point[0], "error": point[1]}
        return out

    # ---------------------------------------------------------------- errors and metrics
    metric_keys = ("obs/altitude", "obs/cross_track", "obs/V", "obs/alpha", "obs/beta", "ref/h", "ref/V", "ref/alpha")

    def metric_errors(self, samples: dict[str, np.ndarray]) -> np.ndarray:
        """Errors (m, 5) of m rows of ``metric_keys`` samples (module doc)."""
        return np.stack([samples["obs/altitude"] - samples["ref/h"], samples["obs/cross_track"],
                         samples["obs/V"] - samples["ref/V"], samples["obs/alpha"] - samples["ref/alpha"],
                         samples["obs/beta"]], axis=1)

    def derived_channels(self, samples: dict[str, np.ndarray], k: np.ndarray, trial: np.ndarray,
                         draws: dict) -> dict[str, np.ndarray]:
        """Truth from the recorded rows: the wind's components as P0's guidance-loop
        disturbances (climb rate ``truth/d_h`` and cross-track rate ``truth/d_y``, m/s: what the
        h and y observers estimate) and the wheels' deck contact."""
        wind = samples["truth/wind"]
        contact = self.contact(samples["sensordata"])
        return {"truth/d_h": wind[:, 2], "truth/d_y": frames.dot3(wind, self.right),
                "truth/on_deck": contact["on_deck"].astype(float)}

    def reward(self, state: dict, ref: dict, draws: dict) -> np.ndarray:
        """dm-control reward (n,): 1 within 0.5 m of the DSP in height and line, fading over 5 m."""
        _, cross, height = self.path_coordinates(state["pos"] + self.guide_offset, state["ship_x"])
        e = np.hypot(height - ref["h"], cross)
        return rewards.tolerance(e, bounds=(0.0, 0.5), margin=5.0)

    def trial_metrics(self, time: np.ndarray, errors: dict[str, np.ndarray], outcome: dict) -> dict:
        """P0's indices per channel over the approach (up to touchdown): ME (max |e| after
        P0's predefined time of the loop, longitudinal 10 s, lateral 12 s), IAE, ITAE, PE
        (touchdown error: along the axis from the DTP, longitudinal; across it, lateral); and Tc
        for every channel, the time from which |e| stays within max(5 % of |e(0)|, floor)."""
        td = outcome.get("touchdown_time_s")
        end = np.searchsorted(time, td, side="right") if td is not None else len(time)
        t, out = time[:end], {}
        for ch in ERROR_CHANNELS:
            e = np.abs(errors[ch][:end])
            m = {"Tc": convergence_time(t, errors[ch][:end], CONVERGED_FLOOR[ch])}
            if ch in TABLE_CHANNELS and len(t) >= 2:
                after = t >= ME_AFTER_S[ch]
                m["ME"] = float(e[after].max()) if after.any() else float("nan")
                m["IAE"] = float(np.sum(0.5 * (e[1:] + e[:-1]) * np.diff(t)))
                m["ITAE"] = float(np.sum(0.5 * (t[1:] * e[1:] + t[:-1] * e[:-1]) * np.diff(t)))
                key = "touchdown_long_m" if ch == "longitudinal" else "touchdown_lateral_m"
                m["PE"] = abs(outcome[key]) if outcome.get(key) is not None else float("nan")
            out[ch] = m
        return out


def convergence_time(t: np.ndarray, e: np.ndarray, floor: float) -> float:
    """The time (s) from which |e| stays within max(0.05 |e(0)|, floor); NaN if it never does
    before the end (the last sample outside the band is the end of the run)."""
    if len(t) == 0:
        return float("nan")
    band = max(0.05 * abs(float(e[0])), floor)
    outside = np.flatnonzero(np.abs(e) > band)
    if len(outside) == 0:
        return 0.0
    last = int(outside[-1])
    return float(t[last + 1]) if last + 1 < len(t) else float("nan")


def make_environment(cfg: CarrierTaskConfig, seed: int = 0) -> control.Environment:
    return make_scenario_environment(CarrierScenario(cfg), seed=seed)
