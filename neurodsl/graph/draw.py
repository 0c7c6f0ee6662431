"""Connectivity drawings: one entry point, :func:`draw_graph`, for every view and format.

The format follows the file's suffix: ``.svg``, ``.png``, ``.pdf`` — a static figure of one view
(:mod:`~neurodsl.graph.render`); ``.dot`` — Graphviz text of the same scene (a cluster per
instance, a rank per layer), for those who have Graphviz; ``.html`` — the interactive page with
every view (:mod:`~neurodsl.graph.page`).  The views are :data:`~neurodsl.graph.views.VIEWS`;
:func:`~neurodsl.graph.layout.scene_for` gives the laid-out scene of one.
"""

from __future__ import annotations

from pathlib import Path

import networkx as nx

from ..core.errors import SpecError
from ..core.outputs import write_atomic
from .layout import scene_for
from .page import write_page
from .render import edge_width, node_fill, render_scene, scene_wmax, style_of
from .views import check_view

__all__ = ["draw_graph", "to_dot", "FORMATS", "scene_for"]  # scene_for: from .layout

FORMATS = (".svg", ".png", ".pdf", ".dot", ".html")


def draw_graph(
    G: nx.MultiDiGraph,
    out: str | Path,
    title: str | None = None,
    view: str | None = None,
    instance: str | None = None,
    show_zero: bool = False,
    other: nx.MultiDiGraph | None = None,
    names: tuple[str, str] = ("A", "B"),
) -> Path:
    """Draw ``G`` to ``out`` (see the module doc).  ``other`` is the second network of a diff and
    ``names`` the two networks' names for its legend; ``title`` replaces the view's own."""
    out = Path(out)
    suffix = out.suffix.lower()
    if suffix not in FORMATS:
        raise SpecError(f"{out}: unknown graph format '{suffix or '(none)'}' (use {', '.join(FORMATS)})")
    if view is not None:
        check_view(view)
    if G.number_of_nodes() == 0:
        raise SpecError(f"{G.graph.get('name') or 'the network'} defines no populations: nothing to draw")
    if suffix == ".html":
        return write_page(G, out, view=view, instance=instance, show_zero=show_zero, other=other, names=names)
    scene = scene_for(G, view, instance, show_zero, other, names)
    if title:
        scene.title = title
    if suffix == ".dot":
        write_atomic(out, to_dot(scene))
        return out

    return render_scene(scene, out, diff_names=names if scene.view == "diff" else None)


def to_dot(scene) -> str:
    """Graphviz DOT text of a scene: a cluster per instance, one rank per layer, the figure's marks."""
    q = lambda s: '"' + str(s).replace("\\", "\\\\").replace('"', r"\"") + '"'  # noqa: E731
    lines = [
        f"digraph {q(scene.title)} {{",
        '  rankdir=LR; compound=true; node [shape=box, style="rounded,filled",'
        ' fontsize=9, fontname="DejaVu Sans"];',
    ]
    clusters: dict[str, list] = {}
    for n in scene.nodes.values():
        clusters.setdefault(n.cluster, []).append(n)
    for c, nodes in clusters.items():
        lines.append(f"  subgraph {q('cluster_' + c)} {{ label={q(c)}; style=dashed;")
        for r in sorted({n.rank for n in nodes}):
            same = " ".join(q(n.id) for n in nodes if n.rank == r)
            lines.append(f"    {{ rank=same; {same} }}")
        for n in nodes:
            lines.append(
                f"    {q(n.id)} [label={q(n.label)}, fillcolor={q(node_fill(n))}"
                + (", fontsize=8, height=0.3" if n.interneuron else "")
                + "];"
            )
        lines.append("  }")
    wmax = scene_wmax(scene)
    for e in scene.edges:
        st = style_of(e)
        head = {"arrow": "normal", "dot": "dot", "diamond": "odiamond"}[st["head"]]
        label = e.label or (e.expr if e.kind != "motor" else "")
        lines.append(
            f"  {q(e.source)} -> {q(e.target)} [color={q(st['color'])}, arrowhead={head}, "
            f"penwidth={edge_width(e, wmax):.2f}, style={'dashed' if st['ls'] != '-' else 'solid'}"
            + (f", label={q(label)}, fontsize=7" if label else "")
            + "];"
        )
    lines.append("}")
    return "\n".join(lines) + "\n"
