"""The README's Python example runs as written."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

README = Path(__file__).resolve().parent.parent / "README.md"


def test_readme_python_example_runs():
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(encoding="utf-8"), re.S)
    assert blocks, "the README has a Python example"
    namespace: dict = {}
    exec(compile(blocks[0], "README.md", "exec"), namespace)
    image, frames = namespace["image"], namespace["frames"]
    assert image.shape == (720, 1280, 3) and image.dtype == np.uint8
    assert len(frames) == 30
    assert not np.array_equal(frames[0], frames[15])  # the light moved
    namespace["renderer"].release()
