"""Draw order and instancing groups of a frame's visible meshes (pure data, no GL).

Meshes that share a geometry, a material, the same face state (culled face, mirrored or not)
and ``receive_shadow`` become one :class:`DrawBatch`, drawn with one instanced call whatever
their transforms and parents. Plain Phong materials (no map, emission, environment or
blending: :func:`shares_rows`) that differ only in their values share a batch too: each
instance record carries its material's row (``Ka``, ``Kd``, ``Ks``, ``s``) and the batch is
drawn by the program variant that reads them per instance (``MATERIAL_PER_INSTANCE``), so
20,000 meshes of 20,000 colours are one draw, as Unity's SRP batcher and Bevy's material slabs
draw them. Opaque batches are ordered like three.js orders opaque items:
grouped by program, then by material, and front to back (by view depth) within each group;
the groups themselves come nearest first, so the whole frame runs as close to front to back
as the grouping allows and the depth test rejects hidden fragments before they are shaded.
The instances inside a batch are front to back too. Transparent materials (``opacity < 1``)
are never instanced: each is its own batch, after every opaque one, back to front.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable
from dataclasses import dataclass, replace

import numpy as np

from luciole.materials import PhongMaterial
from luciole.render.surface_variants import is_deformed

#: floats per instance: model matrix (16, column-major), normal matrix (9), draw-item index,
#: then the material row: ambient (3), diffuse (3), specular (3) and shininess
INSTANCE_FLOATS = 36
#: where the material row starts in an instance record
MATERIAL_ROW = 26
#: moderngl format and attribute names of one instance record (see surface_varyings_vs.glsl)
INSTANCE_FORMAT = "16f 9f 1f 3f 3f 4f/i"
INSTANCE_ATTRIBUTES = (
    "i_model", "i_normal_matrix", "i_item", "i_ambient", "i_diffuse", "i_specular_shininess"
)  # fmt: skip
#: program defines that rows can stand for (everything else stays one material per batch)
_ROW_DEFINES = frozenset({(), (("BLINN_PHONG", 1),)})
#: On a CPU driver a batch of at most APART_MAX_INSTANCES instances of at least
#: APART_MIN_TRIANGLES triangles each is drawn one instance a draw, its record in uniforms
#: (:func:`drawn_apart`). llvmpipe's instanced draws are slower per vertex: 64 spheres drawn
#: apart took 0.92 the time of one instanced draw at 1,280 triangles each, 0.80 at 5,120,
#: 0.88 at 20,480, but 1.10 at 320 (a draw's own cost, about 30 us, then dominates); the
#: cap bounds the Python loop (about 30 ms). A GPU keeps the one instanced draw.
APART_MIN_TRIANGLES = 1024
APART_MAX_INSTANCES = 1024
#: the program define of a batch drawn apart (surface_varyings_vs.glsl)
INSTANCE_UNIFORMS_DEFINE = ("INSTANCE_UNIFORMS", 1)


@dataclass
class DrawBatch:
    """Instances of one geometry with one material and face state, front to back.

    ``items`` index the frame's ``draw_items``; ``instances`` are their records
    (:data:`INSTANCE_FLOATS` float32 each) in drawing order.
    """

    geometry: object
    material: object
    cull: str | None
    mirrored: bool
    items: np.ndarray
    instances: np.ndarray
    transparent: bool = False
    receive_shadow: bool = True
    #: the instances' material rows differ: draw with the per-instance material variant
    material_rows: bool = False
    deformed: object = None  # the mesh, when it is skinned or morphed (a batch of its own)
    #: an InstancedMesh drawn from its streams (``instances``), and the ``(start, count)``
    #: runs of its instances to draw (None: all)
    node: object = None
    runs: list | None = None
    #: a transparent InstancedMesh's streams back to front (the lit pass draws these)
    sorted_instances: object = None

    @property
    def count(self) -> int:
        return len(self.instances)

    @property
    def drawn(self) -> int:
        """The instances drawn (those of the runs)."""
        return self.count if self.runs is None else sum(count for _, count in self.runs)

    @property
    def key(self) -> tuple:
        """Identifies the batch across frames (its instance buffer is kept under it)."""
        extra = (int(self.items[0]),) if self.transparent or self.deformed is not None else ()
        shade = () if self.receive_shadow else ("no shadow",)
        rows = ("rows",) if self.material_rows else ()
        material = id(self.geometry), id(self.material)
        node = () if self.node is None else ("node", id(self.node))
        return (*material, self.cull, self.mirrored, *shade, *rows, *extra, *node)


def heavy_and_few(geometry, count: int) -> bool:
    """Whether ``count`` instances of ``geometry`` are few and heavy enough for a CPU driver
    to draw them one a draw (:data:`APART_MIN_TRIANGLES`, :data:`APART_MAX_INSTANCES`)."""
    triangles = getattr(geometry, "triangle_count", 0)
    return count <= APART_MAX_INSTANCES and triangles >= APART_MIN_TRIANGLES


def drawn_apart(batch: DrawBatch) -> bool:
    """Whether a CPU driver should draw ``batch`` one instance a draw with its records in
    uniforms (``INSTANCE_UNIFORMS``): few heavy instances of a mesh batch (not an
    InstancedMesh's streams, nor a skinned or morphed mesh). The image is the same."""
    if batch.node is not None or batch.deformed is not None:
        return False
    return heavy_and_few(batch.geometry, batch.count)


def material_row(material) -> np.ndarray:
    """The 10 floats of a Phong material's row: ``Ka``, ``Kd``, ``Ks``, ``max(s, 1e-4)``
    (what ``bind_phong_coefficients`` sets as uniforms); zeros for other materials."""
    if not isinstance(material, PhongMaterial):
        return np.zeros(10)
    return np.concatenate([material._ambient, material._diffuse, material._specular,
                           [max(material._shininess, 1e-4)]])  # fmt: skip


def shares_rows(material, program) -> bool:
    """Whether ``material`` may share a batch with other materials of its ``program``: a
    Phong material whose program reads nothing but its four coefficients."""
    return (isinstance(material, PhongMaterial) and material._opacity >= 1.0
            and getattr(program, "defines", None) in _ROW_DEFINES)  # fmt: skip


def instance_records(models: np.ndarray, normal_matrices: np.ndarray,
                     material_rows: np.ndarray | None = None) -> np.ndarray:  # fmt: skip
    """(N, INSTANCE_FLOATS) float32 records of N model and normal matrices, item = row, and
    the (N, 10) material rows (zeros when not given)."""
    n = len(models)
    records = np.empty((n, INSTANCE_FLOATS), np.float32)
    records[:, :16] = np.asarray(models).transpose(0, 2, 1).reshape(n, 16)
    records[:, 16:25] = np.asarray(normal_matrices).transpose(0, 2, 1).reshape(n, 9)
    records[:, 25] = np.arange(n)
    records[:, MATERIAL_ROW:] = 0.0 if material_rows is None else material_rows
    return records


def two_sided_passes(batches: list[DrawBatch]) -> list[DrawBatch]:
    """Transparent batches as drawn: one drawn on both sides (no culling) becomes two, its
    back faces (front culled) then its front faces, so the near side blends over the far."""
    passes = []
    for batch in batches:
        if batch.cull is None:
            passes += [replace(batch, cull="front"), replace(batch, cull="back")]
        else:
            passes.append(batch)
    return passes


def is_transparent(material) -> bool:
    """Blended materials (``opacity`` below 1) are sorted back to front, one draw each."""
    return float(getattr(material, "opacity", 1.0)) < 1.0


#: GL face to cull per cull code of :class:`ItemCodes`
CULL_FACES = (None, "back", "front")


@dataclass
class ItemCodes:
    """What batching reads of each draw item, as arrays (one entry per item).

    ``geometry``, ``material`` and ``program`` index the items' distinct geometries,
    materials and programs; ``group`` is what an item batches under (its material, or the
    rows of its program when :func:`shares_rows`); ``cull`` indexes :data:`CULL_FACES`;
    ``own`` marks items drawn as a batch of their own (an InstancedMesh); ``deformed``
    (optional) those whose mesh is skinned or morphed, also a batch of their own (their
    joint matrices and weights are uniforms of the draw).
    """

    depth: np.ndarray
    geometry: np.ndarray
    material: np.ndarray
    group: np.ndarray
    program: np.ndarray
    cull: np.ndarray
    mirrored: np.ndarray
    no_shadow: np.ndarray
    transparent: np.ndarray
    own: np.ndarray
    deformed: np.ndarray | None = None


class MaterialCodes:
    """Numbers for the materials, programs and groups of a frame (see :class:`ItemCodes`)."""

    def __init__(self, program_of: Callable[[object], Hashable]):
        self.program_of = program_of
        self.materials: dict[int, tuple] = {}  # id -> (material, program, group, transparent)
        self.programs: dict[Hashable, int] = {}
        self.groups: dict[Hashable, int] = {}

    def code(self, material) -> tuple[int, int, int, bool]:
        """``(material, program, group, transparent)`` codes of ``material``."""
        entry = self.materials.get(id(material))
        if entry is None:
            program = self.program_of(material)
            program_code = self.programs.setdefault(program, len(self.programs))
            shared = shares_rows(material, program)
            group = ("rows", program) if shared else id(material)
            group_code = self.groups.setdefault(group, len(self.groups))
            entry = (len(self.materials), program_code, group_code, is_transparent(material))
            self.materials[id(material)] = entry
        return entry


def item_codes(items: list, program_of: Callable[[object], Hashable]) -> ItemCodes:
    """The :class:`ItemCodes` of draw items (one pass over them)."""
    codes = MaterialCodes(program_of)
    geometries: dict[int, int] = {}
    per_item = [codes.code(item.mesh.material) for item in items]
    face = {face: code for code, face in enumerate(CULL_FACES)}
    return ItemCodes(
        depth=np.array([item.depth for item in items], np.float64),
        geometry=np.array(
            [geometries.setdefault(id(item.mesh.geometry), len(geometries)) for item in items],
            np.int64,
        ),  # fmt: skip
        material=np.array([c[0] for c in per_item], np.int64),
        program=np.array([c[1] for c in per_item], np.int64),
        group=np.array([c[2] for c in per_item], np.int64),
        cull=np.array([face[item.cull] for item in items], np.int64),
        mirrored=np.array([bool(item.mirrored) for item in items], bool),
        no_shadow=np.array([not item.mesh._receive_shadow for item in items], bool),
        transparent=np.array([c[3] for c in per_item], bool),
        own=np.array([getattr(item, "instances", None) is not None for item in items], bool),
        deformed=np.array([is_deformed(item.mesh) for item in items], bool),
    )


def build_batches(
    items: list,
    records: np.ndarray,
    program_of: Callable[[object], Hashable],
    *,
    instancing: bool = True,
    sort: bool = True,
    codes: ItemCodes | None = None,
) -> list[DrawBatch]:
    """The frame's draws, in order.

    Parameters
    ----------
    items : list of DrawItem
        With ``mesh``, ``depth`` (view depth of the bounding sphere's centre), ``cull`` and
        ``mirrored``.
    records : (len(items), INSTANCE_FLOATS) float32
        The instance record of each item (:func:`instance_records`).
    program_of : callable ``material -> hashable``
        What groups materials by program (their program description).
    instancing : bool
        ``False`` draws every item on its own (same order rules), for comparisons.
    sort : bool
        ``False`` keeps the scene's order (batches by their first item, instances in scene
        order; transparent ones still last), like three.js's ``sortObjects = false``.
    codes : ItemCodes, optional
        The items' codes when the caller has them (:func:`item_codes` otherwise): the
        grouping and ordering below are NumPy passes over them, no loop over the items.
    """
    if not items:
        return []
    c = item_codes(items, program_of) if codes is None else codes
    opaque = np.flatnonzero(~c.transparent)
    batches = _opaque_batches(items, records, c, opaque, instancing, sort) if len(opaque) else []
    transparent = np.flatnonzero(c.transparent)
    if sort:
        transparent = transparent[np.argsort(-c.depth[transparent], kind="stable")]
    batches += [_batch(items, records, np.array([i]), transparent=True)
                for i in transparent.tolist()]  # fmt: skip
    return batches


def _opaque_batches(items, records, c: ItemCodes, opaque: np.ndarray, instancing: bool,
                    sort: bool) -> list[DrawBatch]:  # fmt: skip
    """Grouped (geometry, group, face state), ranked by program, material and nearness."""
    n = len(items)
    index = np.arange(n)
    # One key per group: geometry, group, face state; an item of its own gets a unique one.
    key = (((c.geometry * (int(c.group.max()) + 1) + c.group) * 3 + c.cull) * 2
           + c.mirrored) * 2 + c.no_shadow  # fmt: skip
    alone = c.own if instancing else np.ones(n, bool)
    if c.deformed is not None:
        alone = alone | c.deformed
    key = np.where(alone, -1 - index, key)[opaque]
    _, first, inverse = np.unique(key, return_index=True, return_inverse=True)
    # Groups numbered in the order of their first item (the scene's order).
    rank = np.empty(len(first), np.int64)
    rank[np.argsort(first, kind="stable")] = np.arange(len(first))
    group_of = rank[inverse.reshape(-1)]
    depth = c.depth[opaque]
    order = np.lexsort((index[opaque], depth, group_of) if sort else (index[opaque], group_of))
    members_sorted = opaque[order]
    starts = np.flatnonzero(np.r_[True, np.diff(group_of[order]) != 0])
    heads = members_sorted[starts]  # each group's first member (its nearest when sorting)
    if sort:
        near = c.depth[heads]
        programs, materials = c.program[heads], c.material[heads]
        nearest_program = np.full(int(programs.max()) + 1, np.inf)
        np.minimum.at(nearest_program, programs, near)
        nearest_material = np.full(int(materials.max()) + 1, np.inf)
        np.minimum.at(nearest_material, materials, near)
        sequence = np.lexsort((near, nearest_material[materials], nearest_program[programs]))
    else:
        sequence = np.arange(len(starts))
    groups = np.split(members_sorted, starts[1:])
    material = c.material
    batches = []
    for g in sequence.tolist():
        members = groups[g]
        mixed = bool(np.any(material[members] != material[members[0]]))
        batches.append(_batch(items, records, members, rows=mixed))
    return batches


def _batch(items, records, members: np.ndarray, *, transparent: bool = False,
           rows: bool = False) -> DrawBatch:  # fmt: skip
    first = items[members[0]]
    node = runs = None
    if getattr(first, "instances", None) is not None:  # an InstancedMesh's streams
        instances, node, runs = first.instances, first.mesh, first.runs
        mixed = first.mesh.colors is not None
    else:
        instances = np.ascontiguousarray(records[members])
        instances.flags.writeable = False  # kept with the frame's plan, never changed
        mixed = rows  # the members' materials differ: drawn from their rows
    return DrawBatch(
        geometry=first.mesh.geometry,
        material=first.mesh.material,
        cull=first.cull,
        mirrored=first.mirrored,
        items=members,
        instances=instances,
        transparent=transparent,
        receive_shadow=first.mesh._receive_shadow,
        material_rows=mixed,
        deformed=first.mesh if is_deformed(first.mesh) else None,
        node=node,
        runs=runs,
    )
