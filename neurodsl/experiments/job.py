"""What a worker is handed and what it hands back: :class:`RunJob` (one run of an experiment, small
and picklable), :class:`RunResult` (what the run found, with a status) and :class:`ReferenceRun`
(a reference run for aiming, or why there is none).

A result's :attr:`RunResult.status` says what became of the run, in one word of :data:`STATUSES`;
its :meth:`~RunResult.record` is the line ``runs.jsonl`` and ``results.json`` keep (the same keys
as before there was a status, and the status), and :meth:`~RunResult.from_record` reads such a line
back (a line of an earlier version too), so an interrupted experiment resumes from its file.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Optional

from .spec import SuccessSpec

__all__ = ["RunJob", "RunResult", "ReferenceRun", "STATUSES"]

#: what became of a run: it succeeded; it ran and the success criterion says no (``why``); it raised
#: or its worker was lost (``error``); its reference run gave no aim (``error``: why)
STATUSES = ("ok", "failed", "error", "unaimed")


@dataclass(frozen=True)
class RunJob:
    """One run: the network and its values, the task and its options, the start, how long, what
    to record and report, and how it is judged."""

    id: str
    network: str
    variables: dict
    task: str
    options: dict
    seed: int
    posture_noise: float
    neural_noise: float
    duration: float
    record_every: int
    transient: float
    metrics: list
    success: SuccessSpec
    schedules: list = field(default_factory=list)  # [(variable, ScheduleSpec as a dict)]
    method: Optional[str] = None
    substeps: Optional[int] = None
    keep: Optional[str] = None  # folder for the run's traces
    watch: Optional[tuple] = None  # (t0, t1) of a contact watch (the pendulum's, set when aimed)


@dataclass
class RunResult:
    """What one run found (see the module doc)."""

    id: str
    status: str  # one of STATUSES
    why: str = "ok"  # "ok", or the first reason it did not succeed
    metrics: dict = field(default_factory=dict)
    fall_time_s: float | None = None
    speed_mps: float | None = None
    course: dict | None = None
    hit: dict | None = None
    gait: str | None = None
    legs: dict | None = None
    duration_s: float = 0.0
    error: str | None = None
    wall_s: float | None = None

    def __post_init__(self):
        if self.status not in STATUSES:
            raise ValueError(f"unknown run status '{self.status}' (one of {', '.join(STATUSES)})")

    @property
    def success(self) -> bool:
        return self.status == "ok"

    @classmethod
    def failure(cls, id: str, status: str, why: str, error: str, wall_s: float | None = None) -> "RunResult":
        """A run that gave no findings: it raised, its worker was lost, or it was not aimed."""
        return cls(id, status, why, error=error, wall_s=wall_s)

    def record(self) -> dict:
        """The run as ``runs.jsonl`` and ``results.json`` keep it."""
        head: dict[str, Any] = {
            "id": self.id,
            "status": self.status,
            "success": self.success,
            "why": self.why,
        }
        if self.status in ("error", "unaimed"):
            head["error"] = self.error
        else:
            head.update(
                metrics=self.metrics,
                fall_time_s=self.fall_time_s,
                speed_mps=self.speed_mps,
                course=self.course,
                hit=self.hit,
                gait=self.gait,
                legs=self.legs,
                duration_s=self.duration_s,
            )
        if self.wall_s is not None:
            head["wall_s"] = self.wall_s
        return head

    @classmethod
    def from_record(cls, rec: dict) -> "RunResult":
        """A :meth:`record` read back (one written before runs had a status too)."""
        status = rec.get("status")
        if status not in STATUSES:
            why = rec.get("why", "")
            status = (
                "ok"
                if rec.get("success")
                else "unaimed"
                if why == "not aimed"
                else "error"
                if why == "error"
                else "failed"
            )
        keys = ("metrics", "fall_time_s", "speed_mps", "course", "hit", "gait", "legs", "duration_s")
        return cls(
            rec["id"],
            status,
            rec.get("why", "ok"),
            error=rec.get("error"),
            wall_s=rec.get("wall_s"),
            **{k: rec[k] for k in keys if rec.get(k) is not None},
        )


@dataclass
class ReferenceRun:
    """A reference run for aiming: its times and the few sensors aiming reads (``result``, a
    :class:`~neurodsl.integrate.results.LoopResult`), or the ``error`` that stopped it."""

    id: str
    result: Any = None
    error: str | None = None

    @property
    def ok(self) -> bool:
        return self.result is not None
