"""The table of docs/results/walking.md, "Where the robust walk stands": the shipped values and the
robust-walk search's stage-2 best on the same experiments, from their committed records
(records/experiments/ and records/tunes/habu_walk_robust2/experiments.json, the tables of that search's
experiments).  Prints the Markdown rows;
tests/docs/test_tuning_page.py checks that the page has them."""

from __future__ import annotations

import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ROWS = [  # experiment, variant, condition key, value, label
    ("flat", "high Fp", None, None, "flat ground, 60 s"),
    ("flat", "low Fp", None, None, "flat ground, 60 s, low Fp"),
    ("slope", "high Fp", "angle", 6, "slope 6°"),
    ("slope", "high Fp", "angle", 9, "slope 9°"),
    ("step", "high Fp", "height", 0.025, "step 25 mm"),
    ("step", "high Fp", "height", 0.03, "step 30 mm"),
    ("pendulum_front", "high Fp", "mass", 1.0, "pendulum front 1.0 kg"),
    ("pendulum_front", "high Fp", "mass", 2.0, "pendulum front 2.0 kg"),
    ("pendulum_side", "high Fp", "mass", 0.5, "pendulum side 0.5 kg"),
    ("pendulum_side", "high Fp", "mass", 1.0, "pendulum side 1.0 kg"),
]


def _count(doc: dict, variant: str, key, value) -> str:
    for r in doc["table"]:
        if r["variant"] == variant and (key is None or r["condition"].get(key) == value):
            return f"{r['successes']}/{r['runs']}"
    raise KeyError((variant, key, value))


def _speeds(doc: dict) -> str:
    v = [r["speed_mps"] for r in doc["table"] if r.get("speed_mps") is not None]
    return f"{min(v):.2f}–{max(v):.2f} m/s"


def rows(root: Path = ROOT) -> list[str]:
    shipped = root / "records" / "experiments"
    found = json.loads((root / "records" / "tunes" / "habu_walk_robust2" / "experiments.json").read_text())

    def load(d, e: str) -> dict:
        return found["experiments"][e] if d is None else json.loads((d / e / "results.json").read_text())

    out = ["| experiment | shipped values | stage-2 best |", "|---|---|---|"]
    for e, variant, key, value, label in ROWS:
        out.append(
            f"| {label} | {_count(load(shipped, e), variant, key, value)} | "
            f"{_count(load(None, e), variant, key, value)} |"
        )
    out.append(
        f"| speed by d (1.5–2.4) | {_speeds(load(shipped, 'speed_drive'))} | "
        f"{_speeds(load(None, 'speed_drive'))} |"
    )
    return out


if __name__ == "__main__":
    sys.stdout.write("\n".join(rows()) + "\n")
