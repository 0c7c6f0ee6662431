"""Every generated part of the docs' results pages, from the committed records, in one go.

    python scripts/results_pages.py            # rewrite the pages whose records changed
    python scripts/results_pages.py --check    # list the pages that differ from their records (exit 1)

What each part is and which record it comes from (the page's own test checks it too):

* ``docs/results/experiments.md`` — the whole page, from ``records/experiments/*/results.json``
  (``neurodsl experiment docs``); the experiments' verdicts in ``docs/results/walking.md``'s
  terrain block, from the same records;
* ``docs/results/comparison.md`` — the study's block, from ``records/studies/topologies/study.json``
  (``neurodsl compare --study-page``);
* ``docs/reference/neuroml.md`` — the pyLEMS table, from ``records/neuroml/*.json``;
* ``docs/results/danner.md`` — the sweep's table, from ``docs/img/danner/sweep.json``;
* ``docs/results/walking.md`` — the rows of "Where the robust walk stands" from the experiments'
  records and ``records/tunes/habu_walk_robust2/experiments.json`` (checked, not written:
  ``scripts/robust_table.py`` prints them).
"""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from neurodsl.cli.app import plain_warnings  # noqa: E402
from neurodsl.compare.study import update_page  # noqa: E402
from neurodsl.experiments.docs import experiments_page, terrain_block, update_block  # noqa: E402
from neurodsl.interchange.neuroml.compare import PAGE_MARKS, page_table  # noqa: E402


def _script(name: str):
    spec = importlib.util.spec_from_file_location(name, ROOT / "scripts" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _between(text: str, marks: tuple[str, str], block: str) -> str:
    a, b = text.index(marks[0]) + len(marks[0]), text.index(marks[1])
    return text[:a] + "\n" + block + "\n" + text[b:]


def pages(root: Path = ROOT) -> dict[Path, str]:
    """Each generated page's text as its records give it."""
    results = sorted(p for p in (root / "records" / "experiments").glob("*") if (p / "results.json").exists())
    out: dict[Path, str] = {}
    out[root / "docs/results/experiments.md"] = experiments_page(results, root / "docs" / "results")
    walking = root / "docs/results/walking.md"
    out[walking] = update_block(walking.read_text(encoding="utf-8"), terrain_block(results))
    comparison = root / "docs/results/comparison.md"
    record = root / "records/studies/topologies/study.json"
    study = json.loads(record.read_text(encoding="utf-8"))
    out[comparison] = update_page(
        comparison.read_text(encoding="utf-8"), study, str(record.relative_to(root))
    )
    neuroml = root / "docs/reference/neuroml.md"
    out[neuroml] = _between(neuroml.read_text(encoding="utf-8"), PAGE_MARKS, page_table(root))
    danner = _script("danner_figures")
    sweep = json.loads((root / "docs/img/danner/sweep.json").read_text(encoding="utf-8"))
    page = root / "docs/results/danner.md"
    out[page] = _between(
        page.read_text(encoding="utf-8"), (danner.TABLE_START, danner.TABLE_END), danner.table(sweep)
    )
    return out


def missing_robust_rows(root: Path = ROOT) -> list[str]:
    """The rows of the robust-walk table that ``docs/results/walking.md`` lacks."""
    text = (root / "docs/results/walking.md").read_text(encoding="utf-8")
    return [r for r in _script("robust_table").rows(root) if r not in text]


def main(argv: list[str]) -> int:
    plain_warnings()  # a record of other physics: 'warning: ...'
    check = "--check" in argv
    stale = []
    for path, text in pages().items():
        if path.read_text(encoding="utf-8") != text:
            stale.append(path)
            if not check:
                path.write_text(text, encoding="utf-8")
    for p in stale:
        print(f"{'differs from its records' if check else 'rewrote'}: {p.relative_to(ROOT)}")
    missing = missing_robust_rows()
    for r in missing:
        print(f"docs/results/walking.md lacks the row (scripts/robust_table.py): {r}")
    return 1 if (check and stale) or missing else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
