"""Values finite in float64 but not on the GPU, clip planes beyond the depth buffer's
precision, and mesh files that are not what they say: refused or warned, naming the value."""

from __future__ import annotations

import struct
import warnings

import numpy as np
import pytest

import luciole as lc
from luciole.errors import PrecisionWarning, ResourceError, SceneFileError, ValidationError
from luciole.geometry import load
from luciole.io.scene_file import loads_scene


@pytest.mark.parametrize(
    ("make", "named"),
    [
        (lambda: lc.Node(scale=1e300), "scale: (1e+300"),
        (lambda: lc.Node(translation=(0, -1e39, 0)), "translation"),
        (lambda: lc.PerspectiveCamera(far=1e308), "PerspectiveCamera.far: 1e+308"),
        (lambda: lc.PerspectiveCamera(position=(1e308, 0, 0)), "translation: (1e+308"),
        (lambda: lc.PointLight(diffuse=1e39), "PointLight.diffuse"),
        (lambda: lc.geometry.Geometry([[0, 0, 0], [1, 0, 0], [0, -1e39, 0]]), "positions: row 2"),
    ],
)
def test_values_beyond_float32_are_refused(make, named):
    with pytest.raises(ValidationError, match="beyond what the GPU can represent") as caught:
        make()
    assert named in str(caught.value)


def test_camera_far_away_is_not_called_a_zero_direction():
    with pytest.raises(ValidationError) as caught:
        lc.PerspectiveCamera(position=(1e308, 1e308, 0), target=(0, 0, 0))
    assert "zero direction" not in str(caught.value)


def test_scene_file_overflow_names_the_key():
    with pytest.raises(SceneFileError, match=r"s.toml: node\[0\].scale.*1e\+300"):
        loads_scene('[[node]]\ntype = "group"\nscale = 1e300\n', path="s.toml")
    with pytest.raises(SceneFileError, match=r"s.toml: camera.far: .*1e\+308"):
        loads_scene("[camera]\nfar = 1e308\n", path="s.toml")


def box_scene(near: float, far: float = 100.0):
    scene = lc.Scene(background=(1.0, 1.0, 1.0))  # the unlit box is black where drawn
    scene.add(lc.Mesh(lc.geometry.box(), lc.PhongMaterial()))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        camera = lc.PerspectiveCamera(position=(0, 0, 4), near=near, far=far)
    return scene, camera, [w for w in caught if issubclass(w.category, PrecisionWarning)]


def test_near_too_small_for_the_depth_buffer_warns_and_the_warning_is_true(make_renderer):
    """near = 1e-7: everything past 1.7 units is lost (a blank image); 1e-6 reaches 16.8, so
    with far = 10 there is nothing to warn about."""
    renderer = make_renderer(24, 24)
    scene, camera, caught = box_scene(1e-7)
    assert len(caught) == 1 and "near = 1e-07" in str(caught[0].message)
    assert renderer.render(scene, camera).min() == 255  # blank, as the warning announces
    scene, camera, caught = box_scene(1e-6, far=10.0)
    assert not caught
    assert renderer.render(scene, camera).min() == 0


def test_scene_file_precision_warning_names_file_and_key():
    with pytest.warns(PrecisionWarning, match=r"s.toml: camera.near: .*1e-07"):
        loads_scene("[camera]\nnear = 1e-7\n", path="s.toml")


# -- mesh files --------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("text", "line"),
    [
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 0 1 2\n", 5),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/0 2/1 3/1\n", 5),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//0\n", 5),
    ],
)
def test_obj_index_zero_is_refused_naming_the_line(tmp_path, text, line):
    path = tmp_path / "zero.obj"
    path.write_text(text)
    with pytest.raises(ResourceError, match=rf"zero.obj:{line}: face .* index 0"):
        load(path)


def test_obj_indices_containing_zeros_are_fine(tmp_path):
    path = tmp_path / "ok.obj"
    vertices = "".join(f"v {k} {k % 3} 0\n" for k in range(101))
    path.write_text(vertices + "f 10 100 20\nf 1 2 3\n")
    assert load(path).triangle_count == 2


def test_obj_vertex_beyond_float32_is_refused(tmp_path):
    path = tmp_path / "far.obj"
    path.write_text("v 0 0 -1e39\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    with pytest.raises(ResourceError, match=r"far.obj: .*row 0.*-1e\+39.*beyond"):
        load(path)


@pytest.mark.parametrize(
    "content",
    [
        bytes(range(256)) * 12,  # binary noise
        b"solid x\n\xff\xfe garbage",  # "solid" then not text
        b"\x00" * 80 + struct.pack("<I", 5) + b"\x00" * 10,  # header says 5 triangles, too short
    ],
)
def test_garbage_stl_is_blamed_on_the_file(tmp_path, content):
    path = tmp_path / "noise.stl"
    path.write_bytes(content)
    with pytest.raises(ResourceError, match=r"noise.stl: not an STL file") as caught:
        load(path)
    assert "charset" not in str(caught.value)


def test_binary_and_ascii_stl_still_load(tmp_path):
    triangle = struct.pack("<12fH", 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0)
    binary = tmp_path / "one.stl"
    binary.write_bytes(b"\x00" * 80 + struct.pack("<I", 1) + triangle)
    assert load(binary).triangle_count == 1
    ascii_stl = tmp_path / "text.stl"
    ascii_stl.write_text(
        "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
        "endloop\nendfacet\nendsolid t\n"
    )
    assert load(ascii_stl).triangle_count == 1
    assert np.isfinite(load(ascii_stl).normals).all()


@pytest.mark.parametrize(
    "camera",
    [
        lambda: lc.PerspectiveCamera(fov=1e-300, position=(0, 0, 4)),
        lambda: lc.PerspectiveCamera(aspect=1e-300, position=(0, 0, 4)),
        lambda: lc.OrthographicCamera(height=1e-300, position=(0, 0, 4)),
    ],
)
def test_projections_beyond_float32_are_refused_when_drawn(make_renderer, camera):
    scene, _, _ = box_scene(0.1)
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)  # no overflow on the way either
        with pytest.raises(ValidationError, match="projection beyond what the GPU can represent"):
            make_renderer(8, 8).render(scene, camera())
