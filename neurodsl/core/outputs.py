"""Writing outputs safely: one writer per output directory, every file written whole, clear errors.

:func:`claim` takes a directory for one process for as long as it writes there: the lock file
``.neurodsl.lock`` held with an exclusive ``flock`` (the system drops it when its holder ends, however
it ends) and naming the process and host.  A second writer is refused as long as the first holds
it — also in the moment between taking the lock and writing its name into the file, so an empty or
half-written lock cannot be taken as stale — with a message naming the first; a lock file nobody
holds (left by a process that died) is taken over.  :func:`write_atomic` writes a file so that
readers see the old version or the new one, never a part (a temporary file in the same directory,
fsync, ``os.replace``); a full disk or a read-only
directory is a :class:`~neurodsl.core.errors.SpecError` naming the path, and no temporary file is
left behind.  :func:`new_run_id` makes the id that a run writes into each of its files, so that
readers can tell files of two runs apart.
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import io
import json
import os
import socket
import time
import uuid
from pathlib import Path
from typing import Iterator

from .errors import SpecError

__all__ = [
    "claim",
    "write_atomic",
    "save_figure",
    "small_png",
    "record_json",
    "new_run_id",
    "ensure_dir",
    "LOCK_NAME",
]

LOCK_NAME = ".neurodsl.lock"


def new_run_id() -> str:
    """A fresh id for one run (time-ordered, unique across processes and hosts)."""
    return time.strftime("%Y%m%dT%H%M%S") + "-" + uuid.uuid4().hex[:12]


def _os_error(path: Path, e: OSError, doing: str) -> SpecError:
    why = {
        errno.ENOSPC: "the disk is full",
        errno.EDQUOT: "the disk quota is exceeded",
        errno.EROFS: "the file system is read-only",
        errno.EACCES: "permission denied",
        errno.EPERM: "permission denied",
        errno.ENOTDIR: "a part of the path is a file, not a directory",
        errno.EEXIST: "it exists and is not a directory",
    }.get(e.errno, e.strerror or str(e))
    return SpecError(f"{path}: cannot {doing}: {why}")


def ensure_dir(d: str | Path) -> Path:
    """``d`` as an existing directory (created with its parents); a clear error if it cannot be."""
    d = Path(d)
    if d.exists() and not d.is_dir():
        raise SpecError(f"{d}: exists and is a file, not a directory; choose another output directory")
    try:
        d.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise _os_error(d, e, "create the output directory") from None
    return d


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


#: the output directories this process holds: lock path -> open descriptor (holding the flock)
_HELD: dict[str, int] = {}


def _info(fd: int) -> dict:
    """What a lock file says about its holder (``{}`` if it says nothing readable yet)."""
    try:
        os.lseek(fd, 0, os.SEEK_SET)
        other = json.loads(os.read(fd, 4096) or b"{}")
    except (OSError, ValueError):
        return {}
    return other if isinstance(other, dict) else {}


def _refused(d: Path, other: dict) -> SpecError:
    who = (
        f"{other.get('what', 'a run')}, pid {other.get('pid')} on {other.get('host')}, "
        f"since {other.get('since')}"
        if other
        else "a process that has just taken it and not yet said which"
    )
    return SpecError(
        f"{d}: another process is writing here ({who}); wait for it or choose another output directory"
    )


def _take(lock: Path, d: Path, me: dict) -> int:
    """An open descriptor of ``lock`` holding its exclusive ``flock``, with ``me`` written in."""
    for _ in range(20):
        try:
            fd = os.open(lock, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as e:
            raise _os_error(d, e, "write into the output directory") from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:  # held: by a live process, whatever the file says so far
            other = _info(fd)
            os.close(fd)
            raise _refused(d, other) from None
        try:
            same = os.fstat(fd).st_ino == os.stat(lock).st_ino
        except FileNotFoundError:
            same = False
        if not same:  # its holder removed it as we opened it: take the file now at the path
            os.close(fd)
            continue
        other = _info(fd)
        if (  # a lock of an earlier neurodsl (no flock) whose writer still runs on this host
            other.get("host") == me["host"]
            and isinstance(other.get("pid"), int)
            and other["pid"] != me["pid"]
            and _alive(other["pid"])
        ):
            os.close(fd)
            raise _refused(d, other)
        os.ftruncate(fd, 0)
        os.lseek(fd, 0, os.SEEK_SET)
        os.write(fd, json.dumps(me).encode())
        os.fsync(fd)
        return fd
    raise SpecError(f"{d}: could not take the output directory")  # pragma: no cover - a race lost 20 times


@contextlib.contextmanager
def claim(d: str | Path, what: str = "run") -> Iterator[Path]:
    """Hold the output directory ``d`` for this process while the block runs (see the module doc)."""
    d = ensure_dir(d)
    lock = d / LOCK_NAME
    key = str(lock.resolve())
    if key in _HELD:  # this process holds it already (a save inside a claimed run)
        yield d
        return
    me = {
        "pid": os.getpid(),
        "host": socket.gethostname(),
        "what": what,
        "since": time.strftime("%Y-%m-%dT%H:%M:%S"),
    }
    fd = _HELD[key] = _take(lock, d, me)
    try:
        yield d
    finally:
        del _HELD[key]
        with contextlib.suppress(OSError):
            lock.unlink()  # while still held: a writer that opened it meanwhile sees it replaced
        os.close(fd)


def write_atomic(path: str | Path, data: bytes | str) -> Path:
    """Write ``data`` to ``path`` whole or not at all (see the module doc)."""
    path = Path(path)
    if isinstance(data, str):
        data = data.encode("utf-8")
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    try:
        with open(tmp, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except OSError as e:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise _os_error(path, e, "write") from None
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise
    return path


def record_json(doc: dict, default=str) -> str:
    """A record as JSON that reads and diffs line by line: the top-level keys one per line, a list of
    records (an experiment's runs) one record per line, small values inline."""
    out = []
    for k, v in doc.items():
        key = json.dumps(k)
        if isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            rows = ",\n  ".join(json.dumps(x, separators=(",", ":"), default=default) for x in v)
            out.append(f" {key}: [\n  {rows}\n ]")
        else:
            out.append(f" {key}: " + json.dumps(v, separators=(", ", ": "), default=default))
    return "{\n" + ",\n".join(out) + "\n}\n"


def save_figure(fig, path: str | Path, **savefig_kw) -> Path:
    """Save a Matplotlib figure whole or not at all: rendered in memory, then :func:`write_atomic`
    (the format from the suffix of ``path``, as ``Figure.savefig`` would choose it).  A PNG is
    stored as a 256-colour palette image (:func:`small_png`): a figure's flat colours and
    anti-aliased lines survive, at about a quarter of the bytes of Matplotlib's RGBA output."""
    path = Path(path)
    buf = io.BytesIO()
    fmt = path.suffix.lstrip(".").lower() or "png"
    fig.savefig(buf, format=fmt, **savefig_kw)
    data = buf.getvalue()
    return write_atomic(path, small_png(data) if fmt == "png" else data)


def small_png(data: bytes) -> bytes:
    """A PNG re-encoded as an optimised 256-colour palette image (no dithering; transparency kept)."""
    from PIL import Image

    with Image.open(io.BytesIO(data)) as im:
        q = im.convert("RGBA").quantize(256, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE)
    out = io.BytesIO()
    q.save(out, format="PNG", optimize=True)
    return out.getvalue()
