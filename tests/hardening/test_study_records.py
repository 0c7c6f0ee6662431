"""A study's ``tuning:`` records are checked when the study is loaded (issue 20, item 3): a
header-only or garbage ``history.csv`` is refused by ``validate`` and by ``compare --study``
before any experiment runs (it ran every experiment, then died with IndexError/KeyError)."""

import pytest
from conftest import MARKIN

HEAD = "generation,best,mean,best_so_far,evaluated,failed,wall_s\n"
HISTORIES = {
    "header_only": (HEAD, "no generation"),
    "empty": ("", "empty: no header"),
    "garbage": ("\x01\x02garbage,,\n1,2\n", "the header lacks"),
    "short_row": (HEAD + "0,4\n", "2 cells, the header has 7"),
    "text": (HEAD + "0,1,1,1,four,0,1\n", "evaluated: expected a number, got 'four'"),
    "nan_count": (HEAD + "0,1,1,1,nan,0,1\n", "expected a whole number"),
    "out_of_order": (HEAD + "0,1,1,1,4,0,1\n3,1,1,1,4,0,1\n", "generation 3 where 1 was due"),
    "binary": ("\x00\xff\xfe", "not UTF-8"),
}


def _study(tmp_path, history: str, best: str = "fitness: 1.0\nvariables: {d: 1.4}\n"):
    rec = tmp_path / "rec"
    rec.mkdir()
    (rec / "history.csv").write_bytes(history.encode("latin-1"))
    (rec / "best.yaml").write_text(best)
    study = tmp_path / "study.yaml"
    study.write_text(
        f"neurodsl_study: 1\nname: s\ntopologies:\n  a: {{network: '{MARKIN}', tuning: [rec]}}\n"
        "experiments: [flat]\n"
    )
    return study


def _cli(argv, capsys):
    from neurodsl.cli import main

    with pytest.raises(SystemExit) as e:
        main([str(a) for a in argv])
    out = capsys.readouterr()
    assert "Traceback" not in out.err + out.out
    return e.value.code, out.err


@pytest.mark.parametrize("name", list(HISTORIES))
def test_a_broken_history_is_refused_before_anything_runs(tmp_path, name, capsys, monkeypatch):
    import neurodsl.compare.study as study_mod

    def no_run(*a, **k):
        raise AssertionError("an experiment ran")

    monkeypatch.setattr(study_mod, "run_experiment", no_run)
    text, msg = HISTORIES[name]
    study = _study(tmp_path, text)
    for argv in (["validate", study], ["compare", "--study", study, "--out", tmp_path / "o"]):
        code, err = _cli(argv, capsys)
        assert code == 2 and msg in err and "study.yaml:4:" in err, err
    assert not (tmp_path / "o" / "experiments").exists()


@pytest.mark.parametrize(
    "best, msg",
    [
        ("fitness: .nan\nvariables: {d: 1.4}\n", "fitness: expected a finite number"),
        ("\x00\x01", "not a text file YAML accepts"),
        ("variables: {d: .nan}\n", "must be a finite number"),
    ],
)
def test_a_broken_best_yaml_is_refused(tmp_path, best, msg, capsys):
    code, err = _cli(["validate", _study(tmp_path, HEAD + "0,1,1,1,4,0,1\n", best)], capsys)
    assert code == 2 and msg in err, err


def test_a_good_record_loads(tmp_path):
    from neurodsl.compare.study_spec import load_study

    st = load_study(_study(tmp_path, HEAD + "0,1,1,1,4,0,1\n1,2,1.5,2,4,0,1\n"))
    assert st.topologies[0].fitness == 1.0 and st.topologies[0].values == {"d": 1.4}
