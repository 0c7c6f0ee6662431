"""Filming (issue 20, newcomer list): a video is rendered at its frame rate only, with less on a
software OpenGL (the model's own settings restored), written whole or not at all, and a run's
real-time factor is the simulation's, the filming reported apart (``run --video`` cost ~11 s per
second of video and then reported "real-time factor 0.47")."""

import json
import time

import numpy as np
import pytest
from conftest import ROOT

from neurodsl.cli import main

HABU = ROOT / "networks" / "habu2019_cat.yaml"


def test_run_video_films_at_the_frame_rate_and_times_the_simulation_apart(tmp_path, capsys):
    out, video = tmp_path / "walk", tmp_path / "walk" / "walk.mp4"
    main(["run", str(HABU), "--task", "flat", "--duration", "1", "--out", str(out), "--video", str(video)])
    line = capsys.readouterr().out
    meta = json.loads((out / "run.json").read_text())
    film = meta["filming"]
    assert film["frames"] in (30, 31) and film["fps"] == pytest.approx(1000 / 33)  # not 1000 frames
    assert film["wall_s"] > 0 and film["renderer"]
    assert meta["real_time_factor"] == pytest.approx(meta["duration_s"] / meta["wall_time_s"])
    assert (
        f"{meta['real_time_factor']:.1f}x real time" in line
        and "filmed" in line
        and "filming included" not in line
    )
    assert video.stat().st_size > 10_000
    assert sorted(p.name for p in out.iterdir()) == ["run.json", "traces.npz", "walk.mp4"]  # no part file


def test_a_video_is_put_in_place_whole_or_not_at_all(tmp_path):
    from neurodsl.body.fastcat import FastCat
    from neurodsl.body.render import Recorder

    cat = FastCat()
    target = tmp_path / "v.mp4"
    target.write_bytes(b"the old video")
    rec = Recorder(cat.model, width=160, height=96, stream_to=target)
    for _ in range(5):
        cat.step(33)
        rec.frame(cat.data)
    assert target.read_bytes() == b"the old video"  # streamed into a part file beside it
    rec.close(keep=False)  # a failed run: dropped
    assert target.read_bytes() == b"the old video" and sorted(p.name for p in tmp_path.iterdir()) == ["v.mp4"]
    rec = Recorder(cat.model, width=160, height=96, stream_to=target)
    rec.frame(cat.data)
    rec.close()
    assert target.stat().st_size > 1000 and sorted(p.name for p in tmp_path.iterdir()) == ["v.mp4"]


def test_a_software_opengl_renders_with_less_and_the_model_keeps_its_settings():
    from neurodsl.body import glinfo
    from neurodsl.body.fastcat import FastCat
    from neurodsl.body.render import Recorder

    cat = FastCat()
    q = cat.model.vis.quality
    before = {k: getattr(q, k) for k in glinfo.SOFTWARE_QUALITY}
    rec = Recorder(cat.model, width=160, height=96)
    assert {k: getattr(q, k) for k in glinfo.SOFTWARE_QUALITY} == before
    assert rec.gl_renderer != "unknown"
    fast = rec.frame(cat.data)
    full = Recorder(cat.model, width=160, height=96, quality="full")
    sharp = full.frame(cat.data)
    assert (
        fast.shape == sharp.shape and np.abs(fast.astype(float) - sharp.astype(float)).mean() < 8
    )  # the same picture
    rec.close()
    full.close()
    assert glinfo.is_software("llvmpipe (LLVM 15.0.6, 256 bits)") and not glinfo.is_software(
        "NVIDIA GeForce RTX"
    )


@pytest.mark.benchmark
def test_filming_on_a_software_opengl_is_five_times_cheaper_than_at_full_quality():
    """Per frame at 640x360 on llvmpipe: the model's own settings (4x multisampling, 28 slices)
    against a video's (run with ``-m benchmark``; the numbers of docs/design/performance.md)."""
    from neurodsl.body import glinfo
    from neurodsl.body.fastcat import FastCat
    from neurodsl.body.render import Recorder

    cat = FastCat()
    cat.step(300)
    times = {}
    for quality in ("full", "auto"):
        rec = Recorder(cat.model, quality=quality)
        rec.frame(cat.data)
        t0 = time.perf_counter()
        for _ in range(20):
            rec.frame(cat.data)
        times[quality] = (time.perf_counter() - t0) / 20
        rec.close()
    if not glinfo.is_software(rec.gl_renderer):
        pytest.skip(f"a hardware renderer ({rec.gl_renderer}) renders with the model's own settings")
    assert times["full"] / times["auto"] >= 4.0, times
