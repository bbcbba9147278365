"""NumPy implementations of every shading equation, named like their GLSL counterparts.

These are the oracle the tests compare GPU images with; they are written from the equations
(see :mod:`luciole.lights`), independently of the GPU data layout.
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

__all__ = [
    "attenuation",
    "diffuse_factor",
    "point_falloff",
    "range_factor",
    "shade_directional_light",
    "shade_point_light",
    "shade_spot_light",
    "shade_surface",
    "specular_factor",
    "spot_factor",
    "to_unorm8",
]
