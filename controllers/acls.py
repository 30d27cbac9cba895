"""P0's automatic carrier landing system (Sec. 4): a five-loop cascade on one sliding-mode law.

Registered as ``ftc``, ``ptc``, ``ptc_dob``, ``ptc_dobp`` (controllers/__init__.py) and flown
by the carrier tasks (tasks/carrier.py).  With P0's own predefined times the cascade is unstable
on the A-4 with P0's servo limits: a predefined-time field's gain never falls below 4 / (rho T)
per term (1.7 /s for the 12 s guidance loop), and P0's times leave the loops' bandwidths within
a factor of 1.5-2 of each other, too close for a four-level cascade with a 30 deg bank limit and
40 deg/s surface rates.  Measured on carrier.experiment2 without wind (``mjctl run
carrier.experiment2 --controller ptc --gain time_scale=S --set wind.enabled=false``): S = 1 the
lateral error grows to 300 m, S = 2 crashes, S = 3 lands with a +-1.2 m lateral oscillation,
S = 5 converges smoothly.  Every predefined time is therefore P0's x ``P0_TIME_SCALE`` = 5, a
documented deviation: Experiment 1's errors converge inside the scaled bounds (5-22 s), but
P0's claim of convergence within 10-12 s (position) and 5 s (V, alpha, beta) is not reproduced.

    guidance      (y, h) path errors      -> course and flight-path commands (chi_d, gamma_d)
    heading       chi                     -> bank command mu_d
    attitude      (alpha, beta, mu)       -> body-rate commands (p_d, q_d, r_d)
    rate + DLC    (gamma, p, q, r)        -> flap (direct lift), aileron, elevator, rudder
    APCS          V                       -> throttle

Every loop is a first-order system x' = f + g u + d with the nominal f, g of P0's model
(its Eqs. 41-46 and Appendix A, wind-axis flight mechanics in NED/FRD: REFERENCE 2.1 and any
flight-dynamics text), closed by one law per variant:

    ptc       predefined-time SMC (controllers.blocks.PredefinedTimeSlidingMode), rho = 0.4
    ptc_dob   + predefined-time disturbance observers d_hat in the loops of DOB_LOOPS (y, h, V)
    ptc_dobp  + FFRLS AR(5) prediction of d_hat, fused over 10 steps (d_cp replaces d_hat)
    ftc       finite-time SMC of the same structure: s = e + int k1 sig(e)^a, u = g^-1(x_d' - f +
              k1 sig(e)^a + k2 sig(s)^a + k s), a = 0.6, with k1 = k2 = 1 / (T (1 - a)): the
              finite-time bound from a unit error equals the loop's predefined time T (the same
              "same bound" procedure for every loop)

Commands between loops go through predefined-time reference models (T_r = 3 s, P0 Sec. 5.1),
which also give their derivatives.  Predefined times (P0 Sec. 5.1): guidance y 12 s, h 10 s;
heading 8 s; attitude 6 s; flight path 6 s, body rates 4 s; APCS 8 s; observers and reference
models 3 s; the loops use them times P0_TIME_SCALE (STATUS above).  The
angle of attack is held at its reference (the approach AoA), sideslip at zero; the flap moves
the flight path directly (DLC), so the attitude stays nearly constant.

Observation (n, ...): ``V alpha beta gamma chi mu p q r`` (frames.wind_axes_state) and
``cross_track`` (m, right of the path positive) and ``altitude`` (m); reference: ``h``, ``h_rate``,
``cross_rate`` (the path's own cross-track velocity, e.g. the moving deck's), ``chi_path``,
``V``, ``alpha`` (n,) arrays.  Output (n, 5): flap, elevator, aileron, rudder (rad), throttle (0..1).
"""

from __future__ import annotations

import numpy as np

from mjctl import frames
from mjctl.aero.fixedwing import FixedWingCoefficients

from .blocks import (
    FFRLSPredictor,
    PredefinedTimeDisturbanceObserver,
    PredefinedTimeReferenceModel,
    PredefinedTimeSlidingMode,
)
from .blocks.signals import sig

RHO = 0.4
P0_TIMES = {"y": 12.0, "h": 10.0, "chi": 8.0, "attitude": 6.0, "gamma": 6.0, "rates": 4.0, "V": 8.0}  # P0 Sec. 5.1
P0_TIME_SCALE = 5.0  # the module doc says why (P0's own times are unstable here)
TIMES = {key: P0_TIME_SCALE * v for key, v in P0_TIMES.items()}
T_REF = T_OBS = 3.0
FTC_POWER = 0.6
G = 9.81
# limits on the commands passed between loops: what the airframe can follow (our choice; P0
# does not say), so that a loop never asks its inner loop for more than it can give
MU_MAX = np.deg2rad(30.0)
GAMMA_SPAN = np.deg2rad(6.0)  # flight-path commands within +-6 deg of the path's
RATE_MAX = np.array([0.6, 0.25, 0.25])  # p, q, r, rad/s
# command shaping: the rates at which the reference models may move the inner loops' commands
REF_RATE_MAX = {"gamma": 0.05, "chi": 0.08, "mu": np.deg2rad(15.0), "rates": np.array([1.0, 0.3, 0.3])}
# the loops that observe (and predict) their disturbance.  P0 Appendix A puts disturbances in
# the guidance (d_1: the wind itself), heading (d_chi), flight-path (d_gamma) and speed (d_V)
# channels.  Measured here (carrier.experiment2, 4 seeds, ptc_dob; `python -c "import
# mjctl.controllers.acls as a; a.DOB_LOOPS = ('y','h','V','gamma'); from mjctl import study;
# print(study.compare('carrier.experiment2', ['ptc_dob'], 4, out_dir='/tmp/d'))"`): with y, h, V
# the longitudinal / lateral ME is 0.61 / 2.77 m; adding gamma, 1.37 m longitudinal; adding chi,
# 13.0 m lateral and 2 of 4 crashed: their fast estimates of turbulence feed the inner loops
DOB_LOOPS = ("y", "h", "V")
# boundary layers of the predefined-time fields (pt_field's floor), per loop, in its units
FLOORS = {"y": 1.0, "h": 1.0, "chi": 0.05, "attitude": 0.05, "gamma": 0.02, "rates": 0.05, "V": 1.0}


def _unit(x):
    return np.minimum(np.maximum(x, -1.0), 1.0)


class _FiniteTimeSlidingMode:
    """FTC's law with the interface of PredefinedTimeSlidingMode (module doc)."""

    def __init__(self, period: float, k: float, dt: float, a: float = FTC_POWER):
        self.k1 = self.k2 = 1.0 / (period * (1.0 - a))
        self.k, self.a, self.dt = k, a, dt
        self.theta_i = self.s = None

    def reset(self, e0):
        self.theta_i = -np.array(e0, float)
        self.s = np.zeros_like(self.theta_i)

    def __call__(self, e, xd_rate, f, g, d_hat):
        theta = self.k1 * sig(e, self.a)
        self.s = e + self.theta_i
        u = (xd_rate - f - d_hat + theta + self.k2 * sig(self.s, self.a) + self.k * self.s) / g
        self.theta_i = self.theta_i + self.dt * theta
        return u


class _Loop:
    """One loop: law + optional observer (+ predictor) for k channels, x' = f + g u + d."""

    def __init__(self, period: float, k: int, dt: float, law: str, dob: bool, predictor: bool, floor: float = 0.0):
        self.k, self.dt, self.dob, self.predictor = k, dt, dob, predictor
        # the linear gain k of the law scales with the loop's predefined time, like the field's
        # own linear term 2 / (rho T): one k for all loops (0.5 /s before) made every loop about
        # equally fast whatever its T, and the lateral cascade (y -> chi -> mu) oscillated
        gain = 1.0 / (RHO * period)
        self.law = (PredefinedTimeSlidingMode(period, period, RHO, k=gain, dt=dt, floor=floor) if law != "ftc"
                    else _FiniteTimeSlidingMode(period, gain, dt))
        self.observer = PredefinedTimeDisturbanceObserver(T_OBS, RHO, k_d=0.0, eps=0.05, dt=dt,
                                                          aggregation=14 ** (RHO / 2))
        self.ffrls = FFRLSPredictor(order=5, horizon=10, forgetting=0.98)
        self.d_comp = None

    def reset(self, e0: np.ndarray, x0: np.ndarray) -> None:
        self.law.reset(e0)
        self.observer.reset(x0)
        self.ffrls.reset(e0.shape[0], self.k)
        self.d_hat = np.zeros_like(e0)  # the observer's estimate
        self.d_comp = np.zeros_like(e0)  # what the law compensates: d_hat, or its FFRLS fusion
        self._known = None

    def control(self, x, x_d, xd_rate, f, g):
        """u (n, k) for this period; g is (n, k) (diagonal) here."""
        if self.dob and self._known is not None:
            self.d_hat = self.observer.update(x, self._known)
            self.d_comp = self.ffrls.update(self.d_hat) if self.predictor else self.d_hat
        self._theta_prev = self.law.theta_i.copy()
        u = self.law(x_d - x, xd_rate, f, g, self.d_comp)
        return u

    def saturated(self, mask: np.ndarray) -> None:
        """Anti-windup: where the command this loop produced was clipped (n, k), its
        integral state does not advance this period (conditional integration)."""
        self.law.theta_i = np.where(mask, self._theta_prev, self.law.theta_i)

    def applied(self, f, g, u):
        """The known rate f + g u of the control actually applied (for the observer)."""
        self._known = f + g * u


class ACLSCascade:
    """P0's ACLS for n aircraft (module doc); ``params`` is the aircraft's params.toml."""

    def __init__(self, name: str, params: dict, dt: float, law: str = "ptc", dob: bool = False,
                 predictor: bool = False, times: dict[str, float] | None = None):
        if law not in ("ptc", "ftc"):
            raise ValueError(f"ACLS law must be 'ptc' or 'ftc', got {law!r}")
        self.name, self.dt = name, float(dt)
        self.k = FixedWingCoefficients.from_dict(params["aero"])
        v = params["vehicle"]
        self.mass, self.t_max = float(v["mass_kg"]), float(v["thrust_max_n"])
        jx, jy, jz = v["inertia_frd_kgm2"]
        jxz = float(v.get("jxz_frd_kgm2", 0.0))
        self.inertia = np.array([[jx, 0.0, -jxz], [0.0, jy, 0.0], [-jxz, 0.0, jz]])
        self.inertia_inv = np.linalg.inv(self.inertia)
        s = params["surfaces"]
        self.lo = np.array([s["flap"][0], s["elevator"][0], s["aileron"][0], s["rudder"][0], 0.0])
        self.hi = np.array([s["flap"][1], s["elevator"][1], s["aileron"][1], s["rudder"][1], 1.0])
        self.times = {**TIMES, **(times or {})}
        mk = lambda key, k: _Loop(self.times[key], k, self.dt, law, dob and key in DOB_LOOPS, predictor,  # noqa: E731
                                  floor=FLOORS[key])
        self.loops = {"chi": mk("chi", 1), "att": mk("attitude", 3), "gamma": mk("gamma", 1), "rates": mk("rates", 3),
                      "V": mk("V", 1)}
        self.guid_h = mk("h", 1)
        self.guid_y = mk("y", 1)
        self.refs = {key: PredefinedTimeReferenceModel(T_REF, RHO, k_r=0.0, dt=self.dt, floor=FLOORS[loop],
                                                       rate_limit=REF_RATE_MAX[key])
                     for key, loop in (("gamma", "gamma"), ("chi", "chi"), ("mu", "attitude"), ("rates", "rates"))}
        self.n = 0
        self._diag: dict[str, np.ndarray] = {}
        # the command already applied at the start (a task's approach trim: params["trim"])
        self.trim_command = np.asarray(params.get("trim", {}).get("command", np.zeros(5)), float)
        self.gains = {"law": law, "dob": dob, "predictor": predictor, "times_s": dict(self.times), "rho": RHO,
                      "T_ref_s": T_REF, "T_obs_s": T_OBS}

    def reset(self, n: int, commands: np.ndarray | None = None) -> None:
        """Initialise for n aircraft; ``commands`` (n, 5) are the surfaces and throttle already
        applied (default: the params' trim), which the nominal model uses until the first
        command.  At the first observation the loops start on their sliding surfaces and the
        reference models at the current state (no initial jump)."""
        self.n = n
        self._started = False
        start = self.trim_command if commands is None else commands
        self.last = np.broadcast_to(np.asarray(start, float), (n, 5)).copy()

    def _start(self, obs, ref):
        col = lambda a: np.asarray(a, float).reshape(self.n, -1)  # noqa: E731
        self.guid_h.reset(col(ref["h"] - obs["altitude"]), col(obs["altitude"]))
        self.guid_y.reset(col(-obs["cross_track"]), col(obs["cross_track"]))
        self.loops["chi"].reset(np.zeros((self.n, 1)), col(obs["chi"]))
        att = np.stack([obs["alpha"], obs["beta"], obs["mu"]], axis=1)
        self.loops["att"].reset(np.stack([ref["alpha"], np.zeros(self.n), obs["mu"]], axis=1) - att, att)
        self.loops["gamma"].reset(np.zeros((self.n, 1)), col(obs["gamma"]))
        rates = np.stack([obs["p"], obs["q"], obs["r"]], axis=1)
        self.loops["rates"].reset(np.zeros((self.n, 3)), rates)
        self.loops["V"].reset(col(ref["V"] - obs["V"]), col(obs["V"]))
        self.refs["gamma"].reset(col(obs["gamma"]))
        self.refs["chi"].reset(col(obs["chi"]))
        self.refs["mu"].reset(col(obs["mu"]))
        self.refs["rates"].reset(rates)
        self._started = True

    # nominal model pieces -------------------------------------------------------------
    def _lift(self, obs, flap, elevator):
        k = self.k
        qs = 0.5 * k.rho * obs["V"] ** 2 * k.S
        cl = k.CL0 + k.CLa * obs["alpha"] + k.CLde * elevator + k.CLdf * flap
        return qs, qs * cl

    def __call__(self, t: float, obs: dict[str, np.ndarray], ref: dict[str, np.ndarray]) -> np.ndarray:
        if not self._started:
            self._start(obs, ref)
        n, m = self.n, self.mass
        col = lambda a: np.asarray(a, float).reshape(n, -1)  # noqa: E731
        V, alpha, beta, gamma, chi, mu = (obs[key] for key in ("V", "alpha", "beta", "gamma", "chi", "mu"))
        flap_prev, elev_prev, thr_prev = self.last[:, 0], self.last[:, 1], self.last[:, 4]
        qs, lift = self._lift(obs, flap_prev, elev_prev)
        thrust = self.t_max * thr_prev

        # guidance: h' = V sin(gamma); y' = V cos(gamma) sin(chi - chi_path) + path's own rate
        u_h = self.guid_h.control(col(obs["altitude"]), col(ref["h"]), col(ref["h_rate"]), 0.0, col(V))
        path_gamma = np.arcsin(_unit(ref["h_rate"] / V))
        gamma_raw = np.arcsin(_unit(u_h[:, 0]))
        gamma_d = np.clip(gamma_raw, path_gamma - GAMMA_SPAN, path_gamma + GAMMA_SPAN)
        self.guid_h.saturated(col((gamma_d != gamma_raw) | (np.abs(u_h[:, 0]) >= 1.0)))
        g_y = col(V * np.cos(gamma))
        f_y = col(-ref["cross_rate"])
        u_y = self.guid_y.control(col(obs["cross_track"]), np.zeros((n, 1)), np.zeros((n, 1)), f_y, g_y)
        chi_d = ref["chi_path"] + np.arcsin(_unit(u_y[:, 0]))
        self.guid_y.saturated(col(np.abs(u_y[:, 0]) >= 1.0))
        self.guid_h.applied(0.0, col(V), col(np.sin(gamma)))
        self.guid_y.applied(f_y, g_y, col(np.sin(chi - ref["chi_path"])))
        gamma_r, gamma_r_rate = self.refs["gamma"](col(gamma_d))
        chi_r, chi_r_rate = self.refs["chi"](col(chi_d))

        # heading: chi' = (L + T sin(alpha)) sin(mu) / (m V cos(gamma))
        g_chi = col((lift + thrust * np.sin(alpha)) / (m * V * np.cos(gamma)))
        u_mu = self.loops["chi"].control(col(chi), chi_r, chi_r_rate, 0.0, g_chi)
        mu_raw = np.arcsin(_unit(u_mu[:, 0]))
        mu_d = np.clip(mu_raw, -MU_MAX, MU_MAX)
        self.loops["chi"].saturated(col((mu_d != mu_raw) | (np.abs(u_mu[:, 0]) >= 1.0)))
        self.loops["chi"].applied(0.0, g_chi, col(np.sin(mu)))
        mu_r, mu_r_rate = self.refs["mu"](col(mu_d))

        # flight path by direct lift: gamma' = ((L0 + T sin a) cos mu - m g cos gamma)/(m V) + g_f flap
        lift0 = lift - qs * self.k.CLdf * flap_prev
        f_g = col(((lift0 + thrust * np.sin(alpha)) * np.cos(mu) - m * G * np.cos(gamma)) / (m * V))
        g_g = col(qs * self.k.CLdf * np.cos(mu) / (m * V))
        flap_raw = self.loops["gamma"].control(col(gamma), gamma_r, gamma_r_rate, f_g, g_g)[:, 0]
        flap = np.clip(flap_raw, self.lo[0], self.hi[0])
        self.loops["gamma"].saturated(col(flap != flap_raw))
        self.loops["gamma"].applied(f_g, g_g, col(flap))
        gamma_rate = (f_g + g_g * col(flap))[:, 0]
        chi_rate = (g_chi[:, 0] * np.sin(mu))

        # attitude: x3' = f3 + g3 omega (wind-axis kinematics), then omega_d = g3^-1 (...)
        ca, sa, cb, tb = np.cos(alpha), np.sin(alpha), np.cos(beta), np.tan(beta)
        cm, sm, cg = np.cos(mu), np.sin(mu), np.cos(gamma)
        f3 = np.stack([-(gamma_rate * cm + chi_rate * sm * cg) / cb,
                       gamma_rate * sm - chi_rate * cm * cg,
                       gamma_rate * tb * cm + chi_rate * (np.sin(gamma) + tb * sm * cg)], axis=1)
        g3 = np.zeros((n, 3, 3))
        g3[:, 0, 0], g3[:, 0, 1], g3[:, 0, 2] = -ca * tb, 1.0, -sa * tb
        g3[:, 1, 0], g3[:, 1, 2] = sa, -ca
        g3[:, 2, 0], g3[:, 2, 2] = ca / cb, sa / cb
        x3 = np.stack([alpha, beta, mu], axis=1)
        x3_d = np.concatenate([col(ref["alpha"]), np.zeros((n, 1)), mu_r], axis=1)
        x3_rate = np.concatenate([np.zeros((n, 2)), mu_r_rate], axis=1)
        # the law with g = 1 gives the wanted g3 omega; then solve for omega
        want = self.loops["att"].control(x3, x3_d, x3_rate, f3, np.ones((n, 3)))
        omega_raw = frames.solve3(g3, want)
        omega_d = np.clip(omega_raw, -RATE_MAX, RATE_MAX)
        self.loops["att"].saturated(np.repeat((omega_d != omega_raw).any(axis=1, keepdims=True), 3, axis=1))
        omega = np.stack([obs["p"], obs["q"], obs["r"]], axis=1)
        self.loops["att"].applied(f3, 1.0, frames.rotate(g3, omega))
        omega_r, omega_r_rate = self.refs["rates"](omega_d)

        # body rates: omega' = J^-1 (M0 + B delta - omega x J omega)
        k = self.k
        inv2v = 1.0 / (2.0 * V)
        p, q, r = omega[:, 0], omega[:, 1], omega[:, 2]
        m0 = np.stack([qs * k.b * (k.Cl0 + k.Clb * beta + k.Clp * p * k.b * inv2v + k.Clr * r * k.b * inv2v),
                       qs * k.c * (k.Cm0 + k.Cma * alpha + k.Cmq * q * k.c * inv2v + k.Cmdf * flap),
                       qs * k.b * (k.Cn0 + k.Cnb * beta + k.Cnp * p * k.b * inv2v + k.Cnr * r * k.b * inv2v)], axis=1)
        inertia = np.broadcast_to(self.inertia, (n, 3, 3))
        inertia_inv = np.broadcast_to(self.inertia_inv, (n, 3, 3))
        f4 = frames.rotate(inertia_inv, m0 - frames.cross(omega, frames.rotate(inertia, omega)))
        b = np.zeros((n, 3, 3))  # columns: aileron, elevator, rudder
        b[:, 0, 0], b[:, 0, 2] = qs * k.b * k.Clda, qs * k.b * k.Cldr
        b[:, 1, 1] = qs * k.c * k.Cmde
        b[:, 2, 0], b[:, 2, 2] = qs * k.b * k.Cnda, qs * k.b * k.Cndr
        b = frames.mat_mat(inertia_inv, b)
        want = self.loops["rates"].control(omega, omega_r, omega_r_rate, f4, np.ones((n, 3)))
        delta_raw = frames.solve3(b, want)
        lo, hi = self.lo[[2, 1, 3]], self.hi[[2, 1, 3]]
        delta = np.clip(delta_raw, lo, hi)
        self.loops["rates"].saturated(np.repeat((delta != delta_raw).any(axis=1, keepdims=True), 3, axis=1))
        aileron, elevator, rudder = delta[:, 0], delta[:, 1], delta[:, 2]
        self.loops["rates"].applied(f4, 1.0, frames.rotate(b, delta))

        # APCS: V' = (T cos a cos b - D)/m - g sin(gamma)
        cd = k.CD0 + k.CDa * alpha + k.CDdf * flap_prev + k.CDk * (lift / qs) ** 2
        f_v = col(-qs * cd / m - G * np.sin(gamma))
        g_v = col(self.t_max * ca * cb / m)
        thr_raw = self.loops["V"].control(col(V), col(ref["V"]), np.zeros((n, 1)), f_v, g_v)[:, 0]
        throttle = np.clip(thr_raw, 0.0, 1.0)
        self.loops["V"].saturated(col(throttle != thr_raw))
        self.loops["V"].applied(f_v, g_v, col(throttle))

        cmd = np.stack([flap, elevator, aileron, rudder, throttle], axis=1)
        self.last = np.minimum(np.maximum(cmd, self.lo), self.hi)
        # the guidance loops' disturbance estimates (m/s: the wind's climb and cross-track
        # components in P0's model), observed and compensated (P0 Fig. 16)
        self._diag = {"gamma_d": gamma_d[:, None], "chi_d": chi_d[:, None], "mu_d": mu_d[:, None], "omega_d": omega_d,
                      "d_obs_h": self.guid_h.d_hat, "d_comp_h": self.guid_h.d_comp,
                      "d_obs_y": self.guid_y.d_hat, "d_comp_y": self.guid_y.d_comp}
        return self.last.copy()

    def diagnostics(self) -> dict[str, np.ndarray]:
        return self._diag
