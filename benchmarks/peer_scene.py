"""A luciole scene flattened into plain NumPy data that the peer renderers rebuild.

:func:`describe_scene` turns what :func:`luciole.render.frame_state.build_frame_state` gives
(draw items, light objects, the camera) into a :class:`PeerScene`: geometries listed once
and referred to by index (so meshes that share one luciole ``Geometry`` share one peer
geometry), world matrices, Phong colours, and lights in world space. It holds no luciole
object, so it pickles small and a worker process can load it without luciole.

The peers' lights fall off differently from luciole's ``1 / (c + l*d + q*d^2)``:
:func:`falloff_match` gives the one thing they share, a power law ``I / d^decay``, matched
to luciole's attenuation at the distance from the light to the scene's centre.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


@dataclass
class PeerGeometry:
    """An indexed triangle mesh: (N, 3) float32 positions and normals, (M, 3) uint32."""

    positions: np.ndarray
    normals: np.ndarray
    indices: np.ndarray
    closed: bool = False


@dataclass
class PeerMaterial:
    """Classic Phong colours (linear RGB) and exponent; ``side`` as luciole's (None: auto)."""

    ambient: np.ndarray
    diffuse: np.ndarray
    specular: np.ndarray
    shininess: float
    side: str | None = None


@dataclass
class PeerMesh:
    """One drawn mesh: indices into :attr:`PeerScene.geometries` and ``.materials``, and
    whether it casts and receives shadows (luciole's defaults: both)."""

    geometry: int
    material: int
    model: np.ndarray  # 4x4 float64, local -> world
    cast_shadow: bool = True
    receive_shadow: bool = True


@dataclass
class PeerLight:
    """A light in world space. ``kind`` is "directional", "point" or "spot".

    Angles are half-angles in degrees; ``range`` is None (unbounded) or the distance from
    which the light gives nothing (scene units; luciole's ``effective_range`` where it has
    one). ``cast_shadow`` as luciole's light; ``shadow_map_size`` is luciole's map size in
    texels where it has one (peers with a fixed size say so).
    """

    kind: str
    ambient: np.ndarray
    diffuse: np.ndarray
    specular: np.ndarray
    position: np.ndarray | None = None
    direction: np.ndarray | None = None
    attenuation: tuple[float, float, float] = (1.0, 0.0, 0.0)
    inner_angle: float = 0.0
    outer_angle: float = 0.0
    range: float | None = None
    cast_shadow: bool = False
    shadow_map_size: int | None = None


@dataclass
class PeerCamera:
    """Perspective (``fov`` vertical degrees) or orthographic (``height`` world units)."""

    view: np.ndarray  # 4x4 world -> view, looking along -Z, +Y up
    near: float
    far: float
    aspect: float  # width / height
    fov: float = 45.0
    height: float | None = None

    @property
    def pose(self) -> np.ndarray:
        """The camera's world matrix (view -> world)."""
        return np.linalg.inv(self.view)


@dataclass
class PeerScene:
    geometries: list[PeerGeometry]
    materials: list[PeerMaterial]
    meshes: list[PeerMesh]
    lights: list[PeerLight]
    camera: PeerCamera
    size: tuple[int, int]  # (width, height) in pixels
    background: np.ndarray = field(default_factory=lambda: np.full(3, 0.8))

    @property
    def shadows(self) -> bool:
        """Whether any light casts shadows."""
        return any(light.cast_shadow for light in self.lights)

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """World-space (min, max) corners of the box around every mesh."""
        corners = []
        for mesh in self.meshes:
            positions = self.geometries[mesh.geometry].positions.astype(np.float64)
            low, high = positions.min(axis=0), positions.max(axis=0)
            box = np.array([[x, y, z, 1.0] for x in (low[0], high[0])
                            for y in (low[1], high[1]) for z in (low[2], high[2])])  # fmt: skip
            corners.append((box @ mesh.model.T)[:, :3])
        if not corners:
            return np.zeros(3), np.zeros(3)
        stacked = np.concatenate(corners)
        return stacked.min(axis=0), stacked.max(axis=0)

    @property
    def triangle_count(self) -> int:
        return sum(len(self.geometries[m.geometry].indices) for m in self.meshes)

    @property
    def centre(self) -> np.ndarray:
        """Mean of the meshes' world origins: where light brightness is matched."""
        if not self.meshes:
            return np.zeros(3)
        return np.mean([m.model[:3, 3] for m in self.meshes], axis=0)


def _rgb(value) -> np.ndarray:
    return np.broadcast_to(np.asarray(value, dtype=np.float64), (3,)).copy()


def _material(material) -> PeerMaterial:
    # Materials other than PhongMaterial (cartoon, toon) are timed as a plain grey Phong.
    return PeerMaterial(
        ambient=_rgb(getattr(material, "ambient", 0.2)),
        diffuse=_rgb(getattr(material, "diffuse", 0.8)),
        specular=_rgb(getattr(material, "specular", 0.0)),
        shininess=float(getattr(material, "shininess", 1.0)),
        side=getattr(material, "side", None),
    )


def _light(light) -> PeerLight:
    kind = type(light).__name__.removesuffix("Light").lower()
    if kind not in ("directional", "point", "spot"):
        raise TypeError(f"peers: unsupported light type {type(light).__name__}")
    record = PeerLight(
        kind=kind,
        ambient=_rgb(light.ambient),
        diffuse=_rgb(light.diffuse),
        specular=_rgb(light.specular),
    )
    # On luciole versions with shadows (read without requiring them).
    record.cast_shadow = bool(getattr(light, "cast_shadow", False))
    map_size = getattr(getattr(light, "shadow", None), "map_size", None)
    record.shadow_map_size = None if map_size is None else int(map_size)
    if kind == "directional":
        record.direction = np.asarray(light.world_direction, dtype=np.float64)
        return record
    record.position = np.asarray(light.world_position, dtype=np.float64)
    record.attenuation = (float(light.constant), float(light.linear), float(light.quadratic))
    # The distance luciole cuts the light at (its automatic one where ``range`` is None),
    # on luciole versions with ranges; infinite or absent: unbounded.
    reach = getattr(light, "effective_range", getattr(light, "range", None))
    if reach is not None and math.isfinite(reach):
        record.range = max(float(reach), 1e-6)  # 0 (adds nothing): the peers' 0 is "unbounded"
    if kind == "spot":
        record.direction = np.asarray(light.world_direction, dtype=np.float64)
        record.inner_angle = float(light.inner_angle)
        record.outer_angle = float(light.outer_angle)
    return record


def _camera(camera, aspect: float) -> PeerCamera:
    described = PeerCamera(
        view=np.asarray(camera.view_matrix, dtype=np.float64),
        near=float(camera.near),
        far=float(camera.far),
        aspect=float(camera.aspect or aspect),
    )
    if hasattr(camera, "fov"):
        described.fov = float(camera.fov)
    else:
        described.height = float(camera.height)
    return described


def describe_scene(items, lights, camera, width: int, height: int, background=0.8) -> PeerScene:
    """Flatten ``items`` (``(Geometry, 4x4 world matrix, material)`` triples), ``lights``
    (luciole light objects, world space) and ``camera`` (a luciole camera) into plain data.

    Geometries and materials are listed once per distinct object (by identity).
    """
    geometry_index: dict[int, int] = {}
    material_index: dict[int, int] = {}
    scene = PeerScene(
        geometries=[],
        materials=[],
        meshes=[],
        lights=[_light(light) for light in lights],
        camera=_camera(camera, width / height),
        size=(int(width), int(height)),
        background=_rgb(background),
    )
    for geometry, model, material in items:
        if id(geometry) not in geometry_index:
            geometry_index[id(geometry)] = len(scene.geometries)
            scene.geometries.append(
                PeerGeometry(
                    positions=np.ascontiguousarray(geometry.positions, dtype=np.float32),
                    normals=np.ascontiguousarray(geometry.normals, dtype=np.float32),
                    indices=np.ascontiguousarray(geometry.indices, dtype=np.uint32),
                    closed=bool(getattr(geometry, "closed", False)),
                )
            )
        if id(material) not in material_index:
            material_index[id(material)] = len(scene.materials)
            scene.materials.append(_material(material))
        scene.meshes.append(
            PeerMesh(
                geometry_index[id(geometry)],
                material_index[id(material)],
                np.asarray(model, dtype=np.float64),
            )
        )
    return scene


def describe_frame(scene, camera, width: int, height: int) -> PeerScene:
    """:func:`describe_scene` of a luciole ``Scene``: every visible mesh (outside the view
    or not: culling is each renderer's own work), its lights and the camera."""
    import inspect

    from luciole.render.frame_state import build_frame_state

    options = inspect.signature(build_frame_state).parameters
    keep_all = {"frustum_culling": False} if "frustum_culling" in options else {}
    frame = build_frame_state(scene, camera, width / height, **keep_all)
    items = [(i.mesh.geometry, i.model, i.mesh.material) for i in frame.draw_items]
    described = describe_scene(
        items, frame.light_objects, frame.camera, width, height, scene.background
    )
    for record, item in zip(described.meshes, frame.draw_items, strict=True):
        record.cast_shadow = bool(getattr(item.mesh, "cast_shadow", True))
        record.receive_shadow = bool(getattr(item.mesh, "receive_shadow", True))
    return described


def attenuation_at(light: PeerLight, point: np.ndarray) -> float:
    """luciole's ``1 / (c + l*d + q*d^2)`` of a point or spot light at ``point``."""
    c, lin, q = light.attenuation
    d = float(np.linalg.norm(light.position - point))
    return 1.0 / (c + lin * d + q * d * d)


def falloff_match(light: PeerLight, centre: np.ndarray, decay: float | None = None):
    """``(decay, scale)`` so that ``scale / d^decay`` equals luciole's attenuation at the
    distance ``d`` from ``light`` to ``centre``.

    ``decay`` None picks the leading term of ``c + l*d + q*d^2`` (2 quadratic, 1 linear, 0
    constant); a peer with a fixed law (pyrender: 2) passes its own.
    """
    _, lin, q = light.attenuation
    if decay is None:
        decay = 2.0 if q > 0 else 1.0 if lin > 0 else 0.0
    d = max(float(np.linalg.norm(light.position - centre)), 1e-3)
    return decay, d**decay * attenuation_at(light, centre)


def colour_and_intensity(rgb: np.ndarray, scale: float = 1.0) -> tuple[tuple, float]:
    """Split ``rgb * scale`` into a colour in [0, 1] and an intensity (both peers clamp
    colours), multiplied by pi: both peers' Lambert term is ``albedo / pi``."""
    peak = float(np.max(rgb))
    if peak <= 0:
        return (0.0, 0.0, 0.0), 0.0
    return tuple(float(v) for v in rgb / peak), peak * scale * math.pi


def fit_shininess(phong_exponent: float) -> float:
    """The Blinn-Phong exponent whose highlight is about as wide as Phong's (4x)."""
    return 4.0 * max(phong_exponent, 1e-4)
