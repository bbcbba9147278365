"""Flatten a scene once per frame into pure data the GL passes consume."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from luciole.errors import ValidationError
from luciole.lights import Light
from luciole.render import visibility
from luciole.render.batching import DrawBatch, build_batches, instance_records
from luciole.render.light_packing import PackedLights, pack_lights
from luciole.render.programs import material_program
from luciole.render.shadow_planning import SceneMeshes
from luciole.scene.camera import Camera
from luciole.scene.mesh import Mesh
from luciole.scene.scene import Scene


@dataclass
class DrawItem:
    """One visible mesh: its world matrix (geometry transform included), normal matrix, the
    view depth of its bounding sphere's centre, the GL face to cull (``"back"``, ``"front"``
    or ``None``) and whether its matrix mirrors (turns the winding over)."""

    mesh: Mesh
    model: np.ndarray
    normal_matrix: np.ndarray
    depth: float = 0.0
    cull: str | None = None
    mirrored: bool = False


@dataclass
class FrameState:
    """Everything a frame needs, in world space, computed once (no GL)."""

    scene: Scene
    camera: Camera
    view: np.ndarray
    projection: np.ndarray
    camera_position: np.ndarray
    background: np.ndarray
    draw_items: list[DrawItem]
    lights: PackedLights
    light_objects: list = field(default_factory=list)
    batches: list[DrawBatch] = field(default_factory=list)
    culled_count: int = 0  # meshes outside the view frustum, not drawn
    #: every drawable mesh, culled or not (shadow casters), when a light casts shadows
    scene_meshes: SceneMeshes | None = None
    #: ``scene.environment``: the cube reflected by materials that have none of their own
    environment: object = None

    @property
    def view_projection(self) -> np.ndarray:
        return self.projection @ self.view

    @property
    def triangle_count(self) -> int:
        return sum(batch.count * batch.geometry.triangle_count for batch in self.batches)


def build_frame_state(
    scene: Scene,
    camera: Camera | None,
    aspect: float,
    *,
    frustum_culling: bool = True,
    instancing: bool = True,
    sort_objects: bool = True,
) -> FrameState:
    """World matrices, visible draw items, their batches and packed lights of ``scene``.

    ``frustum_culling=False`` keeps meshes outside the view; ``instancing=False`` gives
    every mesh a batch of its own (both for comparisons: the pictures are the same);
    ``sort_objects=False`` draws in the scene's order (see :func:`build_batches`).
    """
    if not isinstance(scene, Scene):
        raise ValidationError(f"render: expected a luciole Scene, got {type(scene).__name__}")
    camera = camera if camera is not None else scene.camera
    if camera is None:
        raise ValidationError("render: no camera given and the scene has no scene.camera")
    if not isinstance(camera, Camera):
        raise ValidationError(f"render: expected a Camera, got {type(camera).__name__}")
    meshes, models, lights = _walk(scene)
    view = camera.view_matrix
    projection = camera.projection_matrix(aspect)
    eye = camera.world_position
    items, records, culled, everything = _visible_items(
        meshes, models, view, projection @ view, eye, frustum_culling
    )
    shadowed = any(light.cast_shadow for light in lights)
    _check_texture_coordinates(items)
    batches = build_batches(
        items, records, material_program, instancing=instancing, sort=sort_objects
    )
    return FrameState(
        scene=scene,
        camera=camera,
        view=view,
        projection=projection,
        camera_position=eye,
        background=scene.background,
        draw_items=items,
        lights=pack_lights(lights),
        light_objects=lights,
        batches=batches,
        culled_count=culled,
        scene_meshes=everything if shadowed else None,
        environment=scene.environment,
    )


def _check_texture_coordinates(items: list[DrawItem]) -> None:
    """A normal map is read at the mesh's uvs, in the frame of its tangents: refuse meshes
    without texture coordinates rather than draw a map smeared from one texel."""
    checked: set[tuple[int, int]] = set()
    for item in items:
        mesh = item.mesh
        if not getattr(mesh.material, "uses_tangents", False):
            continue
        key = (id(mesh.material), id(mesh.geometry))
        if key in checked:
            continue
        checked.add(key)
        if not mesh.geometry.has_uvs:
            label = f"mesh {mesh.name!r}" if mesh.name else "a mesh"
            raise ValidationError(
                f"{label}: its material has a normal_map but its geometry "
                f"{mesh.geometry!r} has no texture coordinates (uvs), so the map has nowhere "
                "to be read; give the geometry uvs or remove the normal map"
            )


def _walk(scene: Scene) -> tuple[list[Mesh], list[np.ndarray], list[Light]]:
    """The visible meshes with triangles and their model matrices, and the lights of
    :meth:`Scene.lights`, in scene order.

    One pass, parents before children, each world matrix computed once; identity transforms
    (the scene root, most geometry transforms) cost no multiplication.
    """
    meshes, models, lights = [], [], []
    stack: list = [(scene, None)]
    while stack:
        node, parent_world = stack.pop()
        if not node.visible:
            continue
        local = node.transform.composed_or_none()
        if local is None:
            world = parent_world
        else:
            world = local if parent_world is None else parent_world @ local
        if isinstance(node, Mesh) and len(node.geometry.indices):
            shape = node.geometry_transform.composed_or_none()
            model = world if shape is None else (shape if world is None else world @ shape)
            meshes.append(node)
            models.append(_IDENTITY if model is None else model)
        elif isinstance(node, Light) and node.enabled:
            lights.append(node)
        children = node.children
        if children:
            stack.extend((child, world) for child in reversed(children))
    return meshes, models, lights


_IDENTITY = np.eye(4)


def _visible_items(meshes: list[Mesh], models: list, view: np.ndarray,
                   view_projection: np.ndarray, eye: np.ndarray,
                   frustum_culling: bool):  # fmt: skip
    """The draw items of the meshes the camera may see, their instance records, how many
    meshes were culled, and every mesh with its matrix and bounding sphere."""
    if not meshes:
        empty = SceneMeshes([], np.empty((0, 4, 4)), np.empty((0, 3)), np.empty(0))
        return [], instance_records(np.empty((0, 4, 4)), np.empty((0, 3, 3))), 0, empty
    models = np.stack(models)
    # Normal matrices (inverse transposes) in one batched inversion, not one call per mesh.
    normals = np.linalg.inv(models[:, :3, :3]).transpose(0, 2, 1)
    geometries = [mesh.geometry for mesh in meshes]
    spheres = {id(g): g.bounding_sphere for g in geometries}  # once per shared geometry
    centres, radii = visibility.world_spheres(
        models,
        np.array([spheres[id(g)][0] for g in geometries]),
        np.array([spheres[id(g)][1] for g in geometries]),
    )
    keep = np.ones(len(meshes), bool)
    if frustum_culling:
        keep = visibility.in_frustum(visibility.frustum_planes(view_projection), centres, radii)
        # Hull outlines reach a few pixels past the mesh: outlined meshes are never culled.
        keep |= np.array([getattr(mesh, "outline", None) is not None for mesh in meshes])
    outside = visibility.camera_outside(
        eye, visibility.near_reach(view_projection, eye), centres, radii
    ).tolist()
    depths = (-(centres @ view[2, :3] + view[2, 3])).tolist()
    mirrored = (np.linalg.det(models[:, :3, :3]) < 0.0).tolist()
    kept = np.flatnonzero(keep)
    items = []
    for index in kept.tolist():
        mesh = meshes[index]
        side = getattr(mesh.material, "side", None)
        # Closedness is only needed (and detected on first use) for the automatic side.
        closed = side is None and outside[index] and geometries[index].closed
        cull = visibility.cull_faces(side, closed, outside[index])
        items.append(DrawItem(mesh, models[index], normals[index], depths[index], cull,
                              mirrored[index]))  # fmt: skip
    records = instance_records(models[kept], normals[kept])
    everything = SceneMeshes(meshes, models, centres, radii)
    return items, records, int(len(meshes) - len(kept)), everything
