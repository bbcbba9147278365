"""Light records packed into float32 texels: one layout, used by NumPy and generated GLSL.

Each light takes ``LIGHT_TEXELS`` RGBA32F texels of a 2D data texture, ``LIGHTS_PER_ROW``
lights per row. Records are sorted by kind (directional, point, spot) so the shader runs one
loop per kind with run-time counts. The CPU does the trigonometry: cone half-angles become
cosines here, directions are normalized and in world space.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from luciole.lights import DirectionalLight, Light, PointLight, SpotLight
from luciole.shaders.compose import GENERATED_CHUNKS

# (field, texel, swizzle) — the single source of truth for the record layout.
LIGHT_LAYOUT: tuple[tuple[str, int, str], ...] = (
    ("position", 0, "xyz"),
    ("cos_inner", 0, "w"),
    ("direction", 1, "xyz"),
    ("cos_outer", 1, "w"),
    ("ambient", 2, "xyz"),
    ("constant", 2, "w"),
    ("diffuse", 3, "xyz"),
    ("linear", 3, "w"),
    ("specular", 4, "xyz"),
    ("quadratic", 4, "w"),
)
LIGHT_TEXELS = 1 + max(texel for _, texel, _ in LIGHT_LAYOUT)
LIGHTS_PER_ROW = 256
_OFFSETS = {name: texel * 4 + "xyzw".index(sw[0]) for name, texel, sw in LIGHT_LAYOUT}
_SIZES = {name: len(sw) for name, _, sw in LIGHT_LAYOUT}


@dataclass
class PackedLights:
    """Light records ready for upload: ``data`` is (rows, LIGHTS_PER_ROW*LIGHT_TEXELS, 4)."""

    data: np.ndarray
    directional_count: int
    point_count: int
    spot_count: int

    @property
    def count(self) -> int:
        return self.directional_count + self.point_count + self.spot_count


def light_kind(light: Light) -> int:
    """0 directional, 1 point, 2 spot (the order of the records)."""
    if isinstance(light, SpotLight):
        return 2
    if isinstance(light, PointLight):
        return 1
    if isinstance(light, DirectionalLight):
        return 0
    raise TypeError(f"unsupported light type {type(light).__name__}")


def pack_lights(lights: list[Light]) -> PackedLights:
    """Pack ``lights`` (world-space values taken now) into texel rows."""
    ordered = sorted(lights, key=light_kind)  # stable: keeps scene order within a kind
    counts = [0, 0, 0]
    records = np.zeros((len(ordered), LIGHT_TEXELS * 4), np.float32)
    for row, light in zip(records, ordered, strict=True):
        kind = light_kind(light)
        counts[kind] += 1
        world = light.world_matrix
        _put(row, "ambient", light.ambient)
        _put(row, "diffuse", light.diffuse)
        _put(row, "specular", light.specular)
        if kind == 0:
            _put(row, "direction", light.world_direction)
            continue
        _put(row, "position", world[:3, 3])
        _put(row, "constant", light.constant)
        _put(row, "linear", light.linear)
        _put(row, "quadratic", light.quadratic)
        if kind == 2:
            _put(row, "direction", light.world_direction)
            _put(row, "cos_inner", np.cos(np.radians(light.inner_angle)))
            _put(row, "cos_outer", np.cos(np.radians(light.outer_angle)))
    rows = max(1, -(-len(ordered) // LIGHTS_PER_ROW))
    data = np.zeros((rows * LIGHTS_PER_ROW, LIGHT_TEXELS * 4), np.float32)
    data[: len(ordered)] = records
    data = data.reshape(rows, LIGHTS_PER_ROW * LIGHT_TEXELS, 4)
    return PackedLights(data, *counts)


def _put(row: np.ndarray, name: str, value) -> None:
    start = _OFFSETS[name]
    row[start : start + _SIZES[name]] = value


def light_record_glsl() -> str:
    """GLSL ``struct Light`` and ``fetch_light(index)`` generated from :data:`LIGHT_LAYOUT`."""
    types = {1: "float", 3: "vec3", 4: "vec4"}
    members = "\n".join(f"    {types[len(sw)]} {name};" for name, _, sw in LIGHT_LAYOUT)
    fetches = "\n".join(
        f"    vec4 t{k} = texelFetch(u_lights, base + ivec2({k}, 0), 0);"
        for k in range(LIGHT_TEXELS)
    )
    assigns = "\n".join(f"    light.{name} = t{texel}.{sw};" for name, texel, sw in LIGHT_LAYOUT)
    return f"""// Generated from luciole.render.light_packing.LIGHT_LAYOUT: edit that, not this.
struct Light {{
{members}
}};

uniform sampler2D u_lights;  // RGBA32F, {LIGHT_TEXELS} texels per light, {LIGHTS_PER_ROW} per row

const int LIGHT_TEXELS = {LIGHT_TEXELS};
const int LIGHTS_PER_ROW = {LIGHTS_PER_ROW};

Light fetch_light(int index) {{
    ivec2 base = ivec2((index % LIGHTS_PER_ROW) * LIGHT_TEXELS, index / LIGHTS_PER_ROW);
{fetches}
    Light light;
{assigns}
    return light;
}}
"""


GENERATED_CHUNKS["light_record"] = light_record_glsl
