"""Every ```yaml block in docs/**/*.md and README.md is a fixture (convention: top of
docs/reference/language.md).

* no marker: a complete network file; it must validate (load + graph checks, no warnings) and,
  if it has populations, compile and run 200 ms with finite outputs;
* ``# file: NAME.yaml``: the same, and the block is saved as NAME.yaml in a scratch folder
  shared, in order, by the blocks of the same page (later blocks may include it);
* ``# not-a-network``: a fragment; it must be valid YAML (and if its keys are top-level sections,
  they must have the right structure: no unknown keys, right types);
* ``# expect-error: TEXT``: must fail validation with a message containing TEXT.

Markers are read from the block's leading comment lines.  A ```text block whose first line is
exactly ``$ neurodsl validate FILE...`` shows output that must match what validation reports
(files from the page's ``# file:`` blocks, else relative to the repository).  Also here: the
examples folder, the
tutorial's network (it must be examples/half_centre.yaml and really alternate) and the tutorial's
commands.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest

from neurodsl.core.errors import SpecError
from neurodsl.core.yamlio import load_yaml_text
from neurodsl.graph.build import build_graph
from neurodsl.lang.resolve import load_network

ROOT = Path(__file__).resolve().parents[2]
PAGES = sorted((ROOT / "docs").rglob("*.md")) + [p for p in [ROOT / "README.md"] if p.exists()]
FENCE = re.compile(r"^(\s*)```\s*(\S*)\s*$")


@dataclass
class Block:
    page: Path
    line: int  # 1-based line of the first YAML line
    text: str
    file: str | None = None
    not_network: bool = False
    expect_error: str | None = None
    markers: list[str] = field(default_factory=list)

    @property
    def id(self) -> str:
        return f"{self.page.name}:{self.line}"


def blocks_of(page: Path) -> list[Block]:
    out: list[Block] = []
    lines = page.read_text(encoding="utf-8").splitlines()
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m or not m.group(2):
            i += 1
            continue
        lang, indent = m.group(2).lower(), len(m.group(1))
        j = i + 1
        while j < len(lines) and not re.match(r"^\s*```\s*$", lines[j]):
            j += 1
        if lang in ("yaml", "yml"):
            body = "\n".join(ln[indent:] for ln in lines[i + 1 : j]) + "\n"
            b = Block(page, i + 2, body)
            for ln in body.splitlines():
                if not ln.startswith("#"):
                    break
                if ln.startswith("# file:"):
                    b.file = ln.split(":", 1)[1].strip()
                elif ln.strip() == "# not-a-network":
                    b.not_network = True
                elif ln.startswith("# expect-error:"):
                    b.expect_error = ln.split(":", 1)[1].strip()
            out.append(b)
        i = j + 1
    return out


ALL_BLOCKS = [b for p in PAGES for b in blocks_of(p)]


def _materialise(block: Block, tmp: Path) -> Path:
    """Write the page's earlier `# file:` blocks and this one into tmp; return this block's path."""
    for b in blocks_of(block.page):
        if b.line >= block.line:
            break
        if b.file:
            (tmp / b.file).parent.mkdir(parents=True, exist_ok=True)
            (tmp / b.file).write_text(b.text)
    p = tmp / (block.file or "block.yaml")
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text(block.text)
    return p


def test_docs_exist_and_have_examples():
    names = {p.name for p in PAGES}
    assert {"language.md", "tutorial.md"} <= names
    per_page = {p.name: len(blocks_of(p)) for p in PAGES}
    assert per_page["language.md"] >= 15 and per_page["tutorial.md"] >= 3
    kinds = {("error" if b.expect_error else "fragment" if b.not_network else "network") for b in ALL_BLOCKS}
    assert kinds == {"error", "fragment", "network"}


def test_convention_is_stated_at_the_top_of_the_reference():
    head = (ROOT / "docs" / "reference" / "language.md").read_text()[:3000]
    for marker in ("# file:", "# not-a-network", "# expect-error:", "tests/docs/test_docs_examples.py"):
        assert marker in head


@pytest.mark.parametrize("block", ALL_BLOCKS, ids=[b.id for b in ALL_BLOCKS])
def test_yaml_block(block: Block, tmp_path: Path):
    if block.not_network:
        doc = load_yaml_text(block.text, block.id)  # valid YAML ...
        from neurodsl.core.validation import validate_document
        from neurodsl.lang.schema import NetworkSpec

        if isinstance(doc.data, dict) and set(doc.data) <= set(NetworkSpec.model_fields):
            validate_document(doc, NetworkSpec)  # ... and, if it is made of sections, well-formed ones
        return
    path = _materialise(block, tmp_path)
    if block.expect_error is not None:
        with pytest.raises(SpecError) as ei:
            build_graph(load_network(path), warn=False)
        msgs = [d.format() for d in ei.value.diagnostics]
        assert any(block.expect_error in m for m in msgs), f"{block.id}: {block.expect_error!r} not in {msgs}"
        assert all(d.line >= 1 for d in ei.value.diagnostics)
        return
    try:
        net = load_network(path)
        G = build_graph(net)
    except SpecError as e:
        pytest.fail(f"{block.id}: the example does not validate:\n{e.format()}")
    warns = [w.format() for w in list(net.warnings) + list(G.graph.get("warnings", []))]
    assert not warns, f"{block.id}: warnings:\n" + "\n".join(warns)
    if net.populations:
        from neurodsl.integrate.simulate import simulate

        res = simulate(net, duration="200 ms")
        outs = np.asarray(res.outputs)
        assert outs.shape[-1] == len(net.populations)
        assert outs.shape[-2] >= 100
        assert np.all(np.isfinite(outs)), block.id
        assert np.all(np.isfinite(res.states)), block.id


# ------------------------------------------------------------------------------------------------
# shown `neurodsl validate` output must be what validation reports

VALIDATE_CMD = re.compile(r"^\$ neurodsl validate((?:\s+[^\s#]+)+)\s*$")
LOCATED = re.compile(r"^\S+\.yaml:\d+:\d+: ")


def validate_transcripts(page: Path) -> list[tuple[int, list[str], list[str]]]:
    out = []
    lines = page.read_text(encoding="utf-8").splitlines()
    for i, ln in enumerate(lines):
        m = FENCE.match(ln)
        if not m or m.group(2).lower() != "text" or i + 1 >= len(lines):
            continue
        c = VALIDATE_CMD.match(lines[i + 1].strip())
        if not c:
            continue
        body = []
        for nxt in lines[i + 2 :]:
            if re.match(r"^\s*```\s*$", nxt):
                break
            body.append(nxt.strip())
        out.append((i + 2, c.group(1).split(), [b for b in body if LOCATED.match(b)]))
    return out


TRANSCRIPTS = [(p, *t) for p in PAGES for t in validate_transcripts(p)]


def test_docs_show_validate_transcripts():
    assert len(TRANSCRIPTS) >= 2


@pytest.mark.parametrize(
    "page, line, files, shown", TRANSCRIPTS, ids=[f"{t[0].name}:{t[1]}" for t in TRANSCRIPTS]
)
def test_validate_transcript_is_accurate(page, line, files, shown, tmp_path, monkeypatch):
    for b in blocks_of(page):
        if b.file:
            (tmp_path / b.file).parent.mkdir(parents=True, exist_ok=True)
            (tmp_path / b.file).write_text(b.text)
    base = tmp_path if all((tmp_path / f).exists() for f in files) else ROOT
    monkeypatch.chdir(base)
    got = []
    for f in files:
        try:
            build_graph(load_network(Path(f)), warn=False)
        except SpecError as e:
            got += [d.format() for d in e.diagnostics]
    assert shown == got


EXAMPLES = sorted((ROOT / "examples").glob("*.yaml"))


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_examples_validate_and_run(path: Path):
    net = load_network(path)
    build_graph(net)
    if net.populations:
        from neurodsl.integrate.simulate import simulate

        res = simulate(net, duration="200 ms")
        assert np.all(np.isfinite(res.outputs))


def _data_without_comments(text: str):
    return load_yaml_text(text).data


def test_tutorial_network_is_the_example_file():
    blocks = [b for b in blocks_of(ROOT / "docs" / "guide" / "tutorial.md") if b.file == "half_centre.yaml"]
    assert len(blocks) == 1
    example = (ROOT / "examples" / "half_centre.yaml").read_text()
    assert _data_without_comments(blocks[0].text) == _data_without_comments(example)


def test_half_centre_really_alternates():
    from neurodsl.analysis.rhythm import bursts, phase_lag
    from neurodsl.integrate.simulate import simulate

    res = simulate(ROOT / "examples" / "half_centre.yaml", duration="8 s")
    t = res.t
    f, e = res.output("RG-F"), res.output("RG-E")
    keep = t > 2000.0
    bf, be = bursts(t[keep], f[keep]), bursts(t[keep], e[keep])
    assert len(bf) >= 3 and len(be) >= 3
    period = float(np.mean(np.diff([b.onset for b in bf])))
    assert 500.0 < period < 2500.0
    assert abs(phase_lag(bf, be, period) - 0.5) < 0.1
    # the two sides are active at different times: strongly anti-correlated, rarely both on
    assert np.corrcoef(f[keep], e[keep])[0, 1] < -0.5
    both_on = np.mean((f[keep] > 0.05) & (e[keep] > 0.05))
    assert both_on < 0.05
    # each interneuron follows its own RG neuron
    assert np.corrcoef(f[keep], res.output("In-F")[keep])[0, 1] > 0.9
    # and a stronger drive shortens the period (the direction reported in the tutorial)
    fast = simulate(ROOT / "examples" / "half_centre.yaml", duration="8 s", variables={"d": 2.0})
    bff = bursts(t[keep], fast.output("RG-F")[keep])
    assert float(np.mean(np.diff([b.onset for b in bff]))) < period


# ------------------------------------------------------------------------------------------------
# the tutorial's commands


def _cli(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "neurodsl", *args], capture_output=True, text=True, cwd=cwd, timeout=300
    )


def test_tutorial_commands(tmp_path: Path):
    if _cli("validate", "--help", cwd=tmp_path).returncode != 0:
        pytest.skip("the neurodsl CLI is not available")
    (tmp_path / "half_centre.yaml").write_text((ROOT / "examples" / "half_centre.yaml").read_text())
    steps = [
        ("validate", "half_centre.yaml"),
        ("graph", "half_centre.yaml", "-o", "half_centre.svg"),
        ("simulate", "half_centre.yaml", "--duration", "5", "--out", "runs/half_centre"),
        ("plot", "runs/half_centre"),
    ]
    for s in steps:
        r = _cli(*s, cwd=tmp_path)
        assert r.returncode == 0, f"neurodsl {' '.join(s)}\n{r.stdout}\n{r.stderr}"
        assert "Traceback" not in r.stderr
    assert "half_centre.yaml: ok" in _cli("validate", "half_centre.yaml", cwd=tmp_path).stdout
    assert (tmp_path / "half_centre.svg").stat().st_size > 1000
    run = tmp_path / "runs" / "half_centre"
    assert (run / "traces.npz").exists() and (run / "run.json").exists()
    assert (run / "activity.png").exists()
    r = _cli("summary", "runs/half_centre", "--json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert 500.0 < s["period_ms"] < 2500.0
    assert abs(s["populations"]["RG-E"]["phase_lag"] - 0.5) < 0.1


def _schema_models():
    import typing

    from pydantic import BaseModel

    from neurodsl.lang.schema import NetworkSpec

    seen: dict[str, type] = {}

    def walk(tp):
        if isinstance(tp, type) and issubclass(tp, BaseModel):
            if tp.__name__ in seen:
                return
            seen[tp.__name__] = tp
            for f in tp.model_fields.values():
                walk(f.annotation)
            return
        for a in typing.get_args(tp) or ():
            walk(a)

    walk(NetworkSpec)
    return seen


def test_reference_documents_every_key_of_the_schema():
    """Every key a network file may contain is named in docs/reference/language.md (as `key`)."""
    text = (ROOT / "docs" / "reference" / "language.md").read_text()
    missing = []
    for name, model in sorted(_schema_models().items()):
        for key, f in model.model_fields.items():
            k = f.alias or key
            if f"`{k}`" not in text and f"`{k}:" not in text:
                missing.append(f"{name}.{k}")
    assert not missing, "keys not documented in docs/reference/language.md: " + ", ".join(missing)


def test_direct_half_centre_variant_behaves_as_the_tutorial_says(tmp_path):
    """Tutorial §8: alternation at w_inh = 1.7, co-activity at 1.0, one winner at 2.2."""
    from neurodsl.analysis.rhythm import bursts, phase_lag
    from neurodsl.integrate.simulate import simulate

    (b,) = [
        b for b in blocks_of(ROOT / "docs" / "guide" / "tutorial.md") if b.file == "half_centre_direct.yaml"
    ]
    path = _materialise(b, tmp_path)
    net = load_network(path)

    def run(w):
        res = simulate(net, duration="10 s", variables={"w_inh": w})
        keep = res.t > 2000.0
        return res.t[keep], res.output("RG-F")[keep], res.output("RG-E")[keep]

    t, f, e = run(1.7)
    bf, be = bursts(t, f), bursts(t, e)
    assert len(bf) >= 4 and len(be) >= 4
    period = float(np.mean(np.diff([x.onset for x in bf])))
    assert 700.0 < period < 1400.0
    assert abs(phase_lag(bf, be, period) - 0.5) < 0.1
    t, f, e = run(1.0)  # tonic together
    assert np.ptp(f) < 0.01 and np.ptp(e) < 0.01 and abs(f.mean() - e.mean()) < 0.01 and f.mean() > 0.05
    t, f, e = run(2.2)  # winner takes all
    assert max(f.max(), e.max()) > 0.1 and min(f.max(), e.max()) < 1e-3


def test_lone_rg_neuron_is_tonic_as_the_tutorial_says(tmp_path):
    """Tutorial §1: alone at d = 1.4 the RG neuron settles into tonic activity, output about 0.19."""
    from neurodsl.integrate.simulate import simulate

    (b,) = [b for b in blocks_of(ROOT / "docs" / "guide" / "tutorial.md") if b.file == "one_rg.yaml"]
    res = simulate(load_network(_materialise(b, tmp_path)), duration="5 s")
    o = res.output("RG-F")[res.t > 2000.0]
    assert np.ptp(o) < 0.01
    assert abs(float(o.mean()) - 0.19) < 0.02
