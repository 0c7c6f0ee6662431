"""A committed result reproduces under the lock, and a record of other physics says so (issue 20,
deliverable 1): ``experiment run``, ``compare --study`` (and ``--study-page``), ``tune --resume`` and
the docs generators warn (``warning: ...``, not an error) when the installed mujoco / dm-control
differ from the versions a record names; the cheapest committed experiment re-runs bit for bit
with the README's command (``experiment run NAME --out records/experiments/NAME --force``)."""

import json
import shutil

import pytest
from conftest import ROOT

from neurodsl.cli import main
from neurodsl.integrate.results import PHYSICS, other_physics, package_versions

RECORD = ROOT / "records" / "experiments" / "speed_ramp"
STUDY = ROOT / "records" / "studies" / "topologies"


def _older(doc: dict) -> dict:
    """``doc`` as if made with other physics."""
    return {**doc, "versions": {**doc["versions"], "mujoco": "3.0.0", "dm-control": "1.0.0"}}


def test_other_physics_names_what_differs():
    now = package_versions()
    assert other_physics(now, "a record") is None
    assert other_physics({"numpy": "0.1"}, "a record") is None  # only the physics is held against it
    why = other_physics({**now, "mujoco": "3.0.0"}, "results.json")
    assert "results.json was made with mujoco 3.0.0" in why and f"installed: mujoco {now['mujoco']}" in why
    assert "dm-control" not in why and set(PHYSICS) == {"mujoco", "dm-control"}


def test_the_docs_generators_warn_about_a_record_of_other_physics(tmp_path, capsys):
    rec = tmp_path / "speed_ramp"
    shutil.copytree(RECORD, rec)
    doc = json.loads((rec / "results.json").read_text())
    (rec / "results.json").write_text(json.dumps(_older(doc)))
    main(["experiment", "docs", str(rec), "-o", str(tmp_path / "page.md")])
    err = capsys.readouterr().err
    assert "warning: " in err and "was made with mujoco 3.0.0, dm-control 1.0.0" in err, err
    study = tmp_path / "study"
    study.mkdir()
    (study / "study.json").write_text(json.dumps(_older(json.loads((STUDY / "study.json").read_text()))))
    from neurodsl.compare.study import BEGIN, END

    page = tmp_path / "comparison.md"  # a page with the study's block only
    page.write_text(f"# a page\n\n{BEGIN}\n{END}\n")
    main(["compare", "--study-page", str(study), "--page", str(page)])
    err = capsys.readouterr().err
    assert f"warning: {study / 'study.json'} was made with mujoco 3.0.0" in err, err


def test_a_committed_record_of_the_installed_physics_gives_no_warning(tmp_path, capsys):
    main(["experiment", "docs", str(RECORD), "-o", str(tmp_path / "page.md")])
    doc = json.loads((RECORD / "results.json").read_text())
    if other_physics(doc["versions"], "x") is None:
        assert "warning" not in capsys.readouterr().err


def test_the_committed_speed_ramp_reruns_bit_for_bit(tmp_path, capsys):
    """The README's command over a copy of the committed record: it warns only if the physics
    differs (then the numbers need not agree: skipped), and gives every run's numbers bit for bit."""
    committed = json.loads((RECORD / "results.json").read_text())
    why = other_physics(committed["versions"], str(RECORD / "results.json"))
    out = tmp_path / "speed_ramp"
    shutil.copytree(RECORD, out)
    main(["experiment", "run", "speed_ramp", "--out", str(out), "--force", "--workers", "1", "--no-progress"])
    err = capsys.readouterr().err
    if why is not None:
        assert "warning: " in err and "was made with" in err
        pytest.skip(f"not under the lock: {why}")
    assert "warning" not in err, err
    again = json.loads((out / "results.json").read_text())

    def numbers(doc):  # the computing time aside, and the run status the record predates
        return [{k: v for k, v in r.items() if k not in ("wall_s", "status")} for r in doc["runs"]]

    assert numbers(again) == numbers(committed)
    assert again["table"] == committed["table"] and again["paper_verdict"]["ours"] == "2/3"


def test_experiment_run_warns_over_a_record_of_other_physics(tmp_path, capsys):
    """Continued (--resume) or replaced (--force): the record there was made with other physics."""
    spec = tmp_path / "ramp.yaml"
    text = (ROOT / "protocols" / "speed_ramp.yaml").read_text()
    spec.write_text(
        text.replace("../networks/", f"{ROOT / 'networks'}/")
        .replace("duration: 25 s", "duration: 3 s\ntransient: 1 s")
        .replace("seeds: [0, 1, 2]", "seeds: [0]")
        .replace("start: 4 s", "start: 1 s")
    )
    out = tmp_path / "out"
    out.mkdir()
    doc = json.loads((RECORD / "results.json").read_text())
    (out / "results.json").write_text(json.dumps(_older(doc)))
    main(["experiment", "run", str(spec), "--out", str(out), "--force", "--workers", "1", "--no-progress"])
    err = capsys.readouterr().err
    assert f"warning: {out / 'results.json'} was made with mujoco 3.0.0" in err, err
    assert (
        json.loads((out / "results.json").read_text())["versions"]["mujoco"] == package_versions()["mujoco"]
    )


def test_compare_study_warns_over_a_study_record_of_other_physics(tmp_path, capsys):
    spec = tmp_path / "s.yaml"
    spec.write_text(
        "neurodsl_study: 1\nname: s\ntopologies:\n"
        f"  a: {{network: {ROOT / 'networks' / 'markin2010_single_joint.yaml'}}}\nexperiments: []\n"
    )
    out = tmp_path / "o"
    main(["compare", "--study", str(spec), "--out", str(out), "--no-progress"])
    assert "warning" not in capsys.readouterr().err
    rec = out / "study.json"
    rec.write_text(json.dumps(_older(json.loads(rec.read_text()))))
    main(["compare", "--study", str(spec), "--out", str(out), "--resume", "--no-progress"])
    err = capsys.readouterr().err
    assert f"warning: {rec} was made with mujoco 3.0.0" in err, err


def test_tune_resume_warns_over_generations_of_other_physics(tmp_path, capsys):
    import numpy as np

    from neurodsl.core.npzsafe import DIGEST, content_hash

    spec = tmp_path / "t.yaml"
    spec.write_text(
        f"network: {ROOT / 'networks' / 'markin2010_single_joint.yaml'}\nparameters:\n  d: spec\n"
        "optimizer: {method: ga, population: 4, generations: 2, seed: 1}\n"
        "task: {name: network, duration: 1 s}\n"
        "fitness:\n  period: {population: RG-F, target: 0.8 s, transient: 0.2 s}\n"
    )
    d = tmp_path / "run"
    main(["tune", str(spec), "--out", str(d), "--generations", "1", "--no-progress"])
    ck = d / "checkpoint.npz"
    with np.load(ck, allow_pickle=False) as z:
        arrays = {k: z[k] for k in z.files}
    meta = json.loads(str(arrays["meta"]))
    meta["versions"] = {**meta["versions"], "mujoco": "3.0.0"}
    arrays["meta"] = np.array(json.dumps(meta))
    arrays[DIGEST] = np.array(content_hash(arrays))
    np.savez(ck, **arrays)
    capsys.readouterr()
    main(["tune", "--resume", str(d), "--generations", "2", "--no-progress"])
    err = capsys.readouterr().err
    assert f"warning: {ck} was made with mujoco 3.0.0" in err, err
