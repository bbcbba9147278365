"""Helpers of the texture, cartoon and toon tests: camera-facing planes and a uv debug target."""

from __future__ import annotations

import numpy as np

import luciole as lc
from luciole.reference import to_unorm8
from luciole.reference.stylized import shade_material_surface

FACING_CAMERA = lc.math.quat_from_axis_angle((1, 0, 0), 90)  # the XZ plane turned to face +Z


def facing_plane(material, size=2.0, uv_scale=1.0, uv_offset=0.0, **node_kwargs) -> lc.Mesh:
    """A ``size`` x ``size`` plane facing +Z (u to the right, v up), uvs ``uv*scale+offset``."""
    geometry = lc.geometry.plane(size, size)
    uvs = geometry.uvs * np.float32(uv_scale) + np.float32(uv_offset)
    geometry.set_arrays(geometry.positions, geometry.normals, uvs, geometry.indices)
    return lc.Mesh(geometry, material, rotation=FACING_CAMERA, **node_kwargs)


def front_camera(height=2.0) -> lc.OrthographicCamera:
    """Looks down -Z at the origin; a 2 x 2 facing plane exactly fills a square image."""
    return lc.OrthographicCamera(height=height, position=(0, 0, 5), target=(0, 0, 0))


def expected_image(renderer, scene, camera) -> np.ndarray:
    """The NumPy reference of ``renderer.render(scene, camera)`` from the GPU's debug targets.

    Pixels whose fragment the alpha cut-out discards show the background (the tests using
    cut-outs have nothing behind the cut-out surface).
    """
    debug = renderer.render_debug(scene, camera)
    uv = debug.uv
    frame = debug.frame
    image = np.empty(debug.item.shape + (3,), np.float64)
    image[:] = np.clip(frame.background, 0.0, 1.0)
    for index, item in enumerate(frame.draw_items):
        mask = debug.item == index
        if not mask.any():
            continue
        color, kept = shade_material_surface(
            item.mesh.material,
            frame.light_objects,
            debug.position[mask].astype(np.float64),
            debug.normal[mask].astype(np.float64),
            frame.camera_position,
            uv[mask].astype(np.float64),
        )
        pixels = image[mask]
        pixels[kept] = color[kept]
        image[mask] = pixels
    return to_unorm8(image)


def random_image(height, width, channels=3, seed=0) -> np.ndarray:
    return np.random.default_rng(seed).integers(0, 256, (height, width, channels), dtype=np.uint8)
