"""benchmarks/peers.py: each installed peer renders a tiny lit scene, the right way up.

A peer that is not installed (the ``bench`` extra, or pygfx's Vulkan driver) is skipped
with the reason :func:`peers.available_peers` gives.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

import luciole as lc

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "benchmarks"))

from peer_scene import describe_frame  # noqa: E402
from peer_shadows import camera_poses, time_pygfx_shadows  # noqa: E402
from peers import PEERS, available_peers, open_peer  # noqa: E402

WIDTH, HEIGHT = 64, 48
BACKGROUND = round(0.8 * 255)


def tiny_scene(geometry=None):
    """A sphere up and to the left of the view's centre, lit from the front right."""
    scene = lc.Scene(background=0.8)
    sphere = geometry or lc.geometry.sphere(0.5)
    scene.add(lc.Mesh(sphere, lc.materials.RUBY, translation=(-0.7, 0.5, -4.0)))
    scene.add(lc.PointLight(position=(1.0, 1.0, 0.0), diffuse=1.0, specular=1.0))
    camera = lc.PerspectiveCamera(fov=45.0, position=(0, 0, 0), target=(0, 0, -1))
    return scene, camera


def test_description_shares_geometry_and_keeps_lights():
    scene, camera = tiny_scene()
    sphere = lc.geometry.sphere(0.5)
    for x in (-1.0, 1.0):
        scene.add(lc.Mesh(sphere, lc.materials.GOLD, translation=(x, 0, -5)))
    scene.add(lc.SpotLight(position=(0, 3, -4), direction=(0, -1, 0), inner_angle=10,
                           outer_angle=20, linear=0.5))  # fmt: skip
    described = describe_frame(scene, camera, WIDTH, HEIGHT)
    assert len(described.meshes) == 3
    assert len(described.geometries) == 2  # the two gold spheres share one
    assert [light.kind for light in described.lights] == ["point", "spot"]
    spot = described.lights[1]
    assert (spot.inner_angle, spot.outer_angle, spot.attenuation) == (10, 20, (1, 0.5, 0))
    np.testing.assert_allclose(spot.direction, (0, -1, 0), atol=1e-12)
    assert described.size == (WIDTH, HEIGHT)
    assert described.camera.fov == 45.0


@pytest.mark.parametrize("name", list(PEERS))
def test_peer_renders_lit_sphere_upright(name):
    peer = available_peers()[name]
    if isinstance(peer, str):
        pytest.skip(peer)
    scene, camera = tiny_scene()
    handle = open_peer(name, describe_frame(scene, camera, WIDTH, HEIGHT))
    try:
        image = handle.render()
        times = handle.time_frames(2)
    finally:
        handle.release()
    assert image.shape == (HEIGHT, WIDTH, 3) and image.dtype == np.uint8
    assert len(times) == 2 and all(t > 0 for t in times)
    corners = image[[0, 0, -1, -1], [0, -1, 0, -1]]
    assert np.all(np.abs(corners.astype(int) - BACKGROUND) <= 2), corners
    foreground = np.abs(image.astype(int) - BACKGROUND).max(axis=2) > 20
    assert foreground.mean() > 0.03, "nothing but background"
    rows, columns = np.nonzero(foreground)
    # Row 0 is the top: the sphere sits up and to the left.
    assert rows.mean() < HEIGHT / 2 and columns.mean() < WIDTH / 2, (rows.mean(), columns.mean())
    assert image[foreground].max() > 60, "the sphere is there but unlit"


def test_pygfx_casts_the_shadows_luciole_asks_for():
    """With ``cast_shadow`` on the light, pygfx's own shadow map darkens the floor under the
    sphere (the light straight above it) and nowhere else much."""
    peer = available_peers()["pygfx"]
    if isinstance(peer, str):
        pytest.skip(peer)
    scene = lc.Scene(background=0.8)
    scene.add(lc.Mesh(lc.geometry.plane(8, 8), lc.PhongMaterial(0.1, 0.8, 0.0)))
    scene.add(lc.Mesh(lc.geometry.sphere(0.8), lc.materials.RUBY, translation=(0, 1.2, 0)))
    scene.add(lc.DirectionalLight(direction=(0, -1, 0), diffuse=0.8))
    camera = lc.PerspectiveCamera(45, position=(0, 6, 7), target=(0, 0, 0))
    described = describe_frame(scene, camera, WIDTH, HEIGHT)
    assert not described.shadows and described.meshes[0].receive_shadow
    reason = time_pygfx_shadows(scene, camera, WIDTH, HEIGHT)
    assert "no shadow-casting light" in reason
    scene.lights()[0].cast_shadow = True  # for the benchmark's rows below
    handle = open_peer("pygfx", described)
    try:
        images = [handle.render().astype(int)]
        described.lights[0].cast_shadow = True
        handle.load(described)
        images.append(handle.render().astype(int))
        # The benchmark's rows (on this worker): both scenes, then the camera moving.
        rows = time_pygfx_shadows(scene, camera, WIDTH, HEIGHT, poses=camera_poses(camera, 3),
                                  frames=2, rounds=1, handle=handle)  # fmt: skip
    finally:
        handle.release()
    assert list(rows) == ["no shadow", "shadowed"], rows
    assert [len(v) for v in rows.values()] == [2, 2]
    assert all(t > 0 for v in rows.values() for t in v)
    darker = (images[0] - images[1]).max(axis=2) > 30
    assert 0.01 < darker.mean() < 0.2, darker.mean()
    rows, columns = np.nonzero(darker)
    # The shadow falls below the sphere, near the middle column.
    assert abs(columns.mean() - WIDTH / 2) < 4, columns.mean()
