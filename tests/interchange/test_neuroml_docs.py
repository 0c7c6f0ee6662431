"""docs/reference/neuroml.md shows the table the committed pyLEMS records make (no number the script did not
produce)."""

import json

from conftest import ROOT

from neurodsl.interchange.neuroml.compare import PAGE_MARKS, RECORDS, page_table


def test_page_table_is_the_records():
    page = (ROOT / "docs" / "reference" / "neuroml.md").read_text()
    a, b = page.index(PAGE_MARKS[0]) + len(PAGE_MARKS[0]), page.index(PAGE_MARKS[1])
    assert page[a:b].strip() == page_table(ROOT).strip()


def test_records_are_matched_euler_runs():
    for rel in RECORDS:
        p = ROOT / rel
        if not p.exists():
            continue
        for r in json.loads(p.read_text())["records"]:
            assert (
                r["method"] == "euler"
                and r["duration_ms"] > 0
                and r["steps"] == round(r["duration_ms"] / r["dt_ms"])
            )
