"""Scene-file nodes drawing one geometry many times: ``type = "instances"`` (an extension)::

    [[node]]
    type = "instances"              # a luciole.InstancedMesh
    geometry = { primitive = "box", width = 0.2, height = 0.2, depth = 0.2 }
    material = "gold"
    positions = [[0, 0, 0], [1, 0, 0], [2, 0, 0]]    # inline, (N, 3)
    rotations = "crowd.npz"         # or from a file beside the scene: .npy, or .npz (the
    scales = "crowd.npz:size"       # array named as the key, or after a colon)
    colors = "colors.npy"           # (N, 3) linear RGB
    count = 2                       # draw the first 2 (default: all)

``matrices`` (N, 4, 4) replaces ``positions`` / ``rotations`` / ``scales``. Everything a
``mesh`` node takes (transform, ``geometry_*``, shadow flags, ``object_id``) applies to the
node. Arrays are checked by :class:`luciole.InstancedMesh` and reported at their key.
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np

from luciole.io import scene_schema as schema
from luciole.io.scene_build import BuildContext, build_node, given_keys
from luciole.scene import InstancedMesh, Node

ARRAY_KEYS = ("matrices", "positions", "rotations", "scales", "colors")


class InstancesNodeSpec(schema.MeshNodeSpec):
    """``type = "instances"``: an :class:`luciole.InstancedMesh`."""

    type: Literal["instances"]  # type: ignore[assignment]
    matrices: Any = None
    positions: Any = None
    rotations: Any = None
    scales: Any = None
    colors: Any = None
    count: schema.integer(0) | None = None


schema.register_node_kind("instances", InstancesNodeSpec)


def _array(value, key: str, ctx: BuildContext, loc: tuple) -> np.ndarray:
    """An inline array, or one read from a ``.npy`` / ``.npz`` file beside the scene."""
    if not isinstance(value, str):
        try:
            return np.array(value, dtype=np.float64)
        except (TypeError, ValueError):
            raise ctx.error(loc, "expected an array of numbers or a .npy / .npz file") from None
    name, member = value, ""
    if ".npz:" in value:
        name, member = value.split(".npz:", 1)
        name += ".npz"
    path = ctx.base_dir / name
    if path.suffix not in (".npy", ".npz"):
        raise ctx.error(loc, f"expected a .npy or .npz file, got {value!r}")
    if not path.is_file():
        raise ctx.error(loc, f"no file {name!r} beside the scene (looked for {path})")
    try:
        data = np.load(path, allow_pickle=False)
        if path.suffix == ".npy":
            return np.asarray(data, np.float64)
        with data:
            member = member or key
            if member not in data.files:
                found = ", ".join(data.files) or "none"
                raise ctx.error(loc, f"{name} holds no array {member!r} (it has: {found})")
            return np.asarray(data[member], np.float64)
    except (OSError, ValueError) as exc:
        raise ctx.error(loc, f"cannot read {name}: {exc}") from None


@build_node.register
def _instances(spec: InstancesNodeSpec, ctx: BuildContext, loc: tuple) -> Node:
    from luciole.io.scene_build import _node_kwargs

    geometry = ctx.geometry(spec.geometry, (*loc, "geometry"))
    material = ctx.material(spec.material, (*loc, "material"))
    arrays = {key: _array(getattr(spec, key), key, ctx, (*loc, key))
              for key in ARRAY_KEYS if getattr(spec, key) is not None}  # fmt: skip
    with ctx.api(loc, spec.model_fields_set):
        node = InstancedMesh(geometry, material, **arrays, **given_keys(spec, "count"),
                             object_id=spec.object_id, **_node_kwargs(spec))  # fmt: skip
    node.cast_shadow = spec.cast_shadow
    node.receive_shadow = spec.receive_shadow
    for key in ("geometry_translation", "geometry_rotation", "geometry_scale", "geometry_matrix"):
        value = getattr(spec, key)
        if value is not None:
            with ctx.api((*loc, key)):
                setattr(node, key, np.array(value))
    return node
