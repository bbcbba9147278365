"""The three.js peer of luciole's StandardMaterial scenes (``peer_threejs_pbr.html``), for the
side-by-side comparison ``compare_pbr_threejs.py``; three.js from the npm registry as for
``peer_threejs.py`` (the same version, the same folder).

Mapping, as a three.js user would write the same scene:

- ``MeshStandardMaterial(color=base_color, metalness=metallic, roughness, emissive)``,
  ``FrontSide`` on closed geometry, else both sides; luciole's geometry arrays as they are;
- lights in three.js's physically based units. Its Lambert term is ``albedo / pi`` where
  luciole's direct light is ``pi * Ld * N.L * f``, so every intensity is ``pi`` times
  luciole's (``peer_scene.colour_and_intensity``). A directional light needs nothing more.
  A point or spot light falls off as ``intensity / d^decay`` (times a window that reaches 0
  at ``distance``) where luciole divides by ``c + l d + q d^2``: three.js cannot express
  that polynomial, so ``decay`` is its leading power (2, 1 or 0) and the intensity is scaled
  to give luciole's attenuation at the meshes' centre (``peer_scene.falloff_match``); nearer
  and farther the two differ. ``distance`` is luciole's range (0, unbounded, where it has
  none). Spot cones: ``angle = outer``, ``penumbra = 1 - inner / outer``. The lights'
  ambient colours are summed into one ``AmbientLight`` (pi times, as three.js divides it by
  pi too);
- ``scene.environment``: luciole's cube faces (half floats, GL slot order: the same texels
  in the same directions) through ``PMREMGenerator.fromCubemap``;
  ``scene.environmentIntensity`` = luciole's ``environment_intensity``;
- ``renderer.toneMapping`` the same operator (three.js's ACES fitted, AgX and Neutral are the
  ones luciole follows), ``toneMappingExposure = 2^exposure``, sRGB or linear output; the
  background colour as the renderer's clear colour (not tone mapped, as luciole's);
- ``WebGLRenderer({antialias: true})`` at pixel ratio 1, luciole's camera matrices.
"""

from __future__ import annotations

import base64
import json
import math
from pathlib import Path

import numpy as np
from peer_scene import attenuation_at, colour_and_intensity, describe_frame, falloff_match

from luciole.render.frame_state import build_frame_state
from luciole.web.environment_data import hdr_cube_faces

PAGE = Path(__file__).with_name("peer_threejs_pbr.html")


def _b64(array: np.ndarray) -> str:
    return base64.b64encode(np.ascontiguousarray(array).tobytes()).decode("ascii")


def _environment(cube, intensity: float) -> dict:
    if not cube.is_hdr:
        raise TypeError("peer_threejs_pbr: only float (HDR) environment cubes are mapped")
    faces, _ = hdr_cube_faces(cube)
    return {"size": int(cube.size), "faces": [_b64(f) for f in faces], "intensity": intensity}


def scene_json(scene, camera, size, *, tone_mapping, colorspace, exposure) -> dict:
    """luciole's ``scene`` seen by ``camera`` as the peer page's JSON."""
    width, height = size
    described = describe_frame(scene, camera, width, height)
    frame = build_frame_state(scene, camera, width / height, frustum_culling=False)
    standard = [item.mesh.material for item in frame.draw_items]
    order: dict[int, int] = {}
    materials = []
    for record, material in zip(described.meshes, standard, strict=True):
        if id(material) not in order:
            order[id(material)] = len(materials)
            closed = bool(described.geometries[record.geometry].closed)
            materials.append({
                "color": np.asarray(material.base_color, float).tolist(),
                "metalness": float(material.metallic), "roughness": float(material.roughness),
                "emissive": np.asarray(material.emissive, float).tolist(), "front": closed,
            })  # fmt: skip
        record.material = order[id(material)]
    centre = described.centre
    lights, ambient = [], np.zeros(3)
    for light in described.lights:
        if light.kind == "directional":
            colour, intensity = colour_and_intensity(light.diffuse)
            lights.append({"kind": "directional", "colour": colour, "intensity": intensity,
                           "position": (centre - light.direction * 10).tolist(),
                           "target": centre.tolist()})  # fmt: skip
            ambient += light.ambient
            continue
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
        lights.append(record)
    environment = getattr(scene, "environment", None)
    peer = described.camera
    return {
        "size": [int(width), int(height)],
        "background": np.clip(described.background, 0.0, 1.0).tolist(),
        "tone_mapping": tone_mapping,
        "colorspace": colorspace,
        "exposure": float(exposure),
        "environment": None
        if environment is None
        else _environment(environment, float(scene.environment_intensity)),
        "geometries": [
            {
                "positions": _b64(g.positions.astype("<f4")),
                "normals": _b64(g.normals.astype("<f4")),
                "indices": _b64(g.indices.astype("<u4")),
            }  # fmt: skip
            for g in described.geometries
        ],
        "materials": materials,
        "meshes": [
            {"geometry": m.geometry, "material": m.material, "matrix": m.model.T.ravel().tolist()}
            for m in described.meshes
        ],  # fmt: skip
        "lights": lights,
        "ambient": colour_and_intensity(ambient) if ambient.any() else None,
        "camera": {
            "pose": peer.pose.T.ravel().tolist(),
            "fov": peer.fov,
            "aspect": peer.aspect,
            "near": peer.near,
            "far": peer.far,
        },  # fmt: skip
    }


def write_page(folder: Path, data: dict) -> Path:
    """``threejs_pbr.html`` and its ``threejs_pbr_scene.json`` in ``folder`` (beside
    node_modules)."""
    (folder / "threejs_pbr_scene.json").write_text(json.dumps(data))
    page = folder / "threejs_pbr.html"
    page.write_text(PAGE.read_text())
    return page
