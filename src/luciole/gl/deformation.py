"""The GPU side of skins and morph targets: joint matrices and morph deltas in float textures.

``chunks/vertex_deformation.glsl`` reads them. Joint matrices (one row of 4 RGBA32F texels
per joint, the matrix's columns) are written for every draw of a skinned mesh, from the
joints' world matrices as the frame placed them (a few hundred bytes per mesh). Morph deltas
are uploaded once per geometry version: target ``t``'s position deltas in rows
``[2t R, (2t + 1) R)``, its normal deltas after them, ``R = ceil(N / width)`` rows of
``width`` vertices. Texture units: :data:`JOINT_MATRICES_UNIT`, :data:`MORPH_DELTAS_UNIT`.
"""

from __future__ import annotations

import weakref

import moderngl
import numpy as np

from luciole.geometry.deformation import MAX_MORPH_TARGETS
from luciole.gl.uniforms import set_uniform
from luciole.render.deformation_layout import MORPH_WIDTH, joint_matrix_texels, morph_texels
from luciole.render.layouts import TEXTURE_UNITS

#: texture units of the deformation data (no material or pass uses them)
JOINT_MATRICES_UNIT = TEXTURE_UNITS["joint_matrices"]
MORPH_DELTAS_UNIT = TEXTURE_UNITS["morph_deltas"]


class DeformationTextures:
    """Joint-matrix textures per skinned mesh and morph textures per geometry (one context)."""

    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self._joints: dict[int, tuple[weakref.ref, moderngl.Texture]] = {}
        self._morphs: dict[int, tuple[weakref.ref, int, moderngl.Texture, int]] = {}
        self.uploads = 0

    def bind(self, program: moderngl.Program, mesh) -> None:
        """Upload and bind what ``program`` reads of ``mesh``'s deformation."""
        if mesh.skin is not None and "u_joint_matrices" in program:
            texels = joint_matrix_texels(mesh.skin.joint_matrices(mesh.geometry_world_matrix))
            texture = self._joint_texture(mesh, len(texels))
            texture.write(texels.tobytes())
            texture.use(JOINT_MATRICES_UNIT)
            set_uniform(program, "u_joint_matrices", JOINT_MATRICES_UNIT)
        geometry = mesh.geometry
        if geometry.morph_target_count and "u_morph_deltas" in program:
            texture, rows = self._morph_texture(geometry)
            texture.use(MORPH_DELTAS_UNIT)
            weights = np.zeros(MAX_MORPH_TARGETS, np.float32)
            weights[: geometry.morph_target_count] = mesh.morph_weights
            set_uniform(program, "u_morph_deltas", MORPH_DELTAS_UNIT)
            set_uniform(program, "u_morph_count", int(geometry.morph_target_count))
            set_uniform(program, "u_morph_width", MORPH_WIDTH)
            set_uniform(program, "u_morph_rows", rows)
            set_uniform(program, "u_morph_weights", weights)

    def _joint_texture(self, mesh, count: int) -> moderngl.Texture:
        entry = self._joints.get(id(mesh))
        if entry is not None and (entry[0]() is not mesh or entry[1].size != (4, count)):
            entry[1].release()
            entry = None
        if entry is None:
            texture = self.ctx.texture((4, count), 4, dtype="f4")
            texture.filter = moderngl.NEAREST, moderngl.NEAREST
            entry = self._joints[id(mesh)] = (weakref.ref(mesh), texture)
        return entry[1]

    def _morph_texture(self, geometry) -> tuple[moderngl.Texture, int]:
        entry = self._morphs.get(geometry.id)
        if entry is not None and (entry[0]() is not geometry or entry[1] != geometry.version):
            entry[2].release()
            entry = None
        if entry is None:
            texels, rows = morph_texels(geometry)
            texture = self.ctx.texture((MORPH_WIDTH, len(texels)), 4, texels.tobytes(), dtype="f4")
            texture.filter = moderngl.NEAREST, moderngl.NEAREST
            self.uploads += 1
            entry = self._morphs[geometry.id] = (weakref.ref(geometry), geometry.version,
                                                 texture, rows)  # fmt: skip
        return entry[2], entry[3]

    def collect_garbage(self) -> None:
        """Free the textures of meshes and geometries that no longer exist."""
        for store, slot in ((self._joints, 1), (self._morphs, 2)):
            for key in [k for k, entry in store.items() if entry[0]() is None]:
                store.pop(key)[slot].release()

    def release(self) -> None:
        for entry in self._joints.values():
            entry[1].release()
        for entry in self._morphs.values():
            entry[2].release()
        self._joints.clear()
        self._morphs.clear()
