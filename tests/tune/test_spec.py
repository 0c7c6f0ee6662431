"""Tuning specs: bounds resolution and errors located as in the language (file:line:col)."""

from pathlib import Path

import numpy as np
import pytest

from neurodsl.core.errors import SpecError
from neurodsl.tune import load_tune_spec

ROOT = Path(__file__).resolve().parents[2]
MARKIN = ROOT / "networks" / "markin2010_single_joint.yaml"


def _write(tmp_path, body: str) -> Path:
    p = tmp_path / "t.yaml"
    p.write_text(f"network: {MARKIN}\n" + body)
    return p


def _errors(p) -> list[str]:
    with pytest.raises(SpecError) as e:
        load_tune_spec(p)
    return [d.format() for d in e.value.diagnostics]


def test_bounds_absolute_relative_spec_and_init(tmp_path):
    p = _write(
        tmp_path,
        "parameters:\n  d: spec\n  w_rg_in: ±20 %\n  c_rg: {bounds: [0.0, 0.2], init: 0.1}\n"
        "  w_in_rg: '+-50%'\n",
    )
    pr = load_tune_spec(p)
    assert pr.names == ["d", "c_rg", "w_rg_in", "w_in_rg"]  # network order
    np.testing.assert_allclose(pr.lo, [0.5, 0.0, 0.41 * 0.8, 1.1])
    np.testing.assert_allclose(pr.hi, [3.0, 0.2, 0.41 * 1.2, 3.3])
    np.testing.assert_allclose(pr.x0, [1.4, 0.1, 0.41, 2.2])
    # relative ranges are cut to the spec's min/max: d in [0.5, 3.0]
    pr = load_tune_spec(_write(tmp_path, "parameters: {d: ±90 %}\n"))
    np.testing.assert_allclose([pr.lo[0], pr.hi[0]], [0.5, 1.4 * 1.9])


def test_all_and_globs(tmp_path):
    pr = load_tune_spec(_write(tmp_path, "parameters: all\n"))
    assert pr.names == ["d"]  # the only variable with min and max
    pr = load_tune_spec(_write(tmp_path, "parameters:\n  'w_*': ±10 %\n  w_rg_pf: [0.5, 0.9]\n"))
    assert pr.names == ["w_rg_in", "w_rg_pf", "w_in_rg", "w_in_pf"]
    assert pr.lo[1] == 0.5 and pr.hi[1] == 0.9  # the explicit entry wins over the pattern
    pr = load_tune_spec(_write(tmp_path, "parameters: [d]\n"))
    assert pr.names == ["d"]


def test_unknown_variable_located_with_did_you_mean(tmp_path):
    p = _write(tmp_path, "parameters:\n  d: spec\n  w_rg_inn: [0, 1]\n")
    assert _errors(p) == [
        f"{p}:4:3: parameters.w_rg_inn: the network has no variable 'w_rg_inn'; did you mean 'w_rg_in'?"
    ]
    p = _write(tmp_path, "parameters: [d, c_pff]\n")
    assert _errors(p) == [
        f"{p}:2:17: parameters[1]: the network has no variable 'c_pff'; did you mean 'c_pf'?"
    ]


def test_several_errors_in_one_pass(tmp_path):
    p = _write(
        tmp_path,
        "parameters:\n"
        "  c_rg: spec\n"  # no min/max in the network
        "  w_rg_in: [1.0, 0.5]\n"  # empty
        "  w_in_rg: 20 percent\n"  # not a bound
        "  d: {bounds: [0.5, 1.0], init: 2.0}\n"  # start outside
        "task: {name: flatt}\n",
    )
    errs = _errors(p)
    assert errs == [
        f"{p}:3:9: parameters.c_rg: variable 'c_rg' declares no min/max in the network; "
        "give bounds ([lo, hi] or ±x %)",
        f"{p}:4:12: parameters.w_rg_in: bounds of 'w_rg_in' are empty: [1, 0.5]",
        f"{p}:5:12: parameters.w_in_rg: bounds of 'w_in_rg': expected [lo, hi], 'spec' or a "
        "relative range such as '±20 %', got '20 percent'",
        f"{p}:6:33: parameters.d.init: start value of 'd' (2) lies outside its bounds [0.5, 1]",
        f"{p}:7:14: task.name: unknown task 'flatt'; did you mean 'flat'? "
        "(tasks: flat, lateral_step, motor_pattern, network, pendulum, slope, step, suspended)",
    ]


def test_schema_errors_are_located(tmp_path):
    p = _write(tmp_path, "parameters: [d]\noptimizer: {method: ga, populaton: 10}\nevaluation: {seeds: []}\n")
    errs = _errors(p)
    assert f"{p}:3:25: optimizer.populaton: unknown key 'populaton'; did you mean 'population'?" in errs
    assert any(e.startswith(f"{p}:4:21: evaluation.seeds: ") for e in errs), errs
    p = _write(tmp_path, "parameters: [d]\ntask: {name: flat, duration: 3 mV, options: {hight: 1}}\n")
    errs = _errors(p)
    assert f"{p}:3:30: task.duration: a time has dimension voltage, expected time" in errs


def test_task_options_and_units(tmp_path):
    p = _write(tmp_path, "parameters: [d]\ntask: {name: slope, duration: 1500 ms, options: {angel: 5}}\n")
    assert _errors(p) == [
        f"{p}:3:50: task.options.angel: task 'slope' has no option 'angel'; did you mean "
        "'angle'? (options: angle, drop, length, posture, start, support)"
    ]
    pr = load_tune_spec(
        _write(
            tmp_path,
            "parameters: [d]\ntask: {duration: 1500 ms}\n"
            "evaluation: {posture_noise: 2 deg, neural_noise: 1 mV}\n"
            "fitness: {locomotion_time: {min_speed: 5 cm/s, window: 250 ms}}\n",
        )
    )
    assert pr.spec.task.duration == pytest.approx(1.5)
    assert pr.spec.evaluation.posture_noise == pytest.approx(np.radians(2))
    assert pr.fitness.locomotion_time.min_speed == pytest.approx(0.05)
    assert pr.fitness.locomotion_time.window == pytest.approx(0.25)


def test_shipped_tuning_specs_load():
    for f in sorted((ROOT / "tunes").glob("*.yaml")):
        pr = load_tune_spec(f)
        assert pr.dim >= 1 and np.all(pr.lo < pr.hi) and np.all((pr.x0 >= pr.lo) & (pr.x0 <= pr.hi))


def test_the_tuning_spec_shown_in_the_docs_loads():
    import re

    from neurodsl.tune import load_tune_text

    text = (ROOT / "docs" / "guide" / "tuning.md").read_text()
    blocks = [b for b in re.findall(r"```yaml\n(.*?)```", text, re.S) if "parameters:" in b]
    assert blocks
    for b in blocks:
        pr = load_tune_text(b, "docs/guide/tuning.md", base=ROOT / "docs" / "guide")
        assert "d" in pr.names and "F_load_th" not in pr.names and pr.fixed == {"F_load_th": 2.5}
        i = pr.names.index("d")
        assert (pr.lo[i], pr.hi[i]) == (1.8, 2.4)
        f = pr.fitness
        assert f.locomotion_time.min_speed == 0.05 and f.target_speed.target == 0.5


def test_a_run_can_start_from_a_variable_file(tmp_path):
    from neurodsl.tune import load_tune_text

    start = tmp_path / "start.yaml"
    start.write_text("variables:\n  d: 1.55\n  w_rg_in: 0.5\n")
    p = load_tune_text(
        f"network: {ROOT / 'networks' / 'markin2010_single_joint.yaml'}\nparameters: {{d: spec}}\n"
        f"initial: {{values: {start}}}\n",
        "t.yaml",
    )
    assert p.names == ["d"] and p.x0[0] == pytest.approx(1.55)
    assert p.fixed == {"w_rg_in": 0.5}  # the file's other values are held
    start.write_text("variables:\n  dd: 1.0\n")
    with pytest.raises(
        SpecError, match=r"initial.values: start.yaml: the network has no variable 'dd'; did you mean 'd'"
    ):
        load_tune_text(
            f"network: {ROOT / 'networks' / 'markin2010_single_joint.yaml'}\nparameters: {{d: spec}}\n"
            f"initial: {{values: {start}}}\n",
            "t.yaml",
        )
