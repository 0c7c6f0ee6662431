"""The attack: every case of ``cases.py`` against the neurodsl installed (or ``--code DIR``).

    python scripts/attack --root /tmp/attack --out records/attack/summary.json

Each case is a command line with what it must do; ``runner.py`` says how a case is run and what
counts as a finding.  ``docs/design/reliability.md`` reports the counts (``records/attack/summary.json``).
"""

import argparse
import json
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))


PRELOAD = (
    "neurodsl.cli",
    "neurodsl.lang.resolve",
    "neurodsl.graph.build",
    "neurodsl.tune.problem",
    "neurodsl.experiments.spec",
    "neurodsl.compare.study_spec",
    "neurodsl.body.spec",
    "neurodsl.integrate.simulate",
    "neurodsl.compile.network",
    "scipy.integrate",
)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--root", type=Path, required=True, help="scratch folder of the attack")
    ap.add_argument("--out", type=Path, required=True, help="the summary to write (JSON)")
    ap.add_argument("--code", type=Path, help="a neurodsl source tree to attack instead of the installed one")
    ap.add_argument("--only", help="only cases whose id starts with this")
    ap.add_argument("--list", action="store_true", help="list the cases and stop")
    a = ap.parse_args()
    if a.code:
        sys.path.insert(0, str(a.code.resolve()))
        os.environ["PYTHONPATH"] = str(a.code.resolve()) + os.pathsep + os.environ.get("PYTHONPATH", "")
    os.environ.setdefault("MUJOCO_GL", "egl")
    os.environ["ATTACK_SECRET"] = "1"
    a.root.mkdir(parents=True, exist_ok=True)
    os.chdir(a.root)
    import importlib

    from cases import all_cases
    from fixtures import make_fixtures
    from runner import run_all

    for m in PRELOAD:  # imported once, before the forks
        importlib.import_module(m)

    f = make_fixtures(a.root)
    cases = all_cases(f, a.root)
    if a.list:
        for c in cases:
            print(c.id, c.category, c.expect, " ".join(c.argv))
        print(len(cases), "cases")
        return
    a.out.parent.mkdir(parents=True, exist_ok=True)
    s = run_all(cases, a.root, a.out, a.only)
    repo = Path(__file__).resolve().parents[2]  # the code attacked, relative to this checkout
    s["neurodsl"] = os.path.relpath(Path(sys.modules["neurodsl"].__file__).parent, repo)
    # paths under the scratch root written relative to it: the record names no machine's folders
    a.out.write_text(
        json.dumps(s, indent=1).replace(str(a.root.resolve()) + "/", "").replace(str(a.root.resolve()), ".")
    )
    print(json.dumps({"cases": s["cases"], "findings": s["findings"]}, indent=1))


main()
