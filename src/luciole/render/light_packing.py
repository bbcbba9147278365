"""Light records packed into float32 texels: one layout, used by NumPy and generated GLSL.

Every light, whatever its kind, is one record of ``LIGHT_TEXELS`` vec4s, laid out so that a
directional or point light needs only the first four (the spot axis and cone come last):

* records are sorted by kind (directional, point, spot) and the shader runs one loop per kind
  with run-time counts, each doing only that kind's work;
* a directional light's ``position`` is the unit vector *to* the light (``-direction``);
* ``range`` is the effective range (:attr:`~luciole.scene.lights.PointLight.effective_range`),
  :data:`INFINITE_RANGE` when the light is never cut (and for directional lights), read with
  the position because the range test comes first;
* the cone is ``clamp(dot(L, spot_axis) * cone_scale + cone_bias, 0, 1)``: the CPU turns the
  half-angles into ``scale = 1 / (cos_inner - cos_outer)`` and ``bias = -cos_outer * scale``
  (a hard cut-off uses a transition :data:`HARD_EDGE` wide in cosine);
* ``shadow_first`` is the index of the light's first shadow view (:mod:`luciole.gl.
  shadow_records`), -1 when it casts no shadow, and ``shadow_count`` how many views it has
  (1 for a spot light, 6 for a point light's cube, 1 to 4 directional cascades); the
  renderer fills them in when it plans the frame's shadow maps;
* the last texel has one spare component for future per-light data.

The records go to a std140 uniform block when they fit (fast on every driver), otherwise to
an RGBA32F data texture read with ``texelFetch`` (unbounded): the shader is compiled for both
and the renderer picks per frame, so the light count never causes a recompile. Per frame the
renderer may reorder the records within each kind (:mod:`luciole.render.clusters`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from luciole.scene.lights import (
    DirectionalLight,
    Light,
    PointLight,
    SpotLight,
    automatic_ranges,
    stacked,
    world_matrices,
)
from luciole.shaders.compose import GENERATED_CHUNKS

# (field, texel, swizzle): the single source of truth for the record layout.
LIGHT_LAYOUT: tuple[tuple[str, int, str], ...] = (
    ("position", 0, "xyz"),
    ("range", 0, "w"),
    ("ambient", 1, "xyz"),
    ("constant", 1, "w"),
    ("diffuse", 2, "xyz"),
    ("linear", 2, "w"),
    ("specular", 3, "xyz"),
    ("quadratic", 3, "w"),
    ("spot_axis", 4, "xyz"),
    ("cone_scale", 4, "w"),
    ("cone_bias", 5, "x"),
    ("shadow_first", 5, "y"),
    ("shadow_count", 5, "z"),
)


def layout_offsets(layout) -> tuple[int, dict[str, int], dict[str, int]]:
    """A ``(field, texel, swizzle)`` layout's texel count, and each field's first column
    and component count in a record row (shared by every record layout)."""
    texels = 1 + max(texel for _, texel, _ in layout)
    offsets = {name: texel * 4 + "xyzw".index(sw[0]) for name, texel, sw in layout}
    return texels, offsets, {name: len(sw) for name, _, sw in layout}


LIGHT_TEXELS, LIGHT_OFFSETS, _SIZES = layout_offsets(LIGHT_LAYOUT)
LIGHT_RECORD_BYTES = LIGHT_TEXELS * 16
LIGHTS_PER_ROW = 256  # data-texture layout: this many records per texture row
HARD_EDGE = 1e-6  # width, in cosine, of a hard cut-off's transition
#: The stored range of a light that is never cut: 2^63, beyond any scene distance, whose
#: square is still a finite float32 (the shader compares squared distances), so no IEEE
#: infinity is relied on in GLSL.
INFINITE_RANGE = 2.0**63


def field_slice(name: str) -> slice:
    """The columns of field ``name`` in a record row (``records[:, field_slice("range")]``)."""
    start = LIGHT_OFFSETS[name]
    return slice(start, start + _SIZES[name])


@dataclass
class PackedLights:
    """Light records ready for upload, ``records`` is (count, LIGHT_TEXELS * 4) float32."""

    records: np.ndarray
    directional_count: int
    point_count: int
    spot_count: int
    lights: list = field(default_factory=list)  # the light of each record, in record order

    @property
    def count(self) -> int:
        return len(self.records)

    def texture_rows(self) -> np.ndarray:
        """The records laid out for the data texture: (rows, LIGHTS_PER_ROW * TEXELS, 4)."""
        rows = max(1, -(-self.count // LIGHTS_PER_ROW))
        data = np.zeros((rows * LIGHTS_PER_ROW, LIGHT_TEXELS * 4), np.float32)
        data[: self.count] = self.records
        return data.reshape(rows, LIGHTS_PER_ROW * LIGHT_TEXELS, 4)


def cone_coefficients(inner_angle: float, outer_angle: float) -> tuple[float, float]:
    """``(scale, bias)`` with ``clamp(cos_theta * scale + bias, 0, 1)`` the spot factor."""
    cos_inner, cos_outer = np.cos(np.radians([inner_angle, outer_angle]))
    width = cos_inner - cos_outer
    if width < HARD_EDGE:  # hard cut-off: 1 from cos_outer on, 0 below cos_outer - HARD_EDGE
        return 1.0 / HARD_EDGE, 1.0 - cos_outer / HARD_EDGE
    return 1.0 / width, -cos_outer / width


def light_kind(light: Light) -> int:
    """0 directional, 1 point, 2 spot: the order of the records."""
    if isinstance(light, SpotLight):
        return 2
    if isinstance(light, PointLight):
        return 1
    if isinstance(light, DirectionalLight):
        return 0
    raise TypeError(f"unsupported light type {type(light).__name__}")


def pack_lights(lights: list[Light]) -> PackedLights:
    """Pack ``lights`` (world-space values taken now) into records sorted by kind."""
    lights = sorted(lights, key=light_kind)  # stable: scene order within a kind
    kinds = [light_kind(light) for light in lights]
    counts = [kinds.count(kind) for kind in (0, 1, 2)]
    records = np.zeros((len(lights), LIGHT_TEXELS * 4), np.float64)
    if not lights:
        return PackedLights(records.astype(np.float32), *counts, lights)
    records[:, LIGHT_OFFSETS["shadow_first"]] = -1.0
    # Whole columns at once (this runs every frame for every light): world matrices batched
    # per parent, stored values without the getters' copies.
    first_point, first_spot = counts[0], counts[0] + counts[1]
    worlds = world_matrices(lights)
    for name in ("ambient", "diffuse", "specular"):
        records[:, field_slice(name)] = stacked(lights, name)
    aimed = [k for k, kind in enumerate(kinds) if kind != 1]  # directional and spot lights
    if aimed:
        axes = np.einsum(
            "nij,nj->ni", worlds[aimed, :3, :3], stacked([lights[k] for k in aimed], "direction")
        )
        lengths = np.linalg.norm(axes, axis=1, keepdims=True)
        for k in np.flatnonzero(lengths[:, 0] < 1e-12):
            lights[aimed[k]].world_direction  # noqa: B018 - raises the ValidationError
        axes /= lengths  # the world direction of travel
        towards = np.zeros((len(lights), 3))
        towards[aimed] = -axes
        records[:first_point, field_slice("position")] = towards[:first_point]
        records[first_spot:, field_slice("spot_axis")] = towards[first_spot:]
    records[:first_point, field_slice("range")] = INFINITE_RANGE
    lamps = lights[first_point:]
    if lamps:
        rows = records[first_point:]
        rows[:, field_slice("position")] = worlds[first_point:, :3, 3]
        for name in ("constant", "linear", "quadratic"):
            rows[:, LIGHT_OFFSETS[name]] = stacked(lamps, name)
        given = np.array([np.nan if light.range is None else light.range for light in lamps])
        colours = np.hstack([rows[:, field_slice(n)] for n in ("ambient", "diffuse", "specular")])
        automatic = automatic_ranges(
            colours.max(axis=1),
            *(rows[:, LIGHT_OFFSETS[n]] for n in ("constant", "linear", "quadratic")),
            count=int(np.isnan(given).sum()),  # their cuts share half an 8-bit step
        )
        ranges = np.where(np.isnan(given), automatic, given)
        rows[:, LIGHT_OFFSETS["range"]] = np.minimum(ranges, INFINITE_RANGE)
    for row, light in enumerate(lights[first_spot:], start=first_spot):
        scale, bias = cone_coefficients(light.inner_angle, light.outer_angle)
        records[row, LIGHT_OFFSETS["cone_scale"]] = scale
        records[row, LIGHT_OFFSETS["cone_bias"]] = bias
    return PackedLights(records.astype(np.float32), *counts, lights)


def light_record_glsl() -> str:
    """GLSL ``struct Light``, the two storages, ``fetch_light(index)``,
    ``light_position_range(index)`` (the one texel the range test needs) and
    ``fetch_light_rest(index, position_range)`` (the others, after that test), from the layout.

    ``LIGHTS_IN_TEXTURE`` selects the data texture; otherwise a uniform block holding
    ``LIGHT_BLOCK_CAPACITY`` records (both defined by the renderer).
    """
    types = {1: "float", 3: "vec3"}
    members = "\n".join(f"    {types[len(sw)]} {name};" for name, _, sw in LIGHT_LAYOUT)
    reach = LIGHT_OFFSETS["position"] // 4
    if (LIGHT_OFFSETS["range"] // 4, LIGHT_OFFSETS["range"] % 4) != (reach, 3):
        raise ValueError("LIGHT_LAYOUT: the range must be the w of the position's texel")
    fetches = "\n".join(
        f"    vec4 t{k} = " + ("position_range;" if k == reach else f"light_texel(index, {k});")
        for k in range(LIGHT_TEXELS)
    )
    assigns = "\n".join(f"    light.{name} = t{texel}.{sw};" for name, texel, sw in LIGHT_LAYOUT)
    return f"""// Generated by luciole.render.light_packing.light_record_glsl from LIGHT_LAYOUT.
struct Light {{
{members}
}};

const int LIGHT_TEXELS = {LIGHT_TEXELS};
uniform int u_directional_count;
uniform int u_point_count;
uniform int u_spot_count;

#ifdef LIGHTS_IN_TEXTURE
const int LIGHTS_PER_ROW = {LIGHTS_PER_ROW};
uniform sampler2D u_lights;  // RGBA32F, LIGHT_TEXELS texels per light, LIGHTS_PER_ROW a row

vec4 light_texel(int index, int texel) {{
    ivec2 at = ivec2((index % LIGHTS_PER_ROW) * LIGHT_TEXELS + texel, index / LIGHTS_PER_ROW);
    return texelFetch(u_lights, at, 0);
}}
#else
layout(std140) uniform LightBlock {{
    vec4 u_light_records[LIGHT_TEXELS * LIGHT_BLOCK_CAPACITY];
}};

vec4 light_texel(int index, int texel) {{
    return u_light_records[index * LIGHT_TEXELS + texel];
}}
#endif

// xyz: the position of a point or spot light, w: its range; all the range test reads.
vec4 light_position_range(int index) {{
    return light_texel(index, {reach});
}}

// The record whose position texel was already read (each texel fetch costs on a CPU driver).
Light fetch_light_rest(int index, vec4 position_range) {{
{fetches}
    Light light;
{assigns}
    return light;
}}

Light fetch_light(int index) {{
    return fetch_light_rest(index, light_position_range(index));
}}
"""


GENERATED_CHUNKS["light_record"] = light_record_glsl
