"""Outputs beyond colour: depth, normal, object id and world position of every pixel.

``Renderer.render(scene, camera, outputs=("color", "depth", "normal", "id"))`` returns a dict
of arrays, row 0 at the top like the image:

============ ============================ ==================================================
name         array                        value (background)
============ ============================ ==================================================
``color``    (H, W, 3) uint8              the image ``render`` returns without ``outputs``
``depth``    (H, W) float32               distance along the camera's view axis, in scene
                                          units (metres): view-space ``-z``, not the ray
                                          length and not the depth buffer (``inf``)
``normal``   (H, W, 3) float32            world-space unit normal the surface is shaded
                                          with, turned towards the camera on back faces
                                          (``0, 0, 0``)
``id``       (H, W) uint32                ``mesh.object_id`` of the nearest surface (``0``)
``position`` (H, W, 3) float32            world-space position of the surface (``nan``)
``instance`` (H, W) int32                 index of the :class:`~luciole.InstancedMesh`
                                          instance covering the pixel (``-1``, and on
                                          other meshes)
============ ============================ ==================================================

The data outputs are one extra single-sampled draw of the frame's surfaces (the same batches,
culling and rasterization as the image) into float32 targets, so with MSAA every value is the
surface at the pixel's centre, never an average across a silhouette (the colour is the
multisampled image). They ignore post effects (outlines, fog, the underwater look, custom
passes) and the colorspace: they describe the geometry, not the picture. The world position
is interpolated in float32 on the GPU; depth is computed from it in float64.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from luciole.errors import ValidationError

#: every output name ``outputs=`` accepts
OUTPUT_NAMES = ("color", "depth", "normal", "id", "position", "instance")
#: depth of a pixel no surface covers
BACKGROUND_DEPTH = np.float32(np.inf)


def check_outputs(outputs) -> tuple[str, ...]:
    """``outputs`` (names, or one string ``"depth,normal"``) as a tuple of known names.

    Raises
    ------
    ValidationError
        For an unknown or repeated name, or no name at all.
    """
    if isinstance(outputs, str):
        names = tuple(part.strip() for part in outputs.split(","))
    else:
        try:
            names = tuple(outputs)
        except TypeError:
            raise ValidationError(
                f"outputs: expected names among {', '.join(OUTPUT_NAMES)}, got {outputs!r}"
            ) from None
    if not names:
        raise ValidationError(f"outputs: expected at least one of {', '.join(OUTPUT_NAMES)}")
    for name in names:
        if name not in OUTPUT_NAMES:
            raise ValidationError(
                f"outputs: unknown output {name!r} (expected {', '.join(OUTPUT_NAMES)})"
            )
    repeated = sorted({name for name in names if names.count(name) > 1})
    if repeated:
        raise ValidationError(f"outputs: {', '.join(repeated)} asked for twice")
    return names


def object_id_table(frame) -> np.ndarray:
    """uint32 lookup from draw-item index + 1 to ``mesh.object_id`` (entry 0: background)."""
    ids = [0] + [item.mesh.object_id for item in frame.draw_items]
    return np.array(ids, np.uint32)


def view_depth(position: np.ndarray, view: np.ndarray) -> np.ndarray:
    """Distance along the view axis (view-space ``-z``) of world points (..., 3), in float64."""
    row = -np.asarray(view, np.float64)[2]
    x, y, z = (position[..., k].astype(np.float64) for k in range(3))
    return x * row[0] + y * row[1] + z * row[2] + row[3]  # elementwise: no (N, 3) copies


def data_outputs(names, position: np.ndarray, normal: np.ndarray, frame) -> dict:
    """The data outputs among ``names`` from the data targets
    (:mod:`luciole.gl.passes.surface_data`): ``position`` and ``normal`` (H, W, 4) float32,
    the draw item in ``position``'s ``w`` (-1 where no surface is; the targets are cleared to
    (0, 0, 0, -1))."""
    item = position[..., 3].astype(np.int32)  # exact: whole numbers written as floats
    covered = item >= 0
    result = {}
    for name in names:
        if name == "depth":
            depth = view_depth(position, frame.view).astype(np.float32)
            result[name] = np.where(covered, depth, BACKGROUND_DEPTH)
        elif name == "normal":
            result[name] = np.ascontiguousarray(normal[..., :3])  # cleared to 0 off surfaces
        elif name == "id":
            result[name] = object_id_table(frame)[item + 1]
        elif name == "position":
            result[name] = np.where(covered[..., None], position[..., :3], np.float32(np.nan))
        elif name == "instance":
            result[name] = np.where(instanced_items(frame)[item + 1],
                                    np.rint(normal[..., 3]).astype(np.int32) - 1, -1)  # fmt: skip
    return result


def instanced_items(frame) -> np.ndarray:
    """bool lookup from draw-item index + 1: the item is an InstancedMesh (entry 0: no)."""
    flags = [False] + [getattr(item, "instances", None) is not None for item in frame.draw_items]
    return np.array(flags, bool)


@dataclass(frozen=True)
class Pick:
    """What :meth:`luciole.Renderer.pick` found under a pixel.

    Attributes
    ----------
    mesh : Mesh
        The mesh whose surface covers the pixel's centre.
    position : (3,) float64
        World-space point of that surface at the pixel's centre.
    normal : (3,) float64
        World-space unit normal there (as shaded, facing the camera).
    depth : float
        Distance along the view axis, as in the ``depth`` output.
    object_id : int
        ``mesh.object_id`` when the frame was drawn, as in the ``id`` output.
    pixel : (int, int)
        ``(x, y)``: column from the left, row from the top.
    instance : int or None
        The instance under the pixel when ``mesh`` is an :class:`~luciole.InstancedMesh`,
        as in the ``instance`` output; None for other meshes.
    """

    mesh: object
    position: np.ndarray
    normal: np.ndarray
    depth: float
    object_id: int
    pixel: tuple[int, int]
    instance: int | None = None


def check_pixel(x, y, size: tuple[int, int]) -> tuple[int, int]:
    """``(x, y)`` as whole pixel indices inside an image of ``size`` (width, height)."""
    width, height = size
    picked = []
    for name, value, limit in (("x", x, width), ("y", y, height)):
        try:
            index = int(np.floor(value))
        except (TypeError, ValueError, OverflowError):
            raise ValidationError(f"pick: {name} must be a number, got {value!r}") from None
        if not 0 <= index < limit:
            raise ValidationError(
                f"pick: {name} = {value!r} is outside the {width} x {height} image "
                f"(x is 0 to {width - 1} from the left, y 0 to {height - 1} from the top)"
            )
        picked.append(index)
    return picked[0], picked[1]


def pick_result(frame, pixel, position: np.ndarray, normal: np.ndarray) -> Pick | None:
    """The :class:`Pick` of one pixel from its (4,) data-target values (None: background)."""
    item = int(np.rint(position[3]))
    if item < 0:
        return None
    draw_item = frame.draw_items[item]
    point = position[:3].astype(np.float64)
    depth = float(view_depth(point[None], frame.view)[0])
    instance = None
    if getattr(draw_item, "instances", None) is not None:
        instance = int(np.rint(normal[3])) - 1
    return Pick(draw_item.mesh, point, normal[:3].astype(np.float64), depth,
                int(object_id_table(frame)[item + 1]), pixel, instance)  # fmt: skip
