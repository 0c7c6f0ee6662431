"""The motor-pattern fit on patterns with known answers: a phase shift costs in proportion to the
shift, a missing burst the maximum, an extra burst its amplitude; bursts that span the cycle start
are one burst; a run's own pattern is recovered; target files load with located errors."""

import numpy as np
import pytest
from conftest import ROOT

from neurodsl.analysis.motor_pattern import (
    BurstPhase,
    MotorPattern,
    cycle_error,
    pattern_fit,
    profile_bursts,
    run_pattern,
)
from neurodsl.core.errors import SpecError
from neurodsl.tune.targets import load_target

T = 0.6
t = np.arange(0.0, 6.0, 0.001)
STARTS = {"LH": np.arange(0.0, 6.0 + 1e-9, T)}


def square(on, off, amp=1.0, shift=0.0):
    ph = (t / T - shift) % 1.0
    return amp * (((ph - on) % 1.0) < ((off - on) % 1.0)).astype(float)


TARGET = MotorPattern({"LH.IP": [BurstPhase(0.6, 0.95)], "LH.VA": [BurstPhase(0.9, 0.4)]})


@pytest.mark.parametrize("shift", [0.0, 0.05, 0.1, 0.2])
def test_a_phase_shift_costs_in_proportion(shift):
    outs = {"LH.IP": square(0.6, 0.95, shift=shift), "LH.VA": square(0.9, 0.4, shift=shift)}
    f = pattern_fit(t, outs, STARTS, TARGET)
    # onset and offset each 2*shift away (resampling: 1 % of a cycle), amplitude right
    assert f.per_muscle["LH.IP"] == pytest.approx(4 * shift / 3, abs=0.015)
    assert f.per_muscle["LH.VA"] == pytest.approx(4 * shift / 3, abs=0.015)
    assert f.cycles == len(STARTS["LH"]) - 1


def test_a_missing_burst_costs_the_most_and_an_extra_one_its_amplitude():
    f = pattern_fit(t, {"LH.IP": 0 * t, "LH.VA": square(0.9, 0.4)}, STARTS, TARGET)
    assert f.per_muscle == {"LH.IP": 1.0, "LH.VA": pytest.approx(0.0, abs=1e-9)}
    assert f.fit == pytest.approx(0.5)
    f = pattern_fit(
        t, {"LH.IP": square(0.6, 0.95) + square(0.1, 0.2), "LH.VA": square(0.9, 0.4)}, STARTS, TARGET
    )
    assert f.per_muscle["LH.IP"] == pytest.approx(0.5, abs=1e-9)  # half its (full) amplitude
    assert cycle_error([BurstPhase(0.1, 0.2, 0.4)], []) == pytest.approx(0.4)  # the target is silent


def test_a_burst_across_the_cycle_start_is_one_burst():
    p = np.zeros(100)
    p[90:] = 1.0
    p[:20] = 1.0
    assert profile_bursts(p, 0.5) == [(0.9, 0.2, 1.0)]
    assert profile_bursts(np.ones(100), 0.5)[0][0] == 0.0


def test_a_runs_own_pattern_is_recovered_and_fits_itself():
    outs = {"LH.IP": square(0.6, 0.95), "LH.VA": square(0.9, 0.4, amp=0.5)}
    pat = run_pattern(t, outs, STARTS)
    (ip,), (va,) = pat.bursts["LH.IP"], pat.bursts["LH.VA"]
    assert (ip.onset, ip.offset, ip.amplitude) == pytest.approx((0.6, 0.95, 1.0), abs=0.011)
    assert (va.onset, va.offset, va.amplitude) == pytest.approx((0.9, 0.4, 0.5), abs=0.011)
    assert pattern_fit(t, outs, STARTS, pat).fit == pytest.approx(1.0, abs=0.01)


def test_a_target_file_gives_the_pattern_over_flat_muscle_names():
    pat = load_target(ROOT / "tests" / "tune" / "fixtures" / "target_small.yaml")
    assert set(pat.muscles) == {"LH.IP", "RH.IP", "LH.VA", "RH.VA", "LF.TRI", "RF.TRI"}  # TA: no data
    assert pat.bursts["RH.VA"] == [BurstPhase(0.9, 0.4, 0.8)] and pat.bursts["LF.TRI"] == []
    assert pat.event("LF") == "liftoff" and pat.event("LH") == "touchdown"


@pytest.mark.parametrize(
    "edit, message",
    [
        (
            ("onset: 0.6, offset: 0.95", "onset: 1.6, offset: 0.95"),
            "legs.hind.muscles.IP.bursts[0].onset: Input should be less than or equal to 1",
        ),
        (("source: made_up", "source: nowhere"), "no source 'nowhere'"),
        (("      IP:", "      XX:"), "the body has no muscle 'LH.XX'"),
        (
            ("neurodsl_target: 1", "neurodsl_target: 7"),
            "unknown target file version 7 (this neurodsl reads version 1)",
        ),
    ],
)
def test_bad_target_files_are_located(tmp_path, edit, message):
    from neurodsl.body.spec import load_body

    text = (ROOT / "tests" / "tune" / "fixtures" / "target_small.yaml").read_text()
    assert edit[0] in text
    p = tmp_path / "t.yaml"
    p.write_text(text.replace(edit[0], edit[1]))
    with pytest.raises(SpecError) as e:
        load_target(p, load_body().muscle_names())
    assert message in e.value.format()
    assert "t.yaml:" in e.value.format()
