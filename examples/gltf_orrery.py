"""A glTF scene: ``assets/orrery.glb`` (written by ``tools/make_gltf_example.py``), loaded
with its hierarchy, materials, lights, camera and its looping 4 s animation.

    luciole render examples/gltf_orrery.py -o out/orrery.png --time 1
    luciole video  examples/gltf_orrery.py -o out/orrery.mp4
    luciole render examples/assets/orrery.glb -o out/orrery.png   # the file itself

Rendered from this script the output is linear, like the other examples; the .glb itself (and
``main()`` here) renders in sRGB, as glTF viewers show it.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from PIL import Image

import luciole as lc

GLB = Path(__file__).resolve().parent / "assets" / "orrery.glb"
size = (640, 360)


def build_scene():
    """The loaded scene and the file's camera."""
    model = lc.load_gltf(GLB)
    return model.scene, model.camera


def main(argv=None) -> Path:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", nargs="?", default="out/gltf_orrery.png")
    parser.add_argument("--time", type=float, default=1.0, help="animation time in seconds")
    args = parser.parse_args(argv)
    scene, camera = build_scene()
    with lc.Renderer(*size, samples=4, colorspace="srgb") as renderer:
        image = renderer.render(scene, camera, time=args.time)
    output = Path(args.output)
    output.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(image).save(output)
    print(f"wrote {output}")
    return output


if __name__ == "__main__":
    main()
