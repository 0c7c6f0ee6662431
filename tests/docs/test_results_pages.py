"""The generated parts of the results pages are what the committed records give: running
scripts/results_pages.py would change no page."""

import importlib.util

from conftest import ROOT


def _script():
    spec = importlib.util.spec_from_file_location("results_pages", ROOT / "scripts" / "results_pages.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_every_generated_part_is_its_records():
    mod = _script()
    stale = [p.relative_to(ROOT).as_posix() for p, text in mod.pages(ROOT).items() if p.read_text() != text]
    assert not stale, f"regenerate with python scripts/results_pages.py: {stale}"
    assert not mod.missing_robust_rows(ROOT)
