"""Fixed-wing aerodynamics: the linear coefficient build-up with flaps, batch-first.

Forces and moments of P0 Eqs. (5)-(6) / Beard & McLain (2nd ed., ch. 4; REFERENCE 2.1), in the
aerospace body frame FRD, from the wind-relative airspeed V_a, angle of attack alpha and
sideslip beta, the body rates (p, q, r) and the surfaces (flap, elevator, aileron, rudder):

    L = qbar S C_L,  C_L = C_L0 + C_La alpha + C_Lq c q/(2 V_a) + C_Lde de + C_Ldf df      lift
    D = qbar S (C_D0 + C_Da alpha + C_Dq c q/(2 V_a) + C_Dde de + C_Ddf df + C_Dk C_L^2)  drag
    Y = qbar S (C_Y0 + C_Yb beta + C_Yp b p/(2 V_a) + C_Yr b r/(2 V_a) + C_Yda da + C_Ydr dr)
    l = qbar S b (C_l0 + C_lb beta + C_lp b p/(2 V_a) + C_lr b r/(2 V_a) + C_lda da + C_ldr dr)
    m = qbar S c (C_m0 + C_ma alpha + C_mq c q/(2 V_a) + C_mde de + C_mdf df)
    n = qbar S b (C_n0 + C_nb beta + C_np b p/(2 V_a) + C_nr b r/(2 V_a) + C_nda da + C_ndr dr)
    X_body = -D cos(alpha) + L sin(alpha),  Z_body = -D sin(alpha) - L cos(alpha)

(linear in alpha: no stall model; the approach stays far below stall.  P0's drag is linear;
C_Dk adds the induced drag of data sets that have it, JSBSim's K CL^2, zero by default; the
elevator drag term is signed as in P0 and Beard & McLain.)  MuJoCo's body frame
is FLU, so at the boundary y and z flip: v_FRD = (u, -v, -w), omega_FRD = (p, -q, -r), and
the FRD force and moment go back the same way.  Everything is per trial, (n, ...) arrays;
zero airspeed gives zero force.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from mjctl import frames

FLU_FROM_FRD = np.array([1.0, -1.0, -1.0])  # y and z flip between the two body conventions


@dataclass(frozen=True)
class FixedWingCoefficients:
    """Geometry (m, m^2), air density (kg/m^3) and non-dimensional derivatives (per rad)."""

    S: float
    b: float
    c: float
    rho: float = 1.2682
    CL0: float = 0.0
    CLa: float = 0.0
    CLq: float = 0.0
    CLde: float = 0.0
    CLdf: float = 0.0
    CD0: float = 0.0
    CDa: float = 0.0
    CDq: float = 0.0
    CDde: float = 0.0
    CDdf: float = 0.0
    CDk: float = 0.0  # induced drag factor: C_D += C_Dk C_L^2
    CY0: float = 0.0
    CYb: float = 0.0
    CYp: float = 0.0
    CYr: float = 0.0
    CYda: float = 0.0
    CYdr: float = 0.0
    Cl0: float = 0.0
    Clb: float = 0.0
    Clp: float = 0.0
    Clr: float = 0.0
    Clda: float = 0.0
    Cldr: float = 0.0
    Cm0: float = 0.0
    Cma: float = 0.0
    Cmq: float = 0.0
    Cmde: float = 0.0
    Cmdf: float = 0.0
    Cn0: float = 0.0
    Cnb: float = 0.0
    Cnp: float = 0.0
    Cnr: float = 0.0
    Cnda: float = 0.0
    Cndr: float = 0.0

    @classmethod
    def from_dict(cls, d: dict) -> FixedWingCoefficients:
        """From a params.toml table; unknown keys are an error naming the known ones."""
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(d) - known)
        if unknown:
            raise ValueError(f"unknown aerodynamic coefficient(s) {', '.join(unknown)}; known: {', '.join(sorted(known))}")
        return cls(**{k: float(v) for k, v in d.items()})


def air_data(rotmat: np.ndarray, vel_world: np.ndarray, wind_world: np.ndarray) -> tuple[np.ndarray, ...]:
    """(V_a, alpha, beta, v_FRD): airspeed (n,) m/s, angles (n,) rad and the wind-relative body
    velocity (n, 3) in FRD, from body-to-world FLU rotations and world velocities."""
    v_frd = frames.rotate_t(rotmat, vel_world - wind_world) * FLU_FROM_FRD
    va = np.sqrt((v_frd * v_frd).sum(axis=1))
    alpha = np.arctan2(v_frd[:, 2], v_frd[:, 0])
    beta = np.arcsin(np.clip(v_frd[:, 1] / np.maximum(va, 1e-9), -1.0, 1.0))
    return va, alpha, beta, v_frd


def body_forces_frd(k: FixedWingCoefficients, va, alpha, beta, omega_frd, surfaces) -> tuple[np.ndarray, np.ndarray]:
    """Aerodynamic force (n, 3) N and moment (n, 3) N m about the CoM, FRD body frame.

    ``surfaces`` (n, 4): flap, elevator, aileron, rudder deflections, rad (positive: flap
    down, trailing edge down elevator, right aileron down... the data set's own signs).
    """
    df, de, da, dr = (surfaces[:, i] for i in range(4))
    p, q, r = omega_frd[:, 0], omega_frd[:, 1], omega_frd[:, 2]
    qbar_s = 0.5 * k.rho * va * va * k.S
    inv2v = np.where(va > 1e-6, 1.0 / (2.0 * np.maximum(va, 1e-6)), 0.0)
    cq, bp, br = k.c * q * inv2v, k.b * p * inv2v, k.b * r * inv2v
    cl = k.CL0 + k.CLa * alpha + k.CLq * cq + k.CLde * de + k.CLdf * df
    lift = qbar_s * cl
    drag = qbar_s * (k.CD0 + k.CDa * alpha + k.CDq * cq + k.CDde * de + k.CDdf * df + k.CDk * cl * cl)
    side = qbar_s * (k.CY0 + k.CYb * beta + k.CYp * bp + k.CYr * br + k.CYda * da + k.CYdr * dr)
    ca, sa = np.cos(alpha), np.sin(alpha)
    force = np.stack([-drag * ca + lift * sa, side, -drag * sa - lift * ca], axis=1)
    roll = qbar_s * k.b * (k.Cl0 + k.Clb * beta + k.Clp * bp + k.Clr * br + k.Clda * da + k.Cldr * dr)
    pitch = qbar_s * k.c * (k.Cm0 + k.Cma * alpha + k.Cmq * cq + k.Cmde * de + k.Cmdf * df)
    yaw = qbar_s * k.b * (k.Cn0 + k.Cnb * beta + k.Cnp * bp + k.Cnr * br + k.Cnda * da + k.Cndr * dr)
    return force, np.stack([roll, pitch, yaw], axis=1)


def aero_wrench(k: FixedWingCoefficients, rotmat: np.ndarray, vel_world: np.ndarray, omega_body_flu: np.ndarray,
                surfaces: np.ndarray, wind_world: np.ndarray | None = None) -> np.ndarray:
    """World wrench (n, 6) (force N, torque N m about the CoM) for ``xfrc_applied``.

    ``omega_body_flu`` is MuJoCo's free-joint angular velocity (body frame, FLU)."""
    wind = np.zeros_like(vel_world) if wind_world is None else wind_world
    va, alpha, beta, _ = air_data(rotmat, vel_world, wind)
    force, moment = body_forces_frd(k, va, alpha, beta, omega_body_flu * FLU_FROM_FRD, surfaces)
    wrench = np.empty((rotmat.shape[0], 6))
    wrench[:, :3] = frames.rotate(rotmat, force * FLU_FROM_FRD)
    wrench[:, 3:] = frames.rotate(rotmat, moment * FLU_FROM_FRD)
    return wrench


def at_body_com(wrench: np.ndarray, rotmat: np.ndarray, com_body: np.ndarray) -> np.ndarray:
    """``wrench`` (n, 6), world force and torque about the body origin (the reference CG of the
    aerodynamic data), as ``xfrc_applied`` wants it: MuJoCo applies that at the body's own centre
    of mass ``com_body`` (body frame, ``model.body_ipos``), so the torque gains (origin - com) x F."""
    out = wrench.copy()
    out[:, 3:] += frames.cross(frames.rotate(rotmat, np.broadcast_to(-np.asarray(com_body, float), wrench[:, :3].shape)),
                               wrench[:, :3])
    return out


def trim_glide(k: FixedWingCoefficients, mass_kg: float, airspeed: float, gamma_rad: float, flap_rad: float,
               thrust_max_n: float, gravity: float = 9.81) -> dict[str, float]:
    """Steady wings-level flight on a straight path of flight-path angle ``gamma_rad``
    (negative: descending) at ``airspeed`` with the flaps at ``flap_rad``: the angle of attack,
    elevator and throttle (thrust along body x, through the CoM) that zero the body forces and
    the pitching moment.  Returns alpha, pitch (= alpha + gamma), elevator, throttle (0..1),
    thrust (N); ValueError if no trim exists or it needs a throttle outside [0, 1].
    """
    import scipy.optimize

    def residual(x):
        alpha, de, thrust = x
        f, m = body_forces_frd(k, np.array([airspeed]), np.array([alpha]), np.zeros(1), np.zeros((1, 3)),
                               np.array([[flap_rad, de, 0.0, 0.0]]))
        theta = alpha + gamma_rad
        return [f[0, 0] + thrust - mass_kg * gravity * np.sin(theta), f[0, 2] + mass_kg * gravity * np.cos(theta),
                m[0, 1]]

    guess = [0.1, 0.0, 0.3 * thrust_max_n]
    sol, _, ok, msg = scipy.optimize.fsolve(residual, guess, full_output=True, xtol=1e-12)
    if ok != 1 or np.max(np.abs(residual(sol))) > 1e-6 * mass_kg * gravity:
        raise ValueError(f"no trim at {airspeed} m/s, gamma {np.rad2deg(gamma_rad):.2f} deg: {msg}")
    alpha, de, thrust = (float(v) for v in sol)
    if not 0.0 <= thrust <= thrust_max_n:
        raise ValueError(f"trim needs thrust {thrust:.0f} N outside [0, {thrust_max_n:.0f}] N")
    return {"alpha": alpha, "pitch": alpha + gamma_rad, "elevator": de, "throttle": thrust / thrust_max_n,
            "thrust": thrust}
