"""RenderJob and its property overrides: the path syntax, the errors naming the path, values
set for one frame and put back (no Dask, no processes)."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import luciole as lc
from luciole.farm.overrides import applied, parse_path
from luciole.farm.scenes import pickled


def _scene():
    scene = lc.Scene(background=0.2)
    scene.add(lc.Mesh(lc.geometry.sphere(1.0), lc.materials.PEARL, name="ball"))
    scene.add(lc.PointLight(position=(2, 1, 3), diffuse=1.0, name="lamp"))
    scene.add(lc.SpotLight(position=(0, 3, 0), direction=(0, -1, 0), inner_angle=10,
                           outer_angle=20, name="spot"))  # fmt: skip
    camera = lc.PerspectiveCamera(position=(0, 0, 4))
    return scene, camera


@pytest.mark.parametrize(
    ("path", "expected"),
    [
        ("node[lamp].diffuse", ("node", "lamp", ("diffuse",))),
        ("node[my lamp 2].material.shininess", ("node", "my lamp 2", ("material", "shininess"))),
        ("camera.fov", ("camera", None, ("fov",))),
        ("scene.fog.density", ("scene", None, ("fog", "density"))),
    ],
)
def test_paths_parse(path, expected):
    parsed = parse_path(path)
    assert (parsed.root, parsed.node, parsed.names) == expected


@pytest.mark.parametrize(
    ("path", "message"),
    [
        ("lamp.diffuse", "a path starts with node[NAME], camera, scene"),
        ("node[lamp]", "expected '.PROPERTY' after 'node[lamp]'"),
        ("node[].diffuse", "a path starts with"),
        ("camera.", "expected '.PROPERTY'"),
        ("node[lamp].2x", "'2x' is not a property name"),
        ("node[lamp]._private", "'_private' is not a property name"),
    ],
)
def test_malformed_paths_are_refused_when_the_job_is_made(path, message):
    with pytest.raises(lc.ValidationError) as error:
        lc.RenderJob("scene.toml", overrides={path: 1.0})
    assert message in str(error.value) and repr(path) in str(error.value)


def test_job_fields_are_validated():
    for kwargs, message in [
        ({"scene": 3}, "scene: expected a scene file path or a luciole Scene"),
        ({"scene": "a.toml", "size": (0, 10)}, "size: expected (width, height)"),
        ({"scene": "a.toml", "size": "12by4"}, "size: expected a size"),
        ({"scene": "a.toml", "time": float("nan")}, "time: expected a finite number"),
        ({"scene": "a.toml", "samples": -1}, "samples: expected an integer >= 0"),
        ({"scene": "a.toml", "camera": "front"}, "camera: expected a luciole Camera"),
        ({"scene": "a.toml", "overrides": [("a", 1)]}, "overrides: expected a dict"),
    ]:
        with pytest.raises(lc.ValidationError, match=None) as error:
            lc.RenderJob(**kwargs)
        assert message in str(error.value)
    assert lc.RenderJob("a.toml", size="64x48").size == (64, 48)


def test_overrides_apply_for_the_block_and_are_put_back():
    scene, camera = _scene()
    lamp, spot = scene.find("lamp"), scene.find("spot")
    overrides = {
        "node[lamp].diffuse": (1, 0.5, 0),
        "node[lamp].position": (0, 5, 0),  # a light's position is its translation
        "node[ball].material.shininess": 3.0,
        "node[spot].inner_angle": 30.0,  # with outer_angle: set together, in either order
        "node[spot].outer_angle": 35.0,
        "camera.fov": 20.0,
        "scene.background": 0.5,
    }
    with applied(overrides, scene, camera):
        np.testing.assert_allclose(lamp.diffuse[:3], (1, 0.5, 0))
        np.testing.assert_allclose(lamp.translation, (0, 5, 0))
        assert scene.find("ball").material.shininess == 3.0
        assert (spot.inner_angle, spot.outer_angle) == (30.0, 35.0)
        assert camera.fov == 20.0
        np.testing.assert_allclose(scene.background[:3], 0.5)
    np.testing.assert_allclose(lamp.diffuse[:3], 1.0)
    np.testing.assert_allclose(lamp.translation, (2, 1, 3))
    assert (spot.inner_angle, spot.outer_angle) == (10.0, 20.0)
    assert camera.fov != 20.0
    np.testing.assert_allclose(scene.background[:3], 0.2)


@pytest.mark.parametrize(
    ("path", "value", "message"),
    [
        ("node[lamb].diffuse", 1.0, "no node is named 'lamb'; did you mean 'lamp'?"),
        ("node[lamp].difuse", 1.0, "PointLight has no property 'difuse'; did you mean 'diffuse'?"),
        ("node[lamp].diffuse", (1, 2), "overrides['node[lamp].diffuse']:"),
        ("node[ball].material.shininess", -1.0, "overrides['node[ball].material.shininess']:"),
        ("node[lamp].world_matrix", 1.0, "read-only"),
        ("node[ball].name.upper", 1, "not an object with properties"),
        ("scene.fog.density", 0.1, "not an object with properties"),
    ],
)
def test_bad_overrides_name_the_path_and_leave_the_scene_as_it_was(path, value, message):
    scene, camera = _scene()
    before = scene.find("lamp").diffuse.copy()
    with (
        pytest.raises(lc.ValidationError) as error,
        applied({"node[lamp].diffuse": (0, 0, 1), path: value}, scene, camera),
    ):
        pass  # pragma: no cover
    assert message in str(error.value), str(error.value)
    np.testing.assert_array_equal(scene.find("lamp").diffuse, before)


def test_duplicate_node_names_are_refused():
    scene, camera = _scene()
    scene.add(lc.PointLight(name="lamp"))
    with (
        pytest.raises(lc.ValidationError, match="2 nodes are named 'lamp'"),
        applied({"node[lamp].diffuse": 1.0}, scene, camera),
    ):
        pass  # pragma: no cover


def test_an_unpicklable_scene_is_refused_naming_the_object():
    scene, _camera = _scene()
    scene.find("lamp").on_frame = lambda t: t  # a Python-built scene holding a lambda
    with pytest.raises(lc.ValidationError) as error:
        pickled(scene)
    message = str(error.value)
    assert "node 'lamp' (PointLight).on_frame holds function" in message
    assert "<lambda>" in message and "cannot be sent to the render workers" in message
    del scene.find("lamp").on_frame
    source, data = pickled(scene)
    assert source.kind == "data" and pickle.loads(data)[0].find("lamp") is not None


def test_serial_batch_with_overrides_equals_single_renders(tmp_path):
    """The serial path (no cluster) of render_batch: each job equals lc.render with the
    property set by hand, the scene is left as it was, and out= writes the files."""
    scene, camera = _scene()
    colours = [(1, 0, 0), (0, 1, 0), (0.2, 0.4, 1)]
    jobs = [lc.RenderJob(scene, camera=camera, size=(48, 32),
                         overrides={"node[lamp].diffuse": c}) for c in colours]  # fmt: skip
    results = dict(lc.render_batch(jobs))
    lamp = scene.find("lamp")
    for job, colour in zip(jobs, colours, strict=True):
        lamp.diffuse = colour
        expected = lc.render(scene, camera, 48, 32)
        np.testing.assert_array_equal(results[job], expected)
    lamp.diffuse = 1.0
    assert not np.array_equal(results[jobs[0]], results[jobs[1]])
    paths = lc.render_batch(jobs, out=tmp_path / "sweep" / "img_%03d.png")
    assert [p.name for p in paths] == ["img_000.png", "img_001.png", "img_002.png"]
    from luciole.io.images import read_png

    np.testing.assert_array_equal(read_png(paths[2]), results[jobs[2]])
    with pytest.raises(lc.ValidationError, match="render_batch writes PNG images"):
        lc.render_batch(jobs, out=tmp_path / "x.mp4")


def test_chunk_sizes_keep_the_task_overhead_under_5_percent():
    from luciole.farm.schedule import ChunkSizer

    sizer = ChunkSizer(overhead=0.002)
    assert sizer.size(1000, 4) == 1  # no frame time measured yet
    sizer.observe(10, 0.1)  # 10 ms frames
    assert sizer.ideal() == 4  # 2 ms <= 5 % of 4 x 10 ms
    assert sizer.size(10_000, 4) == 4
    assert sizer.size(24, 4) == 2  # the end of the run: 24 frames left for 4 workers x 3 tasks
    sizer.observe(1, 1.0)  # a slow frame raises the moving average: fewer frames per task
    assert sizer.ideal() == 1
