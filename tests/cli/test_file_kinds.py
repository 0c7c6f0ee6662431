"""Every kind of file neurodsl reads: recognised from its keys, checked like the command that reads
it, and described by a JSON Schema that the shipped files satisfy."""

import json
import subprocess
import sys

import pytest
from conftest import ROOT

from neurodsl.cli.kinds import KINDS, check_file, detect_kind, json_schema
from neurodsl.core.errors import SpecError
from neurodsl.core.yamlio import load_yaml

SHIPPED = {
    "network": sorted((ROOT / "networks").glob("*.yaml")),
    "tuning": sorted(
        p
        for p in (ROOT / "tunes").rglob("*.yaml")
        if "targets" not in p.parts and not p.name.startswith("start_shared")
    ),
    "body": [ROOT / "bodies" / "cat.yaml"],
    "experiment": sorted((ROOT / "protocols").glob("*.yaml")),
    "study": sorted((ROOT / "studies").glob("*.yaml")),
    "target": sorted((ROOT / "tunes" / "targets").glob("*.yaml")),
    "variables": sorted((ROOT / "records" / "tunes").rglob("best.yaml"))
    + sorted((ROOT / "tunes" / "compare").glob("start_shared*.yaml")),
}
# state files beside the networks: networks/<net>.state.yaml; variable files: networks/<net>.<stage>.yaml
SHIPPED["state"] = [p for p in SHIPPED["network"] if p.name.endswith(".state.yaml")]
SHIPPED["variables"] += [
    p for p in SHIPPED["network"] if p.name.count(".") >= 2 and p not in SHIPPED["state"]
]
SHIPPED["network"] = [p for p in SHIPPED["network"] if p.name.count(".") < 2]
CASES = [(k, p) for k, ps in SHIPPED.items() for p in ps]


@pytest.mark.parametrize("kind, path", CASES, ids=[f"{k}:{p.relative_to(ROOT)}" for k, p in CASES])
def test_shipped_files_are_recognised_checked_and_match_their_schema(kind, path):
    import jsonschema

    assert detect_kind(path) == kind
    got, summary, _ = check_file(path)
    assert got == kind and summary
    schema = json_schema(kind)
    jsonschema.validate(load_yaml(path).data, schema)


def test_every_kind_has_a_schema():
    import jsonschema

    for kind in KINDS:
        jsonschema.Draft202012Validator.check_schema(json_schema(kind))


def test_a_file_of_no_kind_and_an_unknown_kind_are_located_errors(tmp_path):
    p = tmp_path / "x.yaml"
    p.write_text("colour: blue\n")
    with pytest.raises(SpecError, match=r"x.yaml:1:1: cannot tell what kind"):
        detect_kind(p)
    with pytest.raises(SpecError, match="unknown kind 'netwrk'; did you mean 'network'"):
        check_file(p, "netwrk")


def test_bad_variable_files_are_located(tmp_path):
    p = tmp_path / "v.yaml"
    p.write_text("variables:\n  d: 1.9\n  w_Ia: .nan\n  lam: yes\n")
    with pytest.raises(SpecError) as e:
        check_file(p)
    text = e.value.format()
    assert "v.yaml:3:9: variables.w_Ia: must be a finite number, got nan" in text
    assert "v.yaml:4:8: variables.lam: expected a number, got " in text
    p.write_text("d: 1.9\nw_Ia: abc\n")
    with pytest.raises(SpecError, match=r"v.yaml:2:7: w_Ia: expected a finite number, got 'abc'"):
        check_file(p, "variables")


def test_validate_command_reports_kinds_and_schema_command_prints_json(tmp_path):
    exe = [sys.executable, "-m", "neurodsl"]
    r = subprocess.run(
        exe + ["validate", str(ROOT / "bodies" / "cat.yaml"), str(ROOT / "tunes" / "habu_walk_gated.yaml")],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    assert "ok (body:" in r.stdout and "ok (tuning:" in r.stdout
    r = subprocess.run(exe + ["schema", "tuning"], capture_output=True, text=True)
    assert r.returncode == 0 and json.loads(r.stdout)["title"]
    r = subprocess.run(exe + ["schema", "bdy"], capture_output=True, text=True)
    assert r.returncode == 2 and "did you mean 'body'" in r.stderr and "Traceback" not in r.stderr


def test_validate_and_info_say_what_body_muscles_overrides(tmp_path):
    """A network's body.muscles replaces the body file's values: validate's summary and info say
    which parameters for every muscle (the body file's values unused), which for some, and the
    muscle model's constants; a network without body.muscles says nothing."""
    from neurodsl.cli.kinds import body_override_text
    from neurodsl.lang.resolve import load_network

    p = tmp_path / "n.yaml"
    # LH.* is 6 muscles, *.IP adds RH.IP: F_max of 7
    p.write_text(
        "neurodsl: 1\nvariables: {g: 1.2}\npopulations:\n  LH.A: {model: markin_rg}\n"
        'body:\n  muscles:\n    "*": {lambda: g}\n    "LH.*": {F_max: 100}\n    "*.IP": {F_max: 50}\n'
        "  muscle_model: {k1: 0.02}\n"
    )
    _, summary, _ = check_file(p)
    text = body_override_text(load_network(p))
    assert text in summary
    assert "lambda of all 24 muscles" in text and "F_max of 7 of 24 muscles" in text and "k1" in text
    r = subprocess.run(
        [sys.executable, "-m", "neurodsl", "info", str(p), "--json"], capture_output=True, text=True
    )
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["body_overrides"] == text
    assert body_override_text(load_network(ROOT / "networks" / "markin2010_single_joint.yaml")) is None
