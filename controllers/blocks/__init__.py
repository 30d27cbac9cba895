"""Reusable controller pieces, batch-first: every state array has a leading trial axis."""

from .ffrls import FFRLSPredictor
from .observers import SlidingModeDisturbanceObserver
from .predefined_time import (
    PredefinedTimeDisturbanceObserver,
    PredefinedTimeReferenceModel,
    PredefinedTimeSlidingMode,
    pt_field,
    settling_time,
)
from .signals import sat, sig

__all__ = ["FFRLSPredictor", "PredefinedTimeDisturbanceObserver", "PredefinedTimeReferenceModel",
           "PredefinedTimeSlidingMode", "SlidingModeDisturbanceObserver", "pt_field", "sat", "settling_time", "sig"]
