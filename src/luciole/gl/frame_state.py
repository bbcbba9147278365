"""Flatten a scene once per frame into pure data the GL passes consume."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from luciole.errors import ValidationError
from luciole.gl.light_packing import PackedLights, pack_lights
from luciole.scene.camera import Camera
from luciole.scene.mesh import Mesh
from luciole.scene.scene import Scene


@dataclass
class DrawItem:
    """One mesh to draw: its world matrix (geometry transform included) and normal matrix."""

    mesh: Mesh
    model: np.ndarray
    normal_matrix: np.ndarray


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

    @property
    def view_projection(self) -> np.ndarray:
        return self.projection @ self.view

    @property
    def triangle_count(self) -> int:
        return sum(item.mesh.geometry.triangle_count for item in self.draw_items)


def build_frame_state(scene: Scene, camera: Camera | None, aspect: float) -> FrameState:
    """World matrices, draw items and packed lights of ``scene`` seen by ``camera``."""
    if not isinstance(scene, Scene):
        raise ValidationError(f"render: expected a luciole Scene, got {type(scene).__name__}")
    camera = camera if camera is not None else scene.camera
    if camera is None:
        raise ValidationError("render: no camera given and the scene has no scene.camera")
    if not isinstance(camera, Camera):
        raise ValidationError(f"render: expected a Camera, got {type(camera).__name__}")
    meshes, models = [], []
    stack = [(scene, np.eye(4))]
    while stack:  # one pass, parents before children: each world matrix computed once
        node, parent_world = stack.pop()
        if not node.visible:
            continue
        world = parent_world @ node.transform.matrix
        if isinstance(node, Mesh) and node.geometry.triangle_count:
            meshes.append(node)
            models.append(world @ node.geometry_transform.matrix)
        stack.extend((child, world) for child in reversed(node.children))
    # Normal matrices (inverse transposes) in one batched inversion, not one call per mesh.
    normals = np.linalg.inv(np.stack(models)[:, :3, :3]).transpose(0, 2, 1) if models else []
    items = [DrawItem(*drawn) for drawn in zip(meshes, models, normals, strict=True)]
    lights = scene.lights()
    view = camera.view_matrix
    return FrameState(
        scene=scene,
        camera=camera,
        view=view,
        projection=camera.projection_matrix(aspect),
        camera_position=camera.world_position,
        background=scene.background,
        draw_items=items,
        lights=pack_lights(lights),
        light_objects=lights,
    )
