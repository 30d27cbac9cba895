"""Wind fields for every vehicle: steady wind, 1-cos gusts, Dryden turbulence (MIL-F-8785C),
and the MIL-F-8785C carrier airwake.  ``field(t, positions_world (n, 3)) -> (n, 3)`` m/s,
world frame (z up); aero models subtract it from the body's velocity to get airspeed."""

from .airwake import CarrierAirwake
from .base import SumOfFields, WindField
from .deterministic import OneMinusCosineGust, SteadyWind
from .dryden import DrydenTurbulence, ShapedNoise, dryden_low_altitude

__all__ = ["CarrierAirwake", "DrydenTurbulence", "OneMinusCosineGust", "ShapedNoise", "SteadyWind", "SumOfFields",
           "WindField", "dryden_low_altitude"]
