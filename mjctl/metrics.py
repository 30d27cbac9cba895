"""Tracking-error performance indices (REFERENCE.md s.6; P4 Tables 1-2).

e(t) = output - reference sampled at times t (uniform or not).  Integrals use the
trapezoidal rule over the samples, so a signal with a known integral is reproduced to
O(dt^2); MSE and RMSE are sample means.
"""

from __future__ import annotations

import numpy as np

METRICS = ("IAE", "ISE", "ITAE", "MSE", "RMSE")


def _trapezoid(y: np.ndarray, t: np.ndarray) -> float:
    if y.shape[0] < 2:
        return 0.0
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(t)))


def tracking_metrics(t: np.ndarray, e: np.ndarray) -> dict[str, float]:
    """IAE = int |e| dt, ISE = int e^2 dt, ITAE = int t |e| dt, MSE = mean e^2, RMSE.

    Args:
        t: (K,) sample times, s, increasing.
        e: (K,) tracking error in the channel's unit (m or rad).
    """
    t = np.asarray(t, float)
    e = np.asarray(e, float)
    if t.ndim != 1 or t.shape != e.shape:
        raise ValueError(f"tracking_metrics: t and e must be 1-D of one length, got {t.shape} and {e.shape}")
    if t.shape[0] == 0:
        raise ValueError("tracking_metrics: no samples")
    if np.any(np.diff(t) <= 0):
        raise ValueError("tracking_metrics: sample times must increase")
    abs_e = np.abs(e)
    mse = float(np.mean(e * e))
    return {"IAE": _trapezoid(abs_e, t), "ISE": _trapezoid(e * e, t), "ITAE": _trapezoid(t * abs_e, t),
            "MSE": mse, "RMSE": float(np.sqrt(mse))}


def summarize(values: list[float]) -> dict[str, float | None]:
    """Mean and (population) standard deviation over trials; None where there are none."""
    v = np.asarray([x for x in values if np.isfinite(x)], float)
    if v.size == 0:
        return {"mean": None, "std": None}
    return {"mean": float(v.mean()), "std": float(v.std())}
