"""The Dear ImGui side panel: stats, time, camera, display toggles, lights and materials.

Edits go straight into the live scene objects (their validating setters reject bad values,
which the panel then ignores), so they last until the scene file is reloaded.
"""

from __future__ import annotations

import contextlib
from dataclasses import replace

from imgui_bundle import imgui

from luciole.errors import LucioleError
from luciole.scene.lights import DirectionalLight, PointLight, SpotLight
from luciole.viewer.controllers import CONTROLLER_NAMES
from luciole.viewer.state import SPEED_LIMITS, ViewerState

PANEL_WIDTH = 330

item_rects: dict[str, tuple[float, float, float, float]] = {}
"""Window-pixel rectangles ``(x0, y0, x1, y1)`` of the last frame's light toggles, by
``"light:<index>"`` (and ``"shadow:<index>"`` for an open light's cast-shadow box; lets
tests click them through the X server)."""


def draw_panel(
    state: ViewerState, scene, stats: dict, window_ms: float, height: int = 720
) -> ViewerState:
    """Build the panel for this frame and return the state as the user left it."""
    imgui.set_next_window_pos(imgui.ImVec2(8, 8), imgui.Cond_.first_use_ever)
    imgui.set_next_window_size(
        imgui.ImVec2(PANEL_WIDTH, min(520, max(height - 16, 100))), imgui.Cond_.first_use_ever
    )
    imgui.begin("luciole")
    try:
        _stats(stats, window_ms)
        state = _time(state)
        state = _display(state)
        _lights(scene)
        _materials(scene)
    finally:
        imgui.end()
    return state


def _stats(stats: dict, window_ms: float) -> None:
    if not imgui.collapsing_header("Stats", imgui.TreeNodeFlags_.default_open):
        return
    fps = 1000.0 / window_ms if window_ms > 0 else 0.0
    imgui.text(f"frame {window_ms:.2f} ms ({fps:.1f} fps)")
    imgui.text(f"scene pass {stats.get('frame_ms', 0):.2f} ms")
    imgui.text(
        f"triangles {stats.get('triangles', 0):,}   meshes {stats.get('meshes', 0)}"
        f" (+{stats.get('culled_meshes', 0)} culled, {stats.get('draw_calls', 0)} draws)"
    )
    imgui.text(
        "lights: directional {}  point {}  spot {}".format(
            stats.get("directional_lights", 0),
            stats.get("point_lights", 0),
            stats.get("spot_lights", 0),
        )
    )
    if stats.get("shadow_maps"):
        atlas = stats.get("shadow_atlas") or (0, 0)
        imgui.text(
            f"shadow maps {stats['shadow_maps']} ({stats.get('shadow_redraws', 0)} redrawn), "
            f"atlas {atlas[0]}x{atlas[1]}, {stats.get('shadow_memory_bytes', 0) / 2**20:.0f} MiB"
        )
        sizes = stats.get("shadow_map_sizes", ())
        counts = {side: sizes.count(side) for side in sorted(set(sizes), reverse=True)}
        imgui.text(
            "  sizes " + ", ".join(f"{side} x{n}" for side, n in counts.items())
            + f"; {stats.get('shadow_empty_views', 0)} empty (not drawn)"
        )  # fmt: skip
        imgui.text(
            f"  off screen (not drawn): {stats.get('shadow_skipped_views', 0)} views, "
            f"{stats.get('shadow_skipped_lights', 0)} lights"
        )
    elif stats.get("shadow_skipped_lights"):
        imgui.text(f"shadow maps 0 ({stats['shadow_skipped_lights']} lights off screen)")


def _time(state: ViewerState) -> ViewerState:
    if not imgui.collapsing_header("Time", imgui.TreeNodeFlags_.default_open):
        return state
    if imgui.button("Pause" if state.playing else "Play"):
        state = replace(state, playing=not state.playing)
    imgui.same_line()
    if imgui.button("Reset"):
        state = replace(state, time=0.0)
    imgui.same_line()
    _, loop = imgui.checkbox("loop", state.loop)
    state = replace(state, loop=loop)
    end = state.duration if state.duration else max(10.0, state.time)
    changed, t = imgui.slider_float("time (s)", float(state.time), 0.0, float(end))
    if changed:
        from luciole.viewer.state import set_time

        state = set_time(state, t)
    changed, speed = imgui.slider_float(
        "speed", float(state.speed), SPEED_LIMITS[0], SPEED_LIMITS[1], "%.3gx",
        imgui.SliderFlags_.logarithmic,
    )  # fmt: skip
    if changed:
        state = replace(state, speed=min(max(speed, SPEED_LIMITS[0]), SPEED_LIMITS[1]))
    return state


def _display(state: ViewerState) -> ViewerState:
    if not imgui.collapsing_header("Camera and display", imgui.TreeNodeFlags_.default_open):
        return state
    index = CONTROLLER_NAMES.index(state.controller) if state.controller in CONTROLLER_NAMES else 0
    changed, index = imgui.combo(
        "camera (C)", index, [n.replace("_", " ") for n in CONTROLLER_NAMES]
    )
    if changed:
        state = replace(state, controller=CONTROLLER_NAMES[index])
    _, wireframe = imgui.checkbox("wireframe (F6)", state.wireframe)
    imgui.same_line()
    _, gizmos = imgui.checkbox("light gizmos (G)", state.show_gizmos)
    _, show_help = imgui.checkbox("help (F1)", state.show_help)
    return replace(state, wireframe=wireframe, show_gizmos=gizmos, show_help=show_help)


def _try_set(obj, name: str, value) -> None:
    with contextlib.suppress(LucioleError, ValueError):  # a rejected value keeps the old one
        setattr(obj, name, value)


def _colour(obj, name: str, label: str) -> None:
    flags = imgui.ColorEditFlags_.hdr | imgui.ColorEditFlags_.float
    changed, value = imgui.color_edit3(label, [float(v) for v in getattr(obj, name)], flags)
    if changed:
        _try_set(obj, name, [max(float(v), 0.0) for v in value])


def _lights(scene) -> None:
    from luciole.scene.lights import Light

    lights = [n for n in scene.traverse() if isinstance(n, Light)]
    if not imgui.collapsing_header(f"Lights ({len(lights)})", imgui.TreeNodeFlags_.default_open):
        return
    for i, light in enumerate(lights):
        imgui.push_id(f"light{i}")
        kind = type(light).__name__.replace("Light", "").lower()
        _, light.enabled = imgui.checkbox("##on", light.enabled)
        lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        item_rects[f"light:{i}"] = (lo.x, lo.y, hi.x, hi.y)
        imgui.same_line()
        if imgui.tree_node(f"{light.name or kind} ({kind})"):
            _, light.cast_shadow = imgui.checkbox("cast shadow", light.cast_shadow)
            lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
            item_rects[f"shadow:{i}"] = (lo.x, lo.y, hi.x, hi.y)
            if light.cast_shadow:
                _shadow_settings(light.shadow)
            _colour(light, "ambient", "ambient")
            _colour(light, "diffuse", "diffuse")
            _colour(light, "specular", "specular")
            if isinstance(light, PointLight):
                changed, pos = imgui.drag_float3(
                    "position", [float(v) for v in light.position], 0.05
                )
                if changed:
                    _try_set(light, "position", pos)
                for name in ("constant", "linear", "quadratic"):
                    changed, v = imgui.drag_float(
                        name, float(getattr(light, name)), 0.01, 0.0, 100.0
                    )
                    if changed:
                        _try_set(light, name, v)
            if isinstance(light, SpotLight):
                for name in ("inner_angle", "outer_angle"):
                    changed, v = imgui.slider_float(name, float(getattr(light, name)), 0.1, 90.0)
                    if changed:
                        _try_set(light, name, v)
            if isinstance(light, (DirectionalLight, SpotLight)):
                changed, d = imgui.drag_float3(
                    "direction", [float(v) for v in light.direction], 0.02
                )
                if changed:
                    _try_set(light, "direction", d)
            imgui.tree_pop()
        imgui.pop_id()


def _shadow_settings(shadow) -> None:
    changed, v = imgui.slider_float("softness (texels)", float(shadow.softness), 0.0, 16.0)
    if changed:
        _try_set(shadow, "softness", v)
    for name in ("bias", "normal_bias"):
        changed, v = imgui.slider_float(f"{name} (texels)", float(getattr(shadow, name)), 0.0, 8.0)
        if changed:
            _try_set(shadow, name, v)
    pcss = shadow.filter == "pcss"
    changed, pcss = imgui.checkbox("contact hardening (PCSS)", pcss)
    if changed:
        _try_set(shadow, "filter", "pcss" if pcss else "pcf")


def _materials(scene) -> None:
    materials = []
    for mesh in scene.meshes():
        if all(m is not mesh.material for m in materials):
            materials.append(mesh.material)
    if not imgui.collapsing_header(
        f"Materials ({len(materials)})", imgui.TreeNodeFlags_.default_open
    ):
        return
    for i, material in enumerate(materials):
        imgui.push_id(f"material{i}")
        if imgui.tree_node(f"{material.name or type(material).__name__} #{i}"):
            for name in ("ambient", "diffuse", "specular"):
                if hasattr(material, name):
                    _colour(material, name, name)
            if hasattr(material, "shininess"):
                changed, s = imgui.slider_float(
                    "shininess", float(material.shininess), 0.0, 256.0, "%.1f",
                    imgui.SliderFlags_.logarithmic,
                )  # fmt: skip
                if changed:
                    _try_set(material, "shininess", s)
            imgui.tree_pop()
        imgui.pop_id()
