"""A loaded glTF scene renders exactly as the same scene built by hand with luciole's API
(the documented Phong mappings applied by hand, ``materials="phong"``), and ``luciole render``
takes a .glb directly."""

from __future__ import annotations

import math

import numpy as np
import pygltflib as g
from PIL import Image
from typer.testing import CliRunner

import luciole as lc
from cli_helpers import run_cli
from gltf_builder import GltfBuilder, cube, quad

PBR = g.PbrMetallicRoughness
CHECKER = np.kron([[1, 0] * 4, [0, 1] * 4] * 4, np.ones((4, 4)))[..., None] * [220, 180, 40, 255]
CHECKER = CHECKER.astype(np.uint8)
CHECKER[:8, :8, 3] = 0  # a cut-out corner (alphaMode MASK)
Q_PARENT = [0.0, math.sin(math.radians(20)), 0.0, math.cos(math.radians(20))]
DOWN = [-math.sin(math.pi / 8), 0.0, 0.0, math.cos(math.pi / 8)]  # 45 degrees down


def gltf_scene(path):
    builder = GltfBuilder()
    positions, normals, uvs, _, indices = quad(4.0)
    checker = builder.texture(CHECKER, {"magFilter": 9728, "minFilter": 9728})
    floor_mat = builder.material(
        name="floor",
        alphaMode="MASK",
        doubleSided=True,
        pbrMetallicRoughness=PBR(
            baseColorFactor=[1, 1, 1, 1],
            baseColorTexture=g.TextureInfo(index=checker),
            metallicFactor=0.0,
            roughnessFactor=0.6,
        ),
    )
    red = builder.material(
        name="red",
        pbrMetallicRoughness=PBR(
            baseColorFactor=[0.8, 0.1, 0.05, 1.0], metallicFactor=0.2, roughnessFactor=0.4
        ),
    )
    floor = builder.mesh(positions, indices, normals, uvs, material=floor_mat, name="floor")
    p, n, i = cube()
    box = builder.mesh(p, i, n, material=red, name="box")
    child = builder.node(
        root=False, name="small", mesh=box, translation=[1.2, 0.2, 0.3], scale=[0.5, 0.5, 0.5]
    )
    builder.node(
        name="big", mesh=box, translation=[-0.4, 0.5, 0.0], rotation=Q_PARENT, children=[child]
    )
    builder.node(
        name="ground", mesh=floor, rotation=[-math.sin(math.pi / 4), 0, 0, math.cos(math.pi / 4)]
    )
    builder.lights(
        {"type": "directional", "intensity": 1.5, "color": [1.0, 0.9, 0.8]},
        {"type": "point", "intensity": 8.0, "color": [0.3, 0.5, 1.0], "range": 6.0},
        {"type": "spot", "intensity": 30.0, "spot": {"innerConeAngle": 0.3, "outerConeAngle": 0.5}},
    )
    builder.node(name="sun", rotation=DOWN, extensions={"KHR_lights_punctual": {"light": 0}})
    builder.node(
        name="bulb", translation=[1.5, 1.0, 1.5], extensions={"KHR_lights_punctual": {"light": 1}}
    )
    builder.node(
        name="spot",
        translation=[0, 3, 3],
        rotation=DOWN,
        extensions={"KHR_lights_punctual": {"light": 2}},
    )
    builder.gltf.cameras.append(
        g.Camera(
            type="perspective",
            perspective=g.Perspective(
                yfov=math.radians(50), znear=0.1, zfar=50.0, aspectRatio=4 / 3
            ),
        )
    )
    builder.node(
        name="eye",
        camera=0,
        translation=[0.5, 2.5, 5.0],
        rotation=[-math.sin(math.radians(12)), 0, 0, math.cos(math.radians(12))],
    )
    return builder.save_glb(path)


def hand_built():
    """The same scene through luciole's API, with docs/gltf.md's mappings done by hand."""
    pi = math.pi
    scene = lc.Scene(background=(0.0097, 0.0097, 0.0097))
    checker = lc.Texture(CHECKER, filter="nearest", colorspace="srgb")
    alpha = 0.6**2
    blinn = 2 / alpha**2 - 2
    floor_mat = lc.PhongMaterial(
        ambient=1.0,
        diffuse=1.0,
        specular=0.04 * (blinn + 8) / 8,
        shininess=blinn / 4,
        texture=checker,
        alpha_cutoff=0.5,
        side="both",
    )
    alpha = 0.4**2
    blinn = 2 / alpha**2 - 2
    base = np.array([0.8, 0.1, 0.05])
    red = lc.PhongMaterial(
        ambient=base * 0.8,
        diffuse=base * 0.8,
        specular=(0.04 * 0.8 + base * 0.2) * (blinn + 8) / 8,
        shininess=blinn / 4,
        side="front",
    )
    positions, normals, uvs, _, indices = quad(4.0)
    uvs = np.column_stack([uvs[:, 0], 1 - uvs[:, 1]])
    floor = lc.geometry.Geometry(positions, normals, uvs, indices.reshape(-1, 3))
    p, n, i = cube()
    box = lc.geometry.Geometry(p, n, None, i.reshape(-1, 3))
    big = scene.add(lc.Mesh(box, red, translation=(-0.4, 0.5, 0), rotation=Q_PARENT))
    big.add(lc.Mesh(box, red, translation=(1.2, 0.2, 0.3), scale=0.5))
    scene.add(lc.Mesh(floor, floor_mat, rotation=(-math.sin(pi / 4), 0, 0, math.cos(pi / 4))))
    sun = np.array([1.0, 0.9, 0.8]) * 1.5 / pi
    scene.add(lc.DirectionalLight(direction=(0, 0, -1), diffuse=sun, specular=sun, rotation=DOWN))
    bulb = np.array([0.3, 0.5, 1.0]) * 8.0 / pi
    scene.add(
        lc.PointLight(
            position=(1.5, 1, 1.5),
            diffuse=bulb,
            specular=bulb,
            constant=1e-4,
            quadratic=1.0,
            range=6.0,
        )
    )
    scene.add(
        lc.SpotLight(
            position=(0, 3, 3),
            direction=(0, 0, -1),
            rotation=DOWN,
            diffuse=30 / pi,
            specular=30 / pi,
            constant=1e-4,
            quadratic=1.0,
            inner_angle=math.degrees(0.3),
            outer_angle=math.degrees(0.5),
        )
    )
    camera = lc.PerspectiveCamera(
        50.0,
        position=(0.5, 2.5, 5.0),
        target=None,
        near=0.1,
        far=50.0,
        rotation=(-math.sin(math.radians(12)), 0, 0, math.cos(math.radians(12))),
    )
    return scene, camera


def test_loaded_scene_renders_as_the_hand_built_one(tmp_path, make_renderer):
    model = lc.load_gltf(gltf_scene(tmp_path / "scene.glb"), materials="phong")
    renderer = make_renderer(128, 96)
    loaded = renderer.render(model.scene, model.camera)
    scene, camera = hand_built()
    expected = renderer.render(scene, camera)
    assert loaded.std() > 20, "the scene is lit and visible"
    np.testing.assert_array_equal(loaded, expected)
    # the comparison is sharp: the spot's cone in radians instead of degrees changes pixels
    spot = next(n for n in scene.traverse() if isinstance(n, lc.SpotLight))
    spot.set_cone(math.degrees(0.3) * 0.8, math.degrees(0.5) * 0.8)
    assert np.abs(renderer.render(scene, camera).astype(int) - loaded).max() > 10


def test_cli_renders_a_glb(tmp_path):
    path = gltf_scene(tmp_path / "scene.glb")
    out = tmp_path / "scene.png"
    result = run_cli(CliRunner(), "render", path, "-o", out, "--size", "96x72")
    assert result.exit_code == 0, result.output
    image = np.asarray(Image.open(out))
    assert image.shape == (72, 96, 3) and image.std() > 20
    loaded = lc.load_scene_file(path)
    assert (loaded.width, loaded.height) == (640, 480) and loaded.colorspace == "srgb"
    assert loaded.samples == 4 and loaded.camera.name == "eye"


TILTED = np.broadcast_to(np.array([170, 128, 230], np.uint8), (4, 4, 3)).copy()
GLOW = np.broadcast_to(np.array([255, 128, 40], np.uint8), (2, 2, 3)).copy()


def surfaces_gltf(path):
    """A normal-mapped, emissive floor (with TANGENT) under a blended pane."""
    builder = GltfBuilder()
    positions, normals, uvs, tangents, indices = quad(3.0)
    bumps, glow = builder.texture(TILTED), builder.texture(GLOW)
    floor_mat = builder.material(
        normalTexture=g.NormalMaterialTexture(index=bumps, scale=0.7),
        emissiveFactor=[0.3, 0.2, 0.1], emissiveTexture=g.TextureInfo(index=glow),
        pbrMetallicRoughness=PBR(baseColorFactor=[0.6, 0.6, 0.6, 1], metallicFactor=0.0,
                                 roughnessFactor=0.5))  # fmt: skip
    pane_mat = builder.material(
        alphaMode="BLEND",
        doubleSided=True,
        pbrMetallicRoughness=PBR(
            baseColorFactor=[0.1, 0.3, 0.9, 0.4], metallicFactor=0.0, roughnessFactor=1.0
        ),
    )
    builder.node(mesh=builder.mesh(positions, indices, normals, uvs, tangents, floor_mat))
    builder.node(mesh=builder.mesh(positions * 0.5, indices, normals, material=pane_mat),
                 translation=[0.3, 0.2, 0.8])  # fmt: skip
    builder.lights({"type": "point", "intensity": 10.0})
    builder.node(translation=[0.5, 0.8, 1.5], extensions={"KHR_lights_punctual": {"light": 0}})
    builder.gltf.cameras.append(g.Camera(type="perspective", perspective=g.Perspective(
        yfov=math.radians(60), znear=0.1, zfar=20.0)))  # fmt: skip
    builder.node(camera=0, translation=[0, 0, 3.5])
    return builder.save_glb(path)


def surfaces_by_hand():
    pi = math.pi
    scene = lc.Scene(background=(0.0097, 0.0097, 0.0097))
    positions, normals, uvs, tangents, indices = quad(3.0)
    uvs = np.column_stack([uvs[:, 0], 1 - uvs[:, 1]])
    floor = lc.geometry.Geometry(positions, normals, uvs, indices.reshape(-1, 3),
                                 tangents=tangents)  # fmt: skip
    blinn = 2 / 0.25**2 - 2
    floor_mat = lc.PhongMaterial(
        ambient=0.6,
        diffuse=0.6,
        specular=0.04 * (blinn + 8) / 8,
        shininess=blinn / 4,
        normal_map=lc.Texture(TILTED, filter="mipmap"),
        normal_scale=0.7,
        emissive=(0.3, 0.2, 0.1),
        emissive_map=lc.Texture(GLOW, filter="mipmap", colorspace="srgb"),
        side="front",
    )
    scene.add(lc.Mesh(floor, floor_mat))
    pane = lc.geometry.Geometry(positions * 0.5, normals, None, indices.reshape(-1, 3))
    pane_mat = lc.PhongMaterial(
        ambient=(0.1, 0.3, 0.9),
        diffuse=(0.1, 0.3, 0.9),
        specular=0.04,
        shininess=1.0,
        side="both",
        opacity=0.4,
    )
    scene.add(lc.Mesh(pane, pane_mat, translation=(0.3, 0.2, 0.8)))
    scene.add(lc.PointLight(position=(0.5, 0.8, 1.5), diffuse=10 / pi, specular=10 / pi,
                            constant=1e-4, quadratic=1.0))  # fmt: skip
    camera = lc.PerspectiveCamera(60.0, position=(0, 0, 3.5), target=None, near=0.1, far=20.0)
    return scene, camera


def test_normal_maps_emission_and_blending_render_as_by_hand(tmp_path, make_renderer):
    model = lc.load_gltf(surfaces_gltf(tmp_path / "surfaces.glb"), materials="phong")
    renderer = make_renderer(96, 96)
    loaded = renderer.render(model.scene, model.camera)
    expected = renderer.render(*surfaces_by_hand())
    assert loaded.std() > 5
    np.testing.assert_array_equal(loaded, expected)


def test_the_example_glb_is_what_its_tool_writes(tmp_path):
    """examples/assets/orrery.glb is generated: the committed file matches the script."""
    import importlib.util
    import json
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    spec = importlib.util.spec_from_file_location(
        "make_gltf_example", root / "tools" / "make_gltf_example.py"
    )
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    fresh = tool.build().save_glb(tmp_path / "orrery.glb")

    def content(path):
        document = g.GLTF2.load_binary(str(path))
        data = json.loads(document.gltf_to_json())
        data["asset"].pop("generator", None)  # names pygltflib's version
        return data, document.binary_blob()

    assert content(fresh) == content(root / "examples" / "assets" / "orrery.glb")
