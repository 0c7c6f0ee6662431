"""Which OpenGL renders the frames, and what a frame may cost on it.

``MUJOCO_GL=egl`` (what :mod:`neurodsl.body` picks without a display) renders on the GPU where
there is one with an EGL driver — MuJoCo's EGL backend prefers such a device — and otherwise on
Mesa's software rasteriser (llvmpipe).  On a software renderer most of a frame's time goes to the
4x multisampling of the model's ``visual/quality`` and to the vertices of its curved geoms (each
drawn once per shadow pass): a video there is rendered without multisampling, with a 1024-pixel
shadow map and geoms of 10 slices and 5 stacks (:data:`SOFTWARE_QUALITY`; a fifth of the time per
frame; the edges are a little harder, the shadows kept), a GPU renders with the model's own
settings.  ``quality="full"`` keeps them anywhere (the still figures of the docs).
"""

from __future__ import annotations

__all__ = ["make_renderer", "renderer_name", "is_software", "SOFTWARE_QUALITY"]

#: the words of a software OpenGL's renderer string
SOFTWARE = ("llvmpipe", "softpipe", "swrast", "software", "osmesa")
#: a software renderer's ``visual/quality`` for videos, each at most this (the model's own are restored
#: after): no multisampling, a 1024-pixel shadow map, curved geoms of 10 slices and 5 stacks
SOFTWARE_QUALITY = {"offsamples": 0, "shadowsize": 1024, "numslices": 10, "numstacks": 5}

_NAME: str | None = None  # this process's OpenGL renderer, once a context has been made


def renderer_name() -> str:
    """The renderer string of the current OpenGL context (``"unknown"`` if it cannot be read)."""
    try:
        from OpenGL import GL

        v = GL.glGetString(GL.GL_RENDERER)
    except Exception:  # no PyOpenGL, or a context PyOpenGL cannot reach
        return "unknown"
    return v.decode(errors="replace") if isinstance(v, bytes) else str(v or "unknown")


def is_software(name: str) -> bool:
    return any(s in name.lower() for s in SOFTWARE)


def _saved(q) -> dict:
    return {k: getattr(q, k) for k in SOFTWARE_QUALITY}


def _lowered(q) -> None:
    for k, v in SOFTWARE_QUALITY.items():
        setattr(q, k, min(getattr(q, k), v))


def make_renderer(model, width: int, height: int, quality: str = "auto"):
    """``(mujoco.Renderer, renderer name)`` for ``model``; ``quality="auto"`` on a software OpenGL:
    with :data:`SOFTWARE_QUALITY` (see the module doc)."""
    import mujoco

    global _NAME
    q = model.vis.quality
    saved = _saved(q)
    try:
        # the first renderer of a process is made with less (most headless machines render in
        # software), and made again with the model's settings if the OpenGL is a GPU's
        if quality == "auto" and (_NAME is None or is_software(_NAME)):
            _lowered(q)
        r = mujoco.Renderer(model, height=height, width=width)
        if _NAME is None:
            _NAME = renderer_name()
            if quality == "auto" and not is_software(_NAME):
                r.close()
                for k, v in saved.items():
                    setattr(q, k, v)
                r = mujoco.Renderer(model, height=height, width=width)
    finally:
        for k, v in saved.items():
            setattr(q, k, v)
    return r, _NAME
