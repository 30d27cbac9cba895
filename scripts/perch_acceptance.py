"""Perching acceptance over seeds: completed and strict (touch once, < 1 deg, < 1 cm) counts.

    .venv/bin/python scripts/perch_acceptance.py perch.case1 --trials 4 [--gain wn=2,2,3,12,12,6] [--set k=v]

This is the command behind the tuning grid in controllers/tuning.py.
"""

import argparse

import numpy as np

from mjctl.controllers import CONTROLLERS, make
from mjctl.runner import run_batch
from mjctl.tasks import registry
from mjctl.tasks.perch import perch_acceptance


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("task")
    p.add_argument("--trials", type=int, default=4)
    p.add_argument("--controllers", default=",".join(CONTROLLERS.names("perch")))
    p.add_argument("--set", action="append", default=[])
    p.add_argument("--gain", action="append", default=[])
    a = p.parse_args()
    cfg = registry.config(a.task, a.set)
    gains = dict(g.split("=", 1) for g in a.gain)
    total = [0, 0]
    for name in a.controllers.split(","):
        sc = registry.entry(a.task).scenario(cfg)
        results = run_batch(sc, make(name, sc.params, cfg.sim.control_dt_s, gains), np.arange(a.trials), a.task)
        checks = [perch_acceptance(sc, r.arrays, r.status) for r in results]
        done = sum(r.status == "completed" for r in results)
        strict = sum(c["ok"] for c in checks)
        total[0] += done
        total[1] += strict
        rows = "  ".join(f"s{r.seed}:{r.status[:4]} pe{c['pitch_error_deg']:+.1f} sl{100 * c['slide_m']:.1f}cm"
                         for r, c in zip(results, checks, strict=True))
        print(f"{name:6s} completed {done}/{a.trials} strict {strict}/{a.trials}   {rows}")
    print(f"all    completed {total[0]} strict {total[1]}")


if __name__ == "__main__":
    main()
