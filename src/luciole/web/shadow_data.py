"""Shadows in the web page: what the exporter writes so that the page plans, fits, draws and
samples shadow maps as the desktop does (``runtime/shadow_fitting.js``, ``runtime/shadows.js``).

The page fits its maps itself, every frame, in JavaScript: the directional cascades follow
the camera the viewer orbits and the bounds of the meshes at the page's time, which no
precomputed table could hold (docs/architecture.md, "The web page"). What it needs from
Python is data:

* each shadow-casting light's :class:`~luciole.shadow.Shadow` settings (:func:`light_shadow`);
* the constants of the fit, the atlas and the view records, read from the desktop's own
  modules (:func:`shadow_constants`), so there is one source for each;
* each flat-faced geometry's face planes (:func:`~luciole.render.caster_shapes.caster_shape`,
  found once here rather than again in JavaScript), so that the page leaves out of its maps
  the flat casters the desktop leaves out (``runtime/caster_shapes.js``);
* the lit programs in their shadowed variant (the desktop's ``SHADOWS`` defines, for every
  kind with a casting light) and the depth programs of the shadow pass
  (:func:`shadowed_defines`, :data:`DEPTH_PROGRAMS`).
"""

from __future__ import annotations

import inspect
import math

import numpy as np

from luciole.render import shadow_resolution
from luciole.render.caster_shapes import ANGLE_TOLERANCE, MAX_EXAMINED, caster_shape
from luciole.render.light_packing import layout_offsets, light_kind
from luciole.render.shadow_atlas import allocate_atlas
from luciole.render.shadow_coverage import BILINEAR_REACH_TEXELS, EMPTY_RECT
from luciole.render.shadow_fitting import (
    CASCADE_BLEND,
    CASCADE_LAMBDA,
    CENTRE_GRID,
    CUBE_FACES,
    CUBE_SPOT_ANGLE,
    FACE_MARGIN_TEXELS,
    SIZE_STEPS,
)
from luciole.render.shadow_records import (
    SHADOW_LAYOUT,
    SHADOW_MAX_RADIUS_TEXELS,
    SHADOW_RECORD_BYTES,
    SHADOW_TEXELS,
)
from luciole.render.surface_variants import MORPH_TARGETS_DEFINE, SKINNING_DEFINE
from luciole.web.programs import unrolled_fragment, web_program, web_stage

#: The page's view records: a std140 uniform block of this many (16 KiB, what every WebGL2
#: offers; the desktop asks its driver, which changes nothing but the array's length).
SHADOW_VIEW_CAPACITY = 16384 // SHADOW_RECORD_BYTES
#: The largest atlas side the page asks for (the desktop's; capped by the browser's limit).
MAX_ATLAS_SIDE = 8192
#: Defines of the light kinds with a shadowed light (0 directional, 1 point, 2 spot).
SHADOWED_KIND_DEFINES = ("SHADOWED_DIRECTIONAL_LIGHTS", "SHADOWED_POINT_LIGHTS",
                         "SHADOWED_SPOT_LIGHTS")  # fmt: skip
#: name -> (vertex, fragment, defines): the shadow pass's programs (distance depth for spot
#: and point maps, the orthographic depth for directional ones).
DEPTH_PROGRAMS = {
    "shadow_depth": ("shadow_depth.vert", "shadow_depth.frag", {}),
    "shadow_depth_distance": ("shadow_depth.vert", "shadow_depth.frag", {"DISTANCE_DEPTH": 1}),
}
SHADOWED_SUFFIX = ";shadows"
#: The Shadow properties the page animates (the map size, the cascades and the taps change
#: what is compiled or allocated: their tracks are reported).
SHADOW_PROPERTIES = {"bias", "normal_bias", "softness", "light_size", "max_distance"}


def light_shadow(light) -> dict | None:
    """A casting light's shadow settings as the page reads them, or None (casts none).

    ``light_size`` is the record's value (:func:`~luciole.render.shadow_planning.
    light_size_value`): 0 for PCF, the diameter (spot, point) or tan of the angular diameter
    (directional) for PCSS.
    """
    if not light.cast_shadow:
        return None
    shadow = light.shadow
    light_size = 0.0
    if shadow.filter == "pcss":
        light_size = shadow.light_size
        if light_kind(light) == 0:
            light_size = math.tan(math.radians(shadow.light_size))
    return {
        "map_size": int(shadow.map_size),
        "bias": float(shadow.bias),
        "normal_bias": float(shadow.normal_bias),
        "softness": float(shadow.softness),
        "light_size": float(light_size),
        "filter": shadow.filter,
        "directional": light_kind(light) == 0,
        "cascades": None if shadow.cascades is None else int(shadow.cascades),
        "max_distance": None if shadow.max_distance is None else float(shadow.max_distance),
        "samples": int(shadow.samples),
    }


def shadowed_defines(lights) -> dict:
    """The lit programs' shadow defines for a scene whose casting ``lights`` are these (the
    desktop's ``LitSurfacePass.lit_program``). Every kind with a casting light samples its
    maps; a light of such a kind without a map this frame finds ``shadow_first < 0`` and
    stays lit, so one variant serves every frame of the page exactly."""
    casting = [light for light in lights if light.cast_shadow]
    if not casting:
        return {}
    defines = {"SHADOWS": 1, "SHADOW_VIEW_CAPACITY": SHADOW_VIEW_CAPACITY}
    if any(light.shadow.filter == "pcss" for light in casting):
        defines["SHADOW_PCSS"] = 1
    for kind in sorted({light_kind(light) for light in casting}):
        defines[SHADOWED_KIND_DEFINES[kind]] = 1
    return defines


def shadow_constants() -> dict:
    """The fit's, the atlas's and the records' constants, for ``runtime/shadow_fitting.js``,
    and those of the casters' rects (``runtime/shadow_coverage.js``) and of the casters left
    out (``runtime/caster_shapes.js``)."""
    return {
        "record_texels": SHADOW_TEXELS,
        "offsets": dict(layout_offsets(SHADOW_LAYOUT)[1]),
        "capacity": SHADOW_VIEW_CAPACITY,
        "max_atlas_side": MAX_ATLAS_SIDE,
        "min_map_size": _MIN_MAP_SIDE,
        "cascade_lambda": CASCADE_LAMBDA,
        "cascade_blend": CASCADE_BLEND,
        "cube_spot_angle": CUBE_SPOT_ANGLE,
        "face_margin_texels": FACE_MARGIN_TEXELS,
        "cube_faces": [[list(forward), list(up)] for forward, up in CUBE_FACES],
        "size_steps": SIZE_STEPS,
        "centre_grid": CENTRE_GRID,
        "bilinear_reach_texels": BILINEAR_REACH_TEXELS,
        "max_radius_texels": SHADOW_MAX_RADIUS_TEXELS,
        "empty_rect": list(EMPTY_RECT),
        "max_examined": MAX_EXAMINED,
        "angle_tolerance": ANGLE_TOLERANCE,
        **_screen_sizing(),
    }


def _screen_sizing() -> dict:
    """The constants of the desktop's screen-sized maps (:mod:`~luciole.render.
    shadow_resolution`), with ``luciole render``'s settings: every side a function of the
    frame alone (no hysteresis)."""
    return {
        "texels_per_pixel": shadow_resolution.TEXELS_PER_PIXEL,
        "min_view_side": shadow_resolution.MIN_VIEW_SIDE,
        "shrink_margin": shadow_resolution.SHRINK_MARGIN,
        "hysteresis": False,
    }


#: maps are never halved below this side (nor a cube face made smaller)
_MIN_MAP_SIDE = inspect.signature(allocate_atlas).parameters["min_size"].default


def add_shadows(exporter, unrolled_counts) -> dict | None:
    """Everything the page's shadow pass reads, added to ``exporter`` (a SceneExporter whose
    nodes, programs and loops are complete); ``data["shadows"]``, or None without a light
    that casts shadows (the page then has no shadow pass at all)."""
    defines = shadowed_defines(list(exporter.scene.lights()))
    if not defines:
        return None
    _add_shadowed_programs(exporter, defines, unrolled_counts)
    _add_depth_programs(exporter)
    _add_deformed_bounds(exporter)
    _add_caster_shapes(exporter)
    for record, system in exporter.dynamics:  # its spheres cast and take shadows as meshes
        if "dynamics" in record:
            for flag in ("cast_shadow", "receive_shadow"):
                record["dynamics"][flag] = bool(getattr(system.spheres, flag))
    return shadow_constants()


def _material_program_names(exporter) -> set[str]:
    names = {material["program"] for material in exporter.materials}
    names |= {n["mesh"]["program"] for n in exporter.nodes if "program" in n.get("mesh", {})}
    for material in exporter.materials:
        names |= set(material.get("variants", {}).values())
    return names


def _add_shadowed_programs(exporter, defines: dict, counts) -> None:
    """Each lit program's shadowed variant (``programs[name]["shadowed"]`` names it), with
    its loops written out for the exported counts where the plain one has them, and there
    the casting records compiled in (``SHADOWED_LIGHT_MASK``, as the desktop's compiled
    counts do) unless EmitterLights may move lights between records."""
    mask = None if exporter.emitter_lights else _casting_mask(exporter)
    for name in sorted(_material_program_names(exporter)):
        fragment, base = exporter.material_sources[name]
        merged = {**base, **defines}
        shadowed = name + SHADOWED_SUFFIX
        plain = exporter.programs[name]  # its vertex stage reads no shadow define
        program = {
            "vertex": plain["vertex"],
            "fragment": web_stage(fragment, tuple(merged.items())),
            "attributes": plain["attributes"],
        }
        if "unrolled" in exporter.programs[name] and counts is not None:
            extra = {} if mask is None else {"SHADOWED_LIGHT_MASK": mask}
            program["unrolled"] = unrolled_fragment(fragment, merged | extra, counts)
        exporter.programs[shadowed] = program
        exporter.material_sources[shadowed] = (fragment, merged)
        exporter.programs[name]["shadowed"] = shadowed


def _casting_mask(exporter) -> int | None:
    """Bit ``i``: the page's light record ``i`` (enabled, shown, sorted by kind) casts."""
    rows: list[tuple[int, bool]] = []
    shown: list[bool] = []
    for node in exporter.nodes:
        parent = node["parent"]
        shown.append(node["visible"] and (parent < 0 or shown[parent]))
        light = node.get("light")
        if light is not None and light["enabled"] and shown[-1]:
            rows.append((light["kind"], light.get("shadow") is not None))
    rows.sort(key=lambda row: row[0])  # stable, as the page's packLights
    mask = sum(1 << i for i, (_, casts) in enumerate(rows) if casts)
    return mask if mask < 1 << 31 else None  # a GLSL int (32 lights unroll at most)


def _add_depth_programs(exporter) -> None:
    """The shadow pass's programs: orthographic and distance depth, each also for the skinned
    and morphed casters of the scene (``+morph``, ``+skin``, the vertex stage's defines)."""
    wanted = {()}
    for node in exporter.nodes:
        mesh = node.get("mesh")
        if mesh is None:
            continue
        extra = (("+morph", MORPH_TARGETS_DEFINE),) if "morph" in mesh else ()
        extra += (("+skin", SKINNING_DEFINE),) if "skin" in mesh else ()
        wanted.add(extra)
    for name, (vertex, fragment, base) in DEPTH_PROGRAMS.items():
        for extra in sorted(wanted):
            suffix = "".join(part for part, _ in extra)
            defines = {**base, **dict(define for _, define in extra)}
            exporter.programs[name + suffix] = web_program(vertex, fragment, defines)


def _add_deformed_bounds(exporter) -> None:
    """Each geometry's box, and what the page needs to bound a deformed caster as the desktop does
    (:func:`~luciole.render.surface_variants.deformed_bounding_sphere`): each morphed
    geometry's largest position delta per target, each skin's weighted joints and the range
    of its vertices' weight sums."""
    for record, geometry in zip(exporter.geometries, exporter.geometry_objects, strict=True):
        if geometry is not None and len(geometry.indices):
            # its bounds: a rigid mesh's world box is its sphere's cut to this one moved
            record["box"] = np.asarray(geometry.bounds, np.float64).tolist()
        if geometry is not None and geometry.morph_target_count:
            deltas = np.asarray(geometry.morph_positions, np.float64)
            record["morph_reach"] = np.linalg.norm(deltas, axis=2).max(axis=1).tolist()
    for record, _ in exporter._skins:
        skin = record.get("skin")
        if skin is None:
            continue
        geometry = exporter.geometry_objects[record["geometry"]]
        weights = np.asarray(geometry.weights, np.float64)
        used = np.unique(np.asarray(geometry.joints)[weights > 0]).astype(int)
        sums = weights.sum(axis=1)
        skin["used"] = used.tolist()
        skin["weight_range"] = [float(sums.min()), float(sums.max())]


def _add_caster_shapes(exporter) -> None:
    """Each planar or closed convex geometry's face planes (object space, ``n . x <= d``
    inside) and whether it is planar: the desktop's :class:`~luciole.render.caster_shapes.
    CasterShape`, which the page moves by each mesh's matrix."""
    for record, geometry in zip(exporter.geometries, exporter.geometry_objects, strict=True):
        if geometry is None or not len(geometry.indices):
            continue
        shape = caster_shape(geometry)
        if shape is not None:
            record["caster_shape"] = {"planes": np.asarray(shape.planes, np.float64).tolist(),
                                      "planar": bool(shape.planar)}  # fmt: skip
