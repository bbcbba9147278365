"""The light record layout: packing, the cone coefficients, the generated GLSL."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from luciole.reference import spot_factor
from luciole.render.light_packing import (
    LIGHT_LAYOUT,
    LIGHT_TEXELS,
    LIGHTS_PER_ROW,
    cone_coefficients,
    field_slice,
    light_record_glsl,
    pack_lights,
)


@pytest.mark.parametrize(
    ("inner", "outer"), [(20.0, 40.0), (10.0, 11.0), (1.0, 90.0), (30.0, 30.0)]
)
def test_cone_coefficients_reproduce_the_spot_factor(inner, outer):
    cos_theta = np.cos(np.radians(np.linspace(0.0, 95.0, 2001)))
    scale, bias = cone_coefficients(inner, outer)
    factor = np.clip(cos_theta * scale + bias, 0.0, 1.0)
    expected = spot_factor(cos_theta, np.cos(np.radians(inner)), np.cos(np.radians(outer)))
    if inner == outer:  # the hard edge is HARD_EDGE wide in cosine: compare away from it
        far = np.abs(cos_theta - np.cos(np.radians(outer))) > 1e-5
        np.testing.assert_array_equal(factor[far], expected[far])
    else:
        np.testing.assert_allclose(factor, expected, atol=1e-12)


def test_records_sorted_by_kind_in_world_space():
    parent = lc.Node(translation=(10, 0, 0))
    spot = parent.add(lc.SpotLight(position=(0, 2, 0), direction=(0, -2, 0), diffuse=(1, 0, 0)))
    point = lc.PointLight(position=(1, 2, 3), linear=0.5, quadratic=0.25)
    sun = lc.DirectionalLight(direction=(0, 0, -3))
    packed = pack_lights([spot, point, sun])
    assert (packed.directional_count, packed.point_count, packed.spot_count) == (1, 1, 1)
    fields = {name: (texel, sw) for name, texel, sw in LIGHT_LAYOUT}

    def field(row, name):
        texel, sw = fields[name]
        start = texel * 4 + "xyzw".index(sw[0])
        return packed.records[row, start : start + len(sw)]

    np.testing.assert_allclose(field(0, "position"), (0, 0, 1))  # unit vector to the sun
    np.testing.assert_allclose(field(1, "position"), (1, 2, 3))
    np.testing.assert_allclose(field(1, "quadratic"), [0.25])
    np.testing.assert_allclose(field(2, "position"), (10, 2, 0))
    np.testing.assert_allclose(field(2, "spot_axis"), (0, 1, 0))
    np.testing.assert_allclose(field(2, "diffuse"), (1, 0, 0))


def test_texture_rows_hold_every_record():
    lights = [lc.PointLight(position=(i, 0, 0)) for i in range(LIGHTS_PER_ROW + 3)]
    rows = pack_lights(lights).texture_rows()
    assert rows.shape == (2, LIGHTS_PER_ROW * LIGHT_TEXELS, 4)
    assert rows[1, LIGHT_TEXELS * 2, 0] == LIGHTS_PER_ROW + 2  # x of the last light


def test_generated_glsl_names_every_field():
    glsl = light_record_glsl()
    for name, texel, sw in LIGHT_LAYOUT:
        assert f"light.{name} = t{texel}.{sw};" in glsl


def test_packing_matches_each_lights_own_world_values():
    """The batched packing (world matrices per parent, stored values) agrees with the
    per-light properties, for lights under nested, rotated and scaled parents."""
    rng = np.random.default_rng(1)
    scene = lc.Scene()
    rig = scene.add(
        lc.Node(translation=(1, 2, 3), rotation=lc.math.quat_from_axis_angle((0, 1, 1), 40))
    )
    sub = rig.add(lc.Node(translation=(0, 1, 0), scale=(2.0, 1.0, 0.5)))
    for k in range(60):
        parent = (scene, rig, sub)[k % 3]
        if k % 3 == 0:
            parent.add(lc.DirectionalLight(direction=rng.normal(size=3)))
        elif k % 3 == 1:
            parent.add(lc.PointLight(position=rng.normal(size=3), linear=0.3, diffuse=0.4))
        else:
            parent.add(
                lc.SpotLight(position=rng.normal(size=3), direction=rng.normal(size=3), range=3)
            )
    packed = pack_lights(scene.lights())
    lights = (
        [lt for lt in scene.lights() if type(lt) is lc.DirectionalLight]
        + [lt for lt in scene.lights() if type(lt) is lc.PointLight]
        + [lt for lt in scene.lights() if type(lt) is lc.SpotLight]
    )
    for row, light in zip(packed.records, lights, strict=True):
        if isinstance(light, lc.PointLight):
            np.testing.assert_allclose(
                row[field_slice("position")], light.world_position, rtol=1e-6
            )
            assert row[field_slice("range")][0] == pytest.approx(light.effective_range, rel=1e-6)
        if isinstance(light, (lc.DirectionalLight, lc.SpotLight)):
            name = "position" if isinstance(light, lc.DirectionalLight) else "spot_axis"
            np.testing.assert_allclose(row[field_slice(name)], -light.world_direction, atol=1e-6)
