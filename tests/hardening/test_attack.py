"""Bad input as a careless or hostile user gives it, through the command line: every case ends with
a clear message and a non-zero exit — never a traceback, a hang, a crash, or exit 0 with a wrong
result — and leaves no partial output behind (``docs/design/reliability.md``)."""

import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import MARKIN, ROOT

HABU = ROOT / "networks" / "habu2019_cat.yaml"
TUNE = ROOT / "tunes" / "habu_walk_gated.yaml"


def _files(tmp: Path) -> dict[str, Path]:
    f = {}
    f["empty"] = tmp / "empty.yaml"
    f["empty"].write_text("")
    f["models_only"] = tmp / "models.yaml"
    f["models_only"].write_text("neurodsl: 1\n")
    f["garbage"] = tmp / "garbage.yaml"
    f["garbage"].write_bytes(os.urandom(4096))
    f["latin1"] = tmp / "latin1.yaml"
    f["latin1"].write_bytes("name: caf\xe9\n".encode("latin-1"))
    f["deep"] = tmp / "deep.yaml"
    f["deep"].write_text("a:\n" + "".join("  " * i + f"k{i}:\n" for i in range(1, 300)))
    f["bomb"] = tmp / "bomb.yaml"
    lines, prev = ['a: &a ["x","x","x","x","x","x","x","x","x"]'], "a"
    for n in "bcdefghij":
        lines.append(f"{n}: &{n} [" + ",".join([f"*{prev}"] * 9) + "]")
        prev = n
    f["bomb"].write_text("\n".join(lines) + "\n")
    f["big"] = tmp / "big.yaml"
    f["big"].write_text("neurodsl: 1\nmetadata: {notes: '" + "x" * (9 * 1024 * 1024) + "'}\n")
    f["injection"] = tmp / "inject.yaml"
    f["injection"].write_text(
        "neurodsl: 1\npopulations:\n  A: {model: markin_rg}\nsynapses:\n"
        "  - A -> A: __import__('os').system('touch pwned')\n"
    )
    f["file"] = tmp / "a_file"
    f["file"].write_text("x")
    f["badvars"] = tmp / "v.yaml"
    f["badvars"].write_text("variables: {d: fast}\n")
    f["badcheckpoint"] = tmp / "tunedir"
    f["badcheckpoint"].mkdir()
    (f["badcheckpoint"] / "checkpoint.npz").write_bytes(os.urandom(2000))
    f["notarun"] = tmp / "notarun"
    f["notarun"].mkdir()
    return f


CASES = [
    # (id, argv template, expected exit code, message substring)
    ("validate-empty", ["validate", "{empty}"], 2, "the file is empty"),
    ("validate-garbage", ["validate", "{garbage}"], 2, "not UTF-8 text"),
    ("validate-latin1", ["validate", "{latin1}"], 2, "not UTF-8 text"),
    ("validate-deep", ["validate", "{deep}"], 2, "nested"),
    ("validate-bomb", ["validate", "{bomb}"], 2, "alias"),
    ("validate-big", ["validate", "{big}"], 2, "larger than"),
    ("validate-injection", ["validate", "{injection}"], 2, "only calls of the built-in functions"),
    ("validate-missing", ["validate", "{tmp}/nope.yaml"], 2, "no such file"),
    ("validate-dir", ["validate", "{tmp}"], 2, "is a directory"),
    ("validate-kind", ["validate", "--kind", "netwrk", str(MARKIN)], 2, "did you mean 'network'"),
    ("schema-kind", ["schema", "bdy"], 2, "did you mean 'body'"),
    ("simulate-empty", ["simulate", "{models_only}", "--out", "{tmp}/o1"], 2, "no populations"),
    (
        "simulate-dur-nan",
        ["simulate", str(MARKIN), "--duration", "nan", "--out", "{tmp}/o2"],
        2,
        "--duration",
    ),
    (
        "simulate-dur-inf",
        ["simulate", str(MARKIN), "--duration", "inf", "--out", "{tmp}/o2"],
        2,
        "--duration",
    ),
    ("simulate-dur-neg", ["simulate", str(MARKIN), "--duration", "-1", "--out", "{tmp}/o2"], 2, "--duration"),
    (
        "simulate-dur-huge",
        ["simulate", str(MARKIN), "--duration", "1e9", "--out", "{tmp}/o2"],
        2,
        "more than",
    ),
    (
        "simulate-dur-unit",
        ["simulate", str(MARKIN), "--duration", "2 mV", "--out", "{tmp}/o2"],
        2,
        "expected time",
    ),
    (
        "simulate-dt-huge",
        ["simulate", str(MARKIN), "--dt", "1e6", "--duration", "1", "--out", "{tmp}/o2"],
        2,
        "longer than the run",
    ),
    ("simulate-dt-zero", ["simulate", str(MARKIN), "--dt", "0", "--out", "{tmp}/o2"], 2, "--dt"),
    (
        "simulate-substeps",
        ["simulate", str(MARKIN), "--substeps", "-3", "--out", "{tmp}/o2"],
        2,
        "--substeps",
    ),
    (
        "simulate-method",
        ["simulate", str(MARKIN), "--method", "rk5", "--out", "{tmp}/o2"],
        2,
        "did you mean 'rk4'",
    ),
    (
        "simulate-ivp-method",
        ["simulate", str(MARKIN), "--method", "solve_ivp:RK99", "--out", "{tmp}/o2"],
        2,
        "solve_ivp method",
    ),
    ("simulate-set-nan", ["simulate", str(MARKIN), "--set", "d=nan", "--out", "{tmp}/o2"], 2, "finite"),
    (
        "simulate-set-text",
        ["simulate", str(MARKIN), "--set", "d=fast", "--out", "{tmp}/o2"],
        2,
        "not a number",
    ),
    (
        "simulate-set-unknown",
        ["simulate", str(MARKIN), "--set", "dd=1", "--out", "{tmp}/o2"],
        2,
        "did you mean 'd'",
    ),
    ("simulate-set-form", ["simulate", str(MARKIN), "--set", "d", "--out", "{tmp}/o2"], 2, "NAME=VALUE"),
    (
        "simulate-vars",
        ["simulate", str(MARKIN), "--variables", "{badvars}", "--out", "{tmp}/o2"],
        2,
        "expected a",
    ),
    ("simulate-out-file", ["simulate", str(MARKIN), "--duration", "0.1", "--out", "{file}"], 2, "is a file"),
    (
        "run-angle-nan",
        ["run", str(HABU), "--task", "slope", "--opt", "angle=nan", "--out", "{tmp}/o3"],
        2,
        "finite",
    ),
    (
        "run-start-nan",
        ["run", str(HABU), "--task", "slope", "--opt", "start=nan", "--out", "{tmp}/o3"],
        2,
        "finite",
    ),
    (
        "run-angle-big",
        ["run", str(HABU), "--task", "slope", "--opt", "angle=80", "--out", "{tmp}/o3"],
        2,
        "less than or equal to 30",
    ),
    (
        "run-side",
        ["run", str(HABU), "--task", "pendulum", "--opt", "side=middle", "--out", "{tmp}/o3"],
        2,
        "'front' or 'right'",
    ),
    (
        "run-mass",
        ["run", str(HABU), "--task", "pendulum", "--opt", "mass=0", "--out", "{tmp}/o3"],
        2,
        "greater than 0",
    ),
    ("run-drop", ["run", str(HABU), "--task", "flat", "--opt", "drop=-1", "--out", "{tmp}/o3"], 2, "'drop'"),
    (
        "run-at",
        ["run", str(HABU), "--task", "pendulum", "--opt", "at=1,2", "--out", "{tmp}/o3"],
        2,
        "three numbers",
    ),
    ("compare-nothing", ["compare"], 2, "give network specs and --out"),
    ("study-missing", ["compare", "--study", "{tmp}/none.yaml", "--out", "{tmp}/o4"], 2, "no such file"),
    ("study-no-out", ["compare", "--study", str(ROOT / "studies" / "topologies.yaml")], 2, "give --out"),
    (
        "study-page-no-record",
        ["compare", "--study-page", "{tmp}", "--page", "{tmp}/p.md"],
        2,
        "no study.json",
    ),
    (
        "run-opt-unknown",
        ["run", str(HABU), "--task", "slope", "--opt", "angel=5", "--out", "{tmp}/o3"],
        2,
        "did you mean 'angle'",
    ),
    (
        "run-opt-form",
        ["run", str(HABU), "--task", "slope", "--opt", "angle", "--out", "{tmp}/o3"],
        2,
        "KEY=VALUE",
    ),
    ("run-task", ["run", str(HABU), "--task", "flying", "--out", "{tmp}/o3"], 2, "unknown task"),
    ("run-record-every", ["run", str(HABU), "--record-every", "0", "--out", "{tmp}/o3"], 2, "--record-every"),
    ("run-neural-dt", ["run", str(HABU), "--neural-dt", "0", "--out", "{tmp}/o3"], 2, "--neural-dt"),
    ("run-noise", ["run", str(HABU), "--noise", "-0.1", "--out", "{tmp}/o3"], 2, "--noise"),
    (
        "run-ramp",
        ["run", str(HABU), "--ramp", "d:2s:-1/s:2", "--out", "{tmp}/o3"],
        2,
        "rate must be a positive",
    ),
    ("run-ramp-var", ["run", str(HABU), "--ramp", "dd:2s:1/s:2", "--out", "{tmp}/o3"], 2, "did you mean 'd'"),
    ("run-video", ["run", str(HABU), "--video", "{tmp}/v.avi", "--out", "{tmp}/o3"], 2, ".mp4 or .gif"),
    (
        "run-method",
        ["run", str(HABU), "--method", "solve_ivp:LSODA", "--out", "{tmp}/o3"],
        2,
        "unknown method",
    ),
    ("summary-not-run", ["summary", "{notarun}"], 2, "not a run directory"),
    ("plot-not-run", ["plot", "{notarun}"], 2, "not a run directory"),
    ("sweep-values", ["sweep", str(MARKIN), "--variable", "d", "--values", "1:2:abc"], 2, "--values"),
    ("sweep-values-nan", ["sweep", str(MARKIN), "--variable", "d", "--values", "nan,1"], 2, "finite"),
    ("sweep-variable", ["sweep", str(MARKIN), "--variable", "dd", "--values", "1,2"], 2, "did you mean 'd'"),
    ("tune-generations", ["tune", str(TUNE), "--out", "{tmp}/t1", "--generations", "-1"], 2, "--generations"),
    ("tune-workers", ["tune", str(TUNE), "--out", "{tmp}/t1", "--workers", "0"], 2, "--workers"),
    (
        "tune-scheduler",
        ["tune", str(TUNE), "--out", "{tmp}/t1", "--scheduler", "notanaddress"],
        2,
        "not a scheduler address",
    ),
    ("tune-resume-garbage", ["tune", "--resume", "{badcheckpoint}"], 2, "not a readable neurodsl checkpoint"),
    ("tune-resume-missing", ["tune", "--resume", "{notarun}"], 2, "no checkpoint.npz"),
    (
        "tune-apply-missing",
        ["tune", "--apply", "{notarun}", "--to", "{tmp}/x.yaml"],
        2,
        "no best.yaml (not a finished tuning directory)",
    ),
    ("experiment-unknown", ["experiment", "run", "slop", "--out", "{tmp}/e1"], 2, "did you mean 'slope'"),
    (
        "experiment-workers",
        ["experiment", "run", "slope", "--out", "{tmp}/e1", "--workers", "0"],
        2,
        "--workers",
    ),
    ("render-not-run", ["render", "{notarun}", "--out", "{tmp}/x.mp4"], 2, "not a run directory"),
    ("compare-task", ["compare", str(MARKIN), "--task", "walk", "--out", "{tmp}/c1"], 2, "unknown task"),
    ("unknown-command", ["simulat", str(MARKIN)], 2, ""),
]


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("attack")
    return tmp, _files(tmp)


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_bad_input_gets_a_clear_error(files, case, capsys, monkeypatch):
    from neurodsl.cli import main

    tmp, f = files
    name, argv, code, msg = case
    monkeypatch.chdir(tmp)
    args = [a.format(tmp=tmp, **f) for a in argv]
    with pytest.raises(SystemExit) as e:
        main(args)
    out = capsys.readouterr()
    assert e.value.code == code, (out.out, out.err)
    assert "Traceback" not in out.err and "Traceback" not in out.out
    assert msg in out.err + out.out, out.err
    assert not (tmp / "pwned").exists()
    for d in ("o1", "o2", "o3", "t1", "e1", "c1"):  # a refused command writes nothing
        assert not (tmp / d / "traces.npz").exists() and not (tmp / d / "checkpoint.npz").exists()


def test_a_killed_tune_leaves_no_worker_behind(tmp_path):
    """kill -9 of ``neurodsl tune`` with a process pool: its workers end within seconds."""
    spec = tmp_path / "t.yaml"
    spec.write_text(
        TUNE.read_text()
        .replace("../networks", str(ROOT / "networks"))
        .replace("generations: 30", "generations: 50")
    )
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "neurodsl",
            "tune",
            str(spec),
            "--out",
            str(tmp_path / "o"),
            "--workers",
            "2",
            "--no-progress",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    import time

    children: set[int] = set()
    t0 = time.time()
    while time.time() - t0 < 60 and len(children) < 2:
        time.sleep(0.2)
        children = (
            {int(p) for p in Path(f"/proc/{proc.pid}/task/{proc.pid}/children").read_text().split()}
            if Path(f"/proc/{proc.pid}/task/{proc.pid}/children").exists()
            else set()
        )
    assert children, "the tuner started no workers"
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    t0 = time.time()
    alive = lambda p: Path(f"/proc/{p}").exists() and "zombie" not in Path(f"/proc/{p}/status").read_text()  # noqa: E731
    while time.time() - t0 < 10 and any(alive(p) for p in children):
        time.sleep(0.2)
    assert not any(alive(p) for p in children)
