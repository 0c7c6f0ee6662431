"""The NeuroML second-simulator check on demand
(``pytest -m benchmark tests/benchmarks/bench_neuroml_pylems.py -s``).

A short version of ``scripts/neuroml_pylems.py`` (the record docs/reference/neuroml.md shows): the Markin 2010
single joint exported, run 2 s in pyLEMS and in neurodsl's ``euler`` at the same 0.1 ms step.  The
bound is the measured value with room (0.62 mV at 2 s); the full 10 s table is in the docs.
"""

import pytest
from conftest import ROOT

pytestmark = pytest.mark.benchmark


def test_markin_single_joint_in_pylems():
    pytest.importorskip("lems")
    pytest.importorskip("pyneuroml")
    from neurodsl.interchange.neuroml.compare import compare_with_pylems

    r = compare_with_pylems(ROOT / "networks" / "markin2010_single_joint.yaml", duration_ms=2000.0, dt_ms=0.1)
    print(
        f"\nRMS of V, pyLEMS vs neurodsl euler, 2 s at 0.1 ms: max {r['rms_max_mV']:.3f} mV "
        f"({r['worst_population']}), median {r['rms_median_mV']:.3f}; "
        f"euler vs rk4 {r['rms_euler_vs_rk4_max_mV']:.3f}; "
        f"pyLEMS {r['wall_pylems_s']} s"
    )
    assert r["rms_max_mV"] < 1.0
