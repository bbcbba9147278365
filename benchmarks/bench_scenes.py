"""The scenes of the render benchmark, built with luciole's public API.

Each builder returns ``(scene, camera)``; every scene is what users render, at its full size:

* :func:`high_poly`: 25 spheres of 81,920 triangles (2.05 M) on a floor, with 1, 8
  (1 directional, 4 point, 3 spot) or 64 (1 + 48 point + 15 spot) lights.
* :func:`many_meshes`: 1000 separate meshes sharing one geometry and one material, 8 lights.
* :func:`ranged_lights`: hundreds to thousands of small point lights with a finite range
  (a town square at night) over a 160 m floor with objects.
* :func:`ply_spheres`, :func:`tilted_tori`: issue 20's unshadowed scenes (spheres read from a
  PLY file, one material object per mesh, attenuated lights; 16 tilted tori of 131 k triangles).
* :func:`light_sweep`, :func:`grid_of_boxes`: the earlier low-poly rows (light-bound and
  per-draw-bound).
"""

from __future__ import annotations

import math
import os
import tempfile
from pathlib import Path

import numpy as np

import luciole as lc


def icosphere(subdivisions: int = 6) -> lc.geometry.Geometry:
    """trimesh's unit icosphere (81,920 triangles at 6); its normals are its positions."""
    import trimesh

    mesh = trimesh.creation.icosphere(subdivisions=subdivisions)
    return lc.geometry.Geometry(
        mesh.vertices, mesh.vertices, None, mesh.faces, name=f"icosphere{subdivisions}"
    )


def _lights(count: int, rng, spread: float = 6.0) -> list:
    """1 directional light, then (count - 1) point and spot lights, 3:1, over the scene."""
    lights = [lc.DirectionalLight(direction=(-0.3, -1, -0.5), diffuse=0.5, specular=0.4)]
    others = count - 1
    spots = others // 4 if count > 8 else min(3, others)
    points = others - spots
    brightness = 2.0 / max(others, 1)
    for _ in range(points):
        colour = rng.uniform(0.3, 1.0, 3) * brightness * 2
        x, z = rng.uniform(-spread, spread, 2)
        position = (x, rng.uniform(1, 4), z)
        lights.append(lc.PointLight(position=position, diffuse=colour, specular=colour,
                                    ambient=0.02 * colour, linear=0.3))  # fmt: skip
    for _ in range(spots):
        colour = rng.uniform(0.3, 1.0, 3) * brightness * 3
        x, z = rng.uniform(-spread, spread, 2)
        lights.append(
            lc.SpotLight(position=(x, 6, z), direction=(-x * 0.2, -1, -z * 0.2), diffuse=colour,
                         specular=colour, linear=0.1, inner_angle=20, outer_angle=35)
        )  # fmt: skip
    return lights


def high_poly(light_count: int, seed: int = 1):
    """25 icospheres of 81,920 triangles in a 5 x 5 grid on a 30 m floor (2.05 M triangles)."""
    rng = np.random.default_rng(seed)
    scene = lc.Scene(background=0.8)
    scene.add(lc.Mesh(lc.geometry.plane(30, 30), lc.materials.PEARL, translation=(0, -1, 0)))
    sphere = icosphere(6)
    materials = [lc.materials.GOLD, lc.materials.JADE, lc.materials.RUBY, lc.materials.SILVER,
                 lc.materials.BRONZE]  # fmt: skip
    for i in range(25):
        x, z = (i % 5 - 2) * 2.4, (i // 5 - 2) * 2.4
        scene.add(lc.Mesh(sphere, materials[i % 5], translation=(x, 0, z)))
    for light in _lights(light_count, rng):
        scene.add(light)
    camera = lc.PerspectiveCamera(fov=45.0, position=(0, 7, 13), target=(0, -0.5, 0))
    return scene, camera


def many_meshes(count: int = 1000, seed: int = 2):
    """``count`` separate meshes (one shared 2 k-triangle sphere, one material), 8 lights."""
    rng = np.random.default_rng(seed)
    scene = lc.Scene(background=0.8)
    sphere = lc.geometry.sphere(0.3, 48, 24)
    material = lc.materials.JADE
    side = math.ceil(math.sqrt(count))
    for i in range(count):
        x, z = (i % side - side / 2) * 0.8, (i // side - side / 2) * 0.8
        scene.add(lc.Mesh(sphere, material, translation=(x, 0.3 * math.sin(i), z)))
    for light in _lights(8, rng, spread=10):
        scene.add(light)
    camera = lc.PerspectiveCamera(fov=50.0, position=(0, 14, 18), target=(0, 0, 0))
    return scene, camera


def ranged_lights(count: int, light_range: float | None = None, seed: int = 3):
    """``count`` small point lights over a 160 m floor with 400 crates and 100 pillars.

    Colour 0.6 with attenuation 1 + 4 d^2: each light gets the range one such light alone
    would have automatically (the 1/510 cut), about 8.7 m, given explicitly: left automatic,
    1024 lights would share the half step and reach about 280 m (all of the floor).
    ``light_range`` overrides it (``math.inf``: never skipped).
    """
    rng = np.random.default_rng(seed)
    scene = lc.Scene(background=0.05)
    scene.add(lc.Mesh(lc.geometry.plane(160, 160), lc.materials.PEARL, translation=(0, 0, 0)))
    crate, pillar = lc.geometry.box(1, 1, 1), lc.geometry.cylinder(0.4, 4, 24)
    for _ in range(400):
        x, z = rng.uniform(-75, 75, 2)
        scene.add(lc.Mesh(crate, lc.materials.BRONZE, translation=(x, 0.5, z)))
    for _ in range(100):
        x, z = rng.uniform(-75, 75, 2)
        scene.add(lc.Mesh(pillar, lc.materials.SILVER, translation=(x, 2, z)))
    scene.add(lc.DirectionalLight(direction=(0.2, -1, 0.4), diffuse=0.08, specular=0.0))
    for _ in range(count):
        x, z = rng.uniform(-78, 78, 2)
        colour = rng.uniform(0.2, 0.6, 3)
        light = scene.add(lc.PointLight(position=(x, rng.uniform(0.3, 2.0), z), diffuse=colour,
                                        specular=colour, quadratic=4.0))  # fmt: skip
        light.range = lc.scene.lights.automatic_range(light) if light_range is None else light_range
    camera = lc.PerspectiveCamera(fov=60.0, position=(0, 18, 40), target=(0, 0, 0), far=400)
    return scene, camera


def light_sweep(count: int, seed: int = 1):
    """Two monkeys on a box floor under ``count`` point lights (640 x 360: light-bound).

    The lights are dim (``2 / count`` at most), so most are below the automatic range's cut
    even at distance 0; they get ``range=math.inf``: this row times the light loop, every
    light at every pixel, as the baseline does.
    """
    rng = np.random.default_rng(seed)
    scene = lc.Scene(background=0.8)
    scene.add(
        lc.Mesh(lc.geometry.box(20.0, 0.2, 20.0), lc.materials.PEARL, translation=(0, -1.2, 0))
    )
    scene.add(lc.Mesh(lc.geometry.monkey(), lc.materials.BRONZE, translation=(-2, 0, 0)))
    scene.add(lc.Mesh(lc.geometry.monkey(), lc.materials.EMERALD, translation=(2, 0, 0)))
    for _ in range(count):
        x, z = rng.uniform(-8, 8, 2)
        colour = rng.uniform(0, 2.0 / count, 3)
        scene.add(
            lc.PointLight(
                position=(x, rng.uniform(0.5, 4), z),
                diffuse=colour,
                specular=colour,
                linear=0.5,
                range=math.inf,
            )  # fmt: skip
        )
    camera = lc.PerspectiveCamera(fov=45.0, position=(0, 3, 8), target=(0, 0, 0))
    return scene, camera


def grid_of_boxes(count: int):
    """``count`` small boxes in a grid, four materials, three lights: per-draw cost."""
    scene = lc.Scene(background=0.8)
    box = lc.geometry.box(0.12, 0.12, 0.12)
    presets = [lc.materials.GOLD, lc.materials.JADE, lc.materials.RUBY, lc.materials.SILVER]
    columns = 50
    for i in range(count):
        x, y = (i % columns) * 0.2 - 4.9, (i // columns) * 0.2 - 3.9
        scene.add(lc.Mesh(box, presets[(i // 10) % 4], translation=(x, y, 0)))
    scene.add(lc.DirectionalLight(direction=(0, -1, -1), diffuse=(0.3, 0.3, 0.1), specular=0.3))
    scene.add(lc.PointLight(position=(-8, 5, 5), diffuse=(1, 0, 0), specular=(1, 0, 0), linear=0.5))
    scene.add(lc.PointLight(position=(8, 5, 5), diffuse=(0, 0, 1), specular=(0, 0, 1), linear=0.5))
    camera = lc.PerspectiveCamera(fov=45.0, position=(0, 0, 12), target=(0, 0, 0))
    return scene, camera


#: The five colours of :func:`ply_spheres` (linear RGB diffuse; ambient a tenth of it).
SPHERE_COLOURS = ((0.8, 0.3, 0.2), (0.2, 0.7, 0.3), (0.2, 0.3, 0.8), (0.8, 0.7, 0.2),
                  (0.6, 0.6, 0.6))  # fmt: skip


def icosphere_ply(subdivisions: int = 6) -> Path:
    """trimesh's unit icosphere written once as a binary PLY file (in the temp folder)."""
    import trimesh

    folder = Path(tempfile.gettempdir()) / "luciole-bench"
    folder.mkdir(exist_ok=True)
    path = folder / f"icosphere{subdivisions}.ply"
    if not path.exists():
        mesh = trimesh.creation.icosphere(subdivisions=subdivisions)
        partial = path.with_suffix(f".{os.getpid()}.part")
        partial.write_bytes(trimesh.exchange.ply.export_ply(mesh, encoding="binary"))
        partial.replace(path)
    return path


def _attenuated_lights(count: int, rng, spread: float = 6.0) -> list:
    """1 directional light, then point and spot lights (4 + 3 of 8; 48 + 15 of 64), each with
    attenuation 1 / 0.35 / 0.44 (constant, linear, quadratic)."""
    lights = [lc.DirectionalLight(direction=(-0.3, -1, -0.5), diffuse=0.5, specular=0.4)]
    spots = 3 if count <= 8 else (count - 1) // 4
    points = count - 1 - spots
    falloff = {"constant": 1.0, "linear": 0.35, "quadratic": 0.44}
    for _ in range(points):
        colour = rng.uniform(0.5, 1.0, 3) * 3.0
        x, z = rng.uniform(-spread, spread, 2)
        lights.append(lc.PointLight(position=(x, rng.uniform(1, 3), z), diffuse=colour,
                                    specular=colour, ambient=0.02 * colour, **falloff))  # fmt: skip
    for _ in range(spots):
        colour = rng.uniform(0.5, 1.0, 3) * 6.0
        x, z = rng.uniform(-spread, spread, 2)
        lights.append(
            lc.SpotLight(position=(x, 3, z), direction=(-x * 0.2, -1, -z * 0.2), diffuse=colour,
                         specular=colour, inner_angle=25, outer_angle=40, **falloff)
        )  # fmt: skip
    return lights


def ply_spheres(light_count: int = 8, seed: int = 4):
    """Issue 20's unshadowed scene: 25 icospheres of 81,920 triangles read from a PLY file
    through ``lc.geometry.load``, one PhongMaterial object per sphere (5 colours, Blinn-Phong),
    on a 40 x 40 floor, under 8 (1 directional, 4 point, 3 spot) or 64 attenuated lights."""
    rng = np.random.default_rng(seed)
    scene = lc.Scene(background=0.8)
    floor = lc.PhongMaterial(ambient=0.08, diffuse=0.7, specular=0.2, shininess=16,
                             shading="blinn")  # fmt: skip
    scene.add(lc.Mesh(lc.geometry.plane(40, 40), floor, translation=(0, -1, 0)))
    sphere = lc.geometry.load(icosphere_ply(6))
    for i in range(25):
        colour = np.array(SPHERE_COLOURS[i % 5])
        material = lc.PhongMaterial(ambient=0.1 * colour, diffuse=colour, specular=0.5,
                                    shininess=40, shading="blinn")  # fmt: skip
        x, z = (i % 5 - 2) * 2.4, (i // 5 - 2) * 2.4
        scene.add(lc.Mesh(sphere, material, translation=(x, 0, z)))
    for light in _attenuated_lights(light_count, rng):
        scene.add(light)
    camera = lc.PerspectiveCamera(fov=45.0, position=(0, 7, 13), target=(0, -0.5, 0))
    return scene, camera


def tilted_tori(light_count: int = 16, seed: int = 5):
    """16 tori of 131,072 triangles (256 x 256 segments), each tilted its own way, one
    PhongMaterial each (Blinn-Phong), on a 40 x 40 floor, under 16 attenuated lights."""
    rng = np.random.default_rng(seed)
    scene = lc.Scene(background=0.8)
    floor = lc.PhongMaterial(ambient=0.08, diffuse=0.7, specular=0.2, shininess=16,
                             shading="blinn")  # fmt: skip
    scene.add(lc.Mesh(lc.geometry.plane(40, 40), floor, translation=(0, -1.2, 0)))
    torus = lc.geometry.torus(1.0, 0.3, 256, 256)
    for i in range(16):
        colour = np.array(SPHERE_COLOURS[i % 5])
        material = lc.PhongMaterial(ambient=0.1 * colour, diffuse=colour, specular=0.5,
                                    shininess=40, shading="blinn")  # fmt: skip
        x, z = (i % 4 - 1.5) * 3.0, (i // 4 - 1.5) * 3.0
        axis = rng.normal(size=3)
        half = math.radians(rng.uniform(20, 70)) / 2
        tilt = (*(math.sin(half) * axis / np.linalg.norm(axis)), math.cos(half))  # quaternion
        scene.add(lc.Mesh(torus, material, translation=(x, 0, z), rotation=tilt))
    for light in _attenuated_lights(light_count, rng, spread=7.0):
        scene.add(light)
    camera = lc.PerspectiveCamera(fov=45.0, position=(0, 8, 14), target=(0, -0.5, 0))
    return scene, camera
