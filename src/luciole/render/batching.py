"""Draw order and instancing groups of a frame's visible meshes (pure data, no GL).

Meshes that share a geometry, a material, the same face state (culled face, mirrored or not)
and ``receive_shadow`` become one :class:`DrawBatch`, drawn with one instanced call whatever
their transforms and parents. Opaque batches are ordered like three.js orders opaque items:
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

#: floats per instance: model matrix (16, column-major), normal matrix (9), draw-item index
INSTANCE_FLOATS = 26
#: moderngl format and attribute names of one instance record (see surface_varyings_vs.glsl)
INSTANCE_FORMAT = "16f 9f 1f/i"
INSTANCE_ATTRIBUTES = ("i_model", "i_normal_matrix", "i_item")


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

    @property
    def count(self) -> int:
        return len(self.items)

    @property
    def key(self) -> tuple:
        """Identifies the batch across frames (its instance buffer is kept under it)."""
        extra = (int(self.items[0]),) if self.transparent else ()
        shade = () if self.receive_shadow else ("no shadow",)
        return (id(self.geometry), id(self.material), self.cull, self.mirrored, *shade, *extra)


def instance_records(models: np.ndarray, normal_matrices: np.ndarray) -> np.ndarray:
    """(N, INSTANCE_FLOATS) float32 records of N model and normal matrices, item = row."""
    n = len(models)
    records = np.empty((n, INSTANCE_FLOATS), np.float32)
    records[:, :16] = np.asarray(models).transpose(0, 2, 1).reshape(n, 16)
    records[:, 16:25] = np.asarray(normal_matrices).transpose(0, 2, 1).reshape(n, 9)
    records[:, 25] = np.arange(n)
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


def build_batches(
    items: list,
    records: np.ndarray,
    program_of: Callable[[object], Hashable],
    *,
    instancing: bool = True,
    sort: bool = True,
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
    """
    if not items:
        return []
    depths = np.array([item.depth for item in items], np.float64)
    groups: dict[tuple, list[int]] = {}
    transparent: list[int] = []
    blended: dict[int, bool] = {}  # is_transparent once per material
    for index, item in enumerate(items):
        material = item.mesh.material
        see_through = blended.get(id(material))
        if see_through is None:
            see_through = blended[id(material)] = is_transparent(material)
        if see_through:
            transparent.append(index)
            continue
        key = (id(item.mesh.geometry), id(material), item.cull, item.mirrored)
        if not item.mesh._receive_shadow:  # the stored flag: no getter per mesh and frame
            key += (False,)
        groups.setdefault(key if instancing else (*key, index), []).append(index)

    # Rank programs and materials by their nearest item: nearest group first at each level.
    nearest_program: dict[Hashable, float] = {}
    nearest_material: dict[int, float] = {}
    opaque = []
    for members in groups.values():
        members = np.array(members)
        if sort:
            members = members[np.argsort(depths[members], kind="stable")]
        first = items[members[0]]
        program = program_of(first.mesh.material)
        near = depths[members[0]]
        nearest_program[program] = min(nearest_program.get(program, np.inf), near)
        material_id = id(first.mesh.material)
        nearest_material[material_id] = min(nearest_material.get(material_id, np.inf), near)
        opaque.append((program, material_id, near, members))
    if sort:
        opaque.sort(key=lambda g: (nearest_program[g[0]], nearest_material[g[1]], g[2]))
    batches = [_batch(items, records, members) for *_, members in opaque]
    far_first = sorted(transparent, key=lambda i: -depths[i]) if sort else transparent
    batches += [_batch(items, records, np.array([i]), transparent=True) for i in far_first]
    return batches


def _batch(items, records, members: np.ndarray, *, transparent: bool = False) -> DrawBatch:
    first = items[members[0]]
    return DrawBatch(
        geometry=first.mesh.geometry,
        material=first.mesh.material,
        cull=first.cull,
        mirrored=first.mirrored,
        items=members,
        instances=np.ascontiguousarray(records[members]),
        transparent=transparent,
        receive_shadow=first.mesh._receive_shadow,
    )
