"""The comparison's figures: activity per topology, structure counts, joint ranges, the limb's run and
the tuning histories."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..core.outputs import save_figure
from ..tune.records import load_history

__all__ = ["plot_comparison", "plot_limb_run", "plot_tuning_histories"]


def _grouped_bars(
    plt,
    rows: list[dict],
    labels: list[str],
    values: list[list[float]],
    title: str,
    ylabel: str | None,
    path: Path,
) -> Path:
    """One group of bars per label, one bar per compared spec (``values[spec][label]``)."""
    fig, ax = plt.subplots(figsize=(8, 3.2))
    w = 0.8 / max(1, len(rows))
    for i, (row, vals) in enumerate(zip(rows, values)):
        ax.bar(np.arange(len(labels)) + i * w, vals, w, label=row["spec"])
    ax.set_xticks(np.arange(len(labels)) + w * (len(rows) - 1) / 2)
    ax.set_xticklabels(labels, fontsize=8)
    if ylabel:
        ax.set_ylabel(ylabel)
    ax.legend(fontsize=8)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
    plt.close(fig)
    return path


def plot_comparison(rows: list[dict], runs: list, out: Path, transient: float = 2.0) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    files = []
    # activity: two cycles of one leg (LH, or the whole limb network)
    n = len(runs)
    fig, axes = plt.subplots(n, 1, figsize=(9, 2.6 * n), squeeze=False)
    for ax, row, r in zip(axes[:, 0], rows, runs):
        prefix = "LH." if any(x.startswith("LH.") for x in r.names) else ""
        per = row["period_s"] or 1.0
        t_end = row["time_to_fall_s"] if row.get("time_to_fall_s") is not None else r.t[-1]
        k = (r.t >= t_end - 2 * per) & (r.t <= t_end)  # the last two cycles (before a fall)
        shown = [
            x
            for x in r.names
            if x.startswith(prefix)
            and "." not in x[len(prefix) :]
            and (x[len(prefix) :].startswith(("RG-", "PF")) and not x.endswith(("-ein", "-lin")))
        ]
        for i, x in enumerate(shown):
            y = r.outputs[k, r.names.index(x)]
            ax.plot(r.t[k] - r.t[k][0], y + 0.0 * i, lw=1.2, label=x[len(prefix) :])
        ax.set_title(
            f"{row['spec']} ({row['body']}): {prefix.rstrip('.') or 'limb'} RG and PF outputs"
            + (f", before the fall at {t_end:.2f} s" if row.get("time_to_fall_s") is not None else ""),
            fontsize=9,
        )
        ax.set_xlabel("t (s)")
        ax.legend(fontsize=6, ncol=5, loc="upper right")
    fig.tight_layout()
    p = out / "compare_activity.png"
    save_figure(fig, p, dpi=110)
    plt.close(fig)
    files.append(p)
    for row, r in zip(rows, runs):
        if row["body"] == "single-joint limb":
            files.append(plot_limb_run(r, out / "compare_limb.png", cycles=2, period=row["period_s"] or 1.0))
            break
    keys = [
        "neurons_per_leg",
        "interneurons_per_leg",
        "pf_parameters_per_leg",
        "pf_variables",
        "free_parameters",
    ]
    files.append(
        _grouped_bars(
            plt,
            rows,
            ["neurons/leg", "interneurons/leg", "PF-part params/leg", "PF variables", "free params"],
            [[row[c] or 0 for c in keys] for row in rows],
            "structure",
            None,
            out / "compare_counts.png",
        )
    )
    joints = sorted({j for row in rows for j in (row["joint_range_deg"] or {})})
    if joints:
        files.append(
            _grouped_bars(
                plt,
                rows,
                joints,
                [[(row["joint_range_deg"] or {}).get(j, 0) for j in joints] for row in rows],
                "joint-angle ranges after the transient",
                "range (deg)",
                out / "compare_joints.png",
            )
        )
    return files


def plot_limb_run(r, path: Path, cycles: int = 2, period: float = 1.0) -> Path:
    """The single-joint limb in closed loop over the last ``cycles`` periods: RG, PF and Mn outputs,
    joint angle and muscle forces, stance (ω > 0) shaded — the layout of the reference's Fig. 10."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    k = r.t >= r.t[-1] - cycles * period
    t = r.t[k] - r.t[k][0]
    st = r.sensor("joint.velocity")[k] > 0
    fig, axes = plt.subplots(4, 1, figsize=(8, 7.5), sharex=True)
    panels = [(("RG-F", "RG-E"), "RG"), (("PF-F", "PF-E"), "PF"), (("Mn-F", "Mn-E"), "Mn")]
    for ax, (pops, lab) in zip(axes[:3], panels):
        for p, c in zip(pops, ("tab:blue", "tab:red")):
            ax.plot(t, r.output(p)[k], color=c, lw=1.2, label=p)
        ax.set_ylabel(lab)
        ax.legend(fontsize=7, loc="upper right")
    ax = axes[3]
    ax.plot(t, r.sensor("joint.angle")[k], color="k", lw=1.2, label="q (rad)")
    ax.set_ylabel("limb angle (rad)")
    ax2 = ax.twinx()
    ax2.plot(t, r.sensor("flexor.force")[k], color="tab:blue", lw=0.8, ls="--", label="F flexor")
    ax2.plot(t, r.sensor("extensor.force")[k], color="tab:red", lw=0.8, ls="--", label="F extensor")
    ax2.set_ylabel("force (N)")
    ax2.legend(fontsize=7, loc="upper right")
    for a in axes:
        lo, hi = a.get_ylim()
        a.fill_between(t, lo, hi, where=st, color="0.85", zorder=0, step="post")
        a.set_ylim(lo, hi)
    axes[-1].set_xlabel("t (s); grey: stance (ω > 0)")
    fig.suptitle("Markin 2010 CPG on the single-joint limb (Ia, II, Ib feedback)", fontsize=10)
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
    plt.close(fig)
    return path


def plot_tuning_histories(tune_dir: Path, path: Path) -> Path:
    """Best and mean fitness per generation of every topology's GA run (``tune/<spec>/history.csv``)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 3.2))
    for i, d in enumerate(sorted(p for p in tune_dir.iterdir() if (p / "history.csv").exists())):
        rows = load_history(d / "history.csv")
        g = [r["generation"] for r in rows]
        c = f"C{i}"
        nan = lambda v: np.nan if v is None else v  # noqa: E731
        ax.plot(g, [nan(r["best_so_far"]) for r in rows], color=c, lw=1.5, label=f"{d.name} best")
        ax.plot(
            g,
            [nan(r["mean"]) for r in rows],
            color=c,
            lw=0.8,
            ls="--",
            label=f"{d.name} mean",
        )
    ax.set_xlabel("generation")
    ax.set_ylabel("fitness (locomotion time, s)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
    plt.close(fig)
    return path
