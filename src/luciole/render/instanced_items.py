"""The per-instance data of an :class:`~luciole.scene.instanced_mesh.InstancedMesh` as the
GPU reads it (no GL), kept on the node and rewritten only where it changed.

Instance ``i`` is drawn with ``model_i = world @ matrices[i] @ geometry_matrix`` and its
normal matrix (the inverse transpose of its 3x3 part), with the same float64 arithmetic as a
separate mesh placed there, then float32; its material row is the material's, its ambient
and diffuse colours times ``colors[i]``. The data is held in three streams, each a buffer of
its own on the GPU, so a frame uploads only the streams (and the rows) that changed:

* ``placement`` (N, 21) float32: columns 0-2 of ``i_model`` (four floats each, ``w = 0``)
  and ``i_normal_matrix`` (column-major): they change with the instances' rotations and
  scales and the node's world rotation and scale;
* ``translation`` (N, 3) float32: column 3 of ``i_model`` (its ``w = 1`` is GL's default
  for a missing component): all that changes when only ``positions`` move;
* ``rows`` (N, 10) float32 material rows, with ``colors`` only (``None`` otherwise).

Assigning ``positions`` every frame thus rewrites 12 bytes an instance (the hand-written
draw of issue 17 rewrites its 64-byte matrices). The draw item is not per instance: it is
the same for every instance of the node (bound once per draw).

Blocks of :data:`BLOCK` consecutive instances each get a box (node space), so a frame culls
whole blocks against the view (:func:`visible_runs`) at a cost of one test a block.
"""

from __future__ import annotations

import numpy as np

from luciole.changes import CHANGES
from luciole.errors import ValidationError
from luciole.materials import PhongMaterial
from luciole.render.batching import material_row
from luciole.scene.instanced_mesh import BLOCK

_IDENTITY = np.eye(4)
#: the attributes each stream feeds, in order: (attribute, location offset, floats)
STREAM_FORMATS = {
    "placement": (("i_model", 0, 4), ("i_model", 1, 4), ("i_model", 2, 4),
                  ("i_normal_matrix", 0, 3), ("i_normal_matrix", 1, 3),
                  ("i_normal_matrix", 2, 3)),
    "translation": (("i_model", 3, 3),),  # w: 1, GL's default for a missing component
    "rows": (("i_ambient", 0, 3), ("i_diffuse", 0, 3), ("i_specular_shininess", 0, 4)),
}  # fmt: skip
#: bytes per instance of each stream
STREAM_BYTES = {name: 4 * sum(size for _, _, size in attributes)
                for name, attributes in STREAM_FORMATS.items()}  # fmt: skip
#: runs of visible blocks a draw is split into at most (nearby runs are merged)
MAX_RUNS = 16


class InstanceStreams:
    """The drawn instances' streams (see the module docstring) and what changed in them.

    ``versions[name]`` grows whenever stream ``name`` changes; ``changed[name]`` is the
    ``(start, stop)`` rows that differ from the previous version (all rows when the length
    changed). ``mirroring`` is True when every instance's matrix mirrors, False when none
    does, None when mixed.
    """

    def __init__(self):
        self.count = 0
        self.placement = np.empty((0, 21), np.float32)
        self.translation = np.empty((0, 3), np.float32)
        self.rows: np.ndarray | None = None
        self.versions = {"placement": 0, "translation": 0, "rows": 0}
        self.changed = {"placement": (0, 0), "translation": (0, 0), "rows": (0, 0)}
        self.mirroring: bool | None = False
        self._flips = np.zeros(0, bool)
        self._keys: dict = {}

    def __len__(self) -> int:
        return self.count

    def _mark(self, name: str, start: int, stop: int) -> None:
        self.versions[name] += 1
        self.changed[name] = (start, stop)

    def models(self) -> np.ndarray:
        """(N, 16) float32 model matrices, column-major (what ``i_model`` reads)."""
        out = np.zeros((self.count, 16), np.float32)
        out[:, :12] = self.placement[:, :12]
        out[:, 12:15] = self.translation
        out[:, 15] = 1.0
        return out

    def normal_matrices(self) -> np.ndarray:
        """(N, 9) float32 normal matrices, column-major."""
        return self.placement[:, 12:]


def instance_streams(mesh, world: np.ndarray) -> InstanceStreams:
    """The streams of ``mesh``'s drawn instances under ``world`` (the node's world matrix),
    brought up to date (kept on the node; the arrays are updated in place)."""
    streams = mesh.__dict__.get("_instance_streams")
    if streams is None:
        streams = InstanceStreams()
        object.__setattr__(mesh, "_instance_streams", streams)
    if mesh.colors is not None and not isinstance(mesh.material, PhongMaterial):
        raise ValidationError(
            f"{mesh._label()}.colors: instance colours multiply a PhongMaterial's ambient and "
            f"diffuse colours; this one has a {type(mesh.material).__name__}"
        )
    n = mesh.count
    shape = mesh.geometry_transform.composed_or_none()
    shape_key = None if shape is None else shape.tobytes()
    keys = streams._keys
    linear_key = (mesh.linear_version, world[:3, :3].tobytes(), shape_key, n)
    placing_key = (mesh.instance_version, world.tobytes(), shape_key, n)
    rows_key = (mesh.colors_version, CHANGES.structure, id(mesh.material), n)
    dirty = mesh._take_dirty_rows()
    resized = n != streams.count
    if resized:
        streams.count = n
        streams.placement = np.empty((n, 21), np.float32)
        streams.translation = np.empty((n, 3), np.float32)
        streams._flips = np.zeros(n, bool)
        keys.clear()
    written = None  # rows written in place (``changed``): their colours too
    if keys.get("placing") != placing_key:
        # Rows written in place when nothing else moved; all rows otherwise.
        whole = resized or dirty is None or keys.get("world") != (world.tobytes(), shape_key)
        start, stop = (0, n) if whole else (min(dirty[0], n), min(dirty[1], n))
        if dirty is not None:
            written = (start, stop)
        linear = keys.get("linear") != linear_key
        _place(streams, mesh, world, shape, start, stop, linear)
        keys.update(placing=placing_key, linear=linear_key, world=(world.tobytes(), shape_key))
    if mesh.colors is None:
        streams.rows = None
    elif keys.get("rows") != rows_key or streams.rows is None:
        streams.rows = _material_rows(mesh, 0, n)
        streams._mark("rows", 0, n)
        keys["rows"] = rows_key
    elif written is not None and written[1] > written[0]:
        streams.rows[written[0] : written[1]] = _material_rows(mesh, *written)
        streams._mark("rows", *written)
    return streams


def _material_rows(mesh, start: int, stop: int) -> np.ndarray:
    """(stop - start, 10) float32 material rows of instances ``start:stop``."""
    rows = np.broadcast_to(material_row(mesh.material), (stop - start, 10)).copy()
    colours = mesh.colors[start:stop]
    rows[:, 0:3] *= colours
    rows[:, 3:6] *= colours
    return rows.astype(np.float32)


def _place(streams: InstanceStreams, mesh, world, shape, start: int, stop: int,
           linear: bool) -> None:  # fmt: skip
    """Rows ``start:stop`` of the placement (when ``linear``) and translation streams."""
    if stop <= start:
        return
    rows = slice(start, stop)
    matrices = mesh.matrices[rows]
    plain = shape is None and np.array_equal(world, _IDENTITY)
    if plain and not linear:  # positions moved: the matrices' last column, as it is
        positions = mesh._positions  # the same numbers, contiguous
        streams.translation[rows] = matrices[:, :3, 3] if positions is None else positions[rows]
        streams._mark("translation", start, stop)
        return
    models = matrices if np.array_equal(world, _IDENTITY) else world @ matrices
    if shape is not None:
        models = models @ shape
    streams.translation[rows] = models[:, :3, 3]
    streams._mark("translation", start, stop)
    if linear:
        three = models[:, :3, :3]
        placement = streams.placement[rows]  # a view: written in place
        for column in range(3):
            placement[:, 4 * column : 4 * column + 3] = three[:, :, column]
            placement[:, 4 * column + 3] = 0.0
        # the normal matrix inv(M)^T, column-major: the rows of inv(M)
        placement[:, 12:] = np.linalg.inv(three).reshape(-1, 9)
        streams._flips[rows] = np.linalg.det(three) < 0.0
        flips = streams._flips
        mixed = flips.any() and not flips.all()
        streams.mirroring = None if mixed else bool(len(flips) and flips[0])
        streams._mark("placement", start, stop)


def instance_mirroring(mesh) -> bool | None:
    """True when every drawn instance's matrix mirrors, False when none does, None when
    mixed, as of the last :func:`instance_streams` of ``mesh``."""
    return mesh.__dict__["_instance_streams"].mirroring


def visible_runs(mesh, world: np.ndarray, planes: np.ndarray) -> list[tuple[int, int]] | None:
    """``(start, count)`` runs of the drawn instances whose blocks may be in the view of
    ``planes`` (:func:`~luciole.render.visibility.frustum_planes`); None for all of them.

    Each block's box (:meth:`~luciole.InstancedMesh.block_boxes`) moved by ``world`` is
    tested against the planes (a box entirely outside one is culled). At most
    :data:`MAX_RUNS` runs: the shortest gaps between runs are drawn rather than split on,
    so a view costs a few draws whatever the count.
    """
    centres, halves = mesh.block_boxes()
    n = mesh.count
    if len(centres) <= 1:
        return None
    # The box moved by an affine map: its centre moved, half extents |A| h.
    centres = centres @ world[:3, :3].T + world[:3, 3]
    halves = halves @ np.abs(world[:3, :3]).T
    reach = halves @ np.abs(planes[:, :3]).T  # (B, 6): how far each box reaches each normal
    inside = np.all(centres @ planes[:, :3].T + planes[:, 3] >= -reach, axis=1)
    if inside.all():
        return None
    if not inside.any():
        return []
    edges = np.flatnonzero(np.diff(np.r_[False, inside, False].astype(np.int8)))
    starts, stops = edges[0::2], edges[1::2]  # in blocks
    if len(starts) > MAX_RUNS:
        gaps = starts[1:] - stops[:-1]
        keep = np.sort(np.argsort(gaps, kind="stable")[len(gaps) - (MAX_RUNS - 1) :])
        starts = np.r_[starts[0], starts[1:][keep]]
        stops = np.r_[stops[:-1][keep], stops[-1]]
    return [(int(a) * BLOCK, min(int(b) * BLOCK, n) - int(a) * BLOCK)
            for a, b in zip(starts.tolist(), stops.tolist(), strict=True)]  # fmt: skip


def back_to_front(mesh, world: np.ndarray, view: np.ndarray, runs) -> np.ndarray:
    """Indices of the drawn instances (those of ``runs``; all when None) farthest first
    from the camera of ``view``: by the view depth of each instance's bounding-sphere
    centre, ties in index order, as separate transparent meshes are sorted."""
    n = mesh.count
    if runs is None:
        chosen = np.arange(n)
    else:
        chosen = np.concatenate([np.arange(start, start + count) for start, count in runs]
                                or [np.zeros(0, np.int64)])  # fmt: skip
    models = mesh.matrices[chosen]
    if not np.array_equal(world, _IDENTITY):
        models = world @ models
    shape = mesh.geometry_transform.composed_or_none()
    if shape is not None:
        models = models @ shape
    centre = np.broadcast_to(np.asarray(mesh.geometry.bounding_sphere[0], np.float64),
                             (len(chosen), 3))  # fmt: skip
    # visibility.world_spheres' arithmetic, then frame_state's depth: the separate meshes'
    centres = np.einsum("nij,nj->ni", models[:, :3, :3], centre) + models[:, :3, 3]
    depths = -(centres @ view[2, :3] + view[2, 3])
    return chosen[np.argsort(-depths, kind="stable")]


def sorted_streams(streams: InstanceStreams, order: np.ndarray) -> InstanceStreams:
    """A copy of ``streams`` holding the instances of ``order`` in that order (drawn
    back to front)."""
    out = InstanceStreams()
    out.count = len(order)
    out.placement = streams.placement[order]
    out.translation = streams.translation[order]
    out.rows = None if streams.rows is None else streams.rows[order]
    out.mirroring = streams.mirroring
    return out
