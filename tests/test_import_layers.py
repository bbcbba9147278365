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
    animated = ("luciole.scene", "luciole.materials", "luciole.effects",
                "luciole.textures")  # fmt: skip
    assert offending(path, animated) == []


@pytest.mark.parametrize("path", sorted((SRC / "dynamics").glob("*.py")), ids=lambda p: p.name)
def test_the_dynamics_package_is_plain_numpy(path):
    """lc.dynamics is scene data and a NumPy solver: no GL, no renderer, no I/O."""
    assert offending(path, ("luciole.gl", "luciole.render", "luciole.io", "moderngl")) == []


def _package_modules(folder: str) -> list[Path]:
    return sorted((SRC / folder).rglob("*.py"))


@pytest.mark.parametrize("path", _package_modules("render"), ids=lambda p: p.name)
def test_the_frame_plan_imports_no_gl(path):
    """``render/`` is what a frame draws, as data: the GL side and the page execute it."""
    assert offending(path, ("moderngl", "luciole.gl", "luciole.web", "luciole.viewer")) == []


@pytest.mark.parametrize("path", _package_modules("web"), ids=lambda p: p.name)
def test_the_page_executes_the_plan_without_gl(path):
    """``web/`` writes the frame plan into a page: it never reaches into the GL executor."""
    assert offending(path, ("moderngl", "luciole.gl")) == []


_DATA_FILES = ("materials.py", "materials_stylized.py", "materials_standard.py", "textures.py",
               "cube_textures.py")  # fmt: skip
SCENE_DATA = [*_package_modules("scene"), *_package_modules("effects"),
              *_package_modules("geometry"), *_package_modules("animation"),
              *(SRC / name for name in _DATA_FILES)]  # fmt: skip


@pytest.mark.parametrize("path", SCENE_DATA, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_the_scene_data_imports_no_executor_and_no_plan(path):
    """Scenes are plain data: the plan reads them, the executors draw them."""
    assert offending(path, ("moderngl", "luciole.gl", "luciole.render", "luciole.web")) == []


def test_the_package_has_no_import_circle():
    """Module-level imports between luciole's modules form no cycle (a function-level import,
    made when called, is not counted)."""
    graph: dict[str, set[str]] = {}
    for path in SRC.rglob("*.py"):
        parts = path.relative_to(SRC.parent).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        found = set()
        for node in ast.parse(path.read_text(encoding="utf-8")).body:
            if isinstance(node, ast.Import):
                found |= {alias.name for alias in node.names}
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                found.add(node.module)
                found |= {f"{node.module}.{alias.name}" for alias in node.names}
        graph[name] = {m for m in found if m.startswith("luciole")}
    graph = {name: {m for m in deps if m in graph and m != name} for name, deps in graph.items()}
    # a package's __init__ importing its own modules is the package, not a circle
    for name, deps in graph.items():
        graph[name] = {m for m in deps if not m.startswith(name + ".")}
    state: dict[str, int] = {}
    cycles = []

    def visit(name, stack):
        state[name] = 1
        for dep in sorted(graph[name]):
            if state.get(dep) == 1:
                cycles.append(stack[stack.index(dep) :] + [dep] if dep in stack else [name, dep])
            elif dep not in state:
                visit(dep, [*stack, dep])
        state[name] = 2

    for name in sorted(graph):
        if name not in state:
            visit(name, [name])
    assert cycles == []


def test_lc_render_is_still_the_function():
    """Importing every module of the frame plan leaves ``lc.render`` the function."""
    import importlib

    import luciole

    for path in _package_modules("render"):
        importlib.import_module("luciole.render." + path.stem if path.stem != "__init__"
                                else "luciole.render")  # fmt: skip
    from luciole.gl.shared_renderers import render

    assert luciole.render is render
