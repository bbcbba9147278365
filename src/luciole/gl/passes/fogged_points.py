"""Translucent and additive points in a fogged frame: drawn after the fog, fogged themselves.

They write no depth, so the fog pass (which reads the depth buffer) would fog them as the
surface behind them: sparks in front of a far, foggy hill would vanish into the fog, sparks
against an unfogged sky would keep their full colour however far. In a frame with fog they
are therefore left out of the scene pass and drawn once the post chain (outlines, fog) has
run, with the fog of their own depth in ``points.frag`` (``FOG``): "over" blends a point's
colour towards the fog colour by ``fog_factor(z_point)``, an additive point's colour is
scaled by it (the fog in front of it is already in the image behind). For exponential fog
this is exactly the fog pass applied to the layers in depth order. With MSAA the fogged
image is first copied into every sample of the multisampled target, the points are drawn
there (against its depth) and the target resolved again, so their edges stay antialiased;
frames without fog or without such points never take this path.
"""

from __future__ import annotations

from luciole.gl.uniforms import set_uniform


def draw_fogged_points(renderer, frame, points, fog, target) -> int:
    """Draw ``points``' blended and additive phases into ``target`` (a resolved
    SceneTarget holding the post-processed image) with ``fog``; returns the draw count."""
    fullscreen = renderer.effect_chain.fullscreen
    if target.draw is not target.resolved:
        program = fullscreen.program("copy_color.frag")
        target.color.use(0)
        set_uniform(program, "u_color", 0)
        fullscreen.draw(program, target.draw)
    target.draw.use()
    renderer.ctx.viewport = (0, 0, *target.size)
    draws = 0
    for phase in ("blended", "additive"):
        draws += renderer.points.draw(points, phase, frame, target.draw, fog)
    target.resolve()
    return draws
