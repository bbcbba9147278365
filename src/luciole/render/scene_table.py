"""A scene's drawable meshes as arrays, kept across frames and updated where they changed.

:class:`SceneTable` walks the scene once, parents before children, and keeps every drawable
mesh (visible, with triangles) as a row: its model matrix (world matrix times geometry
transform), normal matrix, world bounding sphere and whether the matrix mirrors, plus the
enabled lights. Later frames read :data:`luciole.changes.CHANGES`:

* the structure counter moved (a node added, removed, hidden; a mesh's geometry or material
  replaced; any material value) or a geometry's arrays were replaced: walk again;
* nodes were moved: recompute the world matrices of those nodes' subtrees only, with the
  same arithmetic as the walk (so a row is bit for bit what a fresh walk gives), and the
  derived arrays of the rows that changed.

:attr:`SceneTable.version` grows whenever any row or the light list changed, so what is
derived from the table (a frame's batches) can be kept while it stays.
"""

from __future__ import annotations

import numpy as np

from luciole.changes import CHANGES
from luciole.render import visibility
from luciole.render.batching import MaterialCodes, material_row
from luciole.render.programs import material_program
from luciole.render.surface_variants import is_deformed
from luciole.scene.camera import Camera
from luciole.scene.instanced_mesh import InstancedMesh, compose_trs_arrays
from luciole.scene.lights import Light
from luciole.scene.mesh import Mesh
from luciole.scene.node import Node
from luciole.scene.scene import Scene

_IDENTITY = np.eye(4)
#: node types that only group and place their children
_GROUPS = (Node, Scene)


class SceneTable:
    """Rows of the drawable meshes of one scene (see the module docstring)."""

    def __init__(self, scene):
        self.scene = scene
        self.version = 0
        self._structure = -1
        self._position = -1
        self._reshaped_position = -1
        self._members: set[int] = set()  # ids of the nodes the walk reached (hidden ones too)
        self._geometry_versions: list[tuple] = []
        self.meshes: list[Mesh] = []
        self.lights: list[Light] = []
        #: what a frame derived from this version of the table, under its own key
        self.frame_cache: tuple | None = None

    def update(self) -> bool:
        """Bring the rows up to date; True when anything changed since the last call."""
        moved = None
        structure = CHANGES.structure
        reshaped, reshaped_position = CHANGES.reshaped.since(self._reshaped_position)
        if (structure == self._structure and reshaped is not None and self._geometries_unchanged()
                and not self._touches(reshaped)):  # fmt: skip
            moved, position = CHANGES.motion.since(self._position)
            if moved is not None and not moved:
                self._reshaped_position = reshaped_position
                return False
        if moved is None:
            self._position = CHANGES.position
            self._rebuild()
        else:
            self._position = position
            self._apply_moves(moved)
        self._reshaped_position = reshaped_position
        self._structure = structure
        if moved is not None and not self._changed:  # lights, cameras, other scenes' nodes
            return False
        self.version += 1
        return True

    def _touches(self, nodes: list) -> bool:
        """Whether any of ``nodes`` (reshaped since the last frame) is in this scene."""
        members = self._members
        return any(id(node) in members for node in nodes)

    def _geometries_unchanged(self) -> bool:
        return all(g.version == v for g, v in self._geometry_versions)

    # -- the full walk -------------------------------------------------------------------
    def _rebuild(self) -> None:
        self.meshes, self.lights = [], []
        #: the other visible nodes that draw something (points, emitters, sprites, lines,
        #: dynamic systems...), in scene order: what the passes after the meshes look into
        self.others: list = []
        self._rows: dict[int, int] = {}  # id(mesh) -> row
        self._members = set()
        self._worlds: dict[int, tuple] = {}  # id(node with children) -> (node, world|None)
        models: list[np.ndarray] = []
        self._walk(self.scene, None, models)
        count = len(self.meshes)
        self.models = np.stack(models) if models else np.empty((0, 4, 4))
        geometries = {id(m.geometry): m.geometry for m in self.meshes}
        self._geometry_versions = [(g, g.version) for g in geometries.values()]
        spheres = {key: g.bounding_sphere for key, g in geometries.items()}
        local = [_local_sphere(m, spheres) for m in self.meshes]
        self.local_centres = np.array([c for c, _ in local]).reshape(count, 3)
        self.local_radii = np.array([r for _, r in local], float)
        rows: dict[int, np.ndarray] = {}  # once per material
        for mesh in self.meshes:
            if id(mesh.material) not in rows:
                rows[id(mesh.material)] = material_row(mesh.material)
        self.material_rows = np.array([rows[id(m.material)] for m in self.meshes])
        self.material_rows = self.material_rows.reshape(count, 10)
        self._batching_codes()
        #: rows of meshes with an outline (never culled; the effect plan reads only these)
        self.outlined = np.array(
            [i for i, m in enumerate(self.meshes) if getattr(m, "outline", None) is not None], int
        )
        self._derive(slice(None))
        self._index()

    def _batching_codes(self) -> None:
        """Per row, what batching groups by (:class:`~luciole.render.batching.ItemCodes`) and
        the material's ``side`` (0 automatic, 1 front, 2 back, 3 both)."""
        meshes = self.meshes
        codes = MaterialCodes(material_program)
        per_row = [codes.code(mesh.material) for mesh in meshes]
        geometries: dict[int, int] = {}
        self.geometries: list = []
        for mesh in meshes:
            if id(mesh.geometry) not in geometries:
                geometries[id(mesh.geometry)] = len(self.geometries)
                self.geometries.append(mesh.geometry)
        count = len(meshes)
        self.geometry_code = np.fromiter((geometries[id(m.geometry)] for m in meshes), np.int64,
                                         count)  # fmt: skip
        self.material_code = np.fromiter((c[0] for c in per_row), np.int64, count)
        self.program_code = np.fromiter((c[1] for c in per_row), np.int64, count)
        self.group_code = np.fromiter((c[2] for c in per_row), np.int64, count)
        self.transparent = np.fromiter((c[3] for c in per_row), bool, count)
        self.no_shadow = np.fromiter((not m._receive_shadow for m in meshes), bool, count)
        self.own = np.fromiter((isinstance(m, InstancedMesh) for m in meshes), bool, count)
        #: skinned or morphed meshes: batches of their own, spheres from their joints
        self.deformed = np.fromiter((is_deformed(m) for m in meshes), bool, count)
        self.deformed_rows = np.flatnonzero(self.deformed)
        sides = {None: 0, "front": 1, "back": 2, "both": 3}
        self.side_code = np.fromiter((sides[getattr(m.material, "side", None)] for m in meshes),
                                     np.int64, count)  # fmt: skip
        self._closed: dict[int, bool] = {}
        #: some material reads tangents (a normal map): the frame checks texture coordinates
        self.uses_tangents = any(getattr(m.material, "uses_tangents", False) for m in meshes)

    def cull_codes(self, rows: np.ndarray, outside: np.ndarray) -> np.ndarray:
        """The face to cull of ``rows`` (an index into ``CULL_FACES``: 0 none, 1 back,
        2 front), each seen from ``outside`` its sphere or not (see ``cull_faces``)."""
        side = self.side_code[rows]
        automatic = (side == 0) & outside
        closed = np.zeros(len(rows), bool)
        if automatic.any():  # closedness is detected on first use, once per geometry
            geometry = self.geometry_code[rows]
            for code in np.unique(geometry[automatic]).tolist():
                if code not in self._closed:
                    self._closed[code] = bool(self.geometries[code].closed)
                closed |= (geometry == code) & self._closed[code]
        # front: cull back faces; back: cull front faces; both: none; automatic: back faces
        # of closed geometry seen from outside
        return np.select([side == 1, side == 2, side == 3], [1, 2, 0], (automatic & closed) * 1)

    def _walk(self, root, root_parent_world, models: list) -> None:
        """Append (or, for a subtree walk, overwrite) the rows of ``root``'s subtree."""
        rows, worlds = self._rows, self._worlds
        stack: list = [(root, root_parent_world)]
        members = self._members
        while stack:
            node, parent_world = stack.pop()
            members.add(id(node))  # a hidden node too: showing it reshapes the scene
            if not node.visible:
                continue
            local = node.transform.composed_or_none()
            if local is None:
                world = parent_world
            else:
                world = local if parent_world is None else parent_world @ local
            if isinstance(node, Mesh) and len(node.geometry.indices):
                model = self._model(node, world)
                if models is not None:
                    rows[id(node)] = len(self.meshes)
                    self.meshes.append(node)
                    models.append(model)
                else:
                    row = rows[id(node)]
                    self.models[row] = model
                    if isinstance(node, InstancedMesh):  # its instances may have moved
                        self.local_centres[row], self.local_radii[row] = node.bounding_sphere()
                    self._changed.append(row)
            elif models is not None and isinstance(node, Light):
                if node.enabled:
                    self.lights.append(node)
            elif (
                models is not None
                and type(node) not in _GROUPS
                and not isinstance(node, (Camera, Mesh))
            ):
                self.others.append(node)
            children = node._children
            parts = node.drawn_parts  # drawn like children (a dynamic system's spheres)
            if children or parts:
                worlds[id(node)] = (node, world)
                stack.extend((child, world) for child in reversed(children))
                stack.extend((part, world) for part in parts)

    @staticmethod
    def _model(mesh: Mesh, world) -> np.ndarray:
        if isinstance(mesh, InstancedMesh):  # its row holds the node's world matrix
            return _IDENTITY if world is None else world
        shape = mesh.geometry_transform.composed_or_none()
        model = world if shape is None else (shape if world is None else world @ shape)
        return _IDENTITY if model is None else model

    # -- incremental ---------------------------------------------------------------------
    def _index(self) -> None:
        """Sorted ids of the rows and of the nodes with children, for vectorized look-ups;
        for each row, its parent (an index into ``_parents``) and whether it is plain (a
        Mesh without a geometry transform, composed in NumPy when it moves)."""
        ids = np.fromiter(self._rows.keys(), np.int64, len(self._rows))
        rows = np.fromiter(self._rows.values(), np.int64, len(self._rows))
        order = np.argsort(ids)
        self._row_ids, self._row_of = ids[order], rows[order]
        self._world_ids = np.sort(np.fromiter(self._worlds.keys(), np.int64, len(self._worlds)))
        parents: dict[int, int] = {}
        self._parents: list = []
        parent_of = np.empty(len(self.meshes), np.int64)
        plain = np.zeros(len(self.meshes), bool)
        for row, mesh in enumerate(self.meshes):
            parent = mesh._parent
            key = parents.get(id(parent))
            if key is None:
                key = parents[id(parent)] = len(self._parents)
                self._parents.append(parent)
            parent_of[row] = key
            plain[row] = type(mesh) is Mesh and mesh.geometry_transform.composed_or_none() is None
        self._parent_of, self._plain = parent_of, plain

    def _apply_moves(self, moved: list) -> None:
        worlds = self._worlds
        self._changed: list[int] = []
        ids = np.unique(np.fromiter(map(id, moved), np.int64, len(moved)))
        # Nodes with children first (few): their subtrees are walked again.
        grouping = np.isin(ids, self._world_ids)
        for node_id in ids[grouping].tolist():
            node = worlds[node_id][0]
            parent = node._parent
            parent_world = worlds[id(parent)][1] if parent is not None else None
            self._walk(node, parent_world, None)
        # Then the moved leaves that are rows (their parents' worlds now current). Ids of
        # live objects are unique, and the log keeps the moved nodes alive.
        leaves = ids[~grouping]
        found = np.searchsorted(self._row_ids, leaves)
        inside = found < len(self._row_ids)
        found, leaves = found[inside], leaves[inside]
        rows = self._row_of[found[self._row_ids[found] == leaves]]
        plain = self._plain[rows]
        for row in rows[~plain].tolist():  # one by one: instanced meshes, geometry transforms
            node = self.meshes[row]
            parent = node._parent
            parent_world = worlds[id(parent)][1] if parent is not None else None
            local = node.transform.composed_or_none()
            if local is None:
                world = parent_world
            else:
                world = local if parent_world is None else parent_world @ local
            self.models[row] = self._model(node, world)
            if isinstance(node, InstancedMesh):  # its instances may have moved
                self.local_centres[row], self.local_radii[row] = node.bounding_sphere()
            self._changed.append(row)
        rows = rows[plain]
        if len(rows):
            # Plain meshes in one NumPy pass per parent, with the arithmetic of
            # Transform.composed and the walk's products (rows equal a fresh walk's).
            meshes = self.meshes
            transforms = [meshes[row].transform for row in rows.tolist()]
            locals_ = compose_trs_arrays(
                np.array([t._translation for t in transforms]),
                np.array([t._rotation for t in transforms]),
                np.array([t._scale for t in transforms]),
            )
            parent_of = self._parent_of[rows]
            for key in np.unique(parent_of).tolist():
                members = parent_of == key
                parent = self._parents[key]
                parent_world = worlds[id(parent)][1] if parent is not None else None
                group = locals_[members]
                self.models[rows[members]] = group if parent_world is None else parent_world @ group
            self._changed += rows.tolist()
        if self._changed:
            self._derive(np.unique(np.array(self._changed)))

    def _derive(self, rows) -> None:
        """Normal matrices, world spheres and mirroring of ``rows`` (a slice or indices)."""
        models = self.models[rows]
        normals = np.linalg.inv(models[:, :3, :3]).transpose(0, 2, 1)
        centres, radii = visibility.world_spheres(
            models, self.local_centres[rows], self.local_radii[rows]
        )
        mirrored = np.linalg.det(models[:, :3, :3]) < 0.0
        if isinstance(rows, slice):
            self.normals, self.centres, self.radii, self.mirrored = (
                normals,
                centres,
                radii,
                mirrored,
            )
        else:
            self.normals[rows] = normals
            self.centres[rows] = centres
            self.radii[rows] = radii
            self.mirrored[rows] = mirrored


def _local_sphere(mesh: Mesh, spheres: dict) -> tuple:
    """The sphere the row's matrix moves: the geometry's, or one holding every instance."""
    if isinstance(mesh, InstancedMesh):
        return mesh.bounding_sphere()
    return spheres[id(mesh.geometry)]


def scene_table(scene) -> SceneTable:
    """The table kept on ``scene`` (created on first use), brought up to date."""
    table = scene.__dict__.get("_scene_table")
    if table is None:
        table = SceneTable(scene)
        object.__setattr__(scene, "_scene_table", table)
    table.update()
    return table
