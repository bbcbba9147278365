"""GPU shadow maps against the exact ray-cast shadows of luciole.reference.raycast_shading.

Each scene is stated once as analytic shapes (:mod:`luciole.reference.raycast_shapes`),
drawn on the GL path from their meshes (spheres of 128 x 64 segments) and by the ray caster.
Outside a band of 3 pixels around silhouettes and exact shadow edges every pixel must be
within the lighting tolerance (3/255; measured at most 2/255 on llvmpipe), so acne in a lit
area or light in a shadow fails; shadow areas are compared by integrating the GPU's
shadow fraction, which counts soft edges fairly.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import luciole as lc
from conftest import save_diff
from luciole.reference.raycast import Box, Plane, Sphere
from shadow_reference_helpers import Comparison, edge_band, scene_of

TOLERANCE = 3  # of 255, the lighting tolerance of the unshadowed comparisons
FLOOR = lc.PhongMaterial(ambient=0.3, diffuse=0.8, specular=0.0)
BALL = lc.PhongMaterial(ambient=(0.3, 0.2, 0.2), diffuse=(0.8, 0.4, 0.3), specular=0.3,
                        shininess=16.0)  # fmt: skip
LIGHT_KINDS = ["directional-35", "directional-80", "point", "spot"]


def tilted(angle, azimuth=0.0, **kw):
    """A directional light ``angle`` degrees from vertical (towards +X, turned by ``azimuth``)."""
    a, b = math.radians(angle), math.radians(azimuth)
    direction = (math.sin(a) * math.cos(b), -math.cos(a), math.sin(a) * math.sin(b))
    return lc.DirectionalLight(direction=direction, **kw)


def light_of(kind, **kw):
    settings = dict(ambient=0.2, diffuse=0.8, specular=0.5, cast_shadow=True) | kw
    if kind == "directional-35":
        return tilted(35.0, 17.0, **settings)
    if kind == "directional-80":  # bright, so that its 0.17 of N.L shows on the floor
        return tilted(80.0, **(settings | {"diffuse": 3.0}))
    if kind == "point":
        return lc.PointLight(position=(-1.0, 3.5, 0.5), linear=0.05, **settings)
    return lc.SpotLight(position=(-1.5, 4.0, 1.0), direction=(1.2, -3.5, -0.8),
                        inner_angle=25, outer_angle=40, **settings)  # fmt: skip


def sphere_over_plane(kind):
    """A sphere over a 10 x 10 floor; under the grazing light it sits low and far to the
    left so that its long shadow stays on the floor."""
    if kind == "directional-80":
        return [Plane(10, 10, FLOOR), Sphere(0.4, BALL, translation=(-3.5, 0.6, 0.0))]
    return [Plane(10, 10, FLOOR), Sphere(0.7, BALL, translation=(-0.5, 1.2, 0.0))]


def oblique_camera():
    return lc.PerspectiveCamera(45.0, position=(0, 7, 7), target=(0, 0, 0))


def top_camera(height=10.0, centre=(0.0, 0.0)):
    x, z = centre
    return lc.OrthographicCamera(height=height, position=(x, 10, z), target=(x, 0, z),
                                 up=(0, 0, -1), far=20.0)  # fmt: skip


def assert_matches_away_from_edges(name, comparison, tolerance=TOLERANCE):
    diff = comparison.difference()
    away = comparison.away
    worst = int(diff[away].max())
    if worst > tolerance:
        path = save_diff(name, comparison.gpu.astype(np.uint8),
                         comparison.reference.astype(np.uint8))  # fmt: skip
        where = np.argwhere(away & (diff > tolerance))[:5].tolist()
        raise AssertionError(
            f"{name}: {int((diff[away] > tolerance).sum())} pixels away from edges differ by "
            f"more than {tolerance}/255 (max {worst}; e.g. at (row, col) {where}); see {path}"
        )


@pytest.mark.parametrize("kind", LIGHT_KINDS)
def test_a_sphere_over_a_plane_matches_the_ray_caster(make_renderer, kind):
    """No acne where the reference is lit, the full drop where it is shadowed."""
    comparison = Comparison(
        make_renderer, sphere_over_plane(kind), [light_of(kind)], oblique_camera(), 160, 120
    )
    assert_matches_away_from_edges(f"shadow_sphere_{kind}", comparison)
    # The comparison has teeth: a large shadow, with a large drop, checked pixel by pixel.
    in_shadow = comparison.shadow_masks[0] & comparison.away & (comparison.hits.index == 0)
    assert in_shadow.sum() > 50
    drop = (comparison.reference_without_shadows() - comparison.reference).max(axis=-1)
    assert np.median(drop[in_shadow]) >= 60


@pytest.mark.parametrize("kind", LIGHT_KINDS)
def test_the_shadow_area_is_within_two_percent_of_the_exact_one(make_renderer, kind):
    """Seen from straight above: the GPU's shadow fraction summed over the floor (soft edges
    count for what they are) against the number of floor pixels the exact shadow covers."""
    shapes = sphere_over_plane(kind)
    comparison = Comparison(make_renderer, shapes, [light_of(kind)], top_camera(), 160, 160)
    unshadowed = make_renderer(160, 160).render(
        scene_of(shapes, [light_of(kind, cast_shadow=False)]), top_camera()
    ).astype(float)  # fmt: skip
    full_drop = comparison.reference_without_shadows() - comparison.reference_in_full_shadow()
    floor = (comparison.hits.index == 0) & ~comparison.silhouettes
    counted = floor & (full_drop.max(axis=-1) >= 20)  # where the light adds enough to measure
    channel = int(np.argmax(full_drop[counted].mean(axis=0)))
    fraction = (unshadowed[..., channel] - comparison.gpu[..., channel]) / np.maximum(
        full_drop[..., channel], 1
    )
    gpu_area = float(np.clip(fraction, 0.0, 1.0)[counted].sum())
    exact_area = float((comparison.shadow_masks[0] & counted).sum())
    assert exact_area > 150
    assert gpu_area == pytest.approx(exact_area, rel=0.02)


@pytest.mark.parametrize("kind", ["directional-35", "spot"])
def test_a_box_on_the_floor_leaves_no_light_gap_at_the_contact_line(make_renderer, kind):
    """Zoomed onto the foot of a box standing on the floor, on its shadow side (160 pixels
    over 0.4 units, finer than a 2048 map's texels over the scene): the floor is dark right
    up to the box, as in the exact image; a peter-panning gap would be lit."""
    shapes = [Plane(10, 10, FLOOR), Box(1.0, 1.0, 1.0, BALL, translation=(-0.5, 0.5, 0.0))]
    light = light_of(kind)
    camera = top_camera(height=0.4, centre=(0.1, 0.0))  # the box's +X face is at x = 0
    comparison = Comparison(make_renderer, shapes, [light], camera, 160, 160, band=2)
    floor = (comparison.hits.index == 0) & comparison.shadow_masks[0]
    next_to_box = floor & ~edge_band(comparison.hits.index, 2) & edge_band(comparison.hits.index, 8)
    assert next_to_box.sum() > 500  # a strip of 6 pixels along the whole contact line
    assert_matches_away_from_edges(f"shadow_contact_{kind}", comparison)
    # The same check catches a peter-panning bias (shadow pushed away from its caster).
    light.shadow = lc.Shadow(bias=1000.0)
    gapped = make_renderer(160, 160).render(scene_of(shapes, [light]), camera).astype(np.int16)
    lit_gap = (gapped - comparison.reference).max(axis=-1)[next_to_box] > TOLERANCE
    assert lit_gap.mean() > 0.5


def test_cast_shadow_false_is_the_unshadowed_image_bit_for_bit(make_renderer):
    """After shadowed frames on the same renderer, turning every light's cast_shadow off gives
    exactly what a renderer that never drew a shadow gives, and that is the reference's
    unshadowed image."""
    shapes = sphere_over_plane("point")
    lights = [light_of(kind, diffuse=0.3, specular=0.2) for kind in LIGHT_KINDS]
    scene, camera = scene_of(shapes, lights), oblique_camera()
    renderer = make_renderer(128, 96)
    shadowed = renderer.render(scene, camera)
    for light in lights:
        light.cast_shadow = False
    after = renderer.render(scene, camera)
    never = make_renderer(128, 96).render(scene, camera)
    assert not np.array_equal(shadowed, after)
    assert np.array_equal(after, never)
    comparison = Comparison(make_renderer, shapes, lights, camera, 128, 96)
    assert np.array_equal(comparison.gpu, after)
    assert_matches_away_from_edges("shadow_off", comparison)


@pytest.mark.parametrize("kind", ["directional-35", "spot"])
def test_toon_and_textured_surfaces_take_the_shadowed_light(make_renderer, kind):
    """A toon sphere over a textured floor: the toon bands and the texture's tint see the
    shadowed light as the reference's (luciole.reference.stylized with visibility) do."""
    checker = np.full((8, 8, 3), 200, np.uint8)
    checker[::2, ::2] = checker[1::2, 1::2] = 120
    floor = lc.PhongMaterial(0.3, 0.8, 0.0, texture=lc.Texture(checker, filter="nearest"))
    ball = lc.ToonMaterial(color=(0.9, 0.4, 0.3), ambient=0.1, specular=0.5, shininess=16.0)
    shapes = [Plane(10, 10, floor), Sphere(0.7, ball, translation=(-0.5, 1.2, 0.0))]
    comparison = Comparison(make_renderer, shapes, [light_of(kind)], oblique_camera(), 160, 120)
    texel = np.nan_to_num(np.floor(comparison.hits.uv * 8), nan=-1).astype(int)
    comparison.away &= ~edge_band(texel[..., 0] * 8 + texel[..., 1], 1)
    assert_matches_away_from_edges(f"shadow_toon_{kind}", comparison)
    assert (comparison.shadow_masks[0] & comparison.away & (comparison.hits.index == 0)).sum() > 50


@pytest.mark.parametrize(
    "options", [{}, {"samples": 4, "colorspace": "srgb"}], ids=["plain", "msaa-srgb"]
)
def test_a_small_object_near_the_camera_on_a_200_m_floor_keeps_a_crisp_shadow(
    make_renderer, options
):
    """Cascades: a 1 m ball 3 m in front of the camera over a 200 m floor with far boxes; its
    shadow's penumbra stays inside the 3-pixel band, the far boxes' shadows are there too."""
    shapes = [
        Plane(200, 200, FLOOR),
        Sphere(0.5, BALL, translation=(0, 0.8, -3)),
        Box(4, 6, 4, BALL, translation=(20, 3, -60)),
        Box(3, 3, 3, BALL, translation=(-30, 1.5, -90)),
    ]
    camera = lc.PerspectiveCamera(50, position=(0, 2, 1), target=(0, 0.3, -5), far=300)
    light = light_of("directional-35")
    comparison = Comparison(make_renderer, shapes, [light], camera, 160, 120, **options)
    assert comparison.renderer.stats["shadow_maps"] > 1  # more than one cascade
    assert_matches_away_from_edges(f"shadow_cascades_{len(options)}", comparison)
    assert (comparison.shadow_masks[0] & comparison.away).sum() > 200


@pytest.mark.parametrize("kind, size", [("spot", 0.6), ("directional-35", 4.0)])
def test_pcss_approximates_the_shadow_of_an_extended_light(make_renderer, kind, size):
    """Contact hardening against the exact shadow of an emitter of ``light_size`` (a disk of
    that diameter, or of that angular diameter, sampled by 48 rays per pixel): a tall post
    standing on the floor, sharp at its foot and soft at its far end, and a ball. PCSS
    estimates the penumbra from one averaged blocker depth, so it is compared in bulk: the
    shadowed area and the umbra within 6 %, the extent of the penumbra within 25 %, the mean
    shadow fraction error under 1.5 % (measured: area 1.00-1.05, umbra 0.98-1.01, extent
    0.92-1.02, mean error 0.1-0.7 %)."""
    shapes = [Plane(10, 10, FLOOR), Box(0.3, 2.0, 0.3, BALL, translation=(-1.0, 1.0, 0.0)),
              Sphere(0.4, BALL, translation=(1.2, 0.9, 0.8))]  # fmt: skip
    light = light_of(kind, specular=0.0, shadow=lc.Shadow(filter="pcss", light_size=size))
    camera = top_camera(height=6.0, centre=(0.5, 0.3))
    comparison = Comparison(make_renderer, shapes, [light], camera, 112, 112, band=1,
                            area_samples=48)  # fmt: skip
    lit = comparison.reference_without_shadows().max(axis=-1)
    drop = np.maximum(lit - comparison.reference_in_full_shadow().max(axis=-1), 1)
    gpu = np.clip((lit - comparison.gpu.max(axis=-1)) / drop, 0, 1)
    exact = np.clip((lit - comparison.reference.max(axis=-1)) / drop, 0, 1)
    floor = (comparison.hits.index == 0) & (drop > 20) & ~comparison.silhouettes
    gpu, exact = gpu[floor], exact[floor]
    assert (exact > 0.95).sum() > 100 and ((exact > 0.05) & (exact < 0.95)).sum() > 100
    assert gpu.sum() == pytest.approx(exact.sum(), rel=0.06)
    assert (gpu > 0.95).sum() == pytest.approx((exact > 0.95).sum(), rel=0.06)
    assert (gpu > 0.05).sum() == pytest.approx((exact > 0.05).sum(), rel=0.25)
    assert np.abs(gpu - exact).mean() < 0.015


def ring_of_boxes():
    """A room of six walls 2.5 units around a point light at the origin, and a small box
    1 unit from the light along each axis: one shadow in the middle of every wall."""
    wall = lc.PhongMaterial(ambient=0.2, diffuse=0.9, specular=0.0)
    shapes = []
    for axis in range(3):
        for sign in (1.0, -1.0):
            offset = np.zeros(3)
            offset[axis] = sign
            # The plane's +Y onto the axis, facing the light (it is two-sided anyway).
            rotation = {0: (0, 0, -sign * 0.7071068, 0.7071068), 1: (0, 0, 0, 1),
                        2: (sign * 0.7071068, 0, 0, 0.7071068)}[axis]  # fmt: skip
            shapes.append(Plane(5.0, 5.0, wall, translation=-2.5 * offset, rotation=rotation))
            shapes.append(Box(0.4, 0.4, 0.4, BALL, translation=offset))
    light = lc.PointLight(position=(0, 0, 0), ambient=0.1, diffuse=0.8, specular=0.0,
                          cast_shadow=True)  # fmt: skip
    return shapes, light


@pytest.mark.parametrize("axis", ["+x", "-x", "+y", "-y", "+z", "-z"])
def test_a_point_light_in_a_ring_of_boxes_shadows_all_six_directions(make_renderer, axis):
    """Each wall seen from beside the light (offset so that the box does not hide its own
    shadow): the box's shadow is there, whole, as in the exact image."""
    shapes, light = ring_of_boxes()
    direction = np.zeros(3)
    direction["xyz".index(axis[1])] = 1.0 if axis[0] == "+" else -1.0
    aside = np.roll(direction, 1) * 0.6
    camera = lc.PerspectiveCamera(70.0, position=aside, target=2.5 * direction + aside * 0.2,
                                  up=np.roll(direction, 2), far=20.0)  # fmt: skip
    comparison = Comparison(make_renderer, shapes, [light], camera, 96, 96)
    walls = comparison.hits.index % 2 == 0
    on_this_wall = comparison.shadow_masks[0] & walls & comparison.away
    assert on_this_wall.sum() > 200, "the exact shadow on the wall is not in view"
    assert_matches_away_from_edges(f"shadow_ring_{axis}", comparison)


def test_point_light_shadows_cross_the_cube_faces_seams(make_renderer):
    """A point light 2 units over the floor: the floor meets the -Y face's edges at |x| or
    |z| = 2, and the side faces meet on the diagonals; casters straddle both kinds of seam
    (the shadows fall across them) and the image stays the exact one."""
    shapes = [Plane(10, 10, FLOOR), Sphere(0.4, BALL, translation=(1.0, 1.0, 0.0)),
              Sphere(0.3, BALL, translation=(0.9, 1.1, 0.9)),
              Box(0.3, 0.3, 0.3, BALL, translation=(-1.2, 0.8, 1.2))]  # fmt: skip
    light = lc.PointLight(position=(0, 2, 0), ambient=0.2, diffuse=0.8, specular=0.3,
                          cast_shadow=True)  # fmt: skip
    comparison = Comparison(make_renderer, shapes, [light], top_camera(), 160, 160)
    assert (comparison.shadow_masks[0] & comparison.away).sum() > 500
    assert_matches_away_from_edges("shadow_cube_seams", comparison)
