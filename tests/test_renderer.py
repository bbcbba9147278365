"""Renderer behaviour: resource reuse, run-time light counts, sizes, multisampling, errors."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from luciole.errors import ShaderError, ValidationError
from luciole.gl.programs import build_program
from luciole.gl.renderer import Renderer
from luciole.shaders.compose import compose


def _scene():
    scene = lc.Scene(background=(0.1, 0.2, 0.3))
    scene.add(lc.Mesh(lc.geometry.sphere(1.0), lc.materials.GOLD))
    light = scene.add(lc.PointLight(position=(2, 2, 2)))
    return scene, light, lc.PerspectiveCamera(position=(0, 0, 4), target=(0, 0, 0))


def test_image_shape_dtype_and_orientation(make_renderer):
    scene = lc.Scene(background=(1.0, 0.0, 0.0))
    # A quad covering only the top half of an orthographic view: row 0 must be the top.
    scene.add(
        lc.Mesh(
            lc.geometry.plane(4.0, 1.0),
            lc.PhongMaterial(1.0, 0.0, 0.0),
            translation=(0, 0.5, 0),
            rotation=lc.math.quat_from_axis_angle((1, 0, 0), 90),
        )
    )
    scene.add(lc.DirectionalLight(direction=(0, 0, -1), ambient=(0, 1, 0)))
    camera = lc.OrthographicCamera(height=2.0, position=(0, 0, 5), target=(0, 0, 0))
    image = make_renderer(40, 20).render(scene, camera)
    assert image.shape == (20, 40, 3) and image.dtype == np.uint8
    assert tuple(image[2, 20]) == (0, 255, 0)  # top: the quad, lit by green ambient
    assert tuple(image[17, 20]) == (255, 0, 0)  # bottom: background


def test_meshes_upload_once_and_lights_only_when_changed(make_renderer):
    renderer = make_renderer(32, 24)
    scene, light, camera = _scene()
    first = renderer.render(scene, camera)
    assert renderer.geometries.uploads == 1 and renderer.light_uploads == 1
    again = renderer.render(scene, camera)
    assert renderer.geometries.uploads == 1 and renderer.light_uploads == 1
    np.testing.assert_array_equal(first, again)
    light.position = (-2, 2, 2)
    moved = renderer.render(scene, camera)
    assert renderer.light_uploads == 2 and renderer.geometries.uploads == 1
    assert not np.array_equal(first, moved)


def test_geometry_reuploaded_after_change(make_renderer):
    renderer = make_renderer(32, 24)
    scene, _, camera = _scene()
    renderer.render(scene, camera)
    mesh = scene.meshes()[0]
    mesh.geometry.set_arrays(
        mesh.geometry.positions * 0.5,
        mesh.geometry.normals,
        mesh.geometry.uvs,
        mesh.geometry.indices,
    )
    renderer.render(scene, camera)
    assert renderer.geometries.uploads == 2


def test_light_counts_compile_once_and_large_sets_never(make_renderer):
    """Up to COMPILED_COUNT_LIMIT lights in the block, the counts are compiled in: one program
    per set of counts, kept. Past it (or in the texture) the run-time-count programs, compiled
    with the first frame, serve any number of lights: nothing compiles."""
    renderer = make_renderer(32, 24)
    scene, _, camera = _scene()
    renderer.render(scene, camera)
    programs = dict(renderer.programs._programs)
    extra = [scene.add(lc.SpotLight(position=(0, 3, 0))) for _ in range(40)]
    renderer.render(scene, camera)
    assert renderer.lights.compiled_counts is None
    for light in extra:
        scene.remove(light)
    renderer.render(scene, camera)
    assert renderer.programs._programs == programs
    sun = scene.add(lc.DirectionalLight())
    renderer.render(scene, camera)
    assert renderer.lights.compiled_counts == (1, 1, 0, 0)
    assert len(renderer.programs._programs) == len(programs) + 1  # the new set of counts
    programs = dict(renderer.programs._programs)
    scene.remove(sun)
    renderer.render(scene, camera)
    scene.add(sun)
    renderer.render(scene, camera)
    assert renderer.programs._programs == programs
    assert renderer.stats["spot_lights"] == 0 and renderer.stats["directional_lights"] == 1


def test_compiled_light_counts_draw_what_run_time_counts_draw(make_renderer, monkeypatch):
    """Every kind, one spot and the directional light casting: compiled counts (unrolled
    loops, only the casting records looking up shadows) give the run-time counts' image bit
    for bit."""
    from luciole.gl import light_store

    scene, _, camera = _scene()
    scene.add(lc.Mesh(lc.geometry.plane(8, 8), lc.materials.PEARL, translation=(0, -1.2, 0)))
    scene.add(lc.DirectionalLight(direction=(0.3, -1, -0.2), diffuse=0.2, specular=0.0,
                                  cast_shadow=True))  # fmt: skip
    lamp = scene.add(lc.SpotLight(position=(-1, 3, 1), direction=(0.3, -1, -0.3), diffuse=0.6,
                                  specular=0.0, cast_shadow=True))  # fmt: skip
    scene.add(lc.SpotLight(position=(1, 3, 2), direction=(-0.3, -1, -0.5), diffuse=0.5))
    scene.add(lc.PointLight(position=(-2, 1, 2), diffuse=(0.2, 0.3, 0.6), linear=0.4))
    compiled = make_renderer(64, 48)
    image = compiled.render(scene, camera)
    assert compiled.lights.compiled_counts == (1, 2, 2, 0b1001)  # the sun and the first spot
    monkeypatch.setattr(light_store, "COMPILED_COUNT_LIMIT", 0)
    run_time = make_renderer(64, 48)
    reference = run_time.render(scene, camera)
    assert run_time.lights.compiled_counts is None
    np.testing.assert_array_equal(image, reference)
    monkeypatch.undo()
    lamp.cast_shadow = False  # the spot's shadow is in the picture: its mask bit matters
    unshadowed = compiled.render(scene, camera)
    assert (unshadowed.astype(int) - image).max() > 30


def test_zero_lights_is_black_not_stale(make_renderer):
    """The original framework left the old light count in place when a kind became empty."""
    renderer = make_renderer(32, 24)
    scene, light, camera = _scene()
    assert renderer.render(scene, camera)[12, 16].max() > 50
    scene.remove(light)
    assert renderer.render(scene, camera)[12, 16].max() == 0


def test_hidden_nodes_and_disabled_lights(make_renderer):
    renderer = make_renderer(32, 24)
    scene, light, camera = _scene()
    light.enabled = False
    assert renderer.render(scene, camera)[12, 16].max() == 0
    scene.meshes()[0].visible = False
    assert tuple(renderer.render(scene, camera)[12, 16]) == (26, 51, 76)


def test_multisampling_smooths_edges_only(make_renderer):
    scene, _, camera = _scene()
    plain = make_renderer(64, 48).render(scene, camera)
    smooth = make_renderer(64, 48, samples=4).render(scene, camera)
    assert smooth.shape == plain.shape
    differs = np.any(plain != smooth, axis=2)
    assert 0 < differs.mean() < 0.2  # edge pixels change, the interior does not
    assert np.abs(plain[24, 32].astype(int) - smooth[24, 32]).max() <= 1


def test_resize_and_render_size_validation(make_renderer):
    renderer = make_renderer(32, 24)
    scene, _, camera = _scene()
    renderer.resize(50, 30)
    assert renderer.render(scene, camera).shape == (30, 50, 3)
    for size in [(0, 10), (10, 0), (-1, 5), (2.5, 4)]:
        with pytest.raises(ValidationError, match="render size"):
            renderer.resize(*size)
    with pytest.raises(ValidationError, match="render size"):
        lc.render(scene, camera, 0, 10)
    with pytest.raises(ValidationError, match="samples"):
        make_renderer(8, 8, samples=3)


def test_render_needs_a_camera(make_renderer):
    scene, _, camera = _scene()
    with pytest.raises(ValidationError, match="camera"):
        make_renderer(8, 8).render(scene)
    scene.camera = camera
    assert make_renderer(8, 8).render(scene).shape == (8, 8, 3)


def test_module_level_render_reuses_its_renderer():
    scene, _, camera = _scene()
    a = lc.render(scene, camera, 30, 20)
    b = lc.render(scene, camera, 60, 40)
    assert a.shape == (20, 30, 3) and b.shape == (40, 60, 3)


def test_shader_error_names_glsl_file_and_line(tmp_path, gl_context):
    broken = tmp_path / "broken.frag"
    broken.write_text(
        '#version 330 core\n#include "attenuation"\nout vec4 f_color;\n'
        "void main() {\n    f_color = vec4(undefined_thing);\n}\n"
    )
    with pytest.raises(ShaderError) as info:
        build_program(gl_context, "surface.vert", str(broken))
    message = str(info.value)
    assert "broken.frag:5" in message and "undefined_thing" in message


def test_unknown_include_is_an_error(tmp_path):
    program = tmp_path / "p.frag"
    program.write_text('#version 330 core\n#include "no_such_chunk"\nvoid main() {}\n')
    with pytest.raises(ShaderError, match=r"p\.frag:2: unknown shader chunk 'no_such_chunk'"):
        compose(program)


def test_chunks_included_once_and_line_map(tmp_path):
    program = tmp_path / "twice.frag"
    program.write_text('#version 330 core\n#include "attenuation"\n#include "attenuation"\n')
    source = compose(program)
    assert source.text.count("float attenuation(") == 1
    assert source.text.startswith("#version 330 core\n#line 2 0\n")
    assert any(f.endswith("attenuation.glsl") for f in source.files)


def test_info_reports_the_context(make_renderer):
    info = make_renderer(8, 8).info()
    assert set(info) >= {"renderer", "version", "vendor", "backend", "glsl"}
    assert info["version"] != "?"


def test_light_storage_switches_past_the_block_capacity_without_compiling(make_renderer):
    """Records live in a uniform block, or in a data texture once they do not fit; both
    program variants exist from the first frame, so crossing over compiles nothing."""
    renderer = make_renderer(48, 36)
    scene, _, camera = _scene()
    small = renderer.render(scene, camera)
    assert not renderer.lights.in_texture
    programs = dict(renderer.programs._programs)
    capacity = renderer.lights.capacity
    extra = [
        scene.add(lc.PointLight(position=(0, 50, 0), diffuse=0.0, specular=0.0))
        for _ in range(capacity)
    ]
    big = renderer.render(scene, camera)
    assert renderer.lights.in_texture
    for light in extra:
        scene.remove(light)
    again = renderer.render(scene, camera)
    assert not renderer.lights.in_texture
    assert renderer.programs._programs == programs
    # Dark lights change nothing: both storages give the same picture.
    np.testing.assert_array_equal(small, big)
    np.testing.assert_array_equal(small, again)


def test_camera_outside_the_scene_is_animated_too(make_renderer):
    scene, _, _ = _scene()
    camera = lc.PerspectiveCamera(position=(0, 0, 4), target=(0, 0, 0))
    camera.animate("fov", [0.0, 1.0], [30.0, 90.0])
    renderer = make_renderer(32, 24)
    renderer.render(scene, camera, time=1.0)
    assert camera.fov == 90.0
    assert (
        renderer.render(scene, camera, time=0.0).tolist()
        != renderer.render(scene, camera, time=1.0).tolist()
    )


def test_renderers_on_different_contexts_take_turns(make_renderer):
    """Each renderer makes its own context current, borrowed or owned, before touching GL."""
    from luciole.gl.context import create_context

    scene, _, camera = _scene()
    first = make_renderer(40, 30)
    expected = first.render(scene, camera)
    other = create_context()  # now current
    # Shift the new context's object names, so that drawing in the wrong context cannot pass
    # by accident (fresh contexts hand out the same names).
    junk = [other.texture((4, 4), 4) for _ in range(5)] + [other.buffer(b"1234") for _ in range(5)]
    second = Renderer(40, 30, ctx=other)
    owned = Renderer(40, 30)
    try:
        for _ in range(2):
            for renderer in (second, first, owned):
                np.testing.assert_array_equal(renderer.render(scene, camera), expected)
    finally:
        for obj in junk:
            obj.release()
        for renderer in (second, owned):
            renderer.release()
        other.release()


def test_alternating_textured_materials_keep_their_own_textures(make_renderer):
    """Bindings are skipped only between consecutive draws of one material: alternating two
    textured materials (one texture unit between them) must still show each its own."""
    red = np.zeros((2, 2, 3), np.uint8)
    red[..., 0] = 255
    blue = np.zeros((2, 2, 3), np.uint8)
    blue[..., 2] = 255
    materials = [
        lc.PhongMaterial(
            ambient=1.0, diffuse=0.0, specular=0.0, texture=lc.Texture(t, filter="nearest")
        )
        for t in (red, blue)
    ]
    scene = lc.Scene(background=0.0)
    up = lc.math.quat_from_axis_angle((1, 0, 0), 90)  # planes facing +Z, toward the camera
    for i in range(6):
        scene.add(lc.Mesh(lc.geometry.plane(0.8, 0.8), materials[i % 2],
                          translation=(i - 2.5, 0, 0), rotation=up))  # fmt: skip
    scene.add(lc.DirectionalLight(direction=(0, 0, -1), ambient=1.0, diffuse=0.0, specular=0.0))
    camera = lc.OrthographicCamera(height=2.0, position=(0, 0, 5), target=(0, 0, 0))
    image = make_renderer(120, 40).render(scene, camera)
    for i in range(6):
        colour = tuple(image[20, 10 + 20 * i])
        assert colour == ((255, 0, 0) if i % 2 == 0 else (0, 0, 255)), (i, colour)
