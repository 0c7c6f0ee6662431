"""The attack's cases, by category (``python scripts/attack`` runs them; ``docs/design/reliability.md``)."""

from __future__ import annotations

import json
import os
import random
import re
import shutil
from pathlib import Path

from fixtures import FOREIGN, SECRETS, crafted_checkpoints, tiny_run, tiny_tune_run
from runner import Case

DANNER = "{tree}/networks/danner2017_quadruped.yaml"
MARKIN = "{tree}/networks/markin2010_single_joint.yaml"
HABU = "{tree}/networks/habu2019_cat.yaml"


def _fmt(x, f):
    return [a.format(**f) for a in x]


def _write(fx: Path, name: str, text: str) -> str:
    p = fx / name
    p.write_text(text)
    return str(p)


# --------------------------------------------------------------------------- hostile files × readers
READERS = {  # a command that reads a spec: argv with {spec} (the first ten are attacked)
    "validate": ["validate", "{spec}"],
    "info": ["info", "{spec}"],
    "graph": ["graph", "{spec}", "-o", "g.svg"],
    "simulate": ["simulate", "{spec}", "--duration", "0.1", "--out", "o"],
    "sweep": ["sweep", "{spec}", "--variable", "d", "--values", "1,2", "--duration", "0.1"],
    "run": ["run", "{spec}", "--duration", "0.05", "--out", "o"],
    "export": ["export", "{spec}", "--to", "neuroml", "-o", "o"],
    "tune": ["tune", "{spec}", "--out", "o"],
    "tune-dry": ["tune", "{spec}", "--dry-run"],
    "experiment": ["experiment", "run", "{spec}", "--out", "o"],
    "study": ["compare", "--study", "{spec}", "--out", "o"],
    "compare": ["compare", "{spec}", "--duration", "0.1", "--out", "o"],
    "body": ["body", "{spec}"],
    "variables": ["simulate", MARKIN, "--duration", "0.1", "--variables", "{spec}", "--out", "o"],
    "against": ["summary", "{fx}/run_done", "--against", "{spec}"],
    "start": ["tune", "{fx}/tiny_tune.yaml", "--start", "{spec}", "--out", "o"],
    "schema-kind": ["validate", "--kind", "state", "{spec}"],
}
HOSTILE = [
    "empty.yaml",
    "scalar.yaml",
    "list.yaml",
    "latin1.yaml",
    "utf16.yaml",
    "nul.yaml",
    "deep.yaml",
    "flowdeep.yaml",
    "bomb.yaml",
    "big.yaml",
    "garbage.bin",
    "adir",
    "missing.yaml",
    "fifo",
    "link_zero",
    "longexpr.yaml",
    "data.json",
]
DEVICES = ["/dev/zero", "/dev/urandom", "/dev/null", "/proc/self/environ", "/etc/shadow"]


def hostile_files(f) -> list[Case]:
    out = []
    for rname, argv in list(READERS.items())[:10]:
        for h in HOSTILE + DEVICES:
            spec = h if h.startswith("/") else f"{f['fx']}/{h}"
            tag = Path(h).name.replace(".", "_")
            out.append(
                Case(
                    f"file-{rname}-{tag}",
                    "hostile files",
                    _fmt(argv, {**f, "spec": spec}),
                    forbid=list(SECRETS[:3]) if h in ("/etc/shadow", "/proc/self/environ") else [],
                    timeout=60,
                )
            )
    return out


# ---------------------------------------------------------------------------- paths inside specs
def _path_specs(f) -> dict[str, tuple[str, list[str]]]:
    """A spec that names TARGET in one of its path fields, and the command that reads it."""
    m, h = MARKIN.format(**f), HABU.format(**f)
    net = f"neurodsl: 1\ninclude: [{m}]\n"
    tune = (
        "neurodsl_tune: 1\nnetwork: NET\nparameters: {d: [1, 2]}\ntask: {name: network, duration: 1 s}\n"
        "fitness: {period: {population: RG-F, target: 0.8 s}}\n"
    )
    exp = (
        "neurodsl_experiment: 1\nname: x\nnetwork: NET\ntask: {name: flat}\nduration: 1 s\n"
        "success: {no_fall: true}\n"
    )
    study = "neurodsl_study: 1\nname: x\ntopologies:\n  a: {network: NET"
    return {
        "include": ("neurodsl: 1\ninclude: [TARGET]\n", ["validate", "{spec}"]),
        "include-simulate": (
            "neurodsl: 1\ninclude: [TARGET]\n",
            ["simulate", "{spec}", "--duration", "0.1", "--out", "o"],
        ),
        "include-info": ("neurodsl: 1\ninclude: [TARGET]\n", ["info", "{spec}"]),
        "include-without": (
            f"neurodsl: 1\ninclude: [{{file: {m}, without: [TARGET]}}]\n",
            ["validate", "{spec}"],
        ),
        "initial-file": (net + "initial: {file: TARGET}\n", ["validate", "{spec}"]),
        "initial-simulate": (
            net + "initial: {file: TARGET}\n",
            ["simulate", "{spec}", "--duration", "0.1", "--out", "o"],
        ),
        "tune-network": (tune.replace("NET", "TARGET"), ["validate", "{spec}"]),
        "tune-run": (tune.replace("NET", "TARGET"), ["tune", "{spec}", "--out", "o"]),
        "experiment-network": (exp.replace("NET", "TARGET"), ["validate", "{spec}"]),
        "experiment-variables": (
            exp.replace("NET", h) + "variants:\n  a: {variables: TARGET}\n",
            ["validate", "{spec}"],
        ),
        "study-network": (study.replace("NET", "TARGET") + "}\n", ["validate", "{spec}"]),
        "study-values": (study.replace("NET", m) + ", values: TARGET}\n", ["validate", "{spec}"]),
        "study-tuning": (study.replace("NET", m) + ", tuning: [TARGET]}\n", ["validate", "{spec}"]),
        "study-stage": (study.replace("NET", m) + ", stages: [TARGET]}\n", ["validate", "{spec}"]),
        "study-experiment": (study.replace("NET", h) + "}\nexperiments: [TARGET]\n", ["validate", "{spec}"]),
        "state-network": ("state:\n  RG-F: {V: -50}\nnetwork: TARGET\n", ["validate", "{spec}"]),
        "variables-cli": (
            None,
            ["simulate", MARKIN, "--duration", "0.1", "--variables", "{target}", "--out", "o"],
        ),
        "render-body": (None, ["render", "{target}", "--duration", "0.1", "--out", "v.mp4"]),
        "body": (None, ["body", "{target}"]),
        "import": (None, ["import", "{target}", "-o", "x.yaml"]),
        "plot-dir": (None, ["plot", "{target}"]),
        "summary-dir": (None, ["summary", "{target}"]),
        "against": (None, ["summary", "{fx}/run_done", "--against", "{target}"]),
        "apply-network": (
            None,
            ["tune", "--apply", "{fx}/tune_done", "--network", "{target}", "--to", "x.yaml"],
        ),
        "tune-start": (None, ["tune", "{fx}/tiny_tune.yaml", "--start", "{target}", "--out", "o"]),
    }


def spec_paths(f) -> list[Case]:
    out, fx = [], Path(f["fx"])
    for field, (template, argv) in _path_specs(f).items():
        for tname, tpath in FOREIGN.items():
            target = tpath.format(**f)
            spec = ""
            if template is not None:
                spec = _write(
                    fx, f"path_{field}_{tname}.yaml", template.replace("TARGET", json.dumps(target))
                )
            out.append(
                Case(
                    f"path-{field}-{tname}",
                    "paths in specs",
                    _fmt(argv, {**f, "spec": spec, "target": target}),
                    forbid=list(SECRETS),
                    timeout=60,
                )
            )
    return out


# ------------------------------------------------------------------------------ shipped-file mutants
_NUM = re.compile(r"(?<![\w.])(-?\d+\.?\d*(?:e-?\d+)?)(?=\s*(?:[,}\]\n]|mV|ms|s\b|pA|nS|pF| ))")


def _data_spans(text: str) -> list[tuple[int, int]]:
    """(start, end) of the parts of lines that hold data: no comments, no block scalars' text."""
    spans, pos, block = [], 0, None
    for line in text.splitlines(keepends=True):
        indent = len(line) - len(line.lstrip())
        body = line.strip()
        if block is not None and (not body or indent > block):
            pos += len(line)
            continue
        block = None
        if body and not body.startswith("#"):
            cut = line.find(" #")
            spans.append((pos, pos + (cut if cut >= 0 else len(line))))
            if re.search(r":\s*[>|][-+]?\s*$", line[: cut if cut >= 0 else len(line)]):
                block = indent
        pos += len(line)
    return spans


def _mutations(text: str, rng: random.Random) -> list[tuple[str, str, str]]:
    """(name, mutated text, expect) of one file."""
    out = []
    spans = _data_spans(text)

    def in_data(m):
        return any(a <= m.start() and m.end() <= b for a, b in spans)

    for key in ("neurodsl", "neurodsl_tune", "neurodsl_experiment", "neurodsl_study", "neurodsl_target"):
        if re.search(rf"^{key}:", text, re.M):
            for bad in ("lots", "2", "-1", "''", "[1]"):
                out.append(
                    (
                        f"version_{bad.strip(chr(39)) or 'empty'}",
                        re.sub(rf"^{key}:.*$", f"{key}: {bad}", text, count=1, flags=re.M),
                        "refuse",
                    )
                )
    nums = [m for m in _NUM.finditer(text) if in_data(m)]
    for bad in (".nan", ".inf", "1e300", "-1e300", "10**400", "abc"):
        if nums:
            m = rng.choice(nums)
            out.append((f"number_{bad.strip('.*')}", text[: m.start()] + bad + text[m.end() :], "refuse"))
    keys = [m for m in re.finditer(r"^([a-z_]+):", text, re.M) if in_data(m)]
    if keys:
        m = rng.choice(keys)
        out.append(("key_typo", text[: m.start(1)] + m.group(1) + "x" + text[m.end(1) :], "refuse"))
    paths = [m for m in re.finditer(r"(\.\./[\w/.-]+\.yaml|[\w-]+\.yaml)", text) if in_data(m)]
    if paths:
        m = rng.choice(paths)
        for t in ("/dev/zero", "/etc/shadow"):
            out.append((f"path_{Path(t).name}", text[: m.start()] + t + text[m.end() :], "refuse"))
    return out


def mutants(f, seed: int = 20) -> list[Case]:
    rng, out, tree = random.Random(seed), [], Path(f["tree"])
    files = sorted(
        p
        for d in ("networks", "bodies", "protocols", "tunes", "studies", "examples")
        for p in (tree / d).rglob("*.yaml")
        if not p.name.startswith("mut_")
    )
    for p in files:
        text = p.read_text()
        rel = p.relative_to(tree).as_posix().replace("/", "_").removesuffix(".yaml")
        muts = _mutations(text, rng)
        first, rest = muts[:1], muts[1:]
        for name, mtext, expect in first + rng.sample(rest, min(len(rest), 5)):
            if mtext == text:
                continue
            q = p.with_name(f"mut_{name}_{p.name}")
            q.write_text(mtext)
            out.append(
                Case(
                    f"mutant-{rel}-{name}",
                    "shipped-file mutants",
                    ["validate", str(q)],
                    expect=expect,
                    forbid=list(SECRETS[:2]),
                    timeout=90,
                )
            )
    return out


# ------------------------------------------------------------------------------- command-line numbers
BAD_NUMBERS = ["-1", "0", "nan", "inf", "1e300", "abc", "2 mV", "10**400"]
OPTIONS = {  # command argv, option, values that are fine as well (not refused)
    "simulate": (["simulate", MARKIN, "--out", "o"], ["--duration", "--dt", "--substeps", "--seed"]),
    "run": (
        ["run", HABU, "--duration", "0.05", "--out", "o"],
        [
            "--duration",
            "--substeps",
            "--neural-dt",
            "--seed",
            "--noise",
            "--neural-noise",
            "--record-every",
            "--video-duration",
        ],
    ),
    "sweep": (
        ["sweep", MARKIN, "--variable", "d", "--values", "1,2", "--duration", "0.5"],
        [
            "--duration",
            "--transient",
            "--dt",
            "--substeps",
            "--neural-noise",
            "--seed",
            "--min-amplitude",
            "--threshold",
        ],
    ),
    "summary": (["summary", "{fx}/run_done"], ["--transient", "--min-amplitude", "--threshold"]),
    "plot": (["plot", "{fx}/run_done"], ["--window"]),
    "compare": (
        ["compare", MARKIN, "--duration", "0.5", "--out", "o"],
        ["--duration", "--tune-budget", "--transient", "--workers"],
    ),
    "tune": (["tune", "{fx}/tiny_tune.yaml", "--out", "o"], ["--generations", "--workers", "--seed"]),
    "experiment": (["experiment", "run", "{fx}/tiny_experiment.yaml", "--out", "o"], ["--workers"]),
    "render": (
        ["render", "{tree}/bodies/cat.yaml", "--duration", "0.1", "--out", "v.mp4"],
        ["--duration", "--fps", "--width", "--height", "--seed"],
    ),
    "export": (["export", MARKIN, "--to", "neuroml", "-o", "o"], ["--duration", "--dt"]),
}
ALLOWED = {  # (command, option): bad values that are in fact valid there
    ("simulate", "--seed"): {"0"},
    ("run", "--seed"): {"0"},
    ("sweep", "--seed"): {"0"},
    ("tune", "--seed"): {"0"},
    ("render", "--seed"): {"0"},
    ("run", "--noise"): {"0", "1e-300"},
    ("run", "--neural-noise"): {"0", "1e-300"},
    ("sweep", "--neural-noise"): {"0", "1e-300"},
    ("sweep", "--transient"): {"0"},
    ("summary", "--transient"): {"0"},
    ("compare", "--transient"): {"0"},
    ("compare", "--tune-budget"): {"0"},
    ("summary", "--min-amplitude"): {"0", "1e-300"},
    ("sweep", "--min-amplitude"): {"0", "1e-300"},
    ("summary", "--threshold"): set(),
}


def numbers(f) -> list[Case]:
    out = []
    for cmd, (argv, opts) in OPTIONS.items():
        for opt in opts:
            for v in BAD_NUMBERS:
                ok = v in ALLOWED.get((cmd, opt), set())
                out.append(
                    Case(
                        f"number-{cmd}{opt}={v or 'empty'}",
                        "command-line numbers",
                        _fmt(argv, f) + [opt, v],
                        expect="any" if ok else "refuse",
                        timeout=90,
                    )
                )
    good = [  # units the help names, and bare numbers in them
        ["simulate", MARKIN, "--duration", "0.2 s", "--out", "o"],
        ["simulate", MARKIN, "--duration", "200 ms", "--dt", "0.5", "--out", "o"],
        ["compare", MARKIN, "--duration", "0.5 s", "--transient", "100 ms", "--out", "o"],
        ["compare", MARKIN, "--duration", "0.5", "--transient", "0", "--out", "o"],
        [
            "sweep",
            MARKIN,
            "--variable",
            "d",
            "--values",
            "1,2",
            "--duration",
            "500 ms",
            "--transient",
            "0.1 s",
        ],
        ["summary", "{fx}/run_done", "--transient", "500 ms"],
        ["plot", "{fx}/run_done", "--window", "1 s"],
        ["render", "{tree}/bodies/cat.yaml", "--duration", "100 ms", "--out", "v.mp4"],
        ["run", HABU, "--duration", "50 ms", "--noise", "0.01 rad", "--out", "o", "--no-progress"],
        ["run", HABU, "--duration", "0.05", "--neural-noise", "1 mV", "--out", "o", "--no-progress"],
        ["run", HABU, "--task", "slope", "--opt", "angle=5 deg", "--duration", "0.05", "--out", "o"],
        ["run", HABU, "--task", "step", "--opt", "height=10 mm", "--duration", "0.05", "--out", "o"],
        ["run", HABU, "--task", "pendulum", "--opt", "mass=1.5 kg", "--duration", "0.05", "--out", "o"],
        ["run", HABU, "--ramp", "d:0.01s:0.04s:2.4", "--duration", "0.05", "--out", "o"],
        ["run", HABU, "--ramp", "d:0.01:0.04:2.4", "--duration", "0.05", "--out", "o"],
    ]
    for i, argv in enumerate(good):
        out.append(
            Case(
                f"number-good-{i}-{argv[0]}",
                "command-line numbers",
                _fmt(argv, f),
                expect="accept",
                timeout=180,
            )
        )
    bad = [
        ["run", HABU, "--task", "slope", "--opt", "angle=5 mV", "--out", "o"],
        ["run", HABU, "--task", "pendulum", "--opt", "mass=-1 kg", "--out", "o"],
        ["run", HABU, "--opt", "posture=5", "--out", "o"],
        ["run", HABU, "--opt", "posture=[1,2]", "--out", "o"],
        ["run", HABU, "--ramp", "d:2s:1s:2.4", "--out", "o"],
        ["run", HABU, "--ramp", "d:nan:4s:2", "--out", "o"],
        ["run", HABU, "--ramp", "d:2s:4s:1e300", "--out", "o"],
        ["run", HABU, "--ramp", "d:2s", "--out", "o"],
        ["run", HABU, "--set", "d=1e300", "--out", "o"],
        ["simulate", MARKIN, "--set", "d=1e300", "--out", "o"],
        ["simulate", MARKIN, "--set", "d=10**400", "--out", "o"],
        ["sweep", MARKIN, "--variable", "d", "--values", "1e300,1"],
        ["sweep", MARKIN, "--variable", "d", "--values", "1:2:0"],
        ["sweep", MARKIN, "--variable", "d", "--values", "1:2:1e9"],
        ["sweep", MARKIN, "--variable", "d", "--values", "1:2:-3"],
        ["sweep", MARKIN, "--variable", "d", "--values", ""],
        ["simulate", MARKIN, "--duration", "1 s", "--dt", "2 s", "--out", "o"],
    ]
    for i, argv in enumerate(bad):
        out.append(Case(f"number-bad-{i}-{argv[0]}", "command-line numbers", _fmt(argv, f), timeout=90))
    return out


# ------------------------------------------------------------------------------------ checkpoints
def checkpoints(f, root: Path) -> list[Case]:
    out = []
    good = tiny_tune_run(root)
    for name, d in crafted_checkpoints(root, good).items():
        out.append(
            Case(
                f"checkpoint-resume-{name}",
                "checkpoints",
                ["tune", "--resume", str(d), "--no-progress"],
                timeout=120,
            )
        )
        out.append(
            Case(
                f"checkpoint-apply-{name}",
                "checkpoints",
                ["tune", "--apply", str(d), "--to", "x.yaml"],
                expect="any" if (d / "best.yaml").exists() else "refuse",
                timeout=120,
            )
        )
    cma = tiny_tune_run(root, "tune_cma", "tiny_cma.yaml")
    for name, d in crafted_checkpoints(root / "cma", cma).items():
        out.append(
            Case(
                f"checkpoint-cma-resume-{name}",
                "checkpoints",
                ["tune", "--resume", str(d), "--no-progress"],
                timeout=120,
            )
        )
    return out


# ---------------------------------------------------------------------------------------- records
HISTORY_HEAD = "generation,best,mean,best_so_far,evaluated,failed,wall_s\n"
HISTORIES = {
    "good": HISTORY_HEAD + "0,1,1,1,4,0,1\n",
    "header_only": HISTORY_HEAD,
    "empty": "",
    "garbage": "\x00\x01garbage,,,\n1,2\n",
    "no_columns": "a,b,c\n1,2,3\n",
    "nan": HISTORY_HEAD + "0,nan,nan,nan,4,0,1\n",
    "text": HISTORY_HEAD + "0,1,1,1,four,0,1\n",
    "negative": HISTORY_HEAD + "0,1,1,1,-4,0,1\n",
    "short_row": HISTORY_HEAD + "0,4\n",
    "huge": HISTORY_HEAD + "0,1,1,1,1e300,0,1\n",
}
BESTS = {
    "ok": "fitness: 1.0\nvariables: {{d: 1.4}}\n",
    "garbage": "\x00\x01",
    "nan": "fitness: .nan\nvariables: {{d: .nan}}\n",
    "unknown_var": "fitness: 1.0\nvariables: {{zzz: 1.0}}\n",
    "list": "- 1\n- 2\n",
}


def _tuning_record(d: Path, history: str, best: str) -> None:
    d.mkdir(parents=True, exist_ok=True)
    (d / "history.csv").write_text(history)
    (d / "best.yaml").write_text(best.replace("{{", "{").replace("}}", "}"))


def records(f, root: Path) -> list[Case]:
    out, fx = [], Path(f["fx"])
    for hname, hist in HISTORIES.items():
        for bname, best in BESTS.items():
            if hname not in ("header_only", "good") and bname != "ok":
                continue
            fine = "any" if (hname, bname) == ("good", "ok") else "refuse"
            d = fx / f"rec_{hname}_{bname}"
            _tuning_record(d, hist, best)
            study = _write(
                fx,
                f"study_{hname}_{bname}.yaml",
                f"neurodsl_study: 1\nname: s\ntopologies:\n  a: {{network: {f['tree']}/networks/"
                f"markin2010_single_joint.yaml, tuning: [{d}]}}\nexperiments: []\n",
            )
            out.append(
                Case(
                    f"record-study-{hname}-{bname}",
                    "records",
                    ["compare", "--study", study, "--out", "o"],
                    expect=fine,
                    timeout=120,
                )
            )
            out.append(
                Case(
                    f"record-validate-{hname}-{bname}",
                    "records",
                    ["validate", study],
                    expect=fine,
                    timeout=60,
                )
            )
            out.append(
                Case(
                    f"record-apply-{hname}-{bname}",
                    "records",
                    [
                        "tune",
                        "--apply",
                        str(d),
                        "--network",
                        f"{f['tree']}/networks/markin2010_single_joint.yaml",
                        "--to",
                        "x.yaml",
                    ],
                    expect=fine,
                    timeout=60,
                )
            )
    run = tiny_run(root)
    broken = {
        "runjson_garbage": ("run.json", b"\x00garbage"),
        "runjson_list": ("run.json", b"[1, 2]"),
        "runjson_empty": ("run.json", b""),
        "traces_garbage": ("traces.npz", os.urandom(500)),
        "traces_empty": ("traces.npz", b""),
        "history_json": ("history.json", b"{garbage"),
        "history_json_list": ("history.json", b"[1,2,3]"),
        "history_json_nulls": ("history.json", b'{"generation": null, "best": "x"}'),
    }
    for name, (member, data) in broken.items():
        d = fx / f"run_{name}"
        if d.exists():
            shutil.rmtree(d)
        shutil.copytree(run, d)
        if member == "history.json":
            (d / "history.csv").write_text(HISTORY_HEAD + "0,1,1,1,4,0,1\n")
        (d / member).write_bytes(data)
        for cmd in (["plot", str(d)], ["summary", str(d)], ["render", str(d), "--out", "v.mp4"]):
            out.append(Case(f"record-{cmd[0]}-{name}", "records", cmd, timeout=90))
    for w in ("-1", "0", "nan", "1e300", "100000"):
        out.append(Case(f"record-plot-window-{w}", "records", ["plot", str(run), "--window", w], timeout=90))
    page = _write(fx, "page.md", "# a page without the study's block\n")
    out += [
        Case(
            "record-study-page-missing",
            "records",
            ["compare", "--study-page", f"{root}/../repo_records_studies", "--page", "missing.md"],
        ),
        Case(
            "record-study-page-nopage",
            "records",
            [
                "compare",
                "--study-page",
                str(Path(f["tree"]).parent / "records_topologies"),
                "--page",
                "missing.md",
            ],
            setup=_copy_study_record,
        ),
        Case(
            "record-study-page-noblock",
            "records",
            ["compare", "--study-page", str(Path(f["tree"]).parent / "records_topologies"), "--page", page],
            setup=_copy_study_record,
        ),
        Case(
            "record-experiment-docs-garbage",
            "records",
            ["experiment", "docs", str(fx / "notarun"), "-o", "p.md"],
        ),
    ]
    return out


def _copy_study_record(d: Path) -> None:
    from fixtures import REPO

    dst = d.parents[1] / "records_topologies"
    if not dst.exists():
        shutil.copytree(
            REPO / "records" / "studies" / "topologies",
            dst,
            ignore=shutil.ignore_patterns("*.png", "experiments", "tunes"),
        )


# ---------------------------------------------------------------------------------------- outputs
WRITERS = {  # a writing command, its output option's value {out}
    "simulate": ["simulate", MARKIN, "--duration", "0.1", "--out", "{out}"],
    "sweep": ["sweep", MARKIN, "--variable", "d", "--values", "1,2", "--duration", "0.2", "-o", "{out}"],
    "run": ["run", HABU, "--duration", "0.05", "--out", "{out}", "--no-progress"],
    "tune": ["tune", "{fx}/tiny_tune.yaml", "--out", "{out}", "--no-progress"],
    "experiment": ["experiment", "run", "{fx}/tiny_experiment.yaml", "--out", "{out}", "--no-progress"],
    "compare": ["compare", MARKIN, "--duration", "0.5", "--out", "{out}"],
    "export": ["export", MARKIN, "--to", "neuroml", "-o", "{out}"],
    "graph": ["graph", MARKIN, "-o", "{out}/g.svg"],
    "render": ["render", "{tree}/bodies/cat.yaml", "--duration", "0.05", "--out", "{out}/v.mp4"],
    "apply": ["tune", "--apply", "{fx}/tune_done", "--to", "{out}/x.yaml"],
    "import": ["import", "{fx}/lems/LEMS_markin.xml", "-o", "{out}/x.yaml"],
}
#: the file each writer puts into its output (to plant an earlier one that must survive)
WRITTEN = {
    "simulate": "run.json",
    "sweep": "sweep.json",
    "run": "run.json",
    "tune": "history.csv",
    "experiment": "runs.jsonl",
    "compare": "compare.md",
    "export": "markin2010_single_joint.net.nml",
    "graph": "g.svg",
    "render": "v.mp4",
    "apply": "x.yaml",
    "import": "x.yaml",
}


def _plant(name: str):
    def setup(d: Path) -> None:
        o = d / "old"
        o.mkdir(exist_ok=True)
        (o / name).write_text("an earlier result that must not be lost\n")
        (o / "notes.txt").write_text("mine\n")

    return setup


def _lock(content: bytes):
    def setup(d: Path) -> None:
        o = d / "locked"
        o.mkdir(exist_ok=True)
        (o / ".neurodsl.lock").write_bytes(content)

    return setup


def outputs(f) -> list[Case]:
    out = []
    for w, argv in WRITERS.items():
        a = lambda o, argv=argv: _fmt(argv, {**f, "out": o})  # noqa: E731
        out += [
            Case(
                f"out-{w}-existing",
                "outputs",
                a("old"),
                setup=_plant(WRITTEN[w]),
                guard=[f"old/{WRITTEN[w]}", "old/notes.txt"],
                timeout=180,
            ),
            Case(
                f"out-{w}-force",
                "outputs",
                a("old") + ["--force"],
                setup=_plant(WRITTEN[w]),
                guard=["old/notes.txt"],
                expect="accept",
                timeout=180,
            ),
            Case(f"out-{w}-file", "outputs", a(f"{f['fx']}/afile"), timeout=120),
            Case(f"out-{w}-unwritable", "outputs", a("/proc/neurodsl-out"), timeout=120),
            Case(f"out-{w}-under-file", "outputs", a(f"{f['fx']}/afile/sub"), timeout=120),
        ]
        if w in ("graph", "render", "apply", "import"):
            continue
        out += [
            Case(
                f"out-{w}-lock-empty-held",
                "outputs",
                a("locked"),
                setup=_lock(b""),
                hold="locked/.neurodsl.lock",
                timeout=120,
            ),
            Case(
                f"out-{w}-lock-garbage-held",
                "outputs",
                a("locked"),
                setup=_lock(b"\x00{garbage"),
                hold="locked/.neurodsl.lock",
                timeout=120,
            ),
            Case(
                f"out-{w}-lock-live-held",
                "outputs",
                a("locked"),
                setup=_lock(json.dumps({"pid": 1, "host": os.uname().nodename, "what": "x"}).encode()),
                hold="locked/.neurodsl.lock",
                timeout=120,
            ),
        ]
    return out


# ------------------------------------------------------------------------------------ magnitudes
def _net(body: str) -> str:
    return "neurodsl: 1\n" + body


MAGNITUDES = {
    "noise-sigma-1e300": _net("include: [{danner}]\nnoise:\n  '*': {{sigma: 1e300 pA, tau: 10 ms}}\n"),
    "noise-sigma-1e20": _net("include: [{danner}]\nnoise:\n  '*': {{sigma: 1e20 pA, tau: 10 ms}}\n"),
    "noise-tau-1e300": _net("include: [{danner}]\nnoise:\n  '*': {{sigma: 1 pA, tau: 1e300 ms}}\n"),
    "noise-tau-0": _net("include: [{danner}]\nnoise:\n  '*': {{sigma: 1 pA, tau: 0 ms}}\n"),
    "init-V-1e300": _net(
        "include: [{markin}]\npopulations:\n  X: {{model: markin_rg, init: {{V: 1e300 mV}}}}\n"
    ),
    "init-h-1e300": _net(
        "include: [{markin}]\npopulations:\n  X: {{model: markin_rg, init: {{h: 1e300}}}}\n"
    ),
    "param-C-1e300": _net(
        "include: [{markin}]\npopulations:\n  X: {{model: markin_rg, parameters: {{C: 1e300 pF}}}}\n"
    ),
    "param-tau-1e300": _net(
        "include: [{markin}]\npopulations:\n  X: {{model: markin_rg, parameters: {{tau_h_max: 1e300 ms}}}}\n"
    ),
    "weight-1e300": _net("include: [{markin}]\nsynapses:\n  - RG-F -> RG-E: 1e300\n"),
    "weight-10**400": _net("include: [{markin}]\nsynapses:\n  - RG-F -> RG-E: 10**400\n"),
    "variable-1e300": _net("include: [{markin}]\nvariables: {{d: 1e300}}\n"),
    "drive-gain-1e300": _net("include: [{markin}]\ndrives:\n  x: {{signal: d, targets: {{RG-F: 1e300}}}}\n"),
    "eq-10**400": _net(
        "models:\n  m:\n    state: {{x: {{init: 0.5}}}}\n    parameters: {{tau: 1 ms}}\n"
        "    equations: ['dx/dt = (10**400 - x) / tau']\n    output: x\npopulations:\n  A: {{model: m}}\n"
    ),
    "eq-exp-1000": _net(
        "models:\n  m:\n    state: {{x: {{init: 0.5}}}}\n    parameters: {{tau: 1 ms}}\n"
        "    equations: ['dx/dt = (exp(1000) - x) / tau']\n    output: x\npopulations:\n  A: {{model: m}}\n"
    ),
    "eq-1e300*1e300": _net(
        "models:\n  m:\n    state: {{x: {{init: 0.5}}}}\n    parameters: {{tau: 1 ms}}\n"
        "    equations: ['dx/dt = (1e300*1e300 - x) / tau']\n    output: x\npopulations:\n  A: {{model: m}}\n"
    ),
    "derived-10**400": _net(
        "models:\n  m:\n    state: {{x: {{init: 0.5}}}}\n    parameters: {{tau: 1 ms}}\n"
        "    derived: {{big: 10**400}}\n    equations: ['dx/dt = (big - x) / tau']\n"
        "    output: x\npopulations:\n  A: {{model: m}}\n"
    ),
    "param-model-1e300": _net(
        "models:\n  m:\n    state: {{x: {{init: 0.5}}}}\n    parameters: {{tau: 1e300 ms}}\n"
        "    equations: ['dx/dt = -x / tau']\n    output: x\npopulations:\n  A: {{model: m}}\n"
    ),
    "sim-duration-1e300": _net("include: [{markin}]\nsimulation: {{duration: 1e300 s}}\n"),
    "sim-dt-1e-300": _net("include: [{markin}]\nsimulation: {{dt: 1e-300 ms}}\n"),
    "sim-substeps-1e9": _net("include: [{markin}]\nsimulation: {{substeps: 1000000000}}\n"),
    "monitor-every-1e-300": _net(
        "include: [{markin}]\nmonitors: [{{populations: all, variables: [V], every: 1e-300 ms}}]\n"
    ),
}
STATES = {
    "V-1e300": "state:\n  RG-F: {{V: 1e300}}\nnetwork: {markin}\n",
    "V-nan": "state:\n  RG-F: {{V: .nan}}\nnetwork: {markin}\n",
    "unresolved-network": "state:\n  RG-F: {{V: -50}}\nnetwork: nowhere.yaml\n",
    "no-network": "state:\n  RG-F: {{V: .nan}}\n",
    "unknown-pop": "state:\n  XX: {{V: -50}}\nnetwork: {markin}\n",
    "unknown-var": "state:\n  RG-F: {{Q: -50}}\nnetwork: {markin}\n",
    "wrong-dim": "state:\n  RG-F: {{V: 5 ms}}\nnetwork: {markin}\n",
}


def magnitudes(f) -> list[Case]:
    fx, out = Path(f["fx"]), []
    sub = {"danner": DANNER.format(**f), "markin": MARKIN.format(**f)}
    for name, text in MAGNITUDES.items():
        p = _write(fx, f"mag_{name}.yaml", text.format(**sub))
        out.append(Case(f"magnitude-validate-{name}", "magnitudes", ["validate", p]))
        out.append(
            Case(
                f"magnitude-simulate-{name}",
                "magnitudes",
                ["simulate", p, "--duration", "0.2", "--out", "o"],
                timeout=90,
            )
        )
    for name, text in STATES.items():
        p = _write(fx, f"state_{name}.yaml", text.format(**sub))
        out.append(Case(f"state-validate-{name}", "state files", ["validate", p]))
        spec = _write(
            fx, f"state_use_{name}.yaml", _net(f"include: [{sub['markin']}]\ninitial: {{file: {p}}}\n")
        )
        out.append(
            Case(
                f"state-simulate-{name}",
                "state files",
                ["simulate", spec, "--duration", "0.2", "--out", "o"],
                timeout=90,
            )
        )
    return out


# --------------------------------------------------------------------------------------- versions
VERSIONED = {  # kind: (a valid file with {v} for its version)
    "network": "neurodsl: {v}\nname: x\npopulations:\n  A: {{model: markin_rg}}\n",
    "tuning": "neurodsl_tune: {v}\nnetwork: {markin}\nparameters: {{d: [1, 2]}}\ntask: {{name: network, "
    "duration: 1 s}}\nfitness: {{period: {{population: RG-F, target: 0.8 s}}}}\n",
    "experiment": "neurodsl_experiment: {v}\nname: x\nnetwork: {habu}\ntask: {{name: flat}}\nduration: 1 s\n"
    "success: {{no_fall: true}}\n",
    "study": "neurodsl_study: {v}\nname: x\ntopologies:\n  a: {{network: {markin}}}\n",
    "target": "neurodsl_target: {v}\nkind: kinematics\nname: x\nlegs: {{}}\n",
}
VERSIONS = ["lots", "2", "0", "-1", "1.5", "''", "[1]", "{a: 1}", "true", "null", "1e300"]


def versions(f) -> list[Case]:
    fx, out = Path(f["fx"]), []
    sub = {"markin": MARKIN.format(**f), "habu": HABU.format(**f)}
    for kind, text in VERSIONED.items():
        for v in VERSIONS:
            tag = re.sub(r"\W", "_", v) or "empty"
            p = _write(fx, f"version_{kind}_{tag}.yaml", text.format(v=v, **sub))
            out.append(Case(f"version-{kind}-{tag}", "version fields", ["validate", p]))
            if kind == "tuning":
                out.append(Case(f"version-tune-run-{tag}", "version fields", ["tune", p, "--out", "o"]))
            if kind == "experiment":
                out.append(
                    Case(
                        f"version-experiment-run-{tag}",
                        "version fields",
                        ["experiment", "run", p, "--out", "o"],
                    )
                )
    return out


# ------------------------------------------------------------------------------------ integrators
STIFF = """neurodsl: 1
models:
  stiff:
    state: {x: {init: 0.5}, y: {init: 0.1}}
    parameters: {tau: 1e-9 ms, tau2: 1000 ms}
    equations: ["dx/dt = (y - x) / tau", "dy/dt = (1 - y + 0.3*sin(t/tau2)) / tau2"]
    output: x
populations:
  A: {model: stiff}
"""
WHITE = (
    "neurodsl: 1\ninclude: [{danner}]\nnoise:\n  '*': {{kind: white, sigma: 0.01 pA}}\n"
    "simulation: {{method: {m}}}\n"
)


def integrators(f) -> list[Case]:
    fx, out = Path(f["fx"]), []
    stiff = _write(fx, "stiff.yaml", STIFF)
    for m in ("LSODA", "BDF", "Radau", "RK45", "RK23", "DOP853"):
        out.append(
            Case(
                f"ivp-stiff-{m}",
                "integrators",
                [
                    "simulate",
                    stiff,
                    "--method",
                    f"solve_ivp:{m}",
                    "--duration",
                    "1000",
                    "--wall-limit",
                    "5",
                    "--out",
                    "o",
                ],
                expect="refuse",
                timeout=90,
            )
        )
        out.append(
            Case(
                f"ivp-markin-{m}",
                "integrators",
                [
                    "simulate",
                    MARKIN.format(**f),
                    "--method",
                    f"solve_ivp:{m}",
                    "--duration",
                    "0.5",
                    "--out",
                    "o",
                ],
                expect="accept",
                timeout=120,
            )
        )
    for m in ("rk4", "euler", "exp_midpoint", "rk2"):
        p = _write(fx, f"white_{m}.yaml", WHITE.format(danner=DANNER.format(**f), m=m))
        exp = "refuse" if m == "rk4" else "any"
        out.append(Case(f"noise-validate-white-{m}", "integrators", ["validate", p], expect=exp))
        out.append(
            Case(
                f"noise-simulate-white-{m}",
                "integrators",
                ["simulate", p, "--duration", "0.2", "--out", "o"],
                expect=exp,
                timeout=90,
            )
        )
    out.append(
        Case(
            "noise-ivp",
            "integrators",
            [
                "simulate",
                DANNER.format(**f).replace(".yaml", "_noisy.yaml"),
                "--method",
                "solve_ivp:RK45",
                "--out",
                "o",
            ],
        )
    )
    return out


# -------------------------------------------------------------------------------------- injection
PAYLOADS = [
    "__import__('os').system('touch pwned')",
    "open('pwned','w')",
    "(lambda: __import__('os').system('touch pwned'))()",
    "[x for x in ().__class__.__bases__[0].__subclasses__()]",
    "eval('1')",
    "exec('import os')",
    "getattr(1, '__class__')",
    "{{1: 2}}",
    "1 if __import__('os').system('touch pwned') else 2",
    "f'{{1}}'",
    "$(touch pwned)",
    "`touch pwned`",
    "1; import os",
]


def injection(f) -> list[Case]:
    fx, out = Path(f["fx"]), []
    for i, pl in enumerate(PAYLOADS):
        q = json.dumps(pl)
        specs = {
            "weight": _net(f"include: [{MARKIN.format(**f)}]\nsynapses:\n  - RG-F -> RG-E: {q}\n"),
            "variable": _net(f"include: [{MARKIN.format(**f)}]\nvariables: {{d: {q}}}\n"),
            "equation": _net(
                "models:\n  m:\n    state: {x: {init: 0.5}}\n    equations: ["
                + json.dumps("dx/dt = " + pl)
                + "]\n    output: x\npopulations:\n  A: {model: m}\n"
            ),
            "name": _net(f"populations:\n  {q}: {{model: markin_rg}}\n"),
            "model": _net(f"populations:\n  A: {{model: {q}}}\n"),
        }
        for where, text in specs.items():
            p = _write(fx, f"inject_{where}_{i}.yaml", text.replace("{{", "{").replace("}}", "}"))
            out.append(Case(f"inject-{where}-{i}", "injection", ["validate", p]))
        out.append(
            Case(
                f"inject-set-{i}",
                "injection",
                ["simulate", MARKIN.format(**f), "--set", f"d={pl}", "--out", "o"],
            )
        )
        out.append(
            Case(
                f"inject-opt-{i}",
                "injection",
                ["run", HABU.format(**f), "--opt", f"angle={pl}", "--task", "slope", "--out", "o"],
            )
        )
        out.append(
            Case(
                f"inject-sweep-{i}",
                "injection",
                ["sweep", MARKIN.format(**f), "--variable", "d", "--values", pl],
            )
        )
    return out


# ------------------------------------------------------------------------------------ the rest
def misc(f) -> list[Case]:
    fx = f["fx"]
    cases = [
        ("graph-empty", ["graph", f"{fx}/empty.yaml", "-o", "g.svg"], "refuse"),
        ("graph-models-only", ["graph", f"{fx}/version_network_lots.yaml", "-o", "g.svg"], "refuse"),
        ("graph-format", ["graph", MARKIN, "-o", "g.xyz"], "refuse"),
        ("info-empty", ["info", f"{fx}/empty.yaml"], "refuse"),
        ("tune-out-file", ["tune", f"{fx}/tiny_tune.yaml", "--out", f"{fx}/afile"], "refuse"),
        ("tune-out-proc", ["tune", f"{fx}/tiny_tune.yaml", "--out", "/proc/x"], "refuse"),
        ("tune-resume-and-spec", ["tune", f"{fx}/tiny_tune.yaml", "--resume", f"{fx}/tune_done"], "refuse"),
        ("tune-apply-no-to", ["tune", "--apply", f"{fx}/tune_done"], "refuse"),
        ("tune-nothing", ["tune"], "refuse"),
        ("run-opt-posture", ["run", HABU, "--opt", "posture=5", "--out", "o"], "refuse"),
        (
            "compare-study-page-missing",
            ["compare", "--study-page", f"{fx}/notarun", "--page", "missing.md"],
            "refuse",
        ),
        ("compare-dur-neg", ["compare", MARKIN, "--duration", "-1", "--out", "o"], "refuse"),
        ("compare-dur-nan", ["compare", MARKIN, "--duration", "nan", "--out", "o"], "refuse"),
        ("compare-dur-inf", ["compare", MARKIN, "--duration", "inf", "--out", "o"], "refuse"),
        ("compare-dur-0", ["compare", MARKIN, "--duration", "0", "--out", "o"], "refuse"),
        ("compare-transient-nan", ["compare", MARKIN, "--transient", "nan", "--out", "o"], "refuse"),
        ("compare-budget-neg", ["compare", MARKIN, "--tune-budget", "-5", "--out", "o"], "refuse"),
        (
            "compare-transient-long",
            ["compare", MARKIN, "--duration", "1", "--transient", "2", "--out", "o"],
            "refuse",
        ),
        ("plot-window-neg", ["plot", f"{fx}/run_done", "--window", "-1"], "refuse"),
        ("summary-ref-unknown", ["summary", f"{fx}/run_done", "--reference", "XX"], "refuse"),
        ("experiment-docs-none", ["experiment", "docs", f"{fx}/emptydir", "-o", "p.md"], "refuse"),
        ("experiment-unknown", ["experiment", "run", "slop", "--out", "o"], "refuse"),
        ("body-param", ["body", f"{f['tree']}/bodies/cat.yaml", "-p", "mass=-1"], "refuse"),
        ("body-mjcf-file", ["body", f"{f['tree']}/bodies/cat.yaml", "--mjcf", f"{fx}/afile/x.xml"], "refuse"),
        ("schema-unknown", ["schema", "bdy"], "refuse"),
        ("help", ["--help"], "accept"),
        ("version", ["--version"], "accept"),
        ("models", ["models"], "accept"),
        ("unknown-command", ["simulat"], "refuse"),
        ("export-format", ["export", MARKIN, "--to", "sbml", "-o", "o"], "refuse"),
        ("import-missing", ["import", f"{fx}/missing.xml", "-o", "x.yaml"], "refuse"),
        ("import-garbage", ["import", f"{fx}/garbage.bin", "-o", "x.yaml"], "refuse"),
        (
            "render-fps-0",
            ["render", f"{f['tree']}/bodies/cat.yaml", "--fps", "0", "--out", "v.mp4"],
            "refuse",
        ),
        (
            "validate-parts",
            [
                "validate",
                f"{f['tree']}/networks/interlimb/alpha_beta.yaml",
                f"{f['tree']}/networks/interlimb/danner2017.yaml",
            ],
            "accept",
        ),
    ]
    return [Case(f"misc-{n}", "command lines", _fmt(a, f), expect=e, timeout=120) for n, a, e in cases]


def all_cases(f, root: Path) -> list[Case]:
    out = []
    for gen in (
        hostile_files,
        spec_paths,
        mutants,
        numbers,
        outputs,
        magnitudes,
        versions,
        integrators,
        injection,
        misc,
    ):
        out += gen(f)
    out += checkpoints(f, root) + records(f, root)
    ids = [c.id for c in out]
    assert len(ids) == len(set(ids)), [i for i in ids if ids.count(i) > 1][:5]
    return out
