"""Resolving specs: circuits and instances, ${} templates, includes, variables, extends, user models."""

from __future__ import annotations

import math
import textwrap
from pathlib import Path

import numpy as np
import pytest

from neurodsl.core.errors import SpecError
from neurodsl.core.units import CAPACITANCE, TIME, VOLTAGE
from neurodsl.graph.build import build_graph
from neurodsl.lang.expr import evaluate, free_symbols
from neurodsl.lang.loader import library_models
from neurodsl.lang.resolve import load_network

ROOT = Path(__file__).parents[2]


def write(tmp_path: Path, name: str, text: str) -> Path:
    p = tmp_path / name
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text(textwrap.dedent(text))
    return p


def value(net, expr, **overrides):
    return float(evaluate(expr, net.variable_values(overrides)))


# ------------------------------------------------------------------------------------------------
# circuits and instances

LEGS = """\
neurodsl: 1
variables:
  w_inh: 2.2
  g_nap: 3.5
circuits:
  leg:
    parameters:
      w: 1.0          # default, overridden per instance
      gain: 0.08
      side: X         # a text parameter, used in ${...} templates only
    populations:
      RG-F: {model: markin_rg, parameters: {g_NaP: g_nap}}
      RG-E: {model: markin_rg}
      In-F: {model: markin_interneuron}
    synapses:
      - RG-F -> In-F: 0.41
      - In-F -| RG-E: w
      - RG-E -> Mn: 0.5            # a top-level population: not prefixed
    drives:
      d:                            # no signal: adds targets to the top-level drive 'd'
        targets: {RG-F: gain, RG-E: gain}
      local:                        # with a signal: a drive of its own, prefixed
        signal: 0.2
        targets: {In-F: 1.0}
    feedback:
      Ia:
        inputs: {x: {sensor: "${side}.flexor.Ia"}}
        targets: {RG-F: 0.06}
instances:
  LF: {circuit: leg, parameters: {w: w_inh, side: LF}}
  RF: {circuit: leg, prefix: "R_", parameters: {w: "2 * w_inh", gain: 0.1, side: RF}}
populations:
  Mn: {model: markin_mn}
synapses:
  - LF.RG-F -| R_RG-F: 0.3          # between instances
drives:
  d: {signal: 1.4, targets: {Mn: 0.0}}
"""


@pytest.fixture
def legs(tmp_path):
    return load_network(write(tmp_path, "legs.yaml", LEGS))


def test_instances_prefix_population_names(legs):
    assert set(legs.populations) == {"Mn", "LF.RG-F", "LF.RG-E", "LF.In-F", "R_RG-F", "R_RG-E", "R_In-F"}
    assert legs.instances == {"LF": "leg", "RF": "leg"}
    assert legs.populations["LF.RG-F"].instance == "LF"
    assert legs.populations["R_In-F"].instance == "RF"
    assert legs.populations["Mn"].instance is None


def test_instance_synapses_resolve_local_and_global_names(legs):
    pairs = {(s.source, s.target, s.type) for s in legs.synapses}
    assert ("LF.RG-F", "LF.In-F", "excitatory") in pairs
    assert ("R_In-F", "R_RG-E", "inhibitory") in pairs
    assert ("LF.RG-E", "Mn", "excitatory") in pairs and ("R_RG-E", "Mn", "excitatory") in pairs
    assert ("LF.RG-F", "R_RG-F", "inhibitory") in pairs
    assert len(legs.synapses) == 2 * 3 + 1


def test_circuit_parameters_are_substituted_and_follow_variables(legs):
    w = {(s.source, s.target): s.weight for s in legs.synapses}
    assert value(legs, w[("LF.In-F", "LF.RG-E")]) == pytest.approx(2.2)
    assert value(legs, w[("R_In-F", "R_RG-E")]) == pytest.approx(4.4)
    # bound to a named variable: changing the variable changes the weight, without reloading
    assert value(legs, w[("LF.In-F", "LF.RG-E")], w_inh=3.0) == pytest.approx(3.0)
    assert value(legs, w[("R_In-F", "R_RG-E")], w_inh=3.0) == pytest.approx(6.0)
    assert free_symbols(w[("R_In-F", "R_RG-E")]) == {"w_inh"}
    # population parameters may be variables too
    assert value(legs, legs.populations["R_RG-F"].params["g_NaP"].expr, g_nap=2.0) == pytest.approx(2.0)


def test_circuit_drives_add_targets_or_are_prefixed(legs):
    d = legs.drives["d"]
    gains = {t: value(legs, g) for t, g, _ in d.targets}
    assert gains == {"Mn": 0.0, "LF.RG-F": 0.08, "LF.RG-E": 0.08, "R_RG-F": 0.1, "R_RG-E": 0.1}
    assert set(legs.drives) == {"d", "LF.local", "R_local"}
    assert [t for t, _, _ in legs.drives["R_local"].targets] == ["R_In-F"]


def test_templates_substitute_text_parameters(legs):
    sensors = {n: [i.sensor for i in f.inputs] for n, f in legs.feedback.items()}
    assert sensors == {"LF.Ia": ["LF.flexor.Ia"], "R_Ia": ["RF.flexor.Ia"]}
    assert legs.feedback["R_Ia"].targets[0][0] == "R_RG-F"


def test_templates_in_population_names_and_builtin_binds(tmp_path):
    net = load_network(
        write(
            tmp_path,
            "t.yaml",
            """\
        neurodsl: 1
        circuits:
          c:
            parameters: {kind: F}
            populations:
              RG-${kind}: {model: markin_rg}
            feedback:
              fb:
                inputs: {x: {sensor: "${instance}/${prefix}sensor"}}
        instances:
          one: {circuit: c, parameters: {kind: E}}
        """,
        )
    )
    assert set(net.populations) == {"one.RG-E"}
    assert net.feedback["one.fb"].inputs[0].sensor == "one/one.sensor"


def test_templated_references_inside_a_circuit_are_local(tmp_path):
    net = load_network(
        write(
            tmp_path,
            "t.yaml",
            """\
        neurodsl: 1
        circuits:
          c:
            parameters: {kind: F}
            populations:
              RG-${kind}: {model: markin_rg}
              In: {model: markin_interneuron}
            synapses:
              - In -| RG-${kind}: 1.0
        instances:
          one: {circuit: c, parameters: {kind: E}}
        """,
        )
    )
    assert [(s.source, s.target) for s in net.synapses] == [("one.In", "one.RG-E")]


def test_legs_build_a_graph(legs):
    G = build_graph(legs, warn=False)
    assert G.nodes["LF.RG-F"]["instance"] == "LF"
    assert G.number_of_edges() == 7 + 5 + 2 + 2


# ------------------------------------------------------------------------------------------------
# includes


def test_includes_are_relative_to_the_including_file(tmp_path):
    write(
        tmp_path,
        "lib/models.yaml",
        """\
        neurodsl: 1
        include: [more/vars.yaml]
        models:
          slow_rg:
            extends: markin_rg
            parameters: {tau_h_max: 900 ms}
        """,
    )
    write(
        tmp_path,
        "lib/more/vars.yaml",
        """\
        neurodsl: 1
        variables: {w: 0.5}
        populations:
          In: {model: markin_interneuron}
        """,
    )
    main = write(
        tmp_path,
        "net/main.yaml",
        """\
        neurodsl: 1
        include: [../lib/models.yaml]
        populations:
          A: {model: slow_rg}
        synapses:
          - A -> In: w
        """,
    )
    net = load_network(main)
    assert set(net.populations) == {"A", "In"}
    assert net.models["slow_rg"].param_defaults["tau_h_max"] == 900.0
    assert value(net, net.synapses[0].weight) == 0.5
    assert [Path(f).name for f in net.files] == ["main.yaml", "models.yaml", "vars.yaml"]
    # positions inside included files are kept: a problem there points there
    where = net.populations["In"].where
    assert Path(where.file).name == "vars.yaml" and where.path == ("populations", "In")


def test_the_same_file_included_twice_reports_duplicates(tmp_path):
    write(tmp_path, "p.yaml", "neurodsl: 1\npopulations:\n  A: {model: markin_rg}\n")
    main = write(tmp_path, "m.yaml", "neurodsl: 1\ninclude: [p.yaml, p.yaml]\n")
    with pytest.raises(SpecError) as ei:
        load_network(main)
    assert any("duplicate population 'A'" in d.message for d in ei.value.diagnostics)


# ------------------------------------------------------------------------------------------------
# variables


def test_variables_are_expressions_in_dependency_order(tmp_path):
    net = load_network(
        write(
            tmp_path,
            "v.yaml",
            """\
        neurodsl: 1
        variables:
          c: {value: "b / 2 + max(a, 1)", min: 0, max: 10, description: derived}
          b: a * 3 + 1
          a: 2
          e: "exp(0) * 2"
        populations:
          A: {model: markin_rg, parameters: {g_NaP: c, C: 0.02 nF}, init: {V: "-50 - a"}}
        """,
        )
    )
    env = net.variable_values()
    assert env == {"a": 2.0, "b": 7.0, "c": 5.5, "e": 2.0}
    assert net.variable_values({"a": 0.0}) == {"a": 0.0, "b": 1.0, "c": 1.5, "e": 2.0}
    assert net.variables["c"].min == 0 and net.variables["c"].max == 10
    p = net.populations["A"]
    assert p.params["C"].dim == CAPACITANCE and value(net, p.params["C"].expr) == pytest.approx(20.0)
    assert value(net, p.params["g_NaP"].expr, a=4.0) == pytest.approx(13 / 2 + 4)
    assert value(net, p.init["V"].expr) == -52.0
    with pytest.raises(SpecError) as ei:  # not a KeyError: the CLI reports it as it is
        net.variable_values({"bb": 1.0})
    assert "did you mean 'b'" in str(ei.value)


def test_quantities_in_signals_and_delays_are_converted(tmp_path):
    net = load_network(
        write(
            tmp_path,
            "s.yaml",
            """\
        neurodsl: 1
        variables: {d1: 1.2}
        populations:
          A: {model: markin_rg}
        drives:
          ramp:
            signal: {value: 0.5, ramp: {start: 1 s, end: 3000 ms, to: d1}}
            targets: {A: 0.1}
          steps:
            signal: {value: 0, steps: [{at: 0.5 s, value: 1}, {at: 2 s, value: "2 * d1"}]}
            targets: {A: 0.1}
        feedback:
          fb:
            inputs: {x: 0.2, y: {constant: 0.3}}
            transform: k * x + y
            parameters: {k: 2}
            delay: 0.03 s
            targets: {A: 1.0}
        monitors:
          - {populations: [A], variables: [V], every: 0.002 s}
        simulation: {duration: 3 s, dt: 0.5 ms}
        """,
        )
    )
    r = net.drives["ramp"].signal
    assert r.ramp[0] == 1000.0 and r.ramp[1] == 3000.0 and value(net, r.ramp[2]) == 1.2
    s = net.drives["steps"].signal
    assert [t for t, _ in s.steps] == [500.0, 2000.0] and value(net, s.steps[1][1]) == pytest.approx(2.4)
    f = net.feedback["fb"]
    assert f.delay_ms == pytest.approx(30.0)
    assert [i.kind for i in f.inputs] == ["constant", "constant"]
    env = {"x": 0.2, "y": 0.3, "k": 2.0}
    assert float(evaluate(f.transform, env)) == pytest.approx(0.7)
    assert net.monitors[0].every_ms == pytest.approx(2.0)
    assert net.simulation.duration == "3 s"


# ------------------------------------------------------------------------------------------------
# models: the library, extends, user models


def test_library_contains_the_documented_models():
    lib = library_models()
    for name in (
        "markin_nap_k",
        "markin_rg",
        "markin_pf",
        "markin_mn",
        "markin_interneuron",
        "danner_nap",
        "danner_interneuron",
    ):
        assert name in lib and lib[name]


def test_extends_shares_equations_and_overrides_defaults(tmp_path):
    net = load_network(
        write(
            tmp_path,
            "e.yaml",
            """\
        neurodsl: 1
        models:
          my_rg:
            extends: markin_rg
            parameters: {g_NaP: 2.8 nS, tau_h_max: 0.8 s}
          my_rg_slower_h:
            extends: my_rg
            equations:
              - dh/dt = 0.5 * (h_inf - h) / tau_h
        populations:
          A: {model: my_rg}
        """,
        )
    )
    m = net.models
    assert m["my_rg"].param_defaults["g_NaP"] == 2.8
    assert m["my_rg"].param_defaults["tau_h_max"] == 800.0
    assert m["my_rg"].param_defaults["g_K"] == m["markin_nap_k"].param_defaults["g_K"]
    # same equations as the library neuron: one kernel group
    assert (
        m["my_rg"].signature
        == m["markin_rg"].signature
        == m["markin_pf"].signature
        == m["markin_mn"].signature
    )
    assert m["markin_interneuron"].signature != m["markin_rg"].signature
    # replacing one equation (by its state) keeps the other
    assert m["my_rg_slower_h"].signature != m["my_rg"].signature
    assert m["my_rg_slower_h"].rhs["V"] == m["my_rg"].rhs["V"]
    assert m["my_rg_slower_h"].param_defaults["g_NaP"] == 2.8
    assert m["my_rg"].state_dims == {"V": VOLTAGE, "h": m["my_rg"].state_dims["h"]}
    assert m["my_rg"].param_dims["tau_h_max"] == TIME


def test_extends_cycle_is_an_error(tmp_path):
    with pytest.raises(SpecError) as ei:
        load_network(
            write(
                tmp_path,
                "c.yaml",
                """\
            neurodsl: 1
            models:
              a: {extends: b}
              b: {extends: a}
            """,
            )
        )
    assert any("cycle" in d.message and d.path[-1] == "extends" for d in ei.value.diagnostics)


def test_user_model_in_its_own_file_matches_the_analytic_solution(tmp_path):
    """A model written only in YAML (no Python), included, compiled and integrated."""
    from neurodsl.compile.network import compile_network

    write(
        tmp_path,
        "models/leak.yaml",
        """\
        neurodsl: 1
        models:
          leak:
            description: passive membrane, tau = C / g_L
            state: {V: {init: -40 mV}}
            parameters: {C: 20 pF, g_L: 2 nS, E_L: -70 mV}
            equations:
              - dV/dt = -g_L * (V - E_L) / C
            output: clip((V - E_L) / (30 - 0 * V), 0, 1)
        """,
    )
    main = write(
        tmp_path,
        "net.yaml",
        """\
        neurodsl: 1
        include: [models/leak.yaml]
        populations:
          A: {model: leak}
          B: {model: leak, parameters: {C: 40 pF}, init: {V: -10 mV}}
        """,
    )
    net = load_network(main)
    cn = compile_network(net)
    Y = cn.initial_state()
    work = cn.make_work()
    status = np.full(cn.batch, -1, dtype=np.int64)
    ext = cn.zero_external()
    t, h = 0.0, 0.1
    for _ in range(100):  # 100 ms in 10 substeps of 0.1 ms each macro step
        cn.advance(Y, t, h, 10, "rk4", ext, work, status)
        t += h * 10
    for pop, v0, tau in (("A", -40.0, 10.0), ("B", -10.0, 20.0)):
        want = -70.0 + (v0 + 70.0) * math.exp(-t / tau)
        assert Y[0, cn.state_index(pop, "V")] == pytest.approx(want, abs=1e-6)


def test_example_user_model_adapts():
    """examples/user_model.yaml: the user-defined adapting neurons fade under a constant step."""
    from neurodsl.integrate.simulate import simulate

    res = simulate(ROOT / "examples" / "user_model.yaml", duration="1.5 s")
    t = res.t

    def at(pop, ms):
        return float(res.output(pop)[np.searchsorted(t, ms)])

    for pop in ("slow", "fast"):
        assert at(pop, 150) < 0.05  # before the step
        peak = float(res.output(pop)[(t > 200) & (t < 400)].max())
        assert peak > 0.2  # the step excites it
        assert at(pop, 1400) < 0.6 * peak  # and adaptation brings it down

    # faster adaptation: the fast neuron has faded further by 300 ms (relative to its peak)
    def frac(pop):
        return at(pop, 320) / float(res.output(pop)[(t > 200) & (t < 400)].max())

    assert frac("fast") < frac("slow")
    assert float(res.output("relay")[(t > 200) & (t < 400)].max()) > 0.3  # driven by 'slow'


def test_yaml_anchors_and_merge_keys(tmp_path):
    """Plain YAML reuse works and positions still point into the file."""
    net = load_network(
        write(
            tmp_path,
            "a.yaml",
            """\
        neurodsl: 1
        populations:
          RG-F: &rg {model: markin_rg, parameters: {g_NaP: 3.0 nS}, init: {V: -50 mV}}
          RG-E:
            <<: *rg
            init: {V: -60 mV}
        """,
        )
    )
    f, e = net.populations["RG-F"], net.populations["RG-E"]
    assert e.model == "markin_rg"
    assert value(net, e.params["g_NaP"].expr) == 3.0
    assert value(net, f.init["V"].expr) == -50.0 and value(net, e.init["V"].expr) == -60.0
    assert net.sources[str(tmp_path / "a.yaml")].locate(("populations", "RG-E", "init", "V"))[0] == 6


def test_a_file_may_redefine_a_builtin_model(tmp_path):
    net = load_network(
        write(
            tmp_path,
            "o.yaml",
            """\
        neurodsl: 1
        models:
          markin_interneuron:
            state: {V: {init: -60 mV}}
            parameters: {C: 20 pF, g_L: 1.6 nS, E_L: -55 mV}
            inputs: {g_e: excitatory}
            equations: ["dV/dt = -g_L * (V - E_L) / C"]
            output: heaviside(V + 50)
        populations:
          I: {model: markin_interneuron}
        """,
        )
    )
    m = net.models["markin_interneuron"]
    assert m.param_defaults == {"C": 20.0, "g_L": 1.6, "E_L": -55.0}
    assert m.inputs == ["g_e"]
    # ... but only once: a second definition in the same network is a duplicate
    with pytest.raises(SpecError) as ei:
        load_network(
            write(
                tmp_path,
                "o2.yaml",
                """\
            neurodsl: 1
            include: [o.yaml]
            models:
              markin_interneuron: {extends: markin_nap_k}
            """,
            )
        )
    assert any("duplicate model 'markin_interneuron'" in d.message for d in ei.value.diagnostics)


def test_loading_one_network_does_not_change_another(tmp_path):
    first = write(tmp_path, "n1.yaml", "neurodsl: 1\nvariables: {cap: 30 ms}\n")
    second = write(
        tmp_path,
        "n2.yaml",
        """\
        neurodsl: 1
        variables: {cap: 30, c2: cap}
        populations:
          A: {model: markin_rg, parameters: {C: c2}}
        """,
    )
    load_network(second)  # fine on its own
    load_network(first)
    net = load_network(second)  # ... and must stay fine after another network was loaded
    assert value(net, net.populations["A"].params["C"].expr) == 30.0


# two specs whose variables 'cap' and 'c2' have different units: capacitances in one, times in the
# other.  With the units of variables in module state (as before the Scope), the inner load of the
# first test replaced the outer one's, and 'C: c2' was reported as a time.
CAP_PF = """\
    neurodsl: 1
    variables: {cap: 20 pF, c2: "2 * cap"}
    populations:
      A: {model: markin_rg, parameters: {C: c2}}
    """
CAP_MS = """\
    neurodsl: 1
    variables: {cap: 20 ms, c2: "2 * cap"}
    populations:
      B: {model: markin_rg, parameters: {tau_h_max: c2}}
    """


def test_a_load_inside_a_load_keeps_each_networks_units(tmp_path, monkeypatch):
    from neurodsl.lang import resolve

    pf, ms = write(tmp_path, "pf.yaml", CAP_PF), write(tmp_path, "ms.yaml", CAP_MS)
    inner = {}
    add_top_level = resolve.Resolver.add_top_level

    def nested(self):
        # the first network's variables are parsed: load the other one before its items are
        if not inner:
            inner["started"] = True
            inner["net"] = load_network(ms)
        add_top_level(self)

    monkeypatch.setattr(resolve.Resolver, "add_top_level", nested)
    net = load_network(pf)  # C: c2 is still a capacitance, not the other network's time
    assert (
        net.variables["c2"].dim == CAPACITANCE and value(net, net.populations["A"].params["C"].expr) == 40.0
    )
    assert inner["net"].variables["c2"].dim == TIME


def test_loads_in_two_threads_keep_each_networks_units(tmp_path):
    from concurrent.futures import ThreadPoolExecutor
    from threading import Barrier

    specs = {CAPACITANCE: write(tmp_path, "pf.yaml", CAP_PF), TIME: write(tmp_path, "ms.yaml", CAP_MS)}
    start = Barrier(2)

    def load_many(dim):
        start.wait()
        return [load_network(specs[dim]).variables["cap"].dim == dim for _ in range(20)]

    with ThreadPoolExecutor(2) as pool:
        results = list(pool.map(load_many, specs))
    assert all(all(r) for r in results)


def test_body_bindings_are_named_tuples(tmp_path):
    from neurodsl.lang.network import MUSCLE_MODEL, BodyBinding

    p = write(
        tmp_path,
        "b.yaml",
        """\
        neurodsl: 1
        variables: {k: 0.3}
        body:
          muscle_model: {k1: k}
          muscles: {"*.IP": {F_max: "2 * k"}}
        """,
    )
    net = load_network(p)
    model, ip = net.body_params
    assert isinstance(model, BodyBinding) and model.is_model_constant and model.pattern == MUSCLE_MODEL
    pattern, param, expr, where = ip  # readers unpack them as 4-tuples
    assert (pattern, param, str(expr)) == ("*.IP", "F_max", "2.0 * k") and not ip.is_model_constant
    assert where.path == ("body", "muscles", "*.IP", "F_max")
