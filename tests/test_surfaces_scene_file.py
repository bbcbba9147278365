"""Scene-file keys of issue 10: cube backgrounds and environments, the Phong maps, shading,
reflectivity, and opacity on every material kind (validated, errors naming file and key)."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

import luciole as lc
from luciole.errors import SceneFileError
from luciole.io.scene_file import load_scene, loads_scene

NODES = """
[[node]]
type = "mesh"
geometry = { primitive = "sphere" }
material = "m"
"""


def _faces(folder, size=4, sizes=None):
    for k, name in enumerate(("px", "nx", "py", "ny", "pz", "nz")):
        side = sizes[k] if sizes else size
        Image.fromarray(np.full((side, side, 3), 30 * k, np.uint8)).save(folder / f"{name}.png")
    return '["px.png", "nx.png", "py.png", "ny.png", "pz.png", "nz.png"]'


def test_cube_background_and_environment_from_files(tmp_path):
    faces = _faces(tmp_path)
    (tmp_path / "s.toml").write_text(
        f'[scene]\nbackground = {{ faces = {faces}, filter = "mipmap" }}\n'
        'environment = "background"\n'
        "[materials.m]\nreflectivity = 0.5\n" + NODES
    )
    scene = load_scene(tmp_path / "s.toml").scene
    assert isinstance(scene.background, lc.CubeTexture) and scene.environment is scene.background
    assert scene.background.filter == "mipmap" and scene.background.colorspace == "auto"
    assert scene.background.faces[3][0, 0, 0] == 90
    assert scene.meshes()[0].material.reflectivity == 0.5


def test_named_faces_equirect_and_sky(tmp_path):
    _faces(tmp_path)
    Image.fromarray(np.zeros((8, 16, 3), np.uint8)).save(tmp_path / "pano.png")
    (tmp_path / "s.toml").write_text(
        "[scene]\nbackground = { sky = { zenith = [0.1, 0.2, 0.6], sun_direction = false }, "
        "size = 8 }\n"
        '[materials.m]\nenvironment = { px = "px.png", nx = "nx.png", py = "py.png", '
        'ny = "ny.png", pz = "pz.png", nz = "nz.png", colorspace = "linear" }\n'
        '[materials.p]\nenvironment = { equirect = "pano.png", size = 2 }\nreflectivity = 0.25\n'
        + NODES
    )
    loaded = load_scene(tmp_path / "s.toml")
    assert loaded.scene.background.size == 8
    material = loaded.scene.meshes()[0].material
    assert material.environment.colorspace == "linear" and material.reflectivity == 1.0


def test_phong_maps_shading_and_opacity(tmp_path):
    Image.fromarray(np.full((4, 4, 3), (128, 128, 255), np.uint8)).save(tmp_path / "n.png")
    (tmp_path / "s.toml").write_text(
        '[materials.m]\nnormal_map = "n.png"\nnormal_scale = 0.5\nspecular_map = { checker = 2 }'
        '\nemissive = [0.2, 0.1, 0]\nemissive_map = { checker = 4 }\nshading = "blinn"\n'
        "opacity = 0.5\n" + NODES
    )
    m = load_scene(tmp_path / "s.toml").scene.meshes()[0].material
    assert m.normal_map.colorspace == "auto" and m.normal_scale == 0.5
    assert m.normal_map.effective_colorspace("srgb", data=True) == "linear"  # normals: data
    assert m.specular_map is not None and m.emissive_map is not None
    np.testing.assert_allclose(m.emissive, (0.2, 0.1, 0.0))
    assert m.shading == "blinn" and m.opacity == 0.5 and m.reflectivity == 0.0


@pytest.mark.parametrize("kind", ["toon", "cartoon_texture"])
def test_every_material_kind_takes_opacity(kind):
    texture = "\ntexture = { checker = 2 }" if kind == "cartoon_texture" else ""
    loaded = loads_scene(f'[materials.m]\ntype = "{kind}"\nopacity = 0.25{texture}\n{NODES}')
    assert loaded.scene.meshes()[0].material.opacity == 0.25


def _error(text, tmp_path=None):
    with pytest.raises(SceneFileError) as caught:
        if tmp_path is None:
            loads_scene(text)
        else:
            (tmp_path / "s.toml").write_text(text)
            load_scene(tmp_path / "s.toml")
    return str(caught.value)


def test_bad_cube_tables_name_the_key(tmp_path):
    faces = _faces(tmp_path, sizes=[4, 4, 4, 4, 8, 4])
    message = _error(f"[scene]\nbackground = {{ faces = {faces} }}\n", tmp_path)
    assert "scene.background.faces: CubeTexture: face +Z (" in message
    assert "is 8 x 8 but face +X" in message
    message = _error('[scene]\nbackground = { px = "px.png" }\n')
    assert "missing nx, py, ny, pz, nz" in message
    message = _error('[scene]\nbackground = { faces = ["a.png"] }\n')
    assert "scene.background.faces: expected six image paths" in message
    message = _error('[scene]\nbackground = { faces = ["px.png", "nx.png", "py.png", "ny.png", '
                     '"pz.png", "gone.png"] }\n', tmp_path)  # fmt: skip
    assert "scene.background:" in message and "gone.png' does not exist" in message
    assert "needs a cube texture" in _error('[scene]\nenvironment = "background"\n')
    assert "or a cube texture table" in _error('[scene]\nbackground = "sky"\n')


def test_bad_material_keys_name_the_key(tmp_path):
    Image.fromarray(np.zeros((4, 4, 3), np.uint8)).save(tmp_path / "n.png")
    message = _error('[materials.m]\nnormal_map = { file = "n.png", colorspace = "srgb" }\n'
                     + NODES, tmp_path)  # fmt: skip
    assert "materials.m.normal_map:" in message and "vectors, not colours" in message
    message = _error('[materials.m]\nshading = "gouraud"\n' + NODES)
    assert "materials.m.shading: expected 'phong' or 'blinn'" in message
    message = _error("[materials.m]\nopacity = 2\n" + NODES)
    assert "materials.m.opacity: expected a number in [0, 1], got 2.0" in message
    assert "unknown key 'opacityy'" in _error("[materials.m]\nopacityy = 1\n" + NODES)


def test_a_normal_mapped_mesh_without_uvs_is_refused_when_rendered(tmp_path):
    from luciole.gl.renderer import Renderer

    positions = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], float)
    bare = lc.geometry.Geometry(positions, name="tri")
    scene = lc.Scene()
    scene.add(lc.Mesh(bare, lc.PhongMaterial(normal_map=np.zeros((2, 2, 3), np.uint8))))
    with Renderer(8, 8) as renderer, pytest.raises(lc.ValidationError, match="no texture coord"):
        renderer.render(scene, lc.PerspectiveCamera())
