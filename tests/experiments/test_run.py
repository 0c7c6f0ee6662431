"""Running experiments: the pendulum reaches the cat at the aimed phase (and a miss fails the run),
every run is saved as it finishes so a killed experiment resumes without running a finished run
again, the results, report and figures are written, and the strip's footprints are checked."""

import json

import numpy as np
import pytest
from conftest import ROOT

from neurodsl.experiments import load_experiment, run_experiment
from neurodsl.experiments.runner import RUNS_FILE
from neurodsl.tune.executors import SerialExecutor

NET = ROOT / "networks" / "habu2019_cat.yaml"

PENDULUM = f"""neurodsl_experiment: 1
name: tiny_pendulum
paper: {{claim: "survives a 2.0 kg frontal impact", measure: largest, condition: mass, value: 2.0, unit: kg}}
network: {NET}
task: {{name: pendulum, options: {{side: front}}}}
duration: 4.5 s
transient: 1 s
conditions: {{mass: [0.5, 2.0]}}
repeat: {{seeds: [0], phases: 2, aim_after: 2.5 s}}
success: {{no_fall: true}}
"""


@pytest.fixture(scope="module")
def pendulum(tmp_path_factory):
    d = tmp_path_factory.mktemp("exp")
    spec = d / "p.yaml"
    spec.write_text(PENDULUM)
    return run_experiment(spec, d / "out", workers=1)


def test_the_bob_hits_the_head_at_the_aimed_phase(pendulum):
    from neurodsl.experiments.aim import fall_time_from_horizontal

    runs = {p.job.id: (p, r) for p, r in zip(pendulum.planned, pendulum.runs)}
    assert len(runs) == 4
    times = {}
    for jid, (p, r) in runs.items():
        assert r.hit is not None and r.hit["geom"] == "cat/head", (jid, r)
        t_aim = p.job.options["release_time"] + fall_time_from_horizontal(0.5)
        assert abs(r.hit["time_s"] - t_aim) < 0.05, (jid, r.hit["time_s"], t_aim)
        times[(p.condition["mass"], p.phase)] = r.hit["time_s"]
    # the same start and phase meet the cat at the same moment whatever the mass; phase 0.5 later
    assert times[(0.5, 0.0)] == pytest.approx(times[(2.0, 0.0)], abs=0.005)
    assert 0.15 < times[(0.5, 0.5)] - times[(0.5, 0.0)] < 0.45


def test_results_report_and_figures(pendulum):
    out = pendulum.out_dir
    doc = json.loads((out / "results.json").read_text())
    assert doc["n_runs"] == 4 and len(doc["table"]) == 2
    assert all(t["runs"] == 2 for t in doc["table"])
    pv = doc["paper_verdict"]
    assert pv["measure"] == "largest" and pv["paper"] == 2.0
    rep = (out / "report.md").read_text()
    assert "| — | mass = 2 |" in rep and "Paper: survives a 2.0 kg frontal impact" in rep
    assert (out / "results.csv").read_text().count("\n") == 5
    assert (out / "success.png").exists() and (
        out / "runs" / "spec" / "mass=0.5" / "s0" / "p0" / "traces.npz"
    ).exists()


def test_a_bob_aimed_away_misses_and_that_fails_the_run(tmp_path):
    from dataclasses import replace

    from neurodsl.experiments.runs import run_job

    ex = load_experiment(_write(tmp_path, PENDULUM))
    from neurodsl.experiments.plan import plan

    job = plan(ex)[0].job
    job = replace(
        job,
        options={"side": "front", "mass": 0.5, "at": [0.3, 1.0, 0.3], "release_time": 2.0},
        watch=(2.0, 3.0),
    )
    r = run_job(job)
    assert r.hit is None and not r.success and r.why == "the bob missed the cat"


def _write(d, text, name="e.yaml"):
    p = d / name
    p.write_text(text)
    return p


class _Killed(Exception):
    pass


class _DiesAfter(SerialExecutor):
    """Runs ``n`` jobs of the main batch, then dies like a killed process."""

    def __init__(self, n):
        self.n, self.calls = n, []

    def map(self, fn, args, on_done=None, on_error=None, on_result=None):
        out = []
        for i, a in enumerate(args):
            if fn.__name__ == "run_job" and len(self.calls) >= self.n:
                raise _Killed()
            out.append(fn(*a))
            if fn.__name__ == "run_job":
                self.calls.append(a[0].id)
            if on_result is not None:
                on_result(i, out[-1])
        return out


FLAT = f"""neurodsl_experiment: 1
name: tiny_flat
network: {NET}
task: {{name: flat}}
duration: 1.5 s
transient: 0.5 s
conditions: {{d: [1.8, 2.0]}}
repeat: {{seeds: [0, 1]}}
"""


def test_a_killed_experiment_resumes_losing_no_finished_run(tmp_path, monkeypatch):
    import neurodsl.tune.executors as ex_mod

    spec = _write(tmp_path, FLAT)
    full = run_experiment(spec, tmp_path / "full", workers=1, figures=False)
    dying = _DiesAfter(2)
    monkeypatch.setattr(ex_mod, "make_executor", lambda *a, **k: dying)
    with pytest.raises(_Killed):
        run_experiment(spec, tmp_path / "k", workers=1, figures=False)
    lines = (tmp_path / "k" / RUNS_FILE).read_text().splitlines()
    assert len(lines) == 2
    with open(tmp_path / "k" / RUNS_FILE, "a") as fh:  # a line cut short by the kill
        fh.write('{"id": "spec/d=2,s1')
    again = _DiesAfter(10)
    monkeypatch.setattr(ex_mod, "make_executor", lambda *a, **k: again)
    res = run_experiment(spec, tmp_path / "k", resume=True, figures=False)
    assert len(again.calls) == 2 and not set(again.calls) & {json.loads(ln)["id"] for ln in lines}
    a = {r.id: r.metrics for r in full.runs}
    b = {r.id: r.metrics for r in res.runs}
    assert a == b
    from neurodsl.core.errors import SpecError

    monkeypatch.setattr(ex_mod, "make_executor", lambda *a, **k: SerialExecutor())
    with pytest.raises(SpecError, match="--resume"):
        run_experiment(spec, tmp_path / "k", figures=False)


STRIP = f"""neurodsl_experiment: 1
name: tiny_strip
network: {NET}
task: {{name: lateral_step, options: {{side: left, start: 0.8, length: 10, height: 0.01, inner: INNER}}}}
duration: 5 s
transient: 1 s
repeat: {{seeds: [0]}}
"""


def test_a_strip_beside_the_left_feet_is_not_under_them(tmp_path):
    spec = _write(
        tmp_path, STRIP.replace("INNER", "0.2")
    )  # its inner edge 20 cm left: the feet at 9 cm miss it
    (r,) = run_experiment(spec, tmp_path / "o", workers=1, figures=False).runs
    assert r.course["on_strip"] is False and not r.success and "left the strip" in r.why


def _strip_run(left_z, right_z, n=400):
    """A synthetic run: every foot in stance half of the time, the left feet at ``left_z``."""
    from neurodsl.integrate.results import LoopResult

    t = np.arange(n) * 0.01
    names, cols = [], []
    for leg in ("LF", "RF", "LH", "RH"):
        load = np.where((t * 2) % 1 < 0.5, 20.0, 0.0)
        z = left_z if leg[0] == "L" else right_z
        names += [f"{leg}.foot.load", f"{leg}.foot.x", f"{leg}.foot.z"]
        cols += [load, 1.0 + t, np.full(n, z)]
    names += ["torso.x", "torso.y"]
    cols += [1.0 + t, np.zeros(n)]
    return LoopResult(t, [], np.zeros((n, 0)), names, np.column_stack(cols), {"body_mass_kg": 6.0})


def test_the_strip_check_counts_footprints():
    from neurodsl.experiments.protocols import on_strip as _on_strip

    opts = {"side": "left", "start": 0.5, "length": 10, "height": 0.01}
    r = 0.012  # the cat's foot radius (bodies/cat.yaml)
    ok = _on_strip(_strip_run(0.01 + r, r), opts)
    assert ok["on_strip"] and ok["on_strip_fraction"] == 1.0 and ok["off_strip_fraction"] == 1.0
    assert ok["time_over_strip_s"] == pytest.approx(3.74, abs=0.011)  # first to last stance sample
    off = _on_strip(_strip_run(r, r), opts)  # the left feet on the ground beside the strip
    assert not off["on_strip"] and off["on_strip_fraction"] == 0.0
    up = _on_strip(_strip_run(0.01 + r, 0.01 + r), opts)  # the right feet on it too
    assert not up["on_strip"] and up["off_strip_fraction"] == 0.0


def test_jobs_in_one_worker_do_not_inherit_each_others_values():
    """A worker shares its compiled network between jobs: a job of the spec's values that follows
    a job of other values must run with the spec's (this once made 'high Fp' runs low-Fp ones)."""
    from dataclasses import replace

    from neurodsl.experiments.runs import _loop

    ex = load_experiment(_write_tmp(FLAT))
    from neurodsl.experiments.plan import plan

    job = plan(ex)[0].job
    soft = _loop(replace(job, variables={"k_stiff": 0.5}))
    assert soft.cn.variables[0]["k_stiff"] == 0.5
    plain = _loop(replace(job, variables={}))
    assert plain.cn.variables[0]["k_stiff"] == 1.0 and plain.cn is soft.cn


def _write_tmp(text):
    import tempfile
    from pathlib import Path

    d = Path(tempfile.mkdtemp())
    return _write(d, text)
