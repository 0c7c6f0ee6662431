"""A protocol per kind of perturbation: the table names real tasks and figures, the layer's other
modules never branch on a task's name, and a run's result is a typed record with a status that
reads back from its line in runs.jsonl (one written before runs had a status too)."""

import ast
from pathlib import Path

import pytest

from neurodsl.body.task_options import TASK_OPTIONS
from neurodsl.experiments import protocols
from neurodsl.experiments.figures import TASK_FIGURES
from neurodsl.experiments.job import STATUSES, RunResult
from neurodsl.experiments.spec import AIMED_TASKS

EXPERIMENTS = Path(protocols.__file__).parent


def test_the_table_names_tasks_and_figures():
    assert set(protocols.PROTOCOLS) <= set(TASK_OPTIONS)
    for name, p in protocols.PROTOCOLS.items():
        assert set(p.figures) <= set(TASK_FIGURES), name
        assert p.doc, name
    assert AIMED_TASKS == protocols.aimed_tasks() == ("pendulum", "step")
    assert protocols.protocol("flat") is protocols.PLAIN and not protocols.PLAIN.aimed


def test_no_module_but_the_protocols_branches_on_a_task_name():
    """A new kind of perturbation is one entry in PROTOCOLS: runner, worker, plan, figures and
    report hold no task name (the tasks' options are the body's, task_options.py)."""
    bad = []
    for f in EXPERIMENTS.glob("*.py"):
        if f.name in ("protocols.py", "spec.py"):  # spec.py: the file format's examples in its docs
            continue
        tree = ast.parse(f.read_text(encoding="utf-8"))
        docs = {
            id(n.body[0].value)
            for n in ast.walk(tree)
            if isinstance(n, (ast.Module, ast.FunctionDef, ast.ClassDef))
            and n.body
            and isinstance(n.body[0], ast.Expr)
        }
        for n in ast.walk(tree):
            if isinstance(n, ast.Constant) and n.value in TASK_OPTIONS and id(n) not in docs:
                bad.append(f"{f.name}:{n.lineno}: {n.value!r}")
    assert not bad, bad


def test_a_result_is_a_record_with_a_status():
    r = RunResult("a/s0", "failed", "too slow", metrics={"speed_mps": 0.05}, speed_mps=0.05, wall_s=1.5)
    rec = r.record()
    assert rec["status"] == "failed" and rec["success"] is False and rec["why"] == "too slow"
    assert RunResult.from_record(rec) == r
    e = RunResult.failure("b/s0", "error", "error", "NumericError: boom", wall_s=0.2)
    assert e.record() == {
        "id": "b/s0",
        "status": "error",
        "success": False,
        "why": "error",
        "error": "NumericError: boom",
        "wall_s": 0.2,
    }
    assert RunResult.from_record(e.record()) == e
    with pytest.raises(ValueError, match="unknown run status"):
        RunResult("c", "maybe")
    assert set(STATUSES) == {"ok", "failed", "error", "unaimed"}


@pytest.mark.parametrize(
    "old, status",
    [
        ({"id": "x", "success": True, "why": "ok", "metrics": {}, "speed_mps": 0.4}, "ok"),
        ({"id": "x", "success": False, "why": "fell at 2.00 s (rolled over)", "metrics": {}}, "failed"),
        ({"id": "x", "error": "E: e", "success": False, "why": "error", "wall_s": 0.1}, "error"),
        ({"id": "x", "success": False, "why": "not aimed", "error": "no cycle"}, "unaimed"),
    ],
)
def test_a_record_of_before_the_status_reads_back(old, status):
    assert RunResult.from_record(old).status == status
