"""Values a scene file sets that fail only when rendering still name the file and the key."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image
from typer.testing import CliRunner

from cli_helpers import flat, run_cli, write_scene
from luciole.errors import SceneFileError, ValidationError
from luciole.io.scene_file import load_scene

BOX = """
[[node]]
type = "mesh"
geometry = { primitive = "box" }
"""


def test_samples_beyond_the_driver_name_render_samples(tmp_path):
    path = write_scene(tmp_path, "s.toml", '[render]\nsize = "8x8"\nsamples = 64\n' + BOX)
    with pytest.raises(SceneFileError, match=r"s.toml: render.samples: .*at most"):
        load_scene(path).render()
    with pytest.raises(ValidationError, match="^samples: .*at most"):  # the caller's value
        load_scene(path).render(samples=128)


def test_size_beyond_the_limit_names_render_size(tmp_path):
    path = write_scene(tmp_path, "s.toml", '[render]\nsize = "16385x8"\n' + BOX)
    with pytest.raises(SceneFileError, match=r"s.toml: render.size: .*16385"):
        load_scene(path).render()


def test_texture_beyond_the_gpu_names_its_key(tmp_path):
    """16384 texels plus the clamp_to_border frame exceed GL_MAX_TEXTURE_SIZE (16384 here)."""
    Image.fromarray(np.zeros((1, 16384, 3), np.uint8)).save(tmp_path / "strip.png")
    text = '[render]\nsize = "8x8"\n' + BOX.replace(
        'primitive = "box" }',
        'primitive = "box" }\n'
        'material = { texture = { file = "strip.png", wrap = "clamp_to_border" } }',
    )
    path = write_scene(tmp_path, "t.toml", text)
    loaded = load_scene(path)
    limit = 16384  # llvmpipe's; a GPU with a larger limit renders it
    try:
        loaded.render()
    except SceneFileError as exc:
        assert "t.toml: node[0].material.texture:" in str(exc) and "strip.png" in str(exc)
    else:
        pytest.skip(f"this GPU's maximum texture size exceeds {limit} + 2")


def test_the_cli_shows_the_key(tmp_path):
    path = write_scene(tmp_path, "s.toml", '[render]\nsize = "8x8"\nsamples = 64\n' + BOX)
    for command in (["render", path, "-o", tmp_path / "a.png"],
                    ["video", path, "-o", tmp_path / "a.mp4", "--duration", 0.1]):  # fmt: skip
        result = run_cli(CliRunner(), *command)
        assert result.exit_code == 1
        assert "s.toml: render.samples:" in flat(result.output)
