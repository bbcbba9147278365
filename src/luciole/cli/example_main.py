"""The command line the Python examples share: ``python examples/NAME.py [output.png]
[--time T] [--size W H]`` renders the example's scene at ``T`` seconds into ``output.png``
(default ``out/NAME.png``, 1280 x 720, 4x MSAA).

>>> from luciole.cli.example_main import example_main
>>> if __name__ == "__main__":  # doctest: +SKIP
...     example_main(build_scene, "fireflies", time=6.0, description=__doc__)
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path


def example_main(build_scene: Callable[[], tuple], name: str, *, time: float,
                 description: str | None = None, argv=None, samples: int = 4) -> Path:  # fmt: skip
    """Parse ``argv`` (default ``sys.argv[1:]``), render ``build_scene()`` (a scene and its
    camera) and write the image; returns its path."""
    import luciole as lc
    from luciole.io.images import write_png_atomic

    summary = (description or name).strip().splitlines()[0]
    parser = argparse.ArgumentParser(description=summary)
    parser.add_argument("output", nargs="?", default=f"out/{name}.png")
    parser.add_argument("--time", type=float, default=time, help=f"seconds (default {time})")
    parser.add_argument("--size", type=int, nargs=2, default=(1280, 720), metavar=("W", "H"))
    args = parser.parse_args(argv)
    scene, camera = build_scene()
    image = lc.render(scene, camera, *args.size, time=args.time, samples=samples)
    output = Path(args.output)
    output.parent.mkdir(parents=True, exist_ok=True)
    write_png_atomic(output, image)
    print(f"wrote {output}")
    return output
