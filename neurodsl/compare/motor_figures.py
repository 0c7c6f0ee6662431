"""Figures like the paper's Fig. 9: each topology's motoneuron activity over one averaged step cycle
against the target motor pattern's bursts, so a reader sees what each PF part can and cannot shape.

Per topology one figure; a column per motor-pattern stage of the study (the shipped walk's own
pattern, cat EMG timing); a row per muscle of the left fore- and hind leg.  The curve is the
cycle-averaged output of the motoneuron driving the muscle (its best seed's values of that stage,
on the replayed walk, phase 0 at the leg's touchdown), scaled to its maximum; the grey bars are the
target's bursts; the muscle's error (:func:`neurodsl.analysis.motor_pattern.pattern_fit`) is written
beside it.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..core.outputs import save_figure
from .study_tuning import _is_motor, motor_report, stage_name

__all__ = ["motor_figures", "motor_figure"]

LEGS_SHOWN = ("LF", "LH")


def _stages(t) -> list[Path]:
    return [s for s in list(t.stages) + list(t.side_stages) if _is_motor(s)]


def motor_figures(study, out: Path) -> list[Path]:
    """One figure per tuned topology of ``study`` with motor-pattern stages, in ``out``."""
    files = []
    for t in study.topologies:
        stages = _stages(t)
        if stages:
            reps = [
                (stage_name(s), motor_report(s, t, out, study.spec.seeds, keep_profiles=True)) for s in stages
            ]
            reps = [(n, r) for n, r in reps if r]
            if reps:
                files.append(motor_figure(t.label, reps, out / f"study_motor_{t.name}.png"))
    return files


def motor_figure(label: str, reps: list[tuple[str, dict]], path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    muscles = [m for m in reps[0][1]["per_muscle"] if m.split(".")[0] in LEGS_SHOWN]
    muscles.sort(key=lambda m: (LEGS_SHOWN.index(m.split(".")[0]), m))
    fig, axes = plt.subplots(
        len(muscles),
        len(reps),
        figsize=(3.6 * len(reps), 0.55 * len(muscles) + 1.0),
        sharex=True,
        squeeze=False,
    )
    ph = (np.arange(100) + 0.5) / 100
    for j, (name, rep) in enumerate(reps):
        target = rep["stage"].target
        axes[0, j].set_title(f"{name}: fit {rep['fit']['max']:.2f} (target: {target.source})", fontsize=8)
        for i, m in enumerate(muscles):
            ax = axes[i, j]
            p = rep["profiles"].get(m)
            if p is not None and np.max(p) > 0:
                ax.fill_between(ph, 0, p / np.max(p), color="C0" if ".IP" not in m else "C1", lw=0, alpha=0.8)
            for b in target.bursts.get(m, []):
                arcs = [(b.onset, b.offset)] if b.offset > b.onset else [(b.onset, 1.0), (0.0, b.offset)]
                for a0, a1 in arcs:
                    ax.plot([a0, a1], [-0.2, -0.2], color="0.35", lw=3, solid_capstyle="butt")
            if m not in target.bursts:
                ax.text(0.5, -0.2, "no target data", fontsize=6, ha="center", va="center", color="0.5")
            err = rep["per_muscle"].get(m)  # none for a muscle the target has no data of
            ax.text(1.01, 0.4, "–" if err is None else f"{err:.2f}", fontsize=6, transform=ax.transAxes)
            ax.set_ylim(-0.35, 1.05)
            ax.set_yticks([])
            if j == 0:
                ax.set_ylabel(m, rotation=0, ha="right", va="center", fontsize=7)
            for side in ("top", "right", "left"):
                ax.spines[side].set_visible(False)
    for j in range(len(reps)):
        axes[-1, j].set_xlabel("phase of the step cycle (0 = touchdown)", fontsize=8)
    fig.suptitle(
        f"{label}:\nmotoneuron activity over the averaged cycle\n(bars: the target's bursts; right: error)",
        fontsize=9 if len(reps) > 1 else 7,
    )
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    save_figure(fig, path, dpi=100)
    plt.close(fig)
    return path
