"""Finite-time disturbance observer with an adaptive gain (the ASOCC observer of P4).

P4's Eqs. (8)-(9) survive only as words: an auxiliary variable, an adaptive gain that "begins
at zero and rises steadily, eventually reaching a constant value", a Lyapunov function with
the "observer gain estimation error", and boundary-layer smoothing.  Our reconstruction is the
integral sliding-mode observer for a perturbed double integrator e'' = v + d:

    sigma = e' - xi,        xi' = v + d_hat          (auxiliary variable)
    d_hat = k_hat sat(sigma / eps)                  (boundary-layer sign)
    k_hat' = gamma |sigma|,  k_hat in [0, k_max]

so that sigma' = d - d_hat.  With V = sigma^2/2 + (k_hat - k*)^2 / (2 gamma) and k* > |d|,
V' = sigma d - k* |sigma| <= -(k* - |d|) |sigma| (outside the layer): sigma reaches the layer
in finite time and d_hat tracks d to within the layer's width.  The gain starts at zero and
rises while sigma is nonzero, then settles (P4 Fig. 4c); k_max caps its drift under noise.
Inside the layer the observer is linear with bandwidth k_hat / eps, which must stay below the
actuator's (the tuning sets eps = k_max / omega_o).
"""

from __future__ import annotations

import numpy as np

from .signals import sat


class SlidingModeDisturbanceObserver:
    """Batch observer for c channels.  ``update`` returns the disturbance estimate (n, c)."""

    def __init__(self, gamma: np.ndarray, k_max: np.ndarray, eps: np.ndarray, dt: float):
        self.gamma = np.asarray(gamma, float)
        self.k_max = np.asarray(k_max, float)
        self.eps = np.asarray(eps, float)
        self.dt = float(dt)
        self.xi = self.k_hat = self.sigma = self.d_hat = None

    def reset(self, n: int, de0: np.ndarray | None = None) -> None:
        c = self.gamma.shape[0]
        self.xi = np.zeros((n, c)) if de0 is None else np.array(de0, float)
        self.k_hat = np.zeros((n, c))
        self.sigma = np.zeros((n, c))
        self.d_hat = np.zeros((n, c))

    def estimate(self, de: np.ndarray) -> np.ndarray:
        """d_hat from the measured error rate de (n, c), before the control is applied."""
        self.sigma = de - self.xi
        self.d_hat = self.k_hat * sat(self.sigma, self.eps)
        return self.d_hat

    def advance(self, v_applied: np.ndarray, active: np.ndarray | bool = True) -> None:
        """Integrate over one control period with the virtual input that was applied."""
        k_new = np.minimum(self.k_hat + self.dt * self.gamma * np.abs(self.sigma), self.k_max)
        xi_new = self.xi + self.dt * (v_applied + self.d_hat)
        self.k_hat = np.where(active, k_new, self.k_hat)
        self.xi = np.where(active, xi_new, self.xi)
