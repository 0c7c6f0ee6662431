"""docs/results/walking.md's table of where the robust walk stands is the one the committed experiment
records give (scripts/robust_table.py)."""

import importlib.util

from conftest import ROOT


def test_robust_walk_table_matches_the_records():
    spec = importlib.util.spec_from_file_location("robust_table", ROOT / "scripts" / "robust_table.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    page = (ROOT / "docs" / "results" / "walking.md").read_text(encoding="utf-8")
    for row in mod.rows(ROOT):
        assert row in page, row
