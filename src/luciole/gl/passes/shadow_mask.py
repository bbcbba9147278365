"""The screen-space shadow mask: the shadow factors of up to sixteen still lights, kept per
pixel while nothing they depend on changes (Unity's screen-space shadows, cached).

On a CPU driver the shadow lookups cost more than the rest of the frame (each filter tap is a
software comparison). When a frame's camera, receivers (the opaque batches) and some
shadowed lights are what they were the frame before, the factors of those lights are drawn
once into float RGBA targets of the frame's size and samples, one channel per light (four
lights a target; the second to fourth only where the driver has more than the 16 texture
units every driver has, as Mesa and desktop GPUs do), by
the lit programs compiled with ``SHADOW_MASK_WRITE`` (they output the factors they look up
instead of a colour: ``shadow_sampling.glsl``); while that stays so, the lit programs
compiled with ``SHADOW_MASK_READ`` read the factors and look up only the other lights.
Without MSAA the fragment reads its pixel, which holds the factors of the same fragment
(float32: the frame is the one drawn with the lookups, bit for bit); with MSAA each sample
holds the factors of the fragment that covers it, shaded at the pixel centre as that
fragment is, and a second target who wrote it (the triangle's number in the frame,
:func:`triangle_numbers`): a fragment reads the first sample it wrote, so at an edge too
its factors are its own lookups' (a fragment that wrote no sample is hidden at all of
them). No fragment falls back to a lookup: on llvmpipe a lookup in a branch, or in a loop of
0 or 1 passes, costs as much as an unconditional one (and every sample's number is read
without a loop, which costs its bookkeeping for every fragment). Transparent batches always
look up.

A light is *still* when its record and its maps (their signatures and view records) are
those of the frame before; a light that moves or whose casters move is looked up. The mask is
drawn on the second still frame, so a scene that never keeps still never pays for it. Only
the compiled-count light block has mask variants (at most
:data:`~luciole.gl.light_store.COMPILED_COUNT_LIMIT` lights); skinned or morphed receivers
and any change of the scene's structure (:data:`luciole.changes.CHANGES`) end it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import moderngl
import numpy as np

from luciole.changes import CHANGES
from luciole.render.layouts import TEXTURE_UNITS
from luciole.render.light_packing import field_slice

SHADOW_MASK_UNIT = TEXTURE_UNITS["shadow_mask"]
SHADOW_MASK_ID_UNIT = TEXTURE_UNITS["shadow_mask_id"]
#: Units of the mask's second to fourth targets: past the 16 every driver has, so used only
#: where the driver has them (:meth:`ShadowMask.plan`).
EXTRA_TARGET_UNITS = (16, 17, 18)
MAX_TARGETS = 1 + len(EXTRA_TARGET_UNITS)
CHANNELS_PER_TARGET = 4
MASK_CHANNELS = MAX_TARGETS * CHANNELS_PER_TARGET
_RECORDS = 16  # the records of the compiled block (light_store.COMPILED_COUNT_LIMIT)


@dataclass(frozen=True)
class MaskPlan:
    """This frame's use of the mask: a channel per light record (-1: looked up) and whether
    the mask is drawn first (``build``)."""

    channels: tuple[int, ...]
    build: bool
    samples: int = 0  # the frame's MSAA samples (0: none)
    targets: int = 1  # float RGBA targets, four lights each
    #: with MSAA, per opaque batch (by id): its first triangle number and triangles
    numbers: dict = field(default_factory=dict, compare=False)

    def variant(self, mode: str) -> tuple:
        """The element of the lit programs' shadow variant (``"write"`` or ``"read"``)."""
        return ("mask", mode, self.channels, self.samples, self.targets)


def mask_defines(element: tuple) -> dict:
    """The preprocessor definitions of a shadow variant's mask element."""
    _, mode, channels, samples, targets = element
    records = [channels.index(c) if c in channels else -1 for c in range(MASK_CHANNELS)]
    return {
        "SHADOW_MASK_TARGETS": targets,
        "SHADOW_MASK_WRITE" if mode == "write" else "SHADOW_MASK_READ": 1,
        "SHADOW_MASK_RECORDS": ", ".join(str(r) for r in records),
        "SHADOW_MASK_SAMPLES": samples,
        "SHADOW_MASK_SAMPLER": "sampler2DMS" if samples else "sampler2D",
        "SHADOW_MASK_PRIMITIVE": "gl_PrimitiveID",
    }


class ShadowMask:
    """The mask texture of one renderer and what it holds (see the module docstring).

    Attributes
    ----------
    stats : dict
        Of the last frame: ``shadow_mask_lights`` (lights read from the mask) and
        ``shadow_mask_drawn`` (whether the mask was drawn this frame).
    """

    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self.enabled = True
        self._textures: list[moderngl.Texture] = []  # four lights' factors each
        self._layout: tuple | None = None  # their (size, samples, targets)
        self._depth: moderngl.Renderbuffer | None = None
        self._identity: moderngl.Texture | None = None  # MSAA: who wrote each sample
        self._framebuffer: moderngl.Framebuffer | None = None
        self._identity_framebuffer: moderngl.Framebuffer | None = None  # to clear it
        self._previous_lights: dict[int, bytes] = {}  # record -> its key, last frame
        self._previous_key: bytes | None = None  # the last frame's mask key
        self._built_key: bytes | None = None  # what the texture holds
        self.stats = {"shadow_mask_lights": 0, "shadow_mask_drawn": False}

    def plan(self, frame, opaque, lights, shadows, size, samples: int = 0) -> MaskPlan | None:
        """Whether this frame reads (and first draws) the mask, for the ``opaque`` batches."""
        self.stats = {"shadow_mask_lights": 0, "shadow_mask_drawn": False}
        records = lights.compiled_records()
        if not self.enabled or records is None or not shadows.active:
            self._previous_lights, self._previous_key = {}, None
            return None
        keys = {}
        for index in range(min(len(records), _RECORDS)):
            first = int(records[index, field_slice("shadow_first")][0])
            if first >= 0:
                count = int(records[index, field_slice("shadow_count")][0])
                keys[index] = records[index].tobytes() + shadows.view_content(first, count)
        still = [i for i, key in keys.items() if self._previous_lights.get(i) == key]
        self._previous_lights = keys
        receivers = _receivers_key(opaque)
        numbers = triangle_numbers(opaque) if samples else {}
        if receivers is None or not still or numbers is None:
            self._previous_key = None
            return None
        masked = still[: self._channels_here()]
        channels = [-1] * _RECORDS
        for channel, index in enumerate(masked):
            channels[index] = channel
        key = b"".join([
            np.asarray(frame.view_projection, np.float64).tobytes(),
            repr((tuple(size), samples, CHANGES.structure, lights.compiled_counts,
                  masked)).encode(),  # fmt: skip
            receivers,
            *(keys[i] for i in masked),
        ])  # fmt: skip
        previous, self._previous_key = self._previous_key, key
        if key == self._built_key:
            build = False
        elif key == previous:
            build = True
        else:
            return None
        self.stats = {"shadow_mask_lights": len(masked), "shadow_mask_drawn": build}
        targets = -(-len(masked) // CHANNELS_PER_TARGET)
        return MaskPlan(tuple(channels), build, samples, targets, numbers)

    def begin_drawing(self, size, samples: int = 0, targets: int = 1) -> None:
        """Bind and clear the mask (every factor 1: lit) before the mask pass draws: its
        ``targets``, with MSAA of the frame's samples and one more target, the number of the
        triangle that wrote each sample (cleared to 0: none)."""
        size = tuple(size)
        layout = (size, samples, targets)
        if self._layout != layout:
            self._release()
            self._layout = layout
            self._textures = [self.ctx.texture(size, 4, dtype="f4", samples=samples)
                              for _ in range(targets)]  # fmt: skip
            self._depth = self.ctx.depth_renderbuffer(size, samples=samples)
            attachments = list(self._textures)
            if samples:
                self._identity = self.ctx.texture(size, 1, dtype="f4", samples=samples)
                self._identity_framebuffer = self.ctx.framebuffer([self._identity])
                attachments.append(self._identity)
            else:
                for texture in self._textures:
                    texture.filter = (moderngl.NEAREST, moderngl.NEAREST)
            self._framebuffer = self.ctx.framebuffer(attachments, self._depth)
        self._framebuffer.use()
        self.ctx.viewport = (0, 0, *size)
        self._framebuffer.clear(1.0, 1.0, 1.0, 1.0, depth=1.0)
        if self._identity_framebuffer is not None:
            self._identity_framebuffer.clear(0.0, 0.0, 0.0, 0.0)
            self._framebuffer.use()

    def _channels_here(self) -> int:
        """The lights the mask can hold on this driver: four per target, and its extra
        targets only where it has their texture units and draw buffers."""
        info = self.ctx.info
        units = int(info.get("GL_MAX_TEXTURE_IMAGE_UNITS", 16))
        buffers = int(info.get("GL_MAX_DRAW_BUFFERS", 8))
        targets = MAX_TARGETS if units > max(EXTRA_TARGET_UNITS) and buffers > MAX_TARGETS else 1
        return targets * CHANNELS_PER_TARGET

    def end_drawing(self) -> None:
        """The mask now holds what the last :meth:`plan` keyed."""
        self._built_key = self._previous_key

    def bind(self, program: moderngl.Program) -> None:
        """Point a ``SHADOW_MASK_READ`` program at the mask."""
        if not self._textures or "u_shadow_mask" not in program:
            return
        units = (SHADOW_MASK_UNIT, *EXTRA_TARGET_UNITS)
        for target, (texture, unit) in enumerate(zip(self._textures, units, strict=False)):
            name = "u_shadow_mask" + (str(target) if target else "")
            if name in program:
                texture.use(unit)
                program[name].value = unit
        if self._identity is not None and "u_shadow_mask_id" in program:
            self._identity.use(SHADOW_MASK_ID_UNIT)
            program["u_shadow_mask_id"].value = SHADOW_MASK_ID_UNIT

    def invalidate(self) -> None:
        self._built_key = self._previous_key = None
        self._previous_lights = {}

    def _release(self) -> None:
        for item in (self._framebuffer, self._identity_framebuffer, *self._textures,
                     self._identity, self._depth):  # fmt: skip
            if item is not None:
                item.release()
        self._framebuffer = self._depth = None
        self._identity_framebuffer = self._identity = None
        self._textures, self._layout = [], None
        self._built_key = None

    def release(self) -> None:
        self._release()


#: Triangle numbers start here (the bits of the smallest normal float) and stay below the
#: bits of the float infinities (NaNs could be rewritten by a driver).
FIRST_TRIANGLE_NUMBER = 1 << 23
LAST_TRIANGLE_NUMBER = 0x7F800000


def triangle_numbers(opaque) -> dict[int, tuple[int, int]] | None:
    """Per opaque batch (by id), its first triangle number and its geometry's triangles,
    numbering every instance's triangles of the frame in turn; None when they do not fit
    (the mask is then not used with MSAA)."""
    numbers, first = {}, FIRST_TRIANGLE_NUMBER
    for batch in opaque:
        triangles = int(batch.geometry.triangle_count)
        numbers[id(batch)] = (first, triangles)
        first += triangles * max(batch.count, 1)
    return numbers if first <= LAST_TRIANGLE_NUMBER else None


def _receivers_key(opaque) -> bytes | None:
    """What the opaque batches' pixels depend on: which batches, their geometry versions
    and instance records; None when a batch is skinned or morphed (its shape can change
    with nothing here changing)."""
    parts = []
    for batch in opaque:
        if batch.deformed is not None:
            return None
        geometry = batch.geometry
        parts.append(repr((batch.key, getattr(geometry, "id", 0),
                           getattr(geometry, "version", 0))).encode())  # fmt: skip
        parts.append(np.ascontiguousarray(batch.instances).tobytes())
    return b"".join(parts)
