"""What every wind field shares: seeding, stepping at its own rate, world-frame output.

A wind field is called as ``field(t, positions_world) -> velocities_world`` with arrays of a
leading batch axis (n, 3), in MuJoCo's z-up world frame, m/s.  Stochastic fields draw all of a
run's random numbers at ``reset`` (one generator per trial, so that trial k is the same field
whether it runs alone or in a batch) and advance their filter states on a fixed grid of period
``dt``: a call at time t first steps the state up to the grid point at or before t, so the
field may be sampled at any rate that is a multiple of ``dt`` (the physics or control rate).
"""

from __future__ import annotations

import numpy as np

FT = 0.3048  # m per ft


class WindField:
    """Base class: deterministic, stateless fields only override ``__call__``."""

    def reset(self, rngs: list[np.random.Generator], duration_s: float) -> None:
        """Draw each trial's random numbers (one generator per trial) for ``duration_s``."""
        self.n = len(rngs)

    def __call__(self, t: float, positions_world: np.ndarray) -> np.ndarray:
        raise NotImplementedError


class SumOfFields(WindField):
    """The sum of several fields (P0's composite wind: airwake + steady wind + gusts)."""

    def __init__(self, fields: list[WindField]):
        self.fields = list(fields)

    def reset(self, rngs, duration_s):
        # each component gets its own child generator, so adding one never shifts another
        children = [r.spawn(len(self.fields)) for r in rngs]
        for i, f in enumerate(self.fields):
            f.reset([c[i] for c in children], duration_s)

    def __call__(self, t, positions_world):
        total = np.zeros(np.shape(positions_world))
        for f in self.fields:
            total = total + f(t, positions_world)
        return total


class GridStepper:
    """Advances a discrete-time process on the grid k * dt up to a requested time."""

    def __init__(self, dt: float):
        if not dt > 0:
            raise ValueError(f"wind dt must be > 0 s, got {dt}")
        self.dt = float(dt)
        self.k = 0

    def steps_to(self, t: float) -> int:
        """How many grid steps to take to reach the grid point at or before t (>= 0)."""
        target = int(np.floor(t / self.dt + 1e-9))
        if target < self.k:
            raise ValueError(f"wind field sampled backwards in time: t = {t} s after step {self.k}; reset it first")
        n, self.k = target - self.k, target
        return n


def horizontal_axes(heading_rad: float) -> tuple[np.ndarray, np.ndarray]:
    """World unit vectors (3,) of 'forward' along ``heading_rad`` (from world +x toward +y,
    counter-clockwise seen from above) and of 'right' of an observer facing it (z up)."""
    c, s = np.cos(heading_rad), np.sin(heading_rad)
    return np.array([c, s, 0.0]), np.array([s, -c, 0.0])


def to_world(u: np.ndarray, v: np.ndarray, w: np.ndarray, heading_rad: float) -> np.ndarray:
    """World velocities (n, 3) from components u forward, v right, w DOWN (aerospace
    convention of MIL-F-8785C) along ``heading_rad``."""
    fwd, right = horizontal_axes(heading_rad)
    return u[:, None] * fwd + v[:, None] * right - w[:, None] * np.array([0.0, 0.0, 1.0])
