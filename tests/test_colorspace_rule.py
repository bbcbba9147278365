"""One colour-space rule for every image: by default (``colorspace="auto"``) a Texture and a
CubeTexture show as painted in the output the renderer writes; "linear" and "srgb" are
explicit choices; a normal map is read as stored."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from luciole.textures import effective_colorspace

PAINTED = 230  # a face stored as 230 showed as 202 in the skybox, 230 as a texture


def _texture_and_skybox(texture_space=None, cube_space=None):
    """A plane showing the image as an emissive map, in front of the same image as a sky."""
    pixels = np.full((4, 4, 3), PAINTED, np.uint8)
    texture = (
        lc.Texture(pixels)
        if texture_space is None
        else lc.Texture(pixels, colorspace=texture_space)
    )
    faces = [pixels] * 6
    cube = (
        lc.CubeTexture(faces)
        if cube_space is None
        else lc.CubeTexture(faces, colorspace=cube_space)
    )
    scene = lc.Scene(background=cube)
    material = lc.PhongMaterial(0, 0, 0, emissive=1.0, emissive_map=texture)
    scene.add(lc.Mesh(lc.geometry.plane(1.0, 1.0), material,
                      rotation=lc.math.quat_from_axis_angle((1, 0, 0), 90)))  # fmt: skip
    return scene, lc.PerspectiveCamera(fov=60.0, position=(0, 0, 2), target=(0, 0, 0))


@pytest.mark.parametrize("output", ["linear", "srgb"])
def test_the_same_image_shows_the_same_colour_as_texture_and_skybox(make_renderer, output):
    scene, camera = _texture_and_skybox()
    image = make_renderer(32, 32, colorspace=output).render(scene, camera).astype(int)
    sky, plane = image[0, 0], image[16, 16]
    assert abs(sky - plane).max() <= 1, (sky, plane)
    assert abs(plane - PAINTED).max() <= 1  # as painted, in either output


def test_explicit_choices_stay_as_given(make_renderer):
    scene, camera = _texture_and_skybox(texture_space="srgb", cube_space="linear")
    image = make_renderer(32, 32).render(scene, camera).astype(int)
    decoded = round(((PAINTED / 255 + 0.055) / 1.055) ** 2.4 * 255)  # 202
    assert image[0, 0].tolist() == [PAINTED] * 3  # "linear": as stored
    assert abs(image[16, 16] - decoded).max() <= 1  # "srgb": decoded for the linear output


def test_the_rule():
    assert effective_colorspace("auto", "linear") == "linear"
    assert effective_colorspace("auto", "srgb") == "srgb"
    assert effective_colorspace("auto", "srgb", data=True) == "linear"  # normal maps
    assert effective_colorspace("linear", "srgb") == "linear"
    assert effective_colorspace("srgb", "linear") == "srgb"
    assert lc.Texture(np.zeros((2, 2, 3), np.uint8)).colorspace == "auto"
    with pytest.raises(lc.ValidationError, match="colorspace"):
        lc.Texture(np.zeros((2, 2, 3), np.uint8), colorspace="rec709")
