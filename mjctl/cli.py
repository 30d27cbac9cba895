"""``mjctl`` command line: list, run, compare, view, render, bench."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path


def _gains(items: list[str]) -> dict[str, str]:
    out = {}
    for item in items:
        if "=" not in item:
            raise ValueError(f"--gain {item!r}: expected name=value")
        k, v = item.split("=", 1)
        out[k.strip()] = v.strip()
    return out


def _cmd_list(args) -> int:
    from mjctl.controllers import CONTROLLERS
    from mjctl.tasks import TASKS

    if args.what in ("tasks", "all"):
        for n in TASKS.names():
            print(f"task        {n:20s} tags: {', '.join(TASKS.tags(n))}")
    if args.what in ("controllers", "all"):
        for n in CONTROLLERS.names():
            print(f"controller  {n:20s} tags: {', '.join(CONTROLLERS.tags(n))}")
    return 0


def _cmd_run(args) -> int:
    from mjctl import trajectory
    from mjctl.controllers import make
    from mjctl.runner import run_episode
    from mjctl.tasks import registry

    env = registry.load(args.task, seed=args.seed, overrides=args.set)
    sc = env.task.scenario
    controller = make(args.controller, sc.params, sc.cfg.sim.control_dt_s, _gains(args.gain))
    viewer = None
    if args.view:
        from mjctl import viewer as viewer_mod

        viewer = viewer_mod.start([], host=args.host, port=args.port, live_model_xml=sc.spec_xml)
        _announce(viewer, args)
    t0 = time.perf_counter()
    result = run_episode(env, controller, task_name=args.task,
                         on_step=viewer.live_update if viewer is not None else None)
    wall = time.perf_counter() - t0
    path = trajectory.save(args.output, result.arrays, result.meta)
    a = result.arrays
    print(f"{args.task} {args.controller} seed {args.seed}: {result.status} after {a['time'][-1]:.2f} s "
          f"({result.length} samples, {wall:.1f} s wall)")
    if result.meta.get("outcome"):
        print("  " + ", ".join(f"{k} {v:.3f}" if isinstance(v, float) else f"{k} {v}"
                               for k, v in result.meta["outcome"].items()))
    if result.length >= 2:
        m = sc.trial_metrics(a["time"], {ch: a[f"err/{ch}"] for ch in sc.error_channels}, result.meta["outcome"])
        for ch, values in m.items():
            print(f"  {ch:12s} " + "  ".join(f"{k} {v:.4f}" for k, v in values.items()))
    print(f"trajectory: {path}")
    if viewer is not None:
        viewer.set_runs([viewer_mod.run_from_arrays(result.arrays, result.meta, viewer_mod.PALETTE[0], str(path))])
        print("replaying in the viewer; Ctrl-C to stop")
        viewer_mod.serve_forever(viewer)
    return 0


def _announce(viewer, args) -> None:
    url = f"http://{args.host}:{args.port}"
    print(f"viewer: {url}", flush=True)
    if not args.no_browser:
        import webbrowser

        try:
            webbrowser.open(url)
        except Exception:  # no browser on a headless machine: the URL is printed
            pass


def _cmd_view(args) -> int:
    from mjctl import viewer

    v = viewer.start(args.paths, host=args.host, port=args.port)
    _announce(v, args)
    viewer.serve_forever(v)
    return 0


def _cmd_compare(args) -> int:
    from mjctl import study

    controllers = [c.strip() for c in args.controllers.split(",") if c.strip()]
    out = Path(args.output)
    t0 = time.perf_counter()
    summary = study.compare(args.task, controllers, args.trials, seed=args.seed, workers=args.workers,
                            out_dir=out, overrides=args.set, gains=_gains(args.gain), progress=not args.quiet,
                            log_hz=args.log_hz, scheduler=args.scheduler, batch_size=args.batch_size)
    wall = time.perf_counter() - t0
    print((out / "table.md").read_text())
    if args.json:
        contract = {k: summary[k] for k in ("task", "trials", "seed")}
        contract["results"] = {c: {"failed": r["failed"], "metrics": r["metrics"]} for c, r in summary["results"].items()}
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(json.dumps(contract, indent=1))
    print(f"{args.trials} trials x {len(controllers)} controllers in {wall:.1f} s wall")
    print(f"table: {out / 'table.md'}   per-trial metrics: {out / 'metrics.csv'}")
    print(f"figures: {', '.join(str(p) for p in sorted(out.glob('fig_*.png')))}")
    print(f"trajectories: {out}/<controller>/trial_<seed>.npz" + (f"   json: {args.json}" if args.json else ""))
    return 0


def _cmd_render(args) -> int:
    from mjctl.render import render_video

    try:
        w, h = (int(v) for v in args.size.lower().split("x"))
    except ValueError:
        raise ValueError(f"--size {args.size!r}: expected WIDTHxHEIGHT, e.g. 1280x720") from None
    t0 = time.perf_counter()
    path, n = render_video([args.file, *args.compare], args.output, camera=args.camera, size=(w, h), fps=args.fps,
                           quality=args.quality, progress=not args.quiet)
    print(f"{path}: {n} frames at {args.fps:g} fps ({time.perf_counter() - t0:.1f} s wall)")
    return 0


def _cmd_bench(args) -> int:
    from mjctl.bench import bench, format_report

    result = bench(args.task, args.trials, controller=args.controller, duration_s=args.duration, overrides=args.set)
    print(format_report(result))
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(json.dumps(result, indent=1))
    return 0


def _viewer_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--host", default="127.0.0.1", help="address to bind (default loopback only)")
    p.add_argument("--port", type=int, default=8080)
    p.add_argument("--no-browser", action="store_true", help="do not try to open a browser")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="mjctl", description="MuJoCo flight-control sandbox")
    sub = p.add_subparsers(dest="command", required=True)
    ls = sub.add_parser("list", help="registered tasks and controllers")
    ls.add_argument("what", nargs="?", default="all", choices=("all", "tasks", "controllers"))
    ls.set_defaults(func=_cmd_list)

    run = sub.add_parser("run", help="one episode through the dm-control task, written as a trajectory")
    run.add_argument("task")
    run.add_argument("--controller", required=True)
    run.add_argument("--seed", type=int, default=0)
    run.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE")
    run.add_argument("--gain", action="append", default=[], metavar="NAME=VALUE")
    run.add_argument("-o", "--output", default="run.npz")
    run.add_argument("--view", action="store_true", help="stream the run to the web viewer while it simulates")
    _viewer_args(run)
    run.set_defaults(func=_cmd_run)
    view = sub.add_parser("view", help="browse trajectories (files, or one study folder) in a web viewer")
    view.add_argument("paths", nargs="+", metavar="FILE|DIR")
    _viewer_args(view)
    view.set_defaults(func=_cmd_view)

    cmp_ = sub.add_parser("compare", help="Monte Carlo comparison of controllers (paired seeds)")
    cmp_.add_argument("task")
    cmp_.add_argument("--controllers", required=True, help="comma-separated, e.g. asocc,socc")
    cmp_.add_argument("--trials", type=int, default=10)
    cmp_.add_argument("--seed", type=int, default=0)
    cmp_.add_argument("--workers", type=int, default=1)
    cmp_.add_argument("--batch-size", type=int, default=100, help="trials per lock-step batch (one job)")
    cmp_.add_argument("--scheduler", default=None, metavar="ADDRESS|local",
                      help="run batches on a Dask cluster (tcp://host:port), or 'local' for a loopback LocalCluster")
    cmp_.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE")
    cmp_.add_argument("--gain", action="append", default=[], metavar="NAME=VALUE")
    cmp_.add_argument("-o", "--output", default="out/study")
    cmp_.add_argument("--json", default=None)
    cmp_.add_argument("--log-hz", type=float, default=100.0,
                      help="sample rate of the trajectory files (metrics always use every control sample)")
    cmp_.add_argument("--quiet", action="store_true")
    cmp_.set_defaults(func=_cmd_compare)
    ren = sub.add_parser("render", help="offscreen MP4 of a trajectory (EGL), or several side by side")
    ren.add_argument("file")
    ren.add_argument("--compare", nargs="*", default=[], metavar="FILE2")
    ren.add_argument("-o", "--output", default="run.mp4")
    ren.add_argument("--camera", default="track")
    ren.add_argument("--size", default="1280x720")
    ren.add_argument("--fps", type=float, default=30.0)
    ren.add_argument("--quality", default="fast", choices=("fast", "full"))
    ren.add_argument("--quiet", action="store_true")
    ren.set_defaults(func=_cmd_render)
    bn = sub.add_parser("bench", help="closed-loop throughput against bare MuJoCo, side by side")
    bn.add_argument("--task", default="perch.case2")
    bn.add_argument("--trials", type=int, default=100)
    bn.add_argument("--controller", default="asocc")
    bn.add_argument("--duration", type=float, default=3.0, help="episode length, s")
    bn.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE")
    bn.add_argument("--json", default=None)
    bn.set_defaults(func=_cmd_bench)
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    from mjctl.config import ConfigError
    from mjctl.registry import UnknownNameError
    from mjctl.render import RenderError
    from mjctl.trajectory import TrajectoryError

    try:
        return args.func(args)
    except (UnknownNameError, ConfigError, TrajectoryError, RenderError, ValueError) as exc:
        print(f"mjctl: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
