"""What a newcomer trips over (issue 20, "what a newcomer trips over"): each fixed, each held here."""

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
