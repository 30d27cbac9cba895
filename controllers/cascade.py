"""The cascaded quadrotor controller every P4 law plugs into.

    position/altitude laws  ->  virtual accelerations (v_x, v_y, v_z)
    thrust      u1 = m (g + v_z) / max(cos(phi) cos(theta), cos 75 deg)      (P4 Eq. 3);
                while perching, the thrust that balances the moments about the arm tip
    desired roll/pitch from (v_x, v_y) and yaw; in the perching phase the pitch comes from the
    reference and the translational loops hand over to the wall
    attitude laws on the body-axis rotation-vector error  ->  angular accelerations
    torques     tau = J v_att + omega x J omega   (pitch inertia about the arm tip while perched)
    mixing      rotor thrusts from (u1, tau) by the inverse allocation, attitude first

Euler-angle attitude laws (P4 Eqs. 25-27) meet gimbal lock at pitch 90 deg, which perching
reaches; the attitude error here is log(R_d^T R), equal to the Euler-angle error for a
single-axis rotation and defined everywhere (see :func:`mjctl.frames.attitude_error`).  The
cos floor in u1 keeps the altitude law finite near 90 deg.
"""

from __future__ import annotations

import numpy as np

from mjctl import frames

from .laws import ChannelLaw

COS_FLOOR = float(np.cos(np.deg2rad(75.0)))
CONTACT_FILTER_S = 0.3
TILT_MAX = np.deg2rad(35.0)


def _unit_clip(x: np.ndarray) -> np.ndarray:
    """x limited to [-1, 1] (np.clip's Python wrapper costs more than the work here)."""
    return np.minimum(np.maximum(x, -1.0), 1.0)


class NominalQuadrotor:
    """Nominal parameters from the vehicle's params.toml (what the controller may know)."""

    def __init__(self, params: dict):
        v, r = params["vehicle"], params["rotors"]
        self.mass = float(v["mass_kg"])
        self.g = float(v["gravity_mps2"])
        self.inertia = np.asarray(v["inertia_kgm2"], float)
        self.thrust_max = float(r["thrust_max_n"])
        pos = np.asarray(r["positions_m"], float)
        spin = np.asarray(r["spin"], float)
        kappa = float(r["yaw_torque_per_thrust_m"])
        # wrench (F, tau_x, tau_y, tau_z) = A T for thrusts along body z at hub positions
        self.allocation = np.stack([np.ones(4), pos[:, 1], -pos[:, 0], spin * kappa])
        self.allocation_inv = np.linalg.inv(self.allocation)
        tip = np.asarray(params["arm"]["tip_body_m"], float)
        self.tip_slope = float(tip[2] / tip[0])  # z_t / x_t of the arm tip
        # inertia about the arm tip (parallel axes): roll, pitch and yaw all pivot there
        self.inertia_pivot = self.inertia + self.mass * np.array(
            [tip[1] ** 2 + tip[2] ** 2, tip[0] ** 2 + tip[2] ** 2, tip[0] ** 2 + tip[1] ** 2])


class QuadrotorCascade:
    """Controller: ``__call__(t, obs, ref) -> rotor thrusts (n, 4) N``; see the module doc.

    ``obs``: position (n,3) m world, velocity (n,3) m/s world, quat (n,4) wxyz body-to-world,
    angular_velocity (n,3) rad/s body, optionally arm_contact (n,1) 0/1 (the arm's touch switch).
    ``ref``: position, velocity, acceleration (n,3); yaw, pitch, pitch_rate, pitch_acc (n,1) rad,
    rad/s, rad/s^2; perching (n,1) 0/1.
    """

    def __init__(self, name: str, position_law: ChannelLaw, attitude_law: ChannelLaw, params: dict, dt: float):
        self.name = name
        self.position_law = position_law
        self.attitude_law = attitude_law
        self.nominal = NominalQuadrotor(params)
        self.dt = float(dt)
        self.n = 0
        self._diag: dict[str, np.ndarray] = {}
        lim = self.nominal.g * np.tan(TILT_MAX)  # virtual acceleration limits, m/s^2
        self._v_pos_min = np.array([-lim, -lim, -0.6 * self.nominal.g])
        self._v_pos_max = np.array([lim, lim, 0.9 * self.nominal.g])

    def reset(self, n: int = 1) -> None:
        self.n = n
        self.contact = np.zeros(n)
        self.position_law.reset(n)
        self.attitude_law.reset(n)
        self._diag = {}

    def __call__(self, t: float, obs: dict[str, np.ndarray], ref: dict[str, np.ndarray]) -> np.ndarray:
        nom = self.nominal
        n = obs["position"].shape[0]
        perching = ref["perching"][:, 0] > 0.5
        rot = frames.quat_to_rotmat(obs["quat"])

        # translational channels: error dynamics e'' = v + d with the reference's acceleration
        # fed forward (P4 Eq. 4)
        e_pos = obs["position"] - ref["position"]
        v_pos = self.position_law(e_pos, obs["velocity"] - ref["velocity"]) + ref["acceleration"]
        v_pos = np.minimum(np.maximum(v_pos, self._v_pos_min), self._v_pos_max)
        # perching: the wall holds the position (static friction makes it uncontrollable by
        # thrust, and a law would wind up against it), so the translational loops hand over,
        # driven by a contact confidence: the touch switch low-passed (CONTACT_FILTER_S), so
        # that a flicker of the switch never toggles the models below
        switch = obs["arm_contact"][:, 0] if "arm_contact" in obs else np.zeros(n)
        a = self.dt / (CONTACT_FILTER_S + self.dt)
        self.contact = np.where(perching, self.contact + a * (switch - self.contact), 0.0)
        pinned = self.contact > 0.5
        # x and y fade out with the contact confidence: right after the touch the x loop still
        # presses the arm on (the pitch-up about the tip swings the CoM off the wall), and a
        # bounce brings it back; z stays on as a correction of the perching thrust.  States
        # freeze while pinned, so nothing winds up against the wall.
        fade = np.ones((n, 3))
        fade[:, 0:2] = np.where(perching, 1.0 - self.contact, 1.0)[:, None]
        v_pos = v_pos * fade
        hold = np.repeat((perching & pinned)[:, None], 3, axis=1)
        tilt = np.maximum(rot[:, 2, 2], COS_FLOOR)  # cos(roll) cos(pitch), Z-Y-X
        u1 = nom.mass * (nom.g + v_pos[:, 2]) / tilt
        # perching: against the wall the vehicle pivots about the arm tip, so the thrust is the
        # one whose moment about the tip balances gravity's at the reference pitch,
        #   T x_t = m g (x_t cos(theta) + z_t sin(theta))   (tip at (x_t, z_t) in the body)
        # (the measured-tilt law m g / cos(theta) would tip the vehicle over the wall: its thrust
        # grows with pitch).  The perch is then statically stable for theta < atan(z_t / x_t).
        theta_ref = ref["pitch"][:, 0]
        u1_perch = nom.mass * (nom.g + v_pos[:, 2]) * (np.cos(theta_ref) + nom.tip_slope * np.sin(theta_ref))
        u1 = np.where(perching, u1_perch, u1)
        # the acceleration this thrust produces at the measured attitude: what the position
        # laws' observers must integrate (the commanded one leads it by the attitude loop's lag)
        v_realized = (u1 / nom.mass)[:, None] * rot[:, :, 2]
        v_realized[:, 2] -= nom.g
        self.position_law.advance(v_realized - ref["acceleration"], ~hold)  # realized e
        yaw_d = ref["yaw"][:, 0]
        ux = nom.mass * v_pos[:, 0] / u1
        uy = nom.mass * v_pos[:, 1] / u1
        sy, cy = np.sin(yaw_d), np.cos(yaw_d)
        roll_d = np.arcsin(_unit_clip(ux * sy - uy * cy))
        pitch_free = np.arcsin(_unit_clip((ux * cy + uy * sy) / np.cos(roll_d)))
        # perching: the reference pitch plus what is left of the (fading) x loop's pitch, which
        # is continuous at the touch (reference 0, fade 1) and presses the arm on after it
        pitch_d = np.where(perching, ref["pitch"][:, 0] + pitch_free, pitch_free)
        rpy_d = np.stack([roll_d, pitch_d, yaw_d], axis=1)

        # rotational channels
        e_att = frames.attitude_error(rot, frames.euler_zyx_to_rotmat(rpy_d))
        omega = obs["angular_velocity"]
        # the perching pitch reference moves: its rate and acceleration about body y
        omega_d = np.zeros((n, 3))
        omega_d[:, 1] = np.where(perching, ref["pitch_rate"][:, 0], 0.0)
        v_law = self.attitude_law(e_att, omega - omega_d)
        self.attitude_law.advance(v_law, np.ones((n, 3), bool))  # error dynamics: e'' = v_law + d
        v_att = v_law.copy()
        v_att[:, 1] += np.where(perching, ref["pitch_acc"][:, 0], 0.0)
        j = nom.inertia
        # with the arm on the wall the vehicle pitches about the tip's contact line, so the
        # inertia the torques act on is the one about the tip (pitch: about 12x J_yy here),
        # blended in with the contact confidence
        j_eff = j + self.contact[:, None] * (nom.inertia_pivot - j)
        tau = j_eff * v_att + frames.cross(omega, j * omega)

        thrusts = self.mix(u1, tau)
        self._diag = {"virtual_input": np.concatenate([v_pos, v_att], axis=1), "thrust": u1[:, None],
                      "torque": tau, "attitude_desired": rpy_d}
        for prefix, law in (("pos_", self.position_law), ("att_", self.attitude_law)):
            for key, value in law.diagnostics().items():
                self._diag[prefix + key] = value
        return thrusts

    def mix(self, u1: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Rotor thrusts (n, 4) for collective u1 (n,) and torques (n, 3), within [0, T_max].

        Priorities, as in flight firmware: roll and pitch first (the collective moves as far as
        needed for them to fit), then yaw, scaled down to what the remaining margin allows
        (yaw authority is a few per cent of roll/pitch authority on a Crazyflie).
        """
        a_inv = self.nominal.allocation_inv
        t_max = self.nominal.thrust_max
        t_rp = (a_inv[None, :, 1:3] * tau[:, None, 0:2]).sum(axis=2)
        lo = -t_rp.min(axis=1)
        hi = t_max - t_rp.max(axis=1)
        per_rotor = np.minimum(np.maximum(u1 * a_inv[0, 0], np.minimum(lo, hi)), np.maximum(lo, hi))
        per_rotor = np.where(lo <= hi, per_rotor, 0.5 * (lo + hi))
        base = t_rp + per_rotor[:, None]
        t_yaw = a_inv[None, :, 3] * tau[:, 2:3]
        # largest s in [0, 1] with 0 <= base + s t_yaw <= t_max for every rotor
        room = np.where(t_yaw > 0, (t_max - base) / np.where(t_yaw > 0, t_yaw, 1.0),
                        np.where(t_yaw < 0, -base / np.where(t_yaw < 0, t_yaw, -1.0), np.inf))
        scale = np.minimum(np.maximum(room.min(axis=1), 0.0), 1.0)
        return np.minimum(np.maximum(base + scale[:, None] * t_yaw, 0.0), t_max)

    def diagnostics(self) -> dict[str, np.ndarray]:
        """Internal signals of the last call (n, k): virtual inputs, thrust, torques, desired
        attitude, and each law's own (estimated disturbance, adaptive gain, sliding variable)."""
        return self._diag
