"""A laid-out scene as a figure (SVG, PNG, PDF) with matplotlib.

The marks, written once (:data:`EDGE_STYLE`, :data:`PHASE_FILL`, :data:`ROLE_FILL`; the page uses
the same): an excitatory connection is a dark line ending in an arrow, an inhibitory one a red line
ending in a round head, any other type a purple dashed line with an open diamond; line width grows
with |weight| (synapse weights, drive and feedback gains on one scale).  Populations are filled by
the phase the spec declares — blues for the flexor side (swing, touchdown), oranges for the
extensor side (stance, lift-off) — or, without one, by role; interneurons are smaller with a thin
border; muscles are white boxes edged in their motoneuron's colour.  Labels sit inside boxes sized
to them.  Each node's shape carries the SVG id ``node-<cluster>.<name>`` and each cluster frame
``cluster-<name>``, so a test (or a reader's script) can find them in the file; SVG text stays text
(searchable, editable).
"""

from __future__ import annotations

import math
import re
from pathlib import Path

from ..core.outputs import save_figure
from .layout import FONT_PT, INCH, label_anchor, sample_path
from .views import Scene, VEdge, VNode

__all__ = [
    "render_scene",
    "EDGE_STYLE",
    "PHASE_FILL",
    "ROLE_FILL",
    "DIFF_COLOR",
    "svg_id",
    "edge_width",
    "scene_wmax",
]

EDGE_STYLE = {
    "excitatory": {"color": "#222222", "head": "arrow", "ls": "-", "label": "excitatory (arrow)"},
    "inhibitory": {"color": "#c0392b", "head": "dot", "ls": "-", "label": "inhibitory (round head)"},
    "other": {"color": "#7b3294", "head": "diamond", "ls": "--", "label": "other synapse type (diamond)"},
    "motor": {"color": "#8c8c8c", "head": "arrow", "ls": ":", "label": "motoneuron → muscle"},
}
PHASE_FILL = {
    "swing": "#6baed6",
    "touchdown": "#c6dbef",
    "flexor": "#9ecae1",
    "stance": "#fd8d3c",
    "liftoff": "#fdd0a2",
    "extensor": "#fdae6b",
}
ROLE_FILL = {
    "drive": "#f6e08b",
    "feedback": "#b6e3d4",
    "In": "#eeeeee",
    "RG": "#dddddd",
    "PF": "#dddddd",
    "Mn": "#dddddd",
    "muscle": "#ffffff",
    "instance": "#f4f4f4",
    "other": "#ffffff",
}
DIFF_COLOR = {"both": "#9a9a9a", "a": "#0072b2", "b": "#e69f00"}


def svg_id(n: VNode) -> str:
    """The SVG id of a node's shape: ``node-<cluster>.<name without the cluster prefix>``."""
    local = n.id.split("@")[0]
    if local.startswith(n.cluster + "."):
        local = local[len(n.cluster) + 1 :]
    return "node-" + re.sub(r"[^A-Za-z0-9_.-]", "_", f"{n.cluster}.{local}")


def style_of(e: VEdge) -> dict:
    return EDGE_STYLE.get(e.type if e.kind != "motor" else "motor", EDGE_STYLE["other"])


def node_fill(n: VNode) -> str:
    if n.diff in ("a", "b"):
        return {"a": "#cfe6f5", "b": "#fbe3b4"}[n.diff]
    if n.kind == "muscle":
        return "#ffffff"
    return PHASE_FILL.get(n.phase or "", ROLE_FILL.get(n.role, ROLE_FILL["other"]))


def scene_wmax(scene: Scene) -> float:
    """The largest |weight| of the scene's connections (motor links aside), what widths scale to."""
    return max([abs(e.weight) for e in scene.edges if e.kind != "motor"] + [0.0])


def edge_width(e: VEdge, wmax: float) -> float:
    """Line width (pt): 0.5 … 2.4 by |weight| against the largest in the scene."""
    if e.kind == "motor":
        return 0.8
    return 0.5 + 1.9 * (abs(e.weight) / wmax if wmax > 0 else 0.0)


def render_scene(scene: Scene, out: str | Path, diff_names: tuple[str, str] | None = None) -> Path:
    """Draw ``scene`` (laid out) to ``out``; the format follows the suffix (.svg, .png, .pdf)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out)
    x0, y0, x1, y1 = scene.extent
    head_in, foot_in = 0.55 + 0.16 * len(scene.notes), 1.0
    W, H = (x1 - x0) * INCH + 0.4, (y1 - y0) * INCH + head_in + foot_in
    with plt.rc_context({"svg.fonttype": "none", "font.family": "DejaVu Sans", "pdf.fonttype": 42}):
        fig = plt.figure(figsize=(max(W, 6.0), H))
        Wf = max(W, 6.0)
        left = (Wf - (x1 - x0) * INCH) / 2 / Wf
        ax = fig.add_axes([left, foot_in / H, (x1 - x0) * INCH / Wf, (y1 - y0) * INCH / H])
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.axis("off")
        _frames(ax, scene)
        _edges(ax, scene)
        _nodes(ax, scene)
        fig.text(0.5, 1 - 0.3 / H, scene.title, ha="center", va="center", fontsize=10, weight="bold")
        for i, note in enumerate(scene.notes):
            fig.text(0.5, 1 - (0.52 + 0.16 * i) / H, note, ha="center", va="center", fontsize=7, color="#555")
        _legend(fig, scene, diff_names)
        save_figure(fig, out, dpi=110)
        plt.close(fig)
    return out


def _frames(ax, scene: Scene) -> None:
    from matplotlib.patches import FancyBboxPatch

    for name, (a, b, c, d) in scene.clusters.items():
        if len(scene.clusters) > 1:
            ax.add_patch(
                FancyBboxPatch(
                    (a, b),
                    c - a,
                    d - b,
                    boxstyle="round,pad=0,rounding_size=0.4",
                    fill=True,
                    fc="#fafafa",
                    ec="#9a9a9a",
                    lw=0.8,
                    ls="--",
                    zorder=0,
                    gid=f"cluster-{name}",
                )
            )
            ax.text(a + 0.3, d - 0.25, name, fontsize=10, weight="bold", color="#555", va="top", zorder=1)
    for x, y, label in scene.columns:
        ax.text(x, y, label, fontsize=7, color="#666", ha="center", va="bottom", style="italic")


def _edges(ax, scene: Scene) -> None:
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path as MPath

    wmax = scene_wmax(scene)
    for e in scene.edges:
        if not e.path:
            continue
        st = style_of(e)
        color = DIFF_COLOR[e.diff] if e.diff else st["color"]
        lw = edge_width(e, wmax)
        verts, codes = [], []
        path = _trim_end(e.path, 0.16)
        for s in path:
            if not verts or verts[-1] != s[0]:
                verts.append(s[0])
                codes.append(MPath.MOVETO)
            verts += list(s[1:])
            codes += [MPath.LINETO] if len(s) == 2 else [MPath.CURVE4] * 3
        ax.add_patch(
            PathPatch(
                MPath(verts, codes),
                fill=False,
                ec=color,
                lw=lw,
                ls=st["ls"],
                zorder=2,
                capstyle="round",
                joinstyle="round",
            )
        )
        _head(ax, e.path, st["head"], color, lw)
        if e.label and scene.view == "coupling":
            _edge_label(ax, scene, e, "#333333")


def _trim_end(path: list, d: float) -> list:
    """The path with its last segment ending ``d`` short, where the head begins."""
    *rest, last = path
    pts = sample_path([last], 24)
    (xe, ye) = pts[-1]
    for k in range(len(pts) - 1, -1, -1):
        if math.hypot(pts[k][0] - xe, pts[k][1] - ye) >= d:
            break
    if len(last) == 2:
        return rest + [(last[0], pts[k])]
    t = k / 24
    return rest + [_split(last, t)]


def _split(seg: tuple, t: float) -> tuple:
    """The first part (0 … t) of a cubic Bézier (de Casteljau)."""
    p0, p1, p2, p3 = seg
    lerp = lambda a, b: (a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t)  # noqa: E731
    a, b, c = lerp(p0, p1), lerp(p1, p2), lerp(p2, p3)
    d, e = lerp(a, b), lerp(b, c)
    return (p0, a, d, lerp(d, e))


def _head(ax, path: list, kind: str, color: str, lw: float) -> None:
    from matplotlib.patches import Circle, Polygon

    pts = sample_path([path[-1]], 24)
    (xe, ye) = pts[-1]
    k = len(pts) - 2
    while k > 0 and math.hypot(pts[k][0] - xe, pts[k][1] - ye) < 0.15:
        k -= 1
    dx, dy = xe - pts[k][0], ye - pts[k][1]
    L = math.hypot(dx, dy) or 1.0
    ux, uy = dx / L, dy / L
    size = 0.2 + 0.03 * lw
    if kind == "dot":
        r = 0.09 + 0.015 * lw
        ax.add_patch(Circle((xe - ux * r, ye - uy * r), r, fc=color, ec=color, lw=0, zorder=2.5))
        return
    bx, by = xe - ux * size, ye - uy * size
    wing = size * 0.45
    if kind == "diamond":
        mx, my = xe - ux * size / 2, ye - uy * size / 2
        poly = [(xe, ye), (mx - uy * wing, my + ux * wing), (bx, by), (mx + uy * wing, my - ux * wing)]
        ax.add_patch(Polygon(poly, closed=True, fc="white", ec=color, lw=0.8, zorder=2.5))
        return
    ax.add_patch(
        Polygon(
            [(xe, ye), (bx - uy * wing, by + ux * wing), (bx + uy * wing, by - ux * wing)],
            closed=True,
            fc=color,
            ec=color,
            lw=0,
            zorder=2.5,
        )
    )


def _edge_label(ax, scene: Scene, e: VEdge, color: str) -> None:
    x, y, ha, va = label_anchor(scene, e)
    ax.text(
        x,
        y,
        e.label,
        fontsize=6.5,
        color=color,
        ha=ha,
        va=va,
        zorder=4,
        linespacing=1.3,
        bbox={"boxstyle": "round,pad=0.25", "fc": "white", "ec": color, "lw": 0.5, "alpha": 0.95},
    )


def _nodes(ax, scene: Scene) -> None:
    from matplotlib.patches import FancyBboxPatch

    for n in scene.nodes.values():
        if n.kind == "port":
            continue
        fill = node_fill(n)
        edge = "#333333"
        lw = 0.6 if n.interneuron else 1.0
        if n.kind == "muscle":
            edge, lw = PHASE_FILL.get(n.phase or "", "#555555"), 1.6
        if n.diff:
            edge = DIFF_COLOR[n.diff]
            lw = 1.4
        ax.add_patch(
            FancyBboxPatch(
                (n.x - n.w / 2, n.y - n.h / 2),
                n.w,
                n.h,
                zorder=3,
                fc=fill,
                ec=edge,
                lw=lw,
                boxstyle=f"round,pad=0,rounding_size={n.h / (2 if n.interneuron else 4):.3f}",
                gid=svg_id(n),
            )
        )
        size = FONT_PT - (0.5 if (n.interneuron or n.kind in ("drive", "feedback", "muscle")) else 0)
        if n.kind == "instance":
            ax.text(n.x, n.y + 0.2, n.label, ha="center", va="center", fontsize=11, weight="bold", zorder=4)
            ax.text(n.x, n.y - 0.3, n.where, ha="center", va="center", fontsize=6.5, color="#555", zorder=4)
            continue
        ax.text(
            n.x,
            n.y,
            n.label,
            ha="center",
            va="center",
            fontsize=size,
            zorder=4,
            style="italic" if n.kind == "muscle" else "normal",
        )


def _legend(fig, scene: Scene, diff_names) -> None:
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    types = {(e.type if e.kind != "motor" else "motor") for e in scene.edges}
    handles = []
    for t in ("excitatory", "inhibitory", "other", "motor"):
        if t in types or (t == "other" and types - {"excitatory", "inhibitory", "motor"}):
            st = EDGE_STYLE[t]
            marker = {"arrow": ">", "dot": "o", "diamond": "D"}[st["head"]]
            handles.append(
                Line2D(
                    [],
                    [],
                    color=st["color"],
                    ls=st["ls"],
                    marker=marker,
                    markevery=[-1],
                    ms=4,
                    mfc="white" if st["head"] == "diamond" else st["color"],
                    label=st["label"],
                )
            )
    handles.append(Line2D([], [], color="#222", lw=2.6, label="width ∝ |weight|"))
    phases = [p for p in PHASE_FILL if any(n.phase == p for n in scene.nodes.values() if n.kind != "muscle")]
    handles += [Patch(fc=PHASE_FILL[p], ec="#333", label=p) for p in phases]
    roles = [r for r in ("drive", "feedback") if any(n.kind == r for n in scene.nodes.values())]
    handles += [Patch(fc=ROLE_FILL[r], ec="#333", label=r) for r in roles]
    if any(n.kind == "population" and not n.phase for n in scene.nodes.values()):
        handles.append(Patch(fc=ROLE_FILL["In"], ec="#333", label="no phase declared"))
    if diff_names:
        handles += [
            Line2D([], [], color=DIFF_COLOR["both"], lw=2, label="in both"),
            Line2D([], [], color=DIFF_COLOR["a"], lw=2, label=f"only in {diff_names[0]}"),
            Line2D([], [], color=DIFF_COLOR["b"], lw=2, label=f"only in {diff_names[1]}"),
        ]
    W = fig.get_size_inches()[0]
    fig.legend(
        handles=handles,
        loc="lower center",
        ncol=max(2, min(len(handles), int(W / 1.9))),
        fontsize=7,
        frameon=False,
        bbox_to_anchor=(0.5, 0.0),
        handlelength=2.2,
        columnspacing=1.2,
    )
