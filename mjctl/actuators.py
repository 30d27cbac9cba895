"""Actuator dynamics between a controller's command and what acts on the vehicle.

Batch-first (n trials x m channels), discretised exactly for a command held over each
period (zero-order hold, ``scipy.signal.cont2discrete``), reusable by every vehicle:

* :class:`ServoBank`: second-order servos w^2 / (s^2 + 2 zeta w s + w^2) on physical states
  (deflection, rate), with position limits on the command and the deflection and rate limits
  on the deflection rate.  The update is exact while no limit is active; a limit clamps the
  state after the exact step (the rate then stays at its limit, the deflection at its stop).
* :class:`TransferFunction`: any proper SISO transfer function per channel (P0's engine, Eq. 85).
* Faults: ``ServoBank.stick(channel, value, t_start)`` freezes a surface (P3's stuck aileron).

P0 Table A2 (flap, elevator, aileron, rudder) reads, as extracted from the paper's text:
limits (deg) (-15, 25), (-20, 20), (-20, 20), (-20, 20); rates (deg/s) +-40, +-100, +-40, +-40;
models 30^2/(s + 30)^2, 48^2/(s + 48)^2, 30^2/(s + 30)^2, 40^2/(s + 40)^2.  The minus signs and
the fraction bars were lost in extraction; this is our reading: critically damped second-order
servos with those corner frequencies (rad/s), symmetric limits except the flap's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.signal

# P0 Table A2 (our reading, see the module doc): name -> (omega rad/s, (lo, hi) deg, rate deg/s)
P0_TABLE_A2 = {
    "flap": (30.0, (-15.0, 25.0), 40.0),
    "elevator": (48.0, (-20.0, 20.0), 100.0),
    "aileron": (30.0, (-20.0, 20.0), 40.0),
    "rudder": (40.0, (-20.0, 20.0), 40.0),
}
# P0 Eq. (85): throttle response delta_t / delta_td, as printed (DC gain 3.13 / 9.37 = 0.334:
# signs may have been lost in extraction; used as printed, and said so)
P0_ENGINE_NUM = (2.994, 3.5, 9.18, 3.13)
P0_ENGINE_DEN = (1.0, 6.5, 18.25, 26.28, 9.37)


def _zoh(a: np.ndarray, b: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    ad, bd, *_ = scipy.signal.cont2discrete((a, b, np.eye(a.shape[0]), np.zeros((a.shape[0], b.shape[1]))), dt,
                                            method="zoh")
    return ad, bd


@dataclass(frozen=True)
class ServoSpec:
    """One servo: natural frequency (rad/s), damping ratio, position and rate limits (units of
    the deflection, e.g. rad and rad/s)."""

    omega: float
    zeta: float = 1.0
    limits: tuple[float, float] = (-np.inf, np.inf)
    rate_limit: float = np.inf

    def validate(self, name: str) -> None:
        if not (self.omega > 0 and self.zeta > 0):
            raise ValueError(f"servo {name}: omega and zeta must be > 0, got {self.omega}, {self.zeta}")
        if not self.limits[0] < self.limits[1]:
            raise ValueError(f"servo {name}: limits must be (lo, hi) with lo < hi, got {self.limits}")
        if not self.rate_limit > 0:
            raise ValueError(f"servo {name}: rate_limit must be > 0, got {self.rate_limit}")


def p0_servos(radians: bool = True) -> dict[str, ServoSpec]:
    """P0 Table A2 as ServoSpecs, in rad and rad/s (or degrees with ``radians=False``)."""
    k = np.pi / 180.0 if radians else 1.0
    return {name: ServoSpec(w, 1.0, (lo * k, hi * k), rate * k) for name, (w, (lo, hi), rate) in P0_TABLE_A2.items()}


class ServoBank:
    """m second-order servos for n trials; ``step(command (n, m)) -> deflection (n, m)``.

    Deflections start at ``initial`` (n, m) (default zero) at rest.
    """

    def __init__(self, specs: dict[str, ServoSpec], dt: float):
        if not dt > 0:
            raise ValueError(f"servo period dt must be > 0 s, got {dt}")
        for name, spec in specs.items():
            spec.validate(name)
        self.names = list(specs)
        self.dt = float(dt)
        m = len(specs)
        self.ad = np.zeros((m, 2, 2))
        self.bd = np.zeros((m, 2))
        for j, spec in enumerate(specs.values()):
            w, z = spec.omega, spec.zeta
            ad, bd = _zoh(np.array([[0.0, 1.0], [-w * w, -2.0 * z * w]]), np.array([[0.0], [w * w]]), dt)
            self.ad[j], self.bd[j] = ad, bd[:, 0]
        self.lo = np.array([s.limits[0] for s in specs.values()])
        self.hi = np.array([s.limits[1] for s in specs.values()])
        self.rate = np.array([s.rate_limit for s in specs.values()])
        self.reset(1)

    def reset(self, n: int, initial: np.ndarray | None = None) -> None:
        m = len(self.names)
        self.position = np.zeros((n, m)) if initial is None else np.array(initial, float).reshape(n, m)
        self.velocity = np.zeros((n, m))
        self.t = 0.0
        self._stuck: dict[int, tuple[float, float]] = {}

    def stick(self, channel: str, value: float, t_start: float) -> None:
        """From ``t_start`` on, ``channel`` stays at ``value`` whatever it is commanded (a jam)."""
        if channel not in self.names:
            raise ValueError(f"unknown servo {channel!r}; known: {', '.join(self.names)}")
        self._stuck[self.names.index(channel)] = (float(value), float(t_start))

    def step(self, command: np.ndarray) -> np.ndarray:
        """Advance one period with ``command`` (n, m) held; returns the deflections after it."""
        u = np.minimum(np.maximum(np.asarray(command, float), self.lo), self.hi)
        x, v = self.position, self.velocity
        a, b = self.ad, self.bd
        x_new = a[:, 0, 0] * x + a[:, 0, 1] * v + b[:, 0] * u
        v_new = a[:, 1, 0] * x + a[:, 1, 1] * v + b[:, 1] * u
        # rate limit: the deflection moves at most rate * dt; position limits: the stops
        v_new = np.minimum(np.maximum(v_new, -self.rate), self.rate)
        x_new = np.minimum(np.maximum(x_new, x - self.rate * self.dt), x + self.rate * self.dt)
        at_stop = (x_new <= self.lo) | (x_new >= self.hi)
        x_new = np.minimum(np.maximum(x_new, self.lo), self.hi)
        v_new = np.where(at_stop, 0.0, v_new)
        self.t += self.dt
        for j, (value, t_start) in self._stuck.items():
            if self.t >= t_start:
                x_new[:, j], v_new[:, j] = value, 0.0
        self.position, self.velocity = x_new, v_new
        return x_new


class TransferFunction:
    """A proper SISO transfer function num(s)/den(s) on each of m channels for n trials,
    exactly discretised (ZOH); ``step(u (n, m)) -> y (n, m)``, output after the period.

    ``input_limits`` clip the command first (a throttle lives in [0, 1])."""

    def __init__(self, num, den, dt: float, channels: int = 1, input_limits: tuple[float, float] = (-np.inf, np.inf)):
        if not dt > 0:
            raise ValueError(f"transfer function period dt must be > 0 s, got {dt}")
        a, b, c, d = scipy.signal.tf2ss(np.asarray(num, float), np.asarray(den, float))
        self.ad, bd = _zoh(a, b, dt)
        self.bd = bd[:, 0]
        self.c, self.d = c[0], float(d[0, 0])
        self.dc_gain = float(np.polyval(num, 0.0) / np.polyval(den, 0.0))
        self.channels = channels
        self.lo, self.hi = input_limits
        self.reset(1)

    def reset(self, n: int, steady_input: np.ndarray | float = 0.0) -> None:
        """States at the steady state of a constant input (n, m) (default zero)."""
        u = np.broadcast_to(np.asarray(steady_input, float), (n, self.channels))
        nx = self.ad.shape[0]
        # x* = (I - Ad)^-1 Bd u
        x_unit = np.linalg.solve(np.eye(nx) - self.ad, self.bd)
        self.x = u[:, :, None] * x_unit  # (n, m, nx)

    def step(self, u: np.ndarray) -> np.ndarray:
        u = np.minimum(np.maximum(np.asarray(u, float), self.lo), self.hi)
        x = self.x
        x_new = u[:, :, None] * self.bd
        for j in range(x.shape[2]):  # element-wise Ad x: each row independent of the batch size
            x_new = x_new + x[:, :, j:j + 1] * self.ad[:, j]
        self.x = x_new
        return (x_new * self.c).sum(axis=2) + self.d * u
