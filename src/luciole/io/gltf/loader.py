"""``load_gltf``: a glTF 2.0 / GLB file as a luciole scene (hierarchy, meshes, materials,
cameras, lights, animations)."""

from __future__ import annotations

import functools
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from luciole.animation import evaluate_scene
from luciole.errors import ValidationError
from luciole.io.gltf import animations as gltf_animations
from luciole.io.gltf.cameras import build_camera, framing_camera, headlight
from luciole.io.gltf.document import Document
from luciole.io.gltf.lights import build_light, node_light
from luciole.io.gltf.materials import MaterialReader
from luciole.io.gltf.meshes import read_mesh
from luciole.io.gltf.skins import attach_skin, build_skin, default_morph_weights
from luciole.materials import PhongMaterial
from luciole.scene import Camera, Mesh, Node, Scene
from luciole.scene.framing import animation_samples, fit_camera, scene_corners
from luciole.scene.lights import Light

#: the tone mapping of the viewer set-up (files without lights)
VIEWER_TONE_MAPPING = "neutral"
#: three.js's glTF viewer background, #191919, as linear RGB
BACKGROUND = (0.0097, 0.0097, 0.0097)
DEFAULT_WIDTH, DEFAULT_HEIGHT = 640, 480


@dataclass
class GltfScene:
    """What :func:`load_gltf` read.

    Attributes
    ----------
    scene : Scene
        The file's scene: one luciole node per glTF node, parented as in the file. A node
        with exactly one thing on it (a mesh of one primitive, a camera or a light) *is*
        that :class:`Mesh`, :class:`Camera` or light, named after the node; a node with
        several (or a mesh of several primitives) is a :class:`Node` with them as children.
    camera : Camera
        The camera to render with (see :func:`load_gltf`'s ``camera``); also ``scene.camera``.
    nodes : list
        The luciole object of each glTF node, by index (None for nodes of other scenes).
    cameras, lights : list
        The file's cameras and ``KHR_lights_punctual`` lights as placed in the scene, in node
        order (a camera used by two nodes appears twice).
    materials : list of StandardMaterial (or PhongMaterial)
        Each glTF material, by index (meshes share them).
    animations : list of luciole.io.gltf.animations.Animation
        The animations applied: name, duration and tracks.
    size : (int, int)
        A default image size: 640 wide, the height from the camera's aspect ratio.
    tone_mapping : None or "neutral"
        The tone mapping to render with: ``"neutral"`` where :func:`load_gltf` gave the
        file the viewer set-up (no lights, StandardMaterials), else None. Pass it on:
        ``lc.render(model.scene, model.camera, tone_mapping=model.tone_mapping,
        colorspace="srgb")``; ``lc.load_scene`` does.
    path : Path
    """

    scene: Scene
    camera: Camera
    path: Path
    nodes: list = field(default_factory=list)
    cameras: list = field(default_factory=list)
    lights: list = field(default_factory=list)
    materials: list = field(default_factory=list)
    animations: list = field(default_factory=list)
    size: tuple[int, int] = (DEFAULT_WIDTH, DEFAULT_HEIGHT)
    tone_mapping: str | None = None

    @property
    def duration(self) -> float:
        """The longest applied animation, in seconds (0 without animations)."""
        return max((a.duration for a in self.animations), default=0.0)


def load_gltf(
    path: str | os.PathLike,
    *,
    scene: int | str | None = None,
    camera=None,
    animation="all",
    loop: bool = True,
    default_lights: bool = True,
    materials: str = "standard",
) -> GltfScene:
    """Read a ``.gltf`` or ``.glb`` file as a luciole scene.

    Parameters
    ----------
    path : path-like
        The file; ``.bin`` buffers and images are read relative to it.
    scene : int, str or None
        Which of the file's scenes (index or name); None: the file's ``scene``, else its
        first, else every root node.
    camera : None, "default", int or str
        None: the file's first camera (in node order), or the default camera when it has
        none; ``"default"``: always the default camera, placed as three.js's glTF viewer
        frames a model (see :func:`luciole.io.gltf.cameras.framing_camera`); an index into
        :attr:`GltfScene.cameras` or a camera's name.
    animation : "all", None, int or str
        Which animations become tracks: all of them (default), none, or one by index or
        name. (three.js's glTF viewer starts only the first: ``animation=0``.)
    loop : bool, default True
        Every animation repeats, each at its own length, as in three.js; False holds the
        last values.
    default_lights : bool, default True
        For a file without ``KHR_lights_punctual`` lights: add the viewer's default light
        (a directional light from the camera's right-front with a little ambient, a child
        of the camera) so the model is not black. With ``materials="standard"`` such a file
        also gets the viewer's look-dev set-up: ``scene.environment`` =
        :func:`luciole.cube_textures.room` (the image-based light every viewer lights
        assets with) and :attr:`GltfScene.tone_mapping` ``"neutral"`` (Khronos PBR Neutral;
        ``lc.load_scene`` and the CLI render with it, in sRGB).
    materials : {"standard", "phong"}, default "standard"
        ``"standard"``: :class:`~luciole.StandardMaterial`, glTF's metallic-roughness model
        with every core texture (:mod:`luciole.io.gltf.standard_materials`); ``"phong"``:
        the Phong approximation (:func:`luciole.io.gltf.materials.phong_from_pbr`).

    Returns
    -------
    GltfScene

    Raises
    ------
    ResourceError
        The file, a buffer or an image is missing, unreadable or undecodable; the file is
        not glTF 2.0 JSON or GLB.
    ValidationError
        The file's content is wrong (an index out of range, an accessor reading past its
        buffer, a required extension luciole lacks...): the message names the file and the
        JSON path, e.g. ``model.gltf: nodes[3].mesh: index 7 is out of range``.
    """
    doc = Document(path)
    builder = _Builder(doc, materials)
    roots = builder.roots(scene)
    root = Scene(background=BACKGROUND, name=None)
    for index in roots:
        root.add(builder.node(index, f"scenes[{builder.scene_index}].nodes"))
    builder.attach_skins()
    taken: set = set()
    applied = [
        gltf_animations.build_animation(doc, i, builder.objects, taken, loop, builder.morphed)
        for i in gltf_animations.select_animations(doc, animation)
    ]
    chosen, aspect = builder.choose_camera(camera, root)
    if chosen.parent is None:
        root.add(chosen)
    tone_mapping = None
    if default_lights and not builder.lights:
        chosen.add(headlight())
        if builder.materials.kind == "standard":  # the viewers' look-dev set-up
            root.environment = viewer_environment()
            tone_mapping = VIEWER_TONE_MAPPING
    root.camera = chosen
    height = DEFAULT_HEIGHT if aspect is None else max(1, round(DEFAULT_WIDTH / aspect))
    nodes = [builder.objects.get(i) for i in range(len(doc.gltf.nodes or []))]
    materials = [
        builder.materials.material(i, "materials").material
        for i in range(len(doc.gltf.materials or []))
    ]
    return GltfScene(
        root,
        chosen,
        doc.path,
        nodes,
        builder.cameras,
        builder.lights,
        materials,
        applied,
        (DEFAULT_WIDTH, height),
        tone_mapping,
    )


@functools.cache
def viewer_environment():
    """The room environment of files without lights (one cube per process: it is data)."""
    from luciole.cube_textures import room

    return room()


class _Builder:
    """Creates the luciole objects of one document, each glTF node once."""

    def __init__(self, doc: Document, materials: str = "standard"):
        self.doc = doc
        self.materials = MaterialReader(doc, materials)
        self.objects: dict[int, Node] = {}
        self.cameras: list[Camera] = []
        self.lights: list[Light] = []
        self._aspects: dict[int, float | None] = {}
        self._camera_names: dict[int, str | None] = {}
        self._meshes: dict[int, list] = {}
        self._flat_materials: dict[int, PhongMaterial] = {}
        self._skinned: list[tuple[int, int, list]] = []  # (node, skin, its meshes)
        self.morphed: dict[int, list] = {}  # node -> its meshes with morph targets
        self.scene_index = None

    def roots(self, which) -> list[int]:
        doc = self.doc
        scenes = doc.gltf.scenes or []
        if which is None:
            index = doc.gltf.scene if doc.gltf.scene is not None else (0 if scenes else None)
        elif isinstance(which, str):
            names = [s.name for s in scenes]
            if which not in names:
                known = ", ".join(repr(n) for n in names if n) or "none with a name"
                raise doc.error("scenes", f"no scene named {which!r} (the file has: {known})")
            index = names.index(which)
        else:
            index = which
        if index is None:  # no scenes: every node that is nobody's child
            children = {c for n in doc.gltf.nodes or [] for c in n.children or []}
            self.scene_index = "-"
            return [i for i in range(len(doc.gltf.nodes or [])) if i not in children]
        spec = doc.item("scenes", index, "scene")
        self.scene_index = index
        return list(spec.nodes or [])

    def node(self, index, where: str) -> Node:
        """The luciole object for ``nodes[index]`` and its subtree."""
        doc = self.doc
        doc.item("nodes", index, where)
        top = None
        stack = [(index, None, where)]
        while stack:
            i, parent, here = stack.pop()
            spec = doc.item("nodes", i, here)
            if i in self.objects:
                raise doc.error(
                    here,
                    f"nodes[{i}] appears twice in the hierarchy (a node has "
                    "one parent, and no node is its own ancestor)",
                )
            obj = self._object(i, spec)
            self.objects[i] = obj
            if parent is None:
                top = obj
            else:
                parent.add(obj)
            children = spec.children or []
            stack.extend((c, obj, f"nodes[{i}].children") for c in reversed(children))
        return top

    def _object(self, i: int, spec) -> Node:
        doc, where = self.doc, f"nodes[{i}]"
        parts: list[Node] = []
        if spec.mesh is not None:
            for primitive in self._mesh(spec.mesh, f"{where}.mesh"):
                mapped = self.materials.material(
                    primitive.material, f"meshes[{spec.mesh}].primitives"
                )
                material = mapped.material
                if material.normal_map is not None and not primitive.geometry.has_uvs:
                    material = self._without_normal_map(material, spec.mesh)
                mesh = Mesh(primitive.geometry, material, name=primitive.geometry.name)
                mesh.visible = mapped.visible
                parts.append(mesh)
            meshes = list(parts)
            mesh_spec = doc.item("meshes", spec.mesh, f"{where}.mesh")
            default_morph_weights(doc, spec, mesh_spec, meshes, where)
            morphed = [m for m in meshes if m.geometry.morph_target_count]
            if morphed:
                self.morphed[i] = morphed
            if spec.skin is not None:
                self._skinned.append((i, spec.skin, meshes))
        elif spec.skin is not None:
            doc.warn(f"{where}.skin", "a skin on a node without a mesh is ignored")
        if spec.camera is not None:
            camera, aspect = build_camera(doc, spec.camera, f"{where}.camera")
            self._aspects[id(camera)] = aspect
            self._camera_names[id(camera)] = camera.name  # the node's name may replace it
            self.cameras.append(camera)
            parts.append(camera)
        light = node_light(doc, spec, where)
        if light is not None:
            parts.append(build_light(doc, light))
            self.lights.append(parts[-1])
        if len(parts) == 1:
            obj = parts[0]
            obj.name = spec.name or obj.name
        else:
            obj = Node(spec.name)
            if parts:
                obj.add(*parts)
        _place(doc, obj, spec, where)
        return obj

    def attach_skins(self) -> None:
        """Skins once every node exists (joints are nodes anywhere in the scene)."""
        skins: dict[int, object] = {}
        for node, index, meshes in self._skinned:
            where = f"nodes[{node}].skin"
            if index not in skins:
                skins[index] = build_skin(self.doc, index, self.objects, where)
            attach_skin(self.doc, skins[index], meshes, where)

    def _without_normal_map(self, material, mesh: int):
        """A copy of ``material`` without its normal map, for primitives without uvs."""
        key = id(material)
        if key not in self._flat_materials:
            self.doc.warn(
                f"meshes[{mesh}]",
                f"material {material.name!r} has a normalTexture "
                "but the primitive has no TEXCOORD_0: drawn without the normal map",
            )
            self._flat_materials[key] = material.copy(normal_map=None)
        return self._flat_materials[key]

    def _mesh(self, index, where):
        if index not in self._meshes:
            self._meshes[index] = read_mesh(self.doc, index, where)
        return self._meshes[index]

    def choose_camera(self, which, root: Scene) -> tuple[Camera, float | None]:
        doc = self.doc
        if which is None and self.cameras:
            which = 0
        if which is None or which == "default":
            return _default_camera(root), None
        if isinstance(which, str):
            named = [c for c in self.cameras if which in (c.name, self._camera_names.get(id(c)))]
            if not named:
                known = ", ".join(repr(c.name) for c in self.cameras if c.name) or "none named"
                raise doc.error("cameras", f"no camera named {which!r} in the scene ({known})")
            chosen = named[0]
        elif isinstance(which, int) and not isinstance(which, bool):
            if not 0 <= which < len(self.cameras):
                raise doc.error(
                    "cameras", f"no camera {which}: the scene places {len(self.cameras)}"
                )
            chosen = self.cameras[which]
        else:
            raise ValidationError(
                f"camera: expected None, 'default', an index or a name, got {which!r}"
            )
        return chosen, self._aspects.get(id(chosen))


def _place(doc: Document, obj: Node, spec, where: str) -> None:
    """Give ``obj`` the node's ``matrix`` or ``translation`` / ``rotation`` / ``scale``."""
    try:
        if spec.matrix is not None:
            values = np.asarray(spec.matrix, np.float64)
            if values.shape != (16,):
                raise ValidationError(f"expected 16 numbers, got {spec.matrix!r}")
            obj.matrix = values.reshape(4, 4).T  # glTF stores matrices column by column
            return
        if spec.translation is not None:
            obj.translation = spec.translation
        if spec.rotation is not None:
            obj.rotation = spec.rotation
        if spec.scale is not None:
            obj.scale = gltf_animations._nonzero_scale(np.asarray(spec.scale, np.float64))
    except (ValidationError, TypeError, ValueError) as exc:
        key = "matrix" if spec.matrix is not None else "translation/rotation/scale"
        raise doc.error(f"{where}.{key}", str(exc)) from None


def _default_camera(root: Scene) -> Camera:
    """three.js's viewer camera for the box around every mesh over the whole animation
    (:func:`luciole.scene.framing.scene_corners` at the times
    :func:`~luciole.scene.framing.animation_samples` spreads over it, as ``lc.show``
    frames). For an animated file, where that placement leaves part of the animated extent
    outside the default image, the camera backs off along the same direction until all of
    it is in view (:func:`~luciole.scene.framing.fit_camera`); a still file keeps three.js's
    placement exactly (which may crop a corner). The scene is left at time 0."""
    times = animation_samples(root)
    points = scene_corners(root, times)
    if times is not None:
        evaluate_scene(root, 0.0)
    if not len(points):
        return framing_camera(np.zeros(3), 2.0)
    low, high = points.min(axis=0), points.max(axis=0)
    center, size = (low + high) / 2.0, float(np.linalg.norm(high - low))
    camera = framing_camera(center, size)
    if times is None:
        return camera
    aspect = DEFAULT_WIDTH / DEFAULT_HEIGHT
    clip = (
        np.column_stack([points, np.ones(len(points))])
        @ (camera.projection_matrix(aspect) @ camera.view_matrix).T
    )
    inside = np.all(clip[:, 3] > 0) and np.all(np.abs(clip[:, :3]) <= clip[:, 3:])
    if not inside:
        direction = camera.world_position - center
        fit_camera(camera, points, aspect, direction=direction)
        camera.set_clip(min(camera.near, size / 100.0), max(camera.far, size * 100.0))
    return camera


__all__ = ["GltfScene", "PhongMaterial", "load_gltf"]
