"""The GPU side of the light records: a uniform block, or a data texture past its capacity.

Every lit program is compiled in two variants with run-time light counts, one per storage,
at the same time, so a scene that grows past the block's capacity switches variant without
compiling anything. Up to :data:`COMPILED_COUNT_LIMIT` lights in the block, a third variant
has the frame's counts and shadow-casting records compiled in (:attr:`LightStore.
compiled_counts`), one per set of counts seen: on llvmpipe, which runs one masked pass of
every loop (an empty one too) and gathers records read at a loop index, unrolled loops with
constant offsets make the unshadowed frame 1.2-1.35x faster.

Each frame the store also plans the lights for the camera (:func:`~luciole.render.clusters.
plan_lights`): records are reordered so that each kind's global lights come first and lights
that reach nothing visible are left out, and when the per-cluster lists pay off they are
uploaded (:mod:`~luciole.gl.cluster_textures`) and ``u_clustered`` is set. ``clustering =
False`` loops every fragment over every light, in scene order, as before clusters.
"""

from __future__ import annotations

import time

import moderngl
import numpy as np

from luciole.gl.cluster_textures import ClusterTextures, cluster_records
from luciole.gl.uniforms import set_uniform
from luciole.render.clusters import ClusterSettings, LightPlan, plan_lights
from luciole.render.layouts import TEXTURE_UNITS
from luciole.render.light_packing import (
    LIGHT_RECORD_BYTES,
    LIGHTS_PER_ROW,
    PackedLights,
    field_slice,
)

LIGHT_BLOCK_BINDING = 0  # uniform-block binding point of the light records
LIGHT_TEXTURE_UNIT = TEXTURE_UNITS["lights"]  # materials use units >= 1
_COUNT_UNIFORMS = (
    "u_directional_count",
    "u_point_count",
    "u_spot_count",
    "u_global_point_count",
    "u_global_spot_count",
)
_BLOCK_CAP_BYTES = 65536  # do not assume more than the common limit, even where allowed
#: Up to this many lights in the uniform block, the programs have the light counts compiled
#: in (``LIGHT_COUNTS``): unrolled loops, records at constant offsets, no loop for an absent
#: kind, no shadow lookup for a light casting none (``bench_unshadowed.py``).
COMPILED_COUNT_LIMIT = 16
_SHADOW_FIRST = field_slice("shadow_first").start


class LightStore:
    """Uploads packed lights where the shaders read them; re-uploads only on change.

    Attributes
    ----------
    clustering : bool, default True
        Plan the lights per frame and use cluster lists when they are shorter than looping
        over every light. False: every fragment loops over every light (for comparisons).
    cluster_settings : ClusterSettings
        Tile size, depth slices and the decision threshold.
    stats : dict
        Of the last upload: ``clustered`` (bool), ``cluster_grid`` ((tiles across, tiles up,
        slices) or None), ``global_lights``, ``clustered_lights``, ``culled_lights`` (point
        and spot lights looped by every fragment, listed in clusters, left out),
        ``cluster_lights_max`` and ``cluster_lights_mean`` (list lengths over clusters),
        ``cluster_indices`` (list entries), ``cluster_estimate`` (the expected list length
        per pixel the decision used, or None) and ``cluster_ms`` (CPU time of this upload:
        planning, lists, copies and texture writes).
    """

    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        limit = int(ctx.info.get("GL_MAX_UNIFORM_BLOCK_SIZE", 16384))
        self.capacity = min(limit, _BLOCK_CAP_BYTES) // LIGHT_RECORD_BYTES
        self._block = ctx.buffer(reserve=self.capacity * LIGHT_RECORD_BYTES)
        self._texture: moderngl.Texture | None = None
        self._uploaded: tuple[bool, bytes] | None = None
        self.uploads = 0
        self.in_texture = False
        self._counts = (0, 0, 0, 0, 0)
        self._casting = 0  # bit i: record i casts a shadow (compiled_counts)
        self._records = np.zeros((0, 1), np.float32)  # the last upload's, in block order
        self.clustering = True
        self.cluster_settings = ClusterSettings()
        self.clusters = ClusterTextures(ctx)
        self.stats: dict = {}

    @property
    def compiled_counts(self) -> tuple[int, int, int, int] | None:
        """What the programs of this frame have compiled in: the (directional, point, spot)
        counts and the set of shadow-casting records (bit ``i``: record ``i``), or None
        (run-time counts: records in the texture, or more than :data:`COMPILED_COUNT_LIMIT`
        lights)."""
        if self.in_texture or sum(self._counts[:3]) > COMPILED_COUNT_LIMIT:
            return None
        return (*self._counts[:3], self._casting)

    def compiled_records(self) -> np.ndarray | None:
        """The frame's records in the order the block holds them, when their counts are
        compiled in (:attr:`compiled_counts`), else None."""
        return None if self.compiled_counts is None else self._records

    def defines(self, in_texture: bool, compiled: tuple | None = None) -> dict[str, object]:
        """The preprocessor definitions of the light storage variant (``compiled``: what
        :attr:`compiled_counts` gives, block storage only)."""
        if in_texture:
            return {"LIGHTS_IN_TEXTURE": 1}
        defines: dict[str, object] = {"LIGHT_BLOCK_CAPACITY": self.capacity}
        if compiled is not None:
            directional, point, spot, casting = compiled
            defines |= {"LIGHT_COUNTS": 1, "LIGHT_DIRECTIONAL_COUNT": directional,
                        "LIGHT_POINT_COUNT": point, "LIGHT_SPOT_COUNT": spot,
                        "SHADOWED_LIGHT_MASK": casting}  # fmt: skip
        return defines

    def upload(self, frame, viewport: tuple[int, int]) -> None:
        """Send the lights of ``frame`` (a FrameState) for a ``viewport`` (width, height) in
        pixels: the records to the block, or to the texture if they do not fit, and with
        cluster lists the records and the listed lights' copies to the texture."""
        start = time.perf_counter()
        lights: PackedLights = frame.lights
        cells = None
        if self.clustering:
            plan = plan_lights(
                lights, frame.view, frame.projection, viewport, self.cluster_settings, self.capacity
            )
            records = lights.records[plan.order]
            if plan.lists is not None:
                stored, cells = cluster_records(records, plan.lists)
                if self.clusters.fits(plan.lists) and self._texture_fits(len(stored)):
                    records = stored
                else:
                    plan.lists = None  # beyond this context's textures: loop over all
        else:
            plan = LightPlan(
                np.arange(lights.count), lights.point_count, lights.spot_count, 0, 0, 0
            )
            records = lights.records
        clustered = plan.lists is not None
        self.clusters.upload(plan.lists, cells, frame.view)
        # Without lists, every looped light is global: the shader's loops run over all.
        self._counts = (
            lights.directional_count,
            plan.point_count,
            plan.spot_count,
            plan.global_point_count if clustered else plan.point_count,
            plan.global_spot_count if clustered else plan.spot_count,
        )
        self._store_records(records, in_texture=clustered or lights.count > self.capacity)
        self._records = records
        casting = np.flatnonzero(records[:COMPILED_COUNT_LIMIT, _SHADOW_FIRST] >= 0.0)
        self._casting = int(sum(1 << int(k) for k in casting))
        self.stats = _stats(plan, (time.perf_counter() - start) * 1000.0)

    def _texture_fits(self, count: int) -> bool:
        return -(-count // LIGHTS_PER_ROW) <= self.clusters.max_size

    def _store_records(self, records: np.ndarray, in_texture: bool) -> None:
        count = len(records)
        self.in_texture = in_texture
        data = np.ascontiguousarray(records).tobytes()
        if self._uploaded == (self.in_texture, data):
            return
        if self.in_texture:
            rows = PackedLights(records, 0, count, 0).texture_rows()
            height, width, _ = rows.shape
            if self._texture is None or self._texture.size != (width, height):
                if self._texture is not None:
                    self._texture.release()
                self._texture = self.ctx.texture((width, height), 4, dtype="f4")
                self._texture.filter = (moderngl.NEAREST, moderngl.NEAREST)
            self._texture.write(rows.tobytes())
        elif data:
            self._block.write(data)
        self._uploaded = (self.in_texture, data)
        self.uploads += 1

    def bind(self, program: moderngl.Program) -> None:
        """Point ``program`` (of the current variant) at the records, set its counts and
        the cluster lookup's uniforms and textures."""
        for name, count in zip(_COUNT_UNIFORMS, self._counts, strict=True):
            set_uniform(program, name, count)
        if self.in_texture:
            self._texture.use(LIGHT_TEXTURE_UNIT)
            program["u_lights"].value = LIGHT_TEXTURE_UNIT
        else:
            block = program.get("LightBlock", None)
            if block is not None:
                block.binding = LIGHT_BLOCK_BINDING
            self._block.bind_to_uniform_block(LIGHT_BLOCK_BINDING)
        self.clusters.bind(program)

    def release(self) -> None:
        self._block.release()
        if self._texture is not None:
            self._texture.release()
        self.clusters.release()


def _stats(plan: LightPlan, milliseconds: float) -> dict:
    lists = plan.lists
    counts = lists.counts() if lists is not None else None
    return {
        "clustered": lists is not None,
        "cluster_grid": None if lists is None else (*lists.tiles, lists.slices),
        "global_lights": plan.global_point_count + plan.global_spot_count,
        "clustered_lights": plan.point_count
        + plan.spot_count
        - plan.global_point_count
        - plan.global_spot_count,
        "culled_lights": plan.culled_count,
        "cluster_lights_max": 0 if counts is None else int(counts.max()),
        "cluster_lights_mean": 0.0 if counts is None else float(counts.mean()),
        "cluster_indices": 0 if lists is None else len(lists.indices),  # = copied records
        "cluster_estimate": plan.estimate,
        "cluster_ms": milliseconds,
    }
