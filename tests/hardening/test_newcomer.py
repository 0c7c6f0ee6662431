"""What a newcomer trips over (issue 20, "what a newcomer trips over"): each fixed, each held here."""

import re

import pytest
from conftest import ROOT


def _cli(argv, capsys):
    from neurodsl.cli import main

    try:
        main([str(a) for a in argv])
        code = 0
    except SystemExit as e:
        code = e.code
    out = capsys.readouterr()
    assert "Traceback" not in out.err + out.out
    return code, out.out, out.err


def test_the_shipped_networks_and_their_parts_validate(capsys):
    """``neurodsl validate networks/*.yaml networks/interlimb/*.yaml`` failed with 66 errors on the
    interlimb part files: a part is checked in the networks that include it, and says so."""
    files = sorted((ROOT / "networks").glob("*.yaml")) + sorted(
        (ROOT / "networks" / "interlimb").glob("*.yaml")
    )
    code, out, err = _cli(["validate", *files], capsys)
    assert code == 0, err
    for part in ("alpha_beta", "danner2017"):
        line = next(ln for ln in out.splitlines() if f"interlimb/{part}.yaml" in ln)
        assert "a part, not a network on its own: checked as included by networks/" in line, line


def test_a_part_with_a_mistake_is_reported_where_the_mistake_is(tmp_path, capsys):
    (tmp_path / "parts").mkdir()
    part = tmp_path / "parts" / "coupling.yaml"
    part.write_text("neurodsl: 1\nsynapses:\n  - RG-F -| RG-E: wrongname\n")
    net = tmp_path / "net.yaml"
    markin = ROOT / "networks" / "markin2010_single_joint.yaml"
    net.write_text(f"neurodsl: 1\ninclude: ['{markin}', parts/coupling.yaml]\n")
    code, out, err = _cli(["validate", part], capsys)
    assert code == 2 and f"{part}:3:" in err and "unknown name 'wrongname'" in err, err
    part.write_text("neurodsl: 1\nsynapses:\n  - RG-F -| RG-E: w_in_rg\n")
    code, out, err = _cli(["validate", part], capsys)
    assert code == 0 and "checked as included by" in out, out


def _all_commands():
    from neurodsl.cli.app import command

    todo, out = [((), command())], []
    while todo:
        path, c = todo.pop()
        out.append(path)
        todo += [((*path, n), sub) for n, sub in getattr(c, "commands", {}).items()]
    return sorted(out)


def test_help_shows_no_type_labels(capsys, monkeypatch):
    """``--help`` showed ``<bool>``, ``<str>``, ``<path>`` beside every option and ``{spec}`` in the
    usage line: options that take a value show their name in capitals, flags nothing."""
    monkeypatch.setenv("COLUMNS", "120")
    for path in _all_commands():
        code, out, err = _cli([*path, "--help"], capsys)
        assert code == 0, (path, err)
        for label in ("<bool>", "<str>", "<int>", "<path>", "<float>", "<list", "{"):
            assert label not in out, (path, label, out)
    _, out, _ = _cli(["run", "--help"], capsys)
    assert "run [OPTIONS] SPEC" in out and "DURATION" in out


def test_info_fits_80_columns_and_cuts_no_header(capsys, monkeypatch):
    """``info`` cut its headers at 80 columns (``intern…``, ``synaps…``): two-line headers, columns
    as wide as their longest word; a wider terminal gets its width."""
    monkeypatch.setenv("COLUMNS", "80")
    for net in ("habu2019_cat", "markin2016_cat", "danner2017_quadruped", "markin2010_single_joint"):
        code, out, err = _cli(["info", ROOT / "networks" / f"{net}.yaml"], capsys)
        assert code == 0, err
        assert "…" not in out, out
        assert all(len(ln) <= 80 for ln in out.splitlines()), out
        for word in ("neurons", "synapses", "feedback", "params"):
            assert word in out


def test_roll_and_pitch_print_with_a_tenth_of_a_degree(tmp_path, capsys):
    out = tmp_path / "run"
    code, _, err = _cli(
        [
            "run",
            ROOT / "networks" / "habu2019_cat.yaml",
            "--task",
            "flat",
            "--duration",
            "3",
            "--out",
            out,
            "--no-progress",
        ],
        capsys,
    )
    assert code == 0, err
    code, text, err = _cli(["summary", out], capsys)
    assert code == 0, err
    line = next(ln for ln in text.splitlines() if "roll" in ln)
    spans = re.findall(r"(roll|pitch) (-?\d+\.\d) to (-?\d+\.\d) deg", line)
    assert [s[0] for s in spans] == ["roll", "pitch"], line
    assert not re.search(r"\d\.\d{3,}", line), line  # 16 digits were printed


def test_setup_headless_finds_the_checkouts_interpreter(tmp_path):
    """``scripts/setup_headless.sh`` without ``PYTHON=`` fell back to a machine-specific path and
    then blamed OpenGL: it uses the checkout's .venv (from any folder), and says when an
    interpreter cannot import mujoco."""
    import subprocess

    script = ROOT / "scripts" / "setup_headless.sh"
    assert "/work/" not in script.read_text()  # no path of one machine
    env = {"PATH": "/usr/bin:/bin", "HOME": str(tmp_path)}
    if (ROOT / ".venv" / "bin" / "python").exists():
        r = subprocess.run(["bash", str(script)], cwd=tmp_path, env=env, capture_output=True, text=True)
        assert str(ROOT / ".venv" / "bin" / "python") in r.stdout + r.stderr, r.stdout + r.stderr
    r = subprocess.run(
        ["bash", str(script)],
        cwd=tmp_path,
        env={**env, "PYTHON": "/bin/false"},
        capture_output=True,
        text=True,
    )
    assert r.returncode != 0 and "/bin/false cannot import mujoco" in r.stderr, r.stderr
    assert "OpenGL" not in r.stderr


def test_a_run_may_name_a_method_that_takes_the_files_noise(tmp_path):
    """A network whose own method (rk4) cannot take its white noise is an error as written
    (``validate``), but ``simulate --method euler`` runs it: the run's method is checked."""
    from neurodsl.core.errors import SpecError
    from neurodsl.integrate.simulate import simulate
    from neurodsl.lang.resolve import load_network

    spec = tmp_path / "white.yaml"
    danner = ROOT / "networks" / "danner2017_quadruped.yaml"
    spec.write_text(
        f"neurodsl: 1\ninclude: ['{danner}']\nnoise:\n  '*': {{kind: white, sigma: 0.01 pA}}\n"
        "simulation: {duration: 1 s, dt: 1 ms, method: rk4, substeps: 1}\n"
    )
    with pytest.raises(SpecError, match="'rk4' cannot take the white noise"):
        load_network(spec)
    with pytest.raises(SpecError, match="'rk4' cannot take the white noise"):
        simulate(spec, duration="20 ms")
    assert simulate(spec, duration="20 ms", method="euler").outputs.shape[0] == 21
