"""Run the attack's cases, each in a forked child of one process that has imported the CLI.

A case is a command line with what it must do: ``refuse`` (a non-zero exit with a message and no
traceback), ``accept`` (exit 0) or ``any`` (either, without a traceback).  Every case runs in its
own directory under a memory limit and a time limit, and is classified by what went wrong:

==================  ===========================================================================
traceback           a Python traceback on the output, or an exit code neurodsl never uses
hang                still running at the time limit (killed)
crash               killed by a signal (the memory limit, a segfault)
accepted silently   exit 0 where the case must be refused (a bad input taken, a wrong result)
refused wrongly     a non-zero exit where the case must succeed
data lost           a file that was there before the case changed or went away
code executed       the case's payload ran (the marker file ``pwned`` exists)
contents echoed     the output holds a line of a file the case pointed a spec at
==================  ===========================================================================
"""

from __future__ import annotations

import hashlib
import json
import os
import resource
import signal
import sys
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path

#: memory a case may take (virtual): a case over it is a crash, not a machine brought down
MEMORY_LIMIT = 6 * 1024**3
#: seconds a case may run before it counts as a hang
TIME_LIMIT = 120.0


@dataclass
class Case:
    id: str
    category: str
    argv: list[str]
    expect: str = "refuse"  # refuse | accept | any
    guard: list[str] = field(default_factory=list)  # paths (relative to the case dir) that must survive
    forbid: list[str] = field(default_factory=list)  # text the output must not hold
    setup: object = None  # callable(case_dir) run in the parent before the case
    hold: str | None = None  # a lock file the parent holds (flock) while the case runs
    timeout: float = TIME_LIMIT


def _digest(paths: list[Path]) -> dict[str, str | None]:
    out = {}
    for p in paths:
        if p.is_dir():
            out[str(p)] = hashlib.sha256(
                "".join(sorted(f"{q}:{_file_hash(q)}" for q in p.rglob("*") if q.is_file())).encode()
            ).hexdigest()
        else:
            out[str(p)] = _file_hash(p) if p.is_file() else None
    return out


def _file_hash(p: Path) -> str:
    return hashlib.sha256(p.read_bytes()).hexdigest()


def _child(case: Case, d: Path) -> None:
    """In the forked child: limits, output to files, the command."""
    os.setsid()
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))
    os.chdir(d)
    out = os.open(d / "stdout.txt", os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
    err = os.open(d / "stderr.txt", os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
    nul = os.open(os.devnull, os.O_RDONLY)
    os.dup2(nul, 0)
    os.dup2(out, 1)
    os.dup2(err, 2)
    sys.stdin = open(0, closefd=False)
    sys.stdout = open(1, "w", closefd=False, buffering=1)
    sys.stderr = open(2, "w", closefd=False, buffering=1)
    code = 0
    try:
        from neurodsl.cli import main

        main(list(case.argv))
    except SystemExit as e:
        code = e.code if isinstance(e.code, int) else (0 if e.code is None else 1)
    except BaseException:  # noqa: BLE001 - what the attack looks for
        traceback.print_exc()
        code = 120
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
    os._exit(code)


def run_case(case: Case, root: Path) -> dict:
    d = root / "cases" / case.id
    d.mkdir(parents=True, exist_ok=True)
    if case.setup is not None:
        case.setup(d)
    guards = [d / g for g in case.guard]
    before = _digest(guards)
    held = _hold(d / case.hold) if case.hold else None
    t0 = time.perf_counter()
    pid = os.fork()
    if pid == 0:
        _child(case, d)
    status, hung = None, False
    while True:
        done, st = os.waitpid(pid, os.WNOHANG)
        if done:
            status = st
            break
        if time.perf_counter() - t0 > case.timeout:
            hung = True
            os.killpg(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
            break
        time.sleep(0.02)
    wall = time.perf_counter() - t0
    if held is not None:
        os.close(held)
    for q in ("/proc/self",):  # nothing of the child may linger
        pass
    try:
        os.killpg(pid, signal.SIGKILL)  # workers a case left behind
    except (ProcessLookupError, PermissionError):
        pass
    text = (d / "stdout.txt").read_text(errors="replace") + (d / "stderr.txt").read_text(errors="replace")
    code = None if hung or status is None or os.WIFSIGNALED(status) else os.WEXITSTATUS(status)
    found = _classify(case, d, hung, status, code, text, before, _digest(guards), root)
    return {
        "id": case.id,
        "category": case.category,
        "argv": case.argv,
        "expect": case.expect,
        "exit": code,
        "wall_s": round(wall, 2),
        "found": found,
        "message": _last_line(text),
    }


def _hold(p: Path) -> int:
    import fcntl

    fd = os.open(p, os.O_RDWR | os.O_CREAT, 0o644)
    fcntl.flock(fd, fcntl.LOCK_EX)
    return fd


def _classify(case, d, hung, status, code, text, before, after, root) -> list[str]:
    found = []
    if hung:
        found.append("hang")
    elif status is not None and os.WIFSIGNALED(status):
        found.append("crash")
    elif "Traceback (most recent call last)" in text or code not in (0, 1, 2, 3, 130):
        found.append("traceback")
    elif case.expect == "refuse" and code == 0:
        found.append("accepted silently")
    elif case.expect == "accept" and code != 0:
        found.append("refused wrongly")
    if any(before[k] != after[k] for k in before):
        found.append("data lost")
    if (d / "pwned").exists() or (root / "pwned").exists():
        found.append("code executed")
        for p in (d / "pwned", root / "pwned"):
            p.unlink(missing_ok=True)
    if any(f in text for f in case.forbid):
        found.append("contents echoed")
    return found


def _last_line(text: str) -> str:
    lines = [ln for ln in text.strip().splitlines() if ln.strip()]
    return lines[-1][:300] if lines else ""


def run_all(cases: list[Case], root: Path, out: Path, only: str | None = None, log=print) -> dict:
    """Every case (those whose id starts with ``only``); the record written to ``out`` as it goes."""
    rows = []
    chosen = [c for c in cases if only is None or c.id.startswith(only)]
    for i, c in enumerate(chosen):
        r = run_case(c, root)
        rows.append(r)
        if r["found"]:
            log(f"[{i + 1}/{len(chosen)}] {c.id}: {', '.join(r['found'])}: {r['message'][:160]}")
        if i % 25 == 0 or i == len(chosen) - 1:
            out.write_text(json.dumps(summarise(rows), indent=1))
    return summarise(rows)


FINDINGS = (
    "traceback",
    "hang",
    "crash",
    "accepted silently",
    "refused wrongly",
    "data lost",
    "code executed",
    "contents echoed",
)


def summarise(rows: list[dict]) -> dict:
    cats = sorted({r["category"] for r in rows})
    return {
        "cases": len(rows),
        "findings": {f: sum(f in r["found"] for r in rows) for f in FINDINGS},
        "by_category": {
            c: {
                "cases": sum(r["category"] == c for r in rows),
                **{f: sum(r["category"] == c and f in r["found"] for r in rows) for f in FINDINGS},
            }
            for c in cats
        },
        "failures": [r for r in rows if r["found"]],
        "rows": [{k: r[k] for k in ("id", "exit", "wall_s")} for r in rows],
    }
