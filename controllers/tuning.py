"""The one tuning every controller's gains are derived from (documented procedure).

P4's numeric gains were lost with its equations.  Instead of hand-tuning each controller, we
fix, per channel, a bandwidth wn and damping zeta (P4's own PD analogy for SOCC-type laws:
k1 = wn^2, k2 = 2 zeta wn) and the disturbance bounds the laws need (D >= |d|, C >= |d'|),
and each law maps them to its constants by a fixed rule stated in its docstring (see
``mjctl.controllers`` for the mapping code).

How the values were chosen, the same way for all five laws: attitude bandwidth an order
below the motor's (1 / 0.0125 s = 80 rad/s), position a factor 6-8 below attitude (cascade
separation); then a grid over the shared tuning on the final code, perch.case1 seeds 0-3,
all five controllers, judged by completed perches summed over the controllers (of 20):

    wn_pos (x,y,z)  D_att  observer factor   completed   strict (once, < 1 deg, < 1 cm)
    1.5, 1.5, 2      30        1                18          7      <- kept
    1.5, 1.5, 2      30        2                18          6
    1.5, 1.5, 2     100        1 / 2            18          4 / 2
    2, 2, 3          30        1                18          8
    2, 2, 3          30        2                18          6
    2, 2, 3         100        1 / 2            17          2 / 2

Six variants tie on completed perches.  The strict count would pick wn_pos = (2, 2, 3), but
there ASOCC's seed-0 perch slides 1.5 cm (the issue's acceptance asks < 1 cm), so we kept the
row marked; this is a judgement call, stated here rather than hidden.  Both columns come
from ``scripts/perch_acceptance.py perch.case1 --trials 4 --gain wn=2,2,3,12,12,6 --gain
disturbance_bound=3,3,3,30,30,6 --gain observer_bandwidth_factor=1`` (and so on), which
applies :func:`mjctl.tasks.perch.perch_acceptance`, the checks of tests/test_perching.py.
The grid ran before the perched roll and yaw axes used the inertia about the tip (the
cascade's last change); the kept row on the final code: 18 completed, 7 strict (ASOCC 3 of
4, TSMC 4 of 4), and 100 of 100 completed for the four sliding-mode laws in Case II.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

CHANNELS = ("x", "y", "z", "roll", "pitch", "yaw")


@dataclass(frozen=True)
class ChannelTuning:
    """Per-channel (x, y, z, roll, pitch, yaw) design constants shared by all controllers."""

    wn: tuple = (1.5, 1.5, 2.0, 12.0, 12.0, 6.0)  # rad/s
    zeta: float = 1.0
    # D >= |d|: P4's injected disturbances with margin (Case I: 0.5 + 0.1 m/s^2, 5 + 0.5 rad/s^2,
    # x6 in position for the contact and the cascade's lag)
    disturbance_bound: tuple = (3.0, 3.0, 3.0, 30.0, 30.0, 6.0)  # m/s^2, rad/s^2
    disturbance_rate_bound: tuple = (6.0, 6.0, 6.0, 500.0, 500.0, 100.0)  # C >= |d'|: m/s^3, rad/s^3
    observer_bandwidth_factor: float = 1.0  # omega_o = factor * wn for observers and boundary layers

    def arrays(self) -> dict[str, np.ndarray]:
        out = {"wn": np.asarray(self.wn, float), "D": np.asarray(self.disturbance_bound, float),
               "C": np.asarray(self.disturbance_rate_bound, float)}
        for k, v in out.items():
            if v.shape != (6,) or not np.all(np.isfinite(v)) or np.any(v <= 0):
                raise ValueError(f"tuning {k} must be six finite positive numbers (x y z roll pitch yaw), got {v.tolist()}")
        if not self.zeta > 0:
            raise ValueError(f"tuning zeta must be > 0, got {self.zeta}")
        if not self.observer_bandwidth_factor > 0:
            raise ValueError(f"tuning observer_bandwidth_factor must be > 0, got {self.observer_bandwidth_factor}")
        out["wo"] = self.observer_bandwidth_factor * out["wn"]
        return out
