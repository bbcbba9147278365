"""Skins: the joints that deform a mesh, and their inverse bind matrices (pure data).

A skinned mesh's geometry carries, per vertex, up to four joint indices and weights
(:attr:`luciole.geometry.Geometry.joints`, :attr:`~luciole.geometry.Geometry.weights`).
Joint ``j``'s matrix, in the mesh's own (geometry) space, is

    J_j = inverse(M_mesh) @ W_joint_j @ B_j

with ``M_mesh`` the mesh's geometry world matrix, ``W_joint_j`` the joint node's world
matrix and ``B_j`` its inverse bind matrix (glTF's ``inverseBindMatrices``: world to the
joint's space in the bind pose). A vertex moves to ``p' = sum_k w_k J_{j_k} p`` and its
normal to ``normalize(sum_k w_k mat3(J_{j_k}) n)`` before the mesh's matrix places it, so
the mesh lands at ``sum_k w_k W_joint B p`` in the world whatever its own transform (glTF's
rule: the skinned mesh node's transform is ignored). Joints are animated like any node
(their transform tracks).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from luciole.errors import ValidationError
from luciole.math.vectors import FLOAT32_MAX


class Skin:
    """The joints of a skinned mesh and their inverse bind matrices.

    Parameters
    ----------
    joints : sequence of Node
        The joint nodes, by the indices the geometry's :attr:`~luciole.geometry.Geometry.joints`
        use. At least one.
    inverse_bind_matrices : (J, 4, 4) array, optional
        World-to-joint matrices of the bind pose, one per joint; identity by default (glTF's
        default).
    name : str, optional
    """

    def __init__(self, joints: Sequence, inverse_bind_matrices=None, *, name: str | None = None):
        from luciole.scene.node import Node

        joints = list(joints)
        if not joints:
            raise ValidationError("Skin.joints: a skin needs at least one joint")
        for k, joint in enumerate(joints):
            if not isinstance(joint, Node):
                raise ValidationError(
                    f"Skin.joints[{k}]: expected a Node, got {type(joint).__name__}"
                )
        if inverse_bind_matrices is None:
            matrices = np.tile(np.eye(4), (len(joints), 1, 1))
        else:
            matrices = np.asarray(inverse_bind_matrices, np.float64)
            if matrices.shape != (len(joints), 4, 4):
                raise ValidationError(
                    f"Skin.inverse_bind_matrices: expected shape ({len(joints)}, 4, 4), "
                    f"one per joint, got {matrices.shape}"
                )
            if not np.all(np.isfinite(matrices)) or np.abs(matrices).max() > FLOAT32_MAX:
                raise ValidationError("Skin.inverse_bind_matrices: expected finite float32 values")
        self.joints = joints
        self.inverse_bind_matrices = matrices
        self.name = name

    def __repr__(self) -> str:
        label = f" {self.name!r}" if self.name else ""
        return f"<Skin{label}: {len(self.joints)} joints>"

    @property
    def joint_count(self) -> int:
        return len(self.joints)

    def joint_matrices(self, mesh_matrix) -> np.ndarray:
        """(J, 4, 4) float64 ``inverse(mesh_matrix) @ W_joint @ B`` (see the module docstring).

        ``mesh_matrix``: the skinned mesh's geometry world matrix, as it is drawn now.
        """
        worlds = np.stack([joint.world_matrix for joint in self.joints])
        inverse = np.linalg.inv(np.asarray(mesh_matrix, np.float64))
        return inverse @ worlds @ self.inverse_bind_matrices
