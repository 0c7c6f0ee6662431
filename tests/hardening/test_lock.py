"""The output lock cannot be held by two writers (issue 20, item 5): an empty or unparseable
``.neurodsl.lock`` that another writer has just created and not yet filled was taken as stale and
deleted.  The lock is now an exclusive ``flock`` on the file: held from the moment it is created."""

import json
import multiprocessing as mp
import os
import subprocess
import sys
import time

import pytest
from conftest import MARKIN

from neurodsl.core.errors import SpecError
from neurodsl.core.outputs import LOCK_NAME, claim

HOLD = """
import fcntl, os, sys, time
fd = os.open(sys.argv[1], os.O_RDWR | os.O_CREAT, 0o644)
fcntl.flock(fd, fcntl.LOCK_EX)
os.write(fd, sys.argv[2].encode())
print("held", flush=True)
time.sleep(60)
"""


@pytest.fixture
def holder(tmp_path):
    """Another process that holds ``out/.neurodsl.lock`` with the given content (none: empty)."""
    procs = []

    def hold(content: str = ""):
        out = tmp_path / "out"
        out.mkdir(exist_ok=True)
        p = subprocess.Popen(
            [sys.executable, "-c", HOLD, str(out / LOCK_NAME), content], stdout=subprocess.PIPE, text=True
        )
        assert p.stdout.readline().strip() == "held"
        procs.append(p)
        return out

    yield hold
    for p in procs:
        p.kill()
        p.wait()


@pytest.mark.parametrize("content", ["", "{garb", '{"pid": 999999999, "host": "elsewhere"}'])
def test_a_lock_being_written_is_not_taken(holder, content):
    out = holder(content)
    with pytest.raises(SpecError, match="another process is writing here"):
        with claim(out):
            pass
    assert (out / LOCK_NAME).exists()  # not deleted


@pytest.mark.parametrize("content", ["", "{garb", '{"pid": 999999999, "host": "elsewhere"}'])
def test_a_lock_nobody_holds_is_taken_over(tmp_path, content):
    out = tmp_path / "out"
    out.mkdir()
    (out / LOCK_NAME).write_text(content)
    with claim(out, "test") as d:
        info = json.loads((d / LOCK_NAME).read_text())
        assert info["pid"] == os.getpid() and info["what"] == "test"
    assert not (out / LOCK_NAME).exists()


def _writer(out, start, results):
    start.wait()
    try:
        with claim(out, "racer"):
            inside = out / "inside"
            fd = os.open(inside, os.O_CREAT | os.O_EXCL | os.O_WRONLY)  # fails if another is inside
            time.sleep(0.05)
            os.close(fd)
            inside.unlink()
        results.put("wrote")
    except SpecError:
        results.put("refused")
    except FileExistsError:
        results.put("two writers")


def test_racing_writers_never_hold_it_together(tmp_path):
    ctx = mp.get_context("fork")
    out = tmp_path / "out"
    out.mkdir()
    got = []
    for _ in range(5):
        start, results = ctx.Event(), ctx.Queue()
        procs = [ctx.Process(target=_writer, args=(out, start, results)) for _ in range(8)]
        for p in procs:
            p.start()
        start.set()
        for p in procs:
            p.join(30)
        got += [results.get(timeout=5) for _ in procs]
    assert "two writers" not in got and "wrote" in got


def test_the_cli_says_who_holds_it(holder, capsys):
    from neurodsl.cli import main

    out = holder(json.dumps({"pid": 12345, "host": "h", "what": "neurodsl tune", "since": "now"}))
    with pytest.raises(SystemExit) as e:
        main(["simulate", str(MARKIN), "--duration", "0.1", "--out", str(out)])
    err = capsys.readouterr().err
    assert e.value.code == 2 and "(neurodsl tune, pid 12345 on h, since now)" in err, err
