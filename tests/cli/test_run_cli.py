"""`neurodsl run` end to end: closed loop, sidecar, summary, figures and a video of the run."""

import json
import subprocess
import sys

from conftest import ROOT

SPEC = ROOT / "networks" / "habu2019_cat.yaml"


def cli(*args):
    return subprocess.run([sys.executable, "-m", "neurodsl", *map(str, args)], capture_output=True, text=True)


def test_run_summary_plot_video(tmp_path):
    out = tmp_path / "run"
    r = cli(
        "run",
        SPEC,
        "--task",
        "suspended",
        "--duration",
        "1.5",
        "--out",
        out,
        "--video",
        out / "run.mp4",
        "--no-progress",
    )
    assert r.returncode == 0, r.stderr
    meta = json.loads((out / "run.json").read_text())
    assert meta["task"] == "suspended" and meta["physics_dt_ms"] == 1.0 and "mujoco" in meta["versions"]
    assert meta["resolved_spec"]["populations"]["LF.PFtd"]["model"] == "markin_pf"
    s = json.loads(cli("summary", out, "--json", "--transient", "0.3").stdout)
    for key in (
        "speed_mps",
        "period_s",
        "duty_factor",
        "hildebrand_lags",
        "gait",
        "fall",
        "real_time_factor",
        "liftoff_sequence",
        "roll_range_deg",
        "legs",
        "cpg",
        "joint_range_deg",
    ):
        assert key in s
    assert s["fall"]["time_s"] is None  # suspended: cannot fall
    assert cli("plot", out).returncode == 0
    for f in (
        "activity_LF.png",
        "joint_angles.png",
        "hip_phase.png",
        "footfalls.png",
        "leg_loads.png",
        "roll.png",
    ):
        assert (out / f).stat().st_size > 5000, f
    import imageio.v2 as iio

    assert iio.get_reader(out / "run.mp4").count_frames() == 45  # 1.5 s at 30 frames/s


def test_video_of_the_first_seconds_only(tmp_path):
    out = tmp_path / "run"
    r = cli(
        "run",
        SPEC,
        "--task",
        "suspended",
        "--duration",
        "1.0",
        "--out",
        out,
        "--video",
        out / "v.mp4",
        "--video-duration",
        "0.5",
        "--no-progress",
    )
    assert r.returncode == 0, r.stderr
    import imageio.v2 as iio

    assert iio.get_reader(out / "v.mp4").count_frames() == 15  # 0.5 s at 30 frames/s
    assert json.loads((out / "run.json").read_text())["duration_s"] == 1.0


def test_run_rejects_bad_task_option(tmp_path):
    r = cli("run", SPEC, "--task", "slope", "--opt", "angel=9", "--duration", "0.1", "--out", tmp_path / "x")
    assert r.returncode == 2 and "angle" in r.stderr and "Traceback" not in r.stderr


def test_run_rejects_bad_neural_step(tmp_path):
    r = cli("run", SPEC, "--neural-dt", "0.3", "--duration", "0.1", "--out", tmp_path / "x")
    assert r.returncode == 2 and "whole number" in r.stderr


def test_variables_file_then_set(tmp_path):
    """--variables FILE sets values (recorded in run.json); --set overrides single ones; a bad file is
    reported without a traceback."""
    vf = tmp_path / "v.yaml"
    vf.write_text("variables:\n  d: 2.2\n  alpha: 0.4\n")
    out = tmp_path / "run"
    r = cli(
        "run",
        SPEC,
        "--task",
        "suspended",
        "--duration",
        "0.05",
        "--out",
        out,
        "--variables",
        vf,
        "--set",
        "alpha=0.5",
        "--no-progress",
    )
    assert r.returncode == 0, r.stderr
    v = json.loads((out / "run.json").read_text())["variables"]
    assert v["d"] == 2.2 and v["alpha"] == 0.5
    vf.write_text("d: fast\n")
    r = cli("run", SPEC, "--duration", "0.05", "--out", tmp_path / "run2", "--variables", vf)
    assert (
        r.returncode == 2
        and "v.yaml:1:4: d: expected a finite number" in r.stderr
        and "Traceback" not in r.stderr
    )
    vf.write_text("dd: 2.0\n")
    r = cli("run", SPEC, "--duration", "0.05", "--out", tmp_path / "run3", "--variables", vf)
    assert r.returncode == 2 and "did you mean 'd'" in r.stderr and "Traceback" not in r.stderr


def test_task_option_values_json_lists_and_words():
    from neurodsl.cli.args import parse_key_values
    from neurodsl.core.errors import SpecError

    got = parse_key_values(
        ["angle=9", "at=0.86,0,0.3611", "at2=[1, 2.5, 3]", "side=right", "on=true", "x=1e-3"]
    )
    assert got == {
        "angle": 9,
        "at": [0.86, 0.0, 0.3611],
        "at2": [1, 2.5, 3],
        "side": "right",
        "on": True,
        "x": 0.001,
    }
    assert parse_key_values(["name=a,b"]) == {"name": "a,b"}  # not numbers: a word
    assert parse_key_values(["a=.5", "b=5.", "c=+3"]) == {
        "a": 0.5,
        "b": 5.0,
        "c": 3.0,
    }  # numbers JSON refuses
    import pytest

    with pytest.raises(SpecError, match="KEY=VALUE"):
        parse_key_values(["angle"])
    with pytest.raises(SpecError, match="KEY=VALUE"):
        parse_key_values(["=3"])


def test_run_pendulum_aimed_with_a_list_option(tmp_path):
    """--opt at=x,y,z reaches the task (recorded in run.json); a malformed one is a clear error."""
    out = tmp_path / "p"
    r = cli(
        "run",
        SPEC,
        "--task",
        "pendulum",
        "--opt",
        "side=right",
        "--opt",
        "at=0.5,-0.105,0.3211",
        "--duration",
        "0.2",
        "--out",
        out,
        "--no-progress",
    )
    assert r.returncode == 0, r.stderr
    assert json.loads((out / "run.json").read_text())["task_params"] == {
        "side": "right",
        "at": [0.5, -0.105, 0.3211],
    }
    r = cli(
        "run", SPEC, "--task", "pendulum", "--opt", "at=0.5,0", "--duration", "0.2", "--out", tmp_path / "q"
    )
    assert r.returncode == 2 and "three numbers" in r.stderr and "Traceback" not in r.stderr


def test_run_with_a_ramp_records_it(tmp_path):
    out = tmp_path / "ramp"
    r = cli(
        "run",
        SPEC,
        "--task",
        "flat",
        "--duration",
        "1",
        "--out",
        out,
        "--ramp",
        "d:0.3s:1.0/s:2.4",
        "--record-every",
        "10",
        "--no-progress",
    )
    assert r.returncode == 0, r.stderr
    import numpy as np

    z = np.load(out / "traces.npz")
    d = z["scheduled"][:, list(z["scheduled_names"]).index("d")]
    meta = json.loads((out / "run.json").read_text())
    assert d[0] < d[-1] and meta["schedules"][0]["variable"] == "d"
    assert str(z["run_id"]) == meta["run_id"]


def test_a_set_that_reaches_nothing_is_refused(tmp_path):
    import re

    spec = tmp_path / "s.yaml"
    text = (ROOT / "networks" / "habu2019_cat.yaml").read_text()
    text = text.replace("../bodies/cat.yaml", str(ROOT / "bodies" / "cat.yaml")).replace(
        "interlimb/alpha_beta.yaml", str(ROOT / "networks" / "interlimb" / "alpha_beta.yaml")
    )
    text = re.sub(r"lambda: lam \* lam_", "lambda: lam_", text).replace(
        "  muscles:\n", '  muscles:\n    "*": {lambda: lam}\n', 1
    )
    spec.write_text(text)
    r = cli("run", spec, "--task", "flat", "--duration", "0.05", "--out", tmp_path / "o", "--set", "lam=0.8")
    assert r.returncode == 2 and "'lam' reaches nothing" in r.stderr and "'*.BRC'" in r.stderr
    assert "Traceback" not in r.stderr


def test_two_writers_of_one_out_and_bad_out_dirs(tmp_path):
    import os
    import subprocess
    import sys
    import time

    out = tmp_path / "same"
    args = [
        sys.executable,
        "-m",
        "neurodsl",
        "run",
        str(SPEC),
        "--task",
        "flat",
        "--duration",
        "3",
        "--out",
        str(out),
        "--no-progress",
    ]
    first = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    t0 = time.time()
    while not (out / ".neurodsl.lock").exists() and time.time() - t0 < 60:
        time.sleep(0.05)
    second = subprocess.run(args, capture_output=True, text=True)
    so, se = first.communicate(timeout=300)
    assert first.returncode == 0, se
    assert second.returncode == 2 and "another process is writing here" in second.stderr
    assert not (out / ".neurodsl.lock").exists()
    # an --out that is a file, and one in a read-only directory
    f = tmp_path / "file"
    f.write_text("x")
    r = cli("run", SPEC, "--duration", "0.05", "--out", f)
    assert r.returncode == 2 and "is a file, not a directory" in r.stderr
    ro = tmp_path / "ro"
    ro.mkdir()
    os.chmod(ro, 0o500)
    try:
        if os.access(ro, os.W_OK):  # root: permissions do not bind
            return
        r = cli("run", SPEC, "--duration", "0.05", "--out", ro / "x")
        assert r.returncode == 2 and "permission denied" in r.stderr and "Traceback" not in r.stderr
    finally:
        os.chmod(ro, 0o700)


def test_render_replays_a_run_directory(tmp_path):
    out = tmp_path / "run"
    r = cli(
        "run",
        SPEC,
        "--task",
        "flat",
        "--duration",
        "0.3",
        "--out",
        out,
        "--seed",
        "2",
        "--noise",
        "0.02",
        "--no-progress",
    )
    assert r.returncode == 0, r.stderr
    r = cli("render", out, "--out", out / "replay.gif")
    assert r.returncode == 0 and "the same trajectory as its traces" in r.stdout, r.stderr
    assert (out / "replay.gif").stat().st_size > 1000
    meta = json.loads((out / "run.json").read_text())
    meta["noise_rad"] = 0.05  # another start than the one recorded: refused, nothing written
    (out / "run.json").write_text(json.dumps(meta))
    r = cli("render", out, "--out", out / "other.gif")
    assert (
        r.returncode == 2
        and "does not give its recorded trajectory" in r.stderr
        and not (out / "other.gif").exists()
    )


def test_the_task_help_lists_every_task():
    """`neurodsl run --task`'s help is made from body/task_options.py:TASK_OPTIONS, so a new task
    shows up in it without an edit of the CLI."""
    import re

    from neurodsl.body.task_options import TASK_OPTIONS
    from neurodsl.cli.run import TASK_HELP

    assert all(t in TASK_HELP for t in TASK_OPTIONS)
    r = subprocess.run(
        [sys.executable, "-m", "neurodsl", "run", "--help"], capture_output=True, text=True, env=_wide()
    )
    text = re.sub(r"[\s│]+", " ", r.stdout)
    assert r.returncode == 0 and all(t in text for t in TASK_OPTIONS), text


def _wide():
    import os

    return {**os.environ, "COLUMNS": "200", "TERM": "dumb"}
