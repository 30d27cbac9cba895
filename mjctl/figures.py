"""Study figures like P4's Figs. 3-5 (matplotlib, headless Agg backend)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from mjctl import frames, trajectory  # noqa: E402

COLORS = {"asocc": "tab:red", "socc": "tab:blue", "stsmc": "tab:green", "tsmc": "tab:purple", "apid": "tab:orange"}


def _first_trials(records) -> dict[str, dict]:
    """The lowest-seed trial of each controller with a trajectory file (same seed for all)."""
    out = {}
    for r in sorted(records, key=lambda r: r.seed):
        if r.path and r.controller not in out:
            arrays, meta = trajectory.load(r.path)
            out[r.controller] = {"a": arrays, "meta": meta}
    return out


def _phases(ax, meta):
    p = meta["config"]["perch"]
    ax.axvspan(0, p["staging_end_s"], color="0.95", zorder=0)
    ax.axvspan(p["approach_end_s"], p["duration_s"], color="0.9", zorder=0)


def study_figures(out: Path, summary: dict, records) -> list[Path]:
    """Positions/attitude vs reference, control inputs, observer signals; PNGs in ``out``."""
    runs = _first_trials(records)
    if not runs:
        return []
    paths = []
    seed = min(r.seed for r in records)

    fig, axes = plt.subplots(6, 1, figsize=(9, 12), sharex=True)
    labels = ("x (m)", "y (m)", "z (m)", "roll (deg)", "pitch (deg)", "yaw (deg)")
    for name, run in runs.items():
        a = run["a"]
        rpy = np.rad2deg(frames.quat_to_euler_zyx(a["qpos"][:, 3:7]))
        series = [a["qpos"][:, 0], a["qpos"][:, 1], a["qpos"][:, 2], rpy[:, 0], rpy[:, 1], rpy[:, 2]]
        for ax, y in zip(axes, series, strict=True):
            ax.plot(a["time"], y, color=COLORS.get(name), lw=1, label=name)
    a, meta = next(iter(runs.values()))["a"], next(iter(runs.values()))["meta"]
    refs = [a["ref/position"][:, 0], a["ref/position"][:, 1], a["ref/position"][:, 2], None,
            np.rad2deg(a["ref/pitch"][:, 0]), np.rad2deg(a["ref/yaw"][:, 0])]
    for ax, lab, ref in zip(axes, labels, refs, strict=True):
        if ref is not None:
            ax.plot(a["time"], ref, "k--", lw=0.8, label="reference")
        ax.set_ylabel(lab)
        _phases(ax, meta)
    axes[0].legend(ncol=6, fontsize=7, loc="upper left")
    axes[-1].set_xlabel("time (s); shaded: staging | approach | perching")
    fig.suptitle(f"{summary['task']}: positions and attitude, trial seed {seed}")
    paths.append(save_figure(fig, out / "fig_states.png"))

    fig, axes = plt.subplots(4, 1, figsize=(9, 9), sharex=True)
    for name, run in runs.items():
        a = run["a"]
        axes[0].plot(a["time"], a["diag/thrust"][:, 0], color=COLORS.get(name), lw=1, label=name)
        for i in range(3):
            axes[i + 1].plot(a["time"], 1e3 * a["diag/torque"][:, i], color=COLORS.get(name), lw=0.8)
    for ax, lab in zip(axes, ("thrust u1 (N)", "tau_roll (mN m)", "tau_pitch (mN m)", "tau_yaw (mN m)"), strict=True):
        ax.set_ylabel(lab)
        _phases(ax, meta)
    axes[0].legend(ncol=5, fontsize=7)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle("control inputs")
    paths.append(save_figure(fig, out / "fig_inputs.png"))

    if "asocc" in runs:
        a = runs["asocc"]["a"]
        fig, axes = plt.subplots(3, 2, figsize=(11, 8), sharex=True)
        names = ("x", "y", "z", "roll", "pitch", "yaw")
        for j, ch in enumerate(names):
            ax = axes[j % 3, j // 3]
            group, idx = ("pos_", j) if j < 3 else ("att_", j - 3)
            ax.plot(a["time"], a["truth/disturbance"][:, j], "k", lw=0.8, label="injected (true)")
            ax.plot(a["time"], a[f"diag/{group}d_hat"][:, idx], "tab:red", lw=0.8, label="ASOCC estimate")
            ax.plot(a["time"], a[f"diag/{group}k_hat"][:, idx], "tab:red", ls=":", lw=0.8, label="adaptive gain")
            ax.set_ylabel(f"{ch} ({'m/s^2' if j < 3 else 'rad/s^2'})")
            _phases(ax, runs["asocc"]["meta"])
        axes[0, 0].legend(fontsize=7)
        fig.suptitle("ASOCC: estimated vs injected disturbance and adaptive gain (estimate also carries contact)")
        paths.append(save_figure(fig, out / "fig_observer.png"))
    return paths


def save_figure(fig, path: Path) -> Path:
    """Tight layout, 90 dpi PNG at ``path``; the figure is closed."""
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path
