"""Command-line numbers (issue 20, item 6 and the newcomer list): ``compare`` checks its numbers
like every other command; durations, lengths, angles, masses and currents are read by one parser
(``neurodsl.core.units.in_unit``) everywhere — a bare number in the unit the help names, or a
quantity with its own unit; ``--ramp`` has one meaning."""

import math

import pytest
from conftest import MARKIN

from neurodsl.body.task_options import drop_m, task_options
from neurodsl.core.errors import SpecError
from neurodsl.core.units import in_unit
from neurodsl.lang.schedule import parse_ramp_option

LIMB = MARKIN.parent / "markin2010_limb.yaml"


def _cli(argv, capsys):
    from neurodsl.cli import main

    try:
        main([str(a) for a in argv])
        code = 0
    except SystemExit as e:
        code = e.code
    out = capsys.readouterr()
    assert "Traceback" not in out.err + out.out
    return code, out.out + out.err


@pytest.mark.parametrize(
    "extra, msg",
    [
        (["--duration", "-1"], "--duration: must be > 0 s"),
        (["--duration", "nan"], "--duration: expected a number in s"),
        (["--duration", "inf"], "--duration: expected a number in s"),
        (["--duration", "0"], "--duration: must be > 0 s"),
        (["--duration", "2 mV"], "expected time"),
        (["--duration", "1e9"], "more than the 86400 s a run may take"),
        (["--transient", "nan"], "--transient: expected a number in s"),
        (["--transient", "-1"], "--transient: must be ≥ 0 s"),
        (["--duration", "1", "--transient", "2"], "is not shorter than --duration"),
        (["--tune-budget", "-5"], "--tune-budget: must be 0 to 1,000,000"),
        (["--workers", "0"], "--workers: must be 1 to 1,024"),
    ],
)
def test_compare_checks_its_numbers(tmp_path, extra, msg, capsys):
    code, out = _cli(["compare", MARKIN, "--out", tmp_path / "c", *extra], capsys)
    assert code == 2 and msg in out, out
    assert not (tmp_path / "c" / "compare.md").exists()


def test_compare_takes_units(tmp_path, capsys):
    code, out = _cli(
        [
            "compare",
            LIMB,
            "--duration",
            "1500 ms",
            "--transient",
            "0.5 s",
            "--no-figures",
            "--out",
            tmp_path / "c",
        ],
        capsys,
    )
    assert code == 0 and (tmp_path / "c" / "compare.md").exists(), out


@pytest.mark.parametrize(
    "text, unit, value",
    [
        ("2", "s", 2.0),
        ("2 s", "s", 2.0),
        ("500 ms", "s", 0.5),
        (3, "ms", 3.0),
        ("5 deg", "deg", 5.0),
        ("0.1 rad", "deg", 0.1 * 180 / math.pi),
        ("10 mm", "m", 0.01),
        ("1500 g", "kg", 1.5),
        ("3 nA", "pA", 3000.0),
        ("1 mV", "mV", 1.0),
    ],
)
def test_one_parser_for_every_unit(text, unit, value):
    assert in_unit(text, unit) == pytest.approx(value)


def test_task_options_take_units_and_bare_numbers_in_theirs():
    assert task_options("slope", {"angle": "5 deg"})["angle"] == pytest.approx(5.0)
    assert task_options("step", {"height": "10 mm"})["height"] == pytest.approx(0.01)
    assert task_options("step", {"height": 0.01})["height"] == 0.01
    assert task_options("pendulum", {"mass": "1500 g"})["mass"] == pytest.approx(1.5)
    assert task_options("pendulum", {"release_time": "500 ms"})["release_time"] == pytest.approx(0.5)
    assert drop_m("10 mm") == pytest.approx(0.01)
    for name, opts, msg in [
        ("slope", {"angle": "5 mV"}, "dimension voltage"),
        ("pendulum", {"mass": "-1 kg"}, "greater than 0"),
        ("flat", {"posture": 5}, "'posture' is a mapping of joint names"),
        ("flat", {"drop": "1 m"}, "'drop' is how far"),
    ]:
        with pytest.raises(SpecError, match=msg):
            task_options(name, opts)


@pytest.mark.parametrize(
    "argv, msg",
    [
        (["run", MARKIN.parent / "habu2019_cat.yaml", "--noise", "2 mV"], "--noise"),
        (
            ["run", MARKIN.parent / "habu2019_cat.yaml", "--noise", "4"],
            "--noise: must be a finite number 0 to",
        ),
        (["run", MARKIN.parent / "habu2019_cat.yaml", "--neural-noise", "nan"], "--neural-noise"),
        (["run", MARKIN.parent / "habu2019_cat.yaml", "--opt", "posture=5"], "'posture' is a mapping"),
        (["run", MARKIN.parent / "habu2019_cat.yaml", "--seed", "-1"], "--seed: must be 0 to"),
        (
            ["render", MARKIN.parent.parent / "bodies" / "cat.yaml", "--duration", "-1"],
            "--duration: must be > 0",
        ),
        (["render", MARKIN.parent.parent / "bodies" / "cat.yaml", "--fps", "0"], "--fps: must be 1 to 240"),
        (["render", MARKIN.parent.parent / "bodies" / "cat.yaml", "--excitation", "nan"], "from 0 to 1"),
        (["plot", "{run}", "--window", "-1"], "--window: must be > 0 s"),
        (["plot", "{run}", "--window", "nan"], "--window: expected a number in s"),
        (["simulate", MARKIN, "--seed", "-3"], "--seed: must be 0 to"),
        (
            ["tune", MARKIN.parent.parent / "tunes" / "markin_period.yaml", "--generations", "1e9"],
            "generations",
        ),
    ],
)
def test_every_command_checks_its_numbers(tmp_path, argv, msg, capsys):
    run = tmp_path / "run"
    argv = [str(a).replace("{run}", str(run)) for a in argv]
    if "{run}" in " ".join(map(str, argv)) or argv[0] == "plot":
        _cli(["simulate", MARKIN, "--duration", "1", "--out", run], capsys)
    if argv[0] in ("run", "simulate", "tune", "render"):
        argv += ["--out", str(tmp_path / ("o.mp4" if argv[0] == "render" else "o"))]
    code, out = _cli(argv, capsys)
    assert code == 2 and msg in out, out


def test_ramp_end_is_an_end_time_bare_or_with_a_unit():
    """``d:2:4:2.4`` read 4 as a rate, ``d:2s:4s:2.4`` as an end time."""
    assert parse_ramp_option("d:2:4:2.4") == parse_ramp_option("d:2s:4s:2.4")
    assert parse_ramp_option("d:2:4:2.4")[1].ramp.end == 4.0
    assert parse_ramp_option("d:2:0.1/s:2.4")[1].ramp.rate == 0.1
