"""lc.InstancedMesh: one node, N instances, the image of the same objects as separate meshes."""

from __future__ import annotations

import numpy as np
import pytest

import luciole as lc
from luciole.errors import ValidationError
from luciole.render.instanced_items import STREAM_BYTES

N = 24
TWO = np.tile(np.eye(4), (2, 1, 1))


def _arrays(seed: int = 3):
    rng = np.random.default_rng(seed)
    positions = np.column_stack([np.arange(N) % 6 - 2.5, np.arange(N) // 6 - 1.5,
                                 rng.uniform(-0.5, 0.5, N)])  # fmt: skip
    axes = rng.normal(size=(N, 3))
    angles = rng.uniform(0, np.pi, N)
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    rotations = np.column_stack([axes * np.sin(angles / 2)[:, None], np.cos(angles / 2)])
    scales = rng.uniform(0.6, 1.2, (N, 3))
    colors = rng.uniform(0.1, 1.0, (N, 3))
    return positions, rotations, scales, colors


def _scenes(*, colors=True, count=None, shadows=False):
    """The same objects twice: an InstancedMesh under a moved parent, and separate meshes."""
    positions, rotations, scales, colours = _arrays()
    box = lc.geometry.box(0.5, 0.4, 0.3)
    base = lc.PhongMaterial(ambient=0.3, diffuse=0.9, specular=0.4, shininess=20)
    scenes = []
    for instanced in (True, False):
        scene = lc.Scene(background=0.15)
        parent = scene.add(lc.Node(translation=(0.2, -0.1, 0), rotation=(0, 0.1, 0, 0.995)))
        if shadows:
            wall = lc.Mesh(lc.geometry.plane(12, 12), translation=(0, 0, -1.5))
            scene.add(wall)
            wall.rotation = (np.sqrt(0.5), 0, 0, np.sqrt(0.5))  # facing +z
        shown = N if count is None else count
        if instanced:
            inst = lc.InstancedMesh(box, base, positions=positions, rotations=rotations,
                                    scales=scales, colors=colours if colors else None,
                                    count=count)  # fmt: skip
            inst.geometry_translation = (0.05, 0, 0)
            parent.add(inst)
        else:
            for i in range(shown):
                material = base
                if colors:
                    c = colours[i]
                    material = lc.PhongMaterial(ambient=0.3 * c, diffuse=0.9 * c,
                                                specular=0.4, shininess=20)  # fmt: skip
                mesh = lc.Mesh(box, material, translation=positions[i], rotation=rotations[i],
                               scale=scales[i])  # fmt: skip
                mesh.geometry_translation = (0.05, 0, 0)
                parent.add(mesh)
        light = lc.DirectionalLight(direction=(-0.3, -0.5, -1), cast_shadow=shadows)
        scene.add(light)
        scene.add(lc.PointLight(position=(1, 1, 3), diffuse=(0.5, 0.4, 0.3)))
        scenes.append(scene)
    camera = lc.PerspectiveCamera(fov=55, position=(0, 0, 7), target=(0, 0, 0))
    return scenes, camera


@pytest.mark.parametrize("samples", [0, 4])
def test_instances_draw_the_image_of_separate_meshes(make_renderer, samples):
    (instanced, separate), camera = _scenes()
    renderer = make_renderer(96, 64, samples=samples)
    image = renderer.render(instanced, camera)
    assert renderer.stats["draw_calls"] == 1 and renderer.stats["meshes"] == 1
    expected = make_renderer(96, 64, samples=samples).render(separate, camera)
    assert np.abs(image.astype(int) - expected).max() == 0


def test_outputs_of_instances_match_separate_meshes(make_renderer):
    (instanced, separate), camera = _scenes(colors=False)
    outputs = ("depth", "normal", "position")
    ours = make_renderer(80, 56).render(instanced, camera, outputs=(*outputs, "id"))
    theirs = make_renderer(80, 56).render(separate, camera, outputs=(*outputs, "id"))
    for name in outputs:
        assert np.array_equal(ours[name], theirs[name], equal_nan=True), name
    inst = instanced.children[0].children[0]
    assert set(np.unique(ours["id"]).tolist()) == {0, inst.object_id}
    assert np.array_equal(ours["id"] > 0, theirs["id"] > 0)


def test_instances_cast_and_receive_shadows(make_renderer):
    (instanced, separate), camera = _scenes(shadows=True)
    image = make_renderer(96, 64).render(instanced, camera)
    expected = make_renderer(96, 64).render(separate, camera)
    assert np.abs(image.astype(int) - expected).max() <= 1


def test_count_draws_the_first_instances(make_renderer):
    (instanced, separate), camera = _scenes(count=10)
    image = make_renderer(96, 64).render(instanced, camera)
    assert np.array_equal(image, make_renderer(96, 64).render(separate, camera))


def test_writes_in_place_upload_the_changed_rows_only(make_renderer):
    (instanced, _), camera = _scenes()
    inst = instanced.children[0].children[0]
    renderer = make_renderer(96, 64)
    renderer.render(instanced, camera)
    written = renderer.stats["instances_bytes_written"]
    inst.positions[5] += (0.3, 0.2, 0.0)
    inst.changed(5, 6)
    image = renderer.render(instanced, camera)
    # one row of each stream: placement, translation and material row
    assert renderer.stats["instances_bytes_written"] - written == sum(STREAM_BYTES.values())
    (fresh_scene, separate), _ = _scenes()
    fresh = fresh_scene.children[0].children[0]
    moved = fresh.positions.copy()
    moved[5] += (0.3, 0.2, 0.0)
    fresh.positions = moved  # assigned whole: the same picture
    assert np.array_equal(image, make_renderer(96, 64).render(fresh_scene, camera))
    inst.colors = np.ones((N, 3))  # assigned arrays show in the next frame too
    again = renderer.render(instanced, camera)
    assert not np.array_equal(again, image)


def test_an_instanced_mesh_outside_the_view_is_culled(make_renderer):
    (instanced, _), camera = _scenes()
    instanced.children[0].translation = (0, 40, 0)
    renderer = make_renderer(32, 32)
    renderer.render(instanced, camera)
    assert renderer.stats["culled_meshes"] == 1 and renderer.stats["draw_calls"] == 0


def test_matrices_and_trs_give_the_same_instances():
    positions, rotations, scales, _ = _arrays()
    box = lc.geometry.box()
    trs = lc.InstancedMesh(box, positions=positions, rotations=rotations, scales=scales)
    meshes = [lc.Mesh(box, translation=p, rotation=r, scale=s)
              for p, r, s in zip(positions, rotations, scales, strict=True)]  # fmt: skip
    assert np.array_equal(trs.matrices, np.array([m.matrix for m in meshes]))
    given = lc.InstancedMesh(box, matrices=trs.matrices)
    assert np.array_equal(given.matrices, trs.matrices) and given.count == N


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda b: lc.InstancedMesh(b), "expected matrices"),
        (lambda b: lc.InstancedMesh(b, matrices=np.eye(4)), r"shape \(N, 4, 4\)"),
        (lambda b: lc.InstancedMesh(b, positions=[[0, 0, np.nan]]), "finite"),
        (lambda b: lc.InstancedMesh(b, positions=np.zeros((2, 3)), rotations=np.zeros((2, 4))),
         "non-zero quaternions"),
        (lambda b: lc.InstancedMesh(b, positions=np.zeros((2, 3)), scales=np.zeros(2)),
         "non-zero factors"),
        (lambda b: lc.InstancedMesh(b, positions=np.zeros((2, 3)), scales=np.ones(3)),
         "expected 2 rows"),
        (lambda b: lc.InstancedMesh(b, positions=np.zeros((2, 3)), colors=np.ones((2, 4))),
         "alpha per instance"),
        (lambda b: lc.InstancedMesh(b, positions=np.zeros((2, 3)), colors=-np.ones((2, 3))),
         "non-negative"),
        (lambda b: lc.InstancedMesh(b, positions=np.zeros((2, 3)), count=3), "0 to 2"),
        (lambda b: lc.InstancedMesh(b, matrices=TWO, positions=np.zeros((2, 3))),
         "not both"),
        (lambda b: setattr(lc.InstancedMesh(b, matrices=TWO), "positions",
                           np.zeros((2, 4))), r"shape \(N, 3\)"),
        (lambda b: lc.InstancedMesh(b, matrices=TWO).rotations, "given matrices"),
        (lambda b: lc.InstancedMesh(b, positions=np.zeros((2, 3))).changed(1, 3), "stop <= 2"),
    ],
)  # fmt: skip
def test_bad_arrays_are_refused_with_a_clear_error(make, message):
    with pytest.raises(ValidationError, match=message):
        make(lc.geometry.box())


def test_changed_checks_what_was_written():
    inst = lc.InstancedMesh(lc.geometry.box(), positions=np.zeros((3, 3)))
    inst.positions[1, 0] = np.inf
    with pytest.raises(ValidationError, match=r"positions\[0:3\]: not all finite"):
        inst.changed()


@pytest.mark.parametrize("method", ["hull", "screen"])
def test_outlines_of_instances(make_renderer, method):
    (instanced, separate), camera = _scenes(colors=False)
    instanced.children[0].children[0].outline = lc.Outline(method=method, width=2)
    for mesh in separate.children[0].children:
        mesh.outline = lc.Outline(method=method, width=2)
    image = make_renderer(96, 64).render(instanced, camera)
    expected = make_renderer(96, 64).render(separate, camera)
    assert np.array_equal(image, expected)  # screen: each instance outlined apart


def test_instances_under_fog(make_renderer):
    (instanced, separate), camera = _scenes()
    for scene in (instanced, separate):
        scene.fog = lc.Fog(color=(0.5, 0.5, 0.6), near=5, far=9)
    image = make_renderer(96, 64).render(instanced, camera)
    assert np.array_equal(image, make_renderer(96, 64).render(separate, camera))


def test_a_scene_file_node_of_instances(tmp_path, make_renderer):
    from luciole.errors import SceneFileError
    from luciole.io.scene_file import load_scene

    positions, rotations, scales, colors = _arrays()
    np.save(tmp_path / "positions.npy", positions)
    np.savez(tmp_path / "crowd.npz", rotations=rotations, size=scales, colors=colors)
    text = """
[camera]
position = [0, 0, 7]
target = [0, 0, 0]

[[node]]
type = "instances"
geometry = { primitive = "box", width = 0.5, height = 0.4, depth = 0.3 }
positions = "positions.npy"
rotations = "crowd.npz"
scales = "crowd.npz:size"
colors = "crowd.npz"
count = 20

[[node]]
type = "directional"
direction = [0, 0, -1]
"""
    (tmp_path / "scene.toml").write_text(text)
    loaded = load_scene(tmp_path / "scene.toml")
    node = loaded.scene.children[0]
    assert isinstance(node, lc.InstancedMesh) and node.count == 20
    assert np.array_equal(node.positions, positions) and np.array_equal(node.colors, colors)
    (tmp_path / "bad.toml").write_text(text.replace('"crowd.npz:size"', '"crowd.npz:sizes"'))
    with pytest.raises(SceneFileError, match=r"node\[0\]\.scales.*no array 'sizes'"):
        load_scene(tmp_path / "bad.toml")
    inline = text.replace('"positions.npy"', "[[0, 0, 0], [1, 0, 0]]")
    (tmp_path / "inline.toml").write_text(inline)
    with pytest.raises(SceneFileError, match=r"node\[0\].*expected 2 rows"):
        load_scene(tmp_path / "inline.toml")


def test_a_pickled_scene_of_instances_renders_the_same(make_renderer):
    """The farm sends scenes built in Python pickled: without the planner's caches."""
    import pickle

    (instanced, _), camera = _scenes()
    renderer = make_renderer(64, 48)
    image = renderer.render(instanced, camera)
    assert "_scene_table" in instanced.__dict__
    copy = pickle.loads(pickle.dumps((instanced, camera)))
    assert "_scene_table" not in copy[0].__dict__
    inst = copy[0].children[0].children[0]
    assert "_instance_streams" not in inst.__dict__
    assert np.array_equal(make_renderer(64, 48).render(*copy), image)
    inst.positions = inst.positions + (0.5, 0, 0)  # the copy's setters still report
    assert not np.array_equal(make_renderer(64, 48).render(*copy), image)


def test_the_instance_output_and_pick_name_the_instance(make_renderer):
    (instanced, separate), camera = _scenes(colors=False)
    renderer = make_renderer(96, 64)
    out = renderer.render(instanced, camera, outputs=("id", "instance"))
    theirs = make_renderer(96, 64).render(separate, camera, outputs=("id",))["id"]
    meshes = separate.children[0].children
    expected = np.full(theirs.shape, -1)
    for i, mesh in enumerate(meshes):  # the separate mesh i covers what instance i covers
        expected[theirs == mesh.object_id] = i
    assert np.array_equal(out["instance"], expected)
    assert len(np.unique(out["instance"])) > 10
    y, x = np.argwhere(out["instance"] == 7)[0]
    picked = renderer.pick(x, y)
    assert picked.instance == 7 and picked.mesh is instanced.children[0].children[0]
    plain = make_renderer(96, 64)
    assert (plain.render(separate, camera, outputs=("instance",))["instance"] == -1).all()
    plain.render(separate, camera)
    assert plain.pick(x, y).instance is None


def test_tracks_on_the_node_move_every_instance(make_renderer):
    (instanced, separate), camera = _scenes()
    inst = instanced.children[0].children[0]
    group = lc.Node()  # the separate meshes under one node animated the same way
    for mesh in list(separate.children[0].children):
        group.add(mesh)
    separate.children[0].add(group)
    for node in (inst, group):
        node.add_keyframe(0.0, translation=(0, 0, 0), rotation=(0, 0, 0, 1))
        node.add_keyframe(1.0, translation=(0.5, -0.3, 0.2), rotation=(0, 0.3, 0, 0.954))
    ours, theirs = make_renderer(96, 64), make_renderer(96, 64)
    for t in (0.25, 0.7):
        assert np.array_equal(ours.render(instanced, camera, time=t),
                              theirs.render(separate, camera, time=t))  # fmt: skip
