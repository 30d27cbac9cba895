"""Deterministic winds: a steady wind and P0's 1-cos gust."""

from __future__ import annotations

import numpy as np

from .base import WindField


class SteadyWind(WindField):
    """A constant wind vector (3,) m/s in the world frame (P0 Sec. 2.4: V_s = w_c)."""

    def __init__(self, velocity_world):
        self.velocity = np.asarray(velocity_world, float).reshape(3)

    def __call__(self, t, positions_world):
        return np.broadcast_to(self.velocity, np.shape(positions_world)).copy()


class OneMinusCosineGust(WindField):
    """P0's gust, a full 1-cos pulse per axis (P0 Sec. 2.4; REFERENCE 1.3, "full pulse form"):

        V_g(t) = (V_gp / 2) (1 - cos(2 pi (t - t0) / T_g))   for t0 <= t <= t0 + T_g, else 0

    ``peak_world`` (3,) m/s is V_gp per world axis (sign included), ``start_s`` t0 and
    ``duration_s`` T_g per axis (scalars apply to all three).  The peak is reached at
    t0 + T_g / 2.
    """

    def __init__(self, peak_world, start_s, duration_s):
        self.peak = np.asarray(peak_world, float).reshape(3)
        self.start = np.broadcast_to(np.asarray(start_s, float), (3,)).copy()
        self.duration = np.broadcast_to(np.asarray(duration_s, float), (3,)).copy()
        if np.any(self.duration <= 0):
            raise ValueError(f"gust duration_s must be > 0 s on every axis, got {self.duration.tolist()}")

    def value(self, t: float) -> np.ndarray:
        """Gust velocity (3,) m/s at time t, world frame."""
        phase = (t - self.start) / self.duration
        inside = (phase >= 0.0) & (phase <= 1.0)
        return np.where(inside, 0.5 * self.peak * (1.0 - np.cos(2.0 * np.pi * phase)), 0.0)

    def __call__(self, t, positions_world):
        return np.broadcast_to(self.value(t), np.shape(positions_world)).copy()
