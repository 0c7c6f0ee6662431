import os
import tempfile
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("NEURODSL_CACHE", str(Path(tempfile.gettempdir()) / "neurodsl-test-cache"))

import pytest  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
MARKIN = ROOT / "networks" / "markin2010_single_joint.yaml"


@pytest.fixture(scope="session")
def markin_compiled():
    import neurodsl as nd

    return nd.compile_network(nd.load_network(MARKIN))


@pytest.fixture(scope="session")
def markin_reference(markin_compiled):
    """A tight solve_ivp (LSODA) run of 10 s: the reference the fixed-step kernels must match."""
    import neurodsl as nd

    return nd.simulate(markin_compiled, duration="10 s", method="solve_ivp:LSODA", rtol=1e-9, atol=1e-9)
