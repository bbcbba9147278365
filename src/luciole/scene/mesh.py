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
    ``skin`` (None by default) is the :class:`~luciole.scene.skin.Skin` whose joints deform
    a geometry with :attr:`~luciole.geometry.Geometry.joints`; ``morph_weights`` blend the
    geometry's morph targets (animatable).
    """

    animation_excluded = {
        "object_id": "an object id is a label, not a quantity",
        "skin": "a skin is a set of joint nodes: animate the joints",
    }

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
        self._skin = None
        self._morph_weights = None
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
    def skin(self):
        """The :class:`~luciole.scene.skin.Skin` deforming the geometry, or None.

        The geometry must have :attr:`~luciole.geometry.Geometry.joints` (checked when set
        and when drawn) whose indices are below the skin's joint count.
        """
        return self._skin

    @skin.setter
    def skin(self, value) -> None:
        from luciole.scene.skin import Skin

        if value is not None and not isinstance(value, Skin):
            raise ValidationError(f"{self._label()}.skin: expected a Skin or None, got "
                                  f"{type(value).__name__}")  # fmt: skip
        if value is not None:
            check_skinned(self._geometry, value, self._label())
        self._skin = value

    @property
    def morph_weights(self):
        """Weights (K,) of the geometry's K morph targets (zeros by default; animatable).

        ``p = p0 + sum_t m_t dP_t`` (and likewise the normals), before skinning.
        """
        import numpy as np

        count = self._geometry.morph_target_count
        weights = self._morph_weights
        if weights is None or len(weights) != count:
            return np.zeros(count)
        return weights.copy()

    @morph_weights.setter
    def morph_weights(self, value) -> None:
        import numpy as np

        count = self._geometry.morph_target_count
        try:
            weights = np.asarray(value, np.float64).reshape(-1)
        except (TypeError, ValueError):
            raise ValidationError(f"{self._label()}.morph_weights: expected numbers") from None
        if len(weights) != count or not np.all(np.isfinite(weights)):
            raise ValidationError(
                f"{self._label()}.morph_weights: expected {count} finite weights (one per "
                f"morph target of the geometry), got {weights.tolist()}"
            )
        self._morph_weights = weights

    @property
    def material(self) -> Material:
        return self._material

    @material.setter
    def material(self, value: Material) -> None:
        if not isinstance(value, Material):
            raise ValidationError(f"Mesh.material: expected a Material, got {type(value).__name__}")
        # From now on its values may be drawn: their changes count (luciole.changes).
        object.__setattr__(value, "_in_use", True)
        self._material = value


def check_skinned(geometry: Geometry, skin, label: str) -> None:
    """A skinned mesh's geometry has joints, each below the skin's joint count."""
    if geometry.joints is None:
        raise ValidationError(
            f"{label}.skin: the geometry has no joints and weights (Geometry.joints / weights)"
        )
    if geometry.joints.size and int(geometry.joints.max()) >= skin.joint_count:
        raise ValidationError(
            f"{label}.skin: the geometry uses joint {int(geometry.joints.max())}, the skin has "
            f"{skin.joint_count} joints"
        )
