"""NumPy archives (``.npz``) read member by member within declared limits, and their content hash.

``numpy.load`` trusts what an archive declares: a member of 7 MB deflated may declare 7.2 GB, a
header may declare a shape of 10⁹ elements over a few bytes of data, and both are allocated before
a byte is checked.  :func:`read_npz` reads a regular file of at most ``max_bytes``
(:func:`neurodsl.core.files.read_regular`), refuses an archive whose members declare more than
``max_bytes`` in all or are more than ``max_members``, parses each member's ``.npy`` header first
(no object arrays: nothing is unpickled) and refuses a header whose shape does not fit the bytes
the member declares, then reads exactly those bytes (the zip's CRC is checked at the end of each).
:func:`check_npz` does the same checks without reading the data (for archives read lazily).

:func:`content_hash` is the SHA-256 of an archive's arrays (names, types, shapes, bytes), so
that a writer can store it beside them (the member :data:`DIGEST`) and a reader tell a file that
was written whole from one that was changed afterwards.
"""

from __future__ import annotations

import hashlib
import io
import math
import zipfile
from pathlib import Path

import numpy as np

from .errors import SpecError
from .files import check_regular, read_regular

__all__ = ["read_npz", "check_npz", "content_hash", "DIGEST"]

#: the member that holds the content hash of the others
DIGEST = "digest"


def _bad(p: Path, what: str, msg: str) -> SpecError:
    return SpecError(f"{p}: not a readable {what} ({msg})")


def _members(zf: zipfile.ZipFile, p: Path, what: str, max_bytes: int, max_members: int) -> list:
    infos = zf.infolist()
    if len(infos) > max_members:
        raise _bad(p, what, f"{len(infos)} members, more than the {max_members} allowed")
    declared = sum(i.file_size for i in infos)
    if declared > max_bytes:
        raise _bad(
            p,
            what,
            f"its members declare {declared / 1e6:,.0f} MB, more than the {max_bytes / 1e6:,.0f} MB allowed",
        )
    for i in infos:
        if not i.filename.endswith(".npy") or "/" in i.filename or i.filename.startswith("."):
            raise _bad(p, what, "a member that is not a NumPy array")
    return infos


def _header(fh, p: Path, what: str, name: str, size: int) -> tuple[tuple, bool, np.dtype, int]:
    """(shape, fortran order, dtype, data bytes) of a member's .npy header, checked against ``size``."""
    try:
        version = np.lib.format.read_magic(fh)
        reader = {(1, 0): np.lib.format.read_array_header_1_0, (2, 0): np.lib.format.read_array_header_2_0}
        shape, fortran, dtype = reader[version](fh, max_header_size=10_000)
    except (ValueError, KeyError, OSError, EOFError, SyntaxError, TypeError) as e:
        raise _bad(p, what, f"member '{name}' has no valid array header: {e}") from None
    if dtype.hasobject:
        raise _bad(p, what, f"member '{name}' is an object array (it would be unpickled)")
    n = math.prod(shape) * dtype.itemsize
    left = size - fh.tell()
    if n != left:
        raise _bad(p, what, f"member '{name}' declares {n:,} bytes of data and holds {left:,}")
    return shape, fortran, dtype, n


def read_npz(
    path: str | Path, max_bytes: int, max_members: int = 256, what: str = "NumPy archive"
) -> dict[str, np.ndarray]:
    """The arrays of an archive, by member name without ``.npy`` (see the module doc)."""
    p = Path(path)
    raw = read_regular(p, max_bytes, what)
    try:
        zf = zipfile.ZipFile(io.BytesIO(raw))
    except (zipfile.BadZipFile, ValueError, OSError, EOFError) as e:
        raise _bad(p, what, f"not a zip archive: {e}") from None
    arrays = {}
    with zf:
        for info in _members(zf, p, what, max_bytes, max_members):
            name = info.filename[:-4]
            try:
                with zf.open(info) as fh:
                    shape, fortran, dtype, n = _header(fh, p, what, name, info.file_size)
                    data = fh.read(n)
                    if len(data) != n or fh.read(1):
                        raise _bad(p, what, f"member '{name}' is cut short")
            except (zipfile.BadZipFile, OSError, EOFError, zipfile.LargeZipFile) as e:
                raise _bad(p, what, f"member '{name}': {e}") from None
            a = np.frombuffer(data, dtype=dtype)
            arrays[name] = a.reshape(shape[::-1]).T.copy() if fortran else a.reshape(shape).copy()
    return arrays


def check_npz(path: str | Path, max_bytes: int, max_members: int = 256, what: str = "NumPy archive") -> Path:
    """The checks of :func:`read_npz` (a regular file, declared sizes, headers that fit their
    data) without reading the arrays; ``path`` if they hold."""
    p = check_regular(path, what)
    try:
        zf = zipfile.ZipFile(p)
    except (zipfile.BadZipFile, ValueError, OSError, EOFError) as e:
        raise _bad(p, what, f"not a zip archive: {e}") from None
    with zf:
        for info in _members(zf, p, what, max_bytes, max_members):
            try:
                with zf.open(info) as fh:
                    _header(fh, p, what, info.filename[:-4], info.file_size)
            except (zipfile.BadZipFile, OSError, EOFError) as e:
                raise _bad(p, what, f"member '{info.filename}': {e}") from None
    return p


def content_hash(arrays: dict[str, np.ndarray]) -> str:
    """SHA-256 (hex) of ``arrays`` (name, dtype, shape and C-order bytes of each, in name order),
    the :data:`DIGEST` member left out: the same for the arrays written and the arrays read."""
    h = hashlib.sha256()
    for name in sorted(k for k in arrays if k != DIGEST):
        a = np.ascontiguousarray(arrays[name])
        head = f"{name}\0{a.dtype.str}\0{a.shape}\0".encode()
        h.update(len(head).to_bytes(8, "little") + head + a.tobytes())
    return h.hexdigest()
