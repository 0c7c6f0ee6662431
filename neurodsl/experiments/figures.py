"""The figures of an experiment, in the paper's style, from its results and its kept run folders:

* ``success.png`` — success rate against the condition (one line per variant), with the counts;
* ``speed.png`` — mean speed of the successful runs against the condition (speed by the drive);
* ``speed_and_drive.png`` — speed and the descending drive against time of the kept runs with a
  schedule (paper Fig. 12a);
* ``hip_phase.png`` — the left hip's phase plane in the kept run of the largest condition each
  variant succeeded at (Fig. 13);
* ``strip.png`` — roll and footfalls of a kept run on the strip (Fig. 14).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..analysis.gait import STANCE_LOAD_FRACTION
from ..analysis.naming import LEGS, body_weight
from ..core.outputs import save_figure
from ..integrate.results import LoopResult
from .protocols import protocol

__all__ = ["experiment_figures", "TASK_FIGURES"]

#: the figures a task's protocol may ask for (:attr:`neurodsl.experiments.protocols.Protocol.figures`)
TASK_FIGURES = ("hip_phase", "strip")


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _numeric_condition(doc) -> str | None:
    conds = doc["experiment"]["conditions"]
    for k, v in conds.items():
        if v and all(isinstance(x, (int, float)) for x in v):
            return k
    return None


def _kept(res, doc) -> list[tuple[dict, Path]]:
    out = []
    for r in doc["runs"]:
        d = res.out_dir / "runs" / r["id"]
        if (d / "traces.npz").exists():
            out.append((r, d))
    return out


def _save(plt, fig, path: Path) -> Path:
    fig.tight_layout()
    save_figure(fig, path, dpi=120)
    plt.close(fig)
    return path


def _by_condition(plt, res, doc, key: str, value: str, ylabel: str, name: str) -> Path:
    fig, ax = plt.subplots(figsize=(5.2, 3.4))
    for variant in doc["experiment"]["variants"]:
        rows = sorted((t for t in doc["table"] if t["variant"] == variant), key=lambda t: t["condition"][key])
        xs = [t["condition"][key] for t in rows]
        ys = [t[value] if t[value] is not None else np.nan for t in rows]
        ax.plot(xs, ys, "o-", label=variant or "spec")
        if value == "rate":
            for x, y, t in zip(xs, ys, rows):
                ax.annotate(
                    f"{t['successes']}/{t['runs']}",
                    (x, y),
                    textcoords="offset points",
                    xytext=(0, 5),
                    ha="center",
                    fontsize=6,
                )
    ax.set_xlabel(key)
    ax.set_ylabel(ylabel)
    if value == "rate":
        ax.set_ylim(-0.05, 1.12)
    if len(doc["experiment"]["variants"]) > 1:
        ax.legend(frameon=False, fontsize=8)
    ax.set_title(doc["experiment"]["name"], fontsize=9)
    return _save(plt, fig, res.out_dir / name)


def _speed_and_drive(plt, res, kept) -> Path | None:
    runs = [(r, LoopResult.load(d)) for r, d in kept]
    runs = [(r, lr) for r, lr in runs if "scheduled" in lr.extras]
    if not runs:
        return None
    fig, ax = plt.subplots(figsize=(6, 3.4))
    ax2 = ax.twinx()
    for r, lr in runs[:4]:
        x, t = lr.sensor("torso.x"), lr.t
        k = max(1, int(round(1.0 / np.median(np.diff(t)))))  # 1 s windows
        v = (x[k:] - x[:-k]) / (t[k:] - t[:-k])
        ax.plot(t[k:], v, lw=1.0, label=r["id"].split("/")[-1])
        names = [str(n) for n in lr.extras["scheduled_names"]]
        ax2.plot(t, lr.extras["scheduled"][:, names.index(names[0])], "k--", lw=0.8)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("speed (m/s, 1 s windows)")
    ax2.set_ylabel(f"{names[0]} (dashed)")
    ax.legend(frameon=False, fontsize=7, loc="upper left")
    return _save(plt, fig, res.out_dir / "speed_and_drive.png")


def _hip_phase(plt, res, doc, kept, key: str | None) -> Path | None:
    best = {}
    for r, d in kept:
        if r.get("success") and key is not None:
            v = r["condition"].get(key)
            if r["variant"] not in best or v > best[r["variant"]][0]:
                best[r["variant"]] = (v, d, r)
    if not best:
        return None
    fig, ax = plt.subplots(figsize=(4.6, 3.8))
    for variant, (v, d, r) in best.items():
        lr = LoopResult.load(d)
        k = lr.t >= lr.t[0] + doc["experiment"].get("transient_s", 2.0)
        ax.plot(
            np.degrees(lr.sensor("LH.hip.angle")[k]),
            np.degrees(lr.sensor("LH.hip.velocity")[k]),
            lw=0.5,
            label=f"{variant or 'spec'}: {key} = {v:g}",
        )
    ax.set_xlabel("LH hip angle (deg)")
    ax.set_ylabel("angular velocity (deg/s)")
    ax.legend(frameon=False, fontsize=7)
    ax.set_title("hip phase plane, largest condition walked", fontsize=9)
    return _save(plt, fig, res.out_dir / "hip_phase.png")


def _strip(plt, res, kept) -> Path | None:
    if not kept:
        return None
    r, d = kept[0]
    lr = LoopResult.load(d)
    fig, (a, b) = plt.subplots(2, 1, figsize=(7, 4.2), sharex=True, gridspec_kw={"height_ratios": [1.2, 1]})
    a.plot(lr.t, np.degrees(lr.sensor("torso.roll")), lw=0.8)
    a.axhline(0, color="0.7", lw=0.5)
    a.set_ylabel("roll (deg; + right down)")
    thr = STANCE_LOAD_FRACTION * body_weight(lr.meta)
    for i, leg in enumerate(LEGS):
        b.fill_between(
            lr.t, i - 0.35, i + 0.35, where=lr.sensor(f"{leg}.foot.load") > thr, color="k", step="mid"
        )
    b.set_yticks(range(len(LEGS)))
    b.set_yticklabels(LEGS)
    b.set_xlabel("time (s)")
    a.set_title(f"{r['id']}: roll and footfalls (black: stance)", fontsize=9)
    return _save(plt, fig, res.out_dir / "strip.png")


def experiment_figures(res, doc) -> list[Path]:
    """The figures that apply to this experiment (see the module doc)."""
    plt = _plt()
    key = _numeric_condition(doc)
    kept = _kept(res, doc)
    out: list[Path | None] = []
    if key is not None:
        out.append(_by_condition(plt, res, doc, key, "rate", "success rate", "success.png"))
        out.append(_by_condition(plt, res, doc, key, "speed_mps", "mean speed (m/s)", "speed.png"))
    out.append(_speed_and_drive(plt, res, kept))
    own = {"hip_phase": lambda: _hip_phase(plt, res, doc, kept, key), "strip": lambda: _strip(plt, res, kept)}
    assert set(own) == set(TASK_FIGURES)
    for name in protocol(doc["experiment"]["task"]).figures:  # the task's own figures
        out.append(own[name]())
    return [p for p in out if p is not None]
