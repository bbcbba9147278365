"""Geometry: the :class:`Geometry` container, primitives and mesh loading."""

from luciole.geometry.geometry import Geometry, vertex_normals

__all__ = ["Geometry", "vertex_normals"]
