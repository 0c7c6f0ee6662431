"""Draw the package's layers and the imports between them, measured from the code.

    python scripts/architecture_diagram.py docs/img/architecture.svg

Each box is a folder of ``neurodsl/`` on its floor (``tests/architecture/test_layers.py``: FLOORS),
with its line count; each arrow is "imports" where no path through other folders already says so
(the transitive reduction of the measured folder-to-folder imports), so the drawing shows the
pipeline rather than every edge; the full relation is listed under the picture.  The measures
drawn (:func:`measure`) go into the SVG's metadata as JSON, and
``tests/architecture/test_architecture_doc.py`` holds the committed drawing to the code: the same
folders, floors and arrows, and line counts within 15 %.
"""

from __future__ import annotations

import importlib.util
import json
import sys
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _layers_module():
    spec = importlib.util.spec_from_file_location(
        "test_layers", ROOT / "tests" / "architecture" / "test_layers.py"
    )
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def measure() -> dict:
    """The folders' floors and line counts, the folder-to-folder imports (with the number of
    modules behind each) and the arrows drawn (their transitive reduction)."""
    import networkx as nx

    tl = _layers_module()
    floors = tl.FLOORS
    edges: Counter = Counter()
    for mod, targets in tl._imports().items():
        a = tl._folder(mod)
        for t in {tl._folder(t) for t in targets} - {None, a}:
            if a is not None:
                edges[(a, t)] += 1
    lines = {
        f: sum(len(p.read_text(encoding="utf-8").splitlines()) for p in (tl.PKG / f).rglob("*.py"))
        for f in floors
    }
    G = nx.DiGraph(list(edges))
    G.add_nodes_from(floors)
    reduced = nx.transitive_reduction(G)
    return {
        "floors": dict(floors),
        "lines": lines,
        "imports": sorted([a, b, n] for (a, b), n in edges.items()),
        "arrows": sorted([a, b] for a, b in reduced.edges),
    }


def main(out: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

    m = measure()
    floors, lines = m["floors"], m["lines"]
    edges = Counter({(a, b): n for a, b, n in m["imports"]})
    arrows = [tuple(e) for e in m["arrows"]]
    by_floor: dict[int, list[str]] = {}
    for f, k in sorted(floors.items(), key=lambda kv: (kv[1], kv[0])):
        by_floor.setdefault(k, []).append(f)
    pos = {}
    for row, (k, names) in enumerate(sorted(by_floor.items())):
        shift = 0.0 if len(names) > 1 else (1.1 if row % 2 else -1.1)  # zig-zag: arrows miss the boxes
        for i, n in enumerate(names):
            pos[n] = ((i - (len(names) - 1) / 2) * 3.4 + shift, row * 1.0)
    fig, ax = plt.subplots(figsize=(7.5, 9))
    for a, b in arrows:
        (x0, y0), (x1, y1) = pos[a], pos[b]
        long = abs(y0 - y1) > 1.5  # spans boxes: bend it round them, away from the middle
        rad = (0.35 if x0 <= 0 else -0.35) if long else 0.0
        ax.add_patch(
            FancyArrowPatch(
                (x0, y0 - 0.28),
                (x1, y1 + 0.28),
                arrowstyle="-|>",
                mutation_scale=10,
                connectionstyle=f"arc3,rad={rad}",
                lw=0.6 + 0.2 * min(edges[(a, b)], 8),
                color="#5d6d7e",
                alpha=0.85,
                zorder=1,
            )
        )
    for n, (x, y) in pos.items():
        ax.add_patch(
            FancyBboxPatch(
                (x - 1.2, y - 0.28),
                2.4,
                0.56,
                boxstyle="round,pad=0.02,rounding_size=0.12",
                fc="#e8eef7" if n not in ("lang", "body") else "#f7efe0",
                ec="#34495e",
                lw=1.0,
                zorder=2,
            )
        )
        ax.text(x, y + 0.06, n, ha="center", va="center", fontsize=11, weight="bold", zorder=3)
        ax.text(
            x,
            y - 0.16,
            f"floor {floors[n]} · {lines[n]:,} lines",
            ha="center",
            va="center",
            fontsize=7,
            color="#555",
            zorder=3,
        )
    ax.set_xlim(-6, 6)
    ax.set_ylim(-0.8, len(by_floor) - 0.2)
    ax.axis("off")
    ax.set_title(
        "neurodsl/: folders by floor; arrow = imports (transitive reduction; width ~ modules)", fontsize=9
    )
    fig.tight_layout()
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    # the measures drawn, for the test that holds the drawing to the code; no date: the file
    # changes only when they do
    fig.savefig(out, metadata={"Description": json.dumps(m, sort_keys=True), "Date": None})
    plt.close(fig)
    print(
        f"wrote {out}: {len(floors)} folders, {len(edges)} folder-to-folder import relations "
        f"({len(arrows)} drawn)"
    )
    for a in sorted(floors, key=floors.get):
        print(f"  {a}: imports {', '.join(sorted(b for (x, b) in edges if x == a)) or '-'}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "docs" / "img" / "architecture.svg"))
