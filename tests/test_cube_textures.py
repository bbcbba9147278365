"""CubeTexture as data: faces, validation, files, the panorama conversion, and the lookup
table of luciole.reference.cube."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

import luciole as lc
from luciole.cube_panorama import FACE_FRAMES, face_directions
from luciole.reference import cube as ref


def _faces(size=4):
    return [np.full((size, size, 3), 40 * k, np.uint8) for k in range(6)]


def test_faces_sizes_and_defaults():
    cube = lc.CubeTexture(_faces())
    assert cube.size == 4 and len(cube.faces) == 6 and cube.faces[0].shape == (4, 4, 4)
    assert cube.colorspace == "auto" and cube.filter == "linear"  # as for lc.Texture
    assert cube.faces[3][0, 0, 0] == 120 and cube.faces[3][0, 0, 3] == 255
    by_name = lc.CubeTexture(dict(zip(("px", "nx", "py", "ny", "pz", "nz"), _faces(),
                                      strict=True)))  # fmt: skip
    for a, b in zip(cube.faces, by_name.faces, strict=True):
        np.testing.assert_array_equal(a, b)


def test_faces_of_different_sizes_are_refused_naming_them():
    faces = _faces()
    faces[4] = np.zeros((8, 8, 3), np.uint8)
    with pytest.raises(lc.ValidationError, match=r"face \+Z is 8 x 8 but face \+X is 4 x 4"):
        lc.CubeTexture(faces)


def test_non_square_faces_are_refused(tmp_path):
    faces = [tmp_path / f"{k}.png" for k in range(6)]
    for k, path in enumerate(faces):
        Image.fromarray(np.zeros((4, 6 if k == 2 else 4, 3), np.uint8)).save(path)
    with pytest.raises(lc.ValidationError, match=r"face \+Y \('.*2.png'\) is 6 x 4; cube faces "
                       "must be square"):  # fmt: skip
        lc.CubeTexture(faces)


def test_a_missing_face_file_names_its_path(tmp_path):
    faces = [tmp_path / f"{k}.png" for k in range(6)]
    for path in faces[:5]:
        Image.fromarray(np.zeros((4, 4, 3), np.uint8)).save(path)
    with pytest.raises(lc.ResourceError, match=r"texture image '.*5.png' does not exist"):
        lc.CubeTexture(faces)


def test_image_modes_follow_texture_rules(tmp_path):
    faces = [tmp_path / f"{k}.png" for k in range(6)]
    for path in faces:
        Image.fromarray(np.full((4, 4), 7, np.uint8), mode="L").save(path)
    cube = lc.CubeTexture(faces, colorspace="linear")
    np.testing.assert_array_equal(cube.faces[0][0, 0], [7, 7, 7, 255])
    Image.fromarray(np.zeros((4, 4), np.float32), mode="F").save(tmp_path / "f.tiff")
    with pytest.raises(lc.ResourceError, match="unsupported image mode 'F'"):
        lc.CubeTexture([tmp_path / "f.tiff"] * 6)


@pytest.mark.parametrize(
    "faces, message",
    [
        ([np.zeros((4, 4, 3), np.uint8)] * 5, "expected six faces .* got 5"),
        ("sky.png", "expected six faces"),
        ({"px": 1}, "missing nx, py, ny, pz, nz"),
        ([np.full((4, 4, 3), -1.0, np.float32)] * 6, r"face \+X: expected finite radiance"),
        ([np.zeros((4, 4, 3), np.int16)] * 6, r"face \+X: expected a uint8 image array"),
    ],
)
def test_bad_face_lists(faces, message):
    with pytest.raises(lc.ValidationError, match=message):
        lc.CubeTexture(faces)


def test_bad_colorspace_and_filter():
    with pytest.raises(lc.ValidationError, match="CubeTexture.colorspace: expected one of"):
        lc.CubeTexture(_faces(), colorspace="rec709")
    with pytest.raises(lc.ValidationError, match="CubeTexture.filter"):
        lc.CubeTexture(_faces(), filter="cubic")


# -- the face table --------------------------------------------------------------------------
def test_face_frames_are_upright_unmirrored_views():
    """right x up = -forward: each picture is what a camera looking along the face sees."""
    for forward, right, up in FACE_FRAMES:
        np.testing.assert_array_equal(np.cross(right, up), -forward)
    # side faces upright; +Y and -Y as the default camera (looking along -Z) tilted up / down
    assert all(FACE_FRAMES[k][2][1] == 1 for k in (0, 1, 4, 5))
    np.testing.assert_array_equal(FACE_FRAMES[2][2], [0, 0, 1])
    np.testing.assert_array_equal(FACE_FRAMES[3][2], [0, 0, -1])


@pytest.mark.parametrize("face", range(6))
def test_reference_lookup_inverts_the_face_directions(face):
    size = 5
    d = face_directions(face, size)
    found, row, column = ref.cube_texel(d, size)
    assert np.all(found == face)
    rows, columns = np.meshgrid(np.arange(size), np.arange(size), indexing="ij")
    np.testing.assert_array_equal(row, rows)
    np.testing.assert_array_equal(column, columns)


def test_reference_lookup_at_the_seams():
    """Just either side of the +X/+Z edge and of the +Y/-Z edge: the right face and the
    texel on the shared edge."""
    e = 1e-6
    face, row, column = ref.cube_texel(np.array([[1, 0.1, 1 - e], [1 - e, 0.1, 1]]), 8)
    assert face.tolist() == [0, 4]
    assert column.tolist() == [7, 0]  # +X's right edge meets +Z's left edge
    assert row.tolist() == [3, 3]
    face, row, column = ref.cube_texel(np.array([[0.1, 1, -1 + e], [0.1, 1 - e, -1]]), 8)
    assert face.tolist() == [2, 5]
    assert row.tolist() == [7, 0]  # +Y's bottom edge meets -Z's top edge
    assert column.tolist() == [4, 4]


def test_from_equirect_matches_the_reference_panorama_lookup():
    rng = np.random.default_rng(3)
    panorama = rng.integers(0, 256, (16, 32, 3), dtype=np.uint8)
    cube = lc.CubeTexture.from_equirect(panorama, size=8, colorspace="linear")
    assert cube.size == 8
    for face in range(6):
        d = face_directions(face, 8)
        x, y = ref.equirect_pixel(d, 32, 16)
        # bilinear between pixel centres, wrapping in x
        x, y = x - 0.5, y - 0.5
        x0, y0 = np.floor(x).astype(int), np.floor(y).astype(int)
        fx, fy = (x - x0)[..., None], (y - y0)[..., None]
        p = panorama.astype(float)
        ya, yb = np.clip(y0, 0, 15), np.clip(y0 + 1, 0, 15)
        value = ((p[ya, x0 % 32] * (1 - fx) + p[ya, (x0 + 1) % 32] * fx) * (1 - fy)
                 + (p[yb, x0 % 32] * (1 - fx) + p[yb, (x0 + 1) % 32] * fx) * fy)  # fmt: skip
        diff = np.abs(cube.faces[face][..., :3].astype(float) - value)
        assert diff.max() <= 0.5 + 1e-9, (face, diff.max())


def test_from_equirect_places_the_panorama_centre_along_minus_z():
    panorama = np.zeros((8, 16, 3), np.uint8)
    panorama[3:5, 7:9] = 255  # the centre: longitude 0, latitude 0
    panorama[3:5, 11:13] = (255, 0, 0)  # a quarter turn right: +X
    cube = lc.CubeTexture.from_equirect(panorama, 4, colorspace="linear")
    assert cube.faces[5][1:3, 1:3, 0].min() > 150  # -Z face centre: white
    assert cube.faces[5][1:3, 1:3, 1].min() > 150
    assert cube.faces[0][1:3, 1:3, 0].min() > 150 and cube.faces[0][1:3, 1:3, 1].max() < 60
    assert cube.size == 4 and lc.CubeTexture.from_equirect(panorama).size == 4


def test_from_equirect_refuses_other_shapes():
    with pytest.raises(lc.ValidationError, match=r"expected a 2:1 panorama .* got 30 x 16"):
        lc.CubeTexture.from_equirect(np.zeros((16, 30, 3), np.uint8))
    with pytest.raises(lc.ValidationError, match="size: expected a positive integer"):
        lc.CubeTexture.from_equirect(np.zeros((16, 32, 3), np.uint8), size=0)


def test_mirror_reflection_reference():
    n = np.array([0.0, 1.0, 0.0])
    np.testing.assert_allclose(ref.reflect([1.0, -1.0, 0.0], n), [1.0, 1.0, 0.0])
    d = ref.mirror_direction([0.0, 0.0, 0.0], n, [0.0, 1.0, 1.0])
    np.testing.assert_allclose(d, np.array([0.0, 1.0, -1.0]) / np.sqrt(2))
    np.testing.assert_allclose(ref.environment_mix([0.2, 0.2, 0.2], [1, 0, 0], 0.25),
                               [0.4, 0.15, 0.15])  # fmt: skip
