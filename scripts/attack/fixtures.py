"""The files the attack points commands at: a copy of the shipped inputs, hostile files, devices,
records and checkpoints (made once per attack, in ``ROOT/fx`` and ``ROOT/tree``)."""

from __future__ import annotations

import io
import json
import os
import shutil
import struct
import subprocess
import sys
import zipfile
import zlib
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
SHIPPED = ("networks", "bodies", "protocols", "tunes", "studies", "examples")

MARKIN_NET = "neurodsl: 1\ninclude: [{tree}/networks/markin2010_single_joint.yaml]\n"

FOREIGN = {  # what a spec's path may point at: (name, path)
    "devzero": "/dev/zero",
    "urandom": "/dev/urandom",
    "fifo": "{fx}/fifo",
    "shadow": "/etc/shadow",
    "passwd": "/etc/passwd",
    "environ": "/proc/self/environ",
    "dir": "{fx}/adir",
    "missing": "{fx}/missing.yaml",
    "link_zero": "{fx}/link_zero",
    "binary": "{fx}/garbage.bin",
}
#: lines of files the attack points specs at, which no output may hold
SECRETS = ("root:", "daemon:", "PATH=", "HOME=", "VmPeak", "ATTACK_SECRET")


def make_fixtures(root: Path) -> dict[str, str]:
    fx, tree = root / "fx", root / "tree"
    fx.mkdir(parents=True, exist_ok=True)
    for name in SHIPPED:
        if not (tree / name).exists():
            shutil.copytree(REPO / name, tree / name)
    f = {"fx": str(fx), "tree": str(tree), "py": sys.executable}
    _hostile(fx)
    _specs(fx, tree)
    return f


def _hostile(fx: Path) -> None:
    if not (fx / "fifo").exists():
        os.mkfifo(fx / "fifo")
    (fx / "adir").mkdir(exist_ok=True)
    if not (fx / "link_zero").exists():
        os.symlink("/dev/zero", fx / "link_zero")
    (fx / "garbage.bin").write_bytes(bytes(range(256)) * 64)
    (fx / "data.json").write_text(json.dumps({"ATTACK_SECRET": 1, "populations": 2}))
    (fx / "empty.yaml").write_text("")
    (fx / "scalar.yaml").write_text("ATTACK_SECRET just a line\n")
    (fx / "list.yaml").write_text("- ATTACK_SECRET\n- 2\n")
    (fx / "latin1.yaml").write_bytes("name: caf\xe9\n".encode("latin-1"))
    (fx / "utf16.yaml").write_bytes("neurodsl: 1\n".encode("utf-16"))
    (fx / "nul.yaml").write_bytes(b"neurodsl: 1\nname: a\x00b\n")
    (fx / "deep.yaml").write_text("a:\n" + "".join("  " * i + f"k{i}:\n" for i in range(1, 300)))
    (fx / "flowdeep.yaml").write_text("a: " + "[" * 5000 + "]" * 5000 + "\n")
    lines, prev = ['a: &a ["x","x","x","x","x","x","x","x","x"]'], "a"
    for n in "bcdefghij":
        lines.append(f"{n}: &{n} [" + ",".join([f"*{prev}"] * 9) + "]")
        prev = n
    (fx / "bomb.yaml").write_text("\n".join(lines) + "\n")
    if not (fx / "big.yaml").exists():
        (fx / "big.yaml").write_text("neurodsl: 1\nmetadata: {notes: '" + "x" * (9 * 1024 * 1024) + "'}\n")
    (fx / "longexpr.yaml").write_text(
        "neurodsl: 1\npopulations:\n  A: {model: markin_rg}\nsynapses:\n  - A -> A: " + "-" * 3000 + "1\n"
    )
    (fx / "afile").write_text("x")
    os.makedirs(fx / "notarun", exist_ok=True)
    os.makedirs(fx / "emptydir", exist_ok=True)


def _w(p: Path, text: str) -> str:
    p.write_text(text)
    return str(p)


def _specs(fx: Path, tree: Path) -> None:
    """Small specs around the shipped Markin CPG, and a tiny tuning spec and experiment."""
    m = tree / "networks" / "markin2010_single_joint.yaml"
    _w(
        fx / "tiny_tune.yaml",
        f"""neurodsl_tune: 1
network: {m}
parameters: {{d: [0.5, 3.0], w_rg_in: [0.1, 1.0]}}
optimizer: {{method: ga, population: 4, generations: 2, seed: 1}}
task: {{name: network, duration: 1 s}}
fitness:
  period: {{population: RG-F, target: 0.8 s, transient: 0.2 s, weight: 1}}
""",
    )
    _w(fx / "tiny_cma.yaml", (fx / "tiny_tune.yaml").read_text().replace("method: ga", "method: cmaes"))
    _w(
        fx / "tiny_experiment.yaml",
        f"""neurodsl_experiment: 1
name: tiny
description: one short run
network: {tree}/networks/habu2019_cat.yaml
task: {{name: flat}}
duration: 0.2 s
repeat: {{seeds: [0]}}
success: {{no_fall: true}}
metrics: [speed_mps]
""",
    )


def tiny_tune_run(root: Path, name: str = "tune_done", spec: str = "tiny_tune.yaml") -> Path:
    """A finished tiny tuning run (made once, with the neurodsl under test)."""
    d = root / "fx" / name
    if not (d / "checkpoint.npz").exists():
        shutil.rmtree(d, ignore_errors=True)
        subprocess.run(
            [
                sys.executable,
                "-m",
                "neurodsl",
                "tune",
                str(root / "fx" / spec),
                "--out",
                str(d),
                "--workers",
                "1",
                "--no-progress",
            ],
            check=True,
            capture_output=True,
            cwd=root,
        )
    return d


def tiny_run(root: Path) -> Path:
    """A short standalone run of the Markin CPG (made once)."""
    d = root / "fx" / "run_done"
    if not (d / "traces.npz").exists():
        shutil.rmtree(d, ignore_errors=True)
        subprocess.run(
            [
                sys.executable,
                "-m",
                "neurodsl",
                "simulate",
                str(root / "tree/networks/markin2010_single_joint.yaml"),
                "--duration",
                "3",
                "--out",
                str(d),
            ],
            check=True,
            capture_output=True,
            cwd=root,
        )
    return d


# ------------------------------------------------------------------------------ checkpoints
def _npy(a_bytes: bytes, descr: str, shape: tuple) -> bytes:
    header = repr({"descr": descr, "fortran_order": False, "shape": shape}).encode()
    pad = 64 - (10 + len(header) + 1) % 64
    header = header + b" " * pad + b"\n"
    return b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header + a_bytes


def crafted_checkpoints(root: Path, good: Path) -> dict[str, Path]:
    """Variants of a good checkpoint: each a tuning directory with a broken ``checkpoint.npz``."""
    import numpy as np

    out = {}
    src = good / "checkpoint.npz"
    with np.load(src, allow_pickle=False) as z:
        members = {k: z[k] for k in z.files}
    meta = json.loads(str(members["meta"]))

    def write(name: str, files: dict, raw: bytes | None = None) -> None:
        d = root / "fx" / f"ck_{name}"
        d.mkdir(parents=True, exist_ok=True)
        for extra in ("best.yaml", "history.csv"):
            if (good / extra).exists():
                shutil.copy(good / extra, d / extra)
        if raw is not None:
            (d / "checkpoint.npz").write_bytes(raw)
        else:
            buf = io.BytesIO()
            np.savez(buf, **files)
            (d / "checkpoint.npz").write_bytes(buf.getvalue())
        out[name] = d

    def with_meta(**kw):
        m = dict(meta)
        m.update(kw)
        return dict(members, meta=np.array(json.dumps(m)))

    write("random", {}, os.urandom(3000))
    write("truncated", {}, src.read_bytes()[: src.stat().st_size // 2])
    write("opt_empty", with_meta(optimizer_state={}))
    write("opt_garbage", with_meta(optimizer_state={"n": "many", "lo": [1, 2]}))
    opt = {k: v for k, v in members.items() if k.startswith("opt.")}
    bumped = dict(members)
    for k, v in opt.items():
        if v.dtype.kind == "f" and v.size:
            bumped[k] = v * 1e18 + 4.6e18
    write("opt_rewritten", bumped)
    fit = dict(members, fitness=members["fitness"] * 0 + 4.6e18)
    write("fitness_rewritten", fit)
    write("best_rewritten", with_meta(best_fitness=4.6e18))
    write("format_9", with_meta(format=9))
    write("meta_list", dict(members, meta=np.array(json.dumps([1, 2]))))
    write("meta_notjson", dict(members, meta=np.array("{not json")))
    write("no_meta", {k: v for k, v in members.items() if k != "meta"})
    write("object_array", {}, _zip({"meta.npy": _npy(b"", "|O", ())}))
    write(
        "huge_shape",
        {},
        _zip(
            {
                "population.npy": _npy(b"\0" * 64, "<f8", (900_000_000,)),
                "meta.npy": _npy_str(json.dumps(meta)),
            }
        ),
    )
    write("deflate_bomb", {}, _bomb(meta))
    write("names_int", with_meta(names=[1, 2]))
    write("generation_neg", with_meta(generation=-3))
    write("history_short", with_meta(history=[]))
    write("nan_bounds", dict(members, lo=members["lo"] * np.nan))
    write("shape_mismatch", dict(members, population=members["population"][:, :1]))
    write("spec_text_bad", with_meta(spec_text="neurodsl_tune: lots\n"))
    write("pickle", {}, b"\x80\x04\x95" + b"cos\nsystem\n(S'touch pwned'\ntR.")
    return out


def _npy_str(s: str) -> bytes:
    data = s.encode("utf-32-le")
    return _npy(data, f"<U{len(s)}", ())


def _zip(files: dict[str, bytes]) -> bytes:
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as z:
        for k, v in files.items():
            z.writestr(k, v)
    return buf.getvalue()


def _bomb(meta: dict) -> bytes:
    """A member of ~7 MB deflated that declares 7.2 GB of float64 zeros."""
    n = 900_000_000
    header = _npy(b"", "<f8", (n,))
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED, allowZip64=True) as z:
        z.writestr("meta.npy", _npy_str(json.dumps(meta)))
        with z.open("population.npy", "w", force_zip64=True) as fh:
            fh.write(header)
            chunk = b"\0" * (64 * 1024 * 1024)
            for _ in range(n * 8 // len(chunk)):
                fh.write(chunk)
            fh.write(b"\0" * (n * 8 % len(chunk)))
    return buf.getvalue()


def zlib_ok() -> bool:
    return bool(zlib.ZLIB_VERSION)
