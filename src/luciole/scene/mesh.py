"""A drawable node: a geometry with a material."""

from __future__ import annotations

from luciole.errors import ValidationError
from luciole.geometry.geometry import Geometry
from luciole.materials import Material, PhongMaterial
from luciole.scene.node import Node


class Mesh(Node):
    """A node that draws ``geometry`` with ``material``.

    The geometry is placed by ``geometry_world_matrix`` (the node's world matrix times its
    geometry-only transform). ``outline`` (None by default) asks for an outline around it.
    """

    def __init__(self, geometry: Geometry, material: Material | None = None, **node_kwargs):
        super().__init__(**node_kwargs)
        self.geometry = geometry
        self.material = material if material is not None else PhongMaterial()
        self.outline = None

    @property
    def geometry(self) -> Geometry:
        return self._geometry

    @geometry.setter
    def geometry(self, value: Geometry) -> None:
        if not isinstance(value, Geometry):
            raise ValidationError(f"Mesh.geometry: expected a Geometry, got {type(value).__name__}")
        self._geometry = value

    @property
    def material(self) -> Material:
        return self._material

    @material.setter
    def material(self, value: Material) -> None:
        if not isinstance(value, Material):
            raise ValidationError(f"Mesh.material: expected a Material, got {type(value).__name__}")
        self._material = value
