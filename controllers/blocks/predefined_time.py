"""Predefined-time building blocks of P0 (Sec. 3): reference model, disturbance observer and
sliding-mode control, all on the one predefined-time vector field.

P0 Lemma 2 (equations lost; reconstructed from the surviving text and checked with the
integral rule of REFERENCE 4.1): if V' <= -(2 / (rho T)) (2 V + V^(1 - rho/2) + V^(1 + rho/2))
with rho in (0, 1), V settles before T whatever V(0).  Writing 2V + V^(1-a) + V^(1+a) =
V^(1-a) (1 + V^a)^2 with a = rho/2, the settling time from V0 is exactly

    t_s(V0) = T V0^(rho/2) / (1 + V0^(rho/2))  <  T.

For an error vector e with V = e^T e / 2 the field that achieves it with equality is

    e' = -phi(e),   phi(e) = (1 / (rho T)) (2 + V^(-rho/2) + c V^(rho/2)) e,

with c = 1 (P0 writes c = 14^(rho/2) in its observers and inner laws to aggregate its 14
Lyapunov terms; c >= 1 only shortens the settling).  Arrays are (n, k): n trials, a vector of
k channels per trial (P0's x1 = (y, h) is one vector, V over it).  Blocks integrate with forward
Euler at the control period, so their settling holds up to the sampling (a residual of order
dt^(1/rho) near zero).
"""

from __future__ import annotations

import numpy as np


def _check(rho: float, period: float, name: str) -> None:
    if not 0.0 < rho < 1.0:
        raise ValueError(f"{name}: rho must be in (0, 1), got {rho}")
    if not period > 0:
        raise ValueError(f"{name}: predefined time must be > 0 s, got {period}")


def pt_field(e: np.ndarray, period: float, rho: float, c: float = 1.0, floor: float = 0.0) -> np.ndarray:
    """phi(e) (n, k) of the module doc: e' = -phi(e) settles before ``period`` seconds.

    ``floor`` > 0 caps the gain of the V^(-rho/2) term at its value for |e| = floor: a boundary
    layer, like sat() for sign(), that keeps a sampled loop with actuator lag and rate limits
    from chattering; the error then settles into |e| ~ floor within the predefined time and
    converges exponentially inside it (default 0: the exact field)."""
    v = 0.5 * (e * e).sum(axis=1, keepdims=True)
    safe = np.maximum(v, max(0.5 * floor * floor, 1e-300))
    gain = (2.0 + np.where(v > 0, safe ** (-0.5 * rho), 0.0) + c * safe ** (0.5 * rho)) / (rho * period)
    return gain * e


def settling_time(e0: np.ndarray, period: float, rho: float) -> np.ndarray:
    """Exact settling time (n,) s of e' = -pt_field(e) from e0 (n, k) (module doc)."""
    w = (0.5 * (e0 * e0).sum(axis=1)) ** (0.5 * rho)
    return period * w / (1.0 + w)


class PredefinedTimeReferenceModel:
    """P0 Eq. (15): x_r' = phi(e_r) + k_r tanh(e_r / eps), e_r = x_d - x_r.

    Tracks a command x_d (n, k) whose rate is below k_r, reaching a neighbourhood of it within
    ``period`` and handing out x_r and its derivative without differentiating x_d.
    """

    def __init__(self, period: float, rho: float = 0.4, k_r: float = 0.0, eps: float = 0.01, dt: float = 0.01,
                 floor: float = 0.0, rate_limit: float | np.ndarray = np.inf):
        _check(rho, period, "reference model")
        self.period, self.rho, self.k_r, self.eps, self.dt = float(period), float(rho), float(k_r), float(eps), float(dt)
        self.floor = float(floor)
        self.rate_limit = np.asarray(rate_limit, float)  # |x_r'| cap: command shaping (default none)
        self.x = self.rate = None

    def reset(self, x0: np.ndarray) -> None:
        self.x = np.array(x0, float)
        self.rate = np.zeros_like(self.x)

    def __call__(self, x_d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(x_r, x_r') after one period with the command ``x_d``."""
        e = x_d - self.x
        self.rate = pt_field(e, self.period, self.rho, floor=self.floor) + self.k_r * np.tanh(e / self.eps)
        self.rate = np.minimum(np.maximum(self.rate, -self.rate_limit), self.rate_limit)
        self.x = self.x + self.dt * self.rate
        return self.x, self.rate


class PredefinedTimeDisturbanceObserver:
    """P0 Eq. (21) for x' = f(x) + g(x) u + d:

        x_hat' = f + g u + d_hat,   d_hat = phi_c(x - x_hat) + k_d tanh((x - x_hat) / eps)

    with c = ``aggregation`` (P0: 14^(rho/2)); k_d above the disturbance bound.  ``update``
    takes the measured x and the known f + g u of the period and returns d_hat (n, k).
    """

    def __init__(self, period: float, rho: float = 0.4, k_d: float = 0.0, eps: float = 0.01, dt: float = 0.01,
                 aggregation: float = 1.0):
        _check(rho, period, "disturbance observer")
        self.period, self.rho, self.k_d, self.eps, self.dt = float(period), float(rho), float(k_d), float(eps), float(dt)
        self.c = float(aggregation)
        self.x_hat = self.d_hat = None

    def reset(self, x0: np.ndarray) -> None:
        self.x_hat = np.array(x0, float)
        self.d_hat = np.zeros_like(self.x_hat)

    def update(self, x: np.ndarray, known_rate: np.ndarray) -> np.ndarray:
        err = x - self.x_hat
        self.d_hat = pt_field(err, self.period, self.rho, self.c) + self.k_d * np.tanh(err / self.eps)
        self.x_hat = self.x_hat + self.dt * (known_rate + self.d_hat)
        return self.d_hat


class PredefinedTimeSlidingMode:
    """P0 Eqs. (24)-(30) for x' = f + g u + d with error e = x_d - x:

        s = e + theta_I,   theta_I' = theta = phi(e; T_c)
        u = g^-1 (x_d' - f - d_hat + theta + phi(s; T_s) + k s)

    On s = 0 the error obeys e' = -phi(e; T_c) and settles within T_c; s itself reaches zero
    within T_s.  ``__call__`` returns the control (n, k) for the period and advances theta_I.
    """

    def __init__(self, period_c: float, period_s: float, rho: float = 0.4, k: float | np.ndarray = 1.0,
                 dt: float = 0.01, floor: float = 0.0):
        _check(rho, period_c, "sliding mode (T_c)")
        _check(rho, period_s, "sliding mode (T_s)")
        self.tc, self.ts, self.rho, self.dt = float(period_c), float(period_s), float(rho), float(dt)
        self.floor = float(floor)
        self.k = np.asarray(k, float)
        if np.any(self.k <= 0):
            raise ValueError(f"sliding mode: k must be > 0, got {self.k.tolist()}")
        self.theta_i = self.s = None

    def reset(self, e0: np.ndarray) -> None:
        # theta_I(0) = -e(0) puts the system on the surface at t = 0, so the error follows the
        # predefined-time field from the start (P0 leaves theta_I(0) unstated)
        self.theta_i = -np.array(e0, float)
        self.s = np.zeros_like(self.theta_i)

    def __call__(self, e: np.ndarray, xd_rate: np.ndarray, f: np.ndarray, g: np.ndarray,
                 d_hat: np.ndarray) -> np.ndarray:
        theta = pt_field(e, self.tc, self.rho, floor=self.floor)
        self.s = e + self.theta_i
        u = (xd_rate - f - d_hat + theta + pt_field(self.s, self.ts, self.rho, floor=self.floor) + self.k * self.s) / g
        self.theta_i = self.theta_i + self.dt * theta
        return u
