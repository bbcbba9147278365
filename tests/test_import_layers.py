"""Import layers: the NumPy oracle imports nothing it checks; the animation package does not
import the scene classes it animates (each side stays testable alone, no import circles)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "luciole"


def imported_modules(path: Path) -> set[str]:
    """Every module ``path`` imports, at any level (functions included)."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module:
            found.add(node.module)
    return found


def offending(path: Path, forbidden: tuple[str, ...]) -> list[str]:
    return sorted(m for m in imported_modules(path) if m.startswith(forbidden))


@pytest.mark.parametrize("path", sorted((SRC / "reference").glob("*.py")), ids=lambda p: p.name)
def test_the_reference_imports_nothing_that_uses_it(path):
    """Effects and the GL passes call the oracle's equations; it must not import them back
    (it reads the light data classes it is handed, which import nothing of it)."""
    users = ("luciole.effects", "luciole.gl", "luciole.io", "luciole.viewer", "luciole.animation")
    assert offending(path, users) == []


@pytest.mark.parametrize("path", sorted((SRC / "animation").glob("*.py")), ids=lambda p: p.name)
def test_the_animation_package_imports_no_scene_class(path):
    """Nodes, lights, cameras and the scene are Animatable: they import this package."""
    animated = ("luciole.scene", "luciole.lights", "luciole.materials", "luciole.effects",
                "luciole.textures")  # fmt: skip
    assert offending(path, animated) == []


@pytest.mark.parametrize("path", sorted((SRC / "dynamics").glob("*.py")), ids=lambda p: p.name)
def test_the_dynamics_package_is_plain_numpy(path):
    """lc.dynamics is scene data and a NumPy solver: no GL, no renderer, no I/O."""
    assert offending(path, ("luciole.gl", "luciole.render", "luciole.io", "moderngl")) == []
