"""Depth, normal, id and position outputs, and pick, against closed-form geometry.

Each pixel's ray goes through its centre (the data outputs are single-sampled); planes and
spheres are intersected analytically. Depth is the distance along the view axis in scene
units: each depth test also checks that the ray length and the NDC depth, two plausible
mistakes, would fail the same tolerance.
"""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from luciole.render.surface_outputs import BACKGROUND_DEPTH, OUTPUT_NAMES

W, H = 96, 64
DEPTH_RTOL = 1e-4


def pixel_rays(camera, width=W, height=H):
    """World-space origin and unit direction of the ray through each pixel centre (row 0 at
    the top), from the camera's own matrices."""
    view = camera.view_matrix
    projection = camera.projection_matrix(width / height)
    inverse = np.linalg.inv(projection @ view)
    cols, rows = np.meshgrid(np.arange(width) + 0.5, np.arange(height) + 0.5)
    ndc_x, ndc_y = cols / width * 2 - 1, 1 - rows / height * 2

    def unproject(z):
        clip = np.stack([ndc_x, ndc_y, np.full_like(ndc_x, z), np.ones_like(ndc_x)], -1)
        world = clip @ inverse.T
        return world[..., :3] / world[..., 3:]

    near, far = unproject(-1.0), unproject(1.0)
    direction = far - near
    return near, direction / np.linalg.norm(direction, axis=-1, keepdims=True)


def view_depth(camera, points):
    view = camera.view_matrix
    return -(points @ view[2, :3] + view[2, 3])


def hit_plane(origin, direction, point, normal):
    t = ((np.asarray(point) - origin) @ normal) / (direction @ normal)
    return np.where(t > 0, t, np.inf)


def hit_sphere(origin, direction, centre, radius):
    oc = origin - np.asarray(centre)
    b = np.sum(oc * direction, -1)
    disc = b * b - (np.sum(oc * oc, -1) - radius * radius)
    t = -b - np.sqrt(np.maximum(disc, 0.0))
    return np.where(disc > 0, t, np.inf)


def interior(mask, margin=1):
    """Pixels of ``mask`` at least ``margin`` pixels away from its edge (no silhouettes)."""
    mask = np.asarray(mask, bool)
    for _ in range(margin):
        padded = np.pad(mask, 1, constant_values=False)
        mask = (mask & padded[:-2, 1:-1] & padded[2:, 1:-1] & padded[1:-1, :-2]
                & padded[1:-1, 2:])  # fmt: skip
    return mask


@pytest.fixture(scope="module")
def renderer():
    with lc.Renderer(W, H) as r:
        yield r


def floor_scene():
    scene = lc.Scene(background=(0.1, 0.2, 0.3))
    floor = scene.add(lc.Mesh(lc.geometry.plane(40.0, 40.0), name="floor", object_id=7))
    floor.translation = (0.0, -1.0, 0.0)
    scene.add(lc.DirectionalLight(direction=(0.3, -1, -0.2)))
    return scene, floor


@pytest.mark.parametrize(
    "camera",
    [
        lc.PerspectiveCamera(fov=50.0, position=(0.5, 2.0, 6.0), target=(0, -1, 0)),
        lc.OrthographicCamera(height=6.0, position=(1.0, 3.0, 5.0), target=(0, -1, 0)),
    ],
    ids=["perspective", "orthographic"],
)
def test_depth_of_a_tilted_floor_is_the_view_axis_distance(renderer, camera):
    scene, floor = floor_scene()
    out = renderer.render(scene, camera, outputs=("depth", "id", "normal", "position"))
    origin, direction = pixel_rays(camera)
    t = hit_plane(origin, direction, (0, -1, 0), np.array([0.0, 1.0, 0.0]))
    points = origin + np.where(np.isfinite(t), t, 0)[..., None] * direction
    hit = np.isfinite(t) & np.all(np.abs(points[..., [0, 2]]) < 20.0, axis=-1)  # 40 x 40
    expected = np.where(hit, view_depth(camera, np.where(hit[..., None], points, 0)), np.inf)
    inside = interior(hit)
    assert inside.sum() > W * H // 4
    depth = out["depth"]
    assert depth.dtype == np.float32 and depth.shape == (H, W)
    np.testing.assert_allclose(depth[inside], expected[inside], rtol=DEPTH_RTOL)
    assert np.all(depth[~hit & interior(~hit)] == BACKGROUND_DEPTH)
    np.testing.assert_array_equal(out["id"][inside], 7)
    np.testing.assert_array_equal(out["id"][interior(~hit)], 0)
    np.testing.assert_allclose(out["normal"][inside], np.broadcast_to([0, 1, 0], (inside.sum(), 3)),
                               atol=1e-6)  # fmt: skip
    scale = np.abs(points[inside]).max()
    np.testing.assert_allclose(out["position"][inside], points[inside], atol=1e-5 * scale)
    # The tolerance tells the right quantity from its plausible mistakes.
    if isinstance(camera, lc.PerspectiveCamera):
        ray_length = t[inside]
        assert not np.allclose(depth[inside], ray_length, rtol=DEPTH_RTOL)
    clip = (
        np.c_[points[inside], np.ones(inside.sum())]
        @ (camera.projection_matrix(W / H) @ camera.view_matrix).T
    )
    assert not np.allclose(depth[inside], clip[:, 2] / clip[:, 3], rtol=DEPTH_RTOL)


def sphere_scene(segments=128, rings=64):
    scene = lc.Scene(background=(0.0, 0.0, 0.0))
    ball = scene.add(lc.Mesh(lc.geometry.sphere(1.0, segments, rings), name="ball",
                             translation=(0.4, 0.2, -1.0)))  # fmt: skip
    box = scene.add(lc.Mesh(lc.geometry.box(1.0, 1.0, 1.0), name="box",
                            translation=(-1.4, -0.3, 0.5)))  # fmt: skip
    scene.add(lc.PointLight(position=(2, 3, 4)))
    return scene, ball, box


def test_sphere_depth_normal_and_ids_match_the_analytic_sphere(renderer):
    scene, ball, box = sphere_scene()
    ball.object_id, box.object_id = 41, 1234567  # beyond 16 bits: the array is uint32
    camera = lc.PerspectiveCamera(fov=45.0, position=(0, 0, 6), target=(0, 0, 0))
    out = renderer.render(scene, camera, outputs=("id", "depth", "normal"))
    assert out["id"].dtype == np.uint32
    origin, direction = pixel_rays(camera)
    t = hit_sphere(origin, direction, (0.4, 0.2, -1.0), 1.0)
    on_ball = np.isfinite(t)
    inside = interior(on_ball, 2) & (out["id"] != 1234567) & interior(out["id"] != 1234567, 2)
    assert inside.sum() > 200
    np.testing.assert_array_equal(out["id"][inside], 41)
    np.testing.assert_array_equal(out["id"][interior(out["id"] == 1234567, 1)], 1234567)
    assert (out["id"] == 1234567).sum() > 100
    points = origin + t[..., None] * direction
    # A 128 x 64 sphere is within 1 - cos(pi / 64) = 1.2e-3 of the true one, radially.
    expected = view_depth(camera, points[inside])
    np.testing.assert_allclose(out["depth"][inside], expected, rtol=3e-4)
    analytic = points[inside] - np.array([0.4, 0.2, -1.0])
    cosines = np.sum(out["normal"][inside] * analytic, -1)
    assert cosines.min() > np.cos(np.radians(1.0))
    np.testing.assert_allclose(np.linalg.norm(out["normal"][inside], axis=-1), 1.0, atol=1e-6)
    background = interior(~on_ball & (out["id"] == 0), 1)
    assert np.all(out["normal"][background] == 0.0)


def test_outputs_are_single_sampled_and_leave_the_colour_unchanged():
    scene, ball, box = sphere_scene(48, 24)
    camera = lc.PerspectiveCamera(fov=45.0, position=(0, 0, 6), target=(0, 0, 0))
    names = ("color", "depth", "normal", "id", "position")
    with lc.Renderer(W, H) as plain, lc.Renderer(W, H, samples=4, colorspace="srgb") as msaa:
        one = plain.render(scene, camera, outputs=names)
        four = msaa.render(scene, camera, outputs=names)
        assert list(four) == list(names)
        np.testing.assert_array_equal(one["color"], plain.render(scene, camera))
        np.testing.assert_array_equal(four["color"], msaa.render(scene, camera))
        assert not np.array_equal(one["color"], four["color"])
        for name in names[1:]:  # exact per pixel: no average across silhouettes
            np.testing.assert_array_equal(one[name], four[name], err_msg=name)
        only = msaa.render(scene, camera, outputs=["id"])
        assert list(only) == ["id"]
        np.testing.assert_array_equal(only["id"], one["id"])


def test_outputs_ignore_post_effects(renderer):
    scene, ball, box = sphere_scene(48, 24)
    camera = lc.PerspectiveCamera(fov=45.0, position=(0, 0, 6), target=(0, 0, 0))
    names = ("depth", "normal", "id")
    plain = renderer.render(scene, camera, outputs=names)
    ball.outline = lc.Outline(color=(1, 0, 0), width=3.0)
    scene.fog = lc.Fog("linear", near=2.0, far=9.0)
    styled = renderer.render(scene, camera, outputs=("color", *names))
    assert not np.array_equal(styled["color"], renderer.render(sphere_scene(48, 24)[0], camera))
    for name in names:
        np.testing.assert_array_equal(styled[name], plain[name], err_msg=name)


def test_render_function_and_scene_time(renderer):
    scene, ball, box = sphere_scene(32, 16)
    ball.add_keyframe(0.0, translation=(-2.0, 0.0, 0.0))
    ball.add_keyframe(1.0, translation=(2.0, 0.0, 0.0))
    camera = lc.PerspectiveCamera(fov=45.0, position=(0, 0, 6), target=(0, 0, 0))
    out = lc.render(scene, camera, W, H, time=0.5, outputs="color,id")
    assert list(out) == ["color", "id"]
    np.testing.assert_array_equal(out["color"], lc.render(scene, camera, W, H, time=0.5))
    at_end = lc.render(scene, camera, W, H, time=1.0, outputs=("id",))["id"]
    assert not np.array_equal(out["id"], at_end)


@pytest.mark.parametrize(
    "outputs, message",
    [
        (("depth", "zbuffer"), "unknown output 'zbuffer'"),
        (("id", "id"), "id asked for twice"),
        ((), "at least one"),
        (5, "expected names"),
    ],
)
def test_bad_outputs_are_refused(renderer, outputs, message):
    scene, *_ = sphere_scene(16, 8)
    with pytest.raises(lc.ValidationError, match=message):
        renderer.render(scene, lc.PerspectiveCamera(position=(0, 0, 6)), outputs=outputs)
    assert set(OUTPUT_NAMES) >= {"color", "depth", "normal", "id"}


def test_pick_agrees_with_the_id_output_and_the_image_convention(renderer):
    scene, ball, box = sphere_scene(48, 24)
    camera = lc.PerspectiveCamera(fov=45.0, position=(0, 0, 6), target=(0, 0, 0))
    out = renderer.render(scene, camera, outputs=("color", "id", "position", "depth"))
    rng = np.random.default_rng(3)
    for x, y in zip(rng.integers(0, W, 40), rng.integers(0, H, 40), strict=True):
        hit = renderer.pick(int(x), int(y))
        if out["id"][y, x] == 0:
            assert hit is None
            continue
        assert hit.mesh is (ball if out["id"][y, x] == ball.object_id else box)
        assert hit.object_id == out["id"][y, x] and hit.pixel == (x, y)
        np.testing.assert_array_equal(hit.position, out["position"][y, x].astype(np.float64))
        assert hit.depth == pytest.approx(float(out["depth"][y, x]), rel=1e-6)
    # Top-left origin: the box (left, lower) is picked in the left half, rows below the middle.
    rows, cols = np.nonzero(out["id"] == box.object_id)
    assert cols.mean() < W / 2 and rows.mean() > H / 2 - 8
    x, y = int(cols[0]), int(rows[0])
    assert renderer.pick(x + 0.7, y + 0.2).pixel == (x, y)  # a fraction picks its pixel
    with pytest.raises(lc.ValidationError, match="outside the 96 x 64 image"):
        renderer.pick(W, 0)
    with pytest.raises(lc.ValidationError, match="y = -1"):
        renderer.pick(0, -1)


def test_pick_before_any_frame_is_a_clear_error():
    with lc.Renderer(16, 16) as fresh, pytest.raises(lc.ValidationError, match="render"):
        fresh.pick(0, 0)


def test_pick_describes_the_frame_drawn_even_after_the_scene_moved(renderer):
    scene, ball, box = sphere_scene(48, 24)
    camera = lc.PerspectiveCamera(fov=45.0, position=(0, 0, 6), target=(0, 0, 0))
    out = renderer.render(scene, camera, outputs=("id",))
    rows, cols = np.nonzero(interior(out["id"] == ball.object_id, 2))
    x, y = int(cols[0]), int(rows[0])
    ball.translation = (50.0, 0.0, 0.0)  # out of view now, but not in the frame drawn
    assert renderer.pick(x, y).mesh is ball


def test_object_ids_default_unique_settable_and_validated():
    geometry = lc.geometry.box()
    meshes = [lc.Mesh(geometry) for _ in range(5)]
    assert len({m.object_id for m in meshes}) == 5 and min(m.object_id for m in meshes) >= 1
    meshes[0].object_id = meshes[1].object_id  # shared on purpose: one id per class
    assert meshes[0].object_id == meshes[1].object_id
    assert lc.Mesh(geometry, object_id=2**32 - 1).object_id == 2**32 - 1
    refused = [(0, "background"), (-3, "1 to 4294967295"), (2**32, "32-bit"),
               (1.5, "whole number"), (True, "whole number"), ("7", "whole number")]  # fmt: skip
    for bad, message in refused:
        with pytest.raises(lc.ValidationError, match=message):
            lc.Mesh(geometry, name="crate", object_id=bad)
    with pytest.raises(lc.ValidationError, match="Mesh 'crate'.object_id"):
        lc.Mesh(geometry, name="crate").object_id = 0
    with pytest.raises(lc.AnimationError, match="label"):
        meshes[2].animate("object_id", [0.0, 1.0], [3, 4])


def test_loaded_scenes_number_their_meshes_the_same_in_every_process(tmp_path):
    from luciole.io.scene_file import load_scene

    path = tmp_path / "ids.toml"
    path.write_text(
        "[camera]\nposition = [0, 0, 5]\n"
        '[[node]]\ntype = "mesh"\ngeometry = { primitive = "box" }\n'
        '[[node]]\ntype = "mesh"\ngeometry = { primitive = "sphere" }\nobject_id = 1\n'
        '[[node]]\ntype = "group"\n[[node.children]]\ntype = "mesh"\n'
        'geometry = { primitive = "box" }\n',
        encoding="utf-8",
    )
    first = [m.object_id for m in load_scene(path).scene.meshes()]
    for _ in range(3):
        lc.Mesh(lc.geometry.box())  # the process makes other meshes in between
    assert [m.object_id for m in load_scene(path).scene.meshes()] == first == [2, 1, 3]
    path.write_text(path.read_text().replace("object_id = 1", "object_id = 0"))
    with pytest.raises(lc.SceneFileError, match=r"node\[1\].object_id"):
        load_scene(path)


def test_device_zero_is_the_default_and_a_missing_device_lists_the_devices():
    from luciole.gl.devices import list_devices

    devices = list_devices()
    assert devices and devices[0].index == 0 and devices[0].renderer
    scene, *_ = sphere_scene(16, 8)
    camera = lc.PerspectiveCamera(position=(0, 0, 6))
    with lc.Renderer(32, 24) as default, lc.Renderer(32, 24, device=0) as zero:
        assert zero.device == 0 and zero.info()["renderer"] == default.info()["renderer"]
        np.testing.assert_array_equal(zero.render(scene, camera), default.render(scene, camera))
    with pytest.raises(lc.ValidationError, match=r"device: 99 is out of range.*0: "):
        lc.Renderer(16, 16, device=99)
    for bad in (-1, 1.5, "0"):
        with pytest.raises(lc.ValidationError, match="device"):
            lc.Renderer(16, 16, device=bad)


def test_outputs_match_the_ray_caster_on_planes_boxes_and_a_sphere(renderer):
    from luciole.math.quaternion import quat_from_axis_angle
    from luciole.reference.raycast import Box, Plane, Sphere, pixel_hits

    shapes = [
        Plane(30.0, 30.0, translation=(0.0, -1.0, 0.0)),
        Box(
            1.2,
            0.8,
            1.5,
            translation=(-1.3, -0.4, 0.3),
            rotation=quat_from_axis_angle((0.3, 1.0, 0.2), 35.0),
        ),  # fmt: skip
        Box(0.6, 2.0, 0.6, translation=(1.6, 0.0, -0.8), scale=(1.0, 1.0, 1.5)),
        Sphere(0.9, translation=(0.2, 0.1, -1.5)),
    ]
    scene = lc.Scene()
    meshes = [scene.add(shape.mesh()) for shape in shapes]
    for k, mesh in enumerate(meshes):
        mesh.object_id = 100 + 70_000 * k  # ids past 16 bits survive as uint32
    camera = lc.PerspectiveCamera(fov=50.0, position=(0.8, 1.6, 5.0), target=(0, -0.3, -0.5))
    out = renderer.render(scene, camera, outputs=("depth", "normal", "id"))
    hits = pixel_hits(shapes, camera, W, H)
    ids = np.where(hits.index >= 0, 100 + 70_000 * hits.index, 0)
    for k in range(len(shapes)):
        inside = interior(hits.index == k, 1)
        assert inside.sum() > 40, k
        np.testing.assert_array_equal(out["id"][inside], ids[inside], err_msg=f"shape {k}")
        rtol = 3e-4 if isinstance(shapes[k], Sphere) else DEPTH_RTOL  # tessellated sphere
        np.testing.assert_allclose(out["depth"][inside], hits.depth[inside], rtol=rtol)
        cosines = np.sum(out["normal"][inside] * hits.normal[inside], -1)
        assert cosines.min() > (np.cos(np.radians(1.0)) if rtol > DEPTH_RTOL else 1 - 1e-6), k
    background = interior(hits.index < 0, 1)
    assert np.all(out["id"][background] == 0) and np.all(np.isinf(out["depth"][background]))


def test_the_readme_outputs_example_runs():
    import re
    from pathlib import Path

    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text(encoding="utf-8")
    section = readme.split("## Outputs for data sets", 1)[1].split("\n## ", 1)[0]
    (block,) = re.findall(r"```python\n(.*?)```", section, re.S)
    namespace: dict = {}
    exec(compile(block, "README.md", "exec"), namespace)
    assert namespace["out"]["id"][120, 160] == 3
    namespace["renderer"].release()


def test_alpha_cut_out_holes_are_background_in_the_outputs_as_in_the_image():
    from luciole.math.quaternion import quat_from_axis_angle

    pixels = np.full((8, 8, 4), 255, np.uint8)
    pixels[..., 3] = np.where(np.indices((8, 8)).sum(axis=0) % 2 == 0, 40, 230)  # checker
    texture = lc.Texture(pixels, filter="nearest")
    material = lc.PhongMaterial(0.4, 0.8, 0.3, 8.0, texture=texture, alpha_cutoff=0.5)
    scene = lc.Scene(background=(0.1, 0.2, 0.3))
    card = scene.add(lc.Mesh(lc.geometry.plane(2.0, 2.0), material, object_id=9,
                             rotation=quat_from_axis_angle((1, 0, 0), 90.0)))  # fmt: skip
    scene.add(lc.DirectionalLight(direction=(0, 0, -1)))
    camera = lc.OrthographicCamera(height=2.0, position=(0, 0, 3), target=(0, 0, 0))
    with lc.Renderer(64, 64) as renderer:
        out = renderer.render(scene, camera, outputs=("color", "id", "depth"))
    holes = np.all(out["color"] == np.round(np.array([0.1, 0.2, 0.3]) * 255), axis=-1)
    assert 0.4 < holes.mean() < 0.6
    np.testing.assert_array_equal(out["id"] == 0, holes)
    assert np.all(np.isinf(out["depth"][holes])) and set(np.unique(out["id"])) == {
        0,
        card.object_id,
    }
