"""The experiments' summary reports, for a 'largest' result, the largest condition below which
every condition passes (issue 20, newcomer list): docs/results/experiments.md said 1.5 kg front
although 1.0 kg fails the >= 7/8 rule with 20/24.  The page is made from the committed records by
the rule of the code, not the verdict a record was written with."""

import json

from conftest import ROOT

from neurodsl.experiments.report import largest_passing, paper_verdict, verdict_of

RECORD = ROOT / "records" / "experiments" / "pendulum_front" / "results.json"


def _rows(rates: dict) -> list[dict]:
    return [
        {"variant": "v", "condition": {"mass": m}, "successes": ok, "runs": n, "rate": ok / n}
        for m, (ok, n) in rates.items()
    ]


def test_the_count_ends_at_the_first_condition_that_fails():
    rows = _rows({0.3: (24, 24), 0.5: (23, 24), 1.0: (20, 24), 1.5: (21, 24), 2.0: (8, 24)})
    assert largest_passing(rows, "mass", 0.875) == 0.5  # 1.5 kg passes again, but 1.0 kg failed
    assert largest_passing(_rows({0.3: (6, 8)}), "mass", 0.875) is None
    assert largest_passing(_rows({0.3: (8, 8), 0.5: (7, 8)}), "mass", 0.875) == 0.5


def test_every_row_of_a_value_must_pass():
    """With a second condition (a grid), a value passes only if each of its rows does."""
    rows = [
        {"condition": {"height": 0.005, "at": 1}, "rate": 1.0},
        {"condition": {"height": 0.005, "at": 2}, "rate": 1.0},
        {"condition": {"height": 0.01, "at": 1}, "rate": 1.0},
        {"condition": {"height": 0.01, "at": 2}, "rate": 0.5},
    ]
    assert largest_passing(rows, "height", 0.875) == 0.005


def test_the_committed_front_pendulum_is_half_a_kilogram():
    doc = json.loads(RECORD.read_text())
    table = {
        t["condition"]["mass"]: (t["successes"], t["runs"]) for t in doc["table"] if t["variant"] == "high Fp"
    }
    assert table[1.0] == (20, 24) and table[1.5] == (21, 24)
    assert verdict_of(doc)["ours"] == 0.5 == paper_verdict(doc["experiment"]["paper"], doc["table"])["ours"]
    page = (ROOT / "docs" / "results" / "experiments.md").read_text()
    assert "| 2 kg | 0.5 | no |" in page and "Here (high Fp): 0.5 kg (the largest mass up to which" in page
