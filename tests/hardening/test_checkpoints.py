"""Crafted checkpoints (issue 20, item 2; item 10's empty optimiser state): read member by member
within declared limits, checked by their content hash, their parts checked against each other and
the optimiser's state checked before it is used — each refused with exit 2, never a MemoryError, a
hang or a resumed run with a rewritten fitness."""

import io
import json
import shutil
import struct
import zipfile

import numpy as np
import pytest
from conftest import MARKIN

from neurodsl.core.errors import SpecError
from neurodsl.tune.checkpoint import CHECKPOINT, MAX_BYTES, load_checkpoint

TINY = f"""neurodsl_tune: 1
network: {MARKIN}
parameters: {{d: [0.5, 3.0], w_rg_in: [0.1, 1.0]}}
optimizer: {{method: ga, population: 4, generations: 1, seed: 1}}
task: {{name: network, duration: 1 s}}
fitness:
  period: {{population: RG-F, target: 0.8 s, transient: 0.2 s, weight: 1}}
"""


@pytest.fixture(scope="module")
def done(tmp_path_factory):
    from neurodsl.tune.run import run_tuning

    d = tmp_path_factory.mktemp("ck")
    spec = d / "tiny.yaml"
    spec.write_text(TINY)
    run_tuning(spec, d / "run", workers=1, progress=False, plot=False)
    return d / "run"


def _members(d):
    with np.load(d / CHECKPOINT, allow_pickle=False) as z:
        return {k: z[k] for k in z.files}


def _variant(done, tmp_path, files=None, raw=None):
    d = tmp_path / "v"
    shutil.copytree(done, d)
    if raw is not None:
        (d / CHECKPOINT).write_bytes(raw)
    else:
        np.savez(d / CHECKPOINT, **files)
    return d


def _resume(d, capsys):
    from neurodsl.cli import main

    with pytest.raises(SystemExit) as e:
        main(["tune", "--resume", str(d), "--no-progress", "--generations", "2"])
    out = capsys.readouterr()
    assert e.value.code == 2 and "Traceback" not in out.err + out.out, out.err
    return out.err


def _npy_header(descr, shape) -> bytes:
    h = repr({"descr": descr, "fortran_order": False, "shape": shape}).encode()
    h += b" " * (64 - (10 + len(h) + 1) % 64) + b"\n"
    return b"\x93NUMPY\x01\x00" + struct.pack("<H", len(h)) + h


def test_a_checkpoint_holds_its_content_hash(done):
    ck = load_checkpoint(done)
    assert ck["format"] == 3 and not ck["unchecked"] and "digest" in _members(done)


def test_a_member_that_declares_gigabytes_is_refused_before_it_is_read(done, tmp_path, capsys):
    """A deflated member that declares 4 GB (the zip's own size fields): refused from the directory."""
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("population.npy", _npy_header("<f8", (1000,)) + b"\0" * 8000)
    raw = bytearray(buf.getvalue())
    declared = struct.pack("<I", 4_000_000_000)
    for sig, off in ((b"PK\x03\x04", 22), (b"PK\x01\x02", 24)):  # local header and central directory
        i = raw.find(sig)
        raw[i + off : i + off + 4] = declared
    err = _resume(_variant(done, tmp_path, raw=bytes(raw)), capsys)
    assert f"more than the {MAX_BYTES / 1e6:,.0f} MB allowed" in err


def test_a_huge_declared_shape_is_refused_not_allocated(done, tmp_path, capsys):
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as z:
        z.writestr("population.npy", _npy_header("<f8", (900_000_000,)) + b"\0" * 64)
    err = _resume(_variant(done, tmp_path, raw=buf.getvalue()), capsys)
    assert "declares 7,200,000,000 bytes of data and holds 64" in err


@pytest.mark.parametrize("keep_hash", [True, False])
def test_rewritten_arrays_are_refused(done, tmp_path, capsys, keep_hash):
    """The optimiser's population scaled by 1e18 (a resume reported best fitness 4.6e18): the hash
    no longer matches; with the hash removed and the format set back to 2, the population is outside
    its bounds."""
    files = _members(done)
    files["opt.X"] = files["opt.X"] * 1e18 + 4.6e18
    files["population"] = files["population"] * 1e18
    if not keep_hash:
        del files["digest"]
        meta = json.loads(str(files["meta"]))
        files["meta"] = np.array(json.dumps(dict(meta, format=2)))
    err = _resume(_variant(done, tmp_path, files), capsys)
    assert ("does not match its hash" if keep_hash else "not inside the parameters' bounds") in err


def test_a_rewritten_best_fitness_is_refused(done, tmp_path, capsys):
    files = _members(done)
    del files["digest"]
    meta = json.loads(str(files["meta"]))
    files["meta"] = np.array(json.dumps(dict(meta, format=2, best_fitness=4.6e18)))
    assert "is not the history's" in _resume(_variant(done, tmp_path, files), capsys)


@pytest.mark.parametrize("state", [{}, {"n": "many"}, {"n": 10**9}])
def test_an_optimiser_state_that_cannot_be_restored_is_refused(done, tmp_path, capsys, state):
    from neurodsl.core.npzsafe import content_hash

    files = _members(done)
    meta = json.loads(str(files["meta"]))
    files["meta"] = np.array(json.dumps(dict(meta, optimizer_state=state)))
    files["digest"] = np.array(content_hash(files))  # consistent: the state's own check must hold
    assert "optimiser state cannot be restored" in _resume(_variant(done, tmp_path, files), capsys)


def test_an_old_checkpoint_is_read_with_a_warning(done, tmp_path):
    files = _members(done)
    del files["digest"]
    meta = json.loads(str(files["meta"]))
    files["meta"] = np.array(json.dumps(dict(meta, format=2)))
    d = _variant(done, tmp_path, files)
    with pytest.warns(UserWarning, match="without an integrity check"):
        assert load_checkpoint(d)["unchecked"]


def test_a_checkpoint_that_is_a_device_is_refused(tmp_path):
    (tmp_path / CHECKPOINT).symlink_to("/dev/zero")
    with pytest.raises(SpecError, match="is a device"):
        load_checkpoint(tmp_path)
