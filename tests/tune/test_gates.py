"""Fitness gates: synthetic CPG bursts and footfalls with known answers, the spec's checks, and the
three gaits of docs/results/walking.md scored through the product (walk > gallop > bound)."""

import json

import numpy as np
import pytest
from conftest import ROOT

from neurodsl.core.errors import SpecError
from neurodsl.tune.fitness import combine, gate_populations, gate_terms
from neurodsl.tune.problem import load_tune_text
from neurodsl.tune.spec import (
    FitnessSpec,
    GatesSpec,
    LocomotionTerm,
    PeriodGate,
    PhaseOrderGate,
    RhythmGate,
    SingleStanceGate,
    SpeedGate,
)

LEGS = ("LF", "RF", "LH", "RH")
PF = ("PFsw", "PFtd", "PFst", "PFlo")


def _square(t, period, on, off, phase=0.0):
    """1 during [on, off) of each cycle (fractions of the period), else 0."""
    ph = ((t / period) + phase) % 1.0
    return ((ph >= on) & (ph < off)).astype(float)


def _run(period=0.5, duration=10.0, stances_per_cycle=1, pf_order=PF, silent_leg=None, dt=0.01):
    t = np.arange(0.0, duration + 1e-9, dt)
    traces, loads = {}, {}
    for i, leg in enumerate(LEGS):
        ph = 0.25 * i
        traces[f"{leg}.RG-F"] = 0.0 * t if leg == silent_leg else _square(t, period, 0.0, 0.4, ph)
        for j, p in enumerate(pf_order):  # one quarter-cycle burst each, in the given order
            traces[f"{leg}.{p}"] = _square(t, period, 0.25 * j, 0.25 * j + 0.2, ph + 0.02)
        if stances_per_cycle == 1:
            loads[leg] = 20.0 * _square(t, period, 0.45, 0.95, ph)
        else:  # two stances per CPG cycle, 0.1 cycles apart (a bounce, not chatter)
            loads[leg] = 20.0 * (_square(t, period, 0.45, 0.65, ph) + _square(t, period, 0.75, 0.95, ph))
    return t, traces, loads


ALL = GatesSpec(
    rhythm=RhythmGate(),
    period=PeriodGate(min=0.45, max=0.8),
    phase_order=PhaseOrderGate(),
    single_stance=SingleStanceGate(),
    speed=SpeedGate(target=0.4),
)


def test_a_walk_passes_every_gate():
    t, tr, ld = _run()
    g = gate_terms(t, tr, ld, 10.0, 0.45, ALL, 58.86)
    assert g["cpg_period_s"] == pytest.approx(0.5, abs=0.01)
    for k in ("gate_rhythm", "gate_period", "gate_single_stance", "gate_speed"):
        assert g[k] == pytest.approx(1.0), k
    assert g["gate_phase_order"] > 0.95
    assert g["gates"] == pytest.approx(np.prod([g[k] for k in g if k.startswith("gate_")]))


def test_each_gate_catches_its_failure():
    # too fast a rhythm: (T/min)^4
    t, tr, ld = _run(period=0.3)
    assert gate_terms(t, tr, ld, 10.0, 0.45, ALL, 58.86)["gate_period"] == pytest.approx(
        (0.3 / 0.45) ** 4, rel=0.03
    )
    # a silent leg: no bursts there, the rhythm gate is 0 (and the period unknown: 0)
    t, tr, ld = _run(silent_leg="LH")
    g = gate_terms(t, tr, ld, 10.0, 0.45, ALL, 58.86)
    assert g["gate_rhythm"] == 0.0 and g["gate_period"] == 0.0 and g["cpg_period_s"] is None
    # a run that ends early (a fall at 4 s) is expected to burst only until then
    t, tr, ld = _run()
    assert gate_terms(t, tr, ld, 4.0, 0.45, ALL, 58.86)["gate_rhythm"] == pytest.approx(1.0)
    # PF neurons out of order: st before td
    t, tr, ld = _run(pf_order=("PFsw", "PFst", "PFtd", "PFlo"))
    assert gate_terms(t, tr, ld, 10.0, 0.45, ALL, 58.86)["gate_phase_order"] == pytest.approx(0.3, abs=0.02)
    # two stances per cycle: per leg 1.15 x cycles / stances = 0.575, to the 4th power
    t, tr, ld = _run(stances_per_cycle=2)
    # (burst and touchdown counts may differ by one at the ends of the 9 s window)
    assert gate_terms(t, tr, ld, 10.0, 0.45, ALL, 58.86)["gate_single_stance"] == pytest.approx(
        0.575**4, rel=0.12
    )
    # too slow: (v/target)^2
    t, tr, ld = _run()
    assert gate_terms(t, tr, ld, 10.0, 0.2, ALL, 58.86)["gate_speed"] == pytest.approx(0.25)


def test_contact_chatter_is_not_a_second_stance():
    t, tr, ld = _run(dt=0.001)
    for leg in LEGS:  # 10 ms off the ground in the middle of every stance
        ph = (t / 0.5 + 0.25 * LEGS.index(leg)) % 1.0
        ld[leg][(ph >= 0.70) & (ph < 0.72)] = 0.0
    g = gate_terms(t, tr, ld, 10.0, 0.45, GatesSpec(single_stance=SingleStanceGate()), 58.86)
    assert g["gate_single_stance"] == pytest.approx(1.0)


def test_gates_multiply_the_sum_which_stays_non_negative():
    fit = FitnessSpec(locomotion_time=LocomotionTerm(), gates=GatesSpec(speed=SpeedGate(target=0.4)))
    assert combine({"locomotion_time": 8.0, "gates": 0.5}, fit) == pytest.approx(4.0)
    fit = FitnessSpec(distance={"weight": 1.0}, gates=GatesSpec(speed=SpeedGate(target=0.4)))
    assert combine({"distance_m": -1.0, "gates": 0.5}, fit) == 0.0


def test_populations_the_gates_read():
    assert gate_populations(GatesSpec(speed=SpeedGate(target=0.4))) == []
    assert gate_populations(GatesSpec(rhythm=RhythmGate(legs=["LF"]))) == ["LF.RG-F"]
    assert gate_populations(GatesSpec(phase_order=PhaseOrderGate())) == (
        [f"{leg}.RG-F" for leg in LEGS] + [f"{leg}.{p}" for leg in LEGS for p in PF]
    )


BASE = """neurodsl_tune: 1
network: {net}
parameters: [d]
task: {{name: {task}, duration: 2 s}}
fitness:
{fitness}
"""


def _spec(fitness, task="flat", net="networks/habu2019_cat.yaml"):
    return load_tune_text(BASE.format(net=net, task=task, fitness=fitness), "t.yaml", base=ROOT)


def test_spec_checks_located():
    with pytest.raises(SpecError, match=r"t.yaml:\d+:\d+: fitness.target_speed: 'target_speed' subtracts"):
        _spec(
            "  locomotion_time: {weight: 1}\n  target_speed: {target: 0.4}\n  gates: {speed: {target: 0.4}}"
        )
    with pytest.raises(SpecError, match=r"no population 'LF.RG-X'.*did you mean 'LF.RG-F'"):
        _spec("  locomotion_time: {weight: 1}\n  gates: {rhythm: {population: '{leg}.RG-X'}}")
    with pytest.raises(SpecError, match="min .* must be below max"):
        _spec("  locomotion_time: {weight: 1}\n  gates: {period: {min: 0.8 s, max: 0.5 s}}")
    with pytest.raises(SpecError, match="phase-order gate needs one PF neuron per phase"):
        _spec(
            "  locomotion_time: {weight: 1}\n  gates: {phase_order: {}}", net="networks/markin2016_cat.yaml"
        )
    with pytest.raises(SpecError, match="gates need a body task"):
        _spec(
            "  period: {target: 1 s}\n  gates: {speed: {target: 0.4}}",
            task="network",
            net="networks/markin2010_single_joint.yaml",
        )
    # gates alone: the paper's locomotion time is the sum they multiply
    p = _spec("  gates: {speed: {target: 0.4 m/s}}")
    assert p.fitness.locomotion_time is not None and p.fitness.gates.speed.target == pytest.approx(0.4)


@pytest.fixture(scope="module")
def gated():
    from dataclasses import replace

    from neurodsl.tune import job_from_problem, load_tune_spec

    p = load_tune_spec(ROOT / "tunes" / "habu_walk_gated.yaml")
    job = job_from_problem(p)
    return p, replace(job, evaluation=dict(job.evaluation, seeds=[0]))


def test_the_product_scores_the_three_gaits(gated):
    """The shipped walk passes the gates; the gallop (two fore stances per cycle) and the bound
    (0.24 s cycle, PF order lost) do not — through neurodsl.tune's own evaluation."""
    import neurodsl as nd
    from neurodsl.lang.varfile import load_variables
    from neurodsl.tune import evaluate_chunk

    p, job = gated
    cur = nd.load_network(ROOT / "networks" / "habu2019_cat.yaml").variable_values()
    sets = {
        "walk": cur,
        "bound": {**cur, **load_variables(ROOT / "networks" / "habu2019_cat.bound.yaml")},
        "gallop": {
            **cur,
            **json.loads((ROOT / "scripts" / "research" / "walk_search" / "start_gallop.json").read_text())[
                "values"
            ],
        },
    }
    X = np.array([[v[n] for n in p.names] for v in sets.values()])
    walk, bound, gallop = evaluate_chunk(job, X)
    w, b, g = walk.terms[0], bound.terms[0], gallop.terms[0]
    assert w["gates"] > 0.9 and w["speed_mps"] > 0.4
    assert g["gate_single_stance"] < 0.5 and g["gate_period"] == 1.0 and g["speed_mps"] > 0.5
    assert b["gate_period"] < 0.1 and b["gate_phase_order"] < 0.35
    assert walk.fitness > gallop.fitness > bound.fitness


def test_a_gated_tuning_run_writes_the_best_terms(tmp_path):
    """neurodsl tune with gates: the best candidate's per-seed terms, gates included, in best_terms.json."""
    from neurodsl.tune import load_tune_text, run_tuning

    spec = BASE.format(
        net="networks/habu2019_cat.yaml",
        task="flat",
        fitness=(
            "  locomotion_time: {weight: 1}\n  survival: {weight: 0.1}\n"
            "  gates: {rhythm: {}, speed: {target: 0.4 m/s}, single_stance: {}}"
        ),
    )
    spec = spec.replace(
        "parameters: [d]",
        "parameters: {d: [1.9, 2.1]}\noptimizer: {method: ga, population: 3, generations: 1, seed: 0}",
    )
    res = run_tuning(
        load_tune_text(spec, "t.yaml", base=ROOT), tmp_path / "run", workers=1, progress=False, plot=False
    )
    doc = json.loads((tmp_path / "run" / "best_terms.json").read_text())
    assert doc["fitness"] == pytest.approx(res.best_fitness)
    t = doc["terms"][0]
    assert {
        "gate_rhythm",
        "gate_speed",
        "gate_single_stance",
        "gates",
        "cpg_period_s",
        "locomotion_time",
    } <= set(t)
    assert t["gates"] == pytest.approx(t["gate_rhythm"] * t["gate_speed"] * t["gate_single_stance"])


def test_a_leg_without_stances_or_with_too_few_fails_single_stance():
    t, tr, ld = _run()
    ld["LH"] = 0.0 * ld["LH"]  # the foot never lands
    g = gate_terms(t, tr, ld, 10.0, 0.45, GatesSpec(single_stance=SingleStanceGate(power=1.0)), 58.86)
    assert g["gate_single_stance"] == pytest.approx(0.75)  # three legs of four
    t, tr, ld = _run()
    ld["LH"] = 20.0 + 0.0 * ld["LH"]  # the foot never lifts: one endless stance, no complete one
    g = gate_terms(t, tr, ld, 10.0, 0.45, GatesSpec(single_stance=SingleStanceGate(power=1.0)), 58.86)
    assert g["gate_single_stance"] == pytest.approx(0.75)
    t, tr, ld = _run()  # every other stance missing in RH: half as many stances as cycles
    ph = (t / 0.5 + 0.75) % 1.0
    ld["RH"] = np.where((ph >= 0.45) & (ph < 0.95) & ((t / 0.5 + 0.75) % 2.0 < 1.0), 20.0, 0.0)
    g = gate_terms(t, tr, ld, 10.0, 0.45, GatesSpec(single_stance=SingleStanceGate(power=1.0)), 58.86)
    assert g["gate_single_stance"] == pytest.approx((3 + 1.15 * 0.5) / 4, rel=0.05)


def test_phase_order_is_judged_in_rg_f_cycles_whatever_the_rhythm_population():
    t, tr, ld = _run()
    for leg in LEGS:
        tr[f"{leg}.RG-E"] = 1.0 - tr[f"{leg}.RG-F"]
    gates = GatesSpec(rhythm=RhythmGate(population="{leg}.RG-E"), phase_order=PhaseOrderGate())
    assert "LF.RG-F" in gate_populations(gates) and "LF.RG-E" in gate_populations(gates)
    g = gate_terms(t, tr, ld, 10.0, 0.45, gates, 58.86)
    assert g["gate_phase_order"] > 0.95 and g["gate_rhythm"] == pytest.approx(1.0, abs=0.01)


ALSO = """neurodsl_tune: 1
network: networks/habu2019_cat.yaml
parameters: {{d: [1.9, 2.1]}}
task: {{name: flat, duration: 1.5 s}}
evaluation:
  seeds: [0, 1]
  also:
{also}
fitness:
  locomotion_time: {{weight: 1}}
  survival: {{weight: 0.1}}
"""


def test_also_tasks_are_checked_like_the_main_task():
    with pytest.raises(
        SpecError, match=r"t.yaml:8:\d+: evaluation.also\[0\].name: unknown task 'slop'.*did you mean 'slope'"
    ):
        load_tune_text(ALSO.format(also="    - {name: slop}"), "t.yaml", base=ROOT)
    with pytest.raises(
        SpecError, match=r"evaluation.also\[1\].options.angel: task 'slope' has no option 'angel'.*'angle'"
    ):
        load_tune_text(
            ALSO.format(also="    - {name: step}\n    - {name: slope, options: {angel: 5}}"),
            "t.yaml",
            base=ROOT,
        )


def test_every_candidate_runs_on_the_also_tasks_too():
    """The main task's seeds, then each 'also' task's: all runs count in the mean, each run is the
    same as a standalone run of that task."""
    from neurodsl.couple.loop import ClosedLoop
    from neurodsl.tune import evaluate_chunk, job_from_problem
    from neurodsl.tune.evaluate import run_loop_terms

    p = load_tune_text(
        ALSO.format(also="    - {name: slope, options: {angle: 6}, seeds: [3]}\n    - {name: step}"),
        "t.yaml",
        base=ROOT,
    )
    o = evaluate_chunk(job_from_problem(p), p.x0[None])[0]
    assert o.error is None
    assert [(d["task"], d["seed"]) for d in o.terms] == [
        ("flat", 0),
        ("flat", 1),
        ("slope", 3),
        ("step", 0),
        ("step", 1),
    ]
    assert o.fitness == pytest.approx(np.mean([d["fitness"] for d in o.terms]))
    lp = ClosedLoop(ROOT / "networks" / "habu2019_cat.yaml", task="slope", angle=6)
    lp.set_variables(p.as_variables(p.x0))
    lp.reset(seed=3)
    alone = run_loop_terms(lp, p.spec.task, p.fitness)
    assert (
        alone["locomotion_time"] == o.terms[2]["locomotion_time"]
        and alone["t_end_s"] == o.terms[2]["t_end_s"]
    )


def test_duty_straight_range_and_speed_band_gates():
    from neurodsl.tune.spec import DutyGate, RangeGate, StraightGate

    t, tr, ld = _run()  # stance 0.45-0.95 of each cycle: duty factor 0.5
    x = 0.5 * t
    y = 0.01 * x  # 1 % lateral drift
    ang = {"LH.knee": 0.2 * np.sin(2 * np.pi * t / 0.5), "LH.ankle": 0.1 * np.sin(2 * np.pi * t / 0.5)}
    gates = GatesSpec(
        duty=DutyGate(min=0.6),
        straight=StraightGate(max_drift=0.02),
        range=RangeGate(joints=["LH.knee", "LH.ankle"], min=0.4, power=1.0),
    )
    g = gate_terms(t, tr, ld, 10.0, 0.5, gates, 58.86, x=x, y=y, angles=ang)
    assert g["duty_factor"] == pytest.approx(0.5, abs=0.02)
    assert g["gate_duty"] == pytest.approx((0.5 / 0.6) ** 2, rel=0.05)
    assert g["drift"] == pytest.approx(0.01, rel=1e-6) and g["gate_straight"] == 1.0
    assert g["min_range_rad"] == pytest.approx(0.2, rel=0.01)
    assert g["gate_range"] == pytest.approx(0.5, rel=0.01)
    # 5 % drift: max_drift / drift
    g = gate_terms(t, tr, ld, 10.0, 0.5, gates, 58.86, x=x, y=0.05 * x, angles=ang)
    assert g["gate_straight"] == pytest.approx(0.4, rel=1e-6)
    # a speed band: too fast is scored down as (max / v)^power
    band = GatesSpec(speed=SpeedGate(target=0.4, max=0.6))
    assert gate_terms(t, tr, ld, 10.0, 0.5, band, 58.86)["gate_speed"] == 1.0
    assert gate_terms(t, tr, ld, 10.0, 0.8, band, 58.86)["gate_speed"] == pytest.approx(0.5625)
    assert gate_terms(t, tr, ld, 10.0, 0.2, band, 58.86)["gate_speed"] == pytest.approx(0.25)


def test_also_runs_take_their_own_variables_duration_and_fitness():
    from neurodsl.couple.loop import ClosedLoop
    from neurodsl.tune import evaluate_chunk, job_from_problem
    from neurodsl.tune.evaluate import run_loop_terms

    also = (
        "    - {name: flat, variables: {d: 2.3}, seeds: [5], duration: 3 s,\n"
        "       fitness: {distance: {weight: 2}, gates: {speed: {target: 0.7 m/s, max: 0.9 m/s}}}}"
    )
    p = load_tune_text(ALSO.format(also=also), "t.yaml", base=ROOT)
    o = evaluate_chunk(job_from_problem(p), p.x0[None])[0]
    assert o.error is None
    last = o.terms[-1]
    assert last["variables"] == {"d": 2.3} and last["t_end_s"] == pytest.approx(3.0, abs=0.011)
    assert "gate_speed" in last and "locomotion_time" not in last
    lp = ClosedLoop(ROOT / "networks" / "habu2019_cat.yaml", task="flat")
    lp.set_variables({**p.as_variables(p.x0), "d": 2.3})
    lp.reset(seed=5)
    ex = p.spec.evaluation.also[0]
    alone = run_loop_terms(lp, p.spec.task.model_copy(update={"duration": 3.0}), ex.fitness)
    assert alone["distance_m"] == last["distance_m"] and alone["gate_speed"] == last["gate_speed"]
    assert o.terms[0]["distance_m"] != last["distance_m"]  # the main runs keep the candidate's d


def test_also_overrides_are_checked():
    with pytest.raises(
        SpecError, match=r"evaluation.also\[0\].variables.dd: the network has no variable 'dd'.*'d'"
    ):
        load_tune_text(ALSO.format(also="    - {name: flat, variables: {dd: 2}}"), "t.yaml", base=ROOT)
    bad = "    - {name: flat, fitness: {gates: {range: {joints: [LH.kne], min: 10 deg}}}}"
    with pytest.raises(
        SpecError,
        match=r"evaluation.also\[0\].fitness.gates.range.joints\[0\]: the body has no joint "
        r"'LH.kne'.*'LH.knee'",
    ):
        load_tune_text(ALSO.format(also=bad), "t.yaml", base=ROOT)
    bad = "    - {name: flat, fitness: {gates: {speed: {target: 0.7, max: 0.5}}}}"
    with pytest.raises(
        SpecError, match=r"also\[0\].fitness.gates.speed.max: max \(0.5 m/s\) must not be below"
    ):
        load_tune_text(ALSO.format(also=bad), "t.yaml", base=ROOT)


def test_every_gate_of_the_spec_has_its_function():
    from neurodsl.tune.fitness import GATE_FUNCTIONS

    assert set(GATE_FUNCTIONS) == set(GatesSpec.model_fields)
