"""The page's records of points, sprites and particle emitters (``runtime/points.js``).

A Points node sends its arrays (float32, compressed); an emitter sends its parameters, and
the page evaluates the same closed form (:mod:`luciole.scene.emission`: the births, the
``lowbias32`` draws, the motion and the interpolations) at each frame's time; a Sprite
sends its size and tint. All three draw through ``points.vert`` / ``points.frag`` as quads
(the page never relies on the browser's point size limit), with the desktop's blending and
back-to-front order; soft points fade against a copy of the depth drawn before them, as on
the desktop. The animated properties of :data:`POINT_PROPERTIES` are played (an emitter's
apply to every live particle with their value at the frame's time, as ``frame_at``'s).
"""

from __future__ import annotations

import numpy as np

from luciole.scene.emitter import ParticleEmitter
from luciole.scene.points import Points
from luciole.scene.sprite import Sprite
from luciole.web.programs import web_program

POINT_KINDS = (Points, ParticleEmitter, Sprite)
#: the properties of each kind whose tracks the page plays (runtime/scene.js writes them
#: into the node's points record)
POINT_PROPERTIES = {
    Points: {"opacity", "soft"},
    Sprite: {"opacity", "color", "size"},
    ParticleEmitter: {"velocity", "gravity", "spread", "speed_spread", "emit_radius", "size",
                      "size_end", "color", "color_end", "opacity", "opacity_end", "soft"},
}  # fmt: skip


def point_properties(node) -> set:
    """The animated properties of ``node`` the page plays (none for other nodes)."""
    for kind, names in POINT_PROPERTIES.items():
        if isinstance(node, kind):
            return names
    return set()


def _phase(style) -> str:
    if style.blending == "additive":
        return "additive"
    return "blended" if style.translucent() else "opaque"


def point_program(exporter, style, fogged: bool = False) -> str:
    """Register (once) and name the quad program variant a style draws with (``fogged``:
    the variant drawn after the fog pass, fogged by the point's own depth)."""
    defines = {"POINT_QUADS": 1}
    if fogged:
        defines["FOG"] = 1
    if style.size_space == "world":
        defines["WORLD_SIZE"] = 1
    if style.shape == "circle":
        defines["CIRCLE"] = 1
    if style.sprite is not None:
        defines["SPRITE"] = 1
    phase = _phase(style)
    if style.soft > 0 and phase != "opaque":  # opaque points write depth: never soft
        defines["SOFT"] = 1
    if phase == "blended":
        defines["BLENDED"] = 1
    elif phase == "additive":
        defines["ADDITIVE"] = 1
    name = "points" + "".join(f",{k}" for k in sorted(defines))
    if name not in exporter.programs:
        exporter.programs[name] = web_program("points.vert", "points.frag", defines)
    return name


def point_record(exporter, node, blob) -> dict:
    """What the page needs to draw ``node`` (a Points node, an emitter or a Sprite)."""
    record = {
        "program": point_program(exporter, node),
        "phase": _phase(node),
        "sort": node.resolved_sort == "back_to_front",
        "opacity": 1.0 if isinstance(node, ParticleEmitter) else float(node.opacity),
        "sprite": None if node.sprite is None else exporter.texture(node.sprite),
        "aspect": 1.0,
        "soft": float(node.soft),
        "fog_program": None,
    }
    if record["phase"] != "opaque" and getattr(exporter.scene, "fog", None) is not None:
        # in a frame with fog: drawn after it, fogged by its own depth (fogged_points.py)
        record["fog_program"] = point_program(exporter, node, fogged=True)
    if isinstance(node, Points):
        record.update(kind="points", count=node.count,
                      positions=blob(np.asarray(node.positions, np.float32)),
                      colors=blob(np.asarray(node.colors, np.float32)),
                      sizes=blob(np.asarray(node.sizes, np.float32)))  # fmt: skip
    elif isinstance(node, Sprite):
        width, height = node.size
        record.update(kind="sprite", color=[*map(float, node.color), 1.0],
                      size=float(height), aspect=float(width / height))  # fmt: skip
    else:
        e = node

        def maybe(value):
            return None if value is None else np.asarray(value, float).tolist()

        record.update(
            kind="emitter", rate=e.rate, lifetime=e.lifetime, start=e.start, seed=e.seed,
            max_particles=e.max_particles, velocity=e.velocity.tolist(), spread=e.spread,
            speed_spread=e.speed_spread, gravity=e.gravity.tolist(),
            emit_radius=e.emit_radius, size=e.size, size_end=e.size_end,
            color=e.color.tolist(), color_end=maybe(e.color_end), opacity=e.opacity,
            opacity_end=e.opacity_end,
        )  # fmt: skip
    return record


def lines_record(exporter, node, blob) -> dict:
    """A Lines node: its points (or, for SpringLines, the particle at each end, read from
    the system's bake in the page), colours, width and segment pairs."""
    from luciole.dynamics.spring_lines import SpringLines

    if "lines" not in exporter.programs:
        exporter.programs["lines"] = web_program("lines.vert", "lines.frag")
    starts, ends = node.segment_ends()
    record = {
        "program": "lines",
        "width": float(node.width),
        "starts": starts.tolist(),
        "ends": ends.tolist(),
        "colors": blob(np.asarray(node.colors, np.float32)),
        "follows": None,
    }
    if isinstance(node, SpringLines):
        record["follows"] = node._system  # resolved to a node index by finish_points
        record["particles"] = node._ends.tolist()
    else:
        record["points"] = blob(np.asarray(node.points, np.float32))
    return record
