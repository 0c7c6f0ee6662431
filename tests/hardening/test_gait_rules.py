"""The two gait definitions that docs/results/danner.md names (issue 20, newcomer list): the
project's rule (:func:`cpg_gait`, Hildebrand lags of the touchdowns) and Danner et al. (2017)'s
Table 2 (:func:`table2_gait`, phases of the flexor onsets), on bursts whose phases are known; a
sweep row carries both and the sweep prints the transitions of both."""

import pytest

from neurodsl.analysis.gait import cpg_gait, table2_gait
from neurodsl.analysis.rhythm import Burst
from neurodsl.analysis.sweep import gait_transitions


def _bursts(phases: dict, period=100.0, burst=30.0, cycles=12) -> dict:
    return {
        leg: [Burst(k * period + ph * period, k * period + ph * period + burst) for k in range(cycles)]
        for leg, ph in phases.items()
    }


@pytest.mark.parametrize(
    "phases, table2, ours",
    [
        ({"LH": 0, "LF": 0.25, "RH": 0.5, "RF": 0.75}, "walk", "lateral-sequence walk"),
        ({"LH": 0, "LF": 0.5, "RH": 0.5, "RF": 0.0}, "trot", "trot"),
        ({"LH": 0, "LF": 0.5, "RH": 0.2, "RF": 0.7}, "gallop", "gallop"),
        ({"LH": 0, "LF": 0.5, "RH": 0.0, "RF": 0.5}, "bound", "bound"),
        ({"LH": 0, "LF": 0.0, "RH": 0.5, "RF": 0.5}, "unclassified", "pace"),
    ],
)
def test_each_rule_names_the_gait_of_known_phases(phases, table2, ours):
    b = _bursts(phases)
    t2 = table2_gait(b)
    assert t2["gait"] == table2, t2
    assert t2["duty_factor"] == pytest.approx(0.7)
    assert cpg_gait(b)["gait"] == ours


def test_where_the_rules_differ_a_walk_near_trot():
    """Near the walk-trot boundary: diagonal 0.88 (LF 0.38) is a walk by both; diagonal 0.91 (LF
    0.41) a trot by both; diagonal 0.89 (LF 0.40) a walk by Table 2 (diagonal in [0.6, 0.9)) but a
    trot by ours (LF within 0.1 of 0.5).  And a left-right lag of 0.1 in both girdles is a gallop
    by Table 2, a bound by ours."""
    near = _bursts({"LH": 0, "LF": 0.38, "RH": 0.5, "RF": 0.88})
    assert (table2_gait(near)["gait"], cpg_gait(near)["gait"]) == ("walk", "lateral-sequence walk")
    closer = _bursts({"LH": 0, "LF": 0.41, "RH": 0.5, "RF": 0.91})
    assert (table2_gait(closer)["gait"], cpg_gait(closer)["gait"]) == ("trot", "trot")
    between = _bursts({"LH": 0, "LF": 0.4, "RH": 0.5, "RF": 0.89})
    assert (table2_gait(between)["gait"], cpg_gait(between)["gait"]) == ("walk", "trot")
    hind_near = _bursts({"LH": 0, "LF": 0.5, "RH": 0.1, "RF": 0.6})  # left-right 0.1 in both girdles
    assert (table2_gait(hind_near)["gait"], cpg_gait(hind_near)["gait"]) == ("gallop", "bound")


def test_no_rhythm_or_no_common_cycle_is_no_gait():
    b = _bursts({"LH": 0, "LF": 0.25, "RH": 0.5, "RF": 0.75})
    assert table2_gait({**b, "RF": []})["gait"] == "none"
    b["RF"] = _bursts({"RF": 0.75}, period=50.0, cycles=24)["RF"]  # twice per cycle of the others
    assert table2_gait(b)["gait"] == "none"


def test_transitions_by_either_rule():
    rows = [
        {"direction": "up", "alpha": 0.1, "gait": "lateral-sequence walk", "gait_table2": "walk"},
        {"direction": "up", "alpha": 0.2, "gait": "trot", "gait_table2": "walk"},
        {"direction": "up", "alpha": 0.3, "gait": "trot", "gait_table2": "trot"},
    ]
    assert [t["between"] for t in gait_transitions(rows, "alpha")] == [[0.1, 0.2]]
    assert [t["between"] for t in gait_transitions(rows, "alpha", "gait_table2")] == [[0.2, 0.3]]
