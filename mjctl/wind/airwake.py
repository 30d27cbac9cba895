"""MIL-F-8785C carrier landing disturbance ("burble"), section 3.7.4, four components.

Source: MIL-F-8785C (5 Nov 1980) 3.7.4.1-3.7.4.4 as read in REFERENCE 1.4; the steady-wake
curves u2/V_wod, w2/V_wod (Figure 12) and the random-wake sigma_u4/V_wod and tau_u4 (Figure 13)
are the digitised vertices of ``milf8785c_airwake_curves.csv`` (copied from
shared/data/milf8785c; digitising error about +-15 ft in X and +-0.003 in ratio), interpolated
linearly and held constant outside their range.  The spec works in ft and ft/s; this module
converts at its boundary.  X is the distance from the aircraft to the ship's centre of pitch
along the approach, ft, negative aft.  u is positive forward (a tailwind), v to the pilot's
right, w positive down:

    u = u1 + u2 + u3 + u4,   v = v1 + v4,   w = w1 + w2 + w3 + w4

(1) free-air turbulence, independent of X (Dryden-type filters, V the aircraft speed in ft/s,
    S0 = pi):  H_u1 = sqrt(200/V)/(1 + 100 s/V),  H_w1 = sqrt(71.6/V)/(1 + 100 s/V),
    H_v1 = sqrt(5900/V)(1 + 400 s/V)/((1 + 1000 s/V)(1 + (400/3) s/V))
(2) steady wake: u2 = V_wod f_u2(X), w2 = V_wod f_w2(X) (Figure 12)
(3) ship-pitch periodic: u3 = theta_s V_wod (2.22 + 0.0009 X) C (0 for X < -2236 ft),
    w3 = theta_s V_wod (4.98 + 0.0018 X) C (0 for X < -2536 ft),
    C = cos(omega_p [t (1 + (V - V_wod)/(0.85 V_wod)) + X/(0.85 V_wod)] + P), P random per run
(4) random wake: u4 = sigma(X) sqrt(2 tau(X)) Input / (tau(X) s + 1),
    v4 = w4 = 0.035 V_wod sqrt(6.66) Input / (3.33 s + 1),
    Input = [white noise] * [s / (s + 0.1)] * sin(10 pi t)   (printed so in the spec)

What this implements where the spec is silent [R]: the white noise of (4) has unit two-sided
PSD (the filter form sigma sqrt(2 tau)/(tau s + 1) then has variance sigma^2 before the
sin(10 pi t) factor, which halves it on average); u4, v4 and w4 use independent generators;
the washout and the first-order filters are stepped with the input held over each grid period
(zero-order hold), tau(X) taken at the current X, so the time-varying filter is exact for the
sampled input.  P0 ignores deck motion (its Assumption 3): ``ship_pitch_amp_rad = 0`` turns
(3) off.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from .base import FT, GridStepper, WindField, horizontal_axes, to_world
from .dryden import ShapedNoise

CURVES_FILE = Path(__file__).with_name("milf8785c_airwake_curves.csv")


def load_curves(path: Path = CURVES_FILE) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Digitised MIL-F-8785C Figures 12-13: curve name -> (X_ft, value), X increasing."""
    rows: dict[str, list[tuple[float, float]]] = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            rows.setdefault(row["curve"], []).append((float(row["X_ft"]), float(row["value"])))
    return {k: (np.array([x for x, _ in v]), np.array([y for _, y in v])) for k, v in rows.items()}


class CarrierAirwake(WindField):
    """The four-component carrier airwake (module doc), world frame, batch-first.

    Args:
        wind_over_deck_mps: V_wod, the relative wind along the deck, m/s.
        aircraft_speed_mps: V, the approach speed the free-air filters and (3) use, m/s.
        ship_position_m: (3,) world position of the ship's centre of pitch at t = 0.
        ship_velocity_mps: (3,) world velocity of the ship (P0: 10 m/s).
        approach_heading_rad: heading of the approach (the landing deck's axis), world.
        ship_pitch_amp_rad, ship_pitch_freq_radps: theta_s and omega_p of (3).
        dt: grid period of the random components, s.
    """

    def __init__(self, wind_over_deck_mps: float, aircraft_speed_mps: float, ship_position_m=(0.0, 0.0, 0.0),
                 ship_velocity_mps=(0.0, 0.0, 0.0), approach_heading_rad: float = 0.0,
                 ship_pitch_amp_rad: float = 0.0, ship_pitch_freq_radps: float = 0.6, dt: float = 0.01):
        if not wind_over_deck_mps > 0:
            raise ValueError(f"airwake: wind over deck must be > 0 m/s, got {wind_over_deck_mps}")
        if not aircraft_speed_mps > 0:
            raise ValueError(f"airwake: aircraft speed must be > 0 m/s, got {aircraft_speed_mps}")
        self.v_wod = wind_over_deck_mps / FT  # ft/s
        self.v = aircraft_speed_mps / FT
        self.ship0 = np.asarray(ship_position_m, float)
        self.ship_vel = np.asarray(ship_velocity_mps, float)
        self.heading = float(approach_heading_rad)
        self.theta_s = float(ship_pitch_amp_rad)
        self.omega_p = float(ship_pitch_freq_radps)
        self.dt = float(dt)
        self.curves = load_curves()
        v = self.v
        s0 = np.pi
        self.free_air = [
            ShapedNoise([np.sqrt(200.0 / v)], [100.0 / v, 1.0], s0, dt),
            ShapedNoise(np.sqrt(5900.0 / v) * np.array([400.0 / v, 1.0]),
                        np.polymul([1000.0 / v, 1.0], [400.0 / 3.0 / v, 1.0]), s0, dt),
            ShapedNoise([np.sqrt(71.6 / v)], [100.0 / v, 1.0], s0, dt),
        ]
        self.components: dict[str, np.ndarray] = {}

    # ------------------------------------------------------------------ pieces
    def range_ft(self, t: float, positions_world: np.ndarray) -> np.ndarray:
        """X (n,) ft: the aircraft's distance to the ship's centre of pitch along the approach."""
        fwd, _ = horizontal_axes(self.heading)
        rel = positions_world - (self.ship0 + self.ship_vel * t)
        return (rel * fwd).sum(axis=1) / FT

    def curve(self, name: str, x_ft: np.ndarray) -> np.ndarray:
        xs, ys = self.curves[name]
        return np.interp(x_ft, xs, ys)

    def steady_wake(self, x_ft: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(u2, w2) ft/s, Figure 12."""
        return self.v_wod * self.curve("u2_over_Vwod", x_ft), self.v_wod * self.curve("w2_over_Vwod", x_ft)

    def periodic(self, t: float, x_ft: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(u3, w3) ft/s, 3.7.4.3, with this run's phases P (n,)."""
        vw = self.v_wod
        c = np.cos(self.omega_p * (t * (1.0 + (self.v - vw) / (0.85 * vw)) + x_ft / (0.85 * vw)) + self.phase)
        u3 = np.where(x_ft >= -2236.0, self.theta_s * vw * (2.22 + 0.0009 * x_ft) * c, 0.0)
        w3 = np.where(x_ft >= -2536.0, self.theta_s * vw * (4.98 + 0.0018 * x_ft) * c, 0.0)
        return u3, w3

    # ------------------------------------------------------------------ field
    def reset(self, rngs, duration_s):
        self.n = n = len(rngs)
        steps = int(np.ceil(duration_s / self.dt)) + 1
        streams = [r.spawn(4) for r in rngs]  # free air, phase, random-wake noise, spare
        free = [s[0].spawn(3) for s in streams]
        for i, ax in enumerate(self.free_air):
            draws = [f[i].standard_normal((steps + 1, ax.nx)) for f in free]
            ax.reset(np.stack([d[0] for d in draws]), np.stack([d[1:] for d in draws]))
        self.phase = np.array([s[1].uniform(0.0, 2.0 * np.pi) for s in streams])
        # unit two-sided PSD white noise held over dt: N(0, 1) / sqrt(dt); u4, v4, w4 independent
        self._white = np.stack([s[2].standard_normal((steps, 3)) for s in streams]) / np.sqrt(self.dt)
        self._washout = np.zeros((n, 3))  # state of s / (s + 0.1) per axis
        self._lag = np.zeros((n, 3))  # state x of 1 / (tau s + 1) per axis
        self._free = [ax.output() for ax in self.free_air]
        self.clock = GridStepper(self.dt)

    def _step_random_wake(self, k: int, x_ft: np.ndarray) -> None:
        dt = self.dt
        white = self._white[:, k]
        # washout s/(s + a): y = u - a z, z' = -a z + u (z the low-passed input); ZOH exact
        a = 0.1
        e = np.exp(-a * dt)
        low = self._washout
        washed = white - a * low
        self._washout = e * low + (1.0 - e) / a * white
        inp = washed * np.sin(10.0 * np.pi * k * dt)
        tau = np.stack([self.curve("tau_u4_s", x_ft), np.full_like(x_ft, 3.33), np.full_like(x_ft, 3.33)], axis=1)
        decay = np.exp(-dt / tau)
        self._lag = decay * self._lag + (1.0 - decay) * inp

    def __call__(self, t, positions_world):
        x_ft = self.range_ft(t, positions_world)
        for _ in range(self.clock.steps_to(t)):
            self._free = [ax.step() for ax in self.free_air]
            self._step_random_wake(self.clock.k - 1, x_ft)
        u1, v1, w1 = self._free
        u2, w2 = self.steady_wake(x_ft)
        u3, w3 = self.periodic(t, x_ft)
        sigma_u4 = self.v_wod * self.curve("sigma_u4_over_Vwod", x_ft)
        tau_u4 = self.curve("tau_u4_s", x_ft)
        u4 = sigma_u4 * np.sqrt(2.0 * tau_u4) * self._lag[:, 0]
        side = 0.035 * self.v_wod * np.sqrt(6.66)
        v4, w4 = side * self._lag[:, 1], side * self._lag[:, 2]
        self.components = {name: val * FT for name, val in
                           {"u1": u1, "v1": v1, "w1": w1, "u2": u2, "w2": w2, "u3": u3, "w3": w3,
                            "u4": u4, "v4": v4, "w4": w4}.items()}  # m/s, for logging
        u = (u1 + u2 + u3 + u4) * FT
        v = (v1 + v4) * FT
        w = (w1 + w2 + w3 + w4) * FT
        return to_world(u, v, w, self.heading)
