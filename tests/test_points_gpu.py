"""lc.Points drawn by the GL renderer against luciole.reference.points, pixel by pixel."""

import numpy as np
import pytest

import luciole as lc
from conftest import assert_images_close
from luciole.reference.points import (
    draw_points,
    point_diameter_px,
    window_positions,
)

W, H = 32, 24
GREY = 0.2


def ortho_camera():
    # one world unit per pixel: window (x, y) = world (x + 16, y + 12)
    return lc.OrthographicCamera(height=H, position=(0, 0, 10), target=(0, 0, 0))


def background():
    return np.full((H, W, 3), round(GREY * 255) / 255.0)


def reference(points: lc.Points, camera, blending="opaque", opacity=1.0, order=None):
    vp = camera.projection_matrix(W / H) @ camera.view_matrix
    world = points.positions.astype(np.float64) @ points.world_matrix[:3, :3].T + \
        points.world_matrix[:3, 3]  # fmt: skip
    xy, w = window_positions(world, vp, W, H)
    d = point_diameter_px(points.sizes, w, camera.projection_matrix(W / H), H, points.size_space)
    colors = points.colors
    if order is not None:
        xy, d, colors = xy[order], d[order], colors[order]
    image = draw_points(background(), xy, d, colors, shape=points.shape, blending=blending,
                        opacity=opacity)  # fmt: skip
    return np.round(image * 255).astype(np.uint8)


def render(make_renderer, *nodes, camera=None, **kwargs):
    scene = lc.Scene(background=(GREY, GREY, GREY))
    scene.add(*nodes)
    renderer = make_renderer(W, H, **kwargs)
    return renderer, renderer.render(scene, camera or ortho_camera())


def test_screen_squares_cover_size_by_size_pixels(make_renderer):
    # odd sizes centred on pixel centres, even sizes on pixel corners: no pixel on an edge
    positions = [(-10.5, 5.5, 0), (-3, 4, 0), (4.5, -4.5, 0), (11, -6, 0), (-12.5, -8.5, 0)]
    points = lc.Points(positions, colors=[(1, 0.5, 0), (0, 1, 0.25), (0.2, 0.4, 1),
                                          (1, 1, 1), (0.6, 0, 0.6)],
                       sizes=[3, 4, 5, 6, 1])  # fmt: skip
    _, image = render(make_renderer, points)
    expected = reference(points, ortho_camera())
    np.testing.assert_array_equal(image, expected)
    assert (image[:, :, 1] == 255).sum() == 16 + 36  # the 4x4 and the 6x6 points


def test_circles_keep_the_inscribed_disc(make_renderer):
    points = lc.Points([(-6.5, 0.5, 0), (7, 0, 0)], colors=(1, 0.8, 0.1), sizes=[9, 10],
                       shape="circle")  # fmt: skip
    _, image = render(make_renderer, points)
    expected = reference(points, ortho_camera())
    np.testing.assert_array_equal(image, expected)
    square = reference(lc.Points(points.positions, points.colors, points.sizes), ortho_camera())
    assert (image != square).any()  # the corners are cut


def test_quads_cover_the_same_pixels_as_gl_points(make_renderer):
    points = lc.Points([(-10.5, 5.5, 0), (4.5, -4.5, 0), (0, 0, 0)], colors=(0.25, 0.8, 0.55),
                       sizes=[3, 7, 8], shape="circle")  # fmt: skip
    renderer, as_points = render(make_renderer, points)
    renderer.points.max_point_size = 2.0  # the driver limit below every size: quads
    scene = lc.Scene(background=(GREY, GREY, GREY))
    scene.add(lc.Points(points.positions, points.colors, points.sizes, shape="circle"))
    as_quads = renderer.render(scene, ortho_camera())
    np.testing.assert_array_equal(as_quads, as_points)
    np.testing.assert_array_equal(as_points, reference(points, ortho_camera()))


@pytest.mark.parametrize("camera_kind", ["perspective", "orthographic"])
def test_world_sizes_shrink_with_distance(make_renderer, camera_kind):
    if camera_kind == "perspective":
        camera = lc.PerspectiveCamera(fov=90.0, position=(0, 0, 0), target=(0, 0, -1))
        # P[1][1] = 1: 12 px per unit at depth 1; pixel centres at x = (i + 0.5 - 16) / 12 z
        positions = [(-0.5 / 12 * 5, 0.5 / 12 * 5, -5.0), (6.5 / 12 * 10, -4.5 / 12 * 10, -10.0)]
        sizes = [1.8333, 1.8333]  # 4.4 px at depth 5, 2.2 px at depth 10
    else:
        camera = ortho_camera()
        positions = [(-7.5, 0.5, 0), (6.5, -4.5, -3)]
        sizes = [4.4, 2.2]
    points = lc.Points(positions, colors=(1, 0.4, 0.2), sizes=sizes, size_space="world")
    _, image = render(make_renderer, points, camera=camera)
    expected = reference(points, camera)
    np.testing.assert_array_equal(image, expected)
    covered = (image[:, :, 0] == 255).sum()
    assert covered == 25 + 9  # 5x5 and 3x3 pixels


def test_additive_points_add_their_colours_and_write_no_depth(make_renderer):
    colors = [(0.3, 0.1, 0.0, 1.0), (0.3, 0.4, 0.2, 0.5)]
    points = lc.Points([(0.5, 0.5, 0), (1.5, 1.5, 1)], colors, sizes=5, blending="additive")
    _, image = render(make_renderer, points)
    expected = reference(points, ortho_camera(), blending="additive")
    assert_images_close("points_additive", image, expected, tolerance=1, fraction=1.0)
    centre = image[11, 16]  # window pixel (16, 12): under both points
    assert centre.tolist() == pytest.approx([51 + 77 + 38, 51 + 26 + 51, 51 + 0 + 26], abs=1)


def test_translucent_points_blend_back_to_front(make_renderer):
    positions = [(0.5, 0.5, 2.0), (1.5, 1.5, -2.0)]  # the first is nearer the camera (z = 10)
    colors = [(1.0, 0.0, 0.0, 0.6), (0.0, 0.0, 1.0, 0.6)]
    points = lc.Points(positions, colors, sizes=7)
    assert points.resolved_sort == "back_to_front"
    _, image = render(make_renderer, points)
    expected = reference(points, ortho_camera(), blending="blended", order=[1, 0])
    assert_images_close("points_sorted", image, expected, tolerance=1, fraction=1.0)
    unsorted = lc.Points(positions, colors, sizes=7, sort="none")
    _, drawn_in_order = render(make_renderer, unsorted)
    assert (drawn_in_order != image).any()  # the overlap shows red over blue, not blue over red


def test_opacity_multiplies_alpha(make_renderer):
    points = lc.Points([(0.5, 0.5, 0)], colors=(0.0, 1.0, 0.0), sizes=5, opacity=0.25)
    _, image = render(make_renderer, points)
    expected = reference(points, ortho_camera(), blending="blended", opacity=0.25)
    assert_images_close("points_opacity", image, expected, tolerance=1, fraction=1.0)


def test_points_behind_a_surface_are_hidden_and_opaque_points_write_depth(make_renderer):
    wall = lc.Mesh(lc.geometry.box(8, 30, 1), lc.PhongMaterial(ambient=1, diffuse=0,
                                                              specular=0))  # fmt: skip
    points = lc.Points([(0.5, 0.5, -3), (12.5, 0.5, -3)], colors=(1, 0, 1), sizes=5)
    glow = lc.Points([(0.5, 0.5, -2.9), (12.5, 0.5, -2.9)], colors=(0, 1, 0), sizes=3,
                     blending="additive")  # fmt: skip
    _, image = render(make_renderer, wall, points, glow)
    wall_only = render(make_renderer, wall)[1]
    assert (image[9:15, 14:19] == wall_only[9:15, 14:19]).all()  # behind the box: hidden
    assert image[11, 28].tolist() == [255, 255, 255]  # magenta + green, beside the wall
    assert image[11, 26].tolist() == [255, 0, 255]  # magenta alone: its depth hides nothing


def test_a_sprite_is_drawn_upright_on_each_point(make_renderer):
    texels = np.zeros((2, 2, 4), np.uint8)
    texels[0, 0] = (255, 0, 0, 255)  # top left
    texels[0, 1] = (0, 255, 0, 255)  # top right
    texels[1, 0] = (0, 0, 255, 255)  # bottom left
    texels[1, 1] = (255, 255, 255, 255)
    sprite = lc.Texture(texels, filter="nearest", wrap="clamp_to_edge")
    points = lc.Points([(0, 0, 0)], sizes=8, sprite=sprite)
    _, image = render(make_renderer, points)
    block = image[8:16, 12:20]
    assert block[1, 1].tolist() == [255, 0, 0]
    assert block[1, 6].tolist() == [0, 255, 0]
    assert block[6, 1].tolist() == [0, 0, 255]
    assert block[6, 6].tolist() == [255, 255, 255]


def test_an_emitter_draws_its_closed_form_frame(make_renderer):
    emitter = lc.ParticleEmitter(20.0, 1.0, velocity=(6, 4, 0), spread=60, gravity=(0, -6, 0),
                                 size=3.0, color=(1, 0.6, 0.1), color_end=(0.2, 0, 0),
                                 blending="additive", seed=4)  # fmt: skip
    scene = lc.Scene(background=(GREY, GREY, GREY))
    scene.add(emitter)
    renderer = make_renderer(W, H)
    image = renderer.render(scene, ortho_camera(), time=1.7)
    frame = emitter.frame_at(1.7)
    assert frame.count == 20
    copy = lc.Points(frame.positions, frame.colors, frame.sizes, blending="additive")
    _, expected = render(make_renderer, copy)
    np.testing.assert_array_equal(image, expected)
    assert (image != round(GREY * 255)).any()


def test_reassigned_arrays_are_uploaded_again(make_renderer):
    points = lc.Points([(0.5, 0.5, 0)], colors=(1, 0, 0), sizes=3)
    scene = lc.Scene(background=(GREY, GREY, GREY))
    scene.add(points)
    renderer = make_renderer(W, H)
    first = renderer.render(scene, ortho_camera())
    points.positions = [(5.5, 0.5, 0)]
    points.colors = (0, 0, 1)
    second = renderer.render(scene, ortho_camera())
    np.testing.assert_array_equal(second, reference(points, ortho_camera()))
    assert (first != second).any()


def test_a_sprite_is_a_world_sized_upright_quad(make_renderer):
    texels = np.zeros((1, 2, 4), np.uint8)
    texels[0, 0] = (255, 0, 0, 255)
    texels[0, 1] = (0, 0, 255, 255)
    texture = lc.Texture(texels, filter="nearest", wrap="clamp_to_edge")
    sprite = lc.Sprite(texture, size=(8, 4), translation=(0, 0, 0))
    _, image = render(make_renderer, sprite)
    red = (image == (255, 0, 0)).all(axis=2)
    blue = (image == (0, 0, 255)).all(axis=2)
    rows, cols = np.nonzero(red | blue)
    assert (rows.min(), rows.max(), cols.min(), cols.max()) == (10, 13, 12, 19)  # 8 x 4 px
    assert red[10:14, 12:16].all() and blue[10:14, 16:20].all()


@pytest.mark.parametrize("samples", [0, 4])
def test_soft_points_fade_near_the_surface_behind_them(make_renderer, samples):
    from luciole.reference.points import soft_fade

    wall = lc.Mesh(lc.geometry.plane(40, 40), lc.PhongMaterial(ambient=0, diffuse=0,
                                                              specular=0))  # fmt: skip
    wall.rotation = lc.math.quaternion.quat_from_axis_angle((1, 0, 0), 90)  # facing +z at z = 0
    gaps = [0.1, 0.25, 0.4, 1.0]  # the wall is at z = 0, the camera at z = 10
    points = lc.Points([(-9.5 + 6 * k, 0.5, g) for k, g in enumerate(gaps)], colors=(1, 1, 1),
                       sizes=3, blending="additive", soft=0.5)  # fmt: skip
    _, image = render(make_renderer, wall, points, samples=samples)
    centres = image[11, [6 + 6 * k for k in range(4)], 0]
    expected = np.round(soft_fade(np.zeros(4), -np.array(gaps), 0.5) * 255)
    np.testing.assert_allclose(centres, expected, atol=2)
    hard = render(
        make_renderer,
        wall,
        lc.Points(points.positions, points.colors, 3, blending="additive"),
        samples=samples,
    )[1]
    assert (hard[11, [6 + 6 * k for k in range(4)], 0] == 255).all()
