"""NeuroML2/LEMS: every shipped network exported (what is left out listed), imported back to a spec
whose resolved values are bit for bit the original's and whose run is identical, the network
documents valid against the NeuroML2 schema (when libNeuroML is installed), and the commands."""

import dataclasses
import math
import subprocess
import sys

import numpy as np
import pytest
from conftest import ROOT
from ruamel.yaml import YAML

from neurodsl.core.errors import SpecError
from neurodsl.integrate.simulate import simulate
from neurodsl.interchange.neuroml.export import export_network
from neurodsl.interchange.neuroml.importer import import_document
from neurodsl.interchange.neuroml.lemsexpr import LemsWriter, parse_lems
from neurodsl.lang import load_network
from neurodsl.lang.numeric import evaluate

NETWORKS = ROOT / "networks"
#: the shipped networks without a body binding, and the open-loop part of a cat network
STANDALONE = [
    "markin2010_single_joint",
    "markin_four_leg",
    "danner2017_quadruped",
    "danner2017_quadruped_noisy",
    "markin2010_limb",
    "habu2019_cat",
]


def _export_import(name, tmp_path):
    net = load_network(NETWORKS / f"{name}.yaml")
    exp = export_network(net)
    exp.write(tmp_path)
    spec = import_document(tmp_path / exp.simulation)
    y = YAML()
    with (tmp_path / "back.yaml").open("w") as f:
        y.dump(spec, f)
    return net, exp, load_network(tmp_path / "back.yaml")


def _bits(x):
    return float(x).hex()


def _values(net):
    env = net.variable_values()
    ev = lambda e: _bits(evaluate(e, env))  # noqa: E731
    pops = {}
    for n, p in net.populations.items():
        m = net.models[p.model]
        params = {
            **{k: _bits(v) for k, v in m.param_defaults.items()},
            **{k: ev(v.expr) for k, v in p.params.items()},
        }
        init = {
            **{k: _bits(v) for k, v in m.state_init.items()},
            **{k: ev(v.expr) for k, v in p.init.items()},
        }
        pops[n] = (p.model, params, init, p.role, p.phase)
    syn = [(s.source, s.target, s.type, ev(s.weight)) for s in net.synapses]
    drives = {
        n: (
            ev(d.signal.value),
            d.signal.ramp and (d.signal.ramp[0], d.signal.ramp[1], ev(d.signal.ramp[2])),
            [(t, ev(v)) for t, v in d.signal.steps],
            [(t, ev(g), d.type_of(t)) for t, g, _ in d.targets],
        )
        for n, d in net.drives.items()
    }
    return pops, syn, drives


def _equations(m):
    return (
        m.state,
        m.params,
        m.inputs,
        m.input_kinds,
        m.input_dims,
        m.state_dims,
        m.param_dims,
        m.derived,
        m.rhs,
        m.output,
    )


@pytest.mark.parametrize("name", STANDALONE)
def test_round_trip_is_bit_for_bit(name, tmp_path):
    net, exp, back = _export_import(name, tmp_path)
    assert _values(back) == _values(net)
    for p in net.populations.values():
        assert _equations(back.models[p.model]) == _equations(net.models[p.model])
    parts = {o.part for o in exp.omitted}
    assert ("feedback" in parts) == bool(net.feedback) and ("noise" in parts) == bool(net.noise)


@pytest.mark.parametrize("name", ["markin2010_single_joint", "danner2017_quadruped", "habu2019_cat"])
def test_round_trip_simulates_identically(name, tmp_path):
    net, _, back = _export_import(name, tmp_path)
    a = simulate(dataclasses.replace(net, noise={}), duration=500, dt=1, method="rk4", substeps=2)
    b = simulate(back, duration=500, dt=1, method="rk4", substeps=2)
    assert np.array_equal(a.outputs, b.outputs)


def test_left_out_parts_are_listed(tmp_path):
    exp = export_network(load_network(NETWORKS / "habu2019_cat.yaml"))
    parts = {o.part for o in exp.omitted}
    assert parts == {"feedback", "motor", "body"}
    assert all("reads 0 in a standalone run" in o.reason for o in exp.omitted if o.part == "feedback")
    noisy = export_network(load_network(NETWORKS / "danner2017_quadruped_noisy.yaml"))
    assert sum(o.part == "noise" for o in noisy.omitted) == 56


def test_expressions_both_ways():
    w = LemsWriter({"x": None})
    for text, lems in (("-(x + 1) ** 2", "(-((x + 1.0) ^ 2.0))"), ("exp(-x / 3)", "exp(((-x) / 3.0))")):
        from neurodsl.lang import parse_expr

        assert w.text(parse_expr(text)) == lems
        assert parse_lems(lems) is not None
    for bad in ("eval(x)", "x.y", "__import__(os)", "x[0]"):
        with pytest.raises(ValueError):
            parse_lems(bad)


def test_import_refuses_entities_and_foreign_files(tmp_path):
    bomb = tmp_path / "LEMS_bomb.xml"
    bomb.write_text('<?xml version="1.0"?><!DOCTYPE lolz [<!ENTITY lol "lol">]><Lems>&lol;</Lems>')
    with pytest.raises(SpecError, match="entities"):
        import_document(bomb)
    far = tmp_path / "LEMS_far.xml"
    far.write_text('<Lems><Include file="../../etc/x.xml"/></Lems>')
    with pytest.raises(SpecError, match="beside the document"):
        import_document(far)


def test_network_documents_validate_against_the_schema(tmp_path):
    utils = pytest.importorskip("neuroml.utils")
    for name in [*STANDALONE, "rybak2006_cat", "markin2016_cat", "habu2019_danner_cat"]:
        exp = export_network(load_network(NETWORKS / f"{name}.yaml"))
        d = tmp_path / name
        exp.write(d)
        utils.validate_neuroml2(str(d / f"{exp.name}.net.nml"))


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "neurodsl", *map(str, args)], capture_output=True, text=True)


def test_export_and_import_commands(tmp_path):
    r = _cli(
        "export",
        NETWORKS / "markin2010_single_joint.yaml",
        "--to",
        "neuroml",
        "-o",
        tmp_path / "x",
        "--duration",
        "2 s",
        "--dt",
        "0.05 ms",
    )
    assert r.returncode == 0, r.stderr
    assert "left out (4)" in r.stderr and "feedback Ia-F" in r.stderr
    sim = (tmp_path / "x" / "LEMS_markin2010_single_joint.xml").read_text()
    assert 'length="2000.0ms"' in sim and 'step="0.05ms"' in sim
    r = _cli("import", tmp_path / "x" / "LEMS_markin2010_single_joint.xml", "-o", tmp_path / "back.yaml")
    assert r.returncode == 0, r.stderr
    assert load_network(tmp_path / "back.yaml").simulation.method == "euler"
    r = _cli("export", NETWORKS / "markin2010_single_joint.yaml", "--to", "sbml", "-o", tmp_path / "y")
    assert r.returncode == 2 and "unknown format 'sbml'" in r.stderr and "Traceback" not in r.stderr
    (tmp_path / "bad.xml").write_text("<Lems><network")
    r = _cli("import", tmp_path / "bad.xml", "-o", tmp_path / "z.yaml")
    assert r.returncode == 2 and "bad.xml" in r.stderr and "Traceback" not in r.stderr


def test_no_nan_in_export_values(tmp_path):
    exp = export_network(load_network(NETWORKS / "markin_four_leg.yaml"))
    assert all(math.isfinite(v) for v in exp.record["variables"].values())


def test_pylems_on_one_state_matches_neurodsl_euler_to_round_off():
    """The exported single joint in pyLEMS, every input computed from one state (the synchronous
    schedule), is neurodsl's forward Euler at the same step to round-off; in pyLEMS's own
    depth-first order it differs by the lag of its update order (docs/reference/neuroml.md)."""
    pytest.importorskip("lems")
    pytest.importorskip("pyneuroml")
    from neurodsl.interchange.neuroml.compare import compare_with_pylems

    spec = ROOT / "networks" / "markin2010_single_joint.yaml"
    sync = compare_with_pylems(spec, 300.0, 0.1, schedule="synchronous")
    own = compare_with_pylems(spec, 300.0, 0.1, schedule="pylems")
    assert sync["rms_max_mV"] < 1e-9
    assert own["rms_max_mV"] > 1e3 * sync["rms_max_mV"]
