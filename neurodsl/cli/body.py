"""``neurodsl body`` and ``neurodsl render``: registered on the main app by ``register(app)``.

neurodsl body bodies/cat.yaml                 # mass, segments, joints, muscles
neurodsl body bodies/cat.yaml --json          # the same as JSON
neurodsl body bodies/cat.yaml --mjcf out/cat.xml
neurodsl render bodies/cat.yaml --task flat --duration 2 --out cat.mp4 [--excitation 0.2|random]
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import List, Optional

import typer

from ..body.spec import LEGS
from ..core.errors import SpecError
from ..core.paths import find_input
from .args import FORCE_HELP, count, fresh_output, nonnegative, seconds
from .args import seed as seed_arg

__all__ = ["register", "body_summary"]

#: the longest video ``render`` films (simulated seconds)
MAX_VIDEO_S = 600.0


def body_summary(spec) -> dict:
    """Everything ``neurodsl body`` prints, as plain data."""
    from ..body.builder import leg_geometry
    from ..body.kinematics import kinematics

    K = kinematics(spec)
    R = K.moment_arms()
    L0 = K.lengths()
    segs = []
    for lt, leg in spec.legs.items():
        geo = leg_geometry(spec, lt)
        for s in leg.segments:
            segs.append(
                {
                    "leg": lt,
                    "segment": s.name,
                    "joint": s.joint,
                    "length_m": round(geo["lengths"][s.name], 5),
                    "mass_kg": s.mass,
                    "range_deg": [round(math.degrees(r), 2) for r in s.range],
                    "pitch_deg": round(math.degrees(s.pitch), 2),
                    "positive_angle": "extension" if s.extension_sign == 1 else "flexion",
                }
            )
    muscles = []
    for lt, leg in spec.legs.items():
        legname = "LF" if lt == "fore" else "LH"
        for m in leg.muscles:
            i = K.muscles.index(f"{legname}.{m.name}")
            muscles.append(
                {
                    "leg": lt,
                    "name": m.name,
                    "description": m.description,
                    "acts": dict(m.acts),
                    "moment_arm_mm": {
                        j: round(1e3 * float(R[i, K.joints.index(f"{legname}.{j}")]), 2) for j in m.acts
                    },
                    "F_max_N": m.F_max,
                    "L_opt_m": m.L_opt,
                    "k_stiff": m.k_stiff,
                    "l_eq": m.l_eq,
                    "lambda": m.lam,
                    "standing_lnorm": round(float(L0[i] / m.L_opt), 4),
                }
            )
    return {
        "name": spec.name,
        "total_mass_kg": round(spec.mass, 6),
        "declared_mass_kg": spec.total_mass,
        "length_scale": spec.length_scale,
        "timestep_s": spec.physics.timestep_s,
        "legs": list(LEGS),
        "segments": segs,
        "muscles": muscles,
        "muscle_model": spec.muscle_model.model_dump(),
    }


def _print_summary(s: dict) -> None:
    from rich.console import Console
    from rich.table import Table

    c = Console()
    c.print(
        f"[bold]{s['name']}[/bold]: total mass {s['total_mass_kg']:.4f} kg "
        f"(declared {s['declared_mass_kg']} kg), length scale {s['length_scale']}, "
        f"timestep {s['timestep_s'] * 1e3:g} ms; legs {' '.join(s['legs'])}"
    )
    t = Table(title="segments and joints (per leg; right legs mirror left)")
    for col in ("leg", "segment", "length mm", "mass g", "joint", "range deg", "+angle"):
        t.add_column(col)
    for g in s["segments"]:
        t.add_row(
            g["leg"],
            g["segment"],
            f"{g['length_m'] * 1e3:.1f}",
            f"{g['mass_kg'] * 1e3:.1f}",
            g["joint"],
            f"{g['range_deg'][0]:g} .. {g['range_deg'][1]:g}",
            g["positive_angle"],
        )
    c.print(t)
    t = Table(title="muscles (per leg)")
    for col in ("leg", "muscle", "acts (moment arm mm)", "F_max N", "L_opt mm", "k_stiff", "l_eq", "λ"):
        t.add_column(col)
    for m in s["muscles"]:
        acts = ", ".join(f"{j} {a} ({m['moment_arm_mm'][j]:+.1f})" for j, a in m["acts"].items())
        t.add_row(
            m["leg"],
            m["name"],
            acts,
            f"{m['F_max_N']:g}",
            f"{m['L_opt_m'] * 1e3:.1f}",
            f"{m['k_stiff']:g}",
            f"{m['l_eq']:g}",
            f"{m['lambda']:g}",
        )
    c.print(t)


def _parse_params(items: list[str]) -> dict:
    from .args import parse_key_values

    return parse_key_values(items, "--param")


def _excitation_arg(text: str):
    """A number from 0 to 1, 'random', or a per-step excitation array from .npy / .csv (played back;
    a regular file of at most 256 MB, numbers from 0 to 1)."""
    if text == "random":
        return text
    try:
        v = float(text)
    except ValueError:
        pass
    else:
        if not 0.0 <= v <= 1.0:
            raise SpecError(f"--excitation: a constant excitation is from 0 to 1, got {text}")
        return v
    import io

    import numpy as np

    from ..core.files import read_regular

    p = Path(text)
    if not p.exists():
        raise SpecError(f"--excitation: not a number, 'random' or an existing file: {text}")
    raw = read_regular(p, 256 * 1024 * 1024, "an excitation file")
    try:
        arr = (
            np.load(io.BytesIO(raw), allow_pickle=False)
            if p.suffix == ".npy"
            else np.loadtxt(io.StringIO(raw.decode("utf-8")), delimiter=",", ndmin=2)
        )
        arr = np.asarray(arr, float)
    except (ValueError, UnicodeDecodeError, OSError, TypeError) as e:
        raise SpecError(f"{p}: not an excitation array ({type(e).__name__}: {e})") from None
    if arr.ndim != 2 or arr.shape[1] != 24:
        raise SpecError(f"{p}: excitation array must have shape (steps, 24), not {arr.shape}")
    if not (np.all(np.isfinite(arr)) and np.all((arr >= 0) & (arr <= 1))):
        raise SpecError(f"{p}: excitations must be numbers from 0 to 1")

    def play(t, _sensors, arr=arr):
        return arr[min(int(round(t / 1e-3)), len(arr) - 1)]

    return play


def body_cmd(
    bodyspec: Path = typer.Argument(..., help="body spec, e.g. bodies/cat.yaml"),
    as_json: bool = typer.Option(False, "--json", help="print JSON"),
    mjcf_out: Optional[Path] = typer.Option(None, "--mjcf", help="export MJCF (with assets) here"),
    task: Optional[str] = typer.Option(None, help="with --mjcf: export the whole scene of a task"),
    param: List[str] = typer.Option([], "--param", "-p", help="task parameter KEY=VALUE"),
    force: bool = typer.Option(False, "--force", help=FORCE_HELP),
):
    """Total mass, segments, joints with ranges, and muscles of a body spec."""
    from ..body.spec import load_body

    fresh_output(mjcf_out, force, "--mjcf", folder=False)
    spec = load_body(find_input(bodyspec, "body"))
    if mjcf_out is not None:
        from dm_control import mjcf

        from ..body.builder import build_mjcf

        if task:
            from ..body.tasks import make_task

            root = make_task(task, spec, **_parse_params(param)).root_entity.mjcf_model
        else:
            root = build_mjcf(spec, free=True)
        from ..core.outputs import ensure_dir

        out_dir = ensure_dir(mjcf_out.parent if str(mjcf_out.parent) else Path("."))
        mjcf.export_with_assets(root, str(out_dir), out_file_name=mjcf_out.name)
        typer.echo(f"wrote {mjcf_out}")
        return
    s = body_summary(spec)
    if as_json:
        typer.echo(json.dumps(s, indent=2))
    else:
        _print_summary(s)


def render_cmd(
    bodyspec: Path = typer.Argument(
        None,
        help="a closed-loop run directory (replayed and filmed), or a body "
        "spec driven open loop (default bodies/cat.yaml)",
    ),
    task: str = typer.Option("flat", help="suspended|flat|slope|step|lateral_step|pendulum"),
    duration: str = typer.Option("2", help="simulated time: seconds, or with a unit"),
    out: Path = typer.Option(Path("cat.mp4"), help=".mp4, .gif or .png"),
    excitation: str = typer.Option(
        "0.2",
        help="constant excitation of all muscles, 'random', or "
        "a .npy/.csv file of shape (steps, 24): one row per 1 ms step "
        "(the last row is held)",
    ),
    param: List[str] = typer.Option([], "--param", "-p", help="task parameter KEY=VALUE"),
    fps: float = typer.Option(30.0, help="frames per second of the video (1 to 240)"),
    width: int = typer.Option(640, help="pixels (16 to 4096)"),
    height: int = typer.Option(360, help="pixels (16 to 4096)"),
    camera: str = typer.Option("cat/track"),
    seed: int = typer.Option(0),
    force: bool = typer.Option(False, "--force", help=FORCE_HELP),
):
    """Film the cat headless (MUJOCO_GL=egl) with a tracking camera: a closed-loop run directory
    (re-run from its run.json and checked against its traces), or a body spec under constant,
    random or recorded excitations."""
    from ..body.render import render_run
    from ..body.spec import load_body

    duration = seconds(duration, "--duration", maximum=MAX_VIDEO_S)
    if not 1 <= nonnegative(fps, "--fps") <= 240:
        raise SpecError(f"--fps: must be 1 to 240 frames per second, got {fps:g}")
    width, height = count(width, "--width", 16, 4096), count(height, "--height", 16, 4096)
    if out.suffix.lower() not in (".mp4", ".gif", ".png"):
        raise SpecError(f"--out {out}: use a .mp4, .gif or .png file name")
    fresh_output(out, force, folder=False)
    if bodyspec is not None and bodyspec.is_dir():
        rec = replay_run(bodyspec, out, camera=camera)
        typer.echo(
            f"wrote {out} (replayed {bodyspec}, the same trajectory as its traces; filmed {rec.describe()})"
        )
        return
    spec = load_body(None if bodyspec is None else find_input(bodyspec, "body"))
    ex = _excitation_arg(excitation)
    p = render_run(
        out,
        body=spec,
        task=task,
        duration=duration,
        excitation=ex,
        seed=seed_arg(seed),
        fps=fps,
        width=width,
        height=height,
        camera=camera,
        task_params=_parse_params(param),
    )
    typer.echo(f"wrote {p}")


def register(app: typer.Typer) -> None:
    app.command("body")(body_cmd)
    app.command("render")(render_cmd)


def replay_run(run_dir: Path, out: Path, camera: str = "cat/track", fps: float = 30.0):
    """Re-run a closed-loop run from its ``run.json`` (spec, variables, task, seed, noise) and film
    it into ``out``; the re-run must end where the recorded one did (a closed-loop run is
    deterministic), else the run directory does not describe its run and nothing is written.
    Returns the :class:`~neurodsl.body.render.Recorder` (what it filmed, in how long)."""
    import numpy as np

    from ..body.render import Recorder
    from ..core.errors import SpecError
    from ..couple.loop import ClosedLoop
    from ..integrate.results import LoopResult

    r = LoopResult.load(run_dir)
    m = r.meta
    if m.get("kind") != "closed_loop" or not m.get("spec"):
        raise SpecError(f"{run_dir}: not a closed-loop run (render a body spec, or a run of 'neurodsl run')")
    if out.suffix.lower() not in (".mp4", ".gif"):
        raise SpecError(f"--out {out}: use a .mp4 or .gif file name")
    loop = ClosedLoop(
        m["spec"],
        task=m.get("task", "flat"),
        method=m.get("method"),
        substeps=m.get("substeps"),
        variables=m.get("variables"),
        **(m.get("task_params") or {}),
    )
    loop.reset(
        seed=m.get("seed", 0), noise=m.get("noise_rad", 0.0), neural_noise_mV=m.get("neural_noise_mV", 0.0)
    )
    every = max(1, int(round(1000.0 / (fps * loop.dt_ms))))  # a frame at the video's rate only
    rec = Recorder(loop.plant.model, camera=camera, stream_to=out, fps=1000.0 / (every * loop.dt_ms))
    same = False
    try:
        loop.run(float(m["duration_s"]), record_every=every, frame=rec.frame, frame_every=every)
        now = loop.plant.read_sensors(np.empty(loop.plant.n_sensors))
        x_end = float(now[list(loop.plant.sensor_names).index("torso.x")])
        same = abs(loop.plant.time - float(r.t[-1])) <= 1e-9 and bool(
            np.isclose(x_end, float(r.sensor("torso.x")[-1]), atol=1e-4)
        )
    finally:
        rec.close(keep=same)  # a video of another trajectory is not put in place
    if not same:
        raise SpecError(
            f"{run_dir}: re-running it does not give its recorded trajectory (the spec or the code "
            "changed since); nothing written"
        )
    return rec
