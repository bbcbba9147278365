"""Write ``examples/assets/orrery.glb``, the glTF scene of ``examples/gltf_orrery.py``.

A small animated orrery built from luciole's own primitives and written with pygltflib
through the tests' ``GltfBuilder`` (tests/gltf_builder.py): a checkered floor (sRGB texture),
an emissive sun holding a point light, a planet on a turning arm (LINEAR rotation) whose
moon bobs (CUBICSPLINE translation) and pulses (STEP scale), a cut-out sign (alphaMode MASK,
double-sided), a glass pane (BLEND), a directional and a spot light, and a camera. Run from
the repository root; the file is about 60 KB and committed, so the example needs no tool::

    .venv/bin/python tools/make_gltf_example.py
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pygltflib as g

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

import luciole as lc  # noqa: E402
from gltf_builder import GltfBuilder  # noqa: E402

OUTPUT = ROOT / "examples" / "assets" / "orrery.glb"
PBR = g.PbrMetallicRoughness


def add_geometry(builder: GltfBuilder, geometry, material: int, name: str) -> int:
    """A luciole geometry as a glTF mesh (uvs back to glTF's v-down convention)."""
    uvs = np.column_stack([geometry.uvs[:, 0], 1.0 - geometry.uvs[:, 1]])
    return builder.mesh(geometry.positions, geometry.indices.reshape(-1), geometry.normals, uvs,
                        material=material, name=name)  # fmt: skip


def about_y(degrees: float) -> list[float]:
    half = math.radians(degrees) / 2
    return [0.0, math.sin(half), 0.0, math.cos(half)]


def build() -> GltfBuilder:
    b = GltfBuilder()
    squares = np.kron((np.indices((8, 8)).sum(0) % 2), np.ones((8, 8)))
    checker = np.where(squares[..., None] > 0, [200, 190, 170], [60, 70, 90]).astype(np.uint8)
    sign = np.zeros((32, 32, 4), np.uint8)
    sign[..., :3] = (230, 120, 30)
    yy, xx = np.mgrid[:32, :32]
    sign[..., 3] = np.where(((xx - 15.5) ** 2 + (yy - 15.5) ** 2 < 180) & ((xx // 6) % 2 == 0),
                            255, 0)  # fmt: skip
    floor_tex = b.texture(checker, {"magFilter": 9729, "minFilter": 9987})
    sign_tex = b.texture(sign, {"magFilter": 9728, "minFilter": 9728, "wrapS": 33071,
                                "wrapT": 33071})  # fmt: skip

    floor_mat = b.material(name="floor", pbrMetallicRoughness=PBR(
        baseColorTexture=g.TextureInfo(index=floor_tex), metallicFactor=0.0,
        roughnessFactor=0.8))  # fmt: skip
    sun_mat = b.material(
        name="sun",
        emissiveFactor=[1.0, 0.75, 0.3],
        pbrMetallicRoughness=PBR(
            baseColorFactor=[1.0, 0.8, 0.4, 1.0], metallicFactor=0.0, roughnessFactor=1.0
        ),
    )
    planet_mat = b.material(
        name="planet",
        pbrMetallicRoughness=PBR(
            baseColorFactor=[0.15, 0.35, 0.9, 1.0], metallicFactor=0.0, roughnessFactor=0.35
        ),
    )
    moon_mat = b.material(
        name="moon",
        pbrMetallicRoughness=PBR(
            baseColorFactor=[0.9, 0.85, 0.8, 1.0], metallicFactor=0.5, roughnessFactor=0.3
        ),
    )
    sign_mat = b.material(
        name="sign",
        alphaMode="MASK",
        alphaCutoff=0.5,
        doubleSided=True,
        pbrMetallicRoughness=PBR(
            baseColorTexture=g.TextureInfo(index=sign_tex), metallicFactor=0.0, roughnessFactor=0.6
        ),
    )
    glass_mat = b.material(
        name="glass",
        alphaMode="BLEND",
        doubleSided=True,
        pbrMetallicRoughness=PBR(
            baseColorFactor=[0.6, 0.9, 0.8, 0.35], metallicFactor=0.0, roughnessFactor=0.1
        ),
    )

    floor = add_geometry(b, lc.geometry.plane(8.0, 8.0), floor_mat, "floor")
    ball = lc.geometry.sphere(1.0, 24, 12)
    sun = add_geometry(b, ball, sun_mat, "sun")
    planet = add_geometry(b, ball, planet_mat, "planet")
    moon = add_geometry(b, ball, moon_mat, "moon")
    card = lc.geometry.plane(1.0, 1.0)
    sign_mesh = add_geometry(b, card, sign_mat, "sign")
    glass = add_geometry(b, card, glass_mat, "glass")

    b.lights(
        {"type": "point", "name": "sunlight", "color": [1.0, 0.85, 0.6], "intensity": 25.0,
         "range": 12.0},
        {"type": "directional", "name": "sky", "color": [0.5, 0.6, 1.0], "intensity": 0.6},
        {"type": "spot", "name": "spot", "intensity": 60.0,
         "spot": {"innerConeAngle": 0.25, "outerConeAngle": 0.45}},
    )  # fmt: skip
    b.node(name="floor", mesh=floor, translation=[0, -0.6, 0])
    b.node(name="sun", mesh=sun, scale=[0.45] * 3, translation=[0, 0.4, 0],
           extensions={"KHR_lights_punctual": {"light": 0}})  # fmt: skip
    moon_node = b.node(root=False, name="moon", mesh=moon, translation=[0.9, 0, 0],
                       scale=[0.18] * 3)  # fmt: skip
    planet_node = b.node(root=False, name="planet", mesh=planet, translation=[2.4, 0, 0],
                         scale=[0.35] * 3, children=[moon_node])  # fmt: skip
    # the moon's translation is in the planet's (scaled) space: 0.9 / 0.35 units out
    b.gltf.nodes[moon_node].translation = [0.9 / 0.35, 0.0, 0.0]
    b.gltf.nodes[moon_node].scale = [0.18 / 0.35] * 3
    arm = b.node(name="arm", translation=[0, 0.4, 0], children=[planet_node])
    b.node(
        name="sign",
        mesh=sign_mesh,
        translation=[-2.2, 0.3, -1.2],
        rotation=[math.sin(math.pi / 4), 0, 0, math.cos(math.pi / 4)],
        scale=[1.4, 1.0, 1.4],
    )
    b.node(
        name="glass",
        mesh=glass,
        translation=[1.2, 0.1, 1.6],
        rotation=[math.sin(math.pi / 4) * 0.9, 0.3, 0, math.cos(math.pi / 4)],
        scale=[1.6, 1.0, 1.0],
    )
    b.node(name="sky", rotation=[-0.3535534, 0.3535534, 0.1464466, 0.8535534],
           extensions={"KHR_lights_punctual": {"light": 1}})  # fmt: skip
    b.node(name="spot", translation=[-2.2, 3.5, 1.0], rotation=[-0.6, 0, 0, 0.8],
           extensions={"KHR_lights_punctual": {"light": 2}})  # fmt: skip
    b.gltf.cameras.append(g.Camera(type="perspective", name="view", perspective=g.Perspective(
        yfov=math.radians(40), znear=0.1, zfar=40.0, aspectRatio=16 / 9)))  # fmt: skip
    b.node(
        name="camera",
        camera=0,
        translation=[0.0, 3.2, 7.0],
        rotation=[-math.sin(math.radians(12)), 0, 0, math.cos(math.radians(12))],
    )

    times = np.linspace(0.0, 4.0, 5)
    turn = [about_y(-90 * k) for k in range(5)]
    bob_times = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    heights = np.array([[0, 0, 0], [0, 1.2, 0], [0, 0, 0], [0, -1.2, 0], [0, 0, 0]], float)
    tangent = np.array([[0, 1.5, 0], [0, 0, 0], [0, -1.5, 0], [0, 0, 0], [0, 1.5, 0]])
    bob = np.stack([tangent, heights + [0.9 / 0.35, 0, 0], tangent], 1).reshape(-1, 3)
    pulse = [[0.18 / 0.35] * 3, [0.26 / 0.35] * 3] * 2 + [[0.18 / 0.35] * 3]
    b.animation([(arm, "rotation", times, turn, "LINEAR"),
                 (moon_node, "translation", bob_times, bob, "CUBICSPLINE"),
                 (moon_node, "scale", times, pulse, "STEP")], name="orbit")  # fmt: skip
    return b


def main() -> None:
    OUTPUT.parent.mkdir(parents=True, exist_ok=True)
    build().save_glb(OUTPUT)
    print(f"wrote {OUTPUT.relative_to(ROOT)} ({OUTPUT.stat().st_size / 1000:.0f} KB)")


if __name__ == "__main__":
    main()
