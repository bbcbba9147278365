"""Which shadow casters are moving, and what a view's static layer holds (no GL).

Unreal's shadow-map caching for movable lights: when a light is still but some of its
casters move, the map is the depth of the still (static) casters, drawn once and kept, plus
the moving casters drawn over it every frame. The depth test keeps the nearest depth whatever
the order, so the map is the one a full redraw gives, bit for bit.

A caster is *moving* when its content (geometry version, instances, world matrix, skin and
morph state) changed in one of the last :data:`STILL_FRAMES` shadow updates, or when it or
one of its ancestors has a transform track (an animated node moves from its first frame on,
so its still neighbours get a static layer at once). Everything else is static. A caster that
stops moving becomes static again after :data:`STILL_FRAMES` updates (one redraw of the
static layer then takes it in).

:class:`CasterMotion` keeps that history; :func:`static_signature` is what a view's static
layer depends on (its volume and its static casters' content).
"""

from __future__ import annotations

import numpy as np

from luciole.render.surface_variants import deformation_signature, is_deformed

#: updates a caster must stay unchanged before it is static again
STILL_FRAMES = 8
#: track properties that move a node (and the meshes below it)
MOVING_PROPERTIES = frozenset({
    "translation", "rotation", "scale",
    "geometry_translation", "geometry_rotation", "geometry_scale",
})  # fmt: skip


def caster_content(mesh, model: np.ndarray) -> bytes:
    """What one caster's depth depends on: its geometry and instances, its world matrix and
    (skinned or morphed) its deformation."""
    parts = [
        np.array(
            [mesh.geometry.id, mesh.geometry.version, getattr(mesh, "instance_version", 0)],
            np.int64,
        ).tobytes(),  # fmt: skip
        np.asarray(model, np.float32).tobytes(),
    ]
    if is_deformed(mesh):
        parts.append(deformation_signature(mesh))
    return b"".join(parts)


def animated(node) -> bool:
    """Whether ``node`` or one of its ancestors has a track that moves it."""
    while node is not None:
        tracks = node.__dict__.get("_animation_tracks")
        if tracks and any(track.property in MOVING_PROPERTIES for track in tracks.values()):
            return True
        node = getattr(node, "parent", None)
    return False


class CasterMotion:
    """The moving/static history of the casters of one renderer's shadow maps.

    Call :meth:`begin_frame` once per shadow update, then :meth:`moving` for the casters
    of the views being redrawn.
    """

    def __init__(self, still_frames: int = STILL_FRAMES):
        self.still_frames = still_frames
        self.frame = 0
        # id(mesh) -> [mesh, content, frame of the last change, frame last seen]
        self._entries: dict[int, list] = {}
        self._frame_moving: dict[int, bool] = {}

    def begin_frame(self) -> None:
        self.frame += 1
        self._frame_moving = {}
        if self.frame % 64 == 0:  # forget the meshes not seen for a while
            old = self.frame - 64
            self._entries = {k: e for k, e in self._entries.items() if e[3] > old}

    def moving(self, casters: np.ndarray, scene) -> np.ndarray:
        """A bool per caster (indices into ``scene``, a SceneMeshes): True where moving."""
        result = np.zeros(len(casters), bool)
        for k, index in enumerate(casters.tolist()):
            mesh = scene.meshes[index]
            known = self._frame_moving.get(id(mesh))
            if known is None:
                known = self._frame_moving[id(mesh)] = self._classify(mesh, scene.models[index])
            result[k] = known
        return result

    def _classify(self, mesh, model) -> bool:
        content = caster_content(mesh, model)
        entry = self._entries.get(id(mesh))
        if entry is None or entry[0] is not mesh:
            # First seen: static, unless a track moves it.
            changed = -self.still_frames
            entry = self._entries[id(mesh)] = [mesh, content, changed, self.frame]
        elif entry[1] != content:
            entry[1], entry[2] = content, self.frame
        entry[3] = self.frame
        return self.frame - entry[2] < self.still_frames or animated(mesh)


def static_signature(view_key: bytes, casters: np.ndarray, moving: np.ndarray, scene) -> bytes:
    """What the static layer of a view holds: its volume and its static casters' content."""
    parts = [view_key]
    for index in casters[~moving].tolist():
        parts.append(np.int64(index).tobytes())
        parts.append(caster_content(scene.meshes[index], scene.models[index]))
    return b"".join(parts)
