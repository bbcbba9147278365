"""The documentation: its code runs as written, every public name is in the API reference,
the tutorial notebook is stored clean. (`make docs` builds the site itself, in CI.)"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import pytest

import luciole as lc

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))

import build_docs  # noqa: E402


def python_blocks(path: Path, section: str | None = None) -> list[str]:
    text = path.read_text(encoding="utf-8")
    if section is not None:
        text = text.split(f"## {section}", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```python\n(.*?)```", text, re.S)


@pytest.fixture
def small_show(monkeypatch):
    """``lc.show`` recording what it was asked, rendering an eighth of the pixels at 4 fps."""
    asked, shown = [], []

    def show(scene, camera=None, size=(640, 360), **options):
        asked.append((size, options))
        small = (size[0] // 8 * 2, size[1] // 8 * 2)
        shown.append(lc.notebook.show(scene, camera, small, **options, fps=4, samples=0))

    monkeypatch.chdir(ROOT)
    monkeypatch.setattr(lc, "show", show)
    return asked, shown


@pytest.mark.filterwarnings("ignore::luciole.web.export.WebExportWarning")
def test_the_readme_notebook_example_runs(small_show):
    asked, shown = small_show
    (block,) = python_blocks(ROOT / "README.md", "In a notebook")
    exec(compile(block, "README.md", "exec"), {})
    assert asked == [((640, 360), {}), ((480, 270), {"time": 1.5}), ((640, 360), {"duration": 4})]
    assert shown[1].time == 1.5 and shown[0].image.shape == (90, 160, 3)
    assert shown[2].mp4 is not None and "<video " in shown[2]._repr_html_()


@pytest.mark.filterwarnings("ignore::luciole.web.export.WebExportWarning")
def test_the_getting_started_code_runs(small_show):
    asked, shown = small_show
    namespace: dict = {}
    for block in python_blocks(ROOT / "docs" / "getting-started.md"):
        exec(compile(block, "getting-started.md", "exec"), namespace)
    assert namespace["image"].shape == (720, 1280, 3)  # the loaded file's size
    assert len(namespace["frames"]) == 10
    assert namespace["loaded"].duration == 4.0
    assert [a[1] for a in asked] == [{}, {}, {"duration": 4}, {"interactive": False}]
    assert shown[3]._repr_html_() is None  # interactive=False: the PNG alone


def test_every_public_name_has_a_reference_entry(tmp_path):
    build_docs.write_reference(tmp_path)
    pages = {p.stem: p.read_text() for p in tmp_path.glob("*.md")}
    listed = set(re.findall(r"^::: luciole\.(?:\w+\.)*(\w+)$", "\n".join(pages.values()), re.M))
    modules = {n for n in lc.__all__ if isinstance(getattr(lc, n), type(lc))}
    assert set(lc.__all__) - modules <= listed
    assert "::: luciole.show" in pages["notebook"] and "::: luciole.load_scene" in pages["files"]


def test_the_gallery_finds_every_example_scene():
    names = {p.name for p in build_docs.example_scenes()}
    assert {"practical6.toml", "exercise5.toml", "figure5_cartoon.py"} <= names
    for name in names:
        assert build_docs._example_summary(ROOT / "examples" / name), name


def test_the_tutorial_is_stored_without_outputs():
    notebook = json.loads((ROOT / "examples" / "tutorial.ipynb").read_text(encoding="utf-8"))
    code = [c for c in notebook["cells"] if c["cell_type"] == "code"]
    assert code and all(c["outputs"] == [] and c["execution_count"] is None for c in code)


def test_docstrings_parse_for_the_api_reference(caplog):
    """What `make docs` (strict) would refuse, found here by `make test`: a numpydoc docstring
    griffe cannot parse (a paragraph after Parameters outside a Notes section, a parameter
    not in the signature)."""
    griffe = pytest.importorskip("griffe", reason="the docs extra: pip install 'luciole[docs]'")
    package = griffe.load("luciole", search_paths=[str(ROOT / "src")], docstring_parser="numpy")
    caplog.set_level("WARNING", logger="griffe")
    seen, stack = set(), [package]
    while stack:
        obj = stack.pop()
        if obj.path in seen or obj.is_alias:
            continue
        seen.add(obj.path)
        if obj.docstring is not None:
            obj.docstring.parse("numpy")
        stack.extend(obj.members.values())
    problems = [r.getMessage() for r in caplog.records if r.name.startswith("griffe")]
    assert problems == [], (
        "numpydoc docstrings griffe cannot parse (the API reference of `make docs` fails on "
        "them): a paragraph after the Parameters (or Returns...) entries belongs under a "
        "'Notes' heading underlined with '-----'; a parameter documented must be in the "
        "signature (document **kwargs entries under **name)"
    )


def test_docs_pages_link_only_to_pages_of_the_site():
    """The site holds docs/ (and the generated tutorial, gallery and reference): a link from a
    docs page to ../README.md or ../examples/ would fail `make docs` in strict mode."""
    generated = {"tutorial.ipynb", "gallery.md"}
    broken = []
    for page in sorted((ROOT / "docs").rglob("*.md")):
        for target in re.findall(r"\]\(([^)\s#]+)(?:#[^)]*)?\)", page.read_text(encoding="utf-8")):
            if re.match(r"[a-z]+:", target):
                continue  # https:, mailto:
            resolved = (page.parent / target).resolve()
            inside = resolved.is_relative_to((ROOT / "docs").resolve())
            made = resolved.name in generated or resolved.parent.name in ("reference", "gallery")
            if not inside or not (resolved.exists() or made):
                broken.append(f"{page.relative_to(ROOT)}: {target}")
    assert broken == []
