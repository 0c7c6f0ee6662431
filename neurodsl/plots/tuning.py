"""Figure of a tuning run: best, mean and best-so-far fitness per generation (``fitness.png``)."""

from __future__ import annotations

import math
from pathlib import Path

from ..core.errors import SpecError
from ..core.files import read_json_record
from ..core.outputs import ensure_dir, save_figure

__all__ = ["plot_tuning", "is_tuning_dir"]


def is_tuning_dir(d: str | Path) -> bool:
    """True when ``d`` holds a tuning run (``neurodsl plot DIR`` routes it to :func:`plot_tuning`)."""
    d = Path(d)
    return d.is_dir() and ((d / "history.json").exists() or (d / "checkpoint.npz").exists())


def plot_tuning(d: str | Path, out: str | Path | None = None) -> list[Path]:
    """Draw ``fitness.png`` of the tuning directory ``d`` (into ``out``, default ``d``)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    d = Path(d)
    hp = d / "history.json"
    if not hp.exists():
        raise SpecError(f"{d}: not a tuning directory (no history.json)")
    hist = _history(hp)
    g = [r["generation"] for r in hist]
    nan = float("nan")
    best = [nan if r["best"] is None else r["best"] for r in hist]
    mean = [nan if r["mean"] is None else r["mean"] for r in hist]
    sofar = [nan if r["best_so_far"] is None else r["best_so_far"] for r in hist]
    failed = [r.get("failed", 0) for r in hist]
    fig, ax = plt.subplots(figsize=(6.4, 3.6), constrained_layout=True)
    ax.plot(g, sofar, "-", color="k", lw=2, label="best so far")
    ax.plot(g, best, "o-", color="tab:blue", ms=3, lw=1, label="best of generation")
    ax.plot(g, mean, "s-", color="tab:orange", ms=3, lw=1, label="mean of generation")
    ax.set_xlabel("generation")
    ax.set_ylabel("fitness")
    ax.set_title(
        f"{d.name}: fitness per generation" + (f" ({sum(failed)} failed evaluations)" if any(failed) else "")
    )
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    o = ensure_dir(Path(out) if out is not None else d)
    p = o / "fitness.png"
    save_figure(fig, p, dpi=120)
    plt.close(fig)
    return [p]


def _history(p: Path) -> list[dict]:
    """The rows of a tuning run's ``history.json``, checked: a list of mappings with a whole
    ``generation`` and numbers (or null) for the fitness columns."""
    rows = read_json_record(p, "a tuning history")

    def number(v) -> bool:
        return v is None or (isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v))

    ok = isinstance(rows, list) and all(
        isinstance(r, dict)
        and isinstance(r.get("generation"), int)
        and all(number(r.get(k)) for k in ("best", "mean", "best_so_far", "failed"))
        for r in rows
    )
    if not ok or not rows:
        raise SpecError(f"{p}: not a tuning history (a list of generations with their fitness)")
    return rows
