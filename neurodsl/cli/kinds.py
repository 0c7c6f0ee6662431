"""The kinds of file neurodsl reads, in one registry: how to recognise each, check it and describe it.

``neurodsl validate FILE...`` recognises each file's kind from its top-level keys (or takes
``--kind``) and checks it the way the command that reads it would; ``neurodsl schema KIND`` prints
the JSON Schema of a kind.  Every problem is reported as ``file.yaml:line:col: path: message``.

=============  ==============================================  ======================================
kind           recognised by                                   checked by
=============  ==============================================  ======================================
network        ``neurodsl``, ``populations``, ``models``,      load + resolve + reference checks (a part:
               ``circuits``, ``instances``, ``include``        in the networks beside it that include it)
tuning         ``neurodsl_tune``, or ``network`` with          :func:`neurodsl.tune.load_tune_spec`
               ``parameters``                                  (its network and tasks too)
experiment     ``neurodsl_experiment``                         :func:`neurodsl.experiments.load_experiment`
                                                               (its network, task, conditions too)
study          ``neurodsl_study``                              :func:`neurodsl.compare.study_spec.load_study`
                                                               (networks, tuning records, experiments)
body           ``torso`` and ``legs``                          :func:`neurodsl.body.spec.load_body`
variables      ``variables:`` alone (with ``fitness``,         :mod:`neurodsl.lang.varfile`
               ``generation``), or names mapped to numbers
state          ``state:`` (with ``description``, ``network``,  :mod:`neurodsl.lang.initial` (its values;
               ``time_ms``)                                    against its ``network`` when that is a file)
target         ``neurodsl_target``                             :func:`neurodsl.tune.targets.load_target`
                                                               (its muscles against the shipped cat's)
=============  ==============================================  ======================================
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from ..core.errors import Diagnostic, SpecError, did_you_mean
from ..core.yamlio import load_yaml

__all__ = ["FileKind", "KINDS", "detect_kind", "check_file", "json_schema", "body_override_text"]


@dataclass(frozen=True)
class FileKind:
    name: str
    detect: Callable[[dict], bool]
    check: Callable[[Path], tuple[str, list[Diagnostic]]]  # (summary, warnings); raises SpecError
    model: Callable[[], type]  # the pydantic model whose JSON Schema describes the file


def _network_check(p: Path):
    from ..graph.build import build_graph
    from ..lang.resolve import load_network

    try:
        net = load_network(p)
    except SpecError as e:
        return _part_check(p, e)
    G = build_graph(net)
    ws = list(net.warnings) + list(G.graph.get("warnings", []))
    if not net.populations:
        ws.append(
            Diagnostic(
                "defines no populations: nothing to simulate (fine for a file to include)",
                str(p),
                1,
                1,
                severity="warning",
            )
        )
    summary = (
        f"{len(net.populations)} populations, {len(net.synapses)} synapses, {len(net.variables)} variables"
    )
    over = body_override_text(net)
    return (summary + (f"; {over}" if over else ""), ws)


def body_override_text(net) -> str | None:
    """What the network's ``body.muscles`` / ``body.muscle_model`` put in place of the body file's
    values, in words (None when it sets none): the parameters it sets for every muscle — the body
    file's values of those are not used —, those it sets for some, and the model constants."""
    if not net.body_params:
        return None
    from ..body.spec import default_body_path, load_body
    from ..couple.binding import body_overrides

    path = Path(net.body_spec) if net.body_spec else default_body_path()
    names = load_body(path).muscle_names()
    over = body_overrides(net, names)
    constants = list(dict.fromkeys(b.param for b in net.body_params if b.is_model_constant))
    every = [p for p, k in over.items() if k == len(names) and p not in constants]
    some = [f"{p} of {k}" for p, k in over.items() if 0 < k < len(names) and p not in constants]
    parts = []
    if every:
        parts.append(f"{', '.join(every)} of all {len(names)} muscles")
    if some:
        parts.append(", ".join(some) + f" of {len(names)} muscles")
    if constants:
        parts.append(f"the muscle model's {', '.join(constants)}")
    return f"body.muscles overrides {path.name}'s values: " + "; ".join(parts)


def _part_check(p: Path, err: SpecError):
    """A file that is not a network on its own (names it does not define: an interlimb coupling, a
    circuit's part) checked as a part: in the networks beside it, or one folder up, that include it;
    its own problems reported as found there, an including network's other problems not."""
    from ..core.paths import record_path
    from ..lang.loader import includers
    from ..lang.resolve import load_network

    outer, checked = includers(p), []
    for net_file in outer:
        try:
            load_network(net_file)
        except SpecError as e:
            own = [d for d in e.diagnostics if d.file and Path(d.file).resolve() == p.resolve()]
            if own:
                raise SpecError(own) from None
            continue  # the including network's own problems: not the part's
        checked.append(record_path(net_file))
    if not checked:
        hint = Diagnostic(
            "not a network on its own; if it is a part, validate a network that includes it (none "
            "beside it, or one folder up, does and loads)",
            str(p),
            severity="warning",
        )
        raise SpecError(list(err.diagnostics) + [hint]) from None
    return f"a part, not a network on its own: checked as included by {', '.join(checked)}", []


def _tuning_check(p: Path):
    from ..tune.problem import load_tune_spec

    pr = load_tune_spec(p)
    return f"{pr.dim} parameters, optimizer {pr.spec.optimizer.method}, task {pr.spec.task.name}", list(
        pr.warnings
    )


def _experiment_check(p: Path):
    from ..experiments.spec import load_experiment

    ex = load_experiment(p)
    return ex.describe(), list(ex.warnings)


def _study_check(p: Path):
    from ..compare.study_spec import load_study

    st = load_study(p)
    return st.describe(), list(st.warnings)


def _body_check(p: Path):
    from ..body.spec import load_body

    b = load_body(p)
    return f"{b.mass:.3g} kg, {len(b.joint_names())} joints, {len(b.muscle_names())} muscles", []


def _target_check(p: Path):
    from ..body.spec import load_body
    from ..tune.targets import load_kinematics, load_target

    data = load_yaml(p).data
    if isinstance(data, dict) and data.get("kind") == "kinematics":
        k = load_kinematics(p)
        return f"kinematics of {', '.join(k.legs)} legs", []
    t = load_target(p, load_body().muscle_names())
    n = sum(len(b) for b in t.bursts.values())
    return f"{len(t.bursts)} muscles with data, {n} bursts", []


def _variables_check(p: Path):
    from ..lang.varfile import load_variables

    return f"{len(load_variables(p))} values", []


def _state_check(p: Path):
    """A state file's values (finite numbers or quantities); when it names its ``network`` (a file
    relative to the state file, as ``neurodsl simulate`` writes it, or a shipped network's name),
    checked against that network too — a name that resolves to no network file is an error, a
    state file that names none says it was not checked against one."""
    import json
    import tempfile

    from ..core.paths import find_beside
    from ..core.yamlio import relocated
    from ..lang.initial import check_state_values, load_state_file
    from ..lang.resolve import load_network

    sf, doc = load_state_file(p)
    check_state_values(sf, doc)
    n = sum(len(v) for v in sf.state.values())
    head = f"{len(sf.state)} populations, {n} values"
    if not sf.network:
        return head + ", not checked against a network (the file names none)", []
    net = find_beside(p.resolve().parent, sf.network, "network")
    try:
        load_network(net)
    except SpecError as e:
        raise relocated(e, doc.source, ("network",)) from None
    with tempfile.TemporaryDirectory(prefix="neurodsl-state-") as d:  # a network that starts from the file
        probe = Path(d) / "probe.yaml"
        probe.write_text(
            f"neurodsl: 1\ninclude: [{json.dumps(str(net.resolve()))}]\n"
            f"initial: {{file: {json.dumps(str(p.resolve()))}}}\n"
        )
        try:
            load_network(probe)
        except SpecError as e:
            raise relocated(e, doc.source, ("network",)) from None
    return head + f", checked against {sf.network}", []


def _models():
    from ..body.spec import BodySpec
    from ..compare.study_spec import StudySpec
    from ..experiments.spec import ExperimentSpec
    from ..lang.initial import StateFile
    from ..lang.schema import NetworkSpec
    from ..lang.varfile import VariableFile
    from ..tune.spec import TuneSpec
    from ..tune.targets import TargetFile

    return {
        "network": NetworkSpec,
        "tuning": TuneSpec,
        "body": BodySpec,
        "variables": VariableFile,
        "experiment": ExperimentSpec,
        "state": StateFile,
        "study": StudySpec,
        "target": TargetFile,
    }


_NETWORK_KEYS = {"neurodsl", "populations", "models", "circuits", "instances", "include"}

KINDS: dict[str, FileKind] = {
    k.name: k
    for k in (
        FileKind(
            "tuning",
            lambda d: "neurodsl_tune" in d or ("network" in d and "parameters" in d),
            _tuning_check,
            lambda: _models()["tuning"],
        ),
        FileKind(
            "experiment",
            lambda d: "neurodsl_experiment" in d,
            _experiment_check,
            lambda: _models()["experiment"],
        ),
        FileKind("study", lambda d: "neurodsl_study" in d, _study_check, lambda: _models()["study"]),
        FileKind("target", lambda d: "neurodsl_target" in d, _target_check, lambda: _models()["target"]),
        FileKind(
            "network", lambda d: bool(_NETWORK_KEYS & set(d)), _network_check, lambda: _models()["network"]
        ),
        FileKind("body", lambda d: "torso" in d and "legs" in d, _body_check, lambda: _models()["body"]),
        FileKind("variables", lambda d: _is_variables(d), _variables_check, lambda: _models()["variables"]),
        FileKind("state", lambda d: _is_state(d), _state_check, lambda: _models()["state"]),
    )
}


def _is_state(d) -> bool:
    from ..lang.initial import is_state_file

    return is_state_file(d)


def _is_variables(d) -> bool:
    from ..lang.varfile import is_variable_file

    return is_variable_file(d)


def detect_kind(path: Path) -> str:
    """The kind of ``path`` from its top-level keys.  A file no kind claims goes to the kind whose
    keys its own are closest to (so misspelt keys get that kind's did-you-mean), and a file that is
    not a mapping to ``network`` (whose loader says what a file must be); a mapping with nothing
    close to any kind is a located :class:`SpecError`."""
    import difflib

    doc = load_yaml(path)
    data = doc.data
    if isinstance(data, dict) and not data:
        raise SpecError(doc.source.diag((), "the file is empty: nothing to check"))
    if not isinstance(data, dict):
        return "network"
    for kind in KINDS.values():
        if kind.detect(data):
            return kind.name
    best, score = None, 0.0
    for kind in KINDS.values():
        fields = set(kind.model().model_fields)
        sc = sum(
            1.0 if k in fields else 0.5 if difflib.get_close_matches(str(k), fields, 1, 0.75) else 0.0
            for k in data
        )
        if sc > score:
            best, score = kind.name, sc
    if best is None:
        raise SpecError(
            doc.source.diag(
                (),
                "cannot tell what kind of neurodsl file this is (its top-level keys "
                "match no kind: " + ", ".join(KINDS) + "); give --kind",
            )
        )
    return best


def check_file(path: Path, kind: str | None = None) -> tuple[str, str, list[Diagnostic]]:
    """(kind, summary, warnings) of one file, checked as that kind (detected when ``kind`` is None)."""
    if kind is not None and kind not in KINDS:
        raise SpecError(
            f"--kind: unknown kind '{kind}'" + did_you_mean(kind, KINDS) + f" (kinds: {', '.join(KINDS)})"
        )
    kind = kind or detect_kind(path)
    summary, warnings = KINDS[kind].check(path)
    return kind, summary, warnings


def json_schema(kind: str) -> dict:
    """The JSON Schema (draft 2020-12) of a file kind."""
    if kind not in KINDS:
        raise SpecError(
            f"unknown schema kind '{kind}'" + did_you_mean(kind, KINDS) + f" (kinds: {', '.join(KINDS)})"
        )
    s = KINDS[kind].model().model_json_schema()
    s["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    s.setdefault("title", f"neurodsl {kind} file")
    return s
