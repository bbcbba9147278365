"""The generated equivalents of the Khronos sample models (examples/assets/gltf_samples,
written by tools/make_gltf_samples.py; the docs' glTF gallery renders them): each loads
without a warning and draws something."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

import luciole as lc

SAMPLES = Path(__file__).resolve().parents[1] / "examples" / "assets" / "gltf_samples"


def test_the_samples_are_there():
    names = {p.stem for p in SAMPLES.glob("*.glb")}
    assert {"box", "box_animated", "box_vertex_colors", "rigged_simple"} <= names
    listed = (SAMPLES / "SAMPLES.md").read_text(encoding="utf-8")
    assert all(f"`{name}.glb`" in listed for name in names)


@pytest.mark.parametrize("path", sorted(SAMPLES.glob("*.glb")), ids=lambda p: p.stem)
def test_each_sample_loads_cleanly_and_draws(path):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no GltfWarning: every part of the file is read
        loaded = lc.load_scene(path)
    time = loaded.duration / 2 if loaded.duration else None
    image = loaded.render(64, 48, time=time)
    drawn = np.abs(image.astype(int) - image[0, 0]).sum(axis=-1) > 6
    assert drawn.mean() > 0.01, f"{path.name} draws almost nothing"
