"""NumPy implementations of every shading equation, named like their GLSL counterparts.

These are the oracle the tests compare GPU images with; they are written from the equations
(see :mod:`luciole.scene.lights`), independently of the GPU data layout. The ray caster
(:mod:`~luciole.reference.raycast`, :mod:`~luciole.reference.raycast_shading`) renders exact
spheres, planes and boxes with those equations and hard shadows, for what a rasterizer only
approximates (depth, silhouettes, shadow maps).
"""

from luciole.reference.phong import (
    attenuation,
    diffuse_factor,
    point_falloff,
    range_factor,
    shade_directional_light,
    shade_point_light,
    shade_spot_light,
    shade_surface,
    specular_factor,
    spot_factor,
    to_unorm8,
)
from luciole.reference.raycast import Box, Plane, Sphere, nearest_hits, occluded, pixel_hits
from luciole.reference.raycast_shading import (
    area_visibility,
    blocked,
    raycast_image,
    shade_hits,
    shadowed,
    visibility,
)

__all__ = [
    "Box",
    "Plane",
    "Sphere",
    "area_visibility",
    "attenuation",
    "blocked",
    "diffuse_factor",
    "nearest_hits",
    "occluded",
    "pixel_hits",
    "point_falloff",
    "range_factor",
    "raycast_image",
    "shade_directional_light",
    "shade_hits",
    "shade_point_light",
    "shade_spot_light",
    "shade_surface",
    "shadowed",
    "specular_factor",
    "spot_factor",
    "to_unorm8",
    "visibility",
]
