"""Headless rendering: frames, PNG snapshots and MP4/GIF videos with a camera that follows the cat.

Rendering needs an OpenGL backend without a display: ``MUJOCO_GL=egl`` (works here with no
extra package; GPU or Mesa EGL) or ``MUJOCO_GL=osmesa`` (needs the Debian package
``libosmesa6``).  ``scripts/setup_headless.sh`` checks which one works.  Without a display and
with nothing set, ``neurodsl.body`` picks ``egl`` when it is imported, before MuJoCo is.

The default camera ``cat/track`` (mode ``trackcom``) looks at the cat from its right side and
follows its centre of mass; ``cat/side`` is fixed to the torso.

A video is rendered at its frame rate only (a frame every ``round(1 / (fps dt))`` physics steps),
on the GPU where EGL has one, on a software OpenGL without multisampling (:mod:`.glinfo`), encoded
with x264's ``veryfast`` preset, and written whole or not at all (into a part file beside it,
put in place when the video is complete).  A :class:`Recorder` counts the time it spends, so that
a run's real-time factor is the simulation's (:meth:`Recorder.account`).
"""

from __future__ import annotations

import contextlib
import os
import time
from pathlib import Path
from typing import Callable

import numpy as np

from ..core.outputs import save_figure
from .glinfo import is_software, make_renderer
from .spec import load_body

__all__ = ["Recorder", "render_run", "snapshot", "leg_diagram"]


class Recorder:
    """Renders frames of a (model, data) pair with ``mujoco.Renderer``.

    With ``stream_to`` (an ``.mp4`` or ``.gif`` path) frames go straight to the encoder (constant
    memory for long runs), into a part file that :meth:`close` puts in place; otherwise they are
    kept in :attr:`frames` until :meth:`write`.  ``quality``: ``"auto"`` (a software OpenGL renders
    with less, :mod:`.glinfo`) or ``"full"`` (the model's own settings).  :attr:`seconds` and
    :attr:`n_frames`: the time spent filming and the frames filmed.
    """

    def __init__(
        self,
        model,
        width: int = 640,
        height: int = 360,
        camera: str = "cat/track",
        stream_to: str | Path | None = None,
        fps: float = 30,
        quality: str = "auto",
    ):
        import mujoco

        self.model = model
        self.renderer, self.gl_renderer = make_renderer(model, width, height, quality)
        self.camera = camera
        self.option = mujoco.MjvOption()
        self.option.flags[mujoco.mjtVisFlag.mjVIS_TENDON] = True
        self.frames: list[np.ndarray] = []
        self.fps, self.seconds, self.n_frames = float(fps), 0.0, 0
        self._writer = None
        self.path = self._part = None
        if stream_to is not None:
            self.path = Path(stream_to)
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._part = self.path.with_name(f".{self.path.stem}.part{os.getpid()}{self.path.suffix}")
            self._writer = _open_writer(self._part, fps)

    def frame(self, data) -> np.ndarray:
        t0 = time.perf_counter()
        self.renderer.update_scene(data, camera=self.camera, scene_option=self.option)
        img = self.renderer.render()
        if self._writer is not None:
            self._writer.append_data(img)
        else:
            self.frames.append(img.copy())
        self.seconds += time.perf_counter() - t0
        self.n_frames += 1
        return img

    def write(self, path: str | Path, fps: float = 30) -> Path:
        """Write the kept frames: ``.mp4``/``.gif`` video, or ``.png``/``.jpg`` (the last frame)."""
        import imageio.v2 as imageio

        p = Path(path)
        p.parent.mkdir(parents=True, exist_ok=True)
        if p.suffix.lower() in (".png", ".jpg", ".jpeg"):
            imageio.imwrite(p, self.frames[-1])
            return p
        with _open_writer(p, fps) as w:
            for f in self.frames:
                w.append_data(f)
        return p

    def close(self, keep: bool = True) -> Path | None:
        """Finish a streamed video (put in place; ``keep=False``: dropped, what was at its path
        stays) and free the renderer; returns the streamed path."""
        try:
            if self._writer is not None:
                t0 = time.perf_counter()
                self._writer.close()
                self.seconds += time.perf_counter() - t0
                self._writer = None
                if keep:
                    os.replace(self._part, self.path)
        finally:
            if self._part is not None:
                with contextlib.suppress(OSError):
                    self._part.unlink()
            self.renderer.close()
        return self.path

    def summary(self) -> dict:
        """What ``run.json`` records of the filming."""
        return {
            "frames": self.n_frames,
            "fps": self.fps,
            "wall_s": self.seconds,
            "renderer": self.gl_renderer,
            "software": is_software(self.gl_renderer),
        }

    def account(self, meta: dict) -> dict:
        """A run's ``run.json`` with the filming apart: ``wall_time_s`` and ``real_time_factor`` of
        the simulation alone, ``filming`` (:meth:`summary`)."""
        sim = max(float(meta["wall_time_s"]) - self.seconds, 1e-9)
        meta.update(wall_time_s=sim, real_time_factor=float(meta["duration_s"]) / sim, filming=self.summary())
        return meta

    def describe(self) -> str:
        """``91 frames in 6.2 s (2.0 s per second of video; llvmpipe ..., software)``"""
        per = self.seconds / (self.n_frames / self.fps) if self.n_frames else 0.0
        kind = "software" if is_software(self.gl_renderer) else "hardware"
        return (
            f"{self.n_frames} frames in {self.seconds:.1f} s ({per:.1f} s per second of video; "
            f"{self.gl_renderer}, {kind})"
        )


def _open_writer(p: Path, fps: float):
    import imageio.v2 as imageio

    if p.suffix.lower() == ".gif":
        return imageio.get_writer(p, mode="I", duration=1.0 / fps, loop=0)
    return imageio.get_writer(
        p, fps=fps, codec="libx264", quality=7, macro_block_size=8, output_params=["-preset", "veryfast"]
    )


def render_run(
    out: str | Path,
    *,
    body=None,
    task: str = "flat",
    duration: float = 2.0,
    excitation: np.ndarray | float | Callable | None = 0.2,
    seed: int = 0,
    fps: float = 30,
    width: int = 640,
    height: int = 360,
    camera: str = "cat/track",
    task_params: dict | None = None,
) -> Path:
    """Run the cat (:class:`FastCat`) and write a video (``.mp4``/``.gif``) or a ``.png``.

    ``excitation``: a constant, a (24,) vector, ``"random"`` (a new uniform [0, 0.5] draw every
    100 ms) or a callable ``f(t, sensors) -> (24,)``.  A ``.png`` shows the final state.
    """
    from .fastcat import FastCat

    out = Path(out)
    still = out.suffix.lower() in (".png", ".jpg", ".jpeg")
    if isinstance(excitation, str) and excitation != "random":
        raise ValueError("excitation must be a number, a vector, 'random' or a callable")
    cat = FastCat(body, task, **(task_params or {}))
    every = max(1, int(round(1.0 / (fps * cat.dt))))
    rec = Recorder(
        cat.model,
        width,
        height,
        camera,
        stream_to=None if still else out,
        fps=1.0 / (every * cat.dt),
        quality="full" if still else "auto",
    )
    rng = np.random.default_rng(seed)
    s = np.empty(cat.n_sensors)
    n_steps = int(round(duration / cat.dt))
    u = np.zeros(cat.n_muscles)
    done = False
    try:
        for k in range(n_steps):
            if callable(excitation):
                u[:] = excitation(cat.time, cat.read_sensors(s))
            elif isinstance(excitation, str):
                if k % 100 == 0:
                    u[:] = rng.uniform(0.0, 0.5, cat.n_muscles)
            else:
                u[:] = excitation if excitation is not None else 0.0
            cat.set_excitation(u)
            cat.step()
            if not still and k % every == 0:
                rec.frame(cat.data)
        if still:
            rec.frame(cat.data)
            rec.write(out)
        done = True
    finally:
        rec.close(keep=done)
    return out


def snapshot(
    out: str | Path,
    *,
    body=None,
    task: str = "flat",
    settle: float = 0.5,
    excitation: float = 0.2,
    width: int = 960,
    height: int = 540,
    camera: str = "cat/track",
    task_params: dict | None = None,
) -> Path:
    """A PNG of the cat after ``settle`` s of constant co-activation ``excitation``."""
    from .fastcat import FastCat

    cat = FastCat(body, task, **(task_params or {}))
    cat.set_excitation(np.full(cat.n_muscles, excitation))
    cat.step(int(round(settle / cat.dt)))
    rec = Recorder(cat.model, width, height, camera, quality="full")
    rec.frame(cat.data)
    p = rec.write(out)
    rec.close()
    return p


def leg_diagram(out: str | Path, spec=None) -> Path:
    """A labelled sagittal diagram of the fore and hind leg (segments, joints, muscle paths)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .builder import leg_geometry

    spec = spec if spec is not None else load_body()
    fig, axes = plt.subplots(1, 2, figsize=(10, 6.8))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, lt in zip(axes, ("fore", "hind")):
        geo = leg_geometry(spec, lt)
        ls = spec.legs[lt]
        for s in ls.segments:
            (x0, z0), (x1, z1) = geo["ends"][s.name]
            ax.plot(
                [x0 * 1e3, x1 * 1e3],
                [z0 * 1e3, z1 * 1e3],
                color="0.55",
                lw=7,
                solid_capstyle="round",
                zorder=1,
            )
            ax.annotate(
                s.name,
                ((x0 + x1) * 500, (z0 + z1) * 500),
                xytext=(-38, 0),
                textcoords="offset points",
                color="0.35",
                fontsize=8,
            )
        for j, (x, z) in geo["joints"].items():
            ax.plot(x * 1e3, z * 1e3, "o", color="k", ms=6, zorder=3)
            ax.annotate(
                j, (x * 1e3, z * 1e3), xytext=(6, 4), textcoords="offset points", fontsize=9, weight="bold"
            )
        fx, fz = geo["foot"]
        ax.add_patch(plt.Circle((fx * 1e3, fz * 1e3), ls.foot.radius * 1e3, color="0.3"))
        for k, m in enumerate(ls.muscles):
            pts = np.array([geo["sites"][s] for s in m.path]) * 1e3
            c = colors[k % len(colors)]
            ax.plot(
                pts[:, 0],
                pts[:, 1],
                "-",
                color=c,
                lw=2,
                zorder=2,
                label=f"{m.name}: " + ", ".join(f"{j} {a}" for j, a in m.acts.items()),
            )
            ax.plot(pts[:, 0], pts[:, 1], ".", color=c, ms=7, zorder=2)
        ax.set_aspect("equal")
        ax.set_title(f"{lt} leg (left side view, x forward), standing posture")
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("z (mm), from the proximal joint")
        ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=1)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    p = Path(out)
    p.parent.mkdir(parents=True, exist_ok=True)
    save_figure(fig, p, dpi=110)
    plt.close(fig)
    return p
