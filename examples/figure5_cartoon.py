"""Figure 5 of the report: a posterized animation title under several lights.

The title is a texture generated here with Pillow (letters with a gradient fill and a dark
stroke on a transparent background) drawn with the report's cartoon texture shader
(:class:`luciole.CartoonTextureMaterial`): Phong over every light, the texture colour times
``posterize(sqrt(length(tex)), steps)``, and the transparent texels (alpha < 0.8) cut out.
Around it: a toon-shaded checker floor and the report's two monkey heads, lit by its
directional, red and blue point lights and a spot light. ``steps`` is keyframed (8 -> 3 -> 8
over the 4 s loop) and the red light sweeps across, as in exercise 5.

Run ``python examples/figure5_cartoon.py [output.png] [--time T] [--size W H]``; the default
writes ``out/figure5_cartoon.png`` at 1280 x 720.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw, ImageFont

import luciole as lc

TITLE = "LUCIOLE"


def _font(size: int):
    """DejaVu Sans Bold when installed, else Pillow's bundled font."""
    for name in ("DejaVuSans-Bold.ttf", "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf"):
        try:
            return ImageFont.truetype(name, size)
        except OSError:
            continue
    return ImageFont.load_default(size=size)


def title_texture(text: str = TITLE, width: int = 1024, height: int = 256) -> lc.Texture:
    """The title as an RGBA texture: warm vertical gradient, wavy bands, dark purple stroke."""
    font = _font(int(height * 0.62))
    stroke = max(2, height // 28)
    masks = []
    for stroke_width in (stroke, 0):  # letters with their stroke, then the fill alone
        mask = Image.new("L", (width, height), 0)
        draw = ImageDraw.Draw(mask)
        left, top, right, bottom = draw.textbbox((0, 0), text, font=font, stroke_width=stroke)
        origin = ((width - (right - left)) / 2 - left, (height - (bottom - top)) / 2 - top)
        draw.text(origin, text, font=font, fill=255, stroke_width=stroke_width, stroke_fill=255)
        masks.append(np.asarray(mask, np.float64) / 255.0)
    outer, inner = masks
    y, x = np.mgrid[0:height, 0:width] / np.array([height, width])[:, None, None]
    top_colour, bottom_colour = np.array([1.0, 0.93, 0.35]), np.array([0.95, 0.28, 0.12])
    fill = top_colour + (bottom_colour - top_colour) * y[..., None]
    waves = 0.5 + 0.5 * np.sin(2 * np.pi * (3.0 * y + 0.15 * np.sin(2 * np.pi * 2.0 * x)))
    fill = fill * (0.72 + 0.28 * waves[..., None])  # bands the posterize levels pick out
    stroke_colour = np.array([0.22, 0.05, 0.3])
    rgb = stroke_colour + (fill - stroke_colour) * inner[..., None]
    rgba = np.concatenate([rgb, outer[..., None]], axis=-1)
    pixels = np.round(np.clip(rgba, 0, 1) * 255).astype(np.uint8)
    return lc.Texture(pixels, wrap="clamp_to_edge", filter="mipmap", name="title")


def build_scene() -> tuple[lc.Scene, lc.PerspectiveCamera]:
    """The figure's scene (4 s loop) and camera."""
    scene = lc.Scene(background=(0.55, 0.75, 0.95), duration=4.0)

    title = lc.CartoonTextureMaterial(
        ambient=(0.35, 0.35, 0.35), diffuse=(0.9, 0.9, 0.9), specular=(0.5, 0.5, 0.5),
        shininess=24.0, texture=title_texture(), steps=8, alpha_cutoff=0.8, name="title",
    )  # fmt: skip
    title.animate("steps", [0.0, 2.0, 4.0], [8.0, 3.0, 8.0], interpolation="step")
    board = lc.geometry.plane(8.0, 2.0)
    scene.add(lc.Mesh(board, title, translation=(0.0, 1.45, 0.0),
                      rotation=lc.math.quat_from_axis_angle((1, 0, 0), 78)))  # fmt: skip

    checker = lc.textures.checker(8, 64, colors=((0.85, 0.72, 0.45), (0.3, 0.52, 0.5)),
                                  filter="mipmap", uv_scale=(3.0, 3.0))  # fmt: skip
    floor = lc.ToonMaterial(color=0.75, ambient=0.3, texture=checker, name="floor")
    scene.add(lc.Mesh(lc.geometry.plane(20.0, 20.0), floor, translation=(0.0, -1.2, 0.0)))

    for x, colour in ((-2.4, (0.85, 0.5, 0.2)), (2.4, (0.2, 0.75, 0.35))):
        head = lc.ToonMaterial(color=colour, ambient=0.4, specular=0.9, shininess=40.0,
                               rim=True, rim_threshold=0.3)  # fmt: skip
        turn = lc.math.quat_from_axis_angle((0, 1, 0), -25.0 * np.sign(x))
        scene.add(lc.Mesh(lc.geometry.monkey(), head, translation=(x, -0.55, 0.6), rotation=turn,
                          scale=0.75))  # fmt: skip

    scene.add(lc.DirectionalLight(direction=(0, -1, -1), ambient=0.25, diffuse=(0.6, 0.6, 0.5),
                                  specular=(0.3, 0.3, 0.1)))  # fmt: skip
    red = lc.PointLight(position=(-4, 2.5, 4), diffuse=(1.0, 0.35, 0.3), specular=(1, 0.4, 0.4),
                        linear=0.15)  # fmt: skip
    red.animate("position", [0, 2, 4], [(-4, 2.5, 4), (4, 2.5, 4), (-4, 2.5, 4)])
    scene.add(red)
    scene.add(lc.PointLight(position=(5, 3, 4), diffuse=(0.3, 0.45, 1.0), specular=(0.3, 0.4, 1),
                            linear=0.15))  # fmt: skip
    scene.add(lc.SpotLight(position=(0, 6, 3), direction=(0, -1, -0.45), diffuse=0.6,
                           specular=0.4, inner_angle=18, outer_angle=32))  # fmt: skip

    camera = lc.PerspectiveCamera(fov=45.0, position=(0.0, 1.3, 7.2), target=(0.0, 0.35, 0.0))
    return scene, camera


def main(argv=None) -> Path:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", nargs="?", default="out/figure5_cartoon.png")
    parser.add_argument("--time", type=float, default=0.5, help="animation time in seconds")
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
