"""Progress is one value: disabled it does nothing, enabled it draws named bars, and no other
module of the package draws its own (rich.progress is core/progress.py's)."""

import io
from pathlib import Path

import pytest

from neurodsl.core.progress import NO_PROGRESS, Progress

PKG = Path(__file__).resolve().parents[2] / "neurodsl"


def test_disabled_does_nothing():
    with Progress(enabled=False) as p:
        p.task("x", 10)
        p.step("x", 5, info="y")
        p.reset("x", 3)
    NO_PROGRESS.step("anything", 1)


def test_enabled_draws_named_bars():
    from rich.console import Console

    out = io.StringIO()
    with Progress(("description", "count", "bar", "info"), console=Console(file=out, width=100)) as p:
        p.task("gen", 4, description="generations", info="best 1")
        p.step("gen", 2, info="best 2")
    text = out.getvalue()
    assert "generations" in text and "2/4" in text and "best 2" in text
    with pytest.raises(ValueError, match="unknown progress column"):
        Progress(("bars",))


def test_one_progress_display_in_the_package():
    users = sorted(
        f.relative_to(PKG).as_posix()
        for f in PKG.rglob("*.py")
        if "rich.progress" in f.read_text(encoding="utf-8")
    )
    assert users == ["core/progress.py"]
