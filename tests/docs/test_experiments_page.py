"""docs/results/experiments.md and the terrain block of docs/results/walking.md are the committed experiment
results rendered: regenerating them from ``records/experiments/*/results.json`` gives the pages as
they are, so no number on them is typed by hand."""

import pytest
from conftest import ROOT

from neurodsl.experiments.docs import BEGIN, END, experiments_page, terrain_block

RESULTS = sorted(p for p in (ROOT / "records" / "experiments").glob("*") if (p / "results.json").exists())
pytestmark = pytest.mark.skipif(not RESULTS, reason="no committed experiment results")


def test_every_shipped_experiment_has_committed_results():
    shipped = {p.stem for p in (ROOT / "protocols").glob("*.yaml")}
    assert shipped == {p.name for p in RESULTS}


def test_the_experiments_page_is_the_results_rendered():
    page = (ROOT / "docs" / "results" / "experiments.md").read_text(encoding="utf-8")
    assert page == experiments_page(RESULTS, ROOT / "docs" / "results")


def test_the_terrain_block_of_the_walking_page_is_the_results_rendered():
    page = (ROOT / "docs" / "results" / "walking.md").read_text(encoding="utf-8")
    i, j = page.index(BEGIN), page.index(END) + len(END)
    assert page[i:j] == terrain_block(RESULTS)


def test_the_pages_figures_exist():
    page = (ROOT / "docs" / "results" / "experiments.md").read_text(encoding="utf-8")
    import re

    for target in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", page):
        assert (ROOT / "docs" / "results" / target).resolve().exists(), target
