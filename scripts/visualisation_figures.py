"""Regenerate the figures of docs/reference/visualisation.md: every view of the shipped networks (and of the
56-population test network), a diff, and a screenshot of the interactive page.

    python scripts/visualisation_figures.py            # writes docs/img/views/*.png

The screenshot needs playwright and Chromium (as tests/graph/test_page_browser.py); without them
the figures are still written and the script says the screenshot was skipped.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "img" / "views"
NETS = {
    "habu2019_cat": "networks/habu2019_cat.yaml",
    "markin2016_cat": "networks/markin2016_cat.yaml",
    "danner2017_like": "tests/graph/fixtures/danner2017_like.yaml",
}


def graph(*args) -> None:
    r = subprocess.run(
        [sys.executable, "-m", "neurodsl", "graph", "--force", *map(str, args)],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )  # the page's file:line relative to the repository
    if r.returncode:
        sys.exit(r.stderr)
    print(r.stdout.strip())


def screenshot(page: Path, out: Path) -> None:
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        print("no playwright: page screenshot skipped")
        return
    args = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
    ]
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path="/usr/bin/chromium", args=args)
        pg = b.new_page(viewport={"width": 1500, "height": 900})
        pg.goto(page.as_uri())
        pg.wait_for_function("window.neurodsl !== undefined")
        pg.uncheck("input.nd-leg[value=RH]")  # a filter in use, a node held and one of its inputs hovered
        pg.uncheck("input.nd-leg[value=LH]")
        pg.evaluate("window.neurodsl.hold(window.neurodsl.cy.getElementById('LF.PFst'))")
        xy = pg.evaluate("""(() => { const cy = window.neurodsl.cy;
            cy.fit(cy.nodes('[leg = "LF"]'), 10);
            const e = cy.edges().filter(e => e.source().id() === 'LF.PFst'
                                             && e.target().id() === 'LF.Mn2')[0];
            const p = e.renderedMidpoint(), box = document.getElementById('nd-cy').getBoundingClientRect();
            return [p.x + box.left, p.y + box.top]; })()""")
        pg.mouse.move(xy[0] + 30, xy[1] + 30)
        pg.mouse.move(*xy)
        pg.wait_for_timeout(300)
        pg.screenshot(path=str(out))
        b.close()
    print(f"wrote {out}")


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    for name, spec in NETS.items():
        for view in ("circuit", "legs", "coupling"):
            graph(spec, "--view", view, "-o", OUT / f"{name}_{view}.png")
    graph("networks/markin2010_single_joint.yaml", "-o", OUT / "markin2010_single_joint_circuit.png")
    graph(
        NETS["habu2019_cat"],
        NETS["markin2016_cat"],
        "--instance",
        "LH",
        "-o",
        OUT / "diff_habu2019_markin2016_LH.png",
    )
    graph(
        NETS["danner2017_like"],
        "tests/graph/fixtures/danner2017_like_no_diagonal.yaml",
        "-o",
        OUT / "diff_danner2017_like_no_diagonal.png",
    )
    graph(NETS["habu2019_cat"], "--view", "circuit", "-o", ROOT / "docs/img/habu2019_cat_graph.png")
    with tempfile.TemporaryDirectory() as d:
        page = Path(d) / "habu.html"
        graph(NETS["habu2019_cat"], "-o", page)
        screenshot(page, OUT / "page.png")


if __name__ == "__main__":
    main()
