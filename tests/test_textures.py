"""Texture data, image loading, material parameters and the NumPy sampling reference (no GPU)."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

import luciole as lc
from luciole.errors import ResourceError, ValidationError
from luciole.reference.stylized import (
    cartoon_texture_color,
    posterize,
    sample_texture,
    srgb_to_linear,
    wrap_texel_index,
)


def _rgba(h=3, w=5, seed=0):
    return np.random.default_rng(seed).integers(0, 256, (h, w, 4), dtype=np.uint8)


# -- Texture from arrays ---------------------------------------------------------------------
def test_array_texture_keeps_rows_and_adds_opaque_alpha():
    rgb = _rgba()[..., :3].copy()
    tex = lc.Texture(rgb)
    assert tex.size == (5, 3) and tex.image.shape == (3, 5, 4)
    np.testing.assert_array_equal(tex.image[..., :3], rgb)  # row 0 stays the top row
    assert np.all(tex.image[..., 3] == 255) and not tex.has_transparency
    before = int(tex.image[0, 0, 0])
    rgb[0, 0, 0] = before ^ 0xFF  # the texture holds its own copy
    assert tex.image[0, 0, 0] == before
    with pytest.raises(ValueError):
        tex.image[0, 0, 0] = 1  # read-only


def test_array_texture_rejects_wrong_dtype_and_shape():
    with pytest.raises(ValidationError, match="uint8"):
        lc.Texture(np.zeros((4, 4, 3)))
    for shape in [(4, 4), (4, 4, 2), (4, 4, 5), (0, 4, 3), (2, 2, 2, 3)]:
        with pytest.raises(ValidationError, match="shape"):
            lc.Texture(np.zeros(shape, np.uint8))


@pytest.mark.parametrize(
    ("option", "value"),
    [("wrap", "mirror"), ("filter", "cubic"), ("colorspace", "rec709"), ("wrap", 3)],
)
def test_unknown_sampling_options_are_rejected(option, value):
    with pytest.raises(ValidationError, match=option):
        lc.Texture(_rgba(), **{option: value})


def test_sampling_options_are_settable_and_validated():
    tex = lc.Texture(_rgba(), wrap="CLAMP_TO_BORDER", border_color=(1, 0, 0))
    assert tex.wrap == "clamp_to_border"
    np.testing.assert_array_equal(tex.border_color, [1, 0, 0, 1])
    with pytest.raises(ValidationError, match="border_color"):
        tex.border_color = (2, 0, 0, 1)
    with pytest.raises(ValidationError, match="uv_scale"):
        tex.uv_scale = (1, np.nan)
    tex.uv_scale = 4
    np.testing.assert_array_equal(tex.uv_scale, [4, 4])


def test_set_image_bumps_the_version():
    tex = lc.Texture(_rgba())
    version = tex.version
    tex.set_image(_rgba(seed=1))
    assert tex.version == version + 1


def test_uv_offset_is_animatable():
    tex = lc.Texture(_rgba())
    tex.animate("uv_offset", [0, 2], [(0, 0), (1, 0.5)])
    tex.evaluate_animation(1.0)
    np.testing.assert_allclose(tex.uv_offset, [0.5, 0.25])


# -- loading files ---------------------------------------------------------------------------
def test_png_round_trip(tmp_path):
    pixels = _rgba(6, 4)
    path = tmp_path / "t.png"
    Image.fromarray(pixels, "RGBA").save(path)
    tex = lc.Texture(path)
    np.testing.assert_array_equal(tex.image, pixels)
    assert tex.path == path and "t.png" in repr(tex)


def test_jpeg_loads_as_opaque_rgba(tmp_path):
    path = tmp_path / "t.jpg"
    Image.fromarray(np.full((8, 8, 3), 120, np.uint8)).save(path, quality=95)
    tex = lc.Texture(str(path))
    assert tex.image.shape == (8, 8, 4)
    assert np.all(np.abs(tex.image[..., :3].astype(int) - 120) <= 2)
    assert np.all(tex.image[..., 3] == 255)


def test_missing_file_names_the_path(tmp_path):
    missing = tmp_path / "nope" / "wood.png"
    with pytest.raises(ResourceError, match="wood.png"):
        lc.Texture(missing)
    with pytest.raises(ResourceError, match="folder"):
        lc.Texture(tmp_path)


def test_unreadable_file_names_the_path(tmp_path):
    path = tmp_path / "broken.png"
    path.write_bytes(b"not an image at all")
    with pytest.raises(ResourceError, match="broken.png"):
        lc.Texture(path)


def test_palette_with_transparency_becomes_rgba(tmp_path):
    image = Image.new("P", (4, 2))
    image.putpalette([255, 0, 0, 0, 255, 0] + [0] * 762)
    image.putdata([0, 1, 0, 1, 1, 0, 1, 0])
    image.info["transparency"] = 1
    path = tmp_path / "p.png"
    image.save(path, transparency=1)
    tex = lc.Texture(path)
    assert tex.has_transparency
    np.testing.assert_array_equal(tex.image[0, 0], [255, 0, 0, 255])
    assert tex.image[0, 1, 3] == 0


def test_sixteen_bit_grey_is_scaled_to_eight_bits(tmp_path):
    values = np.array([[0, 256 * 100 + 7], [65535, 256 * 200]], np.uint16)
    path = tmp_path / "g16.png"
    Image.fromarray(values).save(path)
    tex = lc.Texture(path)
    np.testing.assert_array_equal(tex.image[..., 0], [[0, 100], [255, 200]])
    np.testing.assert_array_equal(tex.image[..., 0], tex.image[..., 2])


def test_cmyk_is_converted_and_float_images_are_rejected(tmp_path):
    cmyk = tmp_path / "c.jpg"
    Image.new("CMYK", (4, 4), (0, 255, 255, 0)).save(cmyk)
    red = lc.Texture(cmyk).image[0, 0]
    assert red[0] > 200 and red[1] < 60 and red[2] < 60
    with pytest.raises(ResourceError, match="mode 'F'"):
        lc.Texture(Image.new("F", (2, 2)))


# -- generated textures ----------------------------------------------------------------------
def test_checker_and_ramp():
    tex = lc.textures.checker(2, 4, colors=((1, 1, 1), (0, 0, 0)), filter="nearest")
    np.testing.assert_array_equal(
        tex.image[..., 0], [[255, 255, 0, 0]] * 2 + [[0, 0, 255, 255]] * 2
    )
    assert tex.filter == "nearest"
    ramp = lc.textures.ramp([0.2, (1, 0, 0)])
    assert ramp.size == (2, 1) and ramp.wrap == "clamp_to_edge" and ramp.filter == "nearest"
    np.testing.assert_array_equal(ramp.image[0, 1], [255, 0, 0, 255])
    with pytest.raises(ValidationError):
        lc.textures.ramp([])
    with pytest.raises(ValidationError):
        lc.textures.ramp([1.5])


# -- materials -------------------------------------------------------------------------------
def test_phong_material_texture_and_cutoff():
    material = lc.PhongMaterial(texture=_rgba(), alpha_cutoff=0.5)
    assert isinstance(material.texture, lc.Texture)
    copy = material.copy(diffuse=0.2)
    assert copy.texture is material.texture and copy.alpha_cutoff == 0.5
    for bad in (-0.1, 1.5, np.nan):
        with pytest.raises(ValidationError, match="alpha_cutoff"):
            lc.PhongMaterial(alpha_cutoff=bad)
    with pytest.raises(ValidationError, match="texture"):
        lc.PhongMaterial(texture=42)
    assert lc.materials.BRONZE.texture is None  # the presets are untouched


def test_cartoon_material_validation_and_animation():
    tex = lc.Texture(_rgba())
    material = lc.CartoonTextureMaterial(0.1, 0.8, 0.5, 32, tex)
    assert material.steps == 8 and material.alpha_cutoff == 0.8
    with pytest.raises(ValidationError, match="steps"):
        lc.CartoonTextureMaterial(0.1, 0.8, 0.5, 32, tex, steps=0.5)
    with pytest.raises(ValidationError, match="alpha_cutoff"):
        lc.CartoonTextureMaterial(0.1, 0.8, 0.5, 32, tex, alpha_cutoff=1.2)
    with pytest.raises(ValidationError, match="texture"):
        lc.CartoonTextureMaterial(0.1, 0.8, 0.5, 32)
    material.animate("steps", [0, 1], [8, 2])
    material.evaluate_animation(0.5)
    assert material.steps == 5
    copy = material.copy()
    assert isinstance(copy, lc.CartoonTextureMaterial) and copy.steps == 5


def test_toon_material_bands():
    toon = lc.ToonMaterial()
    np.testing.assert_array_equal(toon.thresholds, [0.8, 0.4, 0.0])
    np.testing.assert_array_equal(toon.levels, [1.0, 0.8, 0.3])
    with pytest.raises(ValidationError, match="decreasing"):
        lc.ToonMaterial(thresholds=(0.2, 0.5, 0.0))
    with pytest.raises(ValidationError, match="one level per threshold"):
        toon.thresholds = (0.5, 0.0)
    toon.set_bands((0.5, 0.0), (1.0, 0.5))
    with pytest.raises(ValidationError, match="1 to 8"):
        toon.set_bands(np.linspace(0.9, 0, 9), np.ones(9))
    with pytest.raises(ValidationError, match="rim"):
        toon.rim = "yes"
    with pytest.raises(ValidationError, match="rim_threshold"):
        toon.rim_threshold = 2


def test_toon_bands_animate_together():
    toon = lc.ToonMaterial()
    toon.animate("thresholds", [0, 1], [(0.8, 0.4, 0.0), (0.6, 0.2, 0.1)])
    toon.animate("levels", [0, 1], [(1.0, 0.8, 0.3), (1.0, 0.5, 0.1)])
    toon.evaluate_animation(0.5)
    np.testing.assert_allclose(toon.thresholds, [0.7, 0.3, 0.05])
    np.testing.assert_allclose(toon.levels, [1.0, 0.65, 0.2])


# -- the NumPy reference ---------------------------------------------------------------------
def test_posterize_and_cartoon_colour():
    np.testing.assert_allclose(
        posterize([0.0, 0.124, 0.125, 0.99, 1.0], 8), [0, 0, 0.125, 0.875, 1]
    )
    texel = np.array([1.0, 1.0, 1.0, 1.0])  # length 2: sqrt 2 = 1.414 -> floor(11.3)/8
    np.testing.assert_allclose(cartoon_texture_color(texel, 8), texel * 11 / 8)
    np.testing.assert_allclose(cartoon_texture_color(np.zeros(4), 8), 0)


def test_srgb_decoding_known_values():
    np.testing.assert_allclose(srgb_to_linear([0.0, 0.04045, 0.5, 1.0]),
                               [0.0, 0.04045 / 12.92, 0.214041, 1.0], atol=1e-6)  # fmt: skip


def test_wrap_indices():
    index = np.arange(-4, 8)
    np.testing.assert_array_equal(wrap_texel_index(index, 4, "repeat"), [0, 1, 2, 3] * 3)
    np.testing.assert_array_equal(
        wrap_texel_index(index, 4, "mirrored_repeat"), [3, 2, 1, 0, 0, 1, 2, 3, 3, 2, 1, 0]
    )
    np.testing.assert_array_equal(wrap_texel_index(index, 4, "clamp_to_edge"),
                                  [0] * 4 + [0, 1, 2, 3] + [3] * 4)  # fmt: skip
    assert list(wrap_texel_index([-1, 0, 4], 4, "clamp_to_border")) == [-1, 0, -1]


def test_reference_sampling_flips_rows_and_filters():
    pixels = np.zeros((2, 2, 4), np.uint8)
    pixels[0, 0] = (255, 0, 0, 255)  # top left
    pixels[1, 0] = (0, 0, 255, 255)  # bottom left
    tex = lc.Texture(pixels, filter="nearest")
    np.testing.assert_allclose(sample_texture(tex, [0.25, 0.75]), [1, 0, 0, 1])
    np.testing.assert_allclose(sample_texture(tex, [0.25, 0.25]), [0, 0, 1, 1])
    middle = sample_texture(tex, [0.25, 0.5], filter="linear")
    np.testing.assert_allclose(middle, [0.5, 0, 0.5, 1])
