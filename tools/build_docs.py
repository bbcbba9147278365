"""Build the documentation site: ``make docs`` (``python tools/build_docs.py [--serve]``).

Stages everything MkDocs reads into ``build/docs-src`` (ignored by git), then runs
``mkdocs build --strict`` into ``build/site``:

* ``docs/`` as it is (every page there is in the site; ``docs/.nav.yml`` orders them);
* ``tutorial.ipynb``: ``examples/tutorial.ipynb`` executed by nbclient in a real kernel, in
  ``examples/`` (a cell that raises fails the build), rendered by mkdocs-jupyter;
* ``gallery.md`` and ``gallery/``: every example scene of ``examples/`` (TOML files and
  Python scene scripts) rendered to a PNG and, where ``lc.export_html`` exists, exported as
  its web page;
* ``gltf-gallery.md`` and ``gltf-gallery/``: the generated glTF samples of
  ``examples/assets/gltf_samples`` (``tools/make_gltf_samples.py``) as ``luciole render``
  shows them;
* ``reference/``: API pages for mkdocstrings, one per part of the package, listing every
  name of ``luciole.__all__`` under the module that defines it (a new public name appears
  without editing this file) and the public submodules.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import time
import warnings
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
STAGE = ROOT / "build" / "docs-src"
TUTORIAL = ROOT / "examples" / "tutorial.ipynb"
GALLERY_WIDTH = 480
TUTORIAL_TIMEOUT_S = 300  # per cell

#: Reference pages: (file, title, the defining modules whose public names it lists, and
#: modules documented whole). A name of ``luciole.__all__`` defined elsewhere gets a page of
#: its module's own, titled by the module docstring's first line.
REFERENCE_PAGES = [
    ("scene", "Scene graph and cameras", ("luciole.scene",), ("luciole.scene.framing",)),
    ("lights", "Lights and shadows", ("luciole.scene.lights", "luciole.scene.shadow"), ()),
    ("materials", "Materials and textures",
     ("luciole.materials", "luciole.textures", "luciole.cube_textures"),
     ("luciole.materials", "luciole.presets", "luciole.textures")),
    ("geometry", "Geometry", ("luciole.geometry",), ("luciole.geometry",)),
    ("animation", "Animation", ("luciole.animation",), ("luciole.animation",)),
    ("effects", "Effects", ("luciole.effects",), ()),
    ("dynamics", "Physics: particles, forces, collisions", ("luciole.dynamics",),
     ("luciole.dynamics",)),
    ("rendering", "Rendering and export", ("luciole.gl", "luciole.io.export"),
     ("luciole.io.export",)),
    ("files", "Scene files and glTF", ("luciole.io",), ("luciole.io.scene_script",)),
    ("notebook", "Notebooks", ("luciole.notebook",), ()),
    ("farm", "Render farm", ("luciole.farm",), ()),
    ("web", "Web pages", ("luciole.web",), ()),
    ("viewer", "The viewer", ("luciole.viewer",), ()),
    ("errors", "Errors and warnings", ("luciole.errors",), ("luciole.errors",)),
    ("math", "Math", ("luciole.math",), ("luciole.math.transforms", "luciole.math.quaternion")),
]  # fmt: skip


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--serve", action="store_true", help="mkdocs serve the staged site")
    args = parser.parse_args(argv)
    began = time.perf_counter()
    if STAGE.exists():
        shutil.rmtree(STAGE)
    shutil.copytree(ROOT / "docs", STAGE)
    step("tutorial", lambda: execute_notebook(TUTORIAL, STAGE / TUTORIAL.name))
    step("gallery", lambda: write_gallery(STAGE))
    step("gltf gallery", lambda: write_gltf_gallery(STAGE))
    step("reference", lambda: write_reference(STAGE / "reference"))
    command = [sys.executable, "-m", "mkdocs", "serve" if args.serve else "build",
               "--strict", "-f", str(ROOT / "mkdocs.yml")]  # fmt: skip
    # Not --quiet: it hides the warnings from the count, and strict mode would pass them.
    env = {**os.environ, "NO_MKDOCS_2_WARNING": "1"}
    status = step("mkdocs", lambda: subprocess.run(command, cwd=ROOT, env=env).returncode)
    if status == 0 and not args.serve:
        print(f"docs: build/site/index.html ({time.perf_counter() - began:.0f} s)")
    return status


def step(name: str, work):
    began = time.perf_counter()
    result = work()
    print(f"docs: {name} ({time.perf_counter() - began:.1f} s)", flush=True)
    return result


def execute_notebook(source: Path, target: Path) -> None:
    """Run ``source`` in a fresh kernel (this interpreter) in its folder; save to ``target``."""
    import nbclient
    import nbformat

    notebook = nbformat.read(source, as_version=4)
    in_its_folder = {"metadata": {"path": str(source.parent)}}
    client = nbclient.NotebookClient(notebook, timeout=TUTORIAL_TIMEOUT_S, kernel_name="python3",
                                     resources=in_its_folder)  # fmt: skip
    client.km = client.create_kernel_manager()
    client.km.kernel_cmd = [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"]
    try:
        client.execute()
    except nbclient.exceptions.CellExecutionError as exc:
        raise SystemExit(f"docs: {source.relative_to(ROOT)} failed:\n{exc}") from None
    nbformat.write(notebook, target)


def example_scenes() -> list[Path]:
    """The example scene files: TOML files and Python scripts that define a scene."""
    found = sorted((ROOT / "examples").glob("*.toml"))
    for script in sorted((ROOT / "examples").glob("*.py")):
        text = script.read_text(encoding="utf-8")
        if "def build(" in text or "def build_scene(" in text or "\nscene = " in text:
            found.append(script)
    return found


def write_gallery(stage: Path) -> None:
    """``gallery.md`` with each example's image (and web page where it can be exported)."""
    import luciole as lc

    folder = stage / "gallery"
    folder.mkdir(parents=True, exist_ok=True)
    export_html = getattr(lc, "export_html", None)
    lines = ["# Gallery", "",
             "Every example of `examples/`, rendered when this site was built"
             + (" (select an image for its interactive web page)." if export_html else "."),
             ""]  # fmt: skip
    for path in example_scenes():
        loaded = lc.load_scene(path)
        width = GALLERY_WIDTH
        height = max(2, round(width * loaded.height / loaded.width / 2) * 2)
        time_ = 0.5 if loaded.duration else None
        image = loaded.render(width, height, time=time_)
        name = path.stem
        from PIL import Image

        Image.fromarray(image).save(folder / f"{name}.png")
        picture = f"![{name}](gallery/{name}.png)"
        lines += [f"## {name}", ""]
        if export_html is not None:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                export_html(loaded.scene, loaded.camera, folder / f"{name}.html",
                            size=(loaded.width, loaded.height))  # fmt: skip
            lines += [f"[{picture}](gallery/{name}.html)", ""]
            lines += [f'!!! note "Not in the web page yet"\n    {w.message}\n' for w in caught]
        else:
            lines += [picture, ""]
        commands = [f"luciole render examples/{path.name} -o out/{name}.png"]
        if _animated(loaded.scene):
            commands.append(f"luciole video examples/{path.name} -o out/{name}.mp4")
        lines += [_example_summary(path), "", "```sh", *commands, "```", ""]
    (stage / "gallery.md").write_text("\n".join(lines), encoding="utf-8")


GLTF_SAMPLES = ROOT / "examples" / "assets" / "gltf_samples"
GLTF_GALLERY_SIZE = (320, 240)


def write_gltf_gallery(stage: Path) -> None:
    """``gltf-gallery.md``: each generated glTF sample as ``luciole render`` shows it (its
    camera or the default one, the viewer set-up when it has no lights, mid-animation)."""
    from PIL import Image

    import luciole as lc

    folder = stage / "gltf-gallery"
    folder.mkdir(parents=True, exist_ok=True)
    table = (GLTF_SAMPLES / "SAMPLES.md").read_text(encoding="utf-8").split("\n\n", 2)[2]
    lines = ["# glTF gallery", "",
             "Equivalents of the Khronos glTF sample models, generated by "
             "`tools/make_gltf_samples.py` from the samples' descriptions: the Khronos files "
             "themselves are on no package registry this project can reach, so these are the "
             "same glTF features in small files of our own, not the Khronos meshes. Each is "
             "rendered as `luciole render examples/assets/gltf_samples/NAME.glb` renders it "
             f"({GLTF_GALLERY_SIZE[0]} x {GLTF_GALLERY_SIZE[1]}, mid-animation), when this "
             "site was built.", "", table, ""]  # fmt: skip
    for path in sorted(GLTF_SAMPLES.glob("*.glb")):
        loaded = lc.load_scene(path)
        time_ = loaded.duration / 2 if loaded.duration else None
        image = loaded.render(*GLTF_GALLERY_SIZE, time=time_)
        Image.fromarray(image).save(folder / f"{path.stem}.png")
        lines += [f"## {path.stem}", "", f"![{path.stem}](gltf-gallery/{path.stem}.png)", ""]
    (stage / "gltf-gallery.md").write_text("\n".join(lines), encoding="utf-8")


def _animated(scene) -> bool:
    from luciole.animation.evaluate import animatables

    return any(len(track) for obj in animatables(scene) for track in obj.tracks)


def _example_summary(path: Path) -> str:
    """The example's own description: its leading comment lines, or its docstring's first
    paragraph."""
    text = path.read_text(encoding="utf-8")
    if path.suffix == ".toml":
        comments = []
        for line in text.splitlines():
            if not line.startswith("#"):
                break
            comments.append(line.lstrip("# ").rstrip())
        summary = " ".join(c for c in comments if c and not c.startswith(("Render", "or:")))
    else:
        import ast

        summary = (ast.get_docstring(ast.parse(text)) or "").split("\n\n")[0].replace("\n", " ")
    return summary.replace("*", r"\*")


def write_reference(folder: Path) -> None:
    """One mkdocstrings page per :data:`REFERENCE_PAGES` entry (and per other module)."""
    import importlib
    import importlib.util

    import luciole

    folder.mkdir(parents=True, exist_ok=True)
    titles = {p[0]: p[1] for p in REFERENCE_PAGES}
    modules = {p[0]: p[3] for p in REFERENCE_PAGES}
    pages: dict[str, list[str]] = defaultdict(list)
    for name in luciole.__all__:
        obj = getattr(luciole, name)
        if isinstance(obj, type(luciole)):
            continue  # a subpackage: documented whole on its page
        module = getattr(obj, "__module__", "") or ""
        page = next((p[0] for p in REFERENCE_PAGES if module.startswith(p[2])), None)
        if page is None:  # a part no entry names yet: a page of its own
            page = module.split(".")[1] if module.count(".") else "luciole"
            summary = (importlib.import_module(module).__doc__ or module).strip().splitlines()[0]
            title = summary.replace("``", "").split(": ")[0].split(" (")[0].rstrip(".")
            titles.setdefault(page, title)
        # ``lc.render`` shares its name with the frame-plan package: name where it is defined
        shadowed = importlib.util.find_spec(f"luciole.{name}") is not None
        pages[page].append(f"::: {module}.{name}" if shadowed else f"::: luciole.{name}")
    for page, title in titles.items():
        body = pages.get(page, [])
        whole = [f"::: {m}\n    options:\n      show_root_heading: true\n      heading_level: 2\n"
                 f"      members_order: source" for m in modules.get(page, ())]  # fmt: skip
        if not body and not whole:
            continue
        intro = "Names of `import luciole as lc` defined here:" if body else ""
        text = [f"# {title}", intro, *body]
        if whole:
            text += ["## Modules", *whole]
        (folder / f"{page}.md").write_text("\n\n".join(text) + "\n", encoding="utf-8")


if __name__ == "__main__":
    raise SystemExit(main())
