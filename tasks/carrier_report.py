"""What a carrier-landing study writes besides the numbers: P0's Tables 1-2 beside ours, the
Experiment 1 convergence table, and figures like P0's Figs. 3-16 (matplotlib, Agg)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from mjctl import trajectory
from mjctl.study import fmt_stat

from .carrier import ERROR_CHANNELS, SWEEP, SWEEP_VALUES, TABLE_CHANNELS, TABLE_METRICS

# P0's claim for Experiment 1 (Sec. 5.2): altitude within 10 s, lateral within 12 s, V, alpha
# and beta within 5 s; and the loop whose predefined time bounds each state
P0_CONVERGENCE_S = {"longitudinal": 10.0, "lateral": 12.0, "V": 5.0, "alpha": 5.0, "beta": 5.0}
LOOP_OF = {"longitudinal": "h", "lateral": "y", "V": "V", "alpha": "attitude", "beta": "attitude"}
UNITS = {"longitudinal": "m", "lateral": "m", "V": "m/s", "alpha": "deg", "beta": "deg"}
COLORS = {"ftc": "tab:blue", "ptc": "tab:green", "ptc_dob": "tab:orange", "ptc_dobp": "tab:red"}


def _best(summary: dict, ch: str, m: str) -> str | None:
    means = {c: r["metrics"].get(ch, {}).get(m, {}).get("mean") for c, r in summary["results"].items()}
    means = {c: v for c, v in means.items() if v is not None and np.isfinite(v)}
    return min(means, key=means.get) if means else None


def tables_markdown(summary: dict, paper: dict, records=None) -> str:
    """P0 Tables 1 (longitudinal) and 2 (lateral): ours (mean ± std over the trials that touched
    down) beside P0's, which controller is best per index in each, and every trial's status."""
    lines = []
    titles = {"longitudinal": "Table 1: longitudinal (height above the DSP; PE along the deck from the DTP), m",
              "lateral": "Table 2: lateral (cross-track; PE across the deck), m"}
    for ch in TABLE_CHANNELS:
        lines += [f"### {titles[ch]}", "",
                  "| method | " + " | ".join(f"{m} ours | {m} P0" for m in TABLE_METRICS) + " |",
                  "|---|" + "---|---|" * len(TABLE_METRICS)]
        for c, res in summary["results"].items():
            theirs = paper.get(c, {}).get(ch)
            cells = []
            for i, m in enumerate(TABLE_METRICS):
                cells += [fmt_stat(res["metrics"].get(ch, {}).get(m), 2), f"{theirs[i]:.2f}" if theirs else "-"]
            lines.append(f"| {c} | " + " | ".join(cells) + " |")
        ours = ", ".join(f"{m} {_best(summary, ch, m)}" for m in TABLE_METRICS)
        p0 = ", ".join(f"{m} {min(paper, key=lambda c: paper[c][ch][i])}" for i, m in enumerate(TABLE_METRICS)) \
            if paper else "-"
        lines += ["", f"lowest mean, ours: {ours}", f"lowest, P0: {p0}", ""]
    lines.append("ME: largest |error| after P0's predefined time of the loop (h 10 s, y 12 s), up to touchdown; "
                 "IAE, ITAE from the start to touchdown; PE: the hook's touchdown point from the DTP.")
    lines.append("trials (arrested = landed and stopped by a wire): " + ", ".join(
        f"{c} {r['status_counts']}" for c, r in summary["results"].items()))
    return "\n".join(lines) + "\n"


def convergence_markdown(summary: dict, paper: dict, records=None) -> str:
    """Experiment 1: per state and initial error, the time (s) from which the error stays
    within 5 % of its start (or a small floor), against our loops' predefined times and P0's
    claim."""
    from mjctl.controllers.acls import TIMES

    lines = []
    by = {}
    for r in records or []:
        ch, value = SWEEP[r.seed % len(SWEEP)]
        tc = r.metrics.get(ch, {}).get("Tc", float("nan")) if r.metrics else float("nan")
        by[(r.controller, ch, value)] = (tc, r.status)
    for c in summary["results"]:
        lines += [f"### Experiment 1, {c}: convergence time (s) per initial error", "",
                  "| state (unit) | " + " | ".join(f"{v:+g}" for v in SWEEP_VALUES)
                  + " | our bound (predefined time) | P0's claim |",
                  "|---|" + "---|" * len(SWEEP_VALUES) + "---|---|"]
        for ch in ERROR_CHANNELS:
            cells = []
            for v in SWEEP_VALUES:
                tc, status = by.get((c, ch, v), (float("nan"), "missing"))
                cells.append("-" if v == 0 else (f"{tc:.1f}" if np.isfinite(tc) else
                                                  ("not yet" if status == "completed" else status)))
            lines.append(f"| {ch} ({UNITS[ch]}) | " + " | ".join(cells)
                         + f" | {TIMES[LOOP_OF[ch]]:g} | {P0_CONVERGENCE_S[ch]:g} |")
        lines.append("")
    lines.append("Converged: |e| stays within max(5 % of |e(0)|, floor) to the end of the 30 s run (floors 0.05 m, "
                 "0.05 m/s, 0.05 deg); 'not yet': still outside it at the end of the run.  Our bounds are P0's predefined times x "
                 "P0_TIME_SCALE (controllers/acls.py): with P0's own times the cascade is unstable on this aircraft.")
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------------------ figures
def _runs(records) -> dict[str, dict]:
    out = {}
    for r in sorted(records, key=lambda r: r.seed):
        if r.path and r.controller not in out and Path(r.path).exists():
            arrays, meta = trajectory.load(r.path)
            out[r.controller] = {"a": arrays, "meta": meta}
    return out


def _until_touchdown(run: dict) -> slice:
    td = run["meta"].get("outcome", {}).get("touchdown_time_s")
    t = run["a"]["time"]
    return slice(0, int(np.searchsorted(t, td, side="right")) if td is not None else len(t))


def experiment2_figures(out: Path, summary: dict, records) -> list[Path]:
    """P0 Figs. 8-16 for the lowest seed of each controller: longitudinal and lateral paths and
    errors, air data, flight states, and actual vs observed vs predicted disturbance."""
    from mjctl.figures import plt, save_figure  # pyplot on the Agg backend that mjctl.figures sets

    runs = _runs(records)
    if not runs:
        return []
    paths = []
    slope = np.tan(np.deg2rad(next(iter(runs.values()))["meta"]["config"]["approach"]["glide_slope_deg"]))

    fig, axes = plt.subplots(2, 2, figsize=(12, 7))
    for name, run in runs.items():
        a, s = run["a"], _until_touchdown(run)
        dist = a["ref/h"][s] / slope
        col = COLORS.get(name)
        axes[0, 0].plot(dist, a["obs/altitude"][s], color=col, lw=1, label=name)
        axes[1, 0].plot(a["time"][s], a["err/longitudinal"][s], color=col, lw=1)
        axes[0, 1].plot(dist, a["obs/cross_track"][s], color=col, lw=1, label=name)
        axes[1, 1].plot(a["time"][s], a["err/lateral"][s], color=col, lw=1)
    a, s = next(iter(runs.values()))["a"], slice(None)
    axes[0, 0].plot(a["ref/h"][s] / slope, a["ref/h"][s], "k--", lw=0.8, label="DSP")
    axes[0, 0].set(xlabel="distance to the DTP (m)", ylabel="height above the deck (m)", title="longitudinal path (P0 Fig. 8)")
    axes[0, 0].invert_xaxis()
    axes[0, 1].axhline(0.0, color="k", ls="--", lw=0.8)
    axes[0, 1].set(xlabel="distance to the DTP (m)", ylabel="cross-track, right (m)", title="lateral path (P0 Fig. 10)")
    axes[0, 1].invert_xaxis()
    axes[1, 0].set(xlabel="time (s)", ylabel="altitude error (m)", title="P0 Fig. 9")
    axes[1, 1].set(xlabel="time (s)", ylabel="lateral error (m)", title="P0 Fig. 11")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(f"{summary['task']}: landing paths and errors, to touchdown")
    paths.append(save_figure(fig, out / "fig_paths.png"))

    fig, axes = plt.subplots(3, 3, figsize=(13, 8), sharex=True)
    keys = [("obs/V", "V (m/s)", 1.0), ("obs/alpha", "alpha (deg)", 57.2958), ("obs/beta", "beta (deg)", 57.2958),
            ("obs/gamma", "gamma (deg)", 57.2958), ("obs/chi", "chi (deg)", 57.2958), ("obs/mu", "mu (deg)", 57.2958),
            ("obs/p", "p (deg/s)", 57.2958), ("obs/q", "q (deg/s)", 57.2958), ("obs/r", "r (deg/s)", 57.2958)]
    for ax, (key, label, k) in zip(axes.flat, keys, strict=True):
        for name, run in runs.items():
            a, s = run["a"], _until_touchdown(run)
            ax.plot(a["time"][s], k * a[key][s], color=COLORS.get(name), lw=0.8, label=name)
        ax.set_ylabel(label)
    axes[0, 0].legend(fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    fig.suptitle("air data and flight states (P0 Figs. 12-15)")
    paths.append(save_figure(fig, out / "fig_states.png"))

    shown = next((c for c in ("ptc_dobp", "ptc_dob") if c in runs), None)
    if shown is not None:
        a, s = runs[shown]["a"], _until_touchdown(runs[shown])
        fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
        for ax, ch, label in ((axes[0], "h", "climb-rate disturbance d_h (m/s)"),
                              (axes[1], "y", "cross-track disturbance d_y (m/s)")):
            ax.plot(a["time"][s], a[f"truth/d_{ch}"][s], "k", lw=0.8, label="actual (the wind)")
            ax.plot(a["time"][s], a[f"diag/d_obs_{ch}"][s, 0], "tab:blue", lw=0.8, label="observed (PTDOB)")
            if shown == "ptc_dobp":
                ax.plot(a["time"][s], a[f"diag/d_comp_{ch}"][s, 0], "tab:red", lw=0.8, ls="--",
                        label="predicted (FFRLS d_cp)")
            ax.set_ylabel(label)
        axes[0].legend(fontsize=7)
        axes[1].set_xlabel("time (s)")
        fig.suptitle(f"{shown}: actual vs observed vs predicted disturbance (P0 Fig. 16)")
        paths.append(save_figure(fig, out / "fig_disturbance.png"))
    return paths


def experiment1_figures(out: Path, summary: dict, records) -> list[Path]:
    """P0 Figs. 3-7: each state's error from every initial error, first controller."""
    from mjctl.figures import plt, save_figure  # pyplot on the Agg backend that mjctl.figures sets

    first = next(iter(summary["results"]), None)
    recs = sorted((r for r in records if r.controller == first and r.path and Path(r.path).exists()),
                  key=lambda r: r.seed)
    if not recs:
        return []
    fig, axes = plt.subplots(len(ERROR_CHANNELS), 1, figsize=(9, 12), sharex=True)
    cmap = plt.get_cmap("coolwarm")
    for r in recs:
        ch, value = SWEEP[r.seed % len(SWEEP)]
        if value == 0:
            continue
        a, _ = trajectory.load(r.path)
        j = ERROR_CHANNELS.index(ch)
        k = np.rad2deg(1.0) if ch in ("alpha", "beta") else 1.0
        axes[j].plot(a["time"], k * a[f"err/{ch}"], color=cmap((value + 3) / 6), lw=1, label=f"{value:+g}")
    for ax, ch in zip(axes, ERROR_CHANNELS, strict=True):
        ax.set_ylabel(f"{ch} error ({UNITS[ch]})")
        ax.axvline(P0_CONVERGENCE_S[ch], color="k", ls=":", lw=0.8)
    axes[0].legend(ncol=6, fontsize=7)
    axes[-1].set_xlabel("time (s); dotted: P0's claimed convergence time")
    fig.suptitle(f"{summary['task']}, {first}: error responses from initial errors -3..3 (P0 Figs. 3-7)")
    return [save_figure(fig, out / "fig_convergence.png")]
