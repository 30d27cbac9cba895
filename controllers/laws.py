"""Per-channel control laws for perturbed double integrators e'' = v + d (P4 Eq. 4).

Each law maps the tracking error e and its rate e' of c channels (n, c) to a virtual
acceleration v (n, c): m/s^2 for position channels, rad/s^2 for attitude channels.  The
cascade (:mod:`controllers.cascade`) turns those into thrust, desired attitude and torques.
All laws are discretised with forward Euler at the control period ``dt``; a law's internal
states only advance where ``active`` is true (channels that the perching phase switches off
hold their state).

Gains come from one shared per-channel tuning (:class:`controllers.tuning.ChannelTuning`):
natural frequency wn and damping zeta by P4's own PD analogy (k1 = wn^2, k2 = 2 zeta wn), and
the disturbance bounds D (|d|) and C (|d'|).  Every law derives its constants from these by
the rule in its docstring, so no controller gets hand-tuning the others do not.
"""

from __future__ import annotations

import numpy as np

from .blocks import SlidingModeDisturbanceObserver, sat, sig


def _positive(name: str, law: str, value: np.ndarray) -> np.ndarray:
    value = np.asarray(value, float)
    if not np.all(np.isfinite(value)) or np.any(value <= 0):
        raise ValueError(f"{law}: gain {name} must be finite and > 0, got {value.tolist()}")
    return value


class ChannelLaw:
    """Base: stateless by default."""

    name = "law"

    def __init__(self, dt: float):
        if not dt > 0:
            raise ValueError(f"{self.name}: control period dt must be > 0, got {dt}")
        self.dt = float(dt)

    def reset(self, n: int) -> None:
        """Clear internal state for n trials."""

    def __call__(self, e: np.ndarray, de: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def advance(self, v_applied: np.ndarray, active: np.ndarray) -> None:
        """Advance internal states one period, given the virtual input actually applied."""

    def diagnostics(self) -> dict[str, np.ndarray]:
        return {}


class SOCCLaw(ChannelLaw):
    """Second-order continuous control (Bhat & Bernstein homogeneous law, P4 ref. 43):

        v = -k1 sig(e)^a1 - k2 sig(e')^a2,   a2 in (0, 1), a1 = a2 / (2 - a2)

    P4's gain selection keeps the PD analogy k1 = wn^2, k2 = 2 zeta wn with the fractional
    powers (1/2, 2/3).  Finite-time stable for the unperturbed double integrator.
    """

    name = "socc"

    def __init__(self, k1, k2, dt: float, alpha2: float = 2.0 / 3.0):
        super().__init__(dt)
        self.k1 = _positive("k1", self.name, k1)
        self.k2 = _positive("k2", self.name, k2)
        if not 0.0 < alpha2 < 1.0:
            raise ValueError(f"{self.name}: alpha2 must be in (0, 1), got {alpha2}")
        self.alpha2 = float(alpha2)
        self.alpha1 = self.alpha2 / (2.0 - self.alpha2)

    def nominal(self, e: np.ndarray, de: np.ndarray) -> np.ndarray:
        return -self.k1 * sig(e, self.alpha1) - self.k2 * sig(de, self.alpha2)

    def __call__(self, e, de):
        return self.nominal(e, de)


class ASOCCLaw(SOCCLaw):
    """Adaptive SOCC (P4's proposed law): the SOCC nominal part plus the compensation of a
    finite-time disturbance observer with adaptive gain (:class:`SlidingModeDisturbanceObserver`):

        v = v_nom - d_hat

    Gains: k1, k2 as SOCC; observer gain ceiling k_max = 2 D, boundary layer eps = k_max /
    omega_o (the observer's linear bandwidth in the layer is at most omega_o), adaptation rate
    gamma = 2 omega_o.
    """

    name = "asocc"

    def __init__(self, k1, k2, gamma, k_max, eps, dt: float, alpha2: float = 2.0 / 3.0):
        super().__init__(k1, k2, dt, alpha2)
        self.observer = SlidingModeDisturbanceObserver(
            _positive("gamma", self.name, gamma), _positive("k_max", self.name, k_max),
            _positive("eps", self.name, eps), dt)

    def reset(self, n):
        self.observer.reset(n)

    def __call__(self, e, de):
        return self.nominal(e, de) - self.observer.estimate(de)

    def advance(self, v_applied, active):
        self.observer.advance(v_applied, active)

    def diagnostics(self):
        o = self.observer
        return {"d_hat": o.d_hat, "k_hat": o.k_hat, "sigma": o.sigma}


class STSMCLaw(ChannelLaw):
    """Super-twisting sliding-mode control (P4 ref. 51) on the surface s = e' + lam e:

        v = -lam e' - k1 sig(s)^(1/2) + w,   w' = -k2 sign(s)

    lam = wn (the sliding dynamics e' = -lam e converge at the channel's bandwidth) and Levant's
    differentiator tuning k1 = 1.5 sqrt(C), k2 = 1.1 C (REFERENCE s.4.3) from the disturbance
    rate bound C.
    """

    name = "stsmc"

    def __init__(self, lam, k1, k2, dt: float):
        super().__init__(dt)
        self.lam = _positive("lam", self.name, lam)
        self.k1 = _positive("k1", self.name, k1)
        self.k2 = _positive("k2", self.name, k2)
        self.w = self.s = None

    def reset(self, n):
        self.w = np.zeros((n, self.lam.shape[0]))
        self.s = np.zeros_like(self.w)

    def __call__(self, e, de):
        self.s = de + self.lam * e
        return -self.lam * de - self.k1 * sig(self.s, 0.5) + self.w

    def advance(self, v_applied, active):
        self.w = np.where(active, self.w - self.dt * self.k2 * np.sign(self.s), self.w)

    def diagnostics(self):
        return {"s": self.s, "w": self.w}


class TSMCLaw(ChannelLaw):
    """Nonsingular terminal sliding-mode control (Feng, Yu & Man 2002; P4 ref. 55):

        s = e + (1/beta) sig(e')^(p/q),   1 < p/q < 2
        v = -beta (q/p) sig(e')^(2 - p/q) - (D + eta) sat(s / eps)

    p/q = 5/3; beta = wn^(p/q), so that on s = 0 the error obeys e' = -sig(beta e)^(q/p), whose
    rate at |e| = 1 is wn; switching gain D + eta with eta = 0.1 D; boundary layer on s of
    width (D + eta) / (4 wn)^2, so that its linear stiffness is (4 wn)^2.
    """

    name = "tsmc"

    def __init__(self, beta, switching, eps, dt: float, p_over_q: float = 5.0 / 3.0):
        super().__init__(dt)
        self.beta = _positive("beta", self.name, beta)
        self.switching = _positive("switching", self.name, switching)
        self.eps = _positive("eps", self.name, eps)
        if not 1.0 < p_over_q < 2.0:
            raise ValueError(f"{self.name}: p_over_q must be in (1, 2), got {p_over_q}")
        self.r = float(p_over_q)
        self.s = None

    def reset(self, n):
        self.s = np.zeros((n, self.beta.shape[0]))

    def __call__(self, e, de):
        self.s = e + sig(de, self.r) / self.beta
        return -self.beta / self.r * sig(de, 2.0 - self.r) - self.switching * sat(self.s, self.eps)

    def diagnostics(self):
        return {"s": self.s}


class APIDLaw(ChannelLaw):
    """Adaptive PID (P4 ref. 35): v = -Kp e - Ki int(e) - Kd e', with gradient-type gain
    adaptation and leakage toward the base gains,

        Kp' = gp e^2 - lk (Kp - Kp0),  Kd' = gd e'^2 - lk (Kd - Kd0),  K in [K0, 3 K0]

    Base gains from the PD analogy: Kp0 = wn^2, Kd0 = 2 zeta wn, Ki = wn^3 / 10; gp = gd = 2,
    lk = 0.5 1/s.  The integral is clamped (anti-windup) at D / Ki.
    """

    name = "apid"

    def __init__(self, kp, ki, kd, dt: float, gamma: float = 2.0, leak: float = 0.5, i_limit=None):
        super().__init__(dt)
        self.kp0 = _positive("kp", self.name, kp)
        self.ki = _positive("ki", self.name, ki)
        self.kd0 = _positive("kd", self.name, kd)
        if not (gamma > 0 and leak > 0):
            raise ValueError(f"{self.name}: gamma and leak must be > 0, got {gamma}, {leak}")
        self.gamma, self.leak = float(gamma), float(leak)
        self.i_limit = np.full_like(self.kp0, np.inf) if i_limit is None else _positive("i_limit", self.name, i_limit)
        self.kp = self.kd = self.integral = self.e = self.de = None

    def reset(self, n):
        c = self.kp0.shape[0]
        self.kp = np.tile(self.kp0, (n, 1))
        self.kd = np.tile(self.kd0, (n, 1))
        self.integral = np.zeros((n, c))
        self.e = np.zeros((n, c))
        self.de = np.zeros((n, c))

    def __call__(self, e, de):
        self.e, self.de = e, de
        return -self.kp * e - self.ki * self.integral - self.kd * de

    def advance(self, v_applied, active):
        dt = self.dt
        kp = np.clip(self.kp + dt * (self.gamma * self.e**2 - self.leak * (self.kp - self.kp0)), self.kp0, 3 * self.kp0)
        kd = np.clip(self.kd + dt * (self.gamma * self.de**2 - self.leak * (self.kd - self.kd0)), self.kd0, 3 * self.kd0)
        integral = np.clip(self.integral + dt * self.e, -self.i_limit, self.i_limit)
        self.kp = np.where(active, kp, self.kp)
        self.kd = np.where(active, kd, self.kd)
        self.integral = np.where(active, integral, self.integral)

    def diagnostics(self):
        return {"kp": self.kp, "kd": self.kd}
