"""Scene files: the TOML format, its validation and every bad-input message (no GPU needed)."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest

import luciole as lc
from luciole.errors import SceneFileError
from luciole.io import scene_build, scene_schema
from luciole.io.scene_file import LoadedScene, load_scene, loads_scene
from luciole.math.quaternion import quat_from_axis_angle, quat_multiply

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "practical6.toml"

MESH = 'type = "mesh"\ngeometry = { primitive = "box" }\n'


def load(tmp_path: Path, text: str, name: str = "scene.toml") -> LoadedScene:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return load_scene(path)


def error_of(tmp_path: Path, text: str, name: str = "scene.toml") -> SceneFileError:
    with pytest.raises(SceneFileError) as info:
        load(tmp_path, text, name)
    return info.value


# -- the practical-6 example -------------------------------------------------------------------
def test_practical6_example_has_the_reports_values():
    loaded = load_scene(EXAMPLE)
    scene = loaded.scene
    assert (loaded.width, loaded.height) == (1280, 720)
    np.testing.assert_allclose(scene.background, 0.8)
    assert scene.duration == 4.0
    ground, bronze, emerald = scene.meshes()
    assert ground.name == "ground"
    np.testing.assert_allclose(ground.translation, (0, -1.2, 0))
    np.testing.assert_allclose(ground.geometry.bounds, [[-10, -0.1, -10], [10, 0.1, 10]], atol=1e-6)
    for mesh, preset, x in ((ground, lc.materials.PEARL, 0.0), (bronze, lc.materials.BRONZE, -2.0),
                            (emerald, lc.materials.EMERALD, 2.0)):  # fmt: skip
        np.testing.assert_allclose(mesh.material.diffuse, preset.diffuse)
        assert mesh.material.shininess == preset.shininess
        assert mesh.translation[0] == x
    assert bronze.geometry is emerald.geometry  # one monkey geometry, uploaded once
    assert bronze.geometry.triangle_count == lc.geometry.monkey().triangle_count

    sun, red, blue, spot = scene.lights()
    assert isinstance(sun, lc.DirectionalLight)
    np.testing.assert_allclose(sun.direction, (0, -1, -1))
    np.testing.assert_allclose(sun.diffuse, (0.3, 0.3, 0.1))
    np.testing.assert_allclose(sun.specular, (0.3, 0.3, 0.1))
    for light, x, colour in ((red, -8, (1, 0, 0)), (blue, 8, (0, 0, 1))):
        assert type(light) is lc.PointLight
        np.testing.assert_allclose(light.position, (x, 5, 5))
        np.testing.assert_allclose(light.diffuse, colour)
        assert (light.constant, light.linear, light.quadratic) == (1.0, 0.5, 0.0)
    assert isinstance(spot, lc.SpotLight)
    np.testing.assert_allclose(spot.position, (0, 5, -8))
    np.testing.assert_allclose(spot.direction, (0, -1, 1))
    np.testing.assert_allclose(spot.diffuse, 0.5)
    assert (spot.constant, spot.linear, spot.quadratic) == (1.0, 0.0, 0.0)
    assert (spot.inner_angle, spot.outer_angle) == (20.0, 40.0)
    assert isinstance(loaded.camera, lc.PerspectiveCamera)
    assert loaded.camera is scene.camera
    assert loaded.camera.fov == 45.0


# -- forms the format accepts ------------------------------------------------------------------
def test_defaults_without_any_table():
    loaded = loads_scene("")
    assert (loaded.width, loaded.height, loaded.samples) == (640, 480, 0)
    assert isinstance(loaded.camera, lc.PerspectiveCamera)
    assert loaded.scene.children == ()


def test_render_table_forms(tmp_path):
    assert load(tmp_path, '[render]\nsize = "320x200"\nsamples = 4').width == 320
    loaded = load(tmp_path, "[render]\nwidth = 64\nheight = 48")
    assert (loaded.width, loaded.height) == (64, 48)


def test_colours_accept_grey_numbers_and_rgb_lists(tmp_path):
    loaded = load(
        tmp_path,
        """
        [scene]
        background = [0.1, 0.2, 0.3]
        [[node]]
        type = "point"
        diffuse = 2
        ambient = [0.1, 0, 0]
    """,
    )
    np.testing.assert_allclose(loaded.scene.background, (0.1, 0.2, 0.3))
    light = loaded.scene.lights()[0]
    np.testing.assert_allclose(light.diffuse, (2, 2, 2))
    np.testing.assert_allclose(light.ambient, (0.1, 0, 0))


def test_rotation_forms(tmp_path):
    loaded = load(
        tmp_path,
        f"""
        [[node]]
        name = "quat"
        {MESH}rotation = [0, 0.7071067811865476, 0, 0.7071067811865476]
        [[node]]
        name = "axis"
        {MESH}rotation = {{ angle = 90, axis = [0, 2, 0] }}
        [[node]]
        name = "euler"
        {MESH}rotation = {{ euler = [30, 45, 0] }}
        [[node]]
        name = "euler_zyx"
        {MESH}rotation = {{ euler = [30, 45, 0], order = "ZYX" }}
    """,
    )
    find = loaded.scene.find
    quarter_turn = quat_from_axis_angle((0, 1, 0), 90)
    np.testing.assert_allclose(find("quat").rotation, quarter_turn, atol=1e-12)
    np.testing.assert_allclose(find("axis").rotation, quarter_turn, atol=1e-12)
    qx, qy = quat_from_axis_angle((1, 0, 0), 30), quat_from_axis_angle((0, 1, 0), 45)
    np.testing.assert_allclose(find("euler").rotation, quat_multiply(qy, qx), atol=1e-12)
    np.testing.assert_allclose(find("euler_zyx").rotation, quat_multiply(qx, qy), atol=1e-12)


def test_scale_matrix_and_geometry_transform(tmp_path):
    loaded = load(
        tmp_path,
        f"""
        [[node]]
        name = "a"
        {MESH}scale = 2
        geometry_translation = [0, 1, 0]
        geometry_scale = [1, 3, 1]
        [[node]]
        name = "b"
        {MESH}matrix = [[1, 0, 0, 5], [0, 1, 0, 6], [0, 0, 1, 7], [0, 0, 0, 1]]
    """,
    )
    a, b = loaded.scene.find("a"), loaded.scene.find("b")
    np.testing.assert_allclose(a.scale, (2, 2, 2))
    np.testing.assert_allclose(a.geometry_translation, (0, 1, 0))
    np.testing.assert_allclose(a.geometry_scale, (1, 3, 1))
    np.testing.assert_allclose(b.translation, (5, 6, 7))


def test_hierarchy_by_nesting_and_by_parent_name(tmp_path):
    loaded = load(
        tmp_path,
        f"""
        [[node]]
        name = "lamp"
        type = "point"
        parent = "arm"
        position = [0, 1, 0]
        [[node]]
        name = "body"
        type = "group"
        translation = [10, 0, 0]
        [[node.children]]
        name = "arm"
        {MESH}translation = [0, 2, 0]
    """,
    )
    find = loaded.scene.find
    assert loaded.scene.children == (find("body"),)
    assert find("arm").parent is find("body")
    assert find("lamp").parent is find("arm")
    np.testing.assert_allclose(find("lamp").world_position, (10, 3, 0))


def test_materials_by_name_preset_override_and_values(tmp_path):
    loaded = load(
        tmp_path,
        f"""
        [materials.shiny_bronze]
        preset = "Bronze"
        shininess = 90
        [materials.matte]
        ambient = 0
        diffuse = [0.8, 0, 0]
        specular = 0.1
        shininess = 2
        [[node]]
        name = "a"
        {MESH}material = "shiny_bronze"
        [[node]]
        name = "b"
        {MESH}material = "shiny_bronze"
        [[node]]
        name = "c"
        {MESH}material = {{ preset = "gold", diffuse = 0.5 }}
        [[node]]
        name = "d"
        {MESH}material = "matte"
        [[node]]
        name = "e"
        {MESH}
    """,
    )
    find = loaded.scene.find
    assert find("a").material is find("b").material
    assert find("a").material.shininess == 90
    np.testing.assert_allclose(find("a").material.diffuse, lc.materials.BRONZE.diffuse)
    np.testing.assert_allclose(find("c").material.diffuse, 0.5)
    np.testing.assert_allclose(find("c").material.specular, lc.materials.GOLD.specular)
    np.testing.assert_allclose(find("d").material.diffuse, (0.8, 0, 0))
    assert isinstance(find("e").material, lc.PhongMaterial)


def test_geometries_primitives_files_and_sharing(tmp_path):
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "tri.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    loaded = load(
        tmp_path,
        f"""
        [geometries.ball]
        primitive = "sphere"
        radius = 2
        segments = 8
        rings = 4
        [[node]]
        name = "a"
        type = "mesh"
        geometry = "ball"
        [[node]]
        name = "b"
        type = "mesh"
        geometry = "ball"
        [[node]]
        name = "c"
        type = "mesh"
        geometry = {{ file = "meshes/tri.obj" }}
        [[node]]
        name = "d"
        {MESH}
        [[node]]
        name = "e"
        {MESH}
    """,
    )
    find = loaded.scene.find
    assert find("a").geometry is find("b").geometry
    np.testing.assert_allclose(find("a").geometry.bounds[1], 2.0, atol=1e-5)
    assert find("c").geometry.triangle_count == 1
    assert find("d").geometry is find("e").geometry


def test_cameras(tmp_path):
    ortho = load(tmp_path, '[camera]\ntype = "orthographic"\nheight = 4\nposition = [0, 0, 9]')
    assert isinstance(ortho.camera, lc.OrthographicCamera)
    assert ortho.camera.height == 4
    loaded = load(
        tmp_path,
        """
        [camera]
        node = "chase"
        [[node]]
        name = "car"
        type = "group"
        translation = [5, 0, 0]
        [[node.children]]
        name = "chase"
        type = "camera"
        fov = 60
        position = [0, 2, 4]
        target = [0, 0, 0]
    """,
    )
    assert loaded.camera is loaded.scene.find("chase")
    assert loaded.camera.fov == 60
    np.testing.assert_allclose(loaded.camera.world_position, (5, 2, 4))
    implicit = load(tmp_path, '[[node]]\ntype = "camera"\nprojection = "orthographic"\nheight = 3')
    assert isinstance(implicit.camera, lc.OrthographicCamera)


def test_lights_can_be_disabled_and_nodes_hidden(tmp_path):
    loaded = load(tmp_path, '[[node]]\ntype = "point"\nenabled = false\n'
                  f'[[node]]\n{MESH}visible = false\n')  # fmt: skip
    assert loaded.scene.lights() == [] and loaded.scene.meshes() == []


def test_registered_section_is_validated_and_applied(tmp_path):
    class FogSpec(scene_schema.Spec):
        density: scene_schema.Number

    @scene_build.apply_section.register(FogSpec)
    def _apply(spec, ctx, loc):
        ctx.scene.fog = spec.density

    scene_schema.register_section("fog_test", FogSpec)
    try:
        assert load(tmp_path, "[fog_test]\ndensity = 0.5").scene.fog == 0.5
        error = error_of(tmp_path, "[fog_test]\ndensty = 0.5")
        assert "fog_test.densty" in str(error) and "did you mean 'density'" in str(error)
    finally:
        del scene_schema.SECTIONS["fog_test"]
        scene_schema.scene_file_model.cache_clear()


# -- bad input: every message names the file, the key and what was expected ---------------------
BAD_INPUT = [
    # unknown or misspelled keys
    ("top-level key", "[[nodes]]\ntype = 'group'", "nodes", "did you mean 'node'"),
    ("node key", f"[[node]]\n{MESH}translaton = [0, 0, 0]", "node[0].translaton",
     "did you mean 'translation'"),
    ("primitive parameter", "[[node]]\ntype = 'mesh'\ngeometry = {primitive = 'box', widht = 2}",
     "node[0].geometry.widht", "did you mean 'width'"),
    ("material key", "[materials.m]\nshinyness = 3", "materials.m.shinyness",
     "did you mean 'shininess'"),
    ("rotation key", f"[[node]]\n{MESH}rotation = {{angle = 3, axs = [0, 1, 0]}}",
     "node[0].rotation", "did you mean 'axis'"),
    ("synonym", "[[node]]\ntype = 'point'\ncolor = 1", "node[0].color", "did you mean 'diffuse'"),
    ("node type", "[[node]]\ntype = 'spto'", "node[0].type", "did you mean 'spot'"),
    ("missing node type", "[[node]]\nname = 'x'", "node[0].type", "missing key 'type'"),
    ("primitive", "[[node]]\ntype = 'mesh'\ngeometry = {primitive = 'cube'}",
     "node[0].geometry.primitive", "expected one of"),
    ("camera type", "[camera]\ntype = 'persp'", "camera.type", "did you mean 'perspective'"),
    ("preset", "[materials.m]\npreset = 'perl'", "materials.m.preset", "did you mean 'pearl'"),
    ("material name", f"[[node]]\n{MESH}material = 'bronz'", "node[0].material",
     "did you mean 'bronze'"),
    ("parent name", "[[node]]\nname = 'arm'\ntype = 'group'\n[[node]]\ntype = 'group'\n"
     "parent = 'amr'", "node[1].parent", "did you mean 'arm'"),
    ("geometry name", "[[node]]\ntype = 'mesh'\ngeometry = 'box'", "node[0].geometry",
     '{primitive = "box"}'),
    ("missing geometry", "[[node]]\ntype = 'mesh'", "node[0].geometry", "missing required key"),
    # wrong types
    ("colour string", "[[node]]\ntype = 'point'\ndiffuse = 'red'", "node[0].diffuse",
     'expected a colour: one number (grey) or 3 numbers [r, g, b], got "red" (string)'),
    ("vector length", "[[node]]\ntype = 'point'\nposition = [1, 2]", "node[0].position",
     "expected 3 numbers [x, y, z], got [1, 2] (array)"),
    ("number string", "[materials.m]\nshininess = '32'", "materials.m.shininess",
     'expected a number, got "32" (string)'),
    ("boolean number", "[materials.m]\nshininess = true", "materials.m.shininess",
     "expected a number, got true (boolean)"),
    ("float samples", "[render]\nsamples = 2.5", "render.samples", "expected an integer"),
    ("table expected", "camera = 5", "camera", "expected a table, got 5 (integer)"),
    ("array expected", "[[node]]\ntype = 'group'\nchildren = 3", "node[0].children",
     "expected an array"),
    ("flag", "[[node]]\ntype = 'group'\nvisible = 'no'", "node[0].visible", "true or false"),
    ("matrix shape", f"[[node]]\n{MESH}matrix = [[1, 0], [0, 1]]", "node[0].matrix",
     "4x4 matrix"),
    # missing and unreadable mesh files
    ("missing mesh file", "[[node]]\ntype = 'mesh'\ngeometry = {file = 'nope.obj'}",
     "node[0].geometry.file", "nope.obj: mesh file not found"),
    # values the API rejects
    ("zero direction", "[[node]]\ntype = 'directional'\ndirection = [0, 0, 0]",
     "node[0].direction", "non-zero direction"),
    ("zero spot direction", "[[node]]\ntype = 'spot'\ndirection = [0, 0, 0]",
     "node[0].direction", "non-zero direction"),
    ("attenuation all zero", "[[node]]\ntype = 'point'\nconstant = 0", "node[0].constant",
     "constant + linear + quadratic must not all be zero"),
    ("negative attenuation", "[[node]]\ntype = 'spot'\nlinear = -1", "node[0].linear",
     "expected >= 0, got -1"),
    ("negative shininess", "[materials.m]\nshininess = -4", "materials.m.shininess",
     "expected >= 0, got -4"),
    ("negative inline shininess", f"[[node]]\n{MESH}material = {{shininess = -1}}",
     "node[0].material.shininess", "expected >= 0"),
    ("negative colour", "[[node]]\ntype = 'point'\nspecular = -1", "node[0].specular",
     "non-negative"),
    ("inner > outer", "[[node]]\ntype = 'spot'\ninner_angle = 50\nouter_angle = 40",
     "node[0].inner_angle",
     "inner_angle (50.0) must not exceed outer_angle (40.0)"),
    ("angle zero", "[[node]]\ntype = 'spot'\ninner_angle = 0", "node[0].inner_angle",
     "(0, 90]"),
    ("angle above 90", "[[node]]\ntype = 'spot'\nouter_angle = 95", "node[0].outer_angle",
     "(0, 90]"),
    ("primitive value", "[[node]]\ntype = 'mesh'\ngeometry = {primitive = 'box', width = -2}",
     "node[0].geometry.width", "positive"),
    ("zero scale", f"[[node]]\n{MESH}scale = 0", "node[0].scale", "non-zero"),
    ("zero quaternion", f"[[node]]\n{MESH}rotation = [0, 0, 0, 0]", "node[0].rotation",
     "non-zero quaternion"),
    ("negative duration", "[scene]\nduration = -1", "scene.duration", "> 0"),
    ("fov range", "[camera]\nfov = 180", "camera.fov", "(0, 180)"),
    ("near/far", "[camera]\nnear = 10\nfar = 1", "camera", "far (1.0) must exceed near"),
    # render size of zero
    ("zero size", "[render]\nsize = '0x10'", "render.size",
     '"WIDTHxHEIGHT" of at least 1 pixel each, got "0x10"'),
    ("bad size", "[render]\nsize = 'big'", "render.size", '"WIDTHxHEIGHT"'),
    ("zero width", "[render]\nwidth = 0\nheight = 10", "render.width", "integer >= 1"),
    ("width alone", "[render]\nwidth = 10", "render", "give both 'width' and 'height'"),
    # NaN anywhere (TOML has nan and inf)
    ("nan background", "[scene]\nbackground = nan", "scene.background", "finite"),
    ("nan vector", "[[node]]\ntype = 'group'\ntranslation = [nan, 0, 0]", "node[0].translation",
     "finite"),
    ("nan angle", "[[node]]\ntype = 'spot'\ninner_angle = nan", "node[0].inner_angle", "finite"),
    ("inf attenuation", "[[node]]\ntype = 'point'\nquadratic = inf", "node[0].quadratic",
     "finite"),
    ("nan primitive", "[[node]]\ntype = 'mesh'\ngeometry = {primitive = 'box', width = nan}",
     "node[0].geometry.width", "finite"),
    ("nan matrix", f"[[node]]\n{MESH}matrix = [[nan,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]",
     "node[0].matrix", "finite"),
    # contradictions and references
    ("matrix and translation", f"[[node]]\n{MESH}matrix = [[1,0,0,0],[0,1,0,0],[0,0,1,0],"
     "[0,0,0,1]]\ntranslation = [1, 0, 0]", "node[0]", "'matrix' cannot be combined"),
    ("position and translation", "[[node]]\ntype = 'point'\nposition = [0, 0, 0]\n"
     "translation = [0, 0, 0]", "node[0]", "'position' cannot be combined"),
    ("fov on orthographic", "[camera]\ntype = 'orthographic'\nfov = 30", "camera",
     "'fov' does not apply to orthographic cameras, which take 'height'"),
    ("size and width", "[render]\nsize = '4x4'\nwidth = 4\nheight = 4", "render",
     "'size' cannot be combined"),
    ("duplicate name", "[[node]]\nname = 'a'\ntype = 'group'\n[[node]]\nname = 'a'\n"
     "type = 'group'", "node[1].name", "duplicate node name 'a'"),
    ("parent cycle", "[[node]]\nname = 'a'\ntype = 'group'\nparent = 'b'\n[[node]]\n"
     "name = 'b'\ntype = 'group'\nparent = 'a'", "node[1].parent",
     "'a' is this node or one of its descendants (a cycle)"),
    ("nested parent", "[[node]]\nname = 'a'\ntype = 'group'\n[[node.children]]\n"
     "type = 'group'\nparent = 'a'", "node[0].children[0].parent", "top-level"),
    ("camera node", "[camera]\nnode = 'a'\n[[node]]\nname = 'a'\ntype = 'group'",
     "camera.node", "expected the name of a camera node, 'a' is a group node"),
]  # fmt: skip


@pytest.mark.parametrize(
    ("text", "key", "expected"), [case[1:] for case in BAD_INPUT], ids=[c[0] for c in BAD_INPUT]
)
def test_bad_input_names_file_key_and_expectation(tmp_path, text, key, expected):
    message = str(error_of(tmp_path, text, name="my_scene.toml"))
    assert message.startswith(str(tmp_path / "my_scene.toml") + ": "), message
    assert f": {key}" in message or f"  {key}" in message, message
    assert expected in message, message
    assert "Traceback" not in message and "pydantic" not in message.lower(), message


def test_key_path_is_first_and_node_name_is_given(tmp_path):
    error = error_of(
        tmp_path,
        """
        [[node]]
        name = "lamp"
        type = "spot"
        outer_angle = 120
    """,
    )
    assert str(error).endswith('node[0].outer_angle (node "lamp"): expected a half-angle in '
                               "(0, 90] degrees, got 120.0")  # fmt: skip
    assert error.errors == [("node[0].outer_angle", "expected a half-angle in (0, 90] degrees, "
                             "got 120.0")]  # fmt: skip


def test_nested_keys_are_named_by_their_full_path(tmp_path):
    error = error_of(
        tmp_path,
        """
        [[node]]
        type = "group"
        [[node.children]]
        type = "group"
        [[node.children.children]]
        type = "spot"
        inner_angle = nan
    """,
    )
    assert "node[0].children[0].children[0].inner_angle: expected a finite number" in str(error)


def test_all_schema_errors_are_reported_together(tmp_path):
    error = error_of(tmp_path, '[render]\nsamples = -1\n[[node]]\ntype = "point"\ndiffuse = "x"')
    assert "2 errors" in str(error)
    assert [key for key, _ in error.errors] == ["render.samples", "node[0].diffuse"]


def test_unreadable_mesh_files(tmp_path):
    (tmp_path / "junk.glb").write_bytes(b"\x00\x01 not a mesh \xff")
    (tmp_path / "empty.obj").write_text("this is not an obj file\n")
    (tmp_path / "folder.obj").mkdir()
    for file, reason in (("junk.glb", "cannot read GLB"), ("empty.obj", "no triangles"),
                         ("folder.obj", "not a file")):  # fmt: skip
        text = f"[[node]]\ntype = 'mesh'\ngeometry = {{file = '{file}'}}"
        message = str(error_of(tmp_path, text))
        assert "scene.toml: node[0].geometry.file" in message, message
        assert str(tmp_path / file) in message and reason in message, message


def test_mesh_paths_are_relative_to_the_scene_file(tmp_path, monkeypatch):
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "tri.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    monkeypatch.chdir(tmp_path)
    text = "[[node]]\ntype = 'mesh'\ngeometry = {file = 'tri.obj'}"
    loaded = load(tmp_path / "sub", text)
    assert loaded.scene.meshes()[0].geometry.triangle_count == 1


def test_toml_syntax_error_names_line_and_column(tmp_path):
    message = str(error_of(tmp_path, "[scene]\nbackground = [0.8, 0.8\n[render]\n"))
    assert message.startswith(f"{tmp_path / 'scene.toml'}:3:1: invalid TOML: "), message
    message = str(error_of(tmp_path, "[scene]\nbackground = \n"))
    assert "scene.toml:2:14: invalid TOML: Invalid value" in message, message


def test_unreadable_scene_files(tmp_path):
    with pytest.raises(SceneFileError, match="missing.toml: scene file not found"):
        load_scene(tmp_path / "missing.toml")
    (tmp_path / "latin1.toml").write_bytes(b"# ok\n# caf\xe9\n")
    with pytest.raises(SceneFileError, match=r"latin1.toml:2: not UTF-8"):
        load_scene(tmp_path / "latin1.toml")
    with pytest.raises(SceneFileError, match="cannot read the scene file"):
        load_scene(tmp_path)


def test_strings_without_a_path_are_named_in_errors():
    with pytest.raises(SceneFileError, match=r"^<scene>: scene.duration: expected a number"):
        loads_scene("[scene]\nduration = 'long'")
