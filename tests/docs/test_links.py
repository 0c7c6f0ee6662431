"""The docs are grouped by kind (docs/guide, docs/reference, docs/design, docs/results; docs/img
beside them), and every relative link of every page and of the README leads to a file that exists
(a heading anchor, to a heading of that page)."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
GROUPS = ("guide", "reference", "design", "results")
PAGES = sorted((ROOT / "docs").rglob("*.md")) + [ROOT / "README.md"]
LINK = re.compile(r"\]\(([^)\s]+)\)")


def _anchors(page: Path) -> set[str]:
    out = set()
    for ln in page.read_text(encoding="utf-8").splitlines():
        if ln.startswith("#"):
            title = ln.lstrip("#").strip().lower()
            out.add(re.sub(r"[^\w\- ]", "", title).replace(" ", "-"))
    return out


def test_every_page_is_in_a_group():
    loose = [p.name for p in (ROOT / "docs").glob("*.md")]
    assert not loose, f"pages outside docs/{{{','.join(GROUPS)}}}/: {loose}"
    assert {p.parent.name for p in (ROOT / "docs").glob("*/*.md")} == set(GROUPS)


@pytest.mark.parametrize("page", PAGES, ids=[p.relative_to(ROOT).as_posix() for p in PAGES])
def test_relative_links_resolve(page):
    bad = []
    for target in LINK.findall(page.read_text(encoding="utf-8")):
        if re.match(r"^[a-z]+:", target):
            continue
        path, _, anchor = target.partition("#")
        dest = (page.parent / path).resolve() if path else page
        if not dest.exists():
            bad.append(target)
        elif anchor and dest.suffix == ".md" and anchor not in _anchors(dest):
            bad.append(target)
    assert not bad, bad
