"""A drawable node: a geometry with a material."""

from __future__ import annotations

from luciole.errors import ValidationError
from luciole.geometry.geometry import Geometry
from luciole.materials import Material, PhongMaterial
from luciole.scene.node import Node
from luciole.scene.object_ids import check_object_id, next_object_id
from luciole.validated import flag_property


class Mesh(Node):
    """A node that draws ``geometry`` with ``material``.

    The geometry is placed by ``geometry_world_matrix`` (the node's world matrix times its
    geometry-only transform). ``outline`` (None by default) asks for an outline around it.
    ``object_id`` is the number it writes into the ``id`` output (see :attr:`object_id`).
    ``cast_shadow`` and ``receive_shadow`` (both True by default) say whether the mesh
    occludes shadow-casting lights and whether such lights' shadows fall on it.
    """

    animation_excluded = {"object_id": "an object id is a label, not a quantity"}

    cast_shadow = flag_property(
        "cast_shadow", "Whether the mesh casts shadows from lights with cast_shadow (True)."
    )
    receive_shadow = flag_property(
        "receive_shadow", "Whether shadows fall on the mesh (default True)."
    )

    def __init__(self, geometry: Geometry, material: Material | None = None, *,
                 object_id: int | None = None, **node_kwargs):  # fmt: skip
        super().__init__(**node_kwargs)
        self.geometry = geometry
        self.material = material if material is not None else PhongMaterial()
        self.outline = None
        self.cast_shadow = True
        self.receive_shadow = True
        self._object_id = next_object_id()
        self._object_id_set = False
        if object_id is not None:
            self.object_id = object_id

    @property
    def object_id(self) -> int:
        """The id this mesh writes into the ``id`` output: 1 to 4294967295 (0 is the
        background).

        Unique by default (meshes are numbered as they are created; loading a scene file or
        script numbers its meshes 1, 2, 3... in scene order, the same in every process).
        Setting it is allowed to repeat an id on purpose (one id per class of object).
        """
        return self._object_id

    @object_id.setter
    def object_id(self, value: int) -> None:
        self._object_id = check_object_id(value, f"{self._label()}.object_id")
        self._object_id_set = True

    @property
    def object_id_is_set(self) -> bool:
        """Whether :attr:`object_id` was set (rather than given by default)."""
        return self._object_id_set

    def _label(self) -> str:
        return f"Mesh {self.name!r}" if self.name else "Mesh"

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
