"""How large each shadow map must be, and which maps no visible pixel reads (NumPy, no GL).

Unreal's texels-per-pixel rule (``r.Shadow.TexelsPerPixel``): a map needs as many texels
as the screen has pixels where its shadow falls. For each view of a shadowed light
(:func:`screen_plan`):

1. **Receivers**: the meshes the camera may see that take shadows
   (:attr:`SceneMeshes.receivers`), each world box cut to the camera frustum, that meet
   the view's volume (box test, :func:`~luciole.render.shadow_planning.view_members`)
   and, for point and spot lights, the light's range.
2. **Region**: the union box of those receivers, clipped exactly by the camera frustum and
   the view's volume (and a cascade's depth slice); nothing left: no visible pixel reads
   the map, which is then not drawn (a cube face looking away from everything on screen),
   and a light whose every view is so draws no map at all.
3. **Size**: the region seen on screen spans ``E`` pixels (the larger of its width and
   height) and a fraction ``f`` of the map's width (the larger of its extents in the map's
   clip space, over 2). The map needs ``texels_per_pixel * E / f`` texels a side, so that
   one texel covers at most ``1 / texels_per_pixel`` pixels across the shadowed region: a
   shadow's edge (a texel, widened by the filter's radius in texels) is as sharp on screen
   whatever the map's size. The side is rounded up to a power of two between
   :data:`MIN_VIEW_SIDE` and ``Shadow.map_size`` (half of it for a cube face, as before):
   a function of the frame alone, so a frame is the same whatever was drawn before (farm
   workers, resumed videos, any render order). A renderer of an interactive session may
   ask for hysteresis (``renderer.shadows.hysteresis = True``): a side then grows as soon
   as the rule asks for more and shrinks only once it asks for less than
   ``1 / SHRINK_MARGIN`` of the next size down, so a map wavering across a power of two
   does not change size (and the atlas is not redrawn) at every frame.

A light whose shadowed region covers a corner of the screen gets a small map; a frame
drawn at a small size gets small maps.

Why 6 texels a pixel (measured against the ray caster, ``tests/test_shadows_reference.py``):
the normal offset (``Shadow.normal_bias`` texels along the normal) moves a shadow's edge
inwards by a fraction of a texel, which shrinks a 12-pixel-radius shadow seen from above by
4 % at 1 texel a pixel, 2.2-3 % at 4 and 0.5-1 % at 8 (the test allows 2 %). With rounding
up to a power of two, 6 gives 6 to 12 texels a pixel. Lower it
(``renderer.shadows.texels_per_pixel``) to trade edge placement for speed.
PCSS maps keep their ``map_size``: the blocker search and filter work in texels, and the
umbra they give moves with the map's size (the ray-cast test's spot umbra: 1.02 of the
exact one at 2048 texels, 0.83 at 1024, 0.97 at 512).
"""

from __future__ import annotations

import math

import numpy as np

from luciole.render import visibility
from luciole.render.shadow_fitting import CASCADE_BLEND
from luciole.render.shadow_planning import (
    LightShadowPlan,
    SceneMeshes,
    fitted_views,
    light_reach,
    view_members,
)

#: Texels per screen pixel across a map's shadowed region (the default of the rule).
TEXELS_PER_PIXEL = 6.0
#: No map is drawn smaller than this side (texels), unless ``map_size`` is smaller.
MIN_VIEW_SIDE = 64
#: A map shrinks to the next power of two down only when the rule asks for less than
#: that size over this margin (hysteresis).
SHRINK_MARGIN = 1.25


class SizeMemory:
    """The side last chosen for each view, by ``(light, view index)``, for the hysteresis
    (off: every side a function of the frame alone), and each light's last plan."""

    def __init__(self, hysteresis: bool = False):
        self.hysteresis = hysteresis
        self._sides: dict[tuple, int] = {}
        #: per light: the inputs of its last plan and what it gave (sizes, skipped views)
        self.plans: dict[int, tuple[bytes, list[int], list[bool]]] = {}

    def choose(self, name: tuple, wanted: float, low: int, high: int) -> int:
        """The power-of-two side for a map that asks for ``wanted`` texels, in
        ``[low, high]``."""
        side = _power_of_two(wanted, low, high)
        if not self.hysteresis:
            return side
        previous = self._sides.get(name)
        if previous is not None and low <= previous <= high and side < previous:
            # keep the larger map until even a margin above the wish fits the smaller one
            side = max(side, min(previous, _power_of_two(wanted * SHRINK_MARGIN, low, high)))
        self._sides[name] = side
        return side

    def remembered(self, name: tuple) -> int | None:
        return self._sides.get(name) if self.hysteresis else None

    def keep_only(self, lights) -> None:
        ids = {id(light) for light in lights}
        for name in [name for name in self._sides if name[0] not in ids]:
            del self._sides[name]
        for name in set(self.plans) - ids:
            del self.plans[name]


def _power_of_two(wanted: float, low: int, high: int) -> int:
    side = 1 << max(0, math.ceil(math.log2(max(wanted, 1.0)) - 1e-9))
    return int(min(max(side, low), high))


def screen_plan(
    plans: list[LightShadowPlan],
    packed,
    scene: SceneMeshes,
    view: np.ndarray,
    projection: np.ndarray,
    viewport: tuple[int, int],
    memory: SizeMemory,
    cache=None,
    texels_per_pixel: float | None = TEXELS_PER_PIXEL,
    skip_unseen: bool = True,
) -> tuple[list[LightShadowPlan], int]:
    """Choose each view's side (``plan.sizes``) and mark the views no visible pixel reads
    (``plan.skipped``); returns the plans that still draw a map and how many shadowed
    lights were left without one. ``texels_per_pixel=None``: every map at its
    ``map_size`` (the sizes of ``shadow_requests``); ``skip_unseen=False``: no view skipped.
    """
    camera = projection @ view
    camera_planes = visibility.frustum_planes(camera)
    receivers = None  # the receivers' boxes in view, when some light's plan is not cached
    lows, highs = scene.boxes()
    if scene.receivers is not None:
        lows, highs = lows[scene.receivers], highs[scene.receivers]
    settings = repr((viewport, texels_per_pixel, skip_unseen, memory.hysteresis)).encode()
    frame_key = b"".join([camera.tobytes(), settings, lows.tobytes(), highs.tobytes()])
    kept, skipped_lights = [], 0
    for plan in plans:
        shadow = plan.light.shadow
        inputs = (plan.kind, plan.sizes, plan.depth_range, shadow.map_size, shadow.filter)
        key = frame_key + packed.records[plan.row].tobytes() + repr(inputs).encode()
        entry = memory.plans.get(id(plan.light))
        if entry is not None and entry[0] == key:  # nothing it depends on changed
            sizes, skipped = list(entry[1]), list(entry[2])
        else:
            if receivers is None:
                receivers = _receivers_in_view(scene, camera_planes)
            sizes, skipped = _plan_sizes(plan, packed, scene, view, projection, viewport, memory,
                                         cache, texels_per_pixel, skip_unseen, receivers,
                                         camera, camera_planes)  # fmt: skip
            memory.plans[id(plan.light)] = (key, list(sizes), list(skipped))
        if all(skipped):
            skipped_lights += 1
            continue
        plan.sizes, plan.skipped = sizes, skipped
        kept.append(plan)
    return kept, skipped_lights


def _plan_sizes(plan, packed, scene, view, projection, viewport, memory, cache,
                texels_per_pixel, skip_unseen, receivers, camera, camera_planes):  # fmt: skip
    """One light's view sides and skipped views (see :func:`screen_plan`)."""
    lows, highs = receivers
    views = fitted_views(plan, packed, scene, view, projection, plan.sizes, cache)
    reach = None if plan.kind == 0 else light_reach(plan, packed)
    sizes, skipped = [], []
    pcss = plan.light.shadow.filter == "pcss"  # keeps its map_size (module docstring)
    for k, shadow_view in enumerate(views):
        name = (id(plan.light), plan.kind, len(views), k)
        region = _region(shadow_view, views, k, plan, scene, lows, highs, camera_planes,
                         view, reach)  # fmt: skip
        high = plan.sizes[k]
        low = min(MIN_VIEW_SIDE, high)
        if region is None and skip_unseen:
            skipped.append(True)  # no visible pixel reads it: keep its place and size
            remembered = memory.remembered(name)
            sizes.append(high if texels_per_pixel is None else (remembered or low))
            continue
        skipped.append(False)
        if texels_per_pixel is None or region is None or pcss:
            sizes.append(high)
            continue
        wanted = texels_per_pixel * _texels_wanted(region, camera, shadow_view, viewport)
        sizes.append(memory.choose(name, wanted, low, high))
    return sizes, skipped


def _receivers_in_view(scene: SceneMeshes, camera_planes: np.ndarray):
    """The receivers' world boxes, each cut to the camera frustum (its clipped part's
    box): (lows, highs), the receivers the camera cannot see left out."""
    lows, highs = scene.boxes()
    rows = np.arange(len(scene.meshes)) if scene.receivers is None else np.flatnonzero(
        scene.receivers)  # fmt: skip
    lows, highs = lows[rows].copy(), highs[rows].copy()
    corners = np.stack([np.where(bits, highs, lows) for bits in _CORNER_BITS], axis=1)
    distances = corners @ camera_planes[:, :3].T + camera_planes[:, 3]  # (n, 8, 6)
    cut = np.flatnonzero(~np.all(distances >= 0.0, axis=(1, 2)))
    keep = np.ones(len(rows), bool)
    for k in cut.tolist():
        points = convex_vertices(lows[k], highs[k], camera_planes)
        if len(points) == 0:
            keep[k] = False
        else:
            lows[k], highs[k] = points.min(axis=0), points.max(axis=0)
    return lows[keep], highs[keep]


_CORNER_BITS = np.array([[i >> k & 1 for k in range(3)] for i in range(8)], bool)


def _region(shadow_view, views, k, plan, scene, lows, highs, camera_planes, view, reach):
    """The corners of the part of the receivers a map serves, or None when there is none."""
    if not len(lows):
        return None
    centres, radii = (lows + highs) / 2.0, np.linalg.norm(highs - lows, axis=1) / 2.0
    inside = view_members(shadow_view, centres, radii, (lows, highs), reach)
    if not inside.any():
        return None
    planes = [camera_planes, visibility.frustum_planes(shadow_view.view_projection)]
    if plan.kind == 0:
        planes.append(_cascade_slab(views, k, plan.depth_range, view))
    points = convex_vertices(lows[inside].min(axis=0), highs[inside].max(axis=0),
                             np.vstack(planes))  # fmt: skip
    return points if len(points) else None


def _cascade_slab(views, k, depth_range, view) -> np.ndarray:
    """The two planes of cascade ``k``'s view depths (its blended start to its split)."""
    split = views[k].split
    start = depth_range[0]
    if k > 0:
        before = depth_range[0] if k == 1 else views[k - 2].split
        start = views[k - 1].split - CASCADE_BLEND * (views[k - 1].split - before)
    row = np.asarray(view[2], np.float64)  # view depth = -(row . p)
    return np.array([[-row[0], -row[1], -row[2], -row[3] - start],
                     [row[0], row[1], row[2], row[3] + split]])  # fmt: skip


def _texels_wanted(points: np.ndarray, camera: np.ndarray, shadow_view,
                   viewport: tuple[int, int]) -> float:  # fmt: skip
    """Screen pixels across the map's whole width where its region is seen: the region's
    screen extent over the fraction of the map it spans, or, where larger, the steepest
    slope of an affine fit from map to screen coordinates (a grazing light stretches a
    texel across many pixels in one direction only)."""
    width, height = viewport
    screen = _clip_xy(points, camera) * (width / 2.0, height / 2.0)  # pixels
    local = _clip_xy(points, shadow_view.view_projection)  # -1..1 across the map
    pixels = float(np.ptp(screen, axis=0).max())
    fraction = float(np.ptp(local, axis=0).max()) / 2.0
    wanted = pixels / max(fraction, 1.0 / 8192.0)
    spread = local - local.mean(axis=0)
    if len(points) >= 3 and np.linalg.matrix_rank(spread, tol=1e-6) == 2:
        slope = np.linalg.lstsq(spread, screen - screen.mean(axis=0), rcond=None)[0]
        wanted = max(wanted, 2.0 * float(np.linalg.svd(slope, compute_uv=False)[0]))
    return wanted


def _clip_xy(points: np.ndarray, matrix: np.ndarray) -> np.ndarray:
    """Normalized device x, y of world points inside a clip volume (clamped to -1..1)."""
    m = np.asarray(matrix, np.float64)
    clip = points @ m[:, :3].T + m[:, 3]
    w = np.maximum(clip[:, 3:], 1e-12)
    return np.clip(clip[:, :2] / w, -1.0, 1.0)


_TRIPLES: dict[int, np.ndarray] = {}


def convex_vertices(low, high, planes: np.ndarray) -> np.ndarray:
    """The vertices of the box ``low``-``high`` cut by the half-spaces ``n . p + d >= 0``
    (rows of ``planes``): (M, 3), empty when nothing is left. Every vertex of a convex
    polytope is where three of its planes meet: all triples of the box's six planes and
    ``planes`` are solved at once and the points inside every plane kept (a flat box, such
    as a floor's, keeps the points on it)."""
    low, high = np.asarray(low, np.float64), np.asarray(high, np.float64)
    planes = np.asarray(planes, np.float64)
    corners = np.where(_CORNER_BITS, high, low)
    distances = corners @ planes[:, :3].T + planes[:, 3]
    if np.any(np.all(distances < 0.0, axis=0)):
        return np.empty((0, 3))  # wholly outside one plane
    cutting = planes[~np.all(distances >= 0.0, axis=0)]  # the others hold the whole box
    if not len(cutting):
        return corners
    box = np.array(
        [
            [1, 0, 0, -low[0]],
            [0, 1, 0, -low[1]],
            [0, 0, 1, -low[2]],
            [-1, 0, 0, high[0]],
            [0, -1, 0, high[1]],
            [0, 0, -1, high[2]],
        ],
        np.float64,
    )
    planes = np.vstack([box, cutting])
    planes = planes / np.maximum(np.linalg.norm(planes[:, :3], axis=1, keepdims=True), 1e-300)
    count = len(planes)
    triples = _TRIPLES.get(count)
    if triples is None:
        triples = _TRIPLES[count] = np.array(
            [(i, j, k) for i in range(count) for j in range(i + 1, count)
             for k in range(j + 1, count)]
        )  # fmt: skip
    matrices = planes[triples, :3]
    solvable = np.abs(np.linalg.det(matrices)) > 1e-9
    points = np.linalg.solve(matrices[solvable], -planes[triples[solvable], 3][..., None])[..., 0]
    size = 1.0 + float(np.abs(np.concatenate([low, high])).max())
    inside = np.all(points @ planes[:, :3].T + planes[:, 3] >= -1e-7 * size, axis=1)
    return points[inside]
