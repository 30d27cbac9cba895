"""How the closed loop's cost grows with the batch size N and with the control rate.

    .venv/bin/python scripts/bench_scaling.py [--trials 1,10,50,100,200] [--rates 500,250,100]

Runs ``mjctl bench`` (bare Batch.step vs our batch closed loop, same scene, same N) for each
N at the default rates, then for each control rate at N = 100 with the force models at the
control rate (capped at 500 Hz), and prints one markdown table; ratios, not absolute times,
are what carry across machines.
"""

from __future__ import annotations

import argparse

from mjctl.bench import bench


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--task", default="perch.case2")
    ap.add_argument("--trials", default="1,10,50,100,200")
    ap.add_argument("--rates", default="500,250,100")
    args = ap.parse_args()
    rows = []
    for n in (int(x) for x in args.trials.split(",")):
        rows.append((n, 500, 500, bench(args.task, trials=n)))
    for hz in (int(x) for x in args.rates.split(",")):
        force_hz = min(hz, 500)
        over = [f"sim.control_dt_s={1 / hz}", f"sim.force_dt_s={1 / force_hz}"]
        rows.append((100, hz, force_hz, bench(args.task, trials=100, overrides=over)))
    print("| N | control Hz | force Hz | bare steps/s | batch steps/s | b/a | episode steps/s | c/a |")
    print("|---|---|---|---|---|---|---|---|")
    for n, hz, fhz, r in rows:
        print(f"| {n} | {hz} | {fhz} | {r['bare_steps_per_s']:.0f} | {r['batch_steps_per_s']:.0f} | "
              f"{r['batch_over_bare']:.2f} | {r['episode_steps_per_s']:.0f} | {r['episode_over_bare']:.4f} |")


if __name__ == "__main__":
    main()
