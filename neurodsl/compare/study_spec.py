"""The topology study's file: which topologies, how each is tuned, which experiments.

A study (``neurodsl compare --study FILE``) puts several CPG topologies through the same
protocol: each tuned on equal terms, each through the same experiments with its own values::

    neurodsl_study: 1
    name: topologies
    seeds: [1, 2, 3]                   # optimiser seeds: each topology's stages run once per seed
    topologies:
      habu2019:
        network: ../networks/habu2019_cat.yaml
        stages: [../tunes/study/habu2019.motor.yaml, ../tunes/study/habu2019.supported.yaml,
                 ../tunes/study/habu2019.free.yaml]
        side_stages: [../tunes/study/habu2019.motor_emg.yaml]
      habu2019_shipped: {network: ../networks/habu2019_cat.yaml}     # the spec's own values
    experiments: [flat, step]          # shipped experiment names or experiment files

A topology is tuned by the study (``stages``: tuning specs run in order from the previous stage's
best, :mod:`neurodsl.compare.study_tuning`; ``side_stages`` from their own start, reported), or
comes with finished tuning records (``tuning``: folders with ``best.yaml`` and ``history.csv``, in
stage order; the last one's values run), or with a variable file (``values``), or with its
spec's own values.  Paths are relative to the study file.  Every problem is located
(``file.yaml:line:col: path: message``), with did-you-mean for experiment names.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar, Optional

from pydantic import Field

from ..core.errors import Collector, SpecError, did_you_mean
from ..core.validation import StrictModel, validate_document, versioned
from ..core.yamlio import load_yaml
from ..experiments import shipped_experiments
from ..experiments.spec import load_experiment
from ..lang.resolve import load_network
from ..lang.varfile import load_variables
from ..tune.problem import load_tune_spec
from ..tune.records import load_record

__all__ = ["StudySpec", "Study", "Topology", "load_study"]


class TopologySpec(StrictModel):
    network: str = Field(description="the topology's network spec, relative to the study file")
    stages: list[str] = Field(
        default_factory=list,
        description="tuning specs the study runs in order, each from the previous one's best, once per seed",
    )
    side_stages: list[str] = Field(
        default_factory=list,
        description="tuning specs run from their own start too, reported and not continued",
    )
    tuning: list[str] = Field(
        default_factory=list,
        description="records of finished tunings (best.yaml, history.csv), in stage order",
    )
    values: Optional[str] = Field(None, description="a variable file of the values to run (untuned)")
    label: Optional[str] = Field(None, description="how tables name it (default: the key)")


class StudySpec(StrictModel):
    file_kind: ClassVar[str] = "a study file"
    neurodsl_study: versioned(("1",), "study file") = 1
    name: str = Field(pattern=r"^[A-Za-z0-9_.-]+$")
    description: str = ""
    topologies: dict[str, TopologySpec] = Field(min_length=1)
    experiments: list[str] = Field(default_factory=list, description="shipped experiment names or files")
    seeds: list[int] = Field(
        default_factory=lambda: [1],
        min_length=1,
        description="optimiser seeds: every topology's stages run once per seed",
    )


@dataclass
class Topology:
    name: str
    label: str
    network: Path
    tuning: list[Path]
    values: dict[str, float]  # the last stage's best values ({} untuned); staged: found when the stages ran
    fitness: Optional[float]  # the last stage's best fitness
    stages: list[Path] = field(default_factory=list)  # tuning specs run by the study
    side_stages: list[Path] = field(default_factory=list)


@dataclass
class Study:
    spec: StudySpec
    file: str
    text: str
    topologies: list[Topology]
    experiments: list[Path]
    warnings: list = field(default_factory=list)

    def describe(self) -> str:
        return f"{len(self.topologies)} topologies x {len(self.experiments)} experiment(s): " + ", ".join(
            t.name for t in self.topologies
        )


def load_study(path: str | Path) -> Study:
    """Load and check a study file: networks load, tuning directories hold their records, every
    experiment loads on every topology with its values."""
    p = Path(path)
    doc = load_yaml(p)
    spec = validate_document(doc, StudySpec)
    src, c, base = doc.source, Collector(), p.resolve().parent
    topologies = [
        t for t in (_topology(k, ts, base, src, c) for k, ts in spec.topologies.items()) if t is not None
    ]
    experiments = [e for e in (_experiment(i, x, base, src, c) for i, x in enumerate(spec.experiments)) if e]
    c.raise_if_errors()

    for t in topologies:  # the protocol must fit every topology (its conditions name their variables)
        for i, e in enumerate(experiments):
            try:
                load_experiment(e, network=t.network, variables=t.values)
            except SpecError as err:
                c.add(
                    src.diag(
                        ("experiments", i),
                        f"experiment {e.name} on {t.name}: "
                        + "; ".join(d.message for d in err.diagnostics[:3]),
                    )
                )
    c.raise_if_errors()
    return Study(spec, src.file, doc.text, topologies, experiments, c.warnings)


def _topology(key: str, ts: TopologySpec, base: Path, src, c: Collector) -> Optional[Topology]:
    net = (base / ts.network).resolve()
    if not net.is_file():
        c.add(src.diag(("topologies", key, "network"), f"no such network spec: {net}"))
        return None
    try:
        load_network(net)
    except SpecError as e:
        c.add(
            src.diag(
                ("topologies", key, "network"), f"the network does not load: {e.diagnostics[0].format()}"
            )
        )
        return None
    dirs, values, fitness = [], {}, None
    for i, d in enumerate(ts.tuning):  # each record read and checked now, before anything runs
        dp, where = (base / d).resolve(), ("topologies", key, "tuning", i)
        if not dp.is_dir():
            c.add(src.diag(where, f"{dp} is not a finished tuning run (not a folder)"))
            continue
        try:
            values, fitness, _ = load_record(dp)
        except SpecError as e:
            c.add(src.diag(where, f"{dp} is not a finished tuning run (its records: below)"))
            c.extend(e.diagnostics)
            continue
        dirs.append(dp)
    if ts.values is not None:
        values = _values_file(key, ts.values, base, src, c)
    stages = [
        p
        for p in (
            _stage(key, k, i, x, net, base, src, c)
            for k in ("stages", "side_stages")
            for i, x in enumerate(getattr(ts, k))
        )
        if p is not None
    ]
    n = len([x for x in ts.stages])
    return Topology(key, ts.label or key, net, dirs, values, fitness, stages[:n], stages[n:])


def _values_file(key: str, x: str, base: Path, src, c: Collector) -> dict:

    try:
        return load_variables((base / x).resolve())
    except SpecError as e:
        c.add(src.diag(("topologies", key, "values"), e.diagnostics[0].message))
        return {}


def _stage(key: str, kind: str, i: int, x: str, net: Path, base: Path, src, c: Collector) -> Optional[Path]:
    """A stage's tuning spec: it loads, and tunes the topology's own network."""

    p, where = (base / x).resolve(), ("topologies", key, kind, i)
    if not p.is_file():
        c.add(src.diag(where, f"no such tuning spec: {p}"))
        return None
    try:
        pr = load_tune_spec(p)
    except SpecError as e:
        c.add(src.diag(where, f"the tuning spec does not load: {e.diagnostics[0].format()}"))
        return None
    if Path(pr.network_path).resolve() != net:
        c.add(src.diag(where, f"{p.name} tunes {pr.network_path}, not this topology's network {net}"))
    return p


def _experiment(i: int, x: str, base: Path, src, c: Collector) -> Optional[Path]:
    shipped = shipped_experiments()
    if x in shipped:
        return shipped[x]
    p = (base / x).resolve()
    if p.is_file():
        return p
    c.add(
        src.diag(
            ("experiments", i),
            f"'{x}' is neither a shipped experiment nor a file"
            + did_you_mean(x, shipped)
            + f" (shipped: {', '.join(shipped)})",
        )
    )
    return None
