"""The topology study (``neurodsl compare --study``): every topology runs the same experiment with
its own tuned values, the record counts what ran, a finished study resumes without running again,
bad study files are located, and docs/results/comparison.md's block is the committed study's."""

import csv
import json
import subprocess
import sys

import pytest
from conftest import ROOT

from neurodsl.compare.study import run_study, study_markdown, update_page
from neurodsl.compare.study_spec import load_study
from neurodsl.core.errors import SpecError

WALK = """neurodsl_experiment: 1
name: tiny_walk
network: {net}
task: {{name: flat}}
duration: 1.5 s
transient: 0.5 s
repeat: {{seeds: [0, 1]}}
success: {{no_fall: true}}
metrics: [speed_mps, period_s, duty_factor, gait, pf_order]
"""


def _tuning(d, values: dict, fitness: float):
    """A finished tuning record (what 'neurodsl tune' leaves: best.yaml, history.csv)."""
    d.mkdir(parents=True)
    lines = "\n".join(f"  {k}: {v}" for k, v in values.items())
    (d / "best.yaml").write_text(f"fitness: {fitness}\ngeneration: 1\nvariables:\n{lines}\n")
    (d / "history.csv").write_text(
        "generation,best,mean,best_so_far,evaluated,failed,wall_s\n"
        f"0,{fitness / 2},0,{fitness / 2},4,0,1\n1,{fitness},0,{fitness},4,0,1\n"
    )


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    d = tmp_path_factory.mktemp("study")
    (d / "walk.yaml").write_text(WALK.format(net=ROOT / "networks" / "habu2019_cat.yaml"))
    _tuning(d / "t_rybak", {"d": 2.0}, 3.0)
    (d / "study.yaml").write_text(f"""neurodsl_study: 1
name: tiny
topologies:
  habu: {{network: {ROOT / "networks" / "habu2019_cat.yaml"}}}
  rybak: {{network: {ROOT / "networks" / "rybak2006_cat.yaml"}, tuning: [t_rybak]}}
experiments: [walk.yaml]
""")
    doc = run_study(d / "study.yaml", d / "out", workers=1, figures=True)
    return d, doc


def test_every_topology_runs_the_experiment_with_its_values(study):
    d, doc = study
    habu, rybak = doc["topologies"]
    assert [t["name"] for t in doc["topologies"]] == ["habu", "rybak"]
    assert habu["experiments"]["tiny_walk"]["runs"] == 2 and rybak["experiments"]["tiny_walk"]["runs"] == 2
    assert rybak["values"] == {"d": 2.0} and habu["values"] == {}
    ran = json.loads((d / "out" / "experiments" / "rybak" / "tiny_walk" / "results.json").read_text())
    assert all(r["id"].startswith("tuned/") for r in ran["runs"])
    assert rybak["tuning"]["candidates"] == 8 and rybak["tuning"]["stages"][0]["best_fitness"] == 3.0
    assert habu["structure"]["neurons_per_leg"] == 12  # the paper's 12 neurons per leg
    assert habu["walk"]["runs"] == 2 and habu["walk"]["falls"] + habu["walk"]["successes"] <= 2
    assert habu["walk"]["successes"] == 2  # the shipped walk stands the first 1.5 s
    for f in ("study.json", "study.md", "study.csv", "study_fitness.png", "study_success.png"):
        assert (d / "out" / f).is_file(), f


def test_a_finished_study_resumes_without_running_again(study):
    d, doc = study
    log = d / "out" / "experiments" / "habu" / "tiny_walk" / "runs.jsonl"
    before = log.stat().st_mtime_ns
    again = run_study(d / "study.yaml", d / "out", workers=1, resume=True, figures=False)
    assert again["topologies"] == doc["topologies"]
    assert again["experiments_wall_s"] == doc["experiments_wall_s"] > 0
    assert log.stat().st_mtime_ns == before  # nothing ran again


def test_bad_study_files_are_located(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text(
        "neurodsl_study: 1\nname: x\ntopologies:\n  a: {network: nowhere.yaml}\nexperiments: [flta]\n"
    )
    with pytest.raises(SpecError) as e:
        load_study(p)
    text = str(e.value)
    assert f"{p}:4:16: topologies.a.network: no such network spec" in text
    assert (
        f"{p}:5:15: experiments[0]: 'flta' is neither a shipped experiment nor a file; did you mean 'flat'?"
        in text
    )
    r = subprocess.run([sys.executable, "-m", "neurodsl", "validate", str(p)], capture_output=True, text=True)
    assert r.returncode == 2 and "Traceback" not in r.stderr and "topologies.a.network" in r.stderr


def test_the_comparison_page_block_is_the_committed_study():
    rec = ROOT / "records" / "studies" / "topologies" / "study.json"
    page = (ROOT / "docs" / "results" / "comparison.md").read_text(encoding="utf-8")
    doc = json.loads(rec.read_text())
    assert update_page(page, doc) == page, (
        "regenerate: neurodsl compare --study-page records/studies/topologies "
        "--page docs/results/comparison.md"
    )
    assert study_markdown(doc, level=3) in page


def test_the_comparison_page_status_block_is_the_committed_status():
    from neurodsl.compare.study_status import BEGIN, status_markdown, update_status_block

    rec = ROOT / "records" / "studies" / "topologies" / "status.json"
    page = (ROOT / "docs" / "results" / "comparison.md").read_text(encoding="utf-8")
    assert BEGIN in page
    doc = json.loads(rec.read_text())
    assert update_status_block(page, doc) == page, (
        "regenerate: neurodsl compare --study studies/topologies.yaml --out records/studies/topologies "
        "--status, then neurodsl compare --study-page records/studies/topologies "
        "--page docs/results/comparison.md"
    )
    assert status_markdown(doc, level=3) in page and doc["status"] is True
    for t in doc["topologies"]:
        for stage in t["tuning"].get("stages", []):
            for p in stage["per_seed"]:  # progress as the committed tuning records say
                assert 0 <= p["generations"] == len(p["curve"]) <= p["planned_generations"]
                h = ROOT / p["dir"] / "history.csv"
                rows = list(csv.DictReader(h.open())) if h.is_file() else []
                assert len(rows) == p["generations"], h
                assert sum(int(r["evaluated"]) for r in rows) == p["candidates"], h
