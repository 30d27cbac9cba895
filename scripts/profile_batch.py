"""Where the time of one lock-step batch goes: wall time per control period, per part.

    .venv/bin/python scripts/profile_batch.py [--trials 100] [--controller asocc] [--set k=v ...]

Wraps the scenario's methods, the controller and ``Batch.step`` with timers (a few us of
overhead per call) and runs a 3 s perch.case2 batch through ``mjctl.runner.run_batch``.
"""

from __future__ import annotations

import argparse
import time
from collections import defaultdict

import mujoco.batch
import numpy as np

from mjctl import bench, runner
from mjctl.controllers import make
from mjctl.tasks import registry

SCENARIO_PARTS = ("observe", "reference", "wrench", "refresh_state", "contact", "update_mission", "status",
                  "derived_channels", "metric_errors")


def _timed(fn, label, acc):
    def wrapper(*args, **kwargs):
        t0 = time.perf_counter()
        out = fn(*args, **kwargs)
        acc[label] += time.perf_counter() - t0
        return out
    return wrapper


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--task", default="perch.case2")
    ap.add_argument("--trials", type=int, default=100)
    ap.add_argument("--controller", default="asocc")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--log-every", type=int, default=5, help="record every k-th control sample (a study's 100 Hz: 5)")
    args = ap.parse_args()
    cfg = registry.config(args.task, bench.short_episode(3.0) + args.set)
    sc = registry.entry(args.task).scenario(cfg)
    acc: dict[str, float] = defaultdict(float)
    for name in SCENARIO_PARTS:
        setattr(sc, name, _timed(getattr(sc, name), name, acc))
    ctrl = make(args.controller, sc.params, cfg.sim.control_dt_s)
    # __call__ is looked up on the type: time it through a subclass
    timed_ctrl = type("Timed", (type(ctrl),), {"__call__": _timed(type(ctrl).__call__, "controller", acc)})
    ctrl.__class__ = timed_ctrl
    step = mujoco.batch.Batch.step
    mujoco.batch.Batch.step = _timed(step, "Batch.step (physics)", acc)
    runner._Recorder.add = _timed(runner._Recorder.add, "recorder", acc)
    t0 = time.perf_counter()
    runner.run_batch(sc, ctrl, np.arange(args.trials), log_every=args.log_every)
    total = time.perf_counter() - t0
    mujoco.batch.Batch.step = step
    per = 1e6 / sc.n_control
    print(f"{args.task}, N = {args.trials}, control {1 / cfg.sim.control_dt_s:.0f} Hz, force models "
          f"{1 / cfg.sim.force_dt_s:.0f} Hz, physics {1 / cfg.sim.physics_dt_s:.0f} Hz: "
          f"{total * per:.0f} us per control period")
    for label, seconds in sorted(acc.items(), key=lambda kv: -kv[1]):
        print(f"  {label:22s} {seconds * per:7.0f} us  {100 * seconds / total:5.1f} %")
    rest = total - sum(acc.values())
    print(f"  {'runner loop (rest)':22s} {rest * per:7.0f} us  {100 * rest / total:5.1f} %")


if __name__ == "__main__":
    main()
