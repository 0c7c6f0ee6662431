"""docs/design/architecture.md and its diagram match the code: a row per floor with the floor the layer
test gives it, every measured import allowed by the row's "may import", a recipe naming every
folder, and the committed diagram (docs/img/architecture.svg) drawn from today's folders, floors
and imports (line counts within 15 %: regenerate it with scripts/architecture_diagram.py)."""

import importlib.util
import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PAGE = ROOT / "docs" / "design" / "architecture.md"


def _diagram_module():
    spec = importlib.util.spec_from_file_location(
        "architecture_diagram", ROOT / "scripts" / "architecture_diagram.py"
    )
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def measured():
    return _diagram_module().measure()


def _rows() -> dict[str, tuple[int, str]]:
    """folder -> (floor, the 'may import' cell) of the page's floor table."""
    out = {}
    for ln in PAGE.read_text(encoding="utf-8").splitlines():
        m = re.match(r"\|\s*(\d+)\s*\|\s*`(\w+)/`\s*\|.*\|\s*([^|]+?)\s*\|$", ln)
        if m:
            out[m[2]] = (int(m[1]), m[3])
    return out


def _allowed(folder: str, cell: str, floors: dict[str, int]) -> set[str]:
    below = {f for f, k in floors.items() if k < floors[folder]}
    named = set(re.findall(r"`(\w+)`", cell))
    if cell.startswith("nothing"):
        return set()
    if cell == "everything":
        return set(floors) - {folder}
    if cell.startswith("everything below") or cell.startswith("the floors below"):
        return below - named if "not" in cell else below
    return named


def test_a_row_per_floor(measured):
    rows = _rows()
    assert {f: k for f, (k, _) in rows.items()} == measured["floors"]


def test_every_import_is_one_the_page_allows(measured):
    rows, floors = _rows(), measured["floors"]
    bad = [
        f"{a} imports {b}, its row allows {sorted(_allowed(a, rows[a][1], floors))}"
        for a, b, _ in measured["imports"]
        if b not in _allowed(a, rows[a][1], floors)
    ]
    assert not bad, "\n".join(bad)


def test_a_recipe_names_every_folder(measured):
    text = PAGE.read_text(encoding="utf-8")
    recipes = text[text.index("## How to add") : text.index("## The run directory")]
    named = set(re.findall(r"`(\w+)/", recipes)) | set(re.findall(r"`neurodsl/(\w+)/", recipes))
    missing = sorted(set(measured["floors"]) - named)
    assert not missing, f"no recipe in docs/design/architecture.md names {missing}"


def test_the_committed_diagram_is_drawn_from_the_code(measured):
    svg = (ROOT / "docs" / "img" / "architecture.svg").read_text(encoding="utf-8")
    m = re.search(r"<dc:description>(.*?)</dc:description>", svg, re.S)
    assert m, "docs/img/architecture.svg has no measures: regenerate it (scripts/architecture_diagram.py)"
    drawn = json.loads(m[1].replace("&quot;", '"').replace("&amp;", "&"))
    hint = "regenerate: python scripts/architecture_diagram.py docs/img/architecture.svg"
    assert drawn["floors"] == measured["floors"], hint
    assert drawn["arrows"] == measured["arrows"], hint
    assert {(a, b) for a, b, _ in drawn["imports"]} == {(a, b) for a, b, _ in measured["imports"]}, hint
    for f, n in measured["lines"].items():
        assert abs(drawn["lines"][f] - n) <= 0.15 * n, (f, drawn["lines"][f], n, hint)
