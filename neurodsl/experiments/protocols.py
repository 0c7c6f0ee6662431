"""A protocol per kind of perturbation: how a run of an experiment on a task is aimed, watched,
reduced and judged — written in one place, as ``body/tasks.py:TERRAINS`` is for terrains and as a
dm_control task decides its own termination and reward.

The runner, the worker and the figures never branch on a task's name; they ask the task's
:class:`Protocol` (:func:`protocol`; a task without an entry in :data:`PROTOCOLS` has the plain
one: not aimed, nothing watched, judged by the common criteria only):

* ``aim(job, ref, t, leg)`` — the job's task options (and watch window) aimed from a reference run
  ``ref`` (on ``reference_task``, flat ground: the same start, unperturbed) at the moment ``t`` of
  ``leg``'s aimed cycle (:mod:`.aim`); a task with an ``aim`` is one whose perturbation
  ``repeat.phases`` aims at the gait cycle;
* ``hooks(loop, job)`` — what the run watches (:mod:`neurodsl.couple.hooks`): the pendulum's
  contact between bob and cat, whose report becomes the run's ``hit``;
* ``course(r, options)`` — what the run's reduction adds to its course (the strip's footprints),
  from the run and the job's task options;
* ``on_course(course, hit)`` — the task's own reason of failure under ``success.on_course`` (None:
  on course);
* ``figures`` — the task's figures of :mod:`.figures` beyond those of every experiment.

A new kind of perturbation is one :class:`Protocol` entry here (and its task in ``body/``).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable

import numpy as np

from ..analysis.gait import STANCE_LOAD_FRACTION
from ..analysis.naming import LEGS, body_weight
from ..body.spec import load_body
from ..body.task_options import task_options
from ..couple.hooks import ContactWatch
from . import aim

__all__ = ["Protocol", "PROTOCOLS", "protocol", "aimed_tasks", "WATCH_MARGIN_S"]

#: the contact watch spans this much before and after the aimed hit (s)
WATCH_MARGIN_S = 0.35


@dataclass(frozen=True)
class Protocol:
    """How a run on one task is aimed, watched, reduced and judged (see the module doc)."""

    aim: Callable | None = None  # (job, ref, t, leg) -> job
    hooks: Callable | None = None  # (loop, job) -> list of hooks
    course: Callable | None = None  # (r, task options) -> dict
    on_course: Callable | None = None  # (course, hit) -> reason or None
    figures: tuple[str, ...] = ()
    doc: str = ""
    #: the task of the reference run an aimed run is aimed from: the same start, unperturbed
    reference_task: str = "flat"

    @property
    def aimed(self) -> bool:
        return self.aim is not None


# ---------------------------------------------------------------------------------------- pendulum
def _pendulum_aim(job, ref, t: float, leg: str):
    """The bob released so that its lowest point meets the head (or the trunk's side) at ``t``."""
    from ..body.tasks import STRING_LENGTH, pendulum_target  # dm_control: loaded when a pendulum runs

    body = load_body()
    opts = task_options(job.task, job.options)
    target = pendulum_target({**opts, "at": None}, body)
    new = aim.pendulum_aim(ref, t, opts["side"], target, body.torso.height, STRING_LENGTH)
    return replace(job, options={**job.options, **new}, watch=(t - WATCH_MARGIN_S, t + WATCH_MARGIN_S))


def _bob_watch(loop, job) -> list:
    """The first contact of the bob with the cat within the job's watch window."""
    import mujoco

    if job.watch is None:
        return []
    m = loop.plant.model
    bob = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "bob")]
    cat = [
        g
        for g in range(m.ngeom)
        if (mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g) or "").startswith("cat/")
    ]
    return [ContactWatch(loop, bob, cat, *job.watch, label="hit")]


def _hit(course: dict, hit) -> str | None:
    return None if hit else "the bob missed the cat"


# ---------------------------------------------------------------------------------------- step
def _step_aim(job, ref, t: float, leg: str):
    """The step's near edge where ``leg``'s foot is at ``t``."""
    return replace(job, options={**job.options, **aim.step_aim(ref, t, leg)})


# ---------------------------------------------------------------------------------------- strip
def on_strip(r, options: dict) -> dict:
    """The feet of the strip's side in stance on the strip and the others on the ground, while the
    torso is over the strip: fractions of stance samples, and the time the cat spent over it."""
    p = task_options("lateral_step", options)
    left = p["side"] == "left"
    thr = STANCE_LOAD_FRACTION * body_weight(r.meta)
    x0, x1 = p["start"], p["start"] + p["length"]
    on, off = [], []
    over = np.zeros(len(r.t), bool)
    radius = float(load_body().legs["fore"].foot.radius)
    for leg in LEGS:
        fx, fz = r.sensor(f"{leg}.foot.x"), r.sensor(f"{leg}.foot.z")
        stance = (r.sensor(f"{leg}.foot.load") > thr) & (fx > x0 + 0.05) & (fx < x1)
        raised = fz > p["height"] * 0.5 + radius
        (on if (leg[0] == "L") == left else off).append((stance, raised))
        over |= stance

    def frac(pairs, want):
        if not any(st.any() for st, _ in pairs):
            return None
        return float(np.mean(np.concatenate([rz[st] == want for st, rz in pairs])))

    on_frac, off_frac = frac(on, True), frac(off, False)
    t_over = float(np.ptp(r.t[over])) if over.any() else 0.0
    ok = on_frac is not None and off_frac is not None and on_frac >= 0.9 and off_frac >= 0.9
    return {
        "on_strip_fraction": on_frac,
        "off_strip_fraction": off_frac,
        "time_over_strip_s": t_over,
        "on_strip": bool(ok),
    }


def _stayed_on_strip(course: dict, hit) -> str | None:
    return None if course.get("on_strip") else "the feet left the strip (or never reached it)"


# ---------------------------------------------------------------------------------------- the table
#: task name -> its protocol (a task not named here: :data:`PLAIN`)
PROTOCOLS: dict[str, Protocol] = {
    "pendulum": Protocol(
        aim=_pendulum_aim,
        hooks=_bob_watch,
        on_course=_hit,
        doc="a bob aimed at a phase of the gait cycle; a run whose bob misses the cat fails",
    ),
    "step": Protocol(aim=_step_aim, figures=("hip_phase",), doc="a step aimed at a phase of the gait cycle"),
    "slope": Protocol(figures=("hip_phase",), doc="walking up (or down) a slope"),
    "lateral_step": Protocol(
        course=on_strip,
        on_course=_stayed_on_strip,
        figures=("strip",),
        doc="a strip under one side's feet: they must stay on it, the others beside it",
    ),
}
#: the protocol of a task without a perturbation of its own (flat ground, suspended)
PLAIN = Protocol(doc="no perturbation: judged by the common criteria only")


def protocol(task: str) -> Protocol:
    """The protocol of runs on ``task``."""
    return PROTOCOLS.get(task, PLAIN)


def aimed_tasks() -> tuple[str, ...]:
    """The tasks whose perturbation is aimed at a phase of the gait cycle (``repeat.phases``)."""
    return tuple(name for name, p in PROTOCOLS.items() if p.aimed)
