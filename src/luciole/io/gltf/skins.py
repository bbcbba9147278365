"""glTF skins as luciole :class:`~luciole.scene.skin.Skin`s.

A skin names its joint nodes and, optionally, an accessor of ``MAT4`` inverse bind matrices
(identity by default); ``skeleton`` only suggests a root and is not needed. The meshes of a
node with ``skin`` get that skin; their geometries carry ``JOINTS_0`` / ``WEIGHTS_0``.
"""

from __future__ import annotations

import numpy as np

from luciole.errors import ValidationError
from luciole.io.gltf.accessors import read_accessor
from luciole.io.gltf.document import Document
from luciole.scene.mesh import check_skinned
from luciole.scene.skin import Skin


def build_skin(doc: Document, index: int, objects: dict, where: str) -> Skin:
    """A new Skin for ``skins[index]``; ``objects`` maps node indices to luciole nodes."""
    spec = doc.item("skins", index, where)
    here = f"skins[{index}]"
    joints = spec.joints or []
    if not joints:
        raise doc.error(f"{here}.joints", "a skin needs at least one joint")
    nodes = []
    for number, joint in enumerate(joints):
        doc.item("nodes", joint, f"{here}.joints[{number}]")
        if joint not in objects:
            raise doc.error(
                f"{here}.joints[{number}]", f"joint nodes[{joint}] is not in the loaded scene"
            )
        nodes.append(objects[joint])
    matrices = None
    if spec.inverseBindMatrices is not None:
        values = read_accessor(
            doc, spec.inverseBindMatrices, f"{here}.inverseBindMatrices", types=("MAT4",)
        )
        if len(values) < len(joints):
            raise doc.error(
                f"{here}.inverseBindMatrices",
                f"{len(values)} matrices for {len(joints)} joints",
            )
        # glTF stores matrices column by column
        matrices = values[: len(joints)].reshape(-1, 4, 4).transpose(0, 2, 1)
    try:
        return Skin(nodes, matrices, name=spec.name)
    except ValidationError as exc:
        raise doc.error(here, str(exc)) from None


def attach_skin(doc: Document, skin: Skin, meshes: list, where: str) -> None:
    """Give every mesh of a skinned node its skin (their geometries must have joints)."""
    for mesh in meshes:
        try:
            check_skinned(mesh.geometry, skin, "mesh")
        except ValidationError as exc:
            message = str(exc).removeprefix("mesh.skin: ")
            raise doc.error(where, f"skinned mesh {mesh.name!r}: {message}") from None
        mesh.skin = skin


def default_morph_weights(doc: Document, node_spec, mesh_spec, meshes: list, where: str):
    """The node's (else the mesh's) ``weights`` on its morphed meshes."""
    weights = node_spec.weights if node_spec.weights is not None else mesh_spec.weights
    for mesh in meshes:
        count = mesh.geometry.morph_target_count
        if not count:
            continue
        if weights is None:
            continue  # zeros
        values = np.asarray(weights, np.float64).reshape(-1)
        if len(values) != count:
            raise doc.error(f"{where}.weights", f"{len(values)} weights for {count} morph targets")
        mesh.morph_weights = values
