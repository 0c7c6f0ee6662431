"""``neurodsl sweep`` for gait work (carried state, transient, dt, method, set, traces per value,
frequency, lags, gait) and ``summary``'s burst threshold, end to end; bad options exit 2."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest
from conftest import MARKIN, ROOT

DANNER = ROOT / "networks" / "danner2017_quadruped.yaml"


def run(*args):
    return subprocess.run([sys.executable, "-m", "neurodsl", *map(str, args)], capture_output=True, text=True)


def test_carried_sweep_up_then_down_keeps_every_value(tmp_path):
    r = run(
        "sweep",
        MARKIN,
        "--variable",
        "d",
        "--values",
        "1.3,1.7,1.5",
        "--duration",
        "6",
        "--transient",
        "3",
        "--carry-state",
        "both",
        "--dt",
        "0.5",
        "--method",
        "rk4",
        "--set",
        "w_in_rg=2.2",
        "--rhythm",
        "RG-F",
        "--rhythm",
        "RG-E",
        "--json",
        "--out",
        tmp_path / "sw",
    )
    assert r.returncode == 0, r.stderr
    rows = json.loads(r.stdout)
    assert [(x["direction"], x["d"]) for x in rows] == [
        ("up", 1.3),
        ("up", 1.5),
        ("up", 1.7),
        ("down", 1.7),
        ("down", 1.5),
        ("down", 1.3),
    ]
    for x in rows:
        assert x["reference"] == "RG-F" and x["lags"]["RG-E"] == pytest.approx(0.5, abs=0.05)
        assert x["frequency_hz"] == pytest.approx(1000.0 / x["period_ms"])
        assert "gait" not in x  # one limb: no gait
    assert rows[0]["period_ms"] > rows[2]["period_ms"]
    doc = json.loads((tmp_path / "sw" / "sweep.json").read_text())
    assert doc["carry_state"] == "both" and doc["transient_s"] == 3.0 and doc["set"] == {"w_in_rg": 2.2}
    runs = sorted(p.name for p in (tmp_path / "sw" / "values").iterdir())
    assert runs[0] == "000-up-d=1.3" and runs[-1] == "005-down-d=1.3" and len(runs) == 6
    meta = json.loads((tmp_path / "sw" / "values" / runs[3] / "run.json").read_text())
    assert meta["dt_ms"] == 0.5 and meta["sweep_direction"] == "down" and meta["variables"]["w_in_rg"] == 2.2
    assert (tmp_path / "sw" / "values" / runs[3] / "state.yaml").exists() and (
        tmp_path / "sw" / "sweep.png"
    ).exists()
    # each value's traces are an ordinary run directory
    s = json.loads(
        run("summary", tmp_path / "sw" / "values" / runs[1], "--json", "--reference", "RG-F").stdout
    )
    assert s["period_ms"] == pytest.approx(rows[1]["period_ms"], rel=0.05)


def test_a_carried_value_starts_where_the_previous_ended(tmp_path):
    """Down from 1.7 the run at 1.5 starts from 1.7's end state, not from the spec's start."""
    import neurodsl as nd
    from neurodsl.integrate.sweep import run_sweep

    cn = nd.compile_network(nd.load_network(MARKIN))
    pts = run_sweep(cn, "d", [1.5, 1.7], 2000.0, carry="down")
    assert [(p.direction, p.value) for p in pts] == [("down", 1.7), ("down", 1.5)]
    np.testing.assert_array_equal(
        pts[1].result.outputs[0],
        cn.outputs(pts[0].result.final_state[0])[[cn.index[n] for n in pts[1].result.names]],
    )
    fresh = run_sweep(cn, "d", [1.5], 2000.0)[0].result
    assert abs(fresh.outputs[0] - pts[1].result.outputs[0]).max() > 1e-3


def test_no_traces_keeps_only_the_table(tmp_path):
    r = run(
        "sweep",
        MARKIN,
        "--variable",
        "d",
        "--values",
        "1.4:1.6:2",
        "--duration",
        "4",
        "--no-traces",
        "--out",
        tmp_path / "sw",
        "--threshold",
        "0.2",
    )
    assert r.returncode == 0, r.stderr
    assert not (tmp_path / "sw" / "values").exists() and (tmp_path / "sw" / "sweep.json").exists()
    assert "d=1.4" in r.stdout and " Hz" in r.stdout


def test_a_four_limb_sweep_reports_the_gait(tmp_path):
    r = run(
        "sweep",
        DANNER,
        "--variable",
        "alpha",
        "--values",
        "0.3",
        "--duration",
        "6",
        "--transient",
        "3",
        "--threshold",
        "0.1",
        "--json",
    )
    assert r.returncode == 0, r.stderr
    (row,) = json.loads(r.stdout)
    assert row["gait"] == "trot" and row["reference"] == "LH.RG-F"
    assert set(row["lags"]) == {"RH.RG-F", "LF.RG-F", "RF.RG-F"} and row["lags"]["RH.RG-F"] == pytest.approx(
        0.5, abs=0.05
    )
    assert 4.0 < row["frequency_hz"] < 5.5


@pytest.mark.parametrize(
    "args, message",
    [
        (("--carry-state", "upp"), "--carry-state: 'upp' is not one of up, down, both; did you mean 'up'?"),
        (("--transient", "5", "--duration", "5"), "--transient: 5 s is not shorter than --duration 5 s"),
        (("--threshold", "150%"), "--threshold: a burst threshold is a percentage of the range"),
        (("--rhythm", "RG-X"), "--rhythm/--reference: no population 'RG-X'; did you mean 'RG-F'?"),
        (("--set", "d=1.0"), "--set/--variables: 'd' is the swept variable"),
        (("--set", "dd=1.0"), "unknown variable 'dd'"),
        (("--method", "rk5"), "--method: unknown method 'rk5'"),
        (("--dt", "0"), "--dt: must be > 0 ms"),
        (("--min-amplitude", "-1"), "--min-amplitude: must be a finite number ≥ 0"),
        (("--neural-noise", "-1"), "--neural-noise: must be a finite number 0 to 100 mV"),
        (("--values", "1:2:0"), "--values: '1:2:0' asks for 0 values"),
    ],
)
def test_bad_sweep_options_exit_2_and_say_which(args, message):
    base = ["sweep", MARKIN, "--variable", "d", "--values", "1.4", "--duration", "3"]
    r = run(*base, *args)
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
    assert message in r.stderr, r.stderr


def test_summary_threshold_relative_or_absolute(tmp_path):
    out = tmp_path / "run"
    assert run("simulate", MARKIN, "--duration", "6", "--out", out).returncode == 0
    rel = json.loads(run("summary", out, "--json", "--reference", "RG-F").stdout)
    ab = json.loads(run("summary", out, "--json", "--reference", "RG-F", "--threshold", "0.05").stdout)
    assert rel["threshold"] == "50% of the range" and ab["threshold"] == "output > 0.05"
    assert ab["populations"]["RG-F"]["burst_duration_ms"] > rel["populations"]["RG-F"]["burst_duration_ms"]
    assert ab["period_ms"] == pytest.approx(rel["period_ms"], rel=0.02)
    r = run("summary", out, "--threshold", "half")
    assert r.returncode == 2 and "--threshold: a burst threshold is a percentage" in r.stderr


def test_info_has_a_pf_column_only_for_a_network_with_a_pf_part():
    def info(spec):
        return subprocess.run(
            [sys.executable, "-m", "neurodsl", "info", spec],
            capture_output=True,
            text=True,
            env={**os.environ, "COLUMNS": "200"},
        ).stdout

    assert "PF-part" not in info(DANNER) and "free" in info(DANNER)  # the headers, on two lines
    assert "PF-part" in info(ROOT / "networks" / "markin2010_single_joint.yaml")  # PF-F, PF-E
    assert "PF-part" in info(ROOT / "networks" / "habu2019_cat.yaml")


def test_gait_transitions_and_stretches_of_a_sweep():
    from neurodsl.analysis.sweep import gait_stretches, gait_transitions

    rows = [
        {"direction": d, "a": a, "gait": g, "frequency_hz": f}
        for d, a, g, f in [
            ("up", 0.1, "trot", 4.0),
            ("up", 0.2, "trot", 5.0),
            ("up", 0.3, "gallop", 6.0),
            ("down", 0.3, "gallop", 6.1),
            ("down", 0.2, "gallop", 5.1),
            ("down", 0.1, "trot", 4.0),
        ]
    ]
    assert gait_transitions(rows, "a") == [
        {"direction": "up", "from": "trot", "to": "gallop", "between": [0.2, 0.3]},
        {"direction": "down", "from": "gallop", "to": "trot", "between": [0.2, 0.1]},
    ]
    st = gait_stretches(rows, "a")
    assert [(s["direction"], s["gait"], s["from"], s["to"], s["values"]) for s in st] == [
        ("up", "trot", 0.1, 0.2, 2),
        ("up", "gallop", 0.3, 0.3, 1),
        ("down", "gallop", 0.3, 0.2, 2),
        ("down", "trot", 0.1, 0.1, 1),
    ]
    assert st[0]["hz"] == [4.0, 5.0]
