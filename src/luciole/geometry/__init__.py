"""Geometry: the :class:`Geometry` container, primitives, mesh loading and the monkey head.

>>> import luciole as lc
>>> ground = lc.geometry.plane(width=20.0, depth=20.0)
>>> head = lc.geometry.monkey()

Loading (:func:`load`, :func:`load_all`) imports trimesh on first use only.
"""

from luciole.geometry.geometry import Geometry, vertex_normals, welded_vertex_normals
from luciole.geometry.loading import load, load_all
from luciole.geometry.monkey import monkey
from luciole.geometry.primitives import box, cone, cylinder, plane, sphere, torus

__all__ = [
    "Geometry",
    "box",
    "cone",
    "cylinder",
    "load",
    "load_all",
    "monkey",
    "plane",
    "sphere",
    "torus",
    "vertex_normals",
    "welded_vertex_normals",
]
