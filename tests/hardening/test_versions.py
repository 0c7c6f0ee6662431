"""``validate`` checks what the commands that read a file check (issue 20, item 8): the version field
of every file kind (``neurodsl``, ``neurodsl_tune``, ``neurodsl_experiment``, ``neurodsl_study``,
``neurodsl_target``; ``lots`` was ok), a state file against its network (or says it was not checked
against one), and white noise under ``rk4``, which ``simulate`` refuses."""

import pytest
from conftest import MARKIN, ROOT

HABU = ROOT / "networks" / "habu2019_cat.yaml"
DANNER = ROOT / "networks" / "danner2017_quadruped.yaml"
FILES = {
    "network": ("neurodsl", "neurodsl: {v}\nname: x\npopulations:\n  A: {{model: markin_rg}}\n", "language"),
    "tuning": (
        "neurodsl_tune",
        f"neurodsl_tune: {{v}}\nnetwork: '{MARKIN}'\nparameters: {{{{d: [1, 2]}}}}\n"
        "task: {{name: network, duration: 1 s}}\nfitness: {{period: {{population: RG-F, target: 0.8 s}}}}\n",
        "tuning spec",
    ),
    "experiment": (
        "neurodsl_experiment",
        f"neurodsl_experiment: {{v}}\nname: x\nnetwork: '{HABU}'\ntask: {{{{name: flat}}}}\nduration: 10 s\n"
        "success: {{no_fall: true}}\n",
        "experiment file",
    ),
    "study": (
        "neurodsl_study",
        f"neurodsl_study: {{v}}\nname: x\ntopologies:\n  a: {{{{network: '{MARKIN}'}}}}\n",
        "study file",
    ),
    "target": (
        "neurodsl_target",
        (ROOT / "tunes" / "targets" / "cat_kinematics_walk.yaml")
        .read_text()
        .replace("neurodsl_target: 1", "neurodsl_target: {v}")
        .replace("{", "{{")
        .replace("}", "}}")
        .replace("{{v}}", "{v}"),
        "target file",
    ),
}
BAD = ["lots", "2", "0", "-1", "1.5", "''", "[1]", "{a: 1}", "true", "null", "1e300"]


def _cli(argv, capsys):
    from neurodsl.cli import main

    try:
        main([str(a) for a in argv])
        code = 0
    except SystemExit as e:
        code = e.code
    out = capsys.readouterr()
    assert "Traceback" not in out.err + out.out
    return code, out.out + out.err


@pytest.mark.parametrize("kind", list(FILES))
def test_every_kind_reads_version_1(tmp_path, kind, capsys):
    key, text, _ = FILES[kind]
    p = tmp_path / f"{kind}.yaml"
    p.write_text(text.format(v=1))
    code, out = _cli(["validate", p], capsys)
    assert code == 0 and f"({kind}:" in out, out


@pytest.mark.parametrize("bad", BAD)
@pytest.mark.parametrize("kind", list(FILES))
def test_an_unknown_version_is_a_located_error_naming_what_is_read(tmp_path, kind, bad, capsys):
    key, text, what = FILES[kind]
    p = tmp_path / f"{kind}.yaml"
    p.write_text(text.format(v=bad))
    line = next(i for i, ln in enumerate(p.read_text().splitlines(), 1) if ln.startswith(f"{key}:"))
    code, out = _cli(["validate", "--kind", kind, p], capsys)
    assert code == 2, out
    assert f"{p}:{line}:" in out and f"{key}: unknown {what} version" in out and "reads version 1" in out, out


@pytest.mark.slow  # validates every shipped file (21 s); each kind's version rule is held above
def test_the_shipped_files_all_declare_a_version_this_release_reads(capsys):
    files = [p for d in ("networks", "tunes", "protocols", "studies") for p in (ROOT / d).rglob("*.yaml")]
    files = [p for p in files if any(ln.startswith("neurodsl") for ln in p.read_text().splitlines())]
    code, out = _cli(["validate", *files], capsys)
    assert code == 0, out


def test_a_state_file_is_checked_against_its_network_or_says_it_was_not(tmp_path, capsys):
    s = tmp_path / "s.yaml"
    s.write_text(f"state:\n  RG-F: {{V: -50}}\nnetwork: '{MARKIN}'\n")
    code, out = _cli(["validate", s], capsys)
    assert code == 0 and "checked against" in out, out
    s.write_text("state:\n  RG-F: {V: -50}\n")
    code, out = _cli(["validate", s], capsys)
    assert code == 0 and "not checked against a network (the file names none)" in out, out
    for text, msg in [
        ("state:\n  RG-F: {V: -50}\nnetwork: nowhere.yaml\n", "no such file"),
        ("state:\n  RG-F: {V: .nan}\nnetwork: nowhere.yaml\n", "initial value must be finite"),
        ("state:\n  RG-F: {V: .nan}\n", "initial value must be finite"),
        (f"state:\n  XX: {{V: -50}}\nnetwork: '{MARKIN}'\n", "no population 'XX'"),
        (f"state:\n  RG-F: {{Q: -50}}\nnetwork: '{MARKIN}'\n", "has no state variable 'Q'"),
    ]:
        s.write_text(text)
        code, out = _cli(["validate", s], capsys)
        assert code == 2 and msg in out and f"{s}:" in out, (text, out)


@pytest.mark.parametrize("method, ok", [("rk4", False), ("euler", True), ("exp_midpoint", True)])
def test_white_noise_under_rk4_is_refused_by_validate_as_by_simulate(tmp_path, method, ok, capsys):
    p = tmp_path / "w.yaml"
    p.write_text(
        f"neurodsl: 1\ninclude: ['{DANNER}']\nnoise:\n  '*': {{kind: white, sigma: 0.01 pA}}\n"
        f"simulation: {{method: {method}}}\n"
    )
    for argv in (["validate", p], ["simulate", p, "--duration", "0.05", "--out", tmp_path / method]):
        code, out = _cli(argv, capsys)
        assert (code == 0) == ok, out
        if not ok:
            assert "simulation.method: method 'rk4' cannot take the white noise" in out, out
