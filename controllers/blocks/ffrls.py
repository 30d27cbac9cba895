"""P0's disturbance predictor (Sec. 3.5): an AR model identified online by recursive least
squares with a forgetting factor, and a compensation signal fused from its multi-step
predictions.

AR(n) on the observed disturbance d_hat (P0 Eq. 34, n = 5 by BIC in P0):

    d_{t+1} = a_0 d_t + a_1 d_{t-1} + ... + a_{n-1} d_{t-n+1} + w

FFRLS (P0 Eqs. 35-37):  K = P phi / (lambda + phi^T P phi);  a += K (d - phi^T a);
P = (P - K phi^T P) / lambda, with the trace of P capped (REFERENCE 4.10: no blow-up while the
signal is not persistently exciting).  Predictions d_{t+i}, i = 1..H (H = 10 in P0), iterate
the model, feeding predictions back.  The compensation signal is the convex combination

    d_cp = sum_i w_i d_{t+i},   w_i = sigma_i^-2 / sum_j sigma_j^-2

with sigma_i^2 the i-step prediction error variance (P0 Eqs. 38-39: "a prediction step with a
smaller error variance is assigned a larger weight"; the exponents were lost in extraction,
inverse-variance weighting is what that sentence says), estimated online by comparing each
past i-step prediction with the value that then arrived (exponentially forgotten with the
same lambda).  Batch-first: every trial and channel has its own model, (n, c) signals.
"""

from __future__ import annotations

import numpy as np


class FFRLSPredictor:
    """Online AR(order) identification and H-step prediction for (n, c) signals."""

    def __init__(self, order: int = 5, horizon: int = 10, forgetting: float = 0.98, p0: float = 1e4,
                 trace_max: float = 1e6):
        if order < 1 or horizon < 1:
            raise ValueError(f"FFRLS: order and horizon must be >= 1, got {order}, {horizon}")
        if not 0.0 < forgetting <= 1.0:
            raise ValueError(f"FFRLS: forgetting factor must be in (0, 1], got {forgetting}")
        self.order, self.horizon, self.lam, self.p0, self.trace_max = int(order), int(horizon), float(forgetting), \
            float(p0), float(trace_max)
        self.a = self.p = self.history = None

    def reset(self, n: int, channels: int) -> None:
        m = self.order
        self.a = np.zeros((n, channels, m))
        self.p = np.broadcast_to(np.eye(m) * self.p0, (n, channels, m, m)).copy()
        self.history = np.zeros((n, channels, m))  # d_t, d_{t-1}, ... (newest first)
        self.samples = 0
        # past predictions: pending[j] holds, for each step i, the prediction of d made j+1
        # samples ago for "i steps ahead"; compared when the value arrives
        self.pending = np.full((self.horizon, n, channels, self.horizon), np.nan)
        self.err_var = np.ones((n, channels, self.horizon))
        self.predictions = np.zeros((n, channels, self.horizon))

    def update(self, d: np.ndarray) -> np.ndarray:
        """Take the newest observation d (n, c); return the compensation signal d_cp (n, c)."""
        d = np.asarray(d, float)
        if self.samples >= self.order:  # the regressor holds real data: identify
            phi = self.history
            p_phi = (self.p * phi[..., None, :]).sum(axis=3)  # P phi
            denom = self.lam + (phi * p_phi).sum(axis=2, keepdims=True)
            gain = p_phi / denom
            residual = d - (self.a * phi).sum(axis=2)
            self.a = self.a + gain * residual[..., None]
            self.p = (self.p - gain[..., :, None] * p_phi[..., None, :]) / self.lam
            trace = np.trace(self.p, axis1=2, axis2=3)[..., None, None]
            self.p = np.where(trace > self.trace_max, self.p * (self.trace_max / trace), self.p)
        # prediction errors of the forecasts that targeted this sample: made i samples ago for i ahead
        for i in range(1, self.horizon + 1):
            past = self.pending[i - 1][..., i - 1]
            seen = np.isfinite(past)
            err2 = np.where(seen, (d - np.where(seen, past, 0.0)) ** 2, 0.0)
            self.err_var[..., i - 1] = np.where(seen, self.lam * self.err_var[..., i - 1] + (1 - self.lam) * err2,
                                                self.err_var[..., i - 1])
        self.history = np.concatenate([d[..., None], self.history[..., :-1]], axis=2)
        self.samples += 1
        self.predictions = self.predict()
        self.pending = np.concatenate([self.predictions[None], self.pending[:-1]], axis=0)
        weights = 1.0 / np.maximum(self.err_var, 1e-12)
        weights = weights / weights.sum(axis=2, keepdims=True)
        return (weights * self.predictions).sum(axis=2)

    def predict(self) -> np.ndarray:
        """d_{t+1} .. d_{t+H} (n, c, H) from the current model, iterating on its own output.

        Each prediction is held inside the regressor window's range widened by its spread on
        either side, [lo - (hi - lo), hi + (hi - lo)]: an AR model identified on a short,
        poorly exciting stretch can have roots outside the unit circle, and iterating it ten
        steps then overflows (seen in carrier.experiment2: one 10-step prediction of 1e15 m/s)
        before the error variances can down-weight it."""
        reg = self.history.copy()
        lo, hi = reg.min(axis=2), reg.max(axis=2)
        lo, hi = lo - (hi - lo), hi + (hi - lo)
        out = np.empty(self.a.shape[:2] + (self.horizon,))
        for i in range(self.horizon):
            nxt = np.minimum(np.maximum((self.a * reg).sum(axis=2), lo), hi)
            out[..., i] = nxt
            reg = np.concatenate([nxt[..., None], reg[..., :-1]], axis=2)
        return out
