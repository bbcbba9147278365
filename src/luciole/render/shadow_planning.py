"""Which shadow maps a frame needs, what each covers and which casters it holds (no GL).

:func:`plan_shadows` turns the frame's shadow-casting lights into :class:`PlannedView`
records: the fitted volume (:mod:`~luciole.render.shadow_fitting`), the casters whose bounding
sphere meets it, and a ``signature`` of everything the map's content depends on (the
volume, each caster's geometry version, world matrix and face state). The shadow pass
redraws a map only when its signature changed, so a static scene seen by a moving camera
redraws only the directional cascades whose fit moved.
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass, field, replace

import numpy as np

from luciole.render import visibility
from luciole.render.caster_shapes import mesh_shapes, needless_casters
from luciole.render.light_packing import field_slice, light_kind
from luciole.render.shadow_fitting import (
    CUBE_SPOT_ANGLE,
    ShadowView,
    cascade_count,
    cube_views,
    directional_views,
    light_far,
    shadowed_depth_range,
    spot_view,
)
from luciole.render.surface_variants import deformation_signature, is_deformed
from luciole.scene.instanced_mesh import InstancedMesh


@dataclass
class SceneMeshes:
    """Every drawable mesh of the frame (visible or not), with world matrices and spheres.

    ``receivers``: the meshes the camera may see that take shadows (None: every mesh), the
    only ones a shadow map must serve (:mod:`~luciole.render.shadow_resolution`)."""

    meshes: list
    models: np.ndarray  # (n, 4, 4)
    centres: np.ndarray  # (n, 3)
    radii: np.ndarray  # (n,)
    receivers: np.ndarray | None = None  # (n,) bool
    _boxes: tuple | None = field(default=None, repr=False, compare=False)
    _volatile: list | None = field(default=None, repr=False, compare=False)
    _flags: tuple | None = field(default=None, repr=False, compare=False)
    _shapes: list | None = field(default=None, repr=False, compare=False)

    def shadow_flags(self) -> tuple[np.ndarray, np.ndarray]:
        """The meshes' ``cast_shadow`` and ``receive_shadow`` masks (n,) (a change of either
        is a change of structure: a new table, new SceneMeshes)."""
        if self._flags is None:
            self._flags = (np.array([m.cast_shadow for m in self.meshes], bool),
                           np.array([m.receive_shadow for m in self.meshes], bool))  # fmt: skip
        return self._flags

    def caster_shapes(self) -> list:
        """Each mesh's flat shape, or None (:func:`~luciole.render.caster_shapes.mesh_shapes`)."""
        if self._shapes is None:
            self._shapes = mesh_shapes(self.meshes)
        return self._shapes

    def volatile_rows(self) -> list[int]:
        """The meshes whose shadow can change while their row stays: instanced (their
        instances), skinned or morphed (their pose)."""
        if self._volatile is None:
            self._volatile = [k for k, mesh in enumerate(self.meshes)
                              if isinstance(mesh, InstancedMesh) or is_deformed(mesh)]  # fmt: skip
        return self._volatile

    def bounds(self) -> tuple[np.ndarray, np.ndarray] | None:
        if not self.meshes:
            return None
        return (self.centres - self.radii[:, None]).min(axis=0), (
            self.centres + self.radii[:, None]
        ).max(axis=0)

    def boxes(self) -> tuple[np.ndarray, np.ndarray]:
        """World axis-aligned boxes ``(lows, highs)`` (n, 3): each mesh's bounding-sphere
        box, cut to its geometry's box moved by its matrix where that holds every vertex
        drawn (not for instanced, skinned or morphed meshes)."""
        if self._boxes is None:
            radii = self.radii[:, None]
            lows, highs = self.centres - radii, self.centres + radii
            rigid = [k for k, mesh in enumerate(self.meshes)
                     if not isinstance(mesh, InstancedMesh) and not is_deformed(mesh)]  # fmt: skip
            if rigid:
                local = np.array([_geometry_box(self.meshes[k].geometry) for k in rigid])
                low, high = visibility.world_boxes(self.models[rigid], local[:, 0], local[:, 1])
                lows[rigid] = np.maximum(lows[rigid], low)
                highs[rigid] = np.minimum(highs[rigid], high)
            self._boxes = (lows, highs)
        return self._boxes


_GEOMETRY_BOXES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _geometry_box(geometry) -> np.ndarray:
    """The geometry's bounds (2, 3), float64, kept while its version stays."""
    entry = _GEOMETRY_BOXES.get(geometry)
    if entry is None or entry[0] != geometry.version:
        entry = _GEOMETRY_BOXES[geometry] = (geometry.version, geometry.bounds.astype(np.float64))
    return entry[1]


@dataclass
class PlannedView:
    """One map of one light: its volume, its casters (indices into SceneMeshes) and the
    signature of its content."""

    view: ShadowView
    casters: np.ndarray
    signature: bytes = b""


@dataclass
class LightShadowPlan:
    """A shadowed light: its record row, map side per view (before the atlas scaling) and
    the planned views (filled once the atlas allocation is known)."""

    light: object
    row: int
    kind: int  # 0 directional, 1 point, 2 spot (a wide spot uses a cube: ``cube``)
    sizes: list[int]
    cube: bool = False
    depth_range: tuple[float, float] | None = None
    views: list[PlannedView] = field(default_factory=list)
    #: per view, whether no pixel the camera sees reads it (not drawn; shadow_resolution)
    skipped: list[bool] = field(default_factory=list)


class FitCache:
    """The last fit of each directional light, by the values it depends on: a still camera
    (or a light and scene that did not change) costs no clipping at all."""

    def __init__(self):
        self._entries: dict[tuple, tuple[bytes, object]] = {}

    def get(self, name: tuple, key: bytes, compute):
        entry = self._entries.get(name)
        if entry is None or entry[0] != key:
            entry = self._entries[name] = (key, compute())
        return entry[1]

    def keep_only(self, names) -> None:
        for name in set(self._entries) - set(names):
            del self._entries[name]


def _camera_key(view, projection, bounds, *extra) -> bytes:
    parts = [np.asarray(view).tobytes(), np.asarray(projection).tobytes()]
    parts += [np.asarray(b, np.float64).tobytes() for b in bounds]
    return b"".join(parts) + repr(extra).encode()


def shadow_requests(packed, scene: SceneMeshes, view, projection,
                    cache: FitCache | None = None) -> list[LightShadowPlan]:  # fmt: skip
    """The shadowed lights of ``packed`` (PackedLights) and the maps each needs."""
    plans = []
    bounds = scene.bounds()
    if bounds is None:
        return plans
    cache = cache or FitCache()
    for row, light in enumerate(packed.lights):
        if not light.cast_shadow:
            continue
        shadow = light.shadow
        kind = light_kind(light)
        size = shadow.map_size
        if kind == 0:
            depth_range = cache.get(
                ("range", id(light)),
                _camera_key(view, projection, bounds, shadow.max_distance),
                lambda reach=shadow.max_distance: shadowed_depth_range(
                    view, projection, *bounds, reach
                ),
            )
            if depth_range is None:
                continue  # nothing of the scene in view: no map
            count = shadow.cascades or cascade_count(*depth_range)
            plans.append(LightShadowPlan(light, row, kind, [size] * count, False, depth_range))
        elif kind == 2 and light.outer_angle <= CUBE_SPOT_ANGLE:
            plans.append(LightShadowPlan(light, row, kind, [size]))
        else:
            plans.append(LightShadowPlan(light, row, kind, [max(size // 2, 16)] * 6, True))
    return plans


def fit_views(
    plan: LightShadowPlan,
    packed,
    scene: SceneMeshes,
    view,
    projection,
    sizes: list[int],
    cache: FitCache | None = None,
    leave_out: bool = True,
) -> None:
    """Fill ``plan.views`` for the allocated map ``sizes`` (after the atlas scaling);
    ``leave_out``: without the flat casters that shadow nothing in a view."""
    fitted = fitted_views(plan, packed, scene, view, projection, sizes, cache)
    casters, receiving = scene.shadow_flags()
    reach = None if plan.kind == 0 else light_reach(plan, packed)
    travel = None
    if plan.kind == 0:
        travel = -packed.records[plan.row, field_slice("position")].astype(np.float64)
    camera = camera_placement(view, projection)
    if plan.light.shadow.filter == "pcss" or not leave_out:
        # PCSS averages the depth of every blocker its search finds, the floor's own texels
        # included (its penumbrae were measured so): its maps keep every caster.
        receiving = None
    plan.views = [_planned(v, scene, casters, reach, receiving, travel, camera) for v in fitted]


def camera_placement(view, projection) -> tuple:
    """``(eye, near_reach, orthographic_forward or None)`` of a camera (what
    :func:`~luciole.render.caster_shapes.shadows_itself` asks)."""
    world = np.linalg.inv(np.asarray(view, np.float64))
    eye = world[:3, 3]
    reach = visibility.near_reach(np.asarray(projection, np.float64) @ view, eye)
    orthographic = abs(float(np.asarray(projection)[3, 3]) - 1.0) < 1e-12
    return eye, reach, (-world[:3, 2] if orthographic else None)


def fitted_views(plan: LightShadowPlan, packed, scene: SceneMeshes, view, projection,
                 sizes: list[int], cache: FitCache | None = None) -> list[ShadowView]:  # fmt: skip
    """The volumes of ``plan``'s maps for map ``sizes``: a directional light's cascades are
    fitted (and cached) once for every size, only their texel width follows the size."""
    record = packed.records[plan.row]
    bounds = scene.bounds()
    if plan.kind == 0:
        direction = -record[field_slice("position")].astype(np.float64)
        key = _camera_key(view, projection, bounds, direction.tolist(), plan.depth_range,
                          len(sizes))  # fmt: skip
        unit = (cache or FitCache()).get(
            ("cascades", id(plan.light)),
            key,
            lambda: directional_views(
                direction, view, projection, *bounds, [1] * len(sizes), plan.depth_range
            ),
        )  # texel_scale of a one-texel map: the cascade's side
        return [
            replace(v, texel_scale=v.texel_scale / size)
            for v, size in zip(unit, sizes, strict=True)
        ]
    position = record[field_slice("position")].astype(np.float64)
    far = light_far(position, float(record[field_slice("range")][0]), *bounds)
    if plan.cube:
        return cube_views(position, far, sizes)
    axis = -record[field_slice("spot_axis")].astype(np.float64)
    return [spot_view(position, axis, plan.light.outer_angle, far, sizes[0])]


def light_reach(plan: LightShadowPlan, packed) -> tuple[np.ndarray, float]:
    """A point or spot light's position and range: nothing farther casts or takes its
    shadow."""
    record = packed.records[plan.row]
    position = record[field_slice("position")].astype(np.float64)
    return position, float(record[field_slice("range")][0])


def view_members(view: ShadowView, centres, radii, boxes, reach=None) -> np.ndarray:
    """Mask of the meshes (bounding spheres ``centres``, ``radii``, world ``boxes`` (lows,
    highs)) that may meet the map's volume and, given ``reach``, a light's ``(position,
    range)`` sphere: by sphere first, then by box (a large floor's sphere reaches every
    face of a cube; its box only those it meets)."""
    planes = visibility.frustum_planes(view.view_projection)
    inside = visibility.in_frustum(planes, centres, radii)
    if reach is not None:
        position, range_ = reach
        inside &= np.linalg.norm(centres - position, axis=1) - radii <= range_
    rows = np.flatnonzero(inside)
    if len(rows):
        lows, highs = boxes
        corners = visibility.frustum_corners(view.view_projection)
        inside[rows] = visibility.boxes_in_frustum(planes, corners, lows[rows], highs[rows])
    return inside


def _planned(view: ShadowView, scene: SceneMeshes, casters: np.ndarray, reach=None,
             receiving=None, travel=None, camera=None) -> PlannedView:  # fmt: skip
    """The map's casters: those in its volume, less the flat ones that shadow nothing
    there (:mod:`~luciole.render.caster_shapes`; given ``receiving``, the meshes' receive
    flags, ``travel``, a directional light's direction, and the ``camera``)."""
    volume = view_members(view, scene.centres, scene.radii, scene.boxes(), reach)
    inside = volume & casters
    if receiving is not None and inside.any():
        position = None if travel is not None else view.position
        shapes = scene.caster_shapes()
        inside &= ~needless_casters(inside, volume & receiving, shapes, scene.models,
                                    scene.boxes(), position, travel, camera)  # fmt: skip
    indices = np.flatnonzero(inside)
    parts = [view.key()]
    if len(indices):
        meshes = [scene.meshes[i] for i in indices.tolist()]
        # An InstancedMesh's instances are part of what its map shows.
        content = [(m.geometry.id, m.geometry.version, getattr(m, "instance_version", 0))
                   for m in meshes]  # fmt: skip
        parts.append(np.array(content, np.int64).tobytes())
        parts.append(scene.models[indices].astype(np.float32).tobytes())
        parts += [deformation_signature(scene.meshes[i]) for i in indices.tolist()
                  if is_deformed(scene.meshes[i])]  # fmt: skip
    return PlannedView(view, indices, b"".join(parts))


def light_size_value(plan: LightShadowPlan) -> float:
    """The PCSS emitter size of the record: 0 for PCF, world diameter or tan(angle)."""
    shadow = plan.light.shadow
    if shadow.filter != "pcss":
        return 0.0
    if plan.kind == 0:
        return math.tan(math.radians(shadow.light_size))
    return shadow.light_size
