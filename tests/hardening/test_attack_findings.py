"""What the attack of this round found (issue 20, deliverable 4; docs/design/reliability.md, "The
attack"), each fixed and held here: tracebacks and hangs of paths to devices and FIFOs in `import`
and `tune --apply --network`, of outputs under a file or in an unwritable place (`export`,
`render`, `tune --apply --to`), of `experiment docs` of a folder without results; inputs taken
with exit 0 that must not be (an empty network file, `--against` of a standalone run, absurd
`--threshold`, `--min-amplitude`, `--dt`, `--param` without a task, numbers past 10^9 in tuning,
experiment and body files, names that are not names, a study whose records are not one run's or
set a variable its network lacks, a tuning folder with a broken history applied, a motor task
replaying a device or a foreign file); and two refusals that were wrong (a `DOP853` run that
could go on; a default transient longer than a short run)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from conftest import MARKIN, ROOT

from neurodsl.cli import main

HALF = ROOT / "examples" / "half_centre.yaml"
CAT = ROOT / "bodies" / "cat.yaml"
BEST = ROOT / "records" / "tunes" / "habu_walk_robust2"


@pytest.fixture(scope="module")
def fx(tmp_path_factory):
    d = tmp_path_factory.mktemp("fx")
    os.mkfifo(d / "fifo")
    (d / "afile").write_text("x")
    (d / "empty.yaml").write_text("")
    (d / "garbage.bin").write_bytes(bytes(range(256)) * 8)
    (d / "emptydir").mkdir()
    main(["simulate", str(MARKIN), "--duration", "1", "--out", str(d / "standalone")])
    return d


def _refused(argv, capsys, message, code=2):
    capsys.readouterr()
    with pytest.raises(SystemExit) as e:
        main([str(a) for a in argv])
    out = capsys.readouterr()
    assert e.value.code == code, (out.out, out.err)
    assert "Traceback" not in out.err + out.out and message in out.err, out.err
    return out.err


@pytest.mark.parametrize(
    "argv, message",
    [
        (["import", "/dev/zero", "-o", "{d}/x.yaml"], "is a device"),
        (["import", "{d}/fifo", "-o", "{d}/x.yaml"], "is a FIFO"),
        (["tune", "--apply", BEST, "--network", "/dev/zero", "--to", "{d}/x.yaml"], "is a device"),
        (["tune", "--apply", BEST, "--network", "{d}/fifo", "--to", "{d}/x.yaml"], "is a FIFO"),
        (
            ["tune", "--apply", BEST, "--network", "/etc/passwd", "--to", "{d}/x.yaml"],
            "not a neurodsl network",
        ),
        (["tune", "--apply", BEST, "--network", "{d}/emptydir", "--to", "{d}/x.yaml"], "directory"),
        (["tune", "--apply", BEST, "--network", "{d}/garbage.bin", "--to", "{d}/x.yaml"], "UTF-8"),
        (
            ["export", HALF, "--to", "neuroml", "-o", "/proc/neurodsl-out"],
            "cannot create the output directory",
        ),
        (["export", HALF, "--to", "neuroml", "-o", "{d}/afile/sub"], "cannot create the output directory"),
        (["render", CAT, "--duration", "0.05", "--out", "{d}/afile/v.mp4"], "not a directory"),
        (["render", CAT, "--duration", "0.05", "--out", "/proc/neurodsl-out/v.mp4"], "cannot create"),
        (["tune", "--apply", BEST, "--to", "{d}/afile/x.yaml"], "not a directory"),
        (["tune", "--apply", BEST, "--to", "/proc/neurodsl-out/x.yaml"], "cannot create"),
        (["experiment", "docs", "{d}/emptydir", "-o", "{d}/p.md"], "no results.json"),
        (["info", "{d}/empty.yaml"], "the file is empty: not a network"),
        (["export", "{d}/empty.yaml", "--to", "neuroml", "-o", "{d}/e"], "the file is empty"),
        (["summary", "{d}/standalone", "--against", "/etc/passwd"], "--against: "),
        (["summary", "{d}/standalone", "--threshold", "1e300"], "--threshold"),
        (["summary", "{d}/standalone", "--min-amplitude", "1e300"], "--min-amplitude"),
        (["export", MARKIN, "--to", "neuroml", "-o", "{d}/x", "--dt", "1e300"], "--dt"),
        (["body", CAT, "-p", "mass=-1"], "--mjcf"),
        (
            ["sweep", MARKIN, "--variable", "d", "--values", "1,2", "--min-amplitude", "1e300"],
            "--min-amplitude",
        ),
    ],
)
def test_what_was_a_traceback_a_hang_or_taken_is_a_clear_error(fx, argv, message, capsys):
    _refused([str(a).format(d=fx) for a in argv], capsys, message)


def test_an_export_takes_its_output_folder(fx, capsys):
    import fcntl

    out = fx / "held"
    out.mkdir()
    fd = os.open(out / ".neurodsl.lock", os.O_RDWR | os.O_CREAT)
    fcntl.flock(fd, fcntl.LOCK_EX)
    try:
        _refused(["export", HALF, "--to", "neuroml", "-o", out], capsys, "another process is writing here")
    finally:
        os.close(fd)
    assert sorted(p.name for p in out.iterdir()) == [".neurodsl.lock"]


@pytest.mark.parametrize(
    "kind, text, message",
    [
        (
            "network",
            "neurodsl: 1\npopulations:\n  \"__import__('os').system('x')\": {model: markin_rg}\n",
            "is not a name",
        ),
        ("network", 'neurodsl: 1\npopulations:\n  "a b": {model: markin_rg}\n', "is not a name"),
        (
            "network",
            "neurodsl: 1\nvariables:\n  d: {value: 1, min: .nan, max: 2}\n",
            "the min of variable 'd'",
        ),
        (
            "network",
            "neurodsl: 1\nvariables:\n  d: {value: 1, min: 0, max: 1e300}\n",
            "the max of variable 'd'",
        ),
        ("tune", "RANGE [0.5, 1e300]", "larger in magnitude than the 1e+09"),
        ("tune", "RANGE [.nan, 2.0]", "not a finite number"),
        ("experiment", "conditions: {d: [1.6, .nan]}", "conditions: not a finite number"),
        ("body", "SIZE 1e300", "larger in magnitude than the 1e+09"),
        ("target", "ankle_max_flexion: .nan", "events: not a finite number"),
    ],
)
def test_absurd_numbers_and_names_in_every_kind_of_file(tmp_path, kind, text, message, capsys):
    p = tmp_path / "f.yaml"
    if kind == "network":
        p.write_text(text)
    elif kind == "tune":
        p.write_text(
            f"network: {MARKIN}\nparameters:\n  d: {text.split(' ', 1)[1]}\n"
            "optimizer: {method: ga, population: 4, generations: 2}\n"
            "task: {name: network, duration: 1 s}\nfitness:\n  period: {population: RG-F, target: 0.8 s}\n"
        )
    elif kind == "experiment":
        base = (ROOT / "protocols" / "speed_muscles.yaml").read_text()
        p.write_text(
            base.replace("../networks/", f"{ROOT / 'networks'}/").replace(
                "conditions: {d: [1.6, 2.0, 2.4], lam: [0.8, 1.0, 1.2], k_stiff: [0.9, 1.1]}", text
            )
        )
    elif kind == "target":
        text0 = (ROOT / "tunes" / "targets" / "cat_kinematics_walk.yaml").read_text()
        p.write_text(text0.replace("ankle_max_flexion: 0.86", text, 1))
    else:
        p.write_text(CAT.read_text().replace("size: [0.012]", "size: [1e300]", 1))
    _refused(["validate", p], capsys, message)


def test_a_motor_task_replays_only_a_network_file(tmp_path, capsys):
    spec = ROOT / "tunes" / "study" / "markin2016.motor.yaml"
    text = spec.read_text().replace("../../", f"{ROOT}/")
    assert "replay: {network: " in text
    for target, message in (("/dev/zero", "is a device"), ("/etc/passwd", "not a neurodsl network")):
        p = tmp_path / "m.yaml"
        p.write_text(
            text.replace(
                f"network: {ROOT}/networks/habu2019_cat.yaml, task: flat", f"network: {target}, task: flat"
            )
        )
        _refused(["validate", p], capsys, message)
    p.write_text(text.replace("duration: 6 s}", "duration: 1e6 s}"))
    _refused(["validate", p], capsys, "less than or equal to 86400")


def test_a_study_whose_records_set_an_unknown_variable_is_refused(tmp_path, capsys):
    rec = tmp_path / "rec"
    rec.mkdir()
    (rec / "history.csv").write_text(
        "generation,best,mean,best_so_far,evaluated,failed,wall_s\n0,1,1,1,4,0,1\n"
    )
    (rec / "best.yaml").write_text("fitness: 1.0\nvariables: {zzz: 1.0}\n")
    study = tmp_path / "s.yaml"
    study.write_text(
        "neurodsl_study: 1\nname: s\ntopologies:\n"
        f"  a: {{network: '{MARKIN}', tuning: [rec]}}\nexperiments: []\n"
    )
    _refused(["validate", study], capsys, "sets 'zzz', which markin2010_single_joint does not have")


def test_a_tuning_folder_is_applied_only_when_its_records_are_one_runs(tmp_path, capsys):
    rec = tmp_path / "rec"
    rec.mkdir()
    (rec / "history.csv").write_text("generation,best,mean,best_so_far,evaluated,failed,wall_s\n")
    (rec / "best.yaml").write_text("fitness: 1.0\nvariables: {d: 1.4}\n")
    _refused(
        ["tune", "--apply", rec, "--network", MARKIN, "--to", tmp_path / "x.yaml"], capsys, "no generation"
    )
    assert not (tmp_path / "x.yaml").exists()


def test_a_monitor_finer_than_the_step_records_every_step_and_says_so(tmp_path, capsys):
    p = tmp_path / "m.yaml"
    p.write_text(
        f"neurodsl: 1\ninclude: ['{MARKIN}']\n"
        "monitors: [{populations: all, variables: [V], every: 1e-300 ms}]\n"
    )
    main(["validate", str(p)])
    out = capsys.readouterr()
    assert (
        "monitors[0].every: warning: an interval of 1e-300 ms is shorter than the step" in out.out + out.err
    )


def test_what_was_refused_wrongly_now_runs(tmp_path, capsys):
    main(
        [
            "simulate",
            str(MARKIN),
            "--method",
            "solve_ivp:DOP853",
            "--duration",
            "0.5",
            "--out",
            str(tmp_path / "d"),
        ]
    )
    assert (tmp_path / "d" / "traces.npz").is_file()
    main(
        [
            "sweep",
            str(MARKIN),
            "--variable",
            "d",
            "--values",
            "1,2",
            "--duration",
            "0.2",
            "-o",
            str(tmp_path / "s"),
        ]
    )
    main(["summary", str(tmp_path / "d")])  # a 0.5 s run: the default transient is a third of it
    assert "--transient" not in capsys.readouterr().err
    assert Path(tmp_path / "s" / "sweep.json").is_file()
