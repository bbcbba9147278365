"""Renderers from any thread: serialized calls, the context current on the calling thread,
lc.render safe from workers, and a clear error after release()."""

from __future__ import annotations

import threading

import numpy as np
import pytest

import luciole as lc
from luciole.errors import RendererReleasedError, ValidationError

W, H = 16, 12
THREADS, FRAMES = 4, 200


def sweep_scene():
    scene = lc.Scene(background=(0.1, 0.1, 0.1))
    scene.add(lc.Mesh(lc.geometry.sphere(segments=16, rings=8), lc.materials.PEARL))
    light = scene.add(lc.PointLight(diffuse=2.0, linear=0.5))
    for t, x in enumerate([3.0, -3.0, 3.0]):
        light.add_keyframe(float(t), translation=(x, 0.0, 2.0))
    return scene, lc.PerspectiveCamera(position=(0.0, 0.0, 4.0))


def times_of(thread: int) -> list[float]:
    """A different time per frame and per thread, so a frame of another thread would show."""
    return [((thread * FRAMES + k) % 97) / 48.5 for k in range(FRAMES)]


def run_threads(work) -> list:
    results, errors = [None] * THREADS, []

    def target(index):
        try:
            results[index] = work(index)
        except BaseException as exc:  # reported below, on the test's thread
            errors.append(exc)

    threads = [threading.Thread(target=target, args=(i,)) for i in range(THREADS)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(timeout=300)
    assert not errors, errors
    return results


@pytest.fixture(scope="module")
def expected():
    """Every (time -> image) the threads will ask for, rendered on this thread alone."""
    scene, camera = sweep_scene()
    with lc.Renderer(W, H) as renderer:
        wanted = sorted({t for i in range(THREADS) for t in times_of(i)})
        return {t: renderer.render(scene, camera, time=t) for t in wanted}


def test_four_threads_share_one_renderer(expected):
    scene, camera = sweep_scene()
    with lc.Renderer(W, H) as shared:
        shared.render(scene, camera, time=0.0)  # first used on this thread

        def work(index):
            return [(t, shared.render(scene, camera, time=t)) for t in times_of(index)]

        results = run_threads(work)
    wrong = [(i, t) for i, frames in enumerate(results) for t, image in frames
             if not np.array_equal(image, expected[t])]  # fmt: skip
    assert not wrong, f"{len(wrong)} of {THREADS * FRAMES} frames differ, e.g. {wrong[:3]}"


def test_lc_render_from_four_threads_after_one_call_here(expected):
    scene, camera = sweep_scene()
    here = times_of(0)[24]
    assert np.array_equal(lc.render(scene, camera, W, H, time=here), expected[here])

    def work(index):
        return [(t, lc.render(scene, camera, W, H, time=t)) for t in times_of(index)[:50]]

    results = run_threads(work)
    assert all(np.array_equal(image, expected[t]) for frames in results for t, image in frames)
    assert np.array_equal(lc.render(scene, camera, W, H, time=here), expected[here])  # again


def test_lc_render_of_other_sizes_from_threads_at_once():
    scene, camera = sweep_scene()
    sizes = [(16, 12), (20, 10), (8, 8), (24, 18)]
    alone = {size: lc.render(scene, camera, *size, time=1.0) for size in sizes}
    results = run_threads(lambda i: [lc.render(scene, camera, *sizes[i], time=1.0)
                                     for _ in range(20)])  # fmt: skip
    for i, images in enumerate(results):
        assert all(np.array_equal(image, alone[sizes[i]]) for image in images)


def test_a_released_renderer_says_so():
    scene, camera = sweep_scene()
    renderer = lc.Renderer(W, H)
    renderer.release()
    renderer.release()  # again: nothing to do
    assert renderer.released
    for call in (lambda: renderer.render(scene, camera), renderer.read,
                 lambda: renderer.resize(8, 8), lambda: renderer.draw(scene, camera)):  # fmt: skip
        with pytest.raises(RendererReleasedError, match="this Renderer was released"):
            call()
    with lc.Renderer(W, H) as scoped:
        scoped.render(scene, camera)
    with pytest.raises(RendererReleasedError, match="with block"):
        scoped.render(scene, camera)


def test_a_borrowed_context_stays_usable_after_a_call(make_renderer, gl_context):
    scene, camera = sweep_scene()
    renderer = make_renderer(W, H)
    renderer.render(scene, camera)
    texture = gl_context.texture((2, 2), 3, data=bytes(range(12)))  # still current here
    assert texture.read() == bytes(range(12))
    texture.release()


def refuse_framebuffers(monkeypatch):
    import moderngl

    from luciole.gl import renderer as module

    def refuse(*args, **kwargs):
        raise moderngl.Error("the framebuffer is not complete (INCOMPLETE_ATTACHMENT)")

    monkeypatch.setattr(module, "SceneTarget", refuse)


def test_a_framebuffer_the_driver_refuses_is_explained(monkeypatch, tmp_path):
    """What llvmpipe answers to 12000 x 12000 with 4 samples, without allocating it here."""
    refuse_framebuffers(monkeypatch)
    message = r"render size: 64 x 48 with 4 samples needs about 0.0 GB .* could not allocate"
    with pytest.raises(ValidationError, match=message):
        lc.Renderer(64, 48, samples=4)
    from typer.testing import CliRunner

    from cli_helpers import flat, run_cli, write_scene

    scene = write_scene(tmp_path, "s.toml", '[[node]]\ntype = "group"\n')
    result = run_cli(CliRunner(), "render", scene, "-o", tmp_path / "x.png",
                     "--size", "12000x12000", "--samples", "4")  # fmt: skip
    assert result.exit_code == 1
    assert "12000 x 12000 with 4 samples needs about 5.8 GB" in flat(result.output)


def test_driver_limits_are_checked_before_allocating():
    from luciole.gl.context import check_target

    class SmallDriver:
        info = {"GL_MAX_TEXTURE_SIZE": 4096, "GL_MAX_RENDERBUFFER_SIZE": 2048,
                "GL_MAX_VIEWPORT_DIMS": (8192, 8192)}  # fmt: skip

    check_target(SmallDriver(), 3000, 100, 0)
    with pytest.raises(ValidationError, match=r"3000 x 100 .*GL_MAX_RENDERBUFFER_SIZE = 2048"):
        check_target(SmallDriver(), 3000, 100, 4)
    with pytest.raises(ValidationError, match=r"GL_MAX_TEXTURE_SIZE = 4096"):
        check_target(SmallDriver(), 100, 5000, 0)


def test_an_export_resized_beyond_the_driver_is_explained(monkeypatch, tmp_path):
    from luciole.io.export import export_video

    scene, camera = sweep_scene()
    with lc.Renderer(W, H, samples=2) as renderer:
        refuse_framebuffers(monkeypatch)
        with pytest.raises(ValidationError, match=r"render size: 640 x 480 with 2 samples"):
            export_video(scene, camera, tmp_path / "x.mp4", duration=1.0, width=640, height=480,
                         renderer=renderer)  # fmt: skip
    assert not list(tmp_path.iterdir())


def test_a_software_framebuffer_larger_than_free_memory_is_refused(monkeypatch):
    from luciole.gl import context

    class Llvmpipe:
        info = {"GL_MAX_TEXTURE_SIZE": 16384, "GL_MAX_RENDERBUFFER_SIZE": 16384,
                "GL_RENDERER": "llvmpipe (LLVM 15.0.6, 256 bits)"}  # fmt: skip

    monkeypatch.setattr(context, "available_memory", lambda: 2 * 10**9)
    context.check_target(Llvmpipe(), 4000, 4000, 4)  # 0.6 GB
    with pytest.raises(ValidationError, match=r"12000 x 12000 with 4 samples needs about 5.8 GB"
                                              r" .*more than the 2.0 GB available"):  # fmt: skip
        context.check_target(Llvmpipe(), 12000, 12000, 4)


def test_a_refused_resize_keeps_the_renderer_at_its_old_size(monkeypatch):
    scene, camera = sweep_scene()
    with lc.Renderer(W, H) as renderer:
        before = renderer.render(scene, camera)
        with monkeypatch.context() as patched:
            refuse_framebuffers(patched)
            with pytest.raises(lc.errors.ContextError, match="not complete"):
                renderer.resize(W * 2, H * 2)
        assert renderer.size == (W, H)
        np.testing.assert_array_equal(renderer.render(scene, camera), before)


def test_two_renderers_animating_one_scene_at_once_each_draw_their_own_time(expected):
    # Each renderer's lock serializes its own calls only; the scene is held for each frame,
    # so one thread's evaluation cannot land between another's evaluation and its draw.
    scene, camera = sweep_scene()
    renderers = [lc.Renderer(W, H) for _ in range(THREADS)]
    try:

        def work(index):
            renderer = renderers[index]
            return [(t, renderer.render(scene, camera, time=t)) for t in times_of(index)[:60]]

        results = run_threads(work)
    finally:
        for renderer in renderers:
            renderer.release()
    wrong = [(i, t) for i, frames in enumerate(results) for t, image in frames
             if not np.array_equal(image, expected[t])]  # fmt: skip
    assert not wrong, f"{len(wrong)} of {THREADS * 60} frames differ, e.g. {wrong[:3]}"
