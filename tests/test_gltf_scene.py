"""glTF scenes: hierarchy and transforms, meshes and accessors, cameras, lights, materials.

Every fixture is written by pygltflib (tests/gltf_builder.py) and read back by luciole's
loader; the expected values are computed here from the glTF specification's definitions.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pygltflib as g
import pytest

import luciole as lc
from gltf_builder import UBYTE, GltfBuilder, cube, quad
from luciole.io.gltf import GltfWarning, phong_from_pbr


def quat_matrix(q) -> np.ndarray:
    """Rotation matrix of a unit quaternion (x, y, z, w), written out."""
    x, y, z, w = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def trs(t, q, s) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3] = quat_matrix(q) * np.asarray(s)[None, :]
    m[:3, 3] = t
    return m


PARENT_T, PARENT_S = [1.0, 2.0, -3.0], [2.0, 2.0, 2.0]
PARENT_Q = [0.0, math.sin(math.radians(30)), 0.0, math.cos(math.radians(30))]  # 60 deg about Y
CHILD_MATRIX = trs(
    [0.5, 0.0, 0.25],
    [math.sin(math.radians(45)), 0, 0, math.cos(math.radians(45))],
    [1.0, 3.0, 1.0],
)


def hierarchy(builder: GltfBuilder) -> tuple[int, int]:
    """A parent (TRS) with a child (matrix) that shares the parent's cube mesh."""
    positions, normals, indices = cube()
    mesh = builder.mesh(positions, indices, normals, name="cube")
    child = builder.node(
        root=False, name="child", mesh=mesh, matrix=CHILD_MATRIX.T.reshape(-1).tolist()
    )
    parent = builder.node(
        name="parent",
        mesh=mesh,
        translation=PARENT_T,
        rotation=PARENT_Q,
        scale=PARENT_S,
        children=[child],
    )
    return parent, child


@pytest.mark.parametrize("form", ["glb", "gltf", "embedded"])
def test_hierarchy_world_matrices_match_numpy(tmp_path, form):
    builder = GltfBuilder()
    parent_index, child_index = hierarchy(builder)
    if form == "glb":
        path = builder.save_glb(tmp_path / "h.glb")
    else:
        path = builder.save_gltf(tmp_path / "h.gltf", embed=form == "embedded")
    model = lc.load_gltf(path)
    parent, child = model.nodes[parent_index], model.nodes[child_index]
    assert isinstance(parent, lc.Mesh) and parent.name == "parent" and child.name == "child"
    assert child.parent is parent and parent.parent is model.scene
    expected_parent = trs(PARENT_T, PARENT_Q, PARENT_S)
    np.testing.assert_allclose(parent.world_matrix, expected_parent, atol=1e-12)
    np.testing.assert_allclose(child.world_matrix, expected_parent @ CHILD_MATRIX, atol=1e-12)
    # one geometry and one material for both nodes: drawn as instances
    assert child.geometry is parent.geometry and child.material is parent.material
    np.testing.assert_array_equal(parent.geometry.positions, cube()[0])


def test_node_with_several_things_is_a_group(tmp_path):
    builder = GltfBuilder()
    positions, normals, indices = cube()
    mesh = builder.mesh(positions, indices, normals, name="box")
    builder.gltf.cameras.append(
        g.Camera(type="perspective", name="eye", perspective=g.Perspective(yfov=0.8, znear=0.1))
    )
    builder.lights({"type": "point", "name": "bulb"})
    index = builder.node(
        name="rig",
        mesh=mesh,
        camera=0,
        translation=[0, 1, 0],
        extensions={"KHR_lights_punctual": {"light": 0}},
    )
    model = lc.load_gltf(builder.save_glb(tmp_path / "rig.glb"))
    rig = model.nodes[index]
    assert type(rig) is lc.Node and rig.name == "rig"
    kinds = {type(c).__name__: c.name for c in rig.children}
    assert kinds == {"Mesh": "box", "PerspectiveCamera": "eye", "PointLight": "bulb"}
    assert model.camera is model.cameras[0] and model.scene.camera is model.camera
    np.testing.assert_allclose(model.camera.world_position, (0, 1, 0))
    assert model.scene.find("bulb") is model.lights[0]


def test_sparse_and_normalized_accessors(tmp_path):
    builder = GltfBuilder()
    positions, normals, uvs, _, indices = quad()
    moved = positions.copy()
    moved[2] = (0.9, 0.7, 0.3)
    attributes = g.Attributes(
        POSITION=builder.sparse_accessor(positions, [2], [moved[2]]),
        NORMAL=builder.accessor(normals),
        TEXCOORD_0=builder.accessor(
            np.array([[0, 255], [255, 255], [255, 0], [0, 51]]), UBYTE, normalized=True
        ),
    )
    primitive = g.Primitive(attributes=attributes, indices=builder.accessor(indices, 5123))
    builder.gltf.meshes.append(g.Mesh(primitives=[primitive]))
    builder.gltf.extensionsUsed.append("KHR_mesh_quantization")
    builder.gltf.extensionsRequired.append("KHR_mesh_quantization")
    builder.node(mesh=0)
    geometry = lc.load_gltf(builder.save_glb(tmp_path / "s.glb")).nodes[0].geometry
    np.testing.assert_allclose(geometry.positions, moved, atol=1e-7)
    # normalized bytes: c / 255; glTF's v runs down the image, luciole's up
    np.testing.assert_allclose(geometry.uvs, [[0, 0], [1, 0], [1, 1], [0, 0.8]], atol=1e-6)


def test_strips_fans_and_missing_normals(tmp_path):
    builder = GltfBuilder()
    positions = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], np.float32)
    for mode in (5, 6):  # a strip zigzags, a fan goes round its first vertex
        attributes = g.Attributes(
            POSITION=builder.accessor(positions[[0, 1, 3, 2]] if mode == 6 else positions)
        )
        builder.gltf.meshes.append(
            g.Mesh(primitives=[g.Primitive(attributes=attributes, mode=mode)])
        )
        builder.node(mesh=len(builder.gltf.meshes) - 1)
    strip, fan = lc.load_gltf(builder.save_glb(tmp_path / "m.glb")).nodes
    # no NORMAL: flat normals (the specification), one vertex per corner
    for mesh in (strip, fan):
        assert mesh.geometry.vertex_count == 3 * mesh.geometry.triangle_count
        p = mesh.geometry.positions[mesh.geometry.indices]
        facing = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])[:, 2]
        assert np.all(facing > 0), "every triangle counter-clockwise"
        np.testing.assert_allclose(mesh.geometry.normals, np.tile([0, 0, 1], (6, 1)))
    # strip 0 1 2 3 -> (0 1 2), (1 3 2) per glTF's {v_i, v_i+(1+i%2), v_i+(2-i%2)}
    np.testing.assert_allclose(strip.geometry.positions[3:6], positions[[1, 3, 2]])


def test_cameras_perspective_orthographic_and_default(tmp_path):
    builder = GltfBuilder()
    positions, normals, indices = cube()
    builder.node(mesh=builder.mesh(positions, indices, normals), translation=[10, 0, 0])
    builder.gltf.cameras += [
        g.Camera(
            type="perspective",
            name="persp",
            perspective=g.Perspective(yfov=0.5, znear=0.05, zfar=80.0, aspectRatio=2.0),
        ),
        g.Camera(
            type="orthographic",
            name="ortho",
            orthographic=g.Orthographic(xmag=3.0, ymag=1.5, znear=0.0, zfar=50.0),
        ),
    ]
    builder.node(name="c0", camera=0, translation=[0, 1, 5])
    builder.node(name="c1", camera=1, rotation=[0, 0.7071068, 0, 0.7071068])
    path = builder.save_glb(tmp_path / "cams.glb")
    model = lc.load_gltf(path)
    persp, ortho = model.cameras
    assert persp.name == "c0" and ortho.name == "c1" and model.camera is persp
    assert persp.fov == pytest.approx(math.degrees(0.5)) and persp.aspect is None
    assert (persp.near, persp.far) == (0.05, 80.0) and model.size == (640, 320)
    assert ortho.height == 3.0 and ortho.near > 0 and ortho.far == 50.0
    # a camera looks along its node's -Z: here turned 90 degrees about Y, so along -X
    np.testing.assert_allclose(-ortho.world_matrix[:3, 2], (-1, 0, 0), atol=1e-6)
    assert lc.load_gltf(path, camera="ortho").size == (640, 320)
    assert lc.load_gltf(path, camera=1).camera.name == "c1"
    # the default camera frames the model as three.js's viewer does
    default = lc.load_gltf(path, camera="default").camera
    size = math.sqrt(3.0)  # the unit cube's diagonal
    np.testing.assert_allclose(default.world_position, (10 + size / 2, size / 5, size / 2))
    np.testing.assert_allclose(
        -default.world_matrix[:3, 2],
        -np.array([size / 2, size / 5, size / 2]) / np.linalg.norm([size / 2, size / 5, size / 2]),
        atol=1e-9,
    )
    assert default.fov == 60.0 and default.near == pytest.approx(size / 100)
    with pytest.raises(lc.ValidationError, match=r"cams\.glb: cameras: no camera named 'x'"):
        lc.load_gltf(path, camera="x")


def three_lights(builder: GltfBuilder) -> list[int]:
    builder.lights(
        {"type": "directional", "color": [1.0, 0.5, 0.25], "intensity": 3.0, "name": "sun"},
        {"type": "point", "color": [0.2, 0.4, 1.0], "intensity": 20.0, "range": 7.5},
        {"type": "spot", "intensity": 50.0, "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.6}},
    )
    down = [-math.sin(math.pi / 4), 0, 0, math.cos(math.pi / 4)]  # -Z turned to -Y
    return [
        builder.node(name="sun", rotation=down, extensions={"KHR_lights_punctual": {"light": 0}}),
        builder.node(
            name="bulb", translation=[1, 2, 3], extensions={"KHR_lights_punctual": {"light": 1}}
        ),
        builder.node(
            name="spot",
            translation=[0, 4, 0],
            rotation=down,
            extensions={"KHR_lights_punctual": {"light": 2}},
        ),
    ]


def test_khr_lights_punctual_are_mapped(tmp_path):
    builder = GltfBuilder()
    indices = three_lights(builder)
    model = lc.load_gltf(builder.save_glb(tmp_path / "lights.glb"))
    sun, bulb, spot = (model.nodes[i] for i in indices)
    assert isinstance(sun, lc.DirectionalLight) and type(bulb) is lc.PointLight
    assert isinstance(spot, lc.SpotLight) and model.lights == [sun, bulb, spot]
    # Ld = Ls = color * intensity / pi (three.js's Lambert is albedo / pi), no ambient
    np.testing.assert_allclose(sun.diffuse, np.array([1.0, 0.5, 0.25]) * 3.0 / math.pi)
    np.testing.assert_allclose(sun.specular, sun.diffuse)
    np.testing.assert_allclose(sun.ambient, 0.0)
    np.testing.assert_allclose(sun.world_direction, (0, -1, 0), atol=1e-6)
    np.testing.assert_allclose(bulb.diffuse, np.array([0.2, 0.4, 1.0]) * 20.0 / math.pi)
    assert (bulb.constant, bulb.linear, bulb.quadratic) == (1e-4, 0.0, 1.0)
    assert bulb.range == 7.5 and spot.range is None  # no range: automatic
    np.testing.assert_allclose(bulb.world_position, (1, 2, 3))
    assert spot.inner_angle == pytest.approx(math.degrees(0.2))
    assert spot.outer_angle == pytest.approx(math.degrees(0.6))
    np.testing.assert_allclose(spot.world_direction, (0, -1, 0), atol=1e-6)
    np.testing.assert_allclose(spot.world_position, (0, 4, 0))
    # the file has lights: no default light
    assert not any(n.name == "default light" for n in model.scene.traverse())


def test_a_file_without_lights_gets_the_viewer_default_light(tmp_path):
    builder = GltfBuilder()
    hierarchy(builder)
    path = builder.save_glb(tmp_path / "dark.glb")
    model = lc.load_gltf(path)
    (light,) = [n for n in model.scene.traverse() if isinstance(n, lc.Light)]
    assert light.parent is model.camera and isinstance(light, lc.DirectionalLight)
    np.testing.assert_allclose(light.diffuse, 0.8)
    np.testing.assert_allclose(light.ambient, 0.3 / math.pi)
    assert not [
        n
        for n in lc.load_gltf(path, default_lights=False).scene.traverse()
        if isinstance(n, lc.Light)
    ]


@pytest.mark.parametrize(
    ("base", "metallic", "roughness"),
    [
        ((0.8, 0.2, 0.1), 0.0, 0.5),
        ((1.0, 0.8, 0.3), 1.0, 0.3),
        ((0.5, 0.5, 0.5), 0.5, 1.0),
        ((0.2, 0.9, 0.4), 0.0, 0.0),
    ],
)
def test_metallic_roughness_approximation(base, metallic, roughness):
    values = phong_from_pbr(base, metallic, roughness)
    base = np.array(base)
    alpha = roughness**2
    blinn = 4096.0 if alpha == 0 else min(2 / alpha**2 - 2, 4096.0)
    f0 = 0.04 * (1 - metallic) + base * metallic
    np.testing.assert_allclose(values.diffuse, base * (1 - metallic))
    np.testing.assert_allclose(values.ambient, values.diffuse)
    np.testing.assert_allclose(values.specular, f0 * (blinn + 8) / 8)
    assert values.shininess == pytest.approx(max(blinn / 4, 1.0))


def material_scene(builder, **material) -> int:
    positions, normals, uvs, tangents, indices = quad()
    mat = builder.material(**material)
    return builder.node(mesh=builder.mesh(positions, indices, normals, uvs, tangents, mat))


def test_materials_alpha_modes_sides_and_textures(tmp_path):
    builder = GltfBuilder()
    pixels = np.zeros((4, 8, 4), np.uint8)
    pixels[..., 0], pixels[..., 3] = 200, np.arange(8, dtype=np.uint8)[None, :] * 32
    clamp_nearest = {"magFilter": 9728, "minFilter": 9728, "wrapS": 33071, "wrapT": 33071}
    tex = builder.texture(pixels, clamp_nearest)
    builder.gltf.textures.append(g.Texture(source=builder.gltf.textures[tex].source))
    same_image = len(builder.gltf.textures) - 1  # no sampler: repeat, mipmaps
    pbr = g.PbrMetallicRoughness
    masked = material_scene(
        builder,
        alphaMode="MASK",
        alphaCutoff=0.4,
        doubleSided=True,
        pbrMetallicRoughness=pbr(
            baseColorFactor=[1, 1, 1, 0.8], baseColorTexture=g.TextureInfo(index=tex)
        ),
    )
    hidden = material_scene(
        builder, alphaMode="MASK", pbrMetallicRoughness=pbr(baseColorFactor=[1, 1, 1, 0.3])
    )
    opaque = material_scene(
        builder,
        pbrMetallicRoughness=pbr(
            baseColorFactor=[0.5, 0.25, 1.0, 0.3],
            metallicFactor=0.0,
            roughnessFactor=0.5,
            baseColorTexture=g.TextureInfo(
                index=same_image,
                extensions={"KHR_texture_transform": {"offset": [0.25, 0.5], "scale": [2.0, 3.0]}},
            ),
        ),
    )
    default = builder.node(mesh=builder.mesh(*cube()[:1], indices=cube()[2]))
    model = lc.load_gltf(builder.save_glb(tmp_path / "mat.glb"), materials="phong")
    m = model.nodes[masked].material
    assert m.side == "both" and m.alpha_cutoff == pytest.approx(0.4 / 0.8)
    assert m.texture.colorspace == "srgb" and m.texture.wrap == "clamp_to_edge"
    assert m.texture.filter == "nearest"
    np.testing.assert_array_equal(m.texture.image, pixels)
    assert model.nodes[hidden].visible is False  # base alpha 0.3 < the default cutoff 0.5
    o = model.nodes[opaque].material
    assert o.side == "front" and o.alpha_cutoff is None
    np.testing.assert_allclose(o.diffuse, (0.5, 0.25, 1.0))
    assert o.texture.wrap == "repeat" and o.texture.filter == "mipmap"
    # glTF's st = uv * scale + offset with v down; in luciole's v-up coordinates:
    np.testing.assert_allclose(o.texture.uv_scale, (2.0, 3.0))
    np.testing.assert_allclose(o.texture.uv_offset, (0.25, 1.0 - 3.0 - 0.5))
    assert o.texture is not m.texture
    np.testing.assert_array_equal(o.texture.image, m.texture.image)
    # no material: the specification's default (white, metallic 1, roughness 1)
    d = model.nodes[default].material
    np.testing.assert_allclose(d.diffuse, 0.0)
    np.testing.assert_allclose(d.specular, 1.0)
    assert model.materials == [m, model.nodes[hidden].material, o]


def test_texture_transform_matches_the_specification():
    """uv_offset maps the same texel as glTF's transform: sample both ways."""
    scale, offset = np.array([2.0, 3.0]), np.array([0.25, 0.5])
    for u, v in [(0.1, 0.2), (0.7, 0.9), (0.5, 0.5)]:
        s, t = np.array([u, v]) * scale + offset  # glTF: image coordinates, t down
        ours = np.array([u, 1 - v]) * scale + (offset[0], 1 - scale[1] - offset[1])
        np.testing.assert_allclose(ours, (s, 1 - t))


def test_unsupported_parts_warn_and_load(tmp_path):
    builder = GltfBuilder()
    positions, normals, indices = cube()
    mesh = builder.mesh(positions, indices, normals)
    builder.node(mesh=mesh)
    joint = builder.node(name="joint")
    builder.skin([joint])
    builder.node(name="no mesh", skin=0)
    with pytest.warns(GltfWarning, match=r"w\.glb: nodes\[2\]\.skin: a skin on a node without"):
        model = lc.load_gltf(builder.save_glb(tmp_path / "w.glb"))
    assert model.nodes[0].geometry.vertex_count == 24


def test_scene_selection(tmp_path):
    builder = GltfBuilder()
    a = builder.node(name="a")
    b = builder.node(root=False, name="b")
    builder.gltf.scenes.append(g.Scene(name="second", nodes=[b]))
    path = builder.save_glb(tmp_path / "two.glb")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert lc.load_gltf(path).nodes[a].name == "a" and lc.load_gltf(path).nodes[b] is None
    assert lc.load_gltf(path, scene="second").nodes[b].parent is not None
    with pytest.raises(lc.ValidationError, match=r"two\.glb: scenes: no scene named 'third'"):
        lc.load_gltf(path, scene="third")


def normal_texture(builder) -> int:
    tilted = np.zeros((4, 4, 3), np.uint8)
    tilted[...] = (160, 128, 240)  # a normal tilted along +u
    return builder.texture(tilted)


def test_normal_maps_tangents_emission_blend_and_unlit(tmp_path):
    builder = GltfBuilder()
    pbr = g.PbrMetallicRoughness
    normals_tex = normal_texture(builder)
    glow = builder.texture(np.full((2, 2, 3), 200, np.uint8))
    see_through = np.full((2, 2, 4), 255, np.uint8)
    see_through[0, 0, 3] = 0
    holes = builder.texture(see_through)
    bumpy = material_scene(builder, normalTexture=g.NormalMaterialTexture(index=normals_tex,
                                                                           scale=0.5),
                           emissiveFactor=[1.0, 0.5, 0.0], emissiveTexture=g.TextureInfo(
                               index=glow), extensions={"KHR_materials_emissive_strength": {
                                   "emissiveStrength": 2.0}})  # fmt: skip
    glass = material_scene(builder, alphaMode="BLEND", pbrMetallicRoughness=pbr(
        baseColorFactor=[0.2, 0.4, 0.6, 0.35]))  # fmt: skip
    holed = material_scene(builder, alphaMode="BLEND", pbrMetallicRoughness=pbr(
        baseColorTexture=g.TextureInfo(index=holes)))  # fmt: skip
    flat = material_scene(
        builder,
        extensions={"KHR_materials_unlit": {}},
        pbrMetallicRoughness=pbr(baseColorFactor=[0.9, 0.3, 0.1, 1.0]),
    )
    builder.gltf.extensionsRequired += ["KHR_materials_unlit", "KHR_materials_emissive_strength"]
    positions, normals, indices = cube()  # no uvs: its normal map cannot apply
    no_uvs = builder.node(mesh=builder.mesh(positions, indices, normals, material=0))
    path = builder.save_glb(tmp_path / "surf.glb")
    with pytest.warns(GltfWarning, match=r"no TEXCOORD_0: drawn without the normal map"):
        model = lc.load_gltf(path)
    m = model.nodes[bumpy].material
    assert m.normal_map.colorspace == "linear" and m.normal_scale == 0.5
    np.testing.assert_allclose(m.emissive, (2.0, 1.0, 0.0))
    assert m.emissive_map.colorspace == "srgb"
    geometry = model.nodes[bumpy].geometry
    assert geometry.tangents_given
    np.testing.assert_allclose(geometry.tangents, quad()[3])
    # the file's frame is luciole's: tangents computed from the (flipped) uvs agree, w too
    computed = lc.geometry.Geometry(geometry.positions, geometry.normals, geometry.uvs,
                                    geometry.indices)  # fmt: skip
    np.testing.assert_allclose(computed.tangents, geometry.tangents, atol=1e-6)
    assert model.nodes[glass].material.opacity == pytest.approx(0.35)
    assert model.nodes[holed].material.opacity == 0.999  # texture alpha alone: still blended
    u = model.nodes[flat].material
    np.testing.assert_allclose(u.diffuse, 0.0)
    np.testing.assert_allclose(u.specular, 0.0)
    np.testing.assert_allclose(u.emissive, (0.9, 0.3, 0.1))
    stripped = model.nodes[no_uvs].material
    assert stripped.normal_map is None and stripped.emissive_map is m.emissive_map
