"""Tuning runs on a cheap task (the Markin single-joint CPG towards a target period, batched
standalone simulation): improvement, checkpoints, resume after a kill, failures, outputs."""

import json
from pathlib import Path

import numpy as np
import pytest

from neurodsl.tune import (
    SerialExecutor,
    apply_to_spec,
    evaluate_chunk,
    job_from_problem,
    load_checkpoint,
    load_tune_spec,
    plot_tuning,
    resume_tuning,
    run_tuning,
)

ROOT = Path(__file__).resolve().parents[2]
MARKIN = ROOT / "networks" / "markin2010_single_joint.yaml"

SPEC = f"""network: {MARKIN}
parameters:
  d: spec
  w_rg_in: [0.1, 1.0]
optimizer: {{method: METHOD, population: 10, generations: 4, seed: 11}}
task: {{name: network, duration: 3 s}}
fitness:
  period: {{population: RG-F, target: 0.8 s, transient: 0.5 s}}
"""


def _spec(tmp_path, method="ga", name="t.yaml", extra=""):
    p = tmp_path / name
    p.write_text(SPEC.replace("METHOD", method) + extra)
    return p


@pytest.fixture(scope="module")
def full_run(tmp_path_factory):
    d = tmp_path_factory.mktemp("tune")
    return run_tuning(_spec(d), d / "full", workers=1, progress=False)


def test_tiny_tuning_run_improves_the_fitness(full_run):
    h = full_run.history
    # the start values (also individual 0 of generation 0) are the baseline
    x0_fit = evaluate_chunk(job_from_problem(load_tune_spec(_spec_path(full_run))), [[1.4, 0.41]])[0].fitness
    assert x0_fit < -0.3  # about 1.18 s against 0.8 s
    assert full_run.best_fitness > x0_fit + 0.2
    assert [r["best_so_far"] for r in h] == sorted(r["best_so_far"] for r in h)
    assert h[-1]["mean"] > h[0]["mean"]


def _spec_path(res) -> Path:
    ck = load_checkpoint(res.out_dir)
    return Path(ck["spec_file"])


def test_outputs_of_a_run(full_run):
    d = full_run.out_dir
    for f in ("checkpoint.npz", "history.json", "history.csv", "best.yaml", "tune.yaml", "fitness.png"):
        assert (d / f).exists(), f
    ck = load_checkpoint(d)
    assert ck["generation"] == 4 and ck["population"].shape == (10, 2) and ck["fitness"].shape == (10,)
    assert ck["names"] == ["d", "w_rg_in"] and "numpy" in ck["versions"] and "rng_state" in ck
    hist = json.loads((d / "history.json").read_text())
    assert [r["generation"] for r in hist] == [0, 1, 2, 3]
    assert (d / "history.csv").read_text().splitlines()[0].startswith("generation,best,mean")
    from neurodsl.core.yamlio import load_yaml

    best = load_yaml(d / "best.yaml").data
    assert best["variables"] == pytest.approx(full_run.best_variables)
    assert best["fitness"] == pytest.approx(full_run.best_fitness)
    assert plot_tuning(d) == [d / "fitness.png"]


def test_resume_after_k_generations_equals_the_uninterrupted_run(full_run, tmp_path):
    spec = _spec(tmp_path)
    part = run_tuning(spec, tmp_path / "part", workers=1, progress=False, generations=2)
    assert part.generations == 2
    res = resume_tuning(tmp_path / "part", generations=4, workers=1, progress=False)
    assert res.generations == 4
    np.testing.assert_array_equal(res.best_x, full_run.best_x)
    assert res.best_fitness == full_run.best_fitness
    a, b = load_checkpoint(tmp_path / "part"), load_checkpoint(full_run.out_dir)
    np.testing.assert_array_equal(a["population"], b["population"])
    np.testing.assert_array_equal(a["fitness"], b["fitness"])
    assert [r["best"] for r in res.history] == [r["best"] for r in full_run.history]


class _Killed(Exception):
    pass


class _DyingExecutor(SerialExecutor):
    """Dies (like a killed process) in the middle of generation ``at``."""

    def __init__(self, at):
        self.calls, self.at = 0, at

    def map(self, fn, args, on_done=None, on_error=None):
        if self.calls == self.at:
            fn(*args[0])  # some work of the generation is done, then the process dies
            raise _Killed()
        self.calls += 1
        return super().map(fn, args, on_done, on_error)


def test_kill_during_a_generation_loses_nothing_finished(full_run, tmp_path):
    spec = _spec(tmp_path)
    with pytest.raises(_Killed):
        run_tuning(spec, tmp_path / "k", executor=_DyingExecutor(at=2), progress=False)
    ck = load_checkpoint(tmp_path / "k")
    assert ck["generation"] == 2 and len(ck["history"]) == 2  # generations 0 and 1 are safe
    assert not list((tmp_path / "k").glob("*.tmp*"))  # no half-written file left behind
    res = resume_tuning(tmp_path / "k", workers=1, progress=False)
    np.testing.assert_array_equal(res.best_x, full_run.best_x)
    assert [r["mean"] for r in res.history] == [r["mean"] for r in full_run.history]
    # a second run into the same directory is refused
    from neurodsl.core.errors import SpecError

    with pytest.raises(SpecError, match="--resume"):
        run_tuning(spec, tmp_path / "k", workers=1, progress=False)


def test_cmaes_behind_the_same_interface_resumes_identically(tmp_path):
    spec = _spec(tmp_path, "cmaes")
    full = run_tuning(spec, tmp_path / "f", workers=1, progress=False, generations=3, plot=False)
    run_tuning(spec, tmp_path / "p", workers=1, progress=False, generations=1, plot=False)
    res = resume_tuning(tmp_path / "p", generations=3, workers=1, progress=False, plot=False)
    np.testing.assert_array_equal(res.best_x, full.best_x)
    assert [r["mean"] for r in res.history] == [r["mean"] for r in full.history]


def test_failed_evaluations_get_the_worst_fitness_and_are_logged(tmp_path):
    # d up to 1e300: part of the initial population blows up
    p = tmp_path / "bad.yaml"
    p.write_text(
        SPEC.replace("METHOD", "ga")
        .replace("  d: spec", "  d: [0.5, 1.0e300]")
        .replace("generations: 4", "generations: 2")
    )
    job = job_from_problem(load_tune_spec(p))
    out = evaluate_chunk(job, [[1e300, 0.4], [1.4, 0.41]])
    assert np.isnan(out[0].fitness) and out[0].error
    assert np.isfinite(out[1].fitness) and out[1].error is None
    res = run_tuning(p, tmp_path / "r", workers=1, progress=False, plot=False)
    assert res.generations == 2
    lines = [json.loads(s) for s in (tmp_path / "r" / "failures.jsonl").read_text().splitlines()]
    assert lines and all(set(x) == {"generation", "index", "parameters", "error"} for x in lines)
    assert sum(r["failed"] for r in res.history) == len(lines)
    assert np.isfinite(res.best_fitness)


def test_apply_best_values_to_a_copy_of_the_spec(full_run, tmp_path):
    import neurodsl as nd

    out = apply_to_spec(MARKIN, full_run.out_dir, tmp_path / "sub" / "tuned.yaml")
    net = nd.load_network(out)
    vals = net.variable_values()
    assert vals["d"] == pytest.approx(full_run.best_variables["d"])
    assert vals["w_rg_in"] == pytest.approx(full_run.best_variables["w_rg_in"])
    text = out.read_text()
    assert "Markin et al. 2010 single-joint" in text  # comments kept
    assert "min: 0.5" in text  # the variable's other fields kept
    # relative paths are rewritten for the new place (the habu spec names its body)
    hab = apply_to_spec(ROOT / "networks" / "habu2019_cat.yaml", {"d": 2.2}, tmp_path / "x" / "h.yaml")
    net = nd.load_network(hab)
    assert net.variable_values()["d"] == 2.2 and Path(net.body_spec).resolve() == (
        ROOT / "bodies" / "cat.yaml"
    )


def test_cli_tune_and_resume(tmp_path):
    import typer
    from typer.testing import CliRunner

    from neurodsl.cli.tune import register

    app = typer.Typer()
    register(app)

    @app.command("noop")
    def noop():  # a second command so that 'tune' stays a sub-command
        pass

    spec = _spec(tmp_path)
    r = CliRunner().invoke(app, ["tune", str(spec), "--dry-run"])
    assert r.exit_code == 0, r.output
    assert "2 parameters" in r.output and "w_rg_in" in r.output and "fitness: period" in r.output
    assert not (tmp_path / "c").exists()
    r = CliRunner().invoke(
        app, ["tune", str(spec), "--out", str(tmp_path / "c"), "--workers", "1", "--generations", "2"]
    )
    assert r.exit_code == 0, r.output
    assert "2 generations; best fitness" in r.output
    r = CliRunner().invoke(
        app, ["tune", "--resume", str(tmp_path / "c"), "--generations", "3", "--workers", "1"]
    )
    assert r.exit_code == 0, r.output
    assert load_checkpoint(tmp_path / "c")["generation"] == 3
    r = CliRunner().invoke(app, ["tune", "--apply", str(tmp_path / "c"), "--to", str(tmp_path / "m.yaml")])
    assert r.exit_code == 0, r.output
    assert (tmp_path / "m.yaml").exists()


@pytest.mark.slow
def test_sigkill_of_a_real_run_then_resume(full_run, tmp_path):
    """A tuning process killed with SIGKILL at a random moment; --resume gives the uninterrupted result."""
    import os
    import signal
    import subprocess
    import sys
    import time

    spec = _spec(tmp_path)
    out = tmp_path / "killed"
    code = (
        f"from neurodsl.tune import run_tuning\n"
        f"if __name__ == '__main__':\n"
        f"    run_tuning({str(spec)!r}, {str(out)!r}, workers=1, progress=False, plot=False)\n"
    )
    proc = subprocess.Popen([sys.executable, "-c", code], env=dict(os.environ))
    t0 = time.time()
    while time.time() - t0 < 60:
        try:
            if load_checkpoint(out)["generation"] >= 2:
                break
        except Exception:
            pass
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert proc.returncode == -signal.SIGKILL  # it was killed, not finished
    done = load_checkpoint(out)["generation"]
    assert 2 <= done < 4  # finished generations survived the kill
    res = resume_tuning(out, workers=1, progress=False, plot=False)
    np.testing.assert_array_equal(res.best_x, full_run.best_x)
    assert [r["mean"] for r in res.history] == [r["mean"] for r in full_run.history]


def test_failure_log_of_an_interrupted_generation_is_not_duplicated(tmp_path, monkeypatch):
    import neurodsl.tune.run as run_mod

    p = tmp_path / "bad.yaml"
    p.write_text(
        SPEC.replace("METHOD", "ga")
        .replace("  d: spec", "  d: [0.5, 1.0e300]")
        .replace("generations: 4", "generations: 3")
    )
    ref = run_tuning(p, tmp_path / "ref", workers=1, progress=False, plot=False)
    ref_lines = (tmp_path / "ref" / "failures.jsonl").read_text().splitlines()
    real = run_mod._checkpoint
    calls = []

    def dying(*a, **k):  # killed after logging generation 1's failures, before its checkpoint
        calls.append(1)
        if len(calls) == 2:
            raise _Killed()
        return real(*a, **k)

    monkeypatch.setattr(run_mod, "_checkpoint", dying)
    with pytest.raises(_Killed):
        run_tuning(p, tmp_path / "k", workers=1, progress=False, plot=False)
    monkeypatch.setattr(run_mod, "_checkpoint", real)
    res = resume_tuning(tmp_path / "k", workers=1, progress=False, plot=False)
    assert (tmp_path / "k" / "failures.jsonl").read_text().splitlines() == ref_lines
    np.testing.assert_array_equal(res.best_x, ref.best_x)


def test_a_run_where_every_candidate_fails_says_so_and_writes_no_best(tmp_path):
    from neurodsl.cli import main

    p = tmp_path / "allbad.yaml"
    p.write_text(
        SPEC.replace("METHOD", "ga")
        .replace("  d: spec", "  d: {bounds: [1.0e300, 1.0e301], init: 1.0e300}")
        .replace("  w_rg_in: [0.1, 1.0]\n", "")
        .replace("generations: 4", "generations: 1")
    )
    with pytest.raises(SystemExit) as e:
        main(["tune", str(p), "--out", str(tmp_path / "o"), "--workers", "1", "--no-progress"])
    assert e.value.code == 3
    assert not (tmp_path / "o" / "best.yaml").exists()
    assert (tmp_path / "o" / "failures.jsonl").read_text().count("\n") == 10


@pytest.mark.parametrize(
    "args, match",
    [
        (["--generations", "-1"], "--generations: must be 1 to 100,000"),
        (["--workers", "0"], "--workers: must be 1 to 1,024"),
    ],
)
def test_tune_refuses_nonsense_counts(tmp_path, capsys, args, match):
    from neurodsl.cli import main

    with pytest.raises(SystemExit) as e:
        main(["tune", str(_spec(tmp_path)), "--out", str(tmp_path / "o")] + args)
    assert e.value.code == 2 and match in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_apply_a_committed_record_from_another_folder(tmp_path, monkeypatch):
    """``tune --apply`` of a finished run's record (no checkpoint kept) finds its network by the
    record path in best.yaml, from any folder; the copy loads with the record's values."""
    from conftest import ROOT

    from neurodsl.cli import main
    from neurodsl.lang.resolve import load_network
    from neurodsl.lang.varfile import load_variables

    rec = ROOT / "records" / "tunes" / "compare" / "habu2019"
    monkeypatch.chdir(tmp_path)
    main(["tune", "--apply", str(rec), "--to", "elsewhere/copy.yaml"])  # returns on success
    got = load_network(tmp_path / "elsewhere" / "copy.yaml").variable_values()
    assert {k: got[k] for k in load_variables(rec)} == load_variables(rec)


def test_apply_rewrites_include_entries_of_both_forms(tmp_path):
    from conftest import ROOT

    from neurodsl.lang.resolve import load_network
    from neurodsl.tune.run import apply_to_spec

    (tmp_path / "a").mkdir()
    spec = tmp_path / "a" / "mine.yaml"
    spec.write_text(f"""neurodsl: 1
name: mine
include:
  - {{file: {ROOT.as_posix()}/networks/habu2019_cat.yaml, without: [interlimb/alpha_beta.yaml]}}
  - ../b/coupling.yaml
variables:
  my_w: 0.2
""")
    (tmp_path / "b").mkdir()
    (tmp_path / "b" / "coupling.yaml").write_text(
        (ROOT / "networks" / "interlimb" / "alpha_beta.yaml").read_text()
    )
    out = apply_to_spec(spec, {"my_w": 0.7}, tmp_path / "c" / "d" / "copy.yaml")
    assert (
        "../../b/coupling.yaml" in out.read_text()
        and "without: [interlimb/alpha_beta.yaml]" in out.read_text()
    )
    assert load_network(out).variable_values()["my_w"] == 0.7


def test_apply_a_value_of_an_included_file_is_a_clear_error(tmp_path):
    from conftest import ROOT

    from neurodsl.core.errors import SpecError
    from neurodsl.tune.run import apply_to_spec

    with pytest.raises(SpecError, match="cannot be overridden in a copy"):
        apply_to_spec(ROOT / "networks" / "habu2019_danner_cat.yaml", {"cin_to_rg": 0.5}, tmp_path / "x.yaml")


def test_a_checkpoint_resumes_from_another_checkout(tmp_path):
    """A live run committed in one checkout resumes in another: the spec's folder is found again
    relative to the run directory when the recorded absolute one is gone."""
    import shutil

    from conftest import ROOT

    from neurodsl.tune.run import resume_tuning, run_tuning

    a = tmp_path / "a"
    (a / "tunes").mkdir(parents=True)
    (a / "networks").mkdir()
    shutil.copy(ROOT / "networks" / "markin2010_single_joint.yaml", a / "networks")
    spec = (ROOT / "tunes" / "markin_period.yaml").read_text()
    (a / "tunes" / "t.yaml").write_text(spec)
    run_tuning(a / "tunes" / "t.yaml", a / "runs" / "t", workers=1, generations=1, plot=False, progress=False)
    b = tmp_path / "b"
    shutil.move(a, b)  # the checkout moved (another machine, another path)
    res = resume_tuning(b / "runs" / "t", generations=2, workers=1, plot=False, progress=False)
    assert res.generations == 2
