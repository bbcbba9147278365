"""Shadow cases with simple analytic expectations: six cube faces, contact, grazing light,
caching with a moving camera, every material.

Where the expectation needs the surface point of each pixel, the renderer's ``position``
output gives it and a slab test decides whether the segment to the light meets a box; pixels
within ``MARGIN`` of an edge (the box grown or shrunk by it disagrees) are left out.
"""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc

MARGIN = 0.12  # world units, the filtered penumbra's half-width and a little more


def _segment_hits_box(points, light, low, high) -> np.ndarray:
    """Per point: whether the segment from it to ``light`` meets the box (slab test)."""
    direction = light - points
    with np.errstate(divide="ignore", invalid="ignore"):
        t1 = (low - points) / direction
        t2 = (high - points) / direction
    near = np.nanmax(np.minimum(t1, t2), axis=-1)
    far = np.nanmin(np.maximum(t1, t2), axis=-1)
    return (near <= far) & (far > 1e-6) & (near < 1.0)


def _shadow_masks(points, light, boxes):
    """(surely shadowed, surely lit) masks for the points against the boxes."""
    dark = np.zeros(points.shape[:-1], bool)
    lit = np.ones(points.shape[:-1], bool)
    for low, high in boxes:
        dark |= _segment_hits_box(points, light, low + MARGIN, high - MARGIN)
        lit &= ~_segment_hits_box(points, light, low - MARGIN, high + MARGIN)
    return dark, lit


def _ring_scene(cast: bool):
    """A point light at the centre of a 8 m room, a box on each of the six axes."""
    scene = lc.Scene(background=0.0)
    wall = lc.PhongMaterial(ambient=0.3, diffuse=0.8, specular=0.0)
    for axis in range(3):
        for sign in (-1.0, 1.0):
            position = np.zeros(3)
            position[axis] = sign * 4.0
            size = [8.0, 8.0, 8.0]
            size[axis] = 0.1
            scene.add(lc.Mesh(lc.geometry.box(*size), wall, translation=position))
            position[axis] = sign * 1.5
            scene.add(lc.Mesh(lc.geometry.box(0.6, 0.6, 0.6), wall, translation=position))
    shadow = lc.Shadow(map_size=1024)
    scene.add(lc.PointLight(ambient=0.25, diffuse=0.7, specular=0.0, cast_shadow=cast,
                            shadow=shadow))  # fmt: skip
    return scene


def test_point_light_in_a_ring_of_boxes_shadows_all_six_directions(make_renderer):
    light = np.zeros(3)
    boxes = []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            centre = np.zeros(3)
            centre[axis] = sign * 1.5
            boxes.append((centre - 0.3, centre + 0.3))
    renderer = make_renderer(120, 120)
    seen = set()
    for corner in (3.2, -3.2):
        camera = lc.PerspectiveCamera(fov=100.0, position=(corner, corner * 0.9, corner * 0.8),
                                      target=(0, 0, 0))  # fmt: skip
        lit_image = renderer.render(_ring_scene(False), camera).astype(np.int16)
        dark_scene = _ring_scene(False)
        dark_scene.lights()[0].diffuse = 0.0
        ambient_image = renderer.render(dark_scene, camera).astype(np.int16)
        out = renderer.render(_ring_scene(True), camera, outputs=("color", "position"))
        image, points = out["color"].astype(np.int16), out["position"].astype(np.float64)
        on_wall = np.isfinite(points[..., 0]) & (np.abs(points).max(axis=-1) > 3.9)
        dark, lit = _shadow_masks(np.nan_to_num(points), light, boxes)
        assert np.abs(image - lit_image)[on_wall & lit].max() <= 1
        shadowed = on_wall & dark
        assert np.abs(image - ambient_image)[shadowed].max() <= 1
        for axis in range(3):
            for sign in (-1.0, 1.0):
                face = shadowed & (points[..., axis] * sign > 3.9)
                if face.sum() > 30:
                    seen.add((axis, sign))
    assert len(seen) == 6, f"shadows seen on walls {sorted(seen)}"


@pytest.mark.parametrize("kind", ["directional", "spot"])
def test_a_caster_touching_the_floor_leaves_no_light_gap(make_renderer, kind):
    """A 1 m cube standing on the floor, light 45 degrees from vertical towards +x: the floor
    right beside the cube's +x face is in shadow up to the contact line."""

    def scene(cast):
        s = lc.Scene(background=0.0)
        s.add(lc.Mesh(lc.geometry.box(10.0, 0.2, 10.0), lc.materials.PEARL,
                      translation=(0, -0.1, 0)))  # fmt: skip
        s.add(lc.Mesh(lc.geometry.box(1.0, 1.0, 1.0), lc.materials.RUBY, translation=(0, 0.5, 0)))
        if kind == "directional":
            s.add(lc.DirectionalLight(direction=(1, -1, 0), ambient=0.2, specular=0.0,
                                      cast_shadow=cast))  # fmt: skip
        else:
            s.add(lc.SpotLight(position=(-4, 4, 0), direction=(1, -1, 0), ambient=0.2,
                               specular=0.0, outer_angle=40, cast_shadow=cast))  # fmt: skip
        return s

    camera = lc.OrthographicCamera(height=4.0, position=(0, 10, 0), target=(0, 0, 0),
                                   up=(0, 0, -1))  # fmt: skip
    renderer = make_renderer(160, 160)
    shadowed = renderer.render(scene(True), camera).astype(np.int16)
    lit = renderer.render(scene(False), camera).astype(np.int16)
    # pixel column of world x: (x + 2) * 40; rows of |z| < 0.4
    rows = slice(int((2 - 0.4) * 40), int((2 + 0.4) * 40))
    beside = slice(int((2 + 0.5) * 40) + 1, int((2 + 0.7) * 40))  # x from 0.525 to 0.7
    gap = shadowed[rows, beside]
    assert (lit[rows, beside] - gap).min() > 30, "the floor beside the cube is not shadowed"
    assert gap.max() - gap.min() <= 2  # one flat shadow, no lit seam at the contact line


@pytest.mark.parametrize("floor", ["plane", "box"])
def test_no_acne_under_a_grazing_80_degree_light(make_renderer, floor):
    def scene(cast):
        s = lc.Scene(background=0.0)
        geometry = lc.geometry.plane(20.0, 20.0) if floor == "plane" else lc.geometry.box(
            20.0, 0.2, 20.0)  # fmt: skip
        s.add(lc.Mesh(geometry, lc.materials.PEARL,
                      translation=(0, 0 if floor == "plane" else -0.1, 0)))  # fmt: skip
        angle = np.radians(80.0)
        s.add(lc.DirectionalLight(direction=(np.sin(angle), -np.cos(angle), 0.3),
                                  ambient=0.1, cast_shadow=cast))  # fmt: skip
        return s

    camera = lc.PerspectiveCamera(position=(0, 3, 8), target=(0, 0, 0))
    renderer = make_renderer(128, 96)
    shadowed = renderer.render(scene(True), camera).astype(np.int16)
    lit = renderer.render(scene(False), camera).astype(np.int16)
    assert renderer.stats["shadow_maps"] == 0  # the last frame had no shadows
    assert np.abs(shadowed - lit).max() <= 1, "acne on the lit plane"
    assert (lit > 20).mean() > 0.5  # the plane is lit and fills the view


def test_moving_camera_redraws_only_directional_cascades(make_renderer):
    scene = lc.Scene(background=0.0)
    scene.add(lc.Mesh(lc.geometry.box(200.0, 0.2, 200.0), lc.materials.PEARL,
                      translation=(0, -0.1, 0)))  # fmt: skip
    scene.add(lc.Mesh(lc.geometry.sphere(radius=0.5), lc.materials.GOLD, translation=(0, 1, 0)))
    sun = scene.add(lc.DirectionalLight(direction=(0.3, -1, 0.2), cast_shadow=True,
                                        shadow=lc.Shadow(map_size=512)))  # fmt: skip
    scene.add(lc.SpotLight(position=(0, 6, 0), outer_angle=40, cast_shadow=True,
                           shadow=lc.Shadow(map_size=256)))  # fmt: skip
    renderer = make_renderer(96, 72)
    camera = lc.PerspectiveCamera(position=(0, 2, 6), target=(0, 0.5, 0), far=400.0)
    renderer.render(scene, camera)
    cascades = renderer.stats["shadow_maps"] - 1
    assert 2 <= cascades <= 4  # a 200 m floor: several cascades
    assert renderer.stats["shadow_redraws"] == cascades + 1
    renderer.render(scene, camera)
    assert renderer.stats["shadow_redraws"] == 0
    camera.position = (0.001, 2, 6)  # within the quantized fit: nothing changes
    renderer.render(scene, camera)
    assert renderer.stats["shadow_redraws"] == 0
    redrawn = 0
    for step in range(1, 6):
        camera.position = (3.0 * step, 2, 6)
        renderer.render(scene, camera)
        redrawn += renderer.stats["shadow_redraws"]
    assert 0 < redrawn <= 5 * cascades  # the spot map was never redrawn
    sun.direction = (0.3, -1, 0.3)
    renderer.render(scene, camera)
    # Every cascade that holds a caster (the floor shadows nothing: caster_shapes.py), not
    # the spot map.
    assert renderer.stats["shadow_redraws"] == cascades - renderer.stats["shadow_empty_views"]
    assert renderer.stats["shadow_redraws"] >= 1


def test_cascades_keep_a_small_object_crisp_on_a_large_floor(make_renderer):
    """A 10 cm thick pole near the camera on a 200 m floor still casts a dark shadow."""
    scene = lc.Scene(background=0.0)
    scene.add(lc.Mesh(lc.geometry.box(200.0, 0.2, 200.0), lc.materials.PEARL,
                      translation=(0, -0.1, 0)))  # fmt: skip
    scene.add(lc.Mesh(lc.geometry.box(0.1, 2.0, 0.1), lc.materials.GOLD, translation=(0, 1, 0)))
    scene.add(lc.DirectionalLight(direction=(0, -1, -1), ambient=0.2, specular=0.0,
                                  cast_shadow=True))  # fmt: skip
    camera = lc.OrthographicCamera(height=4.0, position=(0, 10, 0.001), target=(0, 0, 0),
                                   far=400.0)  # fmt: skip
    renderer = make_renderer(160, 160)
    image = renderer.render(scene, camera).astype(np.int16)
    dark_light = scene.lights()[0]
    dark_light.diffuse = 0.0
    dark_light.cast_shadow = False
    ambient = renderer.render(scene, camera).astype(np.int16)
    # the pole's shadow runs from its foot 1 m to -z... (rows above the centre); 4 px wide
    strip = image[40:75, 80]
    assert np.abs(strip - ambient[40:75, 80]).max() <= 2


@pytest.mark.parametrize(
    "material",
    [
        lc.materials.PEARL,
        lc.PhongMaterial(texture=lc.Texture(np.full((4, 4, 3), 200, np.uint8))),
        lc.CartoonTextureMaterial(texture=lc.Texture(np.full((4, 4, 3), 200, np.uint8))),
        lc.ToonMaterial(color=(0.8, 0.8, 0.8), ambient=0.3, shadow_level=0.25),
    ],
    ids=["phong", "textured", "cartoon", "toon"],
)
def test_every_material_receives_shadows_and_keeps_its_ambient(make_renderer, material):
    def scene(cast):
        s = lc.Scene(background=0.0)
        s.add(lc.Mesh(lc.geometry.plane(10.0, 10.0), material))
        s.add(lc.Mesh(lc.geometry.sphere(radius=0.8), lc.materials.GOLD,
                      translation=(0, 1.2, 0)))  # fmt: skip
        s.add(lc.SpotLight(position=(0, 4, 0), ambient=0.3, outer_angle=45, cast_shadow=cast))
        return s

    camera = lc.OrthographicCamera(height=10.0, position=(0, 10, 0), target=(0, 0, 0),
                                   up=(0, 0, -1))  # fmt: skip
    renderer = make_renderer(100, 100)
    shadowed = renderer.render(scene(True), camera).astype(np.int16)
    lit = renderer.render(scene(False), camera).astype(np.int16)
    # (row 50, col 59): x = 0.95, z = 0, inside the sphere's shadow, outside its disk
    under, far = shadowed[50, 59], shadowed[50, 90]
    assert (lit[50, 59] - under).min() > 20  # the light's diffuse is gone
    assert under.min() > 5  # the ambient term stays
    assert np.abs(far - lit[50, 90]).max() <= 1
    if isinstance(material, lc.ToonMaterial):  # the shadowed light falls in the lowest band
        expected = 255 * (0.3 * 0.3 + 0.25 * 1.0 * 0.8)
        assert np.abs(under - expected).max() <= 1.5
