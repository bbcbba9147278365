"""The GPU side of the light records: a uniform block, or a data texture past its capacity.

Every lit program is compiled in two variants, one per storage, at the same time, so a
scene that grows past the block's capacity switches variant without compiling anything.
"""

from __future__ import annotations

import moderngl

from luciole.gl.light_packing import LIGHT_RECORD_BYTES, PackedLights
from luciole.gl.uniforms import set_uniform

LIGHT_BLOCK_BINDING = 0  # uniform-block binding point of the light records
LIGHT_TEXTURE_UNIT = 0  # texture unit of the light records; materials use units >= 1
_COUNT_UNIFORMS = ("u_directional_count", "u_point_count", "u_spot_count")
_BLOCK_CAP_BYTES = 65536  # do not assume more than the common limit, even where allowed


class LightStore:
    """Uploads packed lights where the shaders read them; re-uploads only on change."""

    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        limit = int(ctx.info.get("GL_MAX_UNIFORM_BLOCK_SIZE", 16384))
        self.capacity = min(limit, _BLOCK_CAP_BYTES) // LIGHT_RECORD_BYTES
        self._block = ctx.buffer(reserve=self.capacity * LIGHT_RECORD_BYTES)
        self._texture: moderngl.Texture | None = None
        self._uploaded: tuple[bool, bytes] | None = None
        self.uploads = 0
        self.in_texture = False
        self._counts = (0, 0, 0)

    def defines(self, in_texture: bool) -> dict[str, object]:
        """The preprocessor definitions of the light storage variant."""
        if in_texture:
            return {"LIGHTS_IN_TEXTURE": 1}
        return {"LIGHT_BLOCK_CAPACITY": self.capacity}

    def upload(self, lights: PackedLights) -> None:
        """Send ``lights`` to the block, or to the texture if they do not fit."""
        self.in_texture = lights.count > self.capacity
        self._counts = (lights.directional_count, lights.point_count, lights.spot_count)
        data = lights.records.tobytes()
        if self._uploaded == (self.in_texture, data):
            return
        if self.in_texture:
            rows = lights.texture_rows()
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
        """Point ``program`` (of the current variant) at the records and set its counts."""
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

    def release(self) -> None:
        self._block.release()
        if self._texture is not None:
            self._texture.release()
