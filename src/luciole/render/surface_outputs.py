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
``id``       (H, W) uint32                ``object_id`` of the nearest surface, point or
                                          line (``0``)
``position`` (H, W, 3) float32            world-space position of the surface (``nan``)
``instance`` (H, W) int32                 index of the :class:`~luciole.InstancedMesh`
                                          instance, dynamics particle, point (an
                                          emitter's particle number) or Lines segment
                                          covering the pixel (``-1``, and on other
                                          meshes and sprites)
============ ============================ ==================================================

The data outputs are one extra single-sampled draw of the frame's surfaces (the same batches,
culling and rasterization as the image) into float32 targets, so with MSAA every value is the
surface at the pixel's centre, never an average across a silhouette (the colour is the
multisampled image). They ignore post effects (outlines, fog, the underwater look, custom
passes) and the colorspace: they describe the geometry, not the picture. The world position
is interpolated in float32 on the GPU; depth is computed from it in float64.

Points, emitters, sprites and lines are in them too (:mod:`luciole.render.node_items`),
translucent and additive ones included (as transparent meshes are). They are flat quads
facing the camera, so their ``position`` is the point of that quad under the pixel's centre
(a point's ``depth`` is its centre's; a line's follows the segment), and their ``normal`` is
the quad's: the unit vector back along the view axis, towards the camera. (three.js and
pygfx give a picked point no normal at all; a quad's normal keeps the output a unit vector
wherever something is drawn.) A point's shape (circles), its sprite's transparent texels
and points of alpha 0 are not there.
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


def object_id_table(frame, extras=None) -> np.ndarray:
    """uint32 lookup from draw-item index + 1 to ``object_id`` (entry 0: background): the
    meshes' items, then ``extras``' nodes (:class:`~luciole.render.node_items.NodeItems`)."""
    ids = [0] + [item.mesh.object_id for item in frame.draw_items]
    if extras is not None:
        ids += [node.object_id for node in extras.nodes]
    return np.array(ids, np.uint32)


def view_depth(position: np.ndarray, view: np.ndarray) -> np.ndarray:
    """Distance along the view axis (view-space ``-z``) of world points (..., 3), in float64."""
    row = -np.asarray(view, np.float64)[2]
    x, y, z = (position[..., k].astype(np.float64) for k in range(3))
    return x * row[0] + y * row[1] + z * row[2] + row[3]  # elementwise: no (N, 3) copies


def data_outputs(names, position: np.ndarray, normal: np.ndarray, frame, extras=None) -> dict:
    """The data outputs among ``names`` from the data targets
    (:mod:`luciole.gl.passes.surface_data`): ``position`` and ``normal`` (H, W, 4) float32,
    the draw item in ``position``'s ``w`` (-1 where no surface is; the targets are cleared to
    (0, 0, 0, -1)); ``extras`` the frame's node items after the meshes'."""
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
            result[name] = object_id_table(frame, extras)[item + 1]
        elif name == "position":
            result[name] = np.where(covered[..., None], position[..., :3], np.float32(np.nan))
        elif name == "instance":
            result[name] = instance_output(frame, item, normal[..., 3], extras)
    return result


def instanced_items(frame, extras=None) -> np.ndarray:
    """bool lookup from draw-item index + 1: the item is an InstancedMesh or a node item
    (entry 0: no)."""
    flags = [False] + [getattr(item, "instances", None) is not None for item in frame.draw_items]
    if extras is not None:
        flags += [True] * len(extras.nodes)
    return np.array(flags, bool)


def instance_output(frame, item: np.ndarray, written: np.ndarray, extras=None) -> np.ndarray:
    """The ``instance`` output from the draw items and the index + 1 the GPU wrote."""
    raw = np.rint(written).astype(np.int32) - 1
    result = np.where(instanced_items(frame, extras)[item + 1], raw, -1)
    if extras is not None:
        first = len(frame.draw_items)
        for k in (np.unique(item[item >= first]) - first).tolist():
            where = item == first + k
            result[where] = extras.element_indices(k, raw[where])
    return result


@dataclass(frozen=True)
class Pick:
    """What :meth:`luciole.Renderer.pick` found under a pixel.

    Attributes
    ----------
    mesh : Mesh or node
        The mesh whose surface covers the pixel's centre, or the Points, ParticleEmitter,
        Sprite, Lines or :class:`~luciole.dynamics.DynamicSystem` drawn there (also
        :attr:`node`).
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
        the point's index (an emitter's particle number), the segment's of a Lines, the
        particle's of a DynamicSystem, as in the ``instance`` output; None otherwise.
    """

    mesh: object
    position: np.ndarray
    normal: np.ndarray
    depth: float
    object_id: int
    pixel: tuple[int, int]
    instance: int | None = None

    @property
    def node(self):
        """The node hit (:attr:`mesh`, by a name that fits points and lines too)."""
        return self.mesh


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


def pick_result(frame, pixel, position: np.ndarray, normal: np.ndarray,
                extras=None) -> Pick | None:  # fmt: skip
    """The :class:`Pick` of one pixel from its (4,) data-target values (None: background)."""
    item = int(np.rint(position[3]))
    if item < 0:
        return None
    point = position[:3].astype(np.float64)
    depth = float(view_depth(point[None], frame.view)[0])
    object_id = int(object_id_table(frame, extras)[item + 1])
    instance = int(instance_output(frame, np.array([item]), normal[3:4], extras)[0])
    if item >= len(frame.draw_items):
        node = extras.nodes[item - len(frame.draw_items)]
    else:
        mesh = frame.draw_items[item].mesh
        node = getattr(mesh, "drawn_for", mesh)  # a dynamic system's spheres: the system
    return Pick(node, point, normal[:3].astype(np.float64), depth, object_id, pixel,
                instance if instance >= 0 else None)  # fmt: skip
