"""Commands that run and read runs: ``simulate``, ``run``, ``plot``, ``summary``, and ``precompile``
(the shared kernels, ahead of the first run); ``sweep``: :mod:`.sweep`."""

from __future__ import annotations

import contextlib
import math
import sys
from pathlib import Path
from typing import List, Optional

import typer

from ..analysis.rhythm import MIN_AMPLITUDE
from ..body.task_options import TASK_OPTIONS
from ..core import integrators
from ..core.errors import SpecError
from ..core.paths import find_input
from .args import (
    FORCE_HELP,
    MAX_NEURAL_NOISE_MV,
    count,
    echo_json,
    fresh_output,
    milliseconds,
    nonnegative,
    parse_opts,
    parse_sets,
    seconds,
)
from .args import seed as seed_arg
from .loop_text import print_loop_summary

__all__ = ["register", "TASK_HELP"]

#: ``neurodsl run --task``'s help, from the one list of tasks (body/task_options.py:TASK_OPTIONS)
TASK_HELP = ", ".join(list(TASK_OPTIONS)[:-1]) + f" or {list(TASK_OPTIONS)[-1]} (options: --opt KEY=VALUE)"


def simulate(
    spec: Path,
    duration: str = typer.Option(
        None, help="simulated time: seconds, or with a unit ('2 s', '500 ms'; default: the spec's)"
    ),
    out: Path = typer.Option(..., "--out", "-o", help="run directory to write"),
    dt: str = typer.Option(None, help="macro step: ms, or with a unit (default: the spec's)"),
    method: str = typer.Option(None, help=integrators.methods_help()),
    substeps: int = typer.Option(None, help="integrator steps per macro step"),
    seed: int = typer.Option(None, help="random seed recorded with the run"),
    set_: Optional[List[str]] = typer.Option(None, "--set", help="override a named variable: NAME=VALUE"),
    variables_file: Path = typer.Option(
        None, "--variables", help="variable file (YAML name: value, or a tuning run's best.yaml)"
    ),
    wall_limit: str = typer.Option(
        "300", "--wall-limit", help="solve_ivp methods: computing time allowed, seconds or with a unit"
    ),
    force: bool = typer.Option(False, "--force", help=FORCE_HELP),
) -> None:
    """Simulate a network standalone; write traces.npz and run.json (spec, seed, versions)."""
    from ..integrate.simulate import simulate as run

    spec = find_input(spec, "network")
    variables = parse_sets(set_, variables_file)
    duration, dt = seconds(duration), milliseconds(dt, "--dt")
    if duration is not None and dt is not None and dt > duration * 1000.0:
        raise SpecError(
            f"--dt: {dt:g} ms is longer than the run ({duration:g} s): nothing would be integrated"
        )
    from ..core.outputs import claim

    fresh_output(out, force)
    with claim(out, "neurodsl simulate"):
        res = run(
            spec,
            duration=None if duration is None else duration * 1000.0,
            dt=dt,
            method=method,
            substeps=count(substeps, "--substeps"),
            variables=variables or None,
            seed=seed_arg(seed),
            wall_limit_s=seconds(wall_limit, "--wall-limit"),
        )
        res.save(out)
    typer.echo(
        f"simulated {res.t[-1] / 1000:.3g} s of {res.meta['network']} in {res.meta['wall_time_s']:.3g} s "
        f"({res.meta['method']}, dt {res.meta['dt_ms']} ms × {res.meta['substeps']}); wrote {out}"
    )


def run(
    spec: Path,
    task: str = typer.Option("suspended", help=TASK_HELP),
    duration: str = typer.Option("10", help="simulated time: seconds, or with a unit ('2 s')"),
    out: Path = typer.Option(..., "--out", "-o", help="run directory to write"),
    opt: Optional[List[str]] = typer.Option(
        None, "--opt", help="task option KEY=VALUE (e.g. angle=9, height=0.03)"
    ),
    method: str = typer.Option(
        None,
        help="neural integrator: " + integrators.methods_help(fixed_only=True) + " (default: the spec's)",
    ),
    substeps: int = typer.Option(None, help="neural steps per physics step (default: the spec's)"),
    neural_dt: str = typer.Option(
        None, help="neural step: ms, or with a unit (must divide the physics step)"
    ),
    set_: Optional[List[str]] = typer.Option(None, "--set", help="override a named variable: NAME=VALUE"),
    variables_file: Path = typer.Option(
        None, "--variables", help="variable file (YAML name: value, or a tuning run's best.yaml)"
    ),
    ramp: Optional[List[str]] = typer.Option(
        None,
        "--ramp",
        help="a variable ramped during the run: NAME:START:END:TO, times in seconds or with a unit "
        "(d:2:8:2.4, d:2s:8s:2.4), or NAME:START:RATE/s:TO (d:2:0.083/s:2.6); repeatable",
    ),
    seed: int = typer.Option(0, help="seed for perturbations"),
    noise: str = typer.Option("0", help="std of initial joint-angle perturbation: rad, or with a unit"),
    neural_noise: str = typer.Option(
        "0", help="std of initial membrane-potential perturbation: mV, or with a unit"
    ),
    record_every: int = typer.Option(1, help="record every N physics steps"),
    video: Path = typer.Option(
        None, help="also write a video of the run (.mp4 or .gif; headless, MUJOCO_GL=egl)"
    ),
    camera: str = typer.Option("cat/track", help="camera for --video (cat/track follows the cat, cat/side)"),
    video_duration: str = typer.Option(
        None, "--video-duration", help="film only the first SECONDS of the run (default: all of it)"
    ),
    float64: bool = typer.Option(
        False,
        "--float64",
        help="record the traces in double precision (a replay of the run then reproduces it bit for bit)",
    ),
    progress: bool = typer.Option(True, help="show a progress bar"),
    force: bool = typer.Option(False, "--force", help=FORCE_HELP),
) -> None:
    """Run network <-> muscles <-> physics in lock-step on a task; write traces and run.json."""
    from ..core.outputs import claim

    spec, task, duration = find_input(spec, "network"), task.replace("-", "_"), seconds(duration)
    video_duration = seconds(video_duration, "--video-duration")
    record_every, seed = count(record_every, "--record-every"), seed_arg(seed)
    noise, neural_noise = (
        nonnegative(noise, "--noise", "rad", maximum=math.pi),
        nonnegative(neural_noise, "--neural-noise", "mV", maximum=MAX_NEURAL_NOISE_MV),
    )
    _check_outputs(out, video, force)
    with claim(out, "neurodsl run"):
        loop, schedules = _closed_loop(
            spec, task, method, substeps, neural_dt, set_, variables_file, ramp, opt
        )
        loop.reset(seed=seed, noise=noise, neural_noise_mV=neural_noise)
        with _video(loop, video, camera, video_duration) as rec:
            res = loop.run(
                duration,
                record_every=record_every,
                progress=progress and sys.stderr.isatty(),
                frame=None if rec is None else rec.frame,
                frame_every=FRAME_EVERY,
                schedules=schedules,
                dtype="float64" if float64 else "float32",
            )
        res.meta.update({"seed": seed, "noise_rad": noise, "neural_noise_mV": neural_noise})
        if rec is not None:  # the real-time factor of the simulation; the filming apart
            rec.account(res.meta).update(video=str(video))
        res.save(out)
    _ran(res, task, out, video, rec)


def _check_outputs(out: Path, video: Path | None, force: bool) -> None:
    """``run``'s outputs: the run directory, and the video if it is not inside it."""
    if video is not None and video.suffix.lower() not in (".mp4", ".gif"):
        raise SpecError(f"--video {video}: use a .mp4 or .gif file name")
    fresh_output(out, force)
    if video is not None and video.parent.resolve() != Path(out).resolve():
        fresh_output(video, force, "--video", folder=False)


def _ran(res, task: str, out: Path, video: Path | None, rec=None) -> None:
    """The line ``neurodsl run`` ends with: the simulation's real-time factor, filming apart."""
    rtf = res.meta["real_time_factor"]
    typer.echo(
        f"ran {res.meta['duration_s']:.3g} s of {res.meta['network']} on task '{task}' in "
        f"{res.meta['wall_time_s']:.3g} s ({rtf:.1f}x real time)"
        + ("" if rec is None else f"; filmed {rec.describe()}")
        + f"; wrote {out}"
        + (f" and the video {video}" if video is not None else "")
    )


def _closed_loop(spec, task, method, substeps, neural_dt, set_, variables_file, ramp, opt):
    """The closed loop of ``neurodsl run`` and its schedules; a ``--set`` that reaches nothing is an
    error, a variable file's value that does a warning."""
    from ..couple.loop import ClosedLoop
    from ..lang.schedule import make_schedules, parse_ramp_option

    sets = parse_sets(set_)
    values = {**(parse_sets(None, variables_file) if variables_file is not None else {}), **sets}
    ramps = dict(parse_ramp_option(r) for r in ramp or [])
    loop = ClosedLoop(  # an unknown variable name is a SpecError with its did-you-mean
        spec,
        task=task,
        method=method,
        substeps=count(substeps, "--substeps"),
        neural_dt_ms=milliseconds(neural_dt, "--neural-dt"),
        variables=values or None,
        **parse_opts(opt),
    )
    dead = loop.unreached(list(sets) + list(ramps))
    if dead:
        raise SpecError("\n".join(f"--set/--ramp: {why}" for why in dead.values()))
    for why in loop.unreached([k for k in values if k not in sets]).values():
        typer.echo(f"warning: --variables {variables_file}: {why}", err=True)
    return loop, make_schedules(ramps, loop.cn.variables[0]) if ramps else None


#: physics steps between two frames of a video (30 fps at the cat's 1 ms step)
FRAME_EVERY = 33


@contextlib.contextmanager
def _video(loop, video, camera: str, video_duration):
    """The :class:`~neurodsl.body.render.Recorder` that films the run into ``video`` (None without
    one; with ``video_duration``, the first SECONDS only); the video is put in place when the run
    ends, and dropped if it fails."""
    if video is None:
        yield None
        return
    from ..body.render import Recorder

    rec = Recorder(loop.plant.model, camera=camera, stream_to=video, fps=1000.0 / (FRAME_EVERY * loop.dt_ms))
    if video_duration is not None:
        t_end = loop.plant.data.time + float(video_duration) + 1e-9
        film = rec.frame

        def frame(data):  # the first SECONDS only
            if data.time <= t_end:
                film(data)

        rec.frame = frame
    done = False
    try:
        yield rec
        done = True
    finally:
        rec.close(keep=done)


def plot(
    run_dir: Path,
    window: str = typer.Option(None, help="plot only the last WINDOW: seconds, or with a unit"),
) -> None:
    """Draw the figures of a run directory (activity traces; more for closed-loop and tuning runs)."""
    from ..plots.tuning import is_tuning_dir, plot_tuning

    window = seconds(window, "--window")
    if is_tuning_dir(run_dir):
        for p in plot_tuning(run_dir):
            typer.echo(f"wrote {p}")
        return
    if _is_loop_dir(run_dir):
        from ..plots.loop import plot_loop

        paths = plot_loop(run_dir)
    else:
        from ..plots.run import plot_run

        paths = plot_run(run_dir, window_s=window)
    for p in paths:
        typer.echo(f"wrote {p}")


def summary(
    run_dir: Path,
    as_json: bool = typer.Option(False, "--json"),
    transient: str = typer.Option("2", help="time discarded at the start: seconds, or with a unit"),
    reference: str = typer.Option(None, help="population whose bursts define the cycle"),
    threshold: str = typer.Option(
        "50%",
        help="burst threshold (standalone runs): a percentage of each "
        "trace's range ('50%', the default) or an output level ('0.1')",
    ),
    min_amplitude: float = typer.Option(
        MIN_AMPLITUDE, "--min-amplitude", help="smallest rise of a burst that counts (output units)"
    ),
    against: Path = typer.Option(
        None,
        "--against",
        help="a kinematics target (e.g. "
        "tunes/targets/cat_kinematics_walk.yaml): the run's strides beside the cat's",
    ),
) -> None:
    """Rhythm metrics: period, burst durations, duty cycle, phase lag between populations."""
    from ..analysis.rhythm import Threshold, rhythm_summary
    from ..integrate.results import SimulationResult

    transient = seconds(transient, "--transient", allow_zero=True)
    try:
        thr = Threshold.parse(threshold)
    except ValueError as e:
        raise SpecError(f"--threshold: {e}") from None
    min_amplitude = nonnegative(min_amplitude, "--min-amplitude")
    if _is_loop_dir(run_dir):
        return _loop_summary(run_dir, transient, against, as_json)
    res = SimulationResult.load(run_dir)
    _check_transient(transient, float(res.t[-1] - res.t[0]) / 1000.0 if len(res.t) else 0.0)
    outs = res.outputs if res.outputs.ndim == 2 else res.outputs[0]
    if reference and reference not in res.names:
        from ..core.errors import did_you_mean

        raise SpecError(f"--reference: no population '{reference}'" + did_you_mean(reference, res.names))
    s = rhythm_summary(
        res.t,
        outs,
        res.names,
        transient=transient * 1000.0,
        reference=reference,
        threshold=thr,
        min_amplitude=min_amplitude,
    )
    s["run"] = {k: res.meta.get(k) for k in ("network", "duration_ms", "method", "dt_ms", "substeps", "seed")}
    if as_json:
        echo_json(s)
        return
    typer.echo(
        f"{s['run']['network']}: period {s.get('period_ms') or float('nan'):.1f} ms "
        f"(reference {s.get('reference')}; "
        f"bursts: {s['threshold']}, rising at least {s['min_amplitude']:g})"
    )
    for n, v in s["populations"].items():
        if v["cycles"]:
            duty = "—" if v["duty_cycle"] is None else f"{v['duty_cycle']:.2f}"
            typer.echo(
                f"  {n:>10}: burst {v['burst_duration_ms']:.1f} ms, duty {duty}, "
                f"phase {v.get('phase_lag') if v.get('phase_lag') is None else round(v['phase_lag'], 3)}"
            )
        else:
            typer.echo(f"  {n:>10}: no bursts")


def _loop_summary(run_dir: Path, transient: float, against: Path | None, as_json: bool) -> None:
    """``summary`` of a closed-loop run, with its strides beside a kinematics target (``--against``)."""
    from ..analysis.kinematics import compare_kinematics
    from ..analysis.loop import loop_summary
    from ..integrate.results import LoopResult
    from ..tune.targets import load_kinematics

    r = LoopResult.load(run_dir)
    _check_transient(transient, float(r.t[-1] - r.t[0]) if len(r.t) else 0.0)
    s = loop_summary(r.t, r.outputs, r.names, r.sensor_names, r.sensors, r.meta, transient=transient)
    if against is not None:
        if "kinematics" not in s:
            raise SpecError(f"--against: {run_dir} is not a run on the ground (no strides to compare)")
        target = load_kinematics(find_input(against, "target"))
        s["against"] = {
            "target": str(against),
            "rows": compare_kinematics(s["kinematics"], target, s.get("speed_mps")),
        }
    if as_json:
        echo_json(s)
    else:
        print_loop_summary(s)


def _check_transient(transient: float, length_s: float) -> None:
    if transient >= length_s:
        raise SpecError(
            f"--transient: {transient:g} s is not shorter than the run ({length_s:g} s): nothing "
            "would be left to analyse"
        )


def _is_loop_dir(d: Path) -> bool:
    from ..integrate.results import open_traces

    with open_traces(d) as z:
        return "sensors" in z.files


def precompile() -> None:
    """Compile the kernels every network shares (once per installation; otherwise on first use)."""
    from ..compile.loader import shared_dir
    from ..couple.precompile import precompile as build

    times = build(report=typer.echo)
    typer.echo(f"shared kernels ready in {sum(times.values()):.1f} s ({shared_dir()})")


def register(app: typer.Typer) -> None:
    for command in (simulate, run, plot, summary, precompile):
        app.command()(command)
