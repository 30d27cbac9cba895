"""Element-wise signal functions of sliding-mode control."""

from __future__ import annotations

import numpy as np

from mjctl.frames import sig

__all__ = ["sat", "sig"]


def sat(x: np.ndarray, width: float | np.ndarray) -> np.ndarray:
    """Boundary-layer replacement of sign(x): x / width clipped to [-1, 1] (P4's smoothing)."""
    return np.minimum(np.maximum(x / width, -1.0), 1.0)  # np.clip's wrapper is slow on small arrays
