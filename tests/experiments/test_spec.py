"""Experiment specs: the shipped ones load; every bad one is reported at its line and column with
the expected message (the fixtures in ``fixtures/bad`` carry their ``# expect:`` lines)."""

import re
from pathlib import Path

import pytest
from conftest import ROOT

from neurodsl.core.errors import SpecError
from neurodsl.experiments import load_experiment

BAD = Path(__file__).parent / "fixtures" / "bad"
EXPECT = re.compile(r"^# expect: (?P<line>\d+):(?P<col>\d+): (?P<path>\S+): (?P<msg>.+?)\s*$")


def _expects(p: Path):
    out = []
    for ln in p.read_text().splitlines():
        if not ln.startswith("#"):
            break
        m = EXPECT.match(ln)
        if m:
            out.append((int(m["line"]), int(m["col"]), m["path"], m["msg"]))
    return out


@pytest.mark.parametrize("path", sorted(BAD.glob("*.yaml")), ids=lambda p: p.stem)
def test_bad_experiment_specs_are_located(path):
    exp = _expects(path)
    assert exp, f"{path.name} has no # expect: line"
    with pytest.raises(SpecError) as e:
        load_experiment(path)
    got = e.value.diagnostics
    for line, col, p, msg in exp:
        assert any(
            d.line == line
            and d.col == col
            and (p == "-" or d.format().split(": ")[1] == p)
            and msg in d.message
            for d in got
        ), "\n".join(d.format() for d in got)


@pytest.mark.parametrize("path", sorted((ROOT / "protocols").glob("*.yaml")), ids=lambda p: p.stem)
def test_shipped_experiments_load(path):
    ex = load_experiment(path)
    assert ex.n_runs >= 3 and ex.spec.paper is not None
    if ex.spec.task.name in ("pendulum", "step"):
        assert ex.spec.repeat.phases >= 8 and len(ex.spec.repeat.seeds) >= 3


def test_a_supported_experiment_says_so_in_its_report():
    from neurodsl.experiments.report import _support_text

    assert _support_text({"options": {"support": 0.3}}) == (
        ", 30 % of the body weight supported by a harness (not a walk on its own)"
    )
    assert "a condition" in _support_text({"options": {}, "conditions": {"support": [0.0, 0.3]}})
    assert _support_text({"options": {"support": 0.0}}) == _support_text({"options": {}}) == ""
