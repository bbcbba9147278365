"""The scene-graph node: parent/children, an inherited transform and a geometry-only one."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from luciole.animation.animatable import Animatable
from luciole.changes import CHANGES
from luciole.errors import ValidationError
from luciole.scene.transform import Transform

#: caches frame planners keep on nodes, never pickled or copied
DERIVED_ATTRIBUTES = ("_scene_table", "_instance_streams")
#: attributes whose assignment changes what a frame draws or how it batches (see
#: :mod:`luciole.changes`); a transform change is logged by the transform itself
STRUCTURE_ATTRIBUTES = frozenset(
    {"visible", "transform", "geometry_transform", "_parent", "_geometry", "_material",
     "outline", "_cast_shadow", "_receive_shadow", "enabled", "_object_id"}
)  # fmt: skip


class Node(Animatable):
    """A node of the scene hierarchy.

    Every node has two transforms, as in the original teaching framework:

    * ``transform`` (``translation``, ``rotation``, ``scale``, ``matrix``) is relative to the
      parent and inherited by the children;
    * ``geometry_transform`` (``geometry_translation``, ...) applies to this node's own
      geometry only (a mesh's shape), never to its children.

    ``world_matrix = parent.world_matrix @ matrix`` is derived on every access, so it is never
    stale. Meshes, lights and cameras are nodes and follow their parents.
    """

    #: a root that frames are planned from (a Scene): its changes are logged parentless
    _is_root = False

    def __init__(
        self,
        name: str | None = None,
        *,
        translation=(0.0, 0.0, 0.0),
        rotation=(0.0, 0.0, 0.0, 1.0),
        scale=1.0,
        matrix=None,
        visible: bool = True,
    ):
        self.name = name
        self.visible = bool(visible)
        self.transform = Transform(translation, rotation, scale)
        if matrix is not None:
            self.transform.matrix = matrix
        self.geometry_transform = Transform()
        self._parent: Node | None = None
        self._children: list[Node] = []

    def __repr__(self) -> str:
        label = f" {self.name!r}" if self.name else ""
        return f"<{type(self).__name__}{label}>"

    def __getstate__(self) -> dict:
        # What frame planners keep on a node (a scene's table, an InstancedMesh's records) is
        # derived and tied to this process's change log: pickles and copies start without it.
        state = self.__dict__.copy()
        for key in DERIVED_ATTRIBUTES:
            state.pop(key, None)
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        transform = state.get("transform")
        if transform is not None:
            transform._owner = self  # transforms pickle without their owner

    def __setattr__(self, name: str, value) -> None:
        if name in STRUCTURE_ATTRIBUTES:
            if name == "transform" or name == "geometry_transform":
                if not isinstance(value, Transform):
                    raise ValidationError(
                        f"{type(self).__name__}.{name}: expected a Transform, "
                        f"got {type(value).__name__}"
                    )
                # A transform logs its node as moved; a geometry transform's change is
                # counted as structure (rare: planners then compose moved meshes in bulk).
                value._owner = self if name == "transform" else None
                value._structural = name == "geometry_transform"
            # A node in no scene yet changes no scene's tables (adding it logs its parent).
            if self.__dict__.get("_parent") is not None or self._is_root:
                CHANGES.changed_node(self)
        object.__setattr__(self, name, value)

    # -- hierarchy ---------------------------------------------------------------------------
    @property
    def parent(self) -> Node | None:
        return self._parent

    @property
    def children(self) -> tuple[Node, ...]:
        return tuple(self._children)

    def add(self, *nodes: Node) -> Node:
        """Attach ``nodes`` as children (re-parenting them if needed); returns the first."""
        if not nodes:
            raise ValidationError("add: expected at least one node")
        for node in nodes:
            if not isinstance(node, Node):
                raise ValidationError(f"add: expected a Node, got {type(node).__name__}")
            ancestor: Node | None = self
            while ancestor is not None:
                if ancestor is node:
                    raise ValidationError(f"add: {node!r} is an ancestor of {self!r} (a cycle)")
                ancestor = ancestor._parent
            if node._parent is not None:
                node._parent.remove(node)
            node._parent = self
            self._children.append(node)
            CHANGES.changed_node(self)
        return nodes[0]

    def remove(self, node: Node) -> None:
        """Detach a child."""
        try:
            self._children.remove(node)
        except ValueError:
            raise ValidationError(f"remove: {node!r} is not a child of {self!r}") from None
        node._parent = None
        CHANGES.changed_node(self)

    def traverse(self) -> Iterator[Node]:
        """This node and all its descendants, depth first, parents before children."""
        stack = [self]
        while stack:
            node = stack.pop()
            yield node
            stack.extend(reversed(node._children))

    def find(self, name: str) -> Node | None:
        """The first node in this subtree called ``name``, or None."""
        return next((n for n in self.traverse() if n.name == name), None)

    #: meshes drawn as parts of this node, placed by it but not among its children (a
    #: dynamic system's spheres): the renderer's scene table walks them as children
    drawn_parts: tuple = ()

    # -- inherited transform -----------------------------------------------------------------
    @property
    def translation(self) -> np.ndarray:
        return self.transform.translation

    @translation.setter
    def translation(self, value) -> None:
        self.transform.translation = value

    @property
    def rotation(self) -> np.ndarray:
        """Unit quaternion ``(x, y, z, w)``."""
        return self.transform.rotation

    @rotation.setter
    def rotation(self, value) -> None:
        self.transform.rotation = value

    @property
    def scale(self) -> np.ndarray:
        return self.transform.scale

    @scale.setter
    def scale(self, value) -> None:
        self.transform.scale = value

    @property
    def matrix(self) -> np.ndarray:
        """Local 4x4 matrix relative to the parent, ``T @ R @ S``; settable."""
        return self.transform.matrix

    @matrix.setter
    def matrix(self, value) -> None:
        self.transform.matrix = value

    # -- geometry-only transform -------------------------------------------------------------
    @property
    def geometry_translation(self) -> np.ndarray:
        return self.geometry_transform.translation

    @geometry_translation.setter
    def geometry_translation(self, value) -> None:
        self.geometry_transform.translation = value

    @property
    def geometry_rotation(self) -> np.ndarray:
        return self.geometry_transform.rotation

    @geometry_rotation.setter
    def geometry_rotation(self, value) -> None:
        self.geometry_transform.rotation = value

    @property
    def geometry_scale(self) -> np.ndarray:
        return self.geometry_transform.scale

    @geometry_scale.setter
    def geometry_scale(self, value) -> None:
        self.geometry_transform.scale = value

    @property
    def geometry_matrix(self) -> np.ndarray:
        """This node's geometry-only 4x4 matrix, not inherited by children; settable."""
        return self.geometry_transform.matrix

    @geometry_matrix.setter
    def geometry_matrix(self, value) -> None:
        self.geometry_transform.matrix = value

    # -- derived -----------------------------------------------------------------------------
    @property
    def world_matrix(self) -> np.ndarray:
        """4x4 local-to-world matrix of this node (children inherit it)."""
        m = self.transform.matrix
        node = self._parent
        while node is not None:
            m = node.transform.matrix @ m
            node = node._parent
        return m

    @property
    def geometry_world_matrix(self) -> np.ndarray:
        """4x4 matrix this node's own geometry is drawn with: ``world_matrix @ geometry_matrix``."""
        return self.world_matrix @ self.geometry_transform.matrix

    @property
    def world_position(self) -> np.ndarray:
        return self.world_matrix[:3, 3].copy()
