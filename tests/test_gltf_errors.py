"""Bad glTF files: each a ResourceError or ValidationError naming the file and the problem."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

import luciole as lc
from cli_helpers import flat, run_cli
from gltf_builder import GltfBuilder, cube


def small_gltf(tmp_path, name="model.gltf", **changes):
    builder = GltfBuilder()
    positions, normals, indices = cube()
    builder.node(name="box", mesh=builder.mesh(positions, indices, normals))
    path = builder.save_gltf(tmp_path / name)
    if changes:
        data = json.loads(path.read_text())
        for key, edit in changes.items():
            edit(data) if callable(edit) else data.__setitem__(key, edit)
        path.write_text(json.dumps(data))
    return path


def test_missing_buffer_file(tmp_path):
    path = small_gltf(tmp_path)
    path.with_suffix(".bin").unlink()
    with pytest.raises(
        lc.ResourceError,
        match=r"model\.bin: buffer file \(buffers\[0\]\.uri "
        r"of .*model\.gltf\) not found",
    ):
        lc.load_gltf(path)


def test_missing_file_and_not_gltf(tmp_path):
    with pytest.raises(lc.ResourceError, match=r"nothing\.glb: glTF file not found"):
        lc.load_gltf(tmp_path / "nothing.glb")
    (tmp_path / "text.gltf").write_text("{not json")
    with pytest.raises(lc.ResourceError, match=r"text\.gltf: cannot read the glTF file \(not JSON"):
        lc.load_gltf(tmp_path / "text.gltf")
    (tmp_path / "short.glb").write_bytes(b"glTF\x02\x00\x00\x00\xff\x00\x00\x00" + bytes(12))
    with pytest.raises(
        lc.ResourceError,
        match=r"short\.glb: truncated GLB file: its header says "
        r"255 bytes, the file has 24",
    ):
        lc.load_gltf(tmp_path / "short.glb")
    (tmp_path / "old.gltf").write_text('{"asset": {"version": "1.0"}}')
    with pytest.raises(lc.ResourceError, match=r"old\.gltf: asset\.version is '1\.0'"):
        lc.load_gltf(tmp_path / "old.gltf")


def test_required_extension_luciole_lacks(tmp_path):
    path = small_gltf(
        tmp_path,
        extensionsRequired=["KHR_draco_mesh_compression"],
        extensionsUsed=["KHR_draco_mesh_compression"],
    )
    with pytest.raises(
        lc.ValidationError,
        match=r"model\.gltf: extensionsRequired: the file "
        r"requires 'KHR_draco_mesh_compression'",
    ):
        lc.load_gltf(path)


def test_bad_indices(tmp_path):
    def node_mesh(data):
        data["nodes"][0]["mesh"] = 7

    with pytest.raises(
        lc.ValidationError,
        match=r"model\.gltf: nodes\[0\]\.mesh: index 7 is out "
        r"of range: the file has 1 \(meshes\)",
    ):
        lc.load_gltf(small_gltf(tmp_path, nodes=node_mesh))

    def vertex_index(data):  # an index accessor reading a vertex that does not exist
        data["bufferViews"].append({"buffer": 0, "byteOffset": 0, "byteLength": 4})
        data["accessors"].append(
            {
                "bufferView": len(data["bufferViews"]) - 1,
                "componentType": 5125,
                "count": 1,
                "type": "SCALAR",
            }
        )
        data["meshes"][0]["primitives"][0]["indices"] = len(data["accessors"]) - 1

    with pytest.raises(
        lc.ValidationError,
        match=r"meshes\[0\]\.primitives\[0\]\.indices: "
        r"vertex index \d+ is out of range: the "
        r"primitive has 24 vertices",
    ):
        lc.load_gltf(small_gltf(tmp_path, "v.gltf", accessors=vertex_index))

    def past_the_end(data):
        data["accessors"][0]["count"] = 1000

    with pytest.raises(
        lc.ValidationError,
        match=r"accessors\[0\] \(from meshes\[0\]\.primitives"
        r"\[0\]\.attributes\.POSITION\): 1000 elements",
    ):
        lc.load_gltf(small_gltf(tmp_path, "p.gltf", accessors=past_the_end))

    def not_an_object(data):
        data["nodes"].append(5)
        data["scenes"][0]["nodes"].append(1)

    with pytest.raises(lc.ValidationError, match=r"o\.gltf: nodes\[1\]: expected an object, got 5"):
        lc.load_gltf(small_gltf(tmp_path, "o.gltf", nodes=not_an_object))

    def cycle(data):
        data["nodes"][0]["children"] = [0]

    with pytest.raises(lc.ValidationError, match=r"nodes\[0\]\.children: nodes\[0\] appears twice"):
        lc.load_gltf(small_gltf(tmp_path, "c.gltf", nodes=cycle))


def test_bad_animation_and_light(tmp_path):
    builder = GltfBuilder()
    node = builder.node(name="n")
    builder.animation([(node, "translation", [0.0, 2.0, 1.0], np.zeros((3, 3)), "LINEAR")])
    builder.lights({"type": "area"})
    builder.node(extensions={"KHR_lights_punctual": {"light": 0}})
    path = builder.save_glb(tmp_path / "a.glb")
    with pytest.raises(
        lc.ValidationError,
        match=r"a\.glb: extensions\.KHR_lights_punctual\."
        r"lights\[0\]\.type: expected directional",
    ):
        lc.load_gltf(path)
    builder.gltf.extensions["KHR_lights_punctual"]["lights"][0]["type"] = "point"
    path = builder.save_glb(tmp_path / "b.glb")
    with pytest.raises(
        lc.ValidationError,
        match=r"b\.glb: animations\[0\]\.channels\[0\]: .*key 2 "
        r"\(t=1\) comes before key 1",
    ):
        lc.load_gltf(path)


def test_cli_reports_a_bad_file_without_traceback(tmp_path):
    path = small_gltf(tmp_path)
    path.with_suffix(".bin").unlink()
    result = run_cli(CliRunner(), "render", path, "-o", tmp_path / "x.png")
    assert result.exit_code == 1
    assert "model.bin: buffer file (buffers[0].uri of" in flat(result.output)
