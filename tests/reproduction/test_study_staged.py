"""The staged study at toy scale: every topology's stages run in order from the previous stage's
best, once per seed; the record has per seed and stage the candidates, curves and best fitness with
their spread, the motor-pattern fit per muscle and the first unsupported walk; the figures are
drawn; and a finished study resumes without running anything again."""

import json
import os
from pathlib import Path

import pytest
from conftest import ROOT

from neurodsl.compare.study import run_study
from neurodsl.compare.study_tuning import stage_dir

NET = (ROOT / "networks" / "habu2019_cat.yaml").as_posix()
START = (ROOT / "tunes" / "compare" / "start_shared.yaml").as_posix()
EMG = (ROOT / "tunes" / "targets" / "cat_emg_walk.yaml").as_posix()
MOTOR = """neurodsl_tune: 1
network: {net}
initial: {{values: {start}}}
parameters: {{"pf_*": spec, d: [1.6, 2.6]}}
optimizer: {{method: cmaes, population: 4, generations: {g}, seed: 9, sigma0: 0.1}}
task:
  name: motor_pattern
  duration: 2 s
  options: {{replay: {{network: {net}, task: flat, duration: 2.5 s}}, target: {target}, transient: 0.5 s}}
evaluation: {{seeds: [0]}}
"""
GROUND = """neurodsl_tune: 1
network: {net}
initial: {{values: {start}}}
parameters: {{"pf_*": spec, d: [1.6, 2.6], "ks_*": spec}}
optimizer: {{method: cmaes, population: 4, generations: {g}, seed: 9, sigma0: 0.05}}
task: {{name: flat, duration: 0.8 s, record_every: 10{extra}}}
evaluation: {{seeds: [0]}}
fitness: {{locomotion_time: {{weight: 1}}, distance: {{weight: 3}}}}
"""
WALK = """neurodsl_experiment: 1
name: tiny_walk
network: {net}
task: {{name: flat}}
duration: 1.0 s
transient: 0.3 s
repeat: {{seeds: [0]}}
success: {{no_fall: true}}
metrics: [speed_mps]
"""


@pytest.fixture(scope="module")
def staged(tmp_path_factory):
    d = tmp_path_factory.mktemp("staged")
    f = dict(net=NET, start=START)
    (d / "t.motor.yaml").write_text(MOTOR.format(g=2, target="replay", **f))
    (d / "t.motor_emg.yaml").write_text(MOTOR.format(g=1, target=EMG, **f))
    (d / "t.supported.yaml").write_text(
        GROUND.format(g=2, extra=", support_schedule: [[0, 0.5], [1, 0.0]]", **f)
    )
    (d / "t.free.yaml").write_text(GROUND.format(g=1, extra="", **f))
    (d / "walk.yaml").write_text(WALK.format(net=NET))
    (d / "study.yaml").write_text(f"""neurodsl_study: 1
name: toy
seeds: [1, 2]
topologies:
  habu:
    network: {NET}
    stages: [t.motor.yaml, t.supported.yaml, t.free.yaml]
    side_stages: [t.motor_emg.yaml]
  shipped: {{network: {NET}}}
experiments: [walk.yaml]
""")
    doc = run_study(d / "study.yaml", d / "out", workers=1, figures=True)
    return d, doc


def test_every_stage_runs_per_seed_from_the_previous_best(staged):
    d, doc = staged
    for seed in (1, 2):
        for stage in ("motor", "supported", "free", "motor_emg"):
            assert (stage_dir(d / "out", "habu", seed, d / f"t.{stage}.yaml") / "best.yaml").is_file()
        sup = stage_dir(d / "out", "habu", seed, d / "t.supported.yaml") / "tune.yaml"
        motor_best = stage_dir(d / "out", "habu", seed, d / "t.motor.yaml") / "best.yaml"
        text = sup.read_text()
        rel = Path(os.path.relpath(motor_best.resolve(), d.resolve())).as_posix()
        assert f"optimizer.seed {seed}" in text and f"initial.values {rel}" in text  # chained, seeded
        assert str(d.resolve()) not in text  # the record names its start relative to the spec
    emg = (stage_dir(d / "out", "habu", 1, d / "t.motor_emg.yaml") / "tune.yaml").read_text()
    assert "initial.values" not in emg.splitlines()[0]  # a side stage starts from its own start


def test_the_record_has_stages_seeds_spread_motor_fit_and_first_walk(staged):
    d, doc = staged
    habu, shipped = doc["topologies"]
    tu = habu["tuning"]
    assert doc["seeds"] == [1, 2] and tu["seeds"] == [1, 2]
    assert [s["name"] for s in tu["stages"]] == ["motor", "supported", "free"]
    assert [s["name"] for s in tu["side_stages"]] == ["motor_emg"]
    motor, sup, free = tu["stages"]
    assert motor["candidates"] == 8 and sup["candidates"] >= 8 and free["candidates"] == 4
    for st in tu["stages"]:
        b = st["best_fitness"]
        assert b["min"] <= b["mean"] <= b["max"] and len(st["per_seed"]) == 2
    assert (
        motor["per_seed"][0]["curve"][-1][0] == 8 and sup["per_seed"][0]["curve"][0][0] > 8
    )  # one count, all stages
    m = motor["motor"]
    assert 0 < m["fit"]["max"] <= 1 and len(m["per_muscle"]) == 24
    assert set(m["cannot_produce"]) <= set(m["per_muscle"])
    assert tu["side_stages"][0]["motor"]["target"] == "cat_emg_walk"
    assert set(tu["first_walk_candidates"]) == {"1", "2"}
    assert tu["best_seed"] in (1, 2) and habu["values"]
    assert shipped["tuning"]["stages"] == [] and shipped["values"] == {}
    assert "Tuning on equal terms" in (d / "out" / "study.md").read_text()
    for f in ("study_fitness.png", "study_motor_habu.png"):
        assert (d / "out" / f).is_file(), f


def test_a_finished_staged_study_resumes_without_running_again(staged):
    d, doc = staged
    marks = {p: p.stat().st_mtime_ns for p in (d / "out" / "tunes").rglob("history.csv")}
    again = run_study(d / "study.yaml", d / "out", workers=1, resume=True, figures=False)
    assert {p: p.stat().st_mtime_ns for p in marks} == marks
    assert json.dumps(again["topologies"], sort_keys=True) == json.dumps(doc["topologies"], sort_keys=True)


def test_the_status_of_a_running_study_says_how_far_each_stage_got_and_runs_nothing(staged, tmp_path):
    import shutil

    from neurodsl.compare.study_status import study_status

    d, _ = staged
    out = tmp_path / "out"
    shutil.copytree(d / "out" / "tunes", out / "tunes")
    free2 = stage_dir(out, "habu", 2, d / "t.free.yaml")
    shutil.rmtree(free2)  # seed 2's last stage not started yet, and no walk of seed 2 so far
    for stage in ("t.motor.yaml", "t.supported.yaml"):
        h = stage_dir(out, "habu", 2, d / stage) / "history.csv"
        rows = h.read_text().splitlines()
        col = rows[0].split(",").index("walking") if "walking" in rows[0] else None
        if col is not None:
            rows[1:] = [
                ",".join("0" if i == col else v for i, v in enumerate(r.split(","))) for r in rows[1:]
            ]
            h.write_text("\n".join(rows) + "\n")
    before = sorted(p.relative_to(out) for p in out.rglob("*"))
    doc = study_status(d / "study.yaml", out, figures=False)
    after = sorted(p.relative_to(out) for p in out.rglob("*"))
    assert [p for p in after if p.parts[0] == "tunes"] == [p for p in before if p.parts[0] == "tunes"]
    assert not (out / "study.json").exists() and doc["status"] and doc["experiments"] == []
    free = doc["topologies"][0]["tuning"]["stages"][2]
    assert free["finished_seeds"] == 1 and [p["generations"] for p in free["per_seed"]] == [1, 0]
    md, label = (out / "status.md").read_text(), doc["topologies"][0]["label"]
    assert f"| {label} | free | 1/2 seeds done; seed 2: not started |" in md
    assert f"| {label} | motor | 2/2 seeds done |" in md
    walk_row = next(
        line
        for line in md.splitlines()
        if line.startswith(f"| {label} |") and "seed" not in line and line.count("|") == 4
    )
    assert walk_row.split("|")[3].strip() == "not yet"  # seed 2 has not walked, and may yet
    from typer.testing import CliRunner

    from neurodsl.cli import app

    r = CliRunner().invoke(
        app, ["compare", "--study", str(d / "study.yaml"), "--out", str(out), "--status", "--no-figures"]
    )
    assert r.exit_code == 0, r.output
    assert "1/2 seeds done; seed 2: not started" in r.output and "wrote" in r.output
