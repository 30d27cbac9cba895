"""Control laws, registered by name (``mjctl list controllers``).  They never import MuJoCo.

Every P4 controller is a :class:`controllers.cascade.QuadrotorCascade` with one law for the
translational channels (x, y, z) and one for the rotational ones (roll, pitch, yaw), its
constants derived from the shared :class:`controllers.tuning.ChannelTuning`.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from mjctl.registry import Registry

from .acls import P0_TIME_SCALE, P0_TIMES, ACLSCascade
from .cascade import QuadrotorCascade
from .laws import APIDLaw, ASOCCLaw, SOCCLaw, STSMCLaw, TSMCLaw
from .tuning import CHANNELS, ChannelTuning

CONTROLLERS = Registry("controller")

_POS, _ATT = slice(0, 3), slice(3, 6)
_SCALAR_GAINS = ("zeta", "observer_bandwidth_factor")
TSMC_LAYER_FACTOR = 4.0


def _socc_gains(t: dict, zeta: float):
    return t["wn"] ** 2, 2.0 * zeta * t["wn"]


@CONTROLLERS.add("socc", tags=("perch", "P4"))
def _make_socc(t: dict, zeta: float, dt: float):
    k1, k2 = _socc_gains(t, zeta)
    return [SOCCLaw(k1[s], k2[s], dt) for s in (_POS, _ATT)]


@CONTROLLERS.add("asocc", tags=("perch", "P4", "proposed"))
def _make_asocc(t: dict, zeta: float, dt: float):
    k1, k2 = _socc_gains(t, zeta)
    k_max = 2.0 * t["D"]
    return [ASOCCLaw(k1[s], k2[s], gamma=2.0 * t["wo"][s], k_max=k_max[s], eps=k_max[s] / t["wo"][s], dt=dt)
            for s in (_POS, _ATT)]


@CONTROLLERS.add("stsmc", tags=("perch", "P4"))
def _make_stsmc(t: dict, zeta: float, dt: float):
    return [STSMCLaw(t["wn"][s], 1.5 * np.sqrt(t["C"][s]), 1.1 * t["C"][s], dt) for s in (_POS, _ATT)]


@CONTROLLERS.add("tsmc", tags=("perch", "P4"))
def _make_tsmc(t: dict, zeta: float, dt: float):
    r = 5.0 / 3.0
    switching = 1.1 * t["D"]
    # boundary layer: its linear stiffness (D + eta) / eps is (4 wn)^2, a layer whose dynamics
    # are four times faster than the channel's (a thinner one chatters through the motor lag)
    layer = switching / (TSMC_LAYER_FACTOR * t["wn"]) ** 2
    return [TSMCLaw(t["wn"][s] ** r, switching[s], layer[s], dt, p_over_q=r) for s in (_POS, _ATT)]


@CONTROLLERS.add("apid", tags=("perch", "P4"))
def _make_apid(t: dict, zeta: float, dt: float):
    kp, kd = _socc_gains(t, zeta)
    ki = t["wn"] ** 3 / 10.0
    return [APIDLaw(kp[s], ki[s], kd[s], dt, i_limit=t["D"][s] / ki[s]) for s in (_POS, _ATT)]


# P0's carrier landing variants (controllers.acls): (law, disturbance observer, predictor)
_ACLS_VARIANTS = {"ftc": ("ftc", False, False), "ptc": ("ptc", False, False),
                  "ptc_dob": ("ptc", True, False), "ptc_dobp": ("ptc", True, True)}
for _name, (_law, _dob, _pred) in _ACLS_VARIANTS.items():
    CONTROLLERS.add(_name, tags=("carrier", "P0") + (("proposed",) if _pred else ()))(
        lambda params, dt, times, law=_law, dob=_dob, pred=_pred, name=_name:
        ACLSCascade(name, params, dt, law=law, dob=dob, predictor=pred, times=times))


def _make_acls(name: str, params: dict, dt: float, gains: dict) -> ACLSCascade:
    """An ACLS variant; ``gains`` may set the loops' predefined times (s): y, h, chi, attitude,
    gamma, rates, V, or ``time_scale`` (P0's times times this; default P0_TIME_SCALE)."""
    known = list(P0_TIMES) + ["time_scale"]
    values = {}
    for key, value in (gains or {}).items():
        if key not in known:
            raise ValueError(f"unknown gain {key!r} for {name}; known gains: {', '.join(known)}")
        try:
            values[key] = float(value)
        except (TypeError, ValueError):
            raise ValueError(f"gain {key}={value!r}: expected a number of seconds") from None
        if not values[key] > 0:
            raise ValueError(f"gain {key}={value!r}: expected > 0")
    scale = values.pop("time_scale", P0_TIME_SCALE)
    times = {key: scale * v for key, v in P0_TIMES.items()}
    times.update(values)
    return CONTROLLERS.get(name)(params, dt, times)


def make(name: str, params: dict, dt: float, gains: dict[str, str | float | tuple] | None = None):
    """Build controller ``name`` for a vehicle's nominal ``params`` at control period ``dt``.

    Perching laws: ``gains`` overrides fields of :class:`ChannelTuning` (wn, zeta,
    disturbance_bound, disturbance_rate_bound, observer_bandwidth_factor).  Carrier (ACLS)
    variants: ``gains`` sets predefined times (``_make_acls``).  An unknown key or an invalid
    value raises ValueError naming it.
    """
    factory = CONTROLLERS.get(name)
    if "carrier" in CONTROLLERS.tags(name):
        return _make_acls(name, params, dt, gains or {})
    tuning = ChannelTuning()
    known = [f.name for f in dataclasses.fields(ChannelTuning)]
    for key, value in (gains or {}).items():
        if key not in known:
            raise ValueError(f"unknown gain {key!r} for {name}; known gains: {', '.join(known)}")
        if isinstance(value, str):
            try:
                parts = [float(v) for v in value.split(",")]
            except ValueError:
                raise ValueError(f"gain {key}={value!r}: expected numbers") from None
            value = parts[0] if key in _SCALAR_GAINS else tuple(parts)
        if key not in _SCALAR_GAINS and np.ndim(value) == 0:
            value = (float(value),) * len(CHANNELS)
        tuning = dataclasses.replace(tuning, **{key: value})
    arrays = tuning.arrays()
    position_law, attitude_law = factory(arrays, float(tuning.zeta), dt)
    controller = QuadrotorCascade(name, position_law, attitude_law, params, dt)
    controller.gains = dataclasses.asdict(tuning)
    return controller


__all__ = ["CONTROLLERS", "ACLSCascade", "ChannelTuning", "QuadrotorCascade", "make"]
