"""Scene files: TOML, validated against :mod:`luciole.io.scene_schema`, built into a Scene.

A scene file describes everything the Python API can (the full reference, with every key,
is ``docs/scene-files.md``)::

    [scene]
    background = 0.8                # a colour: one number (grey) or [r, g, b], linear RGB
    duration = 4.0                  # loop length in seconds (optional)

    [render]
    size = "1280x720"               # or width = 1280, height = 720
    samples = 4                     # MSAA samples, 0 = off

    [camera]
    type = "perspective"            # or "orthographic" (then height = world units shown)
    fov = 45.0                      # vertical, degrees
    position = [0, 3, 8]
    target = [0, 0, 0]

    [materials.ground]              # a named material: a preset, optionally overridden...
    preset = "pearl"
    [materials.matte_red]           # ... or the four Phong values
    ambient = [0.1, 0, 0]
    diffuse = [0.8, 0, 0]
    specular = 0.2
    shininess = 8.0

    [[node]]
    name = "floor"
    type = "mesh"                   # group | mesh | directional | point | spot | camera | gltf
    geometry = { primitive = "box", width = 20, height = 0.2, depth = 20 }
    material = "ground"             # a [materials] name, a preset name or an inline table
    translation = [0, -1.2, 0]

    [[node]]
    name = "head"
    type = "mesh"
    geometry = { file = "meshes/head.obj" }   # relative to this file's folder
    material = { preset = "bronze", shininess = 50 }
    rotation = { angle = 30, axis = [0, 1, 0] }

    [[node.children]]               # follows "head"; or a top-level node with parent = "head"
    type = "point"
    position = [0, 2, 0]
    diffuse = [1, 1, 1]
    linear = 0.5

Transforms (every node): ``translation``, ``rotation`` (a quaternion ``[x, y, z, w]``,
``{angle = DEG, axis = [x, y, z]}`` or ``{euler = [X, Y, Z], order = "XYZ"}`` in degrees, the
first letter applied first about the fixed axes), ``scale`` (a number or three) or instead
``matrix`` (4 rows of 4, translation in the last column). Meshes also take
``geometry_translation``/``_rotation``/``_scale``/``_matrix``, which place the mesh's own
geometry without moving its children.

Every problem raises :class:`~luciole.errors.SceneFileError` naming the file, the key path
(``node[2].inner_angle``) and what was expected; TOML syntax errors give the line and column.
The values the API rejects (``inner_angle > outer_angle``, a zero direction, attenuation all
zero...) and unreadable mesh files are reported the same way.

Extending the format (``[[animation]]``, ``[effects]``, new node or material kinds): a module
registers its models with :func:`luciole.io.scene_schema.register_section` (or
``register_node_kind``/``register_material_kind``), its builders with
``luciole.io.scene_build.apply_section.register`` (or ``build_node.register``/
``build_material.register``), and is named in :data:`EXTENSIONS`.
"""

from __future__ import annotations

import functools
import importlib
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import TypeAdapter
from pydantic import ValidationError as PydanticValidationError

from luciole.errors import LucioleError, SceneFileError, ValidationError
from luciole.io import scene_schema as schema
from luciole.io.scene_build import BuildContext, scene_file_error
from luciole.scene import Camera, Scene
from luciole.scene.object_ids import number_objects

try:  # tomli's mypyc-compiled wheels parse twice as fast as tomllib, with the same messages
    import tomli as tomllib
except ImportError:  # pragma: no cover
    import tomllib

# Modules that register extra sections or node kinds when imported: one line per module.
EXTENSIONS: tuple[str, ...] = (
    "luciole.io.scene_stylized",  # textures, cartoon_texture and toon materials
    "luciole.io.scene_surfaces",  # maps, environment, opacity; cube backgrounds
    "luciole.io.scene_standard",  # type = "standard" materials, the room environment
    "luciole.io.scene_effects",  # [fog], [effects], mesh outline = {...}
    "luciole.io.scene_gltf",  # [[node]] type = "gltf": a glTF file's scene as a node
    "luciole.io.scene_particles",  # points, emitter, lines, dynamics nodes
    "luciole.io.scene_instances",  # [[node]] type = "instances": an InstancedMesh
    "luciole.io.scene_animation",  # [[animation]] keyframe tracks (after [fog], [effects])
)

DEFAULT_WIDTH, DEFAULT_HEIGHT = 640, 480
#: The largest scene file read by default (about 30,000 mesh nodes, a few seconds to load):
#: big data belongs in mesh files (OBJ, glTF, PLY, STL), which load in compiled code.
#: ``load_scene(path, max_bytes=None)`` lifts the limit.
MAX_SCENE_FILE_BYTES = 10_000_000


@dataclass
class LoadedScene:
    """What a scene file describes: the scene, the camera to render it with and the image.

    Returned by :func:`luciole.load_scene` (TOML files and Python scene scripts alike).

    Attributes
    ----------
    scene : Scene
        The built scene (its ``scene.camera`` is :attr:`camera` for TOML files).
    camera : Camera
        The file's ``[camera]`` (a script's camera, or its scene's first camera node).
    width, height : int
        The image size of ``[render]`` (default 640 x 480); also :attr:`size`.
    samples : int
        MSAA samples of ``[render]`` (0: off).
    path : Path or None
        The file read (None for :func:`loads_scene` without a path).
    colorspace : {"linear", "srgb"}
        The output encoding of ``[render]``.
    tone_mapping : {None, "aces", "agx", "neutral"}
        The tone mapping of ``[render]`` (see :class:`luciole.Renderer`); None: the clamp.
    origins : dict
        Maps the ``[render]`` keys the file set (``"samples"``, ``"size"``) and the objects
        it built (by ``id``: textures...) to their key paths, so errors found only when
        rendering (:meth:`attribute`) still name the file and the key.
    """

    scene: Scene
    camera: Camera
    width: int = DEFAULT_WIDTH
    height: int = DEFAULT_HEIGHT
    samples: int = 0
    path: Path | None = None
    colorspace: str = "linear"
    origins: dict = field(default_factory=dict)
    tone_mapping: str | None = None

    def __post_init__(self):
        # Ids by scene order, not by how many meshes this process made before: a scene file
        # gives the same ids in every process (luciole.scene.object_ids).
        number_objects(self.scene)

    @property
    def size(self) -> tuple[int, int]:
        """``(width, height)`` of the image the file asks for, in pixels."""
        return self.width, self.height

    @property
    def duration(self) -> float | None:
        """Seconds of animation: ``[scene] duration`` (the loop length) when set, else the
        last keyframe time; None when nothing is animated."""
        from luciole.animation import animation_duration

        return animation_duration(self.scene) or None

    def render(self, width=None, height=None, *, time=None, samples=None,
               colorspace=None, outputs=None, device=None,
               tone_mapping=False) -> np.ndarray:  # fmt: skip
        """Render with :func:`luciole.render`; arguments left None come from the file.

        ``outputs`` returns a dict of arrays, as for :meth:`luciole.Renderer.render`;
        ``device`` picks the EGL device (see :class:`luciole.Renderer`); ``tone_mapping``
        (default: the file's) may be None, ``"aces"``, ``"agx"`` or ``"neutral"``.

        Raises
        ------
        SceneFileError
            For a value of the file that fails only at render time (samples beyond the
            driver's, a texture larger than the GPU's): it names the file and the key.
        """
        from luciole.gl.shared_renderers import render

        from_file = {"samples": samples is None, "size": width is None and height is None}
        try:
            return render(self.scene, self.camera, width or self.width,
                                  height or self.height, time=time,
                                  samples=self.samples if samples is None else samples,
                                  colorspace=colorspace or self.colorspace,
                                  outputs=outputs, device=device,
                                  tone_mapping=self.tone_mapping if tone_mapping is False
                                  else tone_mapping)  # fmt: skip
        except LucioleError as exc:
            raise self.attribute(exc, from_file=from_file, time=time) from exc

    def attribute(self, error: LucioleError, *, from_file=None, time=None) -> LucioleError:
        """``error`` (raised while rendering this scene) as one naming the file and the key.

        ``from_file`` says which of ``"samples"`` and ``"size"`` came from the file (the
        others were given by the caller, e.g. ``--samples``). Errors naming a texture the
        file built get that texture's key; other errors get the file name and the time.
        """
        if isinstance(error, SceneFileError) or self.path is None:
            return error
        from_file = from_file or {"samples": True, "size": True}
        message = str(error)
        loc = None
        for key, prefix in (("samples", "samples:"), ("size", "render size:")):
            if message.startswith(prefix):
                if not (from_file.get(key) and key in self.origins):
                    return error  # the caller's value (--samples...), named by the message
                loc, message = self.origins[key], message[len(prefix) :].strip()
        for obj, where in self.origins.get("objects", {}).values():
            label = getattr(obj, "_label", None)
            if loc is None and label is not None and label() != "Texture" and label() in message:
                loc = where
        if loc is not None:
            return scene_file_error(os.fspath(self.path), {}, [(loc, message)])
        at = f" at t = {time:g} s" if time is not None else ""
        attributed = type(error)(f"{os.fspath(self.path)}: while rendering{at}: {message}")
        return attributed


def load_scene(path: str | os.PathLike, *, max_bytes: int | None = MAX_SCENE_FILE_BYTES,
               **gltf_options) -> LoadedScene:  # fmt: skip
    """Read, validate and build the scene file at ``path`` (UTF-8 TOML).

    ``max_bytes`` (default :data:`MAX_SCENE_FILE_BYTES`, 10 MB; None: no limit) refuses
    larger files before reading them. A ``.py`` path is a Python scene script, run and
    loaded by :func:`luciole.io.scene_script.load_script`; a ``.gltf`` or ``.glb`` path is
    a glTF scene (:func:`load_gltf_scene`, which takes ``gltf_options``: ``scene``,
    ``camera``, ``animation``, ``loop``, ``default_lights``; ``max_bytes`` does not apply).
    ``lc.load_scene_file`` is this function.

    >>> loaded = lc.load_scene("examples/exercise5.toml")  # doctest: +SKIP
    >>> loaded.scene, loaded.camera, loaded.size, loaded.duration  # doctest: +SKIP
    (<Scene ...>, <PerspectiveCamera ...>, (1280, 720), 4.0)
    >>> image = loaded.render(time=0.5)  # the file's size, samples and colorspace  # doctest: +SKIP

    Returns
    -------
    LoadedScene
        The scene, its camera, the animation's :attr:`~LoadedScene.duration` and the
        ``[render]`` settings (size, samples, colorspace).

    Raises
    ------
    SceneFileError
        If the file cannot be read, is larger than ``max_bytes``, is not valid TOML, does not
        match the schema, holds a value the API rejects, or names a mesh file that is missing
        or unreadable.
    """
    name = os.fspath(path)
    if Path(name).suffix.lower() == ".py":
        from luciole.io.scene_script import load_script

        return load_script(path)
    if Path(name).suffix.lower() in GLTF_SUFFIXES:
        return load_gltf_scene(path, **gltf_options)
    if gltf_options:
        raise ValidationError(
            f"{name}: {', '.join(sorted(gltf_options))}: options of glTF files (.gltf, .glb), "
            "not of scene files"
        )
    try:
        size = Path(path).stat().st_size
        if max_bytes is not None and size > max_bytes:
            raise SceneFileError(
                f"{name}: the scene file is {size / 1e6:.1f} MB, more than scene files may be "
                f"({max_bytes / 1e6:g} MB: about 30,000 nodes); put large meshes in mesh files "
                "(geometry = {file = ...}), or load it with load_scene(path, max_bytes=None)"
            )
        data = Path(path).read_bytes()
    except FileNotFoundError:
        raise SceneFileError(f"{name}: scene file not found") from None
    except OSError as exc:
        raise SceneFileError(f"{name}: cannot read the scene file ({exc.strerror})") from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise SceneFileError(f"{name}:{line}: not UTF-8 text (TOML files are UTF-8)") from None
    return loads_scene(text, path=path)


#: File suffixes :func:`load_scene` reads as glTF
GLTF_SUFFIXES = (".gltf", ".glb")
#: MSAA samples of a glTF scene rendered through :func:`load_scene` (three.js's viewer
#: antialiases too)
GLTF_SAMPLES = 4


def load_gltf_scene(path: str | os.PathLike, **options) -> LoadedScene:
    """A glTF or GLB file as a :class:`LoadedScene`, rendered as three.js's glTF viewer shows
    it: with its first camera or a default one framing the model, its default size (640
    wide, the camera's aspect), 4x MSAA and sRGB output (glTF colours are linear).

    ``options`` go to :func:`luciole.io.gltf.load_gltf` (``scene``, ``camera``,
    ``animation``, ``loop``, ``default_lights``, ``materials``); the tone mapping is the
    model's (``"neutral"`` with the viewer set-up of a file without lights).

    Raises
    ------
    ResourceError, ValidationError
        As :func:`luciole.io.gltf.load_gltf`, naming the file.
    """
    from luciole.io.gltf import load_gltf

    model = load_gltf(path, **options)
    width, height = model.size
    return LoadedScene(model.scene, model.camera, width, height, GLTF_SAMPLES, Path(path),
                       "srgb", tone_mapping=model.tone_mapping)  # fmt: skip


def loads_scene(text: str, path: str | os.PathLike | None = None) -> LoadedScene:
    """Build a scene from TOML ``text``; ``path`` names it in errors and anchors mesh paths."""
    name = os.fspath(path) if path is not None else "<scene>"
    raw = _parse_toml(text, name)
    _load_extensions()
    spec = _validate(raw, name)
    base_dir = Path(path).resolve().parent if path is not None else Path.cwd()
    context = BuildContext(name, base_dir, raw)
    scene = context.build(spec)
    render = spec.render or schema.RenderSpec()
    width, height = render.size or (render.width or DEFAULT_WIDTH, render.height or DEFAULT_HEIGHT)
    origins: dict = {"objects": context.origins}
    if render.samples is not None:
        origins["samples"] = ("render", "samples")
    if render.size is not None or render.width is not None:
        origins["size"] = ("render", "size" if render.size is not None else "width")
    return LoadedScene(scene, scene.camera, width, height, render.samples or 0,
                       Path(path) if path is not None else None, render.colorspace,
                       origins, render.tone_mapping)  # fmt: skip


_NODE_ENTRY = TypeAdapter(schema.NodeEntry)


def _validate(raw: dict, name: str):
    """The file's model, with nested ``children`` validated one table at a time.

    pydantic validates nested tables recursively, which overflows Python's stack past about
    150 levels; here each node table is validated without its ``children`` (walked with an
    explicit stack) and the tree is put together afterwards, so hierarchies of any depth
    load. All errors of the file are still reported together.
    """
    nodes = raw.get("node")
    if not isinstance(nodes, list):
        return _validate_model(raw, name)
    errors: list[tuple[tuple, str]] = []
    tables: dict[tuple, Any] = {}  # loc -> validated node spec, children not yet attached
    kids: dict[tuple, list[tuple]] = {}  # loc -> locs of its children
    order: list[tuple] = []
    stack = [(("node", i), table) for i, table in reversed(list(enumerate(nodes)))]
    while stack:
        loc, table = stack.pop()
        children = table.get("children") if isinstance(table, dict) else None
        if isinstance(children, list):
            table = {k: v for k, v in table.items() if k != "children"}
            kids[loc] = [(*loc, "children", i) for i in range(len(children))]
            stack.extend(zip(reversed(kids[loc]), reversed(children), strict=True))
        try:
            tables[loc] = _NODE_ENTRY.validate_python(table)
            order.append(loc)
        except PydanticValidationError as exc:
            errors += [((*loc, *e["loc"]), e["msg"]) for e in exc.errors()]
    rest = {k: v for k, v in raw.items() if k != "node"}
    try:
        spec = schema.scene_file_model().model_validate(rest)
    except PydanticValidationError as exc:
        errors = [(tuple(e["loc"]), e["msg"]) for e in exc.errors()] + errors
    if errors:
        raise scene_file_error(name, raw, errors)
    for loc in reversed(order):  # children before their parents
        if loc in kids:
            children = [tables[child] for child in kids[loc]]
            tables[loc] = tables[loc].model_copy(update={"children": children})
    return spec.model_copy(update={"node": [tables[("node", i)] for i in range(len(nodes))]})


def _validate_model(raw: dict, name: str):
    try:
        return schema.scene_file_model().model_validate(raw)
    except PydanticValidationError as exc:
        errors = [(tuple(e["loc"]), e["msg"]) for e in exc.errors()]
        raise scene_file_error(name, raw, errors) from None


def _parse_toml(text: str, name: str) -> dict:
    try:
        return tomllib.loads(text)
    except RecursionError as exc:  # tomli's limits: 1000 key parts, 400 nested levels
        raise SceneFileError(
            f"{name}: invalid TOML: it nests too deep ({exc}); a scene file needs a few levels"
        ) from None
    except tomllib.TOMLDecodeError as exc:
        reason = str(exc)
        where = re.search(r"\s*\(at line (\d+), column (\d+)\)$", reason)
        if where is None:
            raise SceneFileError(f"{name}: invalid TOML: {reason}") from None
        line, column = int(where[1]), int(where[2])
        source = text.splitlines()[line - 1] if line <= len(text.splitlines()) else ""
        raise SceneFileError(
            f"{name}:{line}:{column}: invalid TOML: {reason[: where.start()]}\n"
            f"    {source}\n    {' ' * (column - 1)}^"
        ) from None


@functools.cache
def _load_extensions() -> None:
    for module in EXTENSIONS:
        importlib.import_module(module)
