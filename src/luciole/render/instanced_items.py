"""The instance records of an :class:`~luciole.scene.instanced_mesh.InstancedMesh` (no GL).

Instance ``i`` is drawn with ``model_i = world @ matrices[i] @ geometry_matrix`` and its
normal matrix (the inverse transpose of its 3x3 part), with the same arithmetic as a separate
mesh placed there; the material row of each instance is the material's, its ambient and
diffuse colours times ``colors[i]``. Records are computed once per change of the instances,
the node's world matrix or the scene's materials, and kept on the node.
"""

from __future__ import annotations

import numpy as np

from luciole.changes import CHANGES
from luciole.errors import ValidationError
from luciole.materials import PhongMaterial
from luciole.render.batching import MATERIAL_ROW, instance_records, material_row

_IDENTITY = np.eye(4)


def instanced_records(mesh, world: np.ndarray, item: int = 0) -> np.ndarray:
    """(count, INSTANCE_FLOATS) float32 records of ``mesh``'s drawn instances under
    ``world`` (the node's world matrix), drawn as draw item ``item``. Never modified once
    made (the instance buffers skip comparing an array they already hold)."""
    key = (mesh.instance_version, world.tobytes(), CHANGES.structure, item)
    kept = mesh.__dict__.get("_records_cache") or {}
    if key in kept:  # two kept: the lit pass's (its item index) and the shadow pass's
        return kept[key]
    if mesh.colors is not None and not isinstance(mesh.material, PhongMaterial):
        raise ValidationError(
            f"{mesh._label()}.colors: instance colours multiply a PhongMaterial's ambient and "
            f"diffuse colours; this one has a {type(mesh.material).__name__}"
        )
    n = mesh.count
    models = mesh.matrices[:n]
    if not np.array_equal(world, _IDENTITY):
        models = world @ models
    shape = mesh.geometry_transform.composed_or_none()
    if shape is not None:
        models = models @ shape
    normals, _ = _linear_parts(mesh, models, world, shape)
    rows = np.broadcast_to(material_row(mesh.material), (n, 10)).copy()
    if mesh.colors is not None:
        colours = mesh.colors[:n]
        rows[:, 0:3] *= colours
        rows[:, 3:6] *= colours
    records = instance_records(models, normals, rows)
    records[:, 25] = item
    assert records.shape[1] - MATERIAL_ROW == 10
    records.flags.writeable = False
    object.__setattr__(mesh, "_records_cache", {**dict(list(kept.items())[-1:]), key: records})
    return records


def _linear_parts(mesh, models: np.ndarray, world: np.ndarray, shape) -> tuple:
    """The instances' normal matrices and whether their matrices mirror (True, False, or
    None when mixed), kept while their 3x3 parts stay (only translations moving)."""
    key = (mesh.linear_version, world[:3, :3].tobytes(), None if shape is None else
           shape[:3, :3].tobytes(), len(models))  # fmt: skip
    cached = mesh.__dict__.get("_normals_cache")
    if cached is not None and cached[0] == key:
        return cached[1]
    linear = models[:, :3, :3]
    normals = np.linalg.inv(linear).transpose(0, 2, 1)
    flips = np.linalg.det(linear) < 0.0
    mirroring = bool(flips[0]) if len(flips) and (flips.all() or not flips.any()) else (
        None if len(flips) else False)  # fmt: skip
    object.__setattr__(mesh, "_normals_cache", (key, (normals, mirroring)))
    return normals, mirroring


def instance_mirroring(mesh) -> bool | None:
    """True when every drawn instance's matrix mirrors, False when none does, None when
    mixed, as of the last :func:`instanced_records` of ``mesh``."""
    return mesh.__dict__["_normals_cache"][1][1]
