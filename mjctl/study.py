"""Monte Carlo controller comparisons: trials in lock-step batches, tables, figures, JSON.

Trial i of every controller uses seed S + i (common random numbers: the same disturbances,
noise and model perturbation for each controller, so comparisons are paired).  Each batch of
trials runs in a worker process; its trajectories are written as it finishes, and a batch
that raises is retried one trial at a time, so one bad trial never loses the others.
"""

from __future__ import annotations

import csv
import json
import math
import traceback
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass, field
from pathlib import Path

from mjctl import metrics, trajectory
from mjctl.runner import run_batch


@dataclass
class TrialRecord:
    """One trial's outcome: status, samples, metrics per error channel, trajectory path."""

    controller: str
    seed: int
    status: str
    length: int = 0
    metrics: dict[str, dict[str, float]] = field(default_factory=dict)
    path: str = ""
    error: str = ""
    file_bytes: bytes = field(default=b"", repr=False)  # the trajectory file, in transit from a worker


def _job(task: str, overrides: list[str], controller: str, gains: dict, seeds: list[int], out_dir: str,
         nthread: int, log_every: int = 1, return_files: bool = False) -> list[TrialRecord]:
    """Run ``seeds`` of one controller as one batch (top level: picklable for workers).

    Metrics use every control sample; the trajectories are recorded and kept at every
    ``log_every``-th one (and the last), so that a 500-trial study stays a few hundred MB on
    disk and a batch a few hundred MB in memory.  Files are written under
    ``out_dir``, or with ``return_files`` handed back in ``TrialRecord.file_bytes`` (a worker
    on another machine need not see the client's disk).
    """
    from mjctl.controllers import make
    from mjctl.tasks import registry

    entry = registry.entry(task)
    cfg = registry.config(task, overrides)

    def batch(chunk: list[int]) -> list[TrialRecord]:
        scenario = entry.scenario(cfg)
        ctrl = make(controller, scenario.params, cfg.sim.control_dt_s, gains)
        records = []
        for res in run_batch(scenario, ctrl, chunk, task_name=task, nthread=nthread, log_every=log_every):
            full = res.metric_arrays  # every control sample
            errors = {ch: full[f"err/{ch}"] for ch in scenario.error_channels}
            m = scenario.trial_metrics(full["time"], errors, res.meta["outcome"]) if res.length >= 2 else {}
            path = Path(out_dir) / controller / f"trial_{res.seed:05d}.npz"
            data = trajectory.encode(res.arrays, res.meta)
            if not return_files:
                trajectory.write_bytes(path, data)
            records.append(TrialRecord(controller, res.seed, res.status, res.length, m, str(path),
                                       file_bytes=data if return_files else b""))
        return records

    try:
        return batch(seeds)
    except Exception:
        records = []
        for s in seeds:  # isolate the trial that fails
            try:
                records += batch([s])
            except Exception as exc:
                msg = f"{type(exc).__name__}: {exc}".splitlines()[0]
                records.append(TrialRecord(controller, s, "error", error=msg or traceback.format_exc(limit=1)))
        return records


def compare(task: str, controllers: list[str], trials: int, seed: int = 0, workers: int = 1,
            out_dir: str | Path = "out/study", overrides: list[str] | None = None,
            gains: dict | None = None, batch_size: int = 100, progress: bool = True, log_hz: float | None = 100.0,
            scheduler: str | None = None) -> dict:
    """Run the study; write metrics.csv, summary.json, table.md and figures; return the summary.

    Batches of ``batch_size`` trials run in ``workers`` local processes, or, with
    ``scheduler``, on a Dask distributed cluster: its address (``tcp://host:8786``) or
    ``"local"`` for a loopback LocalCluster of ``workers`` processes.  Trials are seeded one by
    one, so the result does not depend on how the study was split.

    The summary follows the ``--json`` contract: {"task", "trials", "seed", "results":
    {controller: {"failed": int, "metrics": {channel: {metric: {"mean", "std"}}}}}} over the
    task's table channels and metrics; metrics are over the trials whose status is one of the
    scenario's ``metric_statuses`` (perching: ran the whole episode; carrier: touched down),
    "failed" counts every trial whose status is not one of its ``ok_statuses`` (perched at the
    end; arrested), errors included.
    """
    from mjctl.controllers import CONTROLLERS
    from mjctl.tasks import registry

    if trials < 1:
        raise ValueError(f"--trials must be >= 1, got {trials}")
    if workers < 1:
        raise ValueError(f"--workers must be >= 1, got {workers}")
    for c in controllers:
        CONTROLLERS.get(c)
    overrides = list(overrides or [])
    if log_hz is not None and log_hz <= 0:
        raise ValueError(f"--log-hz must be > 0, got {log_hz}")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    control_dt = registry.config(task, overrides).sim.control_dt_s
    log_every = 1 if not log_hz else max(1, int(round(1.0 / (log_hz * control_dt))))
    seeds = [seed + i for i in range(trials)]
    if batch_size < 1:
        raise ValueError(f"--batch-size must be >= 1, got {batch_size}")
    chunks = [seeds[i:i + batch_size] for i in range(0, trials, batch_size)]
    work = _balance([(c, ch) for c in controllers for ch in chunks], workers)
    jobs = [(task, overrides, c, gains or {}, ch, str(out), 1 if workers > 1 or scheduler else 0, log_every,
             bool(scheduler)) for c, ch in work]
    records: list[TrialRecord] = []
    bar = _progress(len(jobs), progress)
    if scheduler:
        for recs in _run_on_dask(jobs, scheduler, workers):
            for r in recs:  # the client writes what the workers computed, as each batch lands
                if r.file_bytes:
                    trajectory.write_bytes(r.path, r.file_bytes)
                    r.file_bytes = b""
            records += recs
            bar.update(1)
    elif workers == 1:
        for job in jobs:
            records += _job(*job)
            bar.update(1)
    else:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            for recs in pool.map(_job, *zip(*jobs, strict=True)):
                records += recs
                bar.update(1)
    bar.close()
    scenario = registry.entry(task).scenario(registry.config(task, overrides))
    summary = summarize(task, trials, seed, controllers, records, scenario)
    write_outputs(out, task, summary, records)
    return summary


def _balance(work: list[tuple[str, list[int]]], workers: int) -> list[tuple[str, list[int]]]:
    """Split the last batches in halves until the count is a multiple of ``workers``, so that
    the last round of jobs keeps every worker busy (5 batches of 100 on 2 workers: 4 x 100 and
    2 x 50).  Trials are seeded one by one, so the split never changes a result."""
    work = list(work)
    i = len(work) - 1
    while workers > 1 and len(work) % workers and i >= 0:
        c, seeds = work[i]
        if len(seeds) > 1:
            half = len(seeds) // 2
            work[i:i + 1] = [(c, seeds[:half]), (c, seeds[half:])]
        i -= 1
    return work


def _run_on_dask(jobs: list[tuple], scheduler: str, workers: int):
    """Yield each job's records as it finishes on a Dask cluster (see ``compare``)."""
    try:
        from distributed import Client, LocalCluster, as_completed
    except ImportError:
        raise ValueError("--scheduler needs Dask distributed: pip install 'mjctl[dask]'") from None
    cluster = None
    try:
        if scheduler == "local":
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                                   dashboard_address=None)
            client = Client(cluster)
        else:
            try:
                client = Client(scheduler, timeout="5s")
            except (OSError, TimeoutError, ValueError) as exc:
                raise ValueError(f"--scheduler {scheduler}: cannot reach a Dask scheduler there "
                                 f"({type(exc).__name__}); expected tcp://HOST:PORT or 'local'") from None
        with client:
            futures = [client.submit(_job, *job, pure=False) for job in jobs]
            for future in as_completed(futures):
                yield future.result()
    finally:
        if cluster is not None:
            cluster.close()


def _progress(total: int, enabled: bool):
    try:
        from tqdm import tqdm

        return tqdm(total=total, desc="batches", disable=not enabled, leave=False)
    except ImportError:  # pragma: no cover
        class _Null:
            def update(self, n): ...
            def close(self): ...
        return _Null()


def summarize(task: str, trials: int, seed: int, controllers: list[str], records: list[TrialRecord],
              scenario) -> dict:
    """Mean and std of the scenario's table metrics per controller and channel (see ``compare``)."""
    results = {}
    for c in controllers:
        recs = [r for r in records if r.controller == c]
        full = [r for r in recs if r.status in scenario.metric_statuses and r.metrics]
        results[c] = {
            "failed": sum(r.status not in scenario.ok_statuses for r in recs),
            "status_counts": {s: sum(r.status == s for r in recs) for s in sorted({r.status for r in recs})},
            "metrics": {ch: {m: metrics.summarize([r.metrics[ch][m] for r in full]) for m in scenario.table_metrics}
                        for ch in scenario.table_channels} if full else {},
        }
    return {"task": task, "trials": trials, "seed": seed, "results": results}


def fmt_stat(stat: dict | None, digits: int = 3) -> str:
    """'mean ± std' of a summary cell, 'n/a' where no trial had the value."""
    if not stat or stat["mean"] is None:
        return "n/a"
    return f"{stat['mean']:.{digits}f} ± {stat['std']:.{digits}f}"


def paper_table(task: str) -> dict:
    from mjctl.tasks import registry

    return getattr(registry.entry(task), "paper_metrics", None) or {}


def tables_markdown(summary: dict, paper: dict, records=None) -> str:
    """P4-style Tables 1 (position) and 2 (attitude): ours mean ± std, the paper's beside."""
    lines = []
    groups = (("Table 1: position (m)", ("x", "y", "z")), ("Table 2: attitude (rad)", ("roll", "pitch", "yaw")))
    for title, channels in groups:
        lines += [f"### {title}", "", "| method | ch | " + " | ".join(f"{m} ours | {m} P4" for m in metrics.METRICS) + " |",
                  "|---|---|" + "---|---|" * len(metrics.METRICS)]
        for c, res in summary["results"].items():
            for ch in channels:
                ours = res["metrics"].get(ch, {})
                theirs = paper.get(c, {}).get(ch)
                cells = []
                for i, m in enumerate(metrics.METRICS):
                    cells += [fmt_stat(ours.get(m)), f"{theirs[i]:.3f}" if theirs else "-"]
                lines.append(f"| {c} | {ch} | " + " | ".join(cells) + " |")
        lines.append("")
    lines.append("failed trials (not perched to the end): " + ", ".join(
        f"{c} {r['failed']}/{summary['trials']} {r['status_counts']}" for c, r in summary["results"].items()))
    return "\n".join(lines) + "\n"


def write_outputs(out: Path, task: str, summary: dict, records: list[TrialRecord]) -> None:
    from mjctl.tasks import registry

    entry = registry.entry(task)
    with open(out / "metrics.csv", "w", newline="") as f:
        w = csv.writer(f)
        columns = next(([(ch, m) for ch, ms in r.metrics.items() for m in ms] for r in records if r.metrics), [])
        w.writerow(["controller", "seed", "status", "samples"] + [f"{ch}_{m}" for ch, m in columns] + ["error"])
        for r in sorted(records, key=lambda r: (r.controller, r.seed)):
            vals = [r.metrics.get(ch, {}).get(m, math.nan) for ch, m in columns]
            w.writerow([r.controller, r.seed, r.status, r.length] + [f"{v:.6g}" for v in vals] + [r.error])
    (out / "summary.json").write_text(json.dumps(summary, indent=1))
    (out / "trials.json").write_text(json.dumps([{k: v for k, v in asdict(r).items() if k != "file_bytes"}
                                                 for r in records], indent=1))
    report = entry.report or tables_markdown
    (out / "table.md").write_text(report(summary, paper_table(task), records))
    try:
        from mjctl import figures

        (entry.figures or figures.study_figures)(out, summary, records)
    except Exception as exc:  # figures never cost the numbers
        (out / "figures_error.txt").write_text(f"{type(exc).__name__}: {exc}\n")

