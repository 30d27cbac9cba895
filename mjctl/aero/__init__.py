"""Aerodynamic force models (pure numpy, batch-first).  See :mod:`mjctl.aero.rotor`."""
