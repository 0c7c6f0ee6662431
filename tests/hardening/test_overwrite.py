"""One overwrite policy for every writing command (issue 20, newcomer list): an output that holds
something already — a folder with files in it, or a file — is refused with a message that names
``--force``, and left as it was; ``--force`` writes over it; ``--resume`` continues a command's own
work without it (``simulate``/``run`` silently overwrote a run folder while ``experiment run`` and
``tune`` refused)."""

from __future__ import annotations

import pytest
from conftest import MARKIN, ROOT

from neurodsl.cli import main

HALF = ROOT / "examples" / "half_centre.yaml"
STUDY = ROOT / "studies" / "topologies.yaml"
TUNE = f"""network: {MARKIN}
parameters:
  d: spec
  w_rg_in: [0.1, 1.0]
optimizer: {{method: ga, population: 4, generations: 2, seed: 11}}
task: {{name: network, duration: 1 s}}
fitness:
  period: {{population: RG-F, target: 0.8 s, transient: 0.2 s}}
"""

#: (id, argv with {out}: the output, kind of output) — every command that writes
WRITERS = [
    ("simulate", ["simulate", str(HALF), "--duration", "0.1", "--out", "{out}"], "folder"),
    ("run", ["run", str(MARKIN), "--duration", "0.05", "--out", "{out}", "--no-progress"], "folder"),
    ("run-video", ["run", str(MARKIN), "--duration", "0.05", "--out", "{tmp}/r", "--video", "{out}"], "file"),
    (
        "sweep",
        ["sweep", str(HALF), "--variable", "d", "--values", "1,2", "--duration", "0.1", "--out", "{out}"],
        "folder",
    ),
    ("compare", ["compare", str(HALF), "--duration", "1", "--out", "{out}"], "folder"),
    ("compare-study", ["compare", "--study", str(STUDY), "--out", "{out}"], "folder"),
    ("experiment-run", ["experiment", "run", "slope", "--out", "{out}", "--no-progress"], "folder"),
    (
        "experiment-docs",
        ["experiment", "docs", str(ROOT / "records/experiments/slope"), "-o", "{out}"],
        "file",
    ),
    ("tune", ["tune", "{tune}", "--out", "{out}", "--no-progress"], "folder"),
    ("tune-apply", ["tune", "--apply", "{tunedir}", "--to", "{out}"], "file"),
    ("body-mjcf", ["body", str(ROOT / "bodies" / "cat.yaml"), "--mjcf", "{out}"], "file"),
    ("render", ["render", str(ROOT / "bodies" / "cat.yaml"), "--duration", "0.1", "--out", "{out}"], "file"),
    ("graph", ["graph", str(HALF), "-o", "{out}"], "file"),
    ("export", ["export", str(HALF), "--to", "neuroml", "-o", "{out}"], "folder"),
    ("import", ["import", "{lems}", "-o", "{out}"], "file"),
]
SUFFIX = {"run-video": ".mp4", "render": ".mp4", "graph": ".svg", "body-mjcf": ".xml", "import": ".yaml"}


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    """A tuning spec, a finished tuning run and a LEMS document to import."""
    d = tmp_path_factory.mktemp("inputs")
    tune = d / "t.yaml"
    tune.write_text(TUNE)
    main(["tune", str(tune), "--out", str(d / "tunedir"), "--no-progress"])
    main(["export", str(HALF), "--to", "neuroml", "-o", str(d / "lems")])
    lems = next((d / "lems").glob("LEMS_*.xml"))
    return {"tune": tune, "tunedir": d / "tunedir", "lems": lems}


def _argv(argv, out, tmp, inputs):
    return [a.format(out=out, tmp=tmp, **{k: str(v) for k, v in inputs.items()}) for a in argv]


def _exit(argv, capsys) -> tuple[int, str]:
    capsys.readouterr()
    with pytest.raises(SystemExit) as e:
        main(argv)
    err = capsys.readouterr().err
    assert "Traceback" not in err
    return e.value.code, err


@pytest.mark.parametrize("case", WRITERS, ids=[c[0] for c in WRITERS])
def test_an_output_that_holds_something_is_refused_without_force(case, tmp_path, inputs, capsys):
    name, argv, kind = case
    out = tmp_path / ("o" + SUFFIX.get(name, ""))
    if kind == "folder":
        out.mkdir()
        (out / "mine.txt").write_text("keep me")
        held = out / "mine.txt"
    else:
        out.write_text("keep me")
        held = out
    code, err = _exit(_argv(argv, out, tmp_path, inputs), capsys)
    assert code == 2 and "give --force" in err and str(out) in err, err
    assert held.read_text() == "keep me"
    if kind == "folder":
        assert sorted(p.name for p in out.iterdir()) == ["mine.txt"]


@pytest.mark.parametrize("case", [c for c in WRITERS if c[2] == "folder"], ids=lambda c: c[0])
def test_a_folder_output_that_is_a_file_is_refused_even_with_force(case, tmp_path, inputs, capsys):
    name, argv, _ = case
    out = tmp_path / "a_file"
    out.write_text("keep me")
    code, err = _exit(_argv(argv, out, tmp_path, inputs) + ["--force"], capsys)
    assert code == 2 and "is a file, not a directory" in err, err
    assert out.read_text() == "keep me"


@pytest.mark.parametrize(
    "name", ["simulate", "graph", "export", "import", "tune-apply", "experiment-docs", "body-mjcf"]
)
def test_force_writes_over_it(name, tmp_path, inputs, capsys):
    argv, kind = next((a, k) for n, a, k in WRITERS if n == name)
    out = tmp_path / ("o" + SUFFIX.get(name, ".md" if name == "experiment-docs" else ""))
    main(_argv(argv, out, tmp_path, inputs))  # a first time: nothing there
    before = sorted(p.name for p in out.iterdir()) if kind == "folder" else out.stat().st_mtime_ns
    code, err = _exit(_argv(argv, out, tmp_path, inputs), capsys)  # a second time: refused
    assert code == 2 and "give --force" in err
    main(_argv(argv, out, tmp_path, inputs) + ["--force"])
    if kind == "folder":
        assert sorted(p.name for p in out.iterdir()) == before
    else:
        assert out.stat().st_mtime_ns >= before


def test_a_run_folder_is_written_again_only_with_force(tmp_path, capsys):
    out = tmp_path / "run"
    argv = ["simulate", str(HALF), "--duration", "0.1", "--out", str(out), "--seed", "1"]
    main(argv)
    first = (out / "run.json").read_text()
    code, err = _exit(argv[:-1] + ["2"], capsys)
    assert code == 2 and "holds 3 files already (run.json, state.yaml, traces.npz)" in err
    assert (out / "run.json").read_text() == first
    main(argv[:-1] + ["2", "--force"])
    assert (out / "run.json").read_text() != first


def test_resume_continues_its_own_work_without_force(tmp_path, inputs, capsys):
    """``tune --resume`` and ``experiment run --resume`` continue in a folder that holds their run."""
    d = tmp_path / "t"
    main(["tune", str(inputs["tune"]), "--out", str(d), "--no-progress", "--generations", "1"])
    code, err = _exit(["tune", str(inputs["tune"]), "--out", str(d), "--no-progress"], capsys)
    assert code == 2 and "give --force" in err
    main(["tune", "--resume", str(d), "--generations", "2", "--no-progress"])
    assert len((d / "history.csv").read_text().splitlines()) == 3  # header and two generations


def test_a_failed_import_leaves_the_file_it_would_have_replaced(tmp_path, capsys):
    bad = tmp_path / "LEMS_bad.xml"
    bad.write_text("<Lems><Component id='x' type='nothing'/></Lems>")
    out = tmp_path / "spec.yaml"
    out.write_text("keep me")
    code, err = _exit(["import", str(bad), "-o", str(out), "--force"], capsys)
    assert code == 2
    assert out.read_text() == "keep me" and sorted(p.name for p in tmp_path.iterdir()) == [
        "LEMS_bad.xml",
        "spec.yaml",
    ]
