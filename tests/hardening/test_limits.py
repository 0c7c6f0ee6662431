"""Every limit, its value and the test that holds it (issue 20: docs/design/reliability.md lists
them): the page's table is checked against the code's constants — each documented value is the
constant's, each test named exists, and every ``MAX_*`` constant of the package is in the table —
and the limits no other test held are held here."""

from __future__ import annotations

import importlib
import re
from pathlib import Path

import pytest
from conftest import MARKIN, ROOT

from neurodsl.cli import main
from neurodsl.core.errors import SpecError

PAGE = ROOT / "docs" / "design" / "reliability.md"
ROW = re.compile(r"^\|(?P<what>[^|]+)\|(?P<value>[^|]+)\|\s*`(?P<name>[\w.]+)`\s*\|(?P<tests>[^|]+)\|\s*$")
UNITS = {"KB": 1024, "MB": 1024**2, "GB": 1024**3, "s": 1, "mV": 1, "kg": 1}


def _table() -> list[dict]:
    text = PAGE.read_text(encoding="utf-8")
    block = text[text.index("## Limits") :]
    return [m.groupdict() for ln in block.splitlines() if (m := ROW.match(ln.strip()))]


def _value(text: str) -> float:
    """``8 MB``, ``200,000``, ``1e9``, ``86,400 s``, ``2^63 - 1`` as numbers."""
    t = text.strip().replace(",", "").replace("−", "-")
    if m := re.fullmatch(r"2\^(\d+) - 1", t):
        return 2 ** int(m.group(1)) - 1
    num, _, unit = t.partition(" ")
    return float(num) * UNITS.get(unit, 1)


def _constant(dotted: str):
    mod, _, name = dotted.rpartition(".")
    return getattr(importlib.import_module(mod), name)


def test_the_table_is_the_codes_constants():
    rows = _table()
    assert len(rows) >= 25, rows
    for r in rows:
        assert _value(r["value"]) == pytest.approx(float(_constant(r["name"]))), r
        tests = re.findall(r"tests/[\w/]+\.py", r["tests"])
        assert tests, f"no test named for {r['what'].strip()}"
        for t in tests:
            assert (ROOT / t).is_file(), t


def test_every_limit_of_the_package_is_in_the_table():
    named = {r["name"] for r in _table()}
    found = set()
    for f in (ROOT / "neurodsl").rglob("*.py"):
        if "kernels" in f.parts:
            continue
        mod = ".".join(f.relative_to(ROOT).with_suffix("").parts).removesuffix(".__init__")
        for m in re.finditer(r"^(_?MAX_[A-Z_]+|[A-Z_]*WALL_LIMIT[A-Z_]*) *[:=]", f.read_text(), re.M):
            found.add(f"{mod}.{m.group(1)}")
    missing = sorted(found - named)
    assert not missing, f"limits of the code that docs/design/reliability.md does not list: {missing}"


# the limits no other test held


def test_a_neuroml_document_is_read_within_its_limit_and_only_when_regular(tmp_path, monkeypatch, capsys):
    from neurodsl.interchange.neuroml import xmlsafe

    with pytest.raises(SystemExit):
        main(["import", "/dev/zero", "-o", str(tmp_path / "x.yaml")])
    assert "is a device, not a NeuroML/LEMS document" in capsys.readouterr().err
    big = tmp_path / "LEMS_big.xml"
    big.write_text("<Lems>" + " " * 2000 + "</Lems>")
    monkeypatch.setattr(xmlsafe, "MAX_BYTES", 1000)
    with pytest.raises(xmlsafe.XMLReadError, match="larger than"):
        xmlsafe.parse_xml(big)


def test_an_import_follows_at_most_its_files(tmp_path, monkeypatch):
    from neurodsl.interchange.neuroml import importer

    for i in range(4):
        (tmp_path / f"f{i}.xml").write_text(f'<Lems><Include file="f{i + 1}.xml"/></Lems>')
    (tmp_path / "f4.xml").write_text("<Lems/>")
    monkeypatch.setattr(importer, "_MAX_FILES", 3)
    with pytest.raises(SpecError, match="more than 3 included files"):
        importer.import_document(tmp_path / "f0.xml")


def test_the_noise_of_a_run_has_a_largest_table(monkeypatch):
    from neurodsl.compile import noise

    monkeypatch.setattr(noise, "MAX_SAMPLES", 1000)
    with pytest.raises(ValueError, match="at most 1,000"):
        noise.sample_paths([object()] * 4, 1, 0.0, 1.0, 500, 0, 1.0)


def test_a_history_a_record_and_a_page_are_read_within_their_limits(tmp_path, monkeypatch, capsys):
    from neurodsl.core import files
    from neurodsl.tune import records

    h = tmp_path / "history.csv"
    h.write_text("generation,best,mean,best_so_far,evaluated,failed,wall_s\n" + "0,1,1,1,4,0,1\n" * 50)
    monkeypatch.setattr(records, "MAX_HISTORY_BYTES", 100)
    with pytest.raises(SpecError, match="larger than the 100 bytes a tuning history may be"):
        records.load_history(h)
    rec = tmp_path / "results.json"
    rec.write_text('{"a": "' + "x" * 500 + '"}')
    with pytest.raises(SpecError, match="larger than the 100 bytes"):
        files.read_json_record(rec, "a record", limit=100)
    study, page = tmp_path / "study", tmp_path / "page.md"
    study.mkdir()
    (study / "study.json").write_text("{}")
    page.write_text("x" * 500)
    monkeypatch.setattr(files, "MAX_PAGE_BYTES", 100)
    with pytest.raises(SystemExit):
        main(["compare", "--study-page", str(study), "--page", str(page)])
    assert "larger than the 100 bytes a docs page may be" in capsys.readouterr().err


@pytest.mark.parametrize(
    "argv, message",
    [
        (["render", "--duration", "601", "--out", "{tmp}/v.mp4"], "--duration"),
        (["sweep", str(MARKIN), "--variable", "d", "--values", "1:2:10001"], "give 1 to 10000"),
        (["run", str(MARKIN), "--neural-noise", "101", "--out", "{tmp}/r"], "--neural-noise"),
        (["run", str(MARKIN), "--seed", str(2**63), "--out", "{tmp}/r"], "--seed: must be 0 to"),
        (["run", str(MARKIN), "--task", "flat", "--opt", "support=0.95", "--out", "{tmp}/r"], "support"),
        (["tune", "{tmp}/t.yaml", "--out", "{tmp}/t", "--generations", "100001"], "--generations"),
    ],
)
def test_command_line_limits(argv, message, tmp_path, capsys):
    (tmp_path / "t.yaml").write_text(
        f"network: {MARKIN}\nparameters:\n  d: spec\n"
        "optimizer: {method: ga, population: 4, generations: 2}\n"
        "task: {name: network, duration: 1 s}\nfitness:\n  period: {population: RG-F, target: 0.8 s}\n"
    )
    with pytest.raises(SystemExit) as e:
        main([a.format(tmp=tmp_path) for a in argv])
    err = capsys.readouterr().err
    assert e.value.code == 2 and message in err and "Traceback" not in err, err
    assert not Path(tmp_path / "r" / "traces.npz").exists()


def test_a_tuning_has_a_largest_population_and_a_checkpoint_most_members(tmp_path, capsys):
    import numpy as np

    spec = tmp_path / "t.yaml"
    spec.write_text(
        f"network: {MARKIN}\nparameters:\n  d: spec\n"
        "optimizer: {method: ga, population: 100001, generations: 2}\n"
        "task: {name: network, duration: 1 s}\nfitness:\n  period: {population: RG-F, target: 0.8 s}\n"
    )
    with pytest.raises(SystemExit):
        main(["validate", str(spec)])
    assert "optimizer.population: Input should be less than or equal to 100000" in capsys.readouterr().err
    from neurodsl.tune.checkpoint import MAX_MEMBERS, load_checkpoint

    d = tmp_path / "run"
    d.mkdir()
    np.savez(d / "checkpoint.npz", **{f"m{i}": np.zeros(1) for i in range(MAX_MEMBERS + 1)})
    with pytest.raises(SpecError, match="members"):
        load_checkpoint(d)


def test_a_lems_expression_read_back_is_bounded():
    from neurodsl.interchange.neuroml.lemsexpr import ExprError, parse_lems

    with pytest.raises(ExprError, match="longer than 4000"):
        parse_lems("x + " * 1001 + "x")
    with pytest.raises(ExprError, match="nested too deeply"):
        parse_lems("(" * 61 + "x" + ")" * 61)
