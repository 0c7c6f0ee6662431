"""Checkpoints are plain data: a tampered, corrupted or foreign file is refused with a clear error and
nothing in it can run code; a real checkpoint round-trips (GA and CMA-ES state restored exactly)."""

import io
import json
import os
import pickle
import zipfile

import numpy as np
import pytest

from neurodsl.core.errors import SpecError
from neurodsl.core.npzsafe import content_hash
from neurodsl.tune.checkpoint import CHECKPOINT, FORMAT, load_checkpoint, save_checkpoint
from neurodsl.tune.optim import CMAES, GA


def _meta(**over):
    meta = {
        "generation": 1,
        "target_generations": 3,
        "best_fitness": 1.5,
        "optimizer": "ga",
        "optimizer_state": {},
        "rng_state": None,
        "seed": 0,
        "names": ["a", "b"],
        "fixed": {},
        "history": [{"generation": 0, "best": 3.0, "best_so_far": 1.5}],
        "spec_text": "x",
        "spec_file": "t.yaml",
        "spec_base": ".",
        "network_path": "n.yaml",
        "versions": {"numpy": np.__version__},
        "written": "now",
    }
    meta.update(over)
    return meta


def _arrays(n=4, d=2):
    return {
        "population": np.zeros((n, d)),
        "fitness": np.arange(n, dtype=float),
        "lo": np.zeros(d),
        "hi": np.ones(d),
        "x0": np.full(d, 0.5),
        "best_x": np.full(d, 0.5),
    }


def test_a_valid_checkpoint_round_trips(tmp_path):
    save_checkpoint(tmp_path, _meta(), _arrays(), {"X": np.eye(2)})
    ck = load_checkpoint(tmp_path)
    assert ck["format"] == FORMAT and ck["generation"] == 1 and ck["population"].shape == (4, 2)
    np.testing.assert_array_equal(ck["opt_arrays"]["X"], np.eye(2))


class _Evil:
    def __reduce__(self):
        return (os.system, ("touch pwned",))


def test_pickles_and_object_arrays_never_execute(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    # an old-format pickle checkpoint carrying a payload: refused by name, never unpickled
    (tmp_path / "checkpoint.pkl").write_bytes(pickle.dumps({"format": 1, "x": _Evil()}))
    with pytest.raises(SpecError, match="format 1 .*pickle.*no longer read"):
        load_checkpoint(tmp_path)
    # the same payload as an object array inside the .npz: numpy refuses to unpickle it
    buf = io.BytesIO()
    np.save(buf, np.array([_Evil()], dtype=object), allow_pickle=True)
    with zipfile.ZipFile(tmp_path / CHECKPOINT, "w") as z:
        z.writestr("population.npy", buf.getvalue())
        z.writestr("meta.npy", _npy(np.array(json.dumps(_meta()))))
    with pytest.raises(SpecError, match="not a readable neurodsl checkpoint"):
        load_checkpoint(tmp_path)
    assert not (tmp_path / "pwned").exists()


def _npy(a) -> bytes:
    b = io.BytesIO()
    np.save(b, a, allow_pickle=False)
    return b.getvalue()


@pytest.mark.parametrize(
    "case, match",
    [
        ("garbage", "not a readable"),
        ("truncated", "not a readable"),
        ("no_meta", "no 'meta' record"),
        ("meta_not_json", "'meta' is not JSON"),
        ("meta_list", "'meta' is not a mapping"),
        ("old_format", "format 1"),
        ("missing_key", "'history' is missing"),
        ("wrong_type", "'generation' has the wrong type"),
        ("bool_generation", "'generation' has the wrong type"),
        ("shape", "do not fit 2 parameters"),
        ("bounds", "bounds are not finite"),
        ("history", "does not match the history"),
        ("int_population", "not floating point"),
    ],
)
def test_corrupted_checkpoints_are_refused_with_the_reason(tmp_path, case, match):
    meta, arrays = _meta(), _arrays()
    path = tmp_path / CHECKPOINT
    if case == "garbage":
        path.write_bytes(os.urandom(300))
    elif case == "truncated":
        save_checkpoint(tmp_path, meta, arrays, {})
        path.write_bytes(path.read_bytes()[:200])
    else:
        files = {k: v for k, v in arrays.items()}
        m = meta
        if case == "meta_list":
            files["meta"] = np.array("[1, 2]")
        elif case == "meta_not_json":
            files["meta"] = np.array("{not json")
        elif case != "no_meta":
            if case == "old_format":
                m = dict(meta, format=1)
            elif case == "missing_key":
                m = {k: v for k, v in meta.items() if k != "history"}
            elif case == "wrong_type":
                m = dict(meta, generation="1")
            elif case == "bool_generation":
                m = dict(meta, generation=True)
            elif case == "history":
                m = dict(meta, generation=5)
            m = dict({"format": FORMAT}, **m) if case != "old_format" else m
            files["meta"] = np.array(json.dumps(m))
        if case == "shape":
            files["population"] = np.zeros((4, 3))
        elif case == "bounds":
            files["hi"] = np.array([1.0, -1.0])
        elif case == "int_population":
            files["population"] = np.zeros((4, 2), dtype=np.int64)
        files["digest"] = np.array(content_hash(files))  # consistent, so the checks behind the hash run
        np.savez(path, **files)
    with pytest.raises(SpecError, match=match):
        load_checkpoint(tmp_path)


def test_optimiser_state_round_trips_exactly():
    lo, hi, x0 = np.zeros(3), np.ones(3), np.full(3, 0.3)
    f = lambda X: -np.sum((X - 0.7) ** 2, axis=1)  # noqa: E731
    for make in (
        lambda: GA(lo, hi, x0, population=8, seed=3),
        lambda: CMAES(lo, hi, x0, population=6, seed=3),
    ):
        a = make()
        for _ in range(3):
            X = a.ask()
            a.tell(X, f(X))
        meta, arrays = a.state()
        json.dumps(meta)  # plain data
        assert all(isinstance(v, np.ndarray) and v.dtype != object for v in arrays.values())
        b = type(a).from_state(json.loads(json.dumps(meta)), arrays)
        for _ in range(2):
            Xa, Xb = a.ask(), b.ask()
            np.testing.assert_array_equal(Xa, Xb)
            a.tell(Xa, f(Xa))
            b.tell(Xb, f(Xb))
        assert a.best_f == b.best_f and a.generation == b.generation
