"""lc.Lines: width in pixels as quads, against luciole.reference.lines."""

import numpy as np
import pytest

import luciole as lc
from luciole.errors import ValidationError
from luciole.reference.lines import segment_coverage

W, H = 32, 24


def camera():
    return lc.OrthographicCamera(height=H, position=(0, 0, 10), target=(0, 0, 0))


def render(make_renderer, *nodes):
    scene = lc.Scene(background=(0, 0, 0))
    scene.add(*nodes)
    return make_renderer(W, H).render(scene, camera())


def window(p):  # world -> window (one unit per pixel)
    return (p[0] + W / 2, p[1] + H / 2)


@pytest.mark.parametrize("width", [1.0, 3.0, 4.2])
def test_a_segment_covers_the_rectangle_around_it(make_renderer, width):
    a, b = (-12.3, -7.1, 0), (11.7, 6.4, 0)  # a slanted segment, no pixel centre on an edge
    image = render(make_renderer, lc.Lines([a, b], colors=(1, 1, 1), width=width))
    expected = segment_coverage(window(a), window(b), width, W, H)
    np.testing.assert_array_equal(image[:, :, 0] == 255, expected)
    assert ((image[:, :, 0] != 0) == expected).all()  # nothing drawn outside


def test_polyline_and_segments_and_interpolated_colours(make_renderer):
    polyline = lc.Lines([(-10, -5.5, 0), (10, -5.5, 0), (10, 6, 0)], width=2.0,
                        colors=[(1, 0, 0), (0, 1, 0), (0, 0, 1)])  # fmt: skip
    image = render(make_renderer, polyline)
    row = image[H - 1 - 6, :]  # window y 6.5: the horizontal segment at y = 6.5 - 1 .. + 1
    assert row[16 - 10 + 1, 0] > 200 and row[16 + 10 - 2, 1] > 200  # red to green
    column = image[:, 16 + 10]  # the vertical segment, x in (25, 27)
    assert column[H - 1 - 12 - 5, 2] > 150
    pairs = lc.Lines([(-10, 0.5, 0), (-2, 0.5, 0), (2, 0.5, 0), (10, 0.5, 0)], width=1.0,
                     segments=True)  # fmt: skip
    image = render(make_renderer, pairs)
    row = image[H - 1 - 12, :, 0]
    assert row[6:14].min() == 255 and row[14:18].max() == 0 and row[18:26].min() == 255


def test_lines_are_depth_tested(make_renderer):
    wall = lc.Mesh(lc.geometry.box(6, 30, 1), lc.PhongMaterial(ambient=0.5, diffuse=0,
                                                              specular=0))  # fmt: skip
    behind = lc.Lines([(-14, 0.5, -3), (14, 0.5, -3)], colors=(1, 0, 0), width=3)
    image = render(make_renderer, wall, behind)
    assert image[11, 4, 0] == 255 and image[11, 16, 0] < 200


def test_bad_lines_are_clear_errors():
    with pytest.raises(ValidationError, match="pairs of points"):
        lc.Lines([(0, 0, 0), (1, 0, 0), (2, 0, 0)], segments=True)
    with pytest.raises(ValidationError, match="Lines.width"):
        lc.Lines([(0, 0, 0), (1, 0, 0)], width=0)


def test_a_segment_crossing_the_near_plane_draws_its_visible_part(make_renderer):
    from luciole.reference.lines import clip_segment_near, segment_distances, window_of_clip

    camera = lc.PerspectiveCamera(fov=60, position=(0, 0, 5), target=(0, 0, 0), near=0.5)
    vp = camera.projection_matrix(W / H) @ camera.view_matrix
    # from in front of the camera to behind it, passing beside it
    a, b = (-1.0, -0.4, 0.0), (1.5, 0.6, 9.0)
    scene = lc.Scene(background=(0, 0, 0))
    scene.add(lc.Lines([a, b], colors=(1, 1, 1), width=3.0))
    image = make_renderer(W, H).render(scene, camera)
    clip_a, clip_b = clip_segment_near(a, b, vp)
    along, across, length = segment_distances(window_of_clip(clip_a, W, H),
                                              window_of_clip(clip_b, W, H), W, H)  # fmt: skip
    inside = (along > 0.05) & (along < length - 0.05) & (np.abs(across) < 1.5 - 0.05)
    outside = (along < -0.05) | (along > length + 0.05) | (np.abs(across) > 1.5 + 0.05)
    drawn = image[:, :, 0] > 0
    assert inside.sum() > 20
    assert drawn[inside].all() and not drawn[outside].any()
    wholly_behind = lc.Scene(background=(0, 0, 0))
    wholly_behind.add(lc.Lines([(-1, 0, 6), (1, 0.5, 8)], width=3.0))
    assert make_renderer(W, H).render(wholly_behind, camera).max() == 0
