"""TOML nested past tomli's limits (a key of 1000+ parts, 400+ levels of inline arrays or
tables), or deep but within them, is a luciole error naming the file, never a RecursionError."""

from __future__ import annotations

import re

import pytest
from typer.testing import CliRunner

from cli_helpers import flat, run_cli
from luciole.errors import SceneFileError
from luciole.io.scene_file import load_scene, loads_scene

DEEP_TABLE = "{a = " * 399 + "1" + "}" * 399
DEEP_ARRAY = "[" * 399 + "]" * 399


@pytest.mark.parametrize(
    "text",
    [".".join(["a"] * 1200) + " = 1", "[" + ".".join(["a"] * 1200) + "]",
     "x = " + "[" * 1200 + "]" * 1200, "x = " + "{a = " * 500 + "1" + "}" * 500],
    ids=["dotted-key", "table-header", "arrays", "inline-tables"],
)  # fmt: skip
def test_nesting_past_the_parser_limits_names_the_file(tmp_path, text):
    path = tmp_path / "deep.toml"
    path.write_text(text + "\n")
    with pytest.raises(SceneFileError, match=r"deep\.toml: invalid TOML: it nests too deep"):
        load_scene(path)


@pytest.mark.parametrize(
    ("text", "where"),
    [(f'[[node]]\ntype = "mesh"\ngeometry = {DEEP_TABLE}', "node[0].geometry"),
     (f'[[node]]\ntype = "mesh"\ngeometry = {{primitive = "sphere"}}\ntranslation = {DEEP_ARRAY}',
      "node[0].translation"),
     (f"[camera]\nposition = {DEEP_TABLE}", "camera.position"),
     (f"[fog]\ncolor = {DEEP_ARRAY}", "fog.color")],
)  # fmt: skip
def test_deep_values_within_the_limits_are_ordinary_errors(text, where):
    # Parsed fine, then wrong: the message shows the value shortened, the key by its path.
    with pytest.raises(SceneFileError, match=rf"s\.toml: {re.escape(where)}: expected"):
        loads_scene(text + "\n", "s.toml")


def test_the_command_line_prints_one_message(tmp_path):
    path = tmp_path / "deep.toml"
    path.write_text(".".join(["a"] * 1200) + " = 1\n")
    result = run_cli(CliRunner(), "render", path, "-o", tmp_path / "x.png")
    assert result.exit_code == 1
    assert f"{path}: invalid TOML: it nests too deep" in flat(result.output)
