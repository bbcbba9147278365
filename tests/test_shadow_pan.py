"""No shimmer: a slow camera pan moves a directional shadow's edges with the pan, nothing more.

A top-down orthographic camera pans along +x one pixel a frame over a floor with a post
casting a directional shadow. The floor is fixed in the world, so frame ``n`` is frame 0
moved ``n`` pixels left; the shadow (where the lit and unlit frames differ by more than
half the full shadow) must move the same. A small map (64 texels, about 1.5 pixels each)
with a hard edge makes any sub-texel slide of the cascade's fit visible: an unsnapped fit
slides the edges by up to half a texel every frame (it moves almost every edge pixel here).
"""

from __future__ import annotations

import numpy as np

import luciole as lc

WIDTH, HEIGHT, VIEW_HEIGHT = 96, 64, 8.0
PIXEL = VIEW_HEIGHT / HEIGHT  # world units per pixel


def _scene(cast: bool):
    scene = lc.Scene(background=0.0)
    scene.add(lc.Mesh(lc.geometry.plane(30.0, 30.0), lc.materials.PEARL))
    scene.add(lc.Mesh(lc.geometry.box(0.7, 3.0, 1.9), lc.materials.PEARL, translation=(0, 1.5, 0)))
    shadow = lc.Shadow(map_size=64, softness=0.0)
    scene.add(lc.DirectionalLight(direction=(-0.9, -1.0, 0.35), diffuse=0.8, specular=0.0,
                                  cast_shadow=cast, shadow=shadow))  # fmt: skip
    return scene


def _frames(make_renderer, cast: bool, count: int) -> list[np.ndarray]:
    renderer = make_renderer(WIDTH, HEIGHT)
    scene = _scene(cast)
    frames = []
    for n in range(count):
        x = -2.0 + n * PIXEL
        camera = lc.OrthographicCamera(height=VIEW_HEIGHT, position=(x, 10.0, 0.0),
                                       target=(x, 0.0, 0.0), up=(0.0, 0.0, -1.0))  # fmt: skip
        frames.append(renderer.render(scene, camera).astype(int).sum(axis=2))
    return frames


def test_a_slow_camera_pan_moves_shadow_edges_with_the_pan_only(make_renderer):
    count = 16
    lit, shadowed = _frames(make_renderer, False, count), _frames(make_renderer, True, count)
    darkening = [a - b for a, b in zip(lit, shadowed, strict=True)]
    full = max(d.max() for d in darkening)
    assert full > 200  # the shadow is there
    masks = [d > full / 2 for d in darkening]
    first = masks[0]
    assert 0.02 < first.mean() < 0.5
    for n, mask in enumerate(masks[1:], start=1):
        # Frame n's column c shows what frame 0's column c + n showed.
        moved = mask[:, : WIDTH - n] != first[:, n:]
        edges = (first[:, n + 1 :] != first[:, n:-1]).sum()  # edge pixels in the overlap
        assert moved.sum() <= 0.1 * edges, f"frame {n}: {moved.sum()} of {edges} edge pixels"
