"""Closed-loop harness for the ACLS cascade (controllers/acls.py), work in progress (issue 4).

    .venv/bin/python scripts/acls_harness.py [--law ptc|ftc] [--error 3] [--only y] [--seconds 20]
                                             [--dob] [--predictor] [--p0-engine]

The A-4 alone in free air on a 3.5 deg, 68 m/s descending path (flaps 15 deg, trimmed), with
initial errors of ``--error`` in h (m), y (m), V (m/s) and error/3 deg in alpha and beta (or only
the one ``--only`` names); P0's servos and a 0.4 s engine lag (or P0's Eq. 85); prints the
errors and the commands once a second.
"""

from __future__ import annotations

import argparse
import tomllib

import mujoco
import numpy as np

from mjctl import assets, frames
from mjctl.actuators import P0_ENGINE_DEN, P0_ENGINE_NUM, ServoBank, TransferFunction, p0_servos
from mjctl.aero.fixedwing import FixedWingCoefficients, aero_wrench, trim_glide
from mjctl.controllers.acls import ACLSCascade

V0, GAMMA, FLAP, H0, DT_PHYS, DT_CTRL = 68.0, np.deg2rad(-3.5), np.deg2rad(15.0), 300.0, 0.001, 0.01


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--law", default="ptc", choices=("ptc", "ftc"))
    ap.add_argument("--error", type=float, default=3.0)
    ap.add_argument("--only", choices=("h", "y", "V", "alpha", "beta"))
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--dob", action="store_true")
    ap.add_argument("--predictor", action="store_true")
    ap.add_argument("--p0-engine", action="store_true")
    ap.add_argument("--time-scale", type=float, default=5.0, help="multiply P0's predefined times (default 5)")
    ap.add_argument("--times", default="", help="per-loop predefined times, e.g. y=60,h=50,chi=24 (s)")
    args = ap.parse_args()

    with open(assets.path("a4", "params.toml"), "rb") as f:
        a4 = tomllib.load(f)
    k = FixedWingCoefficients.from_dict(a4["aero"])
    t_max = a4["vehicle"]["thrust_max_n"]
    trim = trim_glide(k, a4["vehicle"]["mass_kg"], V0, GAMMA, FLAP, t_max)
    spec = mujoco.MjSpec.from_file(str(assets.path("a4", "model.xml")))
    spec.option.timestep, spec.option.density, spec.option.viscosity = DT_PHYS, 0.0, 0.0
    model = spec.compile()
    data = mujoco.MjData(model)

    e = args.error
    err = {"h": e, "y": e, "V": e, "alpha": np.deg2rad(e / 3), "beta": np.deg2rad(e / 3)}
    if args.only:
        err = {key: (v if key == args.only else 0.0) for key, v in err.items()}
    pitch, yaw = trim["pitch"] + err["alpha"], -err["beta"]
    data.qpos[3:7] = frames.quat_mul(np.array([[np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)]]),
                                     np.array([[np.cos(-pitch / 2), 0, np.sin(-pitch / 2), 0]]))[0]
    data.qpos[0:3] = [0.0, -err["y"], H0 + err["h"]]  # cross-track (right) is world -y
    speed = V0 + err["V"]
    data.qvel[0:3] = [speed * np.cos(GAMMA), 0.0, speed * np.sin(GAMMA)]

    engine = (TransferFunction(P0_ENGINE_NUM, P0_ENGINE_DEN, DT_PHYS) if args.p0_engine
              else TransferFunction([1.0], [0.4, 1.0], DT_PHYS))
    throttle0 = trim["throttle"] / engine.dc_gain
    engine.reset(1, steady_input=throttle0)
    cmd = np.array([[FLAP, trim["elevator"], 0.0, 0.0, throttle0]])
    from mjctl.controllers.acls import P0_TIMES

    times = {key: v * args.time_scale for key, v in P0_TIMES.items()}
    times.update({key: float(v) for key, v in (kv.split("=") for kv in args.times.split(",") if kv)})
    ctrl = ACLSCascade(args.law, a4, DT_CTRL, law=args.law, dob=args.dob, predictor=args.predictor, times=times)
    ctrl.reset(1, commands=cmd)
    servos = ServoBank(p0_servos(), DT_PHYS)
    servos.reset(1, initial=cmd[:, :4])
    every = int(round(DT_CTRL / DT_PHYS))
    print("    t     dh      dy     dV  dalpha   beta     mu |  flap   elev    ail    rud  thr")
    for step in range(int(args.seconds / DT_PHYS)):
        t = step * DT_PHYS
        rot = frames.quat_to_rotmat(data.qpos[None, 3:7])
        if step % every == 0:
            st = frames.wind_axes_state(rot, data.qvel[None, 0:3], data.qvel[None, 3:6])
            obs = {**st, "altitude": data.qpos[None, 2].copy(), "cross_track": -data.qpos[None, 1].copy()}
            h_ref = H0 + V0 * np.sin(GAMMA) * t
            ref = {"h": np.array([h_ref]), "h_rate": np.array([V0 * np.sin(GAMMA)]), "cross_rate": np.zeros(1),
                   "chi_path": np.zeros(1), "V": np.array([V0]), "alpha": np.array([trim["alpha"]])}
            cmd = ctrl(t, obs, ref)
            if step % 1000 == 0:
                d = np.rad2deg
                print(f"{t:5.1f} {obs['altitude'][0] - h_ref:6.2f} {obs['cross_track'][0]:7.2f} {st['V'][0] - V0:6.2f} "
                      f"{d(st['alpha'][0] - trim['alpha']):6.2f} {d(st['beta'][0]):6.2f} {d(st['mu'][0]):6.1f} | "
                      + " ".join(f"{v:6.1f}" for v in d(cmd[0, :4])) + f" {cmd[0, 4]:.2f}")
        surfaces = servos.step(cmd[:, :4])
        thrust = t_max * engine.step(cmd[:, 4:5])[0, 0]
        w = aero_wrench(k, rot, data.qvel[None, 0:3].copy(), data.qvel[None, 3:6].copy(), surfaces)
        w[0, :3] += thrust * rot[0, :, 0]
        data.xfrc_applied[model.body("a4").id] = w[0]
        mujoco.mj_step(model, data)
        if not np.isfinite(data.qpos).all():
            print(f"diverged at t = {t:.2f} s")
            break


if __name__ == "__main__":
    main()
