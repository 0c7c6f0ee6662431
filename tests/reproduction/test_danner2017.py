"""Danner et al. (2017) standalone (networks/danner2017_quadruped.yaml): the network is the
published model file, and it does what the paper reports — as the brainstem drive alpha rises,
walk → trot → gallop → bound at frequencies of about 2 to 11 Hz, and the trot-gallop transition
shows hysteresis when alpha is swept up and then down.

The equations are checked against an independent transcription of CPGNetworkSimulator's
``Network::step`` applied to the model file (``../shared/reference/danner2017_model.txt``; skipped
where it is absent).  The default run sweeps at reduced resolution (24 values, 8 s each); the
paper's resolution (100 values, 20 s each) is ``-m slow``.  A sweep down from the bound needs a
perturbation (``--neural-noise``) where Danner's simulator has its noise current: the bound makes
left and right bit-identical, and a deterministic symmetric network never leaves that state.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
from conftest import ROOT

import neurodsl as nd
from neurodsl.analysis.rhythm import Threshold
from neurodsl.analysis.sweep import sweep_row
from neurodsl.integrate.sweep import run_sweep

SPEC = ROOT / "networks" / "danner2017_quadruped.yaml"
MODEL_FILE = Path(
    os.environ.get("NEURODSL_DANNER_MODEL", ROOT.parent / "shared" / "reference" / "danner2017_model.txt")
)
#: Danner's criterion of activity: output above 0.1
THRESHOLD = Threshold.parse("0.1")


@pytest.fixture(scope="module")
def net():
    return nd.load_network(SPEC)


@pytest.fixture(scope="module")
def cn(net):
    return nd.compile_network(net)


def test_structure(net):
    from neurodsl.graph.counts import counts

    c = counts(net)
    assert len(net.populations) == 56 and len(net.synapses) == 84
    assert sum(p.model == "danner_nap" for p in net.populations.values()) == 8
    assert [c[leg]["interneurons"] for leg in ("LH", "RH", "LF", "RF")] == [11, 11, 13, 13]  # In-fh, V0D-diag
    alpha = net.drives["alpha"]
    inhibited = sorted(t for t, _, _ in alpha.targets if alpha.type_of(t) == "inhibitory")
    assert inhibited == sorted(
        [f"{leg}.{p}" for leg in ("LH", "RH", "LF", "RF") for p in ("V0V", "V0D")]
        + ["LF.V0D-diag", "RF.V0D-diag"]
    )


# ------------------------------------------------------------------------------------------------
# the equations are the model file's


def _read_model_file(path: Path):
    """Neuron names, the NaP count, E and I weight matrices, drive slope/offset vectors (E, I),
    parameter vectors and the initial conditions, as CPGNetworkSimulator's Network reads them."""
    names, var, conn, drives, par, init, n_nap = {}, {}, [], [], {}, None, 0
    for line in path.read_text().splitlines():
        s = line.split()
        if not s or s[0].startswith("/"):
            continue
        key = s[0]
        if key == "neuron":
            names[int(s[1].rstrip(":"))] = s[2]
        elif key == "N_NaP":
            n_nap = int(s[1])
        elif key == "variable":
            var[s[1]] = float(s[2])
        elif key in ("connectionE", "connectionI"):
            conn.append((key[-1], s[1], s[3], var[s[5]] if s[5] in var else float(s[5])))
        elif key in ("driveE", "driveI"):
            drives.append((key[-1], s[7], float(s[1]) * 1e5, var[s[5]] if s[5] in var else float(s[5])))
        elif key == "initialConditions":
            init = np.array([float(x) for x in s[1:]])
        elif key not in ("N_Normal", "simDuration", "scalingFactor", "stepwise"):
            rng = tuple(int(x) for x in s[1][1:-1].split(":")) if s[1].startswith("[") else None
            par.setdefault(key, []).append((rng, float(s[2] if rng else s[1])))
    order = [names[i] for i in range(len(names))]
    idx = {n: i for i, n in enumerate(order)}
    N = len(order)
    W = {"E": np.zeros((N, N)), "I": np.zeros((N, N))}
    for kind, a, b, w in conn:
        W[kind][idx[b], idx[a]] += w
    D = {k: np.zeros((2, N)) for k in "EI"}
    for kind, tgt, slope, offset in drives:
        D[kind][:, idx[tgt]] += (slope, offset)
    P = {}
    for k, entries in par.items():
        v = np.zeros(N)
        for rng, val in entries:
            if rng is None:
                v[:] = val
            else:
                v[rng[0] : rng[1] + 1] = val
        P[k] = v
    return order, n_nap, W, D, P, init


def _reference_rhs(model, x, alpha):
    """dx/dt of Network::step (no noise, no feedback), in ms."""
    order, n, W, D, P, _ = model
    N = len(order)
    V, h = x[:N], x[N:]
    f = np.minimum(1.0, np.maximum(0.0, V - P["Vmin"]) / (P["Vmax"] - P["Vmin"]))
    gE = W["E"] @ f + alpha * D["E"][0] + D["E"][1]
    gI = W["I"] @ f + alpha * D["I"][0] + D["I"][1]
    dV = (-P["gLeak"] * (V - P["Eleak"]) - gE * (V - P["ESynE"]) - gI * (V - P["ESynI"])) / P["Cmem"]
    Vn = V[:n]
    m = 1 / (1 + np.exp((Vn - P["mV12"][:n]) / P["mk"][:n]))
    h_inf = 1 / (1 + np.exp((Vn - P["hV12"][:n]) / P["hk"][:n]))
    tau = P["hTau0"][:n] + (P["htau"][:n] - P["hTau0"][:n]) / np.cosh(
        (Vn - P["hTauV12"][:n]) / P["hTauK"][:n]
    )
    dV[:n] -= P["gBarNaP"][:n] * h * m * (Vn - P["ENa"][:n]) / P["Cmem"][:n]
    return np.concatenate([dV, (h_inf - h) / tau])


@pytest.mark.skipif(not MODEL_FILE.exists(), reason=f"the model file is not here ({MODEL_FILE})")
def test_equations_and_initial_state_are_the_model_files(net, cn):
    import sys

    sys.path.insert(0, str(ROOT / "scripts"))
    from danner2017_state import network_name

    model = _read_model_file(MODEL_FILE)
    order, n_nap = model[0], model[1]
    table = net.metadata["danner_names"]
    ours = [cn.state_names.index(f"{network_name(d, table)}.V") for d in order]
    ours += [cn.state_names.index(f"{network_name(d, table)}.h") for d in order[:n_nap]]
    assert len(set(ours)) == cn.n_state == len(order) + n_nap
    np.testing.assert_array_equal(cn.initial_state()[0][ours], model[5])
    rng = np.random.default_rng(0)
    try:
        for alpha in (0.0, 0.37, 1.05):
            cn.set_variables({"alpha": alpha})
            for _ in range(4):
                x = np.concatenate([rng.uniform(-75, 5, len(order)), rng.uniform(0, 1, n_nap)])
                y = np.empty(cn.n_state)
                y[ours] = x
                np.testing.assert_allclose(
                    cn.rhs(0.0, y)[ours], _reference_rhs(model, x, alpha), rtol=1e-12, atol=1e-12
                )
    finally:
        cn.set_variables({})


# ------------------------------------------------------------------------------------------------
# gaits, frequencies and the hysteresis


def _sweep(cn, values, duration_ms, transient_ms, carry="both", neural_noise=0.01):
    pts = run_sweep(cn, "alpha", list(values), duration_ms, carry=carry, neural_noise=neural_noise, seed=0)
    try:
        return [
            sweep_row(
                p.result.t,
                p.result.outputs,
                p.result.names,
                "alpha",
                p.value,
                p.direction,
                transient_ms=transient_ms,
                threshold=THRESHOLD,
            )
            for p in pts
        ]
    finally:
        cn.set_variables({})


def _walk(g: str) -> str:
    return "walk" if g.endswith("walk") else g


def _sequence(rows):
    """The gaits in the order met, each once per stretch; values without a gait left out (they are
    counted by the caller)."""
    seq = []
    for r in rows:
        if r["gait"] != "none" and (not seq or seq[-1] != _walk(r["gait"])):
            seq.append(_walk(r["gait"]))
    return seq


def _transitions(rows):
    """(alpha where gallop first follows trot going up, alpha of the last gallop before trot going down)."""
    up = [r for r in rows if r["direction"] == "up"]
    down = [r for r in rows if r["direction"] == "down"]
    a_up = next(
        b["alpha"] for a, b in zip(up, up[1:]) if a["gait"] == "trot" and b["gait"] in ("gallop", "bound")
    )
    a_down = next(a["alpha"] for a, b in zip(down, down[1:]) if a["gait"] == "gallop" and b["gait"] == "trot")
    return a_up, a_down


def _check_published_facts(rows, step, without_gait=0):
    up = [r for r in rows if r["direction"] == "up"]
    down = [r for r in rows if r["direction"] == "down"]
    none = [(r["direction"], round(r["alpha"], 3)) for r in rows if r["gait"] == "none"]
    assert len(none) <= without_gait, none
    assert _sequence(up) == ["walk", "trot", "gallop", "bound"], [(r["alpha"], r["gait"]) for r in up]
    assert _sequence(down) == ["bound", "gallop", "trot", "walk"], [(r["alpha"], r["gait"]) for r in down]
    freq = [r["frequency_hz"] for r in up]
    assert 1.5 < freq[0] < 2.5 and 10.0 < freq[-1] < 12.0, freq  # "about 2 to 11 Hz"
    assert np.all(np.diff(freq) > 0), freq  # the drive sets the tempo
    assert all(r["gait"].endswith("walk") for r in up if r["frequency_hz"] < 3.0)
    a_up, a_down = _transitions(rows)
    assert a_up > a_down + step / 2, (
        a_up,
        a_down,
    )  # trot -> gallop later going up than gallop -> trot going down
    band = [
        r["alpha"]
        for r in up
        if r["gait"] == "trot" and next(d for d in down if d["alpha"] == r["alpha"])["gait"] == "gallop"
    ]
    assert band, "no alpha is trot going up and gallop going down"
    return a_up, a_down, band


@pytest.fixture(scope="module")
def coarse(cn):
    """Up then down over 0.02..1.05 in 24 values (a step 4.3 times the paper's), 8 s each (4 s
    transient).  (At 12 values the first step down from the bound, 0.094, lands the network in a
    small-amplitude oscillation with the hind RG-F always above 0.1: no gait; docs/results/danner.md.)"""
    return _sweep(cn, np.linspace(0.02, 1.05, 24), 8000.0, 4000.0)


def test_gaits_frequencies_and_hysteresis_at_reduced_resolution(coarse):
    _check_published_facts(coarse, (1.05 - 0.02) / 23)


def test_each_limb_pair_alternates_in_trot(coarse):
    trot = [r for r in coarse if r["gait"] == "trot"]
    assert len(trot) >= 5
    for r in trot:
        lags = r["hildebrand_lags"]
        assert (
            abs(lags["RH"] - 0.5) < 0.05 and min(lags["RF"], 1 - lags["RF"]) < 0.12
        )  # diagonal limbs together


def test_the_bound_is_left_only_with_a_perturbation(cn):
    """From the bound at alpha 1.05 down to 0.6, where the model trots: left and right stay
    bit-identical without a perturbation (Danner's simulator breaks the symmetry with its noise)."""
    for noise, gait in ((0.0, "bound"), (0.01, "trot")):
        pts = run_sweep(cn, "alpha", [0.6, 1.05], 10000.0, carry="down", neural_noise=noise, seed=0)
        cn.set_variables({})
        last = pts[-1].result
        r = sweep_row(
            last.t, last.outputs, last.names, "alpha", 0.6, "down", transient_ms=5000.0, threshold=THRESHOLD
        )
        left = [i for i, n in enumerate(last.names) if n[0] == "L"]
        right = [last.names.index("R" + last.names[i][1:]) for i in left]
        assert r["gait"] == gait
        assert (np.array_equal(last.outputs[:, left], last.outputs[:, right])) == (noise == 0.0)


@pytest.mark.slow
def test_gaits_frequencies_and_hysteresis_at_the_papers_resolution(cn):
    """100 values up and down, 20 s each (10 s discarded), as Danner's bifurcation diagrams."""
    rows = _sweep(cn, np.linspace(0.02, 1.05, 100), 20000.0, 10000.0)
    # one value may have no gait: at the end of the way down (alpha 0.02) the right forelimb steps
    # twice per cycle of the others (docs/results/danner.md)
    a_up, a_down, band = _check_published_facts(rows, (1.05 - 0.02) / 99, without_gait=1)
    assert a_up - a_down > 3 * (1.05 - 0.02) / 99  # a band of several steps, not one value's noise


def test_the_pages_table_is_the_sweeps_record():
    """docs/results/danner.md's table is generated from the committed record of its sweep."""
    import json
    import sys

    sys.path.insert(0, str(ROOT / "scripts"))
    from danner_figures import TABLE_END, TABLE_START, table

    record = json.loads((ROOT / "docs" / "img" / "danner" / "sweep.json").read_text())
    page = (ROOT / "docs" / "results" / "danner.md").read_text()
    shown = page[page.index(TABLE_START) + len(TABLE_START) : page.index(TABLE_END)].strip()
    assert shown == table(record)
    _check_published_facts(
        record["rows"], (1.05 - 0.02) / 99, without_gait=1
    )  # the page's claims hold for it
    assert (
        record["carry_state"] == "both"
        and record["threshold"] == "output > 0.1"
        and record["duration_s"] == 20
    )
    from neurodsl.analysis.sweep import gait_transitions

    assert record["transitions"] == gait_transitions(record["rows"], "alpha")
