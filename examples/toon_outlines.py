"""A toon scene with black outlines: inverted hulls and screen-space edges side by side.

Toon-shaded objects (:class:`luciole.ToonMaterial`, the course's banded diffuse) on a floor,
under a key light, a cool fill light and a warm point light. The floating monkey head and the
box spinning on one corner use the inverted-hull outline (``method="hull"``), extruded along
smoothed normals, so the box's hard edges still get a closed line. The cone, the torus and the
cylinder stand on the floor and use the screen-space pass (``method="screen"``), which also
draws the contact line with the floor (hidden behind the floor for a hull) and the inner
creases. The outline width is
keyframed (it swells and relaxes over the 4 s loop) and the key light turns, casting shadows
that move with it (toon-banded: a shadow is the lowest band); a light linear fog blends the
far floor into the sky.

Run ``python examples/toon_outlines.py [output.png] [--time T] [--size W H]``; the default
writes ``out/toon_outlines.png`` at 1280 x 720.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from PIL import Image

import luciole as lc

INK = (0.05, 0.03, 0.08)


def _toon(colour, **kwargs) -> lc.ToonMaterial:
    return lc.ToonMaterial(color=colour, ambient=0.25, shadow_level=0.22, **kwargs)


def build_scene() -> tuple[lc.Scene, lc.PerspectiveCamera]:
    """The scene (4 s loop) and its camera."""
    sky = (0.96, 0.9, 0.78)
    scene = lc.Scene(background=sky, duration=4.0)
    floor = _toon((0.55, 0.75, 0.6))
    scene.add(lc.Mesh(lc.geometry.plane(120.0, 120.0), floor, translation=(0.0, -1.0, 0.0)))
    # Light fog melts the far floor into the sky; outlines come first in the chain, so a
    # distant line would fade with its object.
    scene.fog = lc.Fog("linear", color=sky, near=10.0, far=45.0)

    corner_up = lc.math.quat_from_axis_angle((1, 0, -1), 54.7356)  # a box balanced on a corner
    objects = [
        # geometry, colour, translation, outline method, width in px
        (lc.geometry.monkey(), (0.95, 0.55, 0.25), (0.0, 0.35, 0.3), "hull", 5.0),
        (lc.geometry.box(1.1, 1.1, 1.1), (0.35, 0.55, 0.95), (-2.5, 0.55, -0.6), "hull", 4.0),
        (lc.geometry.cone(0.7, 1.8), (0.95, 0.8, 0.3), (2.5, -0.1, -0.6), "screen", 4.0),
        (lc.geometry.torus(0.6, 0.22), (0.85, 0.35, 0.55), (-1.3, -0.18, 1.9), "screen", 4.0),
        (lc.geometry.cylinder(0.45, 1.2), (0.5, 0.8, 0.85), (1.5, -0.4, 1.8), "screen", 4.0),
    ]
    meshes = []
    for geometry, colour, translation, method, width in objects:
        mesh = lc.Mesh(geometry, _toon(colour, specular=0.6, shininess=30.0),
                       translation=translation)  # fmt: skip
        mesh.outline = lc.Outline(color=INK, width=width, method=method)
        mesh.outline.animate("width", [0.0, 2.0, 4.0], [width, width * 1.6, width],
                             interpolation="smooth")  # fmt: skip
        meshes.append(scene.add(mesh))
    head, box, _, ring, _ = meshes
    head.animate("translation", [0.0, 2.0, 4.0], [(0, 0.35, 0.3), (0, 0.6, 0.3), (0, 0.35, 0.3)],
                 interpolation="smooth")  # fmt: skip
    ring.rotation = lc.math.quat_from_axis_angle((1, 0, 0), 90.0)  # standing on its rim
    for i, angle in enumerate((0.0, 120.0, 240.0, 360.0)):  # the box spins on its corner
        spin = lc.math.quat_from_axis_angle((0, 1, 0), angle)
        box.add_keyframe(4.0 * i / 3.0, rotation=lc.math.quat_multiply(spin, corner_up))

    # The key light casts shadows: the toon bands take the shadowed light, so shadows fall in
    # the lowest band (shadow_level) rather than to black, with a slightly soft edge.
    key = lc.DirectionalLight(direction=(-0.6, -1.0, -0.5), ambient=0.3, diffuse=0.9,
                              specular=0.7, cast_shadow=True,
                              shadow=lc.Shadow(softness=1.0))  # fmt: skip
    key.animate("direction", [0.0, 2.0, 4.0], [(-0.6, -1.0, -0.5), (0.6, -1.0, -0.3),
                                               (-0.6, -1.0, -0.5)])  # fmt: skip
    scene.add(key)
    scene.add(lc.DirectionalLight(direction=(1.0, -0.4, -0.4), diffuse=(0.35, 0.38, 0.5)))
    scene.add(lc.PointLight(position=(3.0, 3.0, 4.0), diffuse=(0.5, 0.35, 0.2), linear=0.12))
    camera = lc.PerspectiveCamera(fov=42.0, position=(0.0, 2.4, 7.5), target=(0.0, -0.2, 0.3))
    return scene, camera


def main(argv=None) -> Path:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", nargs="?", default="out/toon_outlines.png")
    parser.add_argument("--time", type=float, default=0.0, help="animation time in seconds")
    parser.add_argument("--size", type=int, nargs=2, default=(1280, 720), metavar=("W", "H"))
    args = parser.parse_args(argv)
    scene, camera = build_scene()
    with lc.Renderer(*args.size, samples=4) as renderer:
        image = renderer.render(scene, camera, time=args.time)
    output = Path(args.output)
    output.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(image).save(output)
    print(f"wrote {output}")
    return output


if __name__ == "__main__":
    main()
