"""Schedules of variables: ramps (by rate or end), steps and piecewise-linear points as functions of
time, checked like every other spec value."""

import pytest

from neurodsl.core.errors import SpecError
from neurodsl.lang.schedule import RampSpec, ScheduleSpec, make_schedules, parse_ramp_option


def test_a_ramp_by_rate_starts_at_the_runs_value_and_holds_its_end():
    name, spec = parse_ramp_option("d:2s:0.083/s:2.6")
    (s,) = make_schedules({name: spec}, {"d": 1.9})
    assert s.value(0.0) == s.value(2.0) == 1.9
    assert s.value(3.0) == pytest.approx(1.983)
    assert s.end == pytest.approx(2.0 + 0.7 / 0.083)
    assert s.value(1e3) == 2.6
    (down,) = make_schedules({"d": ScheduleSpec(ramp=RampSpec(start=1, rate=0.1, to=1.5))}, {"d": 1.9})
    assert down.value(2.0) == pytest.approx(1.8) and down.end == pytest.approx(5.0)


def test_steps_and_points():
    (s,) = make_schedules(
        {"d": ScheduleSpec(steps=[{"at": "5 s", "value": 2.1}, {"at": 10, "value": 2.3}])}, {"d": 1.9}
    )
    assert [s.value(t) for t in (4.999, 5.0, 9.99, 10.0, 20.0)] == [1.9, 2.1, 2.1, 2.3, 2.3]
    (p,) = make_schedules({"d": ScheduleSpec(points=[[0, 1.9], ["5 s", 1.9], [15, 2.5]])}, {"d": 0.0})
    assert p.value(10.0) == pytest.approx(2.2) and p.value(-1) == 1.9 and p.value(99) == 2.5


@pytest.mark.parametrize(
    "text, match",
    [
        ("d:2s:-1/s:2.6", "rate must be a positive number"),
        ("d:2s:1s:2.6", "'end' must come after 'start'"),
        ("d:2:1:2.6", "'end' must come after 'start'"),
        ("d", "expects NAME:START:END:TO"),
        ("d:x:1:2", "expected a number with an optional unit"),
        ("d:2s:0.1/s:nan", "'to': not a finite number"),
        ("d:2s:3s:1e300", "'to': 1e\\+300 is larger in magnitude"),
    ],
)
def test_bad_ramps_say_why(text, match):
    with pytest.raises(SpecError, match=match):
        parse_ramp_option(text)


def test_a_ramp_has_one_meaning():
    """The third field is the end time, bare or with a unit; only a rate says so (/s)."""
    a, b = parse_ramp_option("d:2:4:2.4")[1], parse_ramp_option("d:2s:4000ms:2.4")[1]
    assert a == b and a.ramp.end == 4.0 and a.ramp.rate is None
    assert parse_ramp_option("d:2:4/s:2.4")[1].ramp.rate == 4.0


def test_a_schedule_of_an_unknown_variable():
    with pytest.raises(SpecError, match="no variable 'dd'; did you mean 'd'"):
        make_schedules({"dd": ScheduleSpec(points=[[0, 1.0]])}, {"d": 1.0})
    with pytest.raises(ValueError, match="exactly one of"):
        ScheduleSpec()
