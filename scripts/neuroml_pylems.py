"""The NeuroML second-simulator check: export, run in pyLEMS, compare (docs/reference/neuroml.md).

    python scripts/neuroml_pylems.py [--duration 10000] [--dt 0.1] [-o records/neuroml/pylems.json] [SPEC...]
    python scripts/neuroml_pylems.py networks/markin2010_single_joint.yaml --dt 0.05 0.025 \
        -o records/neuroml/pylems_fine.json
    python scripts/neuroml_pylems.py --schedule synchronous -o records/neuroml/pylems_synchronous.json
    python scripts/neuroml_pylems.py --page-only     # the table of docs/reference/neuroml.md from the records

Needs the optional extra (`pip install -e '.[neuroml]'`).  Writes the record (JSON) and prints the
Markdown table that docs/reference/neuroml.md shows (tests/interchange/test_neuroml_docs.py checks the page
against the record).  pyLEMS is pure Python: the three networks take about half an hour at 0.1 ms.
"""

import argparse
import json
import sys
from pathlib import Path

from neurodsl.interchange.neuroml.compare import compare_with_pylems, table, write_page

SPECS = [
    "networks/markin2010_single_joint.yaml",
    "networks/habu2019_cat.yaml",
    "networks/danner2017_quadruped.yaml",
]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("specs", nargs="*", default=SPECS)
    ap.add_argument("--duration", type=float, default=10_000.0, help="ms")
    ap.add_argument(
        "--dt",
        type=float,
        nargs="+",
        default=[0.1],
        help="ms (both simulators, forward Euler); several: one record per step",
    )
    ap.add_argument("-o", "--out", default="records/neuroml/pylems.json")
    ap.add_argument(
        "--schedule",
        choices=("pylems", "synchronous"),
        default="pylems",
        help="pyLEMS's own order of updates, or every input from one state (docs/reference/neuroml.md)",
    )
    ap.add_argument(
        "--page-only",
        action="store_true",
        help="only rewrite the table of docs/reference/neuroml.md from the records",
    )
    a = ap.parse_args()
    if a.page_only:
        write_page(Path(__file__).resolve().parents[1])
        return
    records = []
    for spec, dt in [(s, d) for d in a.dt for s in a.specs]:
        r = compare_with_pylems(spec, a.duration, dt, schedule=a.schedule)
        print(
            f"{r['network']}: RMS max {r['rms_max_mV']:.3g} mV ({r['worst_population']}), "
            f"pyLEMS {r['wall_pylems_s']} s",
            file=sys.stderr,
            flush=True,
        )
        records.append(r)
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps({"records": records}, indent=1) + "\n")
    print(table(records))
    write_page(Path(__file__).resolve().parents[1])


if __name__ == "__main__":
    main()
