"""Dryden turbulence after MIL-F-8785C, and the shaping-filter machinery it rests on.

A turbulence component is white noise of two-sided power spectral density S0 through a
strictly proper shaping filter H(s).  ``ShapedNoise`` discretises it exactly: on the grid
t_k = k dt the state obeys x_{k+1} = Ad x_k + xi_k with xi_k ~ N(0, Qd), Ad = e^{A dt} and
Qd = int_0^dt e^{A s} B S0 B^T e^{A^T s} ds (Van Loan's matrix exponential), so the sampled
process has exactly the continuous process' statistics, at any dt, and its stationary
variance is (1/2 pi) int S0 |H(j w)|^2 dw.  States start from the stationary distribution.

MIL-F-8785C low-altitude Dryden (REFERENCE 1.1; h in ft, h < 1000 ft):

    L_w = h,  L_u = L_v = h / (0.177 + 0.000823 h)^1.2
    sigma_w = 0.1 W20,  sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4
    H_u = sigma_u sqrt(2 L_u / (pi V)) / (1 + (L_u / V) s)
    H_v = sigma_v sqrt(L_v / (pi V)) (1 + sqrt(3) (L_v / V) s) / (1 + (L_v / V) s)^2,  H_w alike

driven by white noise of S0 = pi (so that each component's variance is sigma^2).  W20 is the
wind speed at 20 ft (15 kt light, 30 kt moderate, 45 kt severe).  The filters' airspeed V and
altitude h are frozen at construction (the frozen-turbulence hypothesis at the nominal
approach speed; the altitude dependence along a glide path is not followed).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg
import scipy.signal

from .base import FT, GridStepper, WindField, to_world

KNOT = 0.514444  # m/s per kt


class ShapedNoise:
    """White noise of two-sided PSD ``s0`` through H(s) = num(s) / den(s), exactly sampled.

    Batch-first: ``reset(normals)`` takes each trial's standard normal draws (n, K, nx) and
    ``step()`` advances all trials one grid period, returning the outputs (n,).
    """

    def __init__(self, num, den, s0: float, dt: float):
        a, b, c, d = scipy.signal.tf2ss(np.atleast_1d(num).astype(float), np.atleast_1d(den).astype(float))
        if np.any(np.abs(d) > 0):
            raise ValueError("shaping filter must be strictly proper (white noise through D has infinite variance)")
        nx = a.shape[0]
        # Van Loan: expm([[-A, B S0 B^T], [0, A^T]] dt) = [[., F12], [0, F22]]; Ad = F22^T, Qd = Ad F12
        m = np.zeros((2 * nx, 2 * nx))
        m[:nx, :nx] = -a
        m[:nx, nx:] = s0 * (b @ b.T)
        m[nx:, nx:] = a.T
        f = scipy.linalg.expm(m * dt)
        self.ad = f[nx:, nx:].T
        self.qd = self.ad @ f[:nx, nx:]
        self.qd = 0.5 * (self.qd + self.qd.T)
        self.c = c[0]
        self.nx = nx
        # stationary state covariance: P = Ad P Ad^T + Qd
        self.p_stationary = scipy.linalg.solve_discrete_lyapunov(self.ad, self.qd)
        self.variance = float(self.c @ self.p_stationary @ self.c)
        self._chol_q = _psd_sqrt(self.qd)
        self._chol_p = _psd_sqrt(self.p_stationary)
        self.x = np.zeros((0, nx))

    def reset(self, initial_normals: np.ndarray, normals: np.ndarray) -> None:
        """Stationary initial states from ``initial_normals`` (n, nx); ``normals`` (n, K, nx)
        drive the K steps that follow."""
        self.x = _mat_rows(self._chol_p, initial_normals)
        self._normals = normals
        self._k = 0

    def output(self) -> np.ndarray:
        return (self.x * self.c).sum(axis=1)

    def step(self) -> np.ndarray:
        if self._k >= self._normals.shape[1]:
            raise ValueError(f"turbulence sampled past the duration it was reset for ({self._k} steps)")
        self.x = _mat_rows(self.ad, self.x) + _mat_rows(self._chol_q, self._normals[:, self._k])
        self._k += 1
        return self.output()


def _psd_sqrt(q: np.ndarray) -> np.ndarray:
    """A square root S with S S^T = q for a symmetric positive semi-definite q."""
    w, v = np.linalg.eigh(q)
    return v * np.sqrt(np.maximum(w, 0.0))


def _mat_rows(m: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Rows of x (n, k) mapped by m (k, k): element-wise, so each row is independent of n."""
    out = np.zeros_like(x)
    for j in range(m.shape[1]):
        out = out + x[:, j:j + 1] * m[:, j]
    return out


def dryden_low_altitude(altitude_m: float, w20_mps: float) -> dict[str, float]:
    """MIL-F-8785C low-altitude scale lengths (m) and intensities (m/s) at ``altitude_m``
    (clamped to 10..1000 ft, the low-altitude model's range), W20 in m/s."""
    h = float(np.clip(altitude_m / FT, 10.0, 1000.0))
    k = 0.177 + 0.000823 * h
    sigma_w = 0.1 * w20_mps
    return {"L_u": h / k**1.2 * FT, "L_v": h / k**1.2 * FT, "L_w": h * FT,
            "sigma_u": sigma_w / k**0.4, "sigma_v": sigma_w / k**0.4, "sigma_w": sigma_w}


def dryden_filters(L_u, L_v, L_w, sigma_u, sigma_v, sigma_w, airspeed: float) -> list[tuple]:
    """(num, den) of H_u, H_v, H_w (REFERENCE 1.1) for S0 = pi, SI units."""
    v = float(airspeed)
    if not v > 0:
        raise ValueError(f"Dryden airspeed must be > 0 m/s, got {airspeed}")
    tu, tv, tw = L_u / v, L_v / v, L_w / v
    hu = ([sigma_u * np.sqrt(2 * L_u / (np.pi * v))], [tu, 1.0])
    hv = (sigma_v * np.sqrt(L_v / (np.pi * v)) * np.array([np.sqrt(3) * tv, 1.0]), [tv * tv, 2 * tv, 1.0])
    hw = (sigma_w * np.sqrt(L_w / (np.pi * v)) * np.array([np.sqrt(3) * tw, 1.0]), [tw * tw, 2 * tw, 1.0])
    return [hu, hv, hw]


class DrydenTurbulence(WindField):
    """MIL-F-8785C low-altitude Dryden turbulence (module doc), world frame.

    u along ``heading_rad`` (the mean wind's direction), v to its right, w down, each from its
    own shaping filter with independent noise; sampled every ``dt`` s.
    """

    def __init__(self, altitude_m: float, airspeed_mps: float, w20_mps: float = 15 * KNOT,
                 heading_rad: float = 0.0, dt: float = 0.01):
        self.params = dryden_low_altitude(altitude_m, w20_mps)
        self.heading = float(heading_rad)
        self.dt = float(dt)
        self.axes = [ShapedNoise(num, den, np.pi, dt) for num, den in dryden_filters(**self.params, airspeed=airspeed_mps)]

    @property
    def sigmas(self) -> np.ndarray:
        """Stationary standard deviations (3,) m/s of u, v, w of the discretised process."""
        return np.sqrt([ax.variance for ax in self.axes])

    def reset(self, rngs, duration_s):
        self.n = len(rngs)
        steps = int(np.ceil(duration_s / self.dt)) + 1
        children = [r.spawn(len(self.axes)) for r in rngs]  # one stream per trial and axis
        for i, ax in enumerate(self.axes):
            draws = [c[i].standard_normal((steps + 1, ax.nx)) for c in children]
            ax.reset(np.stack([d[0] for d in draws]), np.stack([d[1:] for d in draws]))
        self.clock = GridStepper(self.dt)
        self._uvw = [ax.output() for ax in self.axes]

    def __call__(self, t, positions_world):
        for _ in range(self.clock.steps_to(t)):
            self._uvw = [ax.step() for ax in self.axes]
        u, v, w = self._uvw
        return to_world(u, v, w, self.heading)
