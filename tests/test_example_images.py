"""Every example, rendered small, against a stored image made on Mesa llvmpipe.

A regression net over the whole pipeline (scene files, materials, effects, animation): any
change in what the examples look like fails here, with actual | expected | difference
written to tests/_artifacts. After an intended change, regenerate the images with
``LUCIOLE_UPDATE_REFERENCES=1 .venv/bin/pytest tests/test_example_images.py`` and look at them.
"""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from conftest import assert_images_close
from luciole.io.scene_file import load_scene

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
REFERENCES = Path(__file__).resolve().parent / "reference_images"
SIZE = (192, 108)

# example file -> animation time of the compared frame
CASES = {
    "practical6.toml": 0.0,
    "exercise5.toml": 0.5,
    "figure5_cartoon.py": 0.5,
    "toon_outlines.py": 0.0,
    "underwater_dive.py": 3.0,  # under water
    "gltf_orrery.py": 1.0,  # assets/orrery.glb, mid-animation
    "skybox_monkey.py": 1.0,
    "normal_mapped_floor.py": 0.6,
    "particles_fountain.py": 2.0,
    "spring_net.py": 2.0,
    "bouncing_balls.py": 1.5,
    "fireflies.py": 6.0,
    "pbr_spheres.py": 1.0,  # StandardMaterial, room environment, exposure -0.5
}


def _scene_and_camera(path: Path):
    if path.suffix == ".toml":
        loaded = load_scene(path)
        return loaded.scene, loaded.camera
    spec = importlib.util.spec_from_file_location(f"example_{path.stem}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.build_scene()


def test_every_example_is_covered():
    examples = {p.name for p in EXAMPLES.iterdir() if p.suffix in (".py", ".toml")}
    assert examples == set(CASES), "add new examples to CASES (and generate their image)"


@pytest.mark.parametrize("name", sorted(CASES))
def test_example_matches_its_reference_image(make_renderer, name):
    scene, camera = _scene_and_camera(EXAMPLES / name)
    image = make_renderer(*SIZE).render(scene, camera, time=CASES[name])
    reference = REFERENCES / f"{Path(name).stem}.png"
    if os.environ.get("LUCIOLE_UPDATE_REFERENCES") == "1":
        REFERENCES.mkdir(exist_ok=True)
        Image.fromarray(image).save(reference)
    assert reference.is_file(), f"no reference image {reference}; see this module's docstring"
    expected = np.asarray(Image.open(reference).convert("RGB"))
    # Tolerance for other drivers and compilers: 99.5 % of values within 3/255.
    assert_images_close(
        f"example_{Path(name).stem}", image, expected, tolerance=3, fraction=0.995, mean=0.5
    )
