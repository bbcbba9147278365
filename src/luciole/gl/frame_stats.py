"""``Renderer.stats``: what the last frame drew and what it cost."""

from __future__ import annotations

import time

from luciole.render.frame_state import FrameState
from luciole.render.light_packing import LIGHT_TEXELS


def frame_stats(frame: FrameState, start: float, surfaces, lights, shadows) -> dict:
    """The stats of ``frame``, drawn since ``start`` (``time.perf_counter()``), from the
    renderer's surface draws, light store and shadow maps."""
    packed = frame.lights
    return {
        "frame_ms": (time.perf_counter() - start) * 1000.0,
        "triangles": frame.triangle_count,
        "meshes": len(frame.draw_items),
        "culled_meshes": frame.culled_count,
        "instances_bytes_written": surfaces.instances.bytes_written,
        "directional_lights": packed.directional_count,
        "point_lights": packed.point_count,
        "spot_lights": packed.spot_count,
        "light_texels": packed.count * LIGHT_TEXELS,
        **lights.stats,
        **shadows.stats,
        "shadow_redraws_total": shadows.redraws,
    }
