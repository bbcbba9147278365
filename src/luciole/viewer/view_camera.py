"""The viewer's own camera: a free-standing copy of the scene's camera that it may move."""

from __future__ import annotations

from luciole.scene.camera import Camera, OrthographicCamera, PerspectiveCamera
from luciole.viewer.controllers import apply_pose, pose_from_camera


def mirror_camera(source: Camera, target: Camera | None = None) -> Camera:
    """A free-standing camera with ``source``'s projection and world pose (a new one, or
    ``target`` updated), so the viewer can move its own copy without touching the scene."""
    if target is None or type(target) is not type(source):
        if isinstance(source, OrthographicCamera):
            target = OrthographicCamera(height=source.height, position=(0, 0, 1))
        else:
            target = PerspectiveCamera(position=(0, 0, 1))
    target.set_clip(source.near, source.far)
    target.aspect = source.aspect
    if isinstance(source, PerspectiveCamera):
        target.fov = source.fov
    elif isinstance(source, OrthographicCamera):
        target.height = source.height
    apply_pose(target, *pose_from_camera(source))
    return target
