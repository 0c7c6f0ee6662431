"""The figures docs/design/performance.md quotes from a benchmark record are that record's."""

import json

from conftest import ROOT


def test_the_motor_stage_section_quotes_bench_motor_json():
    b = json.loads((ROOT / "tests" / "benchmarks" / "bench_motor.json").read_text())
    page = (ROOT / "docs" / "design" / "performance.md").read_text(encoding="utf-8")
    sec = page.split("## The motor-pattern stage beside a closed-loop evaluation", 1)[1].split("\n## ", 1)[0]
    for text in (
        f"**{b['motor_candidates_per_s']:.1f} candidates per second**",
        f"**{b['closed_loop_candidates_per_s']:.2f}**",
        f"**{b['ratio_motor_vs_closed_loop']:.1f}×**",
        f"a batch of {b['motor_batch']} candidates",
    ):
        assert text in sec, text
