"""A wall-time limit that holds for every solve_ivp method (issue 20, item 7): on a stiff network
``solve_ivp:LSODA`` ran without end; BDF and Radau handed the kernel an array it could not take."""

import time

import pytest
from conftest import MARKIN

from neurodsl.core.errors import NumericError
from neurodsl.integrate.simulate import simulate

STIFF = """neurodsl: 1
models:
  stiff:
    state: {x: {init: 0.5}, y: {init: 0.1}}
    parameters: {tau: 1e-9 ms, tau2: 1000 ms}
    equations: ["dx/dt = (y - x) / tau", "dy/dt = (1 - y + 0.3*sin(t/tau2)) / tau2"]
    output: x
populations:
  A: {model: stiff}
"""
METHODS = ["LSODA", "BDF", "Radau", "RK45", "RK23", "DOP853"]


@pytest.mark.parametrize("method", METHODS)
def test_the_wall_time_limit_holds_on_a_stiff_network(tmp_path, method):
    spec = tmp_path / "stiff.yaml"
    spec.write_text(STIFF)
    t0 = time.perf_counter()
    with pytest.raises(NumericError, match=rf"solve_ivp \({method}\) ran longer than 2 s of wall time"):
        simulate(spec, duration="1000 s", method=f"solve_ivp:{method}", wall_limit_s=2.0)
    assert time.perf_counter() - t0 < 2.0 + 5.0


@pytest.mark.parametrize("method", ["BDF", "Radau"])
def test_implicit_methods_run(method):
    r = simulate(MARKIN, duration="300 ms", method=f"solve_ivp:{method}")
    assert r.t[-1] == pytest.approx(300.0)


def test_the_cli_takes_the_limit(tmp_path, capsys):
    from neurodsl.cli import main

    spec = tmp_path / "stiff.yaml"
    spec.write_text(STIFF)
    argv = ["simulate", str(spec), "--method", "solve_ivp:LSODA", "--duration", "1000", "--wall-limit", "2 s"]
    with pytest.raises(SystemExit) as e:
        main(argv + ["--out", str(tmp_path / "o")])
    assert e.value.code == 3 and "ran longer than 2 s" in capsys.readouterr().err
    assert not (tmp_path / "o" / "traces.npz").exists()
