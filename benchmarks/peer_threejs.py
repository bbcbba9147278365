"""The three.js peer of the web page: a :class:`~peer_scene.PeerScene` rebuilt in three.js,
in a page served from localhost to the same Chromium that draws luciole's page.

three.js comes from the npm registry (``npm install three@THREE_VERSION`` into a folder the
benchmark manages, :func:`install_three`; never committed). Mapping, as a three.js user
would write the same scene (the same choices as the pygfx peer, ``peer_pygfx.py``):

- one ``BufferGeometry`` per luciole geometry (positions, normals, indices), shared by every
  ``Mesh`` drawing it; one ``MeshPhongMaterial`` per luciole material (``color`` = Kd,
  ``specular`` = Ks, ``shininess`` = 4 s: three.js's Phong is Blinn-Phong), ``FrontSide``
  on closed geometry (luciole culls back faces there), else both sides;
- ``DirectionalLight``, ``PointLight(colour, intensity, distance=range, decay)`` and
  ``SpotLight(angle=outer, penumbra=1 - inner / outer)``, intensity matched to luciole's
  attenuation at the scene's centre (:func:`peer_scene.falloff_match`); the lights' ambient
  colours summed into one ``AmbientLight``;
- ``WebGLRenderer({antialias: true})`` at pixel ratio 1 (the browser's 4x MSAA), linear
  output (luciole's default), luciole's camera matrices and clip planes;
- shadows where a light casts them: three.js's ``PCFShadowMap`` at luciole's map size, the
  directional light's shadow camera fitted to the scene's bounds.

The page exposes ``window.bench.frame(angle)``: the camera turned ``angle`` radians about
the vertical through the pivot luciole's page orbits about, then one ``render``.
"""

from __future__ import annotations

import base64
import json
import math
import subprocess
from pathlib import Path

import numpy as np
from peer_scene import PeerScene, attenuation_at, colour_and_intensity, falloff_match, fit_shininess

THREE_VERSION = "0.187.0"  # r187, the release the issue measured


def install_three(folder: Path) -> Path:
    """``three`` from the npm registry into ``folder/node_modules`` (once); its module file."""
    module = folder / "node_modules" / "three" / "build" / "three.module.js"
    package = folder / "node_modules" / "three" / "package.json"
    if package.exists() and json.loads(package.read_text())["version"] == THREE_VERSION:
        return module
    folder.mkdir(parents=True, exist_ok=True)
    subprocess.run(
        ["npm", "install", "--no-save", "--no-audit", "--no-fund", "--prefix", str(folder),
         f"three@{THREE_VERSION}"],
        check=True, capture_output=True, text=True,
    )  # fmt: skip
    return module


def _b64(array: np.ndarray) -> str:
    return base64.b64encode(np.ascontiguousarray(array).tobytes()).decode("ascii")


def scene_json(scene: PeerScene, pivot_distance: float) -> dict:
    """The peer scene as the page's JSON (arrays as base64 little-endian)."""
    closed: dict[int, bool] = {}
    for mesh in scene.meshes:
        closed[mesh.material] = closed.get(mesh.material, True) and bool(
            scene.geometries[mesh.geometry].closed
        )
    centre = scene.centre
    lights = []
    ambient = np.zeros(3)
    low, high = scene.bounds
    for light in scene.lights:
        if light.kind == "directional":
            colour, intensity = colour_and_intensity(light.diffuse)
            record = {"kind": "directional", "colour": colour, "intensity": intensity,
                      "position": (centre - light.direction * 10).tolist(),
                      "target": centre.tolist()}  # fmt: skip
            ambient += light.ambient
        else:
            decay, scale = falloff_match(light, centre)
            colour, intensity = colour_and_intensity(light.diffuse, scale)
            ambient += light.ambient * attenuation_at(light, centre)
            record = {"kind": light.kind, "colour": colour, "intensity": intensity,
                      "distance": light.range or 0.0, "decay": decay,
                      "position": light.position.tolist()}  # fmt: skip
            if light.kind == "spot":
                record["angle"] = math.radians(light.outer_angle)
                record["penumbra"] = 1.0 - light.inner_angle / light.outer_angle
                record["target"] = (light.position + light.direction).tolist()
        record["shadow"] = bool(light.cast_shadow)
        record["map_size"] = int(light.shadow_map_size or 1024)
        lights.append(record)
    camera = scene.camera
    return {
        "size": list(scene.size),
        "background": scene.background.tolist(),
        "geometries": [
            {
                "positions": _b64(g.positions.astype("<f4")),
                "normals": _b64(g.normals.astype("<f4")),
                "indices": _b64(g.indices.astype("<u4")),
            }  # fmt: skip
            for g in scene.geometries
        ],
        "materials": [
            {
                "color": m.diffuse.tolist(),
                "specular": np.minimum(m.specular, 1.0).tolist(),
                "shininess": fit_shininess(m.shininess),
                "front": bool(closed.get(i, False)),
            }  # fmt: skip
            for i, m in enumerate(scene.materials)
        ],
        "meshes": [
            {
                "geometry": m.geometry,
                "material": m.material,
                "matrix": m.model.T.ravel().tolist(),  # column-major, as Matrix4.fromArray
                "cast": m.cast_shadow,
                "receive": m.receive_shadow,
            }  # fmt: skip
            for m in scene.meshes
        ],
        "lights": lights,
        "ambient": colour_and_intensity(ambient) if ambient.any() else None,
        "bounds": [low.tolist(), high.tolist()],
        "camera": {
            "pose": camera.pose.T.ravel().tolist(),
            "fov": camera.fov,
            "aspect": camera.aspect,
            "near": camera.near,
            "far": camera.far,
            "pivot_distance": pivot_distance,
        },  # fmt: skip
        "shadows": scene.shadows,
    }


#: The page (beside this file): builds the scene from ``threejs_scene.json``.
PAGE = Path(__file__).with_name("peer_threejs.html")


def write_page(folder: Path, scene: PeerScene, pivot_distance: float) -> Path:
    """``threejs.html`` and its ``threejs_scene.json`` in ``folder`` (beside node_modules)."""
    (folder / "threejs_scene.json").write_text(json.dumps(scene_json(scene, pivot_distance)))
    page = folder / "threejs.html"
    page.write_text(PAGE.read_text())
    return page
