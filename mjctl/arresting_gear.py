"""The carrier's landing area and arresting gear: geometry, wire engagement, arrest force, bolter.

Geometry (ship frame, m; the ship sails along its x axis): the landing axis runs from the ramp
point along u = (cos psi, sin psi, 0), psi the deck angle (to port, P0 Sec. 2: the desired
touchdown point "drifts sideways" as the ship sails, because the landing axis is not the
ship's heading).  Wires cross it at distances s_i from the ramp, each ``wire_half_span_m``
either side of the centreline; the desired touchdown point (DTP) lies between wires 2 and 3.
Default figures are approximate public Nimitz-class ones (9 deg, four wires 12 m apart, the
first 55 m from the ramp) [R].

Engagement: a hook tip that crosses a wire's line (its along-axis coordinate passes s_i between
two calls) within the span and less than ``hook_catch_height_m`` above the deck catches that
wire.  Arrest: the purchase-cable engine is modelled as a constant pull F0 = m v0^2 / (2 L)
along -u (m the nominal aircraft mass, v0 the along-axis speed relative to the deck at
engagement, L the runout; MK-7 gear: about 105 m), faded out linearly below 1 m/s of relative
speed so that it holds the aircraft at rest on the deck instead of pulling it back.  A touchdown
whose hook passes the last wire without catching one is a bolter.  Batch-first, (n, 3) arrays.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np


@dataclass(frozen=True)
class CarrierGeometry:
    """Landing area on the ship (ship frame, m; angles deg)."""

    deck_angle_deg: float = 9.0
    deck_height_m: float = 20.0
    ramp_m: tuple = (-150.0, 0.0)  # (x, y) of the landing axis at the ramp
    wires_m: tuple = (55.0, 67.0, 79.0, 91.0)  # distances of the wires from the ramp along the axis
    wire_half_span_m: float = 14.5
    touchdown_m: float = 73.0  # the DTP, between wires 2 and 3
    hook_catch_height_m: float = 0.35
    runout_m: float = 105.0

    @property
    def axis(self) -> np.ndarray:
        a = np.deg2rad(self.deck_angle_deg)
        return np.array([np.cos(a), np.sin(a), 0.0])

    @property
    def lateral(self) -> np.ndarray:
        a = np.deg2rad(self.deck_angle_deg)
        return np.array([-np.sin(a), np.cos(a), 0.0])

    @property
    def ramp(self) -> np.ndarray:
        return np.array([self.ramp_m[0], self.ramp_m[1], self.deck_height_m])

    def point(self, s: float, l: float = 0.0) -> np.ndarray:
        """Ship-frame point at s along and l to the left of the landing axis, on the deck."""
        return self.ramp + s * self.axis + l * self.lateral

    def to_deck(self, p_ship: np.ndarray) -> np.ndarray:
        """(s, l, h) (n, 3): along the axis from the ramp, to its left, above the deck."""
        rel = p_ship - self.ramp
        return np.stack([(rel * self.axis).sum(axis=1), (rel * self.lateral).sum(axis=1), rel[:, 2]], axis=1)

    def add_to_spec(self, spec: mujoco.MjSpec, ship_body: str = "ship") -> None:
        """Draw the centreline, the wires and the DTP site on the ship body of a scene spec."""
        ship = spec.body(ship_body)
        yaw = np.deg2rad(self.deck_angle_deg)
        quat = [np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)]
        length = self.wires_m[-1] + 60.0
        centre = self.point(0.5 * length)
        ship.add_geom(name="landing_centreline", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.5 * length, 0.3, 0.005],
                      pos=centre + [0, 0, 0.005], quat=quat, rgba=[0.95, 0.95, 0.95, 1], contype=0, conaffinity=0,
                      group=2)
        for i, s in enumerate(self.wires_m):
            a, b = self.point(s, -self.wire_half_span_m), self.point(s, self.wire_half_span_m)
            ship.add_geom(name=f"wire{i + 1}", type=mujoco.mjtGeom.mjGEOM_CAPSULE, size=[0.05, 0, 0],
                          fromto=np.r_[a, b] + [0, 0, 0.05, 0, 0, 0.05], rgba=[0.1, 0.1, 0.1, 1], contype=0,
                          conaffinity=0, group=2)
        ship.add_site(name="touchdown_point", pos=self.point(self.touchdown_m) + [0, 0, 0.01], size=[0.8, 0, 0],
                      rgba=[1, 0.3, 0.1, 1])


class ArrestingGear:
    """Wire engagement and arrest force for n aircraft (see the module doc)."""

    def __init__(self, geometry: CarrierGeometry, nominal_mass_kg: float):
        self.geom = geometry
        self.mass = float(nominal_mass_kg)
        self.wires = np.asarray(geometry.wires_m, float)
        self.reset(1)

    def reset(self, n: int) -> None:
        self.engaged = np.full(n, -1)  # index of the caught wire, -1: none
        self.pull = np.zeros(n)  # F0, N
        self.s_prev = np.full(n, -np.inf)
        self.touched_down = np.zeros(n, bool)

    @property
    def bolter(self) -> np.ndarray:
        """(n,) bool: touched down, the hook beyond the last wire, nothing caught."""
        return self.touched_down & (self.engaged < 0) & (self.s_prev > self.wires[-1])

    def __call__(self, hook_ship: np.ndarray, hook_vel_rel: np.ndarray, on_deck: np.ndarray | None = None) -> np.ndarray:
        """Ship-frame force (n, 3) N on the hook, given its ship-frame position and its velocity
        relative to the deck (n, 3); ``on_deck`` (n,) marks wheels in contact (for bolters)."""
        g = self.geom
        sld = g.to_deck(hook_ship)
        s, lat, h = sld[:, 0], sld[:, 1], sld[:, 2]
        v_along = (hook_vel_rel * g.axis).sum(axis=1)
        if on_deck is not None:
            self.touched_down |= np.asarray(on_deck, bool)
        free = self.engaged < 0
        catchable = free & (np.abs(lat) <= g.wire_half_span_m) & (h < g.hook_catch_height_m) & (v_along > 0)
        for i, w in enumerate(self.wires):
            crossed = catchable & (self.s_prev < w) & (s >= w)
            self.engaged = np.where(crossed, i, self.engaged)
            self.pull = np.where(crossed, self.mass * v_along**2 / (2.0 * g.runout_m), self.pull)
            catchable &= ~crossed
        self.s_prev = s
        fade = np.clip(v_along / 1.0, -1.0, 1.0)
        magnitude = np.where(self.engaged >= 0, self.pull * fade, 0.0)
        return -magnitude[:, None] * g.axis
