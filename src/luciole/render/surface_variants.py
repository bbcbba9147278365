"""The variants of a material program that a mesh's geometry asks for (pure data, no GL).

A material chooses its program (``MaterialProgram``: files and defines); the mesh's geometry
adds what its vertex stage must read: ``USE_VERTEX_COLORS`` for
:attr:`~luciole.geometry.Geometry.colors`, ``USE_UV1`` for
:attr:`~luciole.geometry.Geometry.uvs1`, ``USE_SKINNING`` for a mesh with a
:class:`~luciole.scene.skin.Skin`, ``USE_MORPH_TARGETS`` for a geometry with morph targets.
Every other draw keeps the program it had, so scenes without them compile and render as
before.

Deformed (skinned or morphed) meshes move their vertices on the GPU: each is drawn as a
batch of its own (its joint matrices and weights are uniforms of that draw), and
:func:`deformed_bounding_sphere` bounds where its vertices can be, for culling.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

from luciole.geometry.deformation import MAX_MORPH_TARGETS

VERTEX_COLORS_DEFINE = ("USE_VERTEX_COLORS", 1)
UV1_DEFINE = ("USE_UV1", 1)
SKINNING_DEFINE = ("USE_SKINNING", 1)
MORPH_TARGETS_DEFINE = ("USE_MORPH_TARGETS", 1)

__all__ = [
    "MAX_MORPH_TARGETS",
    "attribute_defines",
    "deformation_defines",
    "deformation_signature",
    "deformed_bounding_sphere",
    "is_deformed",
    "surface_defines",
    "surface_program",
    "with_defines",
]


def is_deformed(mesh) -> bool:
    """Whether the mesh's vertices move on the GPU (a skin, or morph targets)."""
    return getattr(mesh, "_skin", None) is not None or bool(mesh.geometry.morph_target_count)


def deformation_defines(mesh) -> tuple:
    """The vertex-stage defines of a mesh's skin and morph targets (empty for most)."""
    defines = ()
    if mesh.geometry.morph_target_count:
        defines += (MORPH_TARGETS_DEFINE,)
    if getattr(mesh, "_skin", None) is not None:
        defines += (SKINNING_DEFINE,)
    return defines


def surface_defines(geometry, deformed=None) -> tuple:
    """Every define a batch adds to a surface program: its geometry's optional attributes,
    and the deformation of ``deformed`` (the batch's skinned or morphed mesh, or None)."""
    extra = () if deformed is None else deformation_defines(deformed)
    return attribute_defines(geometry) + extra


def attribute_defines(geometry) -> tuple:
    """The defines of a geometry's optional attributes the fragment stage reads (vertex
    colours, a second uv set). Anything drawn with a material may pass through: a
    geometry-like object without these arrays adds nothing."""
    defines = ()
    if getattr(geometry, "colors", None) is not None:
        defines += (VERTEX_COLORS_DEFINE,)
    if getattr(geometry, "uvs1", None) is not None:
        defines += (UV1_DEFINE,)
    return defines


def with_defines(defines, extra) -> tuple:
    """``defines`` (pairs) with each of ``extra`` added once, in order."""
    defines = tuple(defines)
    return defines + tuple(d for d in extra if d not in defines)


@functools.cache
def _variant(spec, extra: tuple):
    return dataclasses.replace(spec, defines=with_defines(spec.defines, extra))


def surface_program(spec, geometry, deformed=None, drawing=()):
    """``spec`` (a ProgramSpec), or its variant for what a batch of ``geometry`` (and its
    deformed mesh) needs: one object per spec and set of defines, so batches of it group
    together. Batches that are not meshes of the scene (a dynamic system's instances) pass
    their geometry alone. ``drawing``: the defines of how the batch is drawn
    (:meth:`luciole.gl.surface_draws.SurfaceDraws.vertex_defines`)."""
    extra = surface_defines(geometry, deformed) + tuple(drawing)
    return spec if not extra else _variant(spec, extra)


def deformed_bounding_sphere(mesh) -> tuple[np.ndarray, float]:
    """A sphere (geometry space) holding every vertex of ``mesh`` as deformed now.

    Morphing moves a vertex by at most ``sum_t |m_t| max_v |dP_t,v|``; a skinned vertex
    ``sum_k w_k J_k p`` (weights >= 0) lies in the convex hull of the ``J_k p``, so within
    the sphere around the joints' images of the (morphed) bounding sphere. Conservative,
    cheap (no vertex is deformed on the CPU).
    """
    geometry = mesh.geometry
    centre, radius = geometry.bounding_sphere
    if geometry.morph_target_count:
        reach = np.linalg.norm(np.asarray(geometry.morph_positions, np.float64), axis=2).max(axis=1)
        radius = radius + float(np.abs(mesh.morph_weights) @ reach)
    skin = getattr(mesh, "_skin", None)
    if skin is None:
        return np.asarray(centre, np.float64), float(radius)
    matrices = skin.joint_matrices(mesh.geometry_world_matrix)
    weights = np.asarray(geometry.weights, np.float64)
    used = np.unique(np.asarray(geometry.joints)[weights > 0])
    if not len(used):
        return np.asarray(centre, np.float64), float(radius)
    chosen = matrices[used]
    centres = chosen[:, :3, :3] @ np.asarray(centre, np.float64) + chosen[:, :3, 3]
    radii = np.linalg.norm(chosen[:, :3, :3], ord=2, axis=(1, 2)) * radius
    middle = ((centres - radii[:, None]).min(axis=0) + (centres + radii[:, None]).max(axis=0)) / 2
    extent = float(np.max(np.linalg.norm(centres - middle, axis=1) + radii))
    # weights summing to s scale that convex combination by s about the origin
    sums = weights.sum(axis=1)
    low, high = float(sums.min()), float(sums.max())
    stretch = max(abs(high - 1.0), abs(low - 1.0)) * float(np.linalg.norm(middle))
    return middle, max(high, 0.0) * extent + stretch


def deformation_signature(mesh) -> bytes:
    """What a deformed mesh's shape depends on now (its joints' matrices, its morph
    weights), for the shadow maps' redraw test."""
    parts = [np.asarray(mesh.morph_weights, np.float32).tobytes()]
    skin = getattr(mesh, "_skin", None)
    if skin is not None:
        parts.append(skin.joint_matrices(mesh.geometry_world_matrix).astype(np.float32).tobytes())
    return b"".join(parts)
