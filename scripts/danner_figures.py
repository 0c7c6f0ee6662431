"""Regenerate docs/results/danner.md's figures and its table: the alpha sweep up and down (Danner et al.
2017's protocol) and the four limbs' rhythm generators in each gait.

    python scripts/danner_figures.py            # about 2 minutes

Runs, in a scratch folder:

    neurodsl sweep networks/danner2017_quadruped.yaml --variable alpha --values 0.02:1.05:100 \\
        --duration 20 --transient 10 --carry-state both --threshold 0.1 --neural-noise 0.01 \\
        --no-traces -o SWEEP
    neurodsl sweep networks/danner2017_quadruped.yaml --variable alpha --values 0.05,0.5,0.95,1.05 \\
        --duration 12 --transient 6 --carry-state up --threshold 0.1 --neural-noise 0.01 -o GAITS

and writes docs/img/danner/sweep.png (the sweep's own figure), docs/img/danner/sweep.json (its
record, which the page's table is generated from), docs/img/danner/gaits.png, the connectivity
views coupling.png and circuit_LF.png (``neurodsl graph``), and the table
between the markers in docs/results/danner.md (``tests/reproduction/test_danner2017.py`` checks that the
page's table is the record's).
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
OUT = ROOT / "docs" / "img" / "danner"
PAGE = ROOT / "docs" / "results" / "danner.md"
SPEC = "networks/danner2017_quadruped.yaml"
COMMON = ["--variable", "alpha", "--threshold", "0.1", "--neural-noise", "0.01"]

from neurodsl.analysis.sweep import gait_stretches  # noqa: E402
from neurodsl.core.outputs import save_figure  # noqa: E402

TABLE_START, TABLE_END = "<!-- sweep table: scripts/danner_figures.py -->", "<!-- end of the sweep table -->"


def table(record: dict) -> str:
    """The page's table of the sweep record: the stretches of each gait, up then down."""
    v = record["variable"]
    lines = [f"| sweep | gait | {v} | frequency (Hz) | values |", "|---|---|---|---|---|"]
    for s in gait_stretches(record["rows"], v):
        hz = (
            "—"
            if not s["hz"]
            else (f"{s['hz'][0]:.2f}" if s["hz"][0] == s["hz"][1] else f"{s['hz'][0]:.2f}–{s['hz'][1]:.2f}")
        )
        span = f"{s['from']:.3f}" if s["from"] == s["to"] else f"{s['from']:.3f} → {s['to']:.3f}"
        lines.append(f"| {s['direction']} | {s['gait']} | {span} | {hz} | {s['values']} |")
    return "\n".join(lines)


def neurodsl(*args: str) -> None:
    r = subprocess.run([sys.executable, "-m", "neurodsl", *args], cwd=ROOT, capture_output=True, text=True)
    if r.returncode:
        sys.exit(r.stderr)


def gaits_figure(gait_dir: Path, path: Path) -> None:
    """One row per value: the four RG-F outputs over the last second, legs in the order of a
    lateral-sequence walk (LH, LF, RH, RF)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from neurodsl.integrate.results import SimulationResult

    rows = json.loads((gait_dir / "sweep.json").read_text())["rows"]
    runs = sorted((gait_dir / "values").iterdir())
    fig, axes = plt.subplots(len(runs), 1, figsize=(6.4, 1.45 * len(runs)), sharex=True)
    for ax, run, row in zip(axes, runs, rows):
        res = SimulationResult.load(run)
        k = res.t >= res.t[-1] - 1000.0
        for j, leg in enumerate(("LH", "LF", "RH", "RF")):  # the order of a lateral-sequence walk
            x = res.output(f"{leg}.RG-F")[k]
            ax.fill_between(res.t[k] - res.t[k][0], 3 - j, 3 - j + 0.9 * x, color=f"C{j}", lw=0)
        ax.set_yticks([3.3, 2.3, 1.3, 0.3], ["LH", "LF", "RH", "RF"], fontsize=7)
        ax.set_ylim(-0.1, 4.0)
        ax.set_title(
            f"alpha = {row['alpha']:.2f}: {row['gait']}, {row['frequency_hz']:.1f} Hz", fontsize=8, loc="left"
        )
        for side in ("top", "right", "left"):
            ax.spines[side].set_visible(False)
    axes[-1].set_xlabel("ms (the last second of each value)")
    fig.tight_layout()
    save_figure(fig, path, dpi=130)
    plt.close(fig)


def write_table(record: dict) -> None:
    text = PAGE.read_text()
    a, b = text.index(TABLE_START), text.index(TABLE_END)
    PAGE.write_text(text[: a + len(TABLE_START)] + "\n" + table(record) + "\n" + text[b:])


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as d:
        sweep, gaits = Path(d) / "sweep", Path(d) / "gaits"
        neurodsl(
            "sweep",
            SPEC,
            *COMMON,
            "--values",
            "0.02:1.05:100",
            "--duration",
            "20",
            "--transient",
            "10",
            "--carry-state",
            "both",
            "--no-traces",
            "-o",
            str(sweep),
        )
        neurodsl(
            "sweep",
            SPEC,
            *COMMON,
            "--values",
            "0.05,0.5,0.95,1.05",
            "--duration",
            "12",
            "--transient",
            "6",
            "--carry-state",
            "up",
            "-o",
            str(gaits),
        )
        shutil.copy(sweep / "sweep.png", OUT / "sweep.png")
        record = json.loads((sweep / "sweep.json").read_text())
        record["spec"] = SPEC
        (OUT / "sweep.json").write_text(json.dumps(record, indent=1) + "\n")
        gaits_figure(gaits, OUT / "gaits.png")
    neurodsl("graph", "--force", SPEC, "--view", "coupling", "-o", str(OUT / "coupling.png"))
    neurodsl(
        "graph", "--force", SPEC, "--view", "circuit", "--instance", "LF", "-o", str(OUT / "circuit_LF.png")
    )
    write_table(record)
    print(
        f"wrote {OUT}/: sweep.png, sweep.json, gaits.png, coupling.png, circuit_LF.png; the table of "
        f"{PAGE.relative_to(ROOT)}"
    )


if __name__ == "__main__":
    main()
