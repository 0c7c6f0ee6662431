"""The comparison page's commands give its tables (issue 20, newcomer list): the documented
``neurodsl compare`` and ``neurodsl run … && neurodsl summary`` of ``docs/results/comparison.md``,
read from the page and run at 6 s instead of 10, against the page's counts, suspended and
interlimb tables (the limb's period was 0.874 s where the table says 1.036 s: the variables file
set d on the limb too)."""

from __future__ import annotations

import json
import re
import shlex
from pathlib import Path

import pytest

from neurodsl.cli import main

ROOT = Path(__file__).resolve().parents[2]
PAGE = ROOT / "docs" / "results" / "comparison.md"
SECONDS = "6"  # the page's runs are 10 s; every number it shows is settled by 6 s


def _commands(text: str, start: str) -> list[str]:
    """The shell words of the page's command that begins with ``start`` (continuation lines joined)."""
    line = next(ln for ln in text.replace("\\\n", " ").splitlines() if ln.strip().startswith(start))
    return shlex.split(line)


def _rows(text: str, heading: str) -> list[list[str]]:
    """The rows of the first table after ``heading``, as cells (bold marks dropped)."""
    rest = text[text.index(heading) :]
    rows = []
    for ln in rest.splitlines()[1:]:
        if ln.startswith("#"):
            break
        if ln.startswith("|") and not ln.startswith("|---"):
            rows.append([c.strip().replace("**", "") for c in ln.strip().strip("|").split("|")])
        elif rows and not ln.startswith("|"):
            break
    return rows


def _table(text: str, heading: str) -> dict[str, list[str]]:
    """The first table after ``heading``: row name -> its other cells."""
    return {r[0]: r[1:] for r in reversed(_rows(text, heading))}


def _with(argv: list[str], **options) -> list[str]:
    """``argv`` with each ``--NAME VALUE`` of ``options`` replaced (or added)."""
    out = list(argv)
    for name, value in options.items():
        flag = "--" + name.replace("_", "-")
        if flag in out:
            out[out.index(flag) + 1] = str(value)
        else:
            out += [flag, str(value)]
    return out


def _close(shown: str, value: float, slack: float = 0.0) -> bool:
    """``value`` rounds to the page's ``shown`` (half a unit of its last digit, and ``slack``)."""
    digits = len(shown.split(".")[1]) if "." in shown else 0
    return abs(float(shown) - value) <= 0.5 * 10**-digits + slack + 1e-9


@pytest.fixture(scope="module")
def compared(tmp_path_factory):
    text = PAGE.read_text(encoding="utf-8")
    argv = _commands(text, "neurodsl compare networks/markin2010_limb.yaml")
    assert "--variables" in argv and "networks/habu2019_cat.suspended.yaml" not in argv, argv
    out = tmp_path_factory.mktemp("compare") / "c"
    main(_with(argv[1:], duration=SECONDS, out=out) + ["--no-figures"])
    rows = json.loads((out / "compare.json").read_text())["rows"]
    return text, {r["spec"]: r for r in rows}


def test_the_counts_table_is_the_commands(compared):
    text, rows = compared
    table = _table(text, "Counts (`neurodsl info`")
    specs = ["markin2010_limb", "markin2016_cat", "habu2019_cat"]
    for name, key in [
        ("neurons (cells with I_NaP and I_K: RG, PF, Mn)", "neurons_per_leg"),
        ("leak-only interneurons", "interneurons_per_leg"),
        ("synapses within the leg", "synapses_per_leg"),
        ("PF-part parameters (graph.counts)", "pf_parameters_per_leg"),
        ("distinct named variables in the PF part", "pf_variables"),
        ("named variables of the whole spec", "free_parameters"),
    ]:
        shown = [int(re.match(r"\d+", c).group()) for c in table[name]]
        assert shown == [rows[s][key] for s in specs], (name, shown)
    pops = [int(c) for c in table["all populations"]]
    assert pops == [rows[s]["neurons_per_leg"] + rows[s]["interneurons_per_leg"] for s in specs]


def test_the_suspended_table_is_the_commands(compared):
    text, rows = compared
    table = _table(text, "## Suspended")
    specs = ["markin2010_limb", "markin2016_cat", "habu2019_cat"]
    for cell, s in zip(table["period (s)"], specs):
        assert _close(cell, rows[s]["period_s"]), (s, cell, rows[s]["period_s"])
    assert rows["markin2010_limb"]["period_s"] == pytest.approx(1.036, abs=0.001)  # not 0.874
    for cell, s in zip(table["stance / swing (s)"], specs):
        stance, swing = cell.split(" / ")
        assert _close(stance, rows[s]["stance_s"]) and _close(swing, rows[s]["swing_s"]), (s, cell)
    for cell, s in zip(table["duty factor"], specs):
        assert _close(cell, rows[s]["duty_factor"]), (s, cell)
    for cell, s in zip(table["cycles in that order"], specs):
        assert _close(cell, rows[s]["phase_order_fraction"]), (s, cell)
    for s, cell in (("markin2010_limb", table["PF burst order (mean onset phase in the RG-F cycle)"][0]),):
        pairs = re.findall(r"([\w-]+) (\d\.\d\d)", cell)
        got = re.findall(r"([\w-]+) \((\d\.\d\d)\)", rows[s]["phase_order"])
        assert pairs == got, (cell, rows[s]["phase_order"])
    habu = table["PF burst order (mean onset phase in the RG-F cycle)"][2]
    assert re.findall(r"(PF\w+) (\d\.\d\d)", habu) == re.findall(
        r"(PF\w+) \((\d\.\d\d)\)", rows["habu2019_cat"]["phase_order"]
    )
    gaits = table["gait"]
    assert [g.split(" ")[0] for g in gaits[1:]] == [rows[s]["gait"] for s in specs[1:]]
    for cell, s in zip(table["joint ranges (deg)"], specs):
        shown = dict(re.findall(r"([a-z]+) (\d+)", cell)) or {"joint": cell}
        got = rows[s]["joint_range_deg"]
        assert set(shown) == set(got), (s, cell)
        for j, v in shown.items():
            assert abs(int(v) - got[j]) <= 0.5 + 1e-9, (s, j, v, got[j])


def test_the_interlimb_table_is_the_commands(tmp_path, capsys):
    text = PAGE.read_text(encoding="utf-8")
    argv = _commands(text, "neurodsl run networks/habu2019_danner_cat.yaml")
    run, summary = argv[: argv.index("&&")], argv[argv.index("&&") + 1 :]
    assert summary == ["neurodsl", "summary", run[run.index("--out") + 1]], summary
    checked = 0
    for name, d, gait, period, lags in _rows(text, "| coupling | d | gait |")[1:]:
        if "habu2019" not in name:
            continue
        out = tmp_path / f"d{d}"
        main(_with(run[1:], duration=SECONDS, out=out, set=f"d={d}") + ["--no-progress"])
        capsys.readouterr()
        main(["summary", str(out), "--json"])
        s = json.loads(capsys.readouterr().out)
        if gait == "no rhythm":
            assert s["gait"] == "none" and s["period_s"] is None, (d, s["gait"])
        else:
            assert s["gait"] == gait and _close(period, s["period_s"]), (d, s["gait"], s["period_s"])
            lf, rf, rh = (float(x) for x in lags.split(","))
            got = s["hildebrand_lags"]
            assert [round(got["LF"], 2), round(got["RF"], 2), round(got["RH"], 2)] == [lf, rf, rh], (d, got)
        checked += 1
    assert checked >= 4  # 2.05 (the row of all three), 1.6, 2.6, 3.2
