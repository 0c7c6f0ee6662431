"""Absurd magnitudes are refused where the model or the unit makes them absurd (issue 20, item 4):
a number of a network is at most 10^9 in the canonical units (ms, mV, pF, nS, pA;
``neurodsl.core.units.MAX_MAGNITUDE``), a part of an equation without names must be a finite number,
and a run at most a day long and 10^9 integration steps (``neurodsl.core.integrators``)."""

import pytest
from conftest import MARKIN

from neurodsl.core.integrators import MAX_STEPS
from neurodsl.core.units import MAX_MAGNITUDE

DANNER = MARKIN.parent / "danner2017_quadruped.yaml"
MODEL = (
    "models:\n  m:\n    state: {x: {init: 0.5}}\n    parameters: {tau: TAU}\n"
    "    derived: {k: 'DERIVED'}\n    equations: ['dx/dt = (EQ - x) / tau + 0 * k']\n    output: OUT\n"
    "populations:\n  A: {model: m}\n"
)


def _model(eq="1", derived="1", out="x", tau="1 ms"):
    return MODEL.replace("EQ", eq).replace("DERIVED", derived).replace("OUT", out).replace("TAU", tau)


CASES = {
    "noise sigma 1e300 pA": (
        f"include: ['{DANNER}']\nnoise:\n  '*': {{sigma: 1e300 pA, tau: 10 ms}}\n",
        "sigma",
    ),
    "noise tau 1e300 ms": (f"include: ['{DANNER}']\nnoise:\n  '*': {{sigma: 1 pA, tau: 1e300 ms}}\n", "tau"),
    "init V 1e300": (
        f"include: ['{MARKIN}']\npopulations:\n  X: {{model: markin_rg, init: {{V: 1e300 mV}}}}\n",
        "X's V",
    ),
    "parameter 1e12 pF": (
        f"include: ['{MARKIN}']\npopulations:\n  X: {{model: markin_rg, parameters: {{C: 1e12 pF}}}}\n",
        "X's C",
    ),
    "weight 1e300": (f"include: ['{MARKIN}']\nsynapses:\n  - RG-F -> RG-E: 1e300\n", "the weight"),
    "drive gain 1e10": (
        f"include: ['{MARKIN}']\ndrives:\n  x: {{signal: d, targets: {{RG-F: 1e10}}}}\n",
        "the gain of drive",
    ),
    "variable 1e300": ("variables: {v: 1e300}\npopulations:\n  A: {model: markin_rg}\n", "variable 'v'"),
    "equation 10**400": (_model(eq="10**400"), "'10.0 ** 400.0' is not a finite number"),
    "equation exp(1000)": (_model(eq="exp(1000)"), "'exp(1000.0)' is not a finite number"),
    "derived 10**400": (_model(derived="10**400"), "models.m.derived.k"),
    "output 1/0": (_model(out="x + 1/0"), "models.m.output"),
    "model parameter 1e300 ms": (_model(tau="1e300 ms"), "models.m.parameters.tau"),
    "duration 1e300 s": (f"include: ['{MARKIN}']\nsimulation: {{duration: 1e300 s}}\n", "a run may take"),
    "dt 1e-300 ms": (f"include: ['{MARKIN}']\nsimulation: {{dt: 1e-300 ms}}\n", "integration steps"),
    "substeps 1e9": (f"include: ['{MARKIN}']\nsimulation: {{substeps: 1000000000}}\n", "substeps must be"),
}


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


@pytest.mark.parametrize("name", list(CASES))
def test_absurd_numbers_are_refused_at_their_line(tmp_path, name, capsys):
    text, msg = CASES[name]
    spec = tmp_path / "n.yaml"
    spec.write_text("neurodsl: 1\n" + text)
    for argv in (["validate", spec], ["simulate", spec, "--duration", "0.1", "--out", tmp_path / "o"]):
        code, out = _cli(argv, capsys)
        assert code == 2 and msg in out and f"{spec}:" in out, out
    assert not (tmp_path / "o" / "traces.npz").exists()


@pytest.mark.parametrize(
    "value, ok", [(MAX_MAGNITUDE, True), (-MAX_MAGNITUDE, True), (MAX_MAGNITUDE * 1.01, False)]
)
def test_the_bound_is_inclusive(tmp_path, value, ok, capsys):
    spec = tmp_path / "n.yaml"
    spec.write_text(f"neurodsl: 1\ninclude: ['{MARKIN}']\nsynapses:\n  - RG-F -> RG-E: {value!r}\n")
    code, out = _cli(["validate", spec], capsys)
    assert (code == 0) == ok, out


def test_a_state_file_value_is_bounded(tmp_path, capsys):
    """V: 1e300 in a state file ran and was written back into state.yaml as -1.7e299 mV."""
    state = tmp_path / "s.yaml"
    state.write_text("state:\n  RG-F: {V: 1e300}\n")
    spec = tmp_path / "n.yaml"
    spec.write_text(f"neurodsl: 1\ninclude: ['{MARKIN}']\ninitial: {{file: s.yaml}}\n")
    for argv in (["validate", state], ["simulate", spec, "--duration", "0.1", "--out", tmp_path / "o"]):
        code, out = _cli(argv, capsys)
        assert code == 2 and "larger in magnitude" in out and "s.yaml:2:" in out, out


@pytest.mark.parametrize(
    "argv, msg",
    [
        (["--set", "d=1e300"], "variable 'd' (the value given for it)"),
        (["--dt", "1e-9"], f"more than the {MAX_STEPS:.0e} a run may take"),
        (["--substeps", "100000"], "substeps must be 1 to 10,000"),
    ],
)
def test_command_line_values_are_bounded_too(tmp_path, argv, msg, capsys):
    code, out = _cli(["simulate", MARKIN, "--duration", "1", *argv, "--out", tmp_path / "o"], capsys)
    assert code == 2 and msg in out, out
