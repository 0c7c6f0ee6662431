"""The tracebacks left (issue 20, item 10), each now a clear message and exit 2."""

import json
import shutil

import pytest
from conftest import MARKIN, ROOT

TINY = f"""neurodsl_tune: 1
network: {MARKIN}
parameters: {{d: [0.5, 3.0]}}
optimizer: {{method: ga, population: 4, generations: 1, seed: 1}}
task: {{name: network, duration: 1 s}}
fitness:
  period: {{population: RG-F, target: 0.8 s, transient: 0.2 s, weight: 1}}
"""


@pytest.fixture(scope="module")
def made(tmp_path_factory):
    """A finished tiny tuning run and a short standalone run."""
    from neurodsl.cli import main
    from neurodsl.tune.run import run_tuning

    d = tmp_path_factory.mktemp("tb")
    (d / "tiny.yaml").write_text(TINY)
    run_tuning(d / "tiny.yaml", d / "tune", workers=1, progress=False, plot=False)
    main(["simulate", str(MARKIN), "--duration", "2", "--out", str(d / "run")])
    (d / "afile").write_text("x")
    (d / "empty.yaml").write_text("")
    return d


def _garbage_history(d):
    shutil.copytree(d / "tune", d / "tune_bad", dirs_exist_ok=True)
    (d / "tune_bad" / "history.json").write_text("{garbage")
    return d / "tune_bad"


def _empty_state(d):
    import numpy as np

    from neurodsl.core.npzsafe import content_hash

    shutil.copytree(d / "tune", d / "tune_empty", dirs_exist_ok=True)
    with np.load(d / "tune" / "checkpoint.npz") as z:
        files = {k: z[k] for k in z.files}
    meta = json.loads(str(files["meta"]))
    files["meta"] = np.array(json.dumps(dict(meta, optimizer_state={})))
    files["digest"] = np.array(content_hash(files))
    np.savez(d / "tune_empty" / "checkpoint.npz", **files)
    return d / "tune_empty"


CASES = [
    ("tune --out a file", lambda d: ["tune", d / "tiny.yaml", "--out", d / "afile"], "is a file"),
    (
        "tune --out unwritable",
        lambda d: ["tune", d / "tiny.yaml", "--out", "/proc/neurodsl"],
        "cannot create",
    ),
    ("graph of an empty file", lambda d: ["graph", d / "empty.yaml", "-o", d / "g.svg"], "nothing to draw"),
    ("plot --window -1", lambda d: ["plot", d / "run", "--window", "-1"], "--window: must be > 0 s"),
    ("plot of garbage history.json", lambda d: ["plot", _garbage_history(d)], "not a tuning history"),
    (
        "run --opt posture=5",
        lambda d: ["run", ROOT / "networks/habu2019_cat.yaml", "--opt", "posture=5", "--out", d / "o"],
        "'posture' is a mapping",
    ),
    (
        "optimiser state {}",
        lambda d: ["tune", "--resume", _empty_state(d)],
        "optimiser state cannot be restored",
    ),
    (
        "study page to a missing page",
        lambda d: [
            "compare",
            "--study-page",
            ROOT / "records/studies/topologies",
            "--page",
            d / "missing.md",
        ],
        "no such file",
    ),
]


@pytest.mark.parametrize("name, argv, msg", CASES, ids=[c[0] for c in CASES])
def test_no_traceback(made, name, argv, msg, capsys):
    from neurodsl.cli import main

    with pytest.raises(SystemExit) as e:
        main([str(a) for a in argv(made)])
    out = capsys.readouterr()
    assert e.value.code == 2 and "Traceback" not in out.err, out.err
    assert msg in out.err, out.err
