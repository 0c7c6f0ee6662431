"""Reading the files a command is pointed at: regular files only, bounded by the bytes actually read.

Every file neurodsl reads on a user's behalf — a spec, a file a spec names (an include, a state
file, a network), a record (``history.csv``, ``best.yaml``, ``run.json``), a checkpoint — goes
through :func:`read_regular`.  It refuses what is not a regular file before opening it for reading
data (a device such as ``/dev/zero`` or ``/dev/urandom``, a FIFO, a socket, a directory; a symbolic
link counts as what it points at), opens it without blocking, checks again on the open file, and
stops at ``limit + 1`` bytes: a limit that holds whatever ``stat`` says (0 for ``/proc`` files),
however the file grows while it is read.  A refusal is a :class:`~neurodsl.core.errors.SpecError`
naming the path, never quoting the file.
"""

from __future__ import annotations

import json
import os
import stat
from pathlib import Path

from .errors import Diagnostic, SpecError

__all__ = [
    "read_regular",
    "check_regular",
    "read_text_regular",
    "read_json_record",
    "MB",
    "MAX_RECORD_BYTES",
    "MAX_PAGE_BYTES",
]

MB = 1024 * 1024
#: the largest JSON record read (run.json, results.json, study.json, history.json)
MAX_RECORD_BYTES = 256 * MB
#: the largest docs page a command rewrites
MAX_PAGE_BYTES = 8 * MB
_CHUNK = 1 << 20


def _kind(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a directory"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISFIFO(mode):
        return "a FIFO (named pipe)"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def _refuse(p: Path, what: str, why: str) -> SpecError:
    return SpecError(Diagnostic(f"{why}, not {what}: not read", str(p)))


def check_regular(path: str | Path, what: str = "a file neurodsl reads") -> Path:
    """``path`` if it names a regular file (after symbolic links); else a :class:`SpecError`."""
    p = Path(path)
    try:
        st = os.stat(p)
    except FileNotFoundError:
        raise SpecError(Diagnostic(f"no such file: {p}", str(p))) from None
    except NotADirectoryError:
        raise SpecError(Diagnostic(f"no such file: {p} (a part of the path is a file)", str(p))) from None
    except OSError as e:
        raise SpecError(Diagnostic(f"cannot read file: {e.strerror}", str(p))) from None
    if stat.S_ISDIR(st.st_mode):
        raise SpecError(Diagnostic(f"is a directory, not {what}", str(p)))
    if not stat.S_ISREG(st.st_mode):
        raise _refuse(p, what, f"is {_kind(st.st_mode)}")
    return p


def read_regular(path: str | Path, limit: int, what: str = "a file neurodsl reads") -> bytes:
    """The bytes of the regular file ``path``, at most ``limit`` of them (see the module doc)."""
    p = check_regular(path, what)
    try:
        fd = os.open(p, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_NOCTTY", 0))
    except OSError as e:
        raise SpecError(Diagnostic(f"cannot read file: {e.strerror}", str(p))) from None
    try:
        mode = os.fstat(fd).st_mode
        if not stat.S_ISREG(mode):  # replaced between the check and the open
            raise _refuse(p, what, f"is {_kind(mode)}")
        chunks, n = [], 0
        while n <= limit:
            b = os.read(fd, min(_CHUNK, limit + 1 - n))
            if not b:
                break
            chunks.append(b)
            n += len(b)
    except OSError as e:
        raise SpecError(Diagnostic(f"cannot read file: {e.strerror}", str(p))) from None
    finally:
        os.close(fd)
    if n > limit:
        size = f"{limit // MB} MB" if limit >= MB else f"{limit:,} bytes"
        raise SpecError(
            Diagnostic(f"the file is larger than the {size} {what} may be: not read", str(p), 1, 1)
        )
    return b"".join(chunks)


def read_text_regular(path: str | Path, limit: int, what: str = "a file neurodsl reads") -> str:
    """:func:`read_regular` as UTF-8 text (bytes that are not UTF-8 are a located error)."""
    raw = read_regular(path, limit, what)
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as e:
        good = raw[: e.start].decode("utf-8", errors="replace")
        line = good.count("\n") + 1
        col = len(good) - (good.rfind("\n") + 1) + 1
        raise SpecError(
            Diagnostic(
                f"not UTF-8 text: byte 0x{raw[e.start]:02x} cannot be decoded (save the file as UTF-8)",
                str(path),
                line,
                col,
            )
        ) from None


def read_json_record(path: str | Path, what: str = "a JSON record", limit: int = MAX_RECORD_BYTES):
    """The JSON of a record neurodsl wrote (a regular file, at most ``limit``); a :class:`SpecError`
    naming the file if it is not JSON."""
    text = read_text_regular(path, limit, what)
    try:
        return json.loads(text)
    except (ValueError, RecursionError) as e:
        raise SpecError(Diagnostic(f"not {what}: not JSON ({e})", str(path))) from None
