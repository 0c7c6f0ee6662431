"""Adaptive runs cannot run away: a wall-time limit, and a non-finite derivative stops the run at
once with the state and the time named."""

import pytest
from conftest import MARKIN

from neurodsl.core.errors import NumericError


def test_a_solve_ivp_run_over_its_wall_time_limit_stops():
    import neurodsl.integrate.simulate as sim

    with pytest.raises(NumericError, match=r"ran longer than 0 s of wall time and reached only t = "):
        sim.simulate(MARKIN, duration="1 s", method="solve_ivp:RK45", wall_limit_s=0.0)


def test_a_non_finite_derivative_names_state_and_time(tmp_path):
    from neurodsl.integrate.simulate import simulate

    spec = tmp_path / "grow.yaml"
    spec.write_text("""neurodsl: 1
models:
  grow:
    state: {x: {init: 0.5}}
    parameters: {tau: 1 ms}
    equations: ["dx/dt = (log(x) - 1) / tau"]
    output: x
populations:
  A: {model: grow}
""")
    with pytest.raises(NumericError, match=r"the derivative of 'A.x' became non-finite at t = "):
        simulate(spec, duration="100 ms", method="solve_ivp:RK45")
