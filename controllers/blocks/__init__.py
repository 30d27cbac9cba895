"""Reusable controller pieces, batch-first: every state array has a leading trial axis."""

from .observers import SlidingModeDisturbanceObserver
from .signals import sat, sig

__all__ = ["SlidingModeDisturbanceObserver", "sat", "sig"]
