"""The example scenes shipped with luciole: ``luciole examples``, ``example:NAME`` arguments.

A wheel carries them as package data in ``luciole/examples/`` (``setup.py`` copies the
repository's ``examples/`` there when the wheel is built); a source checkout (an editable
install) reads the repository's ``examples/`` itself, so both see the same files.

>>> from luciole.example_files import example_path
>>> lc.load_scene(example_path("practical6"))  # doctest: +SKIP
"""

from __future__ import annotations

from pathlib import Path

from luciole.errors import SceneFileError

#: The prefix naming a shipped example where a scene file is expected.
PREFIX = "example:"

#: Suffixes of the scene files that count as examples (TOML files, Python scene scripts).
SCENE_SUFFIXES = (".toml", ".py")


def examples_dir() -> Path:
    """The folder holding the examples: in the installed package, else in the checkout."""
    packaged = Path(__file__).resolve().parent / "examples"
    if packaged.is_dir():
        return packaged
    return Path(__file__).resolve().parents[2] / "examples"


def example_names() -> list[str]:
    """Names of the shipped example scenes (file stems), sorted."""
    folder = examples_dir()
    if not folder.is_dir():
        return []
    return sorted(
        path.stem for path in folder.iterdir()
        if path.suffix in SCENE_SUFFIXES and not path.name.startswith(("_", "."))
    )  # fmt: skip


def example_path(name: str) -> Path:
    """The scene file of the example ``name`` (``"practical6"`` or ``"practical6.toml"``).

    Raises
    ------
    SceneFileError
        If no shipped example has that name (the message lists them).
    """
    folder = examples_dir()
    stem = Path(name).stem if Path(name).suffix in SCENE_SUFFIXES else name
    for suffix in SCENE_SUFFIXES:
        path = folder / f"{stem}{suffix}"
        if path.is_file() and stem in example_names():
            return path
    known = ", ".join(example_names()) or "none found"
    raise SceneFileError(f"{PREFIX}{name}: no such example (the examples: {known})")


def resolve_scene_argument(value: str | Path) -> Path:
    """A scene argument as given: ``example:NAME`` -> that example's file, else the path."""
    text = str(value)
    if text.startswith(PREFIX):
        return example_path(text[len(PREFIX) :])
    return Path(value)
