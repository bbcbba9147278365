"""GPU copies of geometries, uploaded lazily and again only when their version changes."""

from __future__ import annotations

import weakref
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

import moderngl
import numpy as np

from luciole.geometry.geometry import Geometry
from luciole.gl.owned_entries import OwnedEntries
from luciole.render.batching import INSTANCE_ATTRIBUTES, INSTANCE_FORMAT

#: the per-vertex ``(T, w)`` attribute of normal-mapped programs (Geometry.tangents)
TANGENT_ATTRIBUTE = "a_tangent"
#: the per-vertex RGBA of programs drawing vertex colours (Geometry.colors)
COLOR_ATTRIBUTE = "a_color"
#: the second texture coordinates of programs reading them (Geometry.uvs1)
UV1_ATTRIBUTE = "a_uv1"
#: the skin joints and weights of skinned programs (Geometry.joints, Geometry.weights)
JOINTS_ATTRIBUTE, WEIGHTS_ATTRIBUTE = "a_joints", "a_weights"


class VertexData(Protocol):
    """What a cache uploads for a geometry: interleaved vertices and triangle indices."""

    indices: np.ndarray

    def interleaved(self) -> np.ndarray: ...


@dataclass
class GpuGeometry:
    """One geometry's buffers as uploaded, and a vertex array per program (by GL name)."""

    version: int
    vbo: moderngl.Buffer
    ibo: moderngl.Buffer
    index_count: int
    owner: weakref.ref
    vaos: dict[tuple[int, int], moderngl.VertexArray] = field(default_factory=dict)
    tangents: moderngl.Buffer | None = None  # uploaded when a normal-mapped program needs it
    colors: moderngl.Buffer | None = None  # uploaded when a vertex-colour program needs it
    skin: moderngl.Buffer | None = None  # joints (as floats) and weights, 8 floats a vertex
    uvs1: moderngl.Buffer | None = None  # the second texture coordinates

    def forget_programs(self) -> None:
        for vao in self.vaos.values():
            vao.release()
        self.vaos.clear()

    def release(self) -> None:
        self.forget_programs()
        self.vbo.release()
        self.ibo.release()
        for extra in (self.tangents, self.colors, self.skin, self.uvs1):
            if extra is not None:
                extra.release()


class GeometryCache(OwnedEntries):
    """Vertex/index buffers and vertex arrays of every geometry drawn with this context.

    A geometry is uploaded on first use, again when its ``version`` changes, and freed by
    :meth:`collect_garbage` once it no longer exists (entries hold only a weak reference).

    Parameters
    ----------
    ctx : moderngl.Context
    layout, attributes : str and tuple of str
        The moderngl buffer format of one interleaved vertex and the attribute names it
        feeds, by default ``"3f 3f 2f"`` for ``a_position``, ``a_normal``, ``a_uv``.
    prepare : callable ``Geometry -> VertexData``, optional
        What to upload for a geometry (default: the geometry itself); the outline pass
        uploads a welded copy with smoothed normals.
    skip_errors : bool, default True
        Let programs that do not read every attribute use the vertex arrays.
    """

    def __init__(
        self,
        ctx: moderngl.Context,
        *,
        layout: str = "3f 3f 2f",
        attributes: tuple[str, ...] = ("a_position", "a_normal", "a_uv"),
        prepare: Callable[[Geometry], VertexData] | None = None,
        skip_errors: bool = True,
    ):
        self.ctx = ctx
        self._layout = layout
        self._attributes = attributes
        self._prepare = prepare
        self._skip_errors = skip_errors
        self._entries: dict[int, GpuGeometry] = {}
        self.uploads = 0  # how many times geometry data was sent to the GPU (for tests/stats)

    def vertex_array(
        self,
        geometry: Geometry,
        program: moderngl.Program,
        instances: tuple[moderngl.Buffer, int] | None = None,
    ) -> moderngl.VertexArray:
        """The vertex array of ``geometry`` for ``program`` (uploading the geometry if needed).

        ``instances`` is ``(buffer, token)`` of per-instance records
        (:data:`luciole.render.batching.INSTANCE_FORMAT`), or ``(binding, token)`` of an
        InstancedMesh's streams (:class:`luciole.gl.instances.StreamBinding`, bound from
        instance 0), from :class:`luciole.gl.instances.InstanceBuffers`; the array is
        cached under the token.
        """
        entry = self._entries.get(geometry.id)
        if entry is None or entry.version != geometry.version:
            if entry is not None:
                entry.release()
            entry = self._entries[geometry.id] = self._upload(geometry)
        key = (program.glo, 0 if instances is None else instances[1])
        vao = entry.vaos.get(key)
        if vao is None:
            content = [(entry.vbo, self._layout, *self._attributes)]
            if TANGENT_ATTRIBUTE in program:
                # Only normal-mapped programs read tangents: a buffer of their own, so every
                # other draw keeps its 32-byte vertices.
                if entry.tangents is None:
                    tangents = np.ascontiguousarray(geometry.tangents, np.float32)
                    entry.tangents = self.ctx.buffer(tangents.tobytes())
                    self.uploads += 1
                content.append((entry.tangents, "4f", TANGENT_ATTRIBUTE))
            if COLOR_ATTRIBUTE in program and geometry.colors is not None:
                # Likewise the colours: only programs compiled for them read a_color.
                if entry.colors is None:
                    colors = np.ascontiguousarray(geometry.colors, np.float32)
                    entry.colors = self.ctx.buffer(colors.tobytes())
                    self.uploads += 1
                content.append((entry.colors, "4f", COLOR_ATTRIBUTE))
            if UV1_ATTRIBUTE in program and geometry.uvs1 is not None:
                if entry.uvs1 is None:
                    uvs1 = np.ascontiguousarray(geometry.uvs1, np.float32)
                    entry.uvs1 = self.ctx.buffer(uvs1.tobytes())
                    self.uploads += 1
                content.append((entry.uvs1, "2f", UV1_ATTRIBUTE))
            if JOINTS_ATTRIBUTE in program and geometry.joints is not None:
                if entry.skin is None:
                    skin = np.hstack([geometry.joints, geometry.weights]).astype(np.float32)
                    entry.skin = self.ctx.buffer(skin.tobytes())
                    self.uploads += 1
                content.append((entry.skin, "4f 4f", JOINTS_ATTRIBUTE, WEIGHTS_ATTRIBUTE))
            streams = instances is not None and not isinstance(instances[0], moderngl.Buffer)
            if instances is not None and not streams:
                content.append((instances[0], INSTANCE_FORMAT, *INSTANCE_ATTRIBUTES))
            vao = entry.vaos[key] = self.ctx.vertex_array(
                program,
                content,
                index_buffer=entry.ibo,
                index_element_size=4,
                skip_errors=self._skip_errors,
            )
        if instances is not None and not isinstance(instances[0], moderngl.Buffer):
            instances[0].attach(vao, program)  # an InstancedMesh's streams, from instance 0
        return vao

    def forget_instances(self, token: int) -> None:
        """Drop the vertex arrays reading the instance buffer of ``token`` (being freed)."""
        for entry in self._entries.values():
            for key in [k for k in entry.vaos if k[1] == token]:
                entry.vaos.pop(key).release()

    def _upload(self, geometry: Geometry) -> GpuGeometry:
        self.uploads += 1
        data = geometry if self._prepare is None else self._prepare(geometry)
        vbo = self.ctx.buffer(data.interleaved().tobytes())
        ibo = self.ctx.buffer(np.ascontiguousarray(data.indices, np.uint32).tobytes())
        return GpuGeometry(geometry.version, vbo, ibo, data.indices.size, weakref.ref(geometry))

    def forget_all_programs(self) -> None:
        """Drop every vertex array (after programs were rebuilt: their ids may be reused)."""
        for entry in self._entries.values():
            entry.forget_programs()
