"""ParticleEmitter: a node that emits points, each frame a function of its time alone."""

from __future__ import annotations

import numpy as np

from luciole.errors import ValidationError
from luciole.math.transforms import compose_trs
from luciole.math.vectors import as_colour, as_finite_vector
from luciole.scene import live_drawables
from luciole.scene.emission import (
    EmitterFrame,
    alive_range,
    ball_offsets,
    cone_directions,
    uniforms,
)
from luciole.scene.node import Node
from luciole.scene.object_ids import ObjectIdentified
from luciole.scene.point_style import PointStyle
from luciole.validated import bounded_scalar, scalar_property, validated_property

_TRS = ("translation", "rotation", "scale")


def _vector(value, where):
    return as_finite_vector(value, 3, where)


def _optional_colour(value, where):
    return as_colour(value, where)


class ParticleEmitter(ObjectIdentified, Node, PointStyle):
    """A node that emits points with a closed-form motion (:mod:`luciole.scene.emission`).

    Particle ``k`` is born at ``start + k / rate`` at the emitter's world position at that
    time, with a seeded velocity within ``spread`` degrees of ``velocity``, and moves as
    ``p = p0 + v a + g a^2 / 2`` at age ``a`` for ``0 <= a < lifetime``, its size, colour and
    opacity interpolated linearly over its life. Nothing is carried from frame to frame:
    :meth:`frame_at` depends on ``t`` (and the emitter's tracks) alone.

    Parameters
    ----------
    rate : float > 0
        Particles per second.
    lifetime : float > 0
        Seconds each particle lives.
    velocity : 3 numbers, default (0, 1, 0)
        Initial velocity (units/s) in the emitter's frame: turned by its world rotation at
        the birth time (world scale ignored).
    spread : float in [0, 180], default 0
        Half-angle of the cone of initial directions (degrees), uniform on the cap.
    speed_spread : float in [0, 1], default 0
        Speeds drawn uniformly within ``|velocity| (1 +- speed_spread)``.
    gravity : 3 numbers, default (0, 0, 0)
        World-space acceleration (units/s^2).
    emit_radius : float >= 0, default 0
        Birth positions uniform in a ball of this radius around the emitter (world units).
    size, size_end : float > 0 (``size_end`` None: constant)
        Diameters at birth and at death (pixels or world units, as ``size_space``).
    color, color_end : linear RGB (``color_end`` None: constant)
    opacity, opacity_end : float in [0, 1] (``opacity_end`` None: constant)
    seed : int, default 0
    max_particles : int or None
        At most this many particles alive (the newest are kept).
    start : float, default 0
        When particle 0 is born (seconds).
    size_space, shape, sprite, blending, sort, soft
        As :class:`~luciole.Points`.

    Notes
    -----
    Animated properties (``color``, ``velocity``, ``gravity``, ...) apply to every live
    particle with their value at the frame's time; ``rate``, ``lifetime``, ``seed``,
    ``max_particles`` and ``start`` define which particles exist and are not animatable.
    The birth position and rotation come from the emitter's (and its ancestors') transform
    tracks evaluated at each birth time.
    """

    animation_excluded = {
        "rate": "the births k / rate define the particles",
        "lifetime": "the lifetime defines which particles live",
        "seed": "the seed defines the particles' draws",
        "max_particles": "a count is not a quantity",
        "start": "the births define the particles",
        "object_id": "an object id is a label, not a quantity",
    }

    velocity = validated_property("velocity", _vector, "Initial velocity (units/s).", copy=True)
    gravity = validated_property("gravity", _vector, "World acceleration (units/s^2).", copy=True)
    spread = scalar_property("spread", "Cone half-angle, degrees [0, 180].", minimum=0,
                             maximum=180)  # fmt: skip
    speed_spread = scalar_property("speed_spread", "Relative speed spread [0, 1].", minimum=0,
                                   maximum=1)  # fmt: skip
    emit_radius = scalar_property("emit_radius", "Birth ball radius (>= 0).", minimum=0)
    size = scalar_property("size", "Diameter at birth (> 0).", minimum=0, exclusive_minimum=True)
    size_end = scalar_property("size_end", "Diameter at death (> 0) or None.", minimum=0,
                               exclusive_minimum=True, optional=True)  # fmt: skip
    color = validated_property("color", _optional_colour, "Colour at birth (linear RGB).",
                               copy=True)  # fmt: skip
    color_end = validated_property("color_end", _optional_colour,
                                   "Colour at death (linear RGB) or None.", copy=True,
                                   optional=True)  # fmt: skip
    opacity_end = scalar_property("opacity_end", "Opacity at death [0, 1] or None.", minimum=0,
                                  maximum=1, optional=True)  # fmt: skip

    def __init__(self, rate: float, lifetime: float, *, velocity=(0.0, 1.0, 0.0), spread=0.0,
                 speed_spread=0.0, gravity=(0.0, 0.0, 0.0), emit_radius=0.0, size=4.0,
                 size_end=None, color=(1.0, 1.0, 1.0), color_end=None, opacity=1.0,
                 opacity_end=None, seed: int = 0, max_particles: int | None = None,
                 start: float = 0.0, size_space="screen", shape="square", sprite=None,
                 blending="normal", sort=None, soft=0.0, object_id: int | None = None,
                 **node_kwargs):  # fmt: skip
        super().__init__(**node_kwargs)
        self._rate = bounded_scalar(rate, "ParticleEmitter.rate", minimum=0,
                                    exclusive_minimum=True)  # fmt: skip
        self._lifetime = bounded_scalar(lifetime, "ParticleEmitter.lifetime", minimum=0,
                                        exclusive_minimum=True)  # fmt: skip
        self._start = bounded_scalar(start, "ParticleEmitter.start")
        if not isinstance(seed, (int, np.integer)) or isinstance(seed, bool):
            raise ValidationError(f"ParticleEmitter.seed: expected an integer, got {seed!r}")
        self._seed = int(seed)
        if max_particles is not None and (not isinstance(max_particles, (int, np.integer))
                                          or max_particles < 1):  # fmt: skip
            raise ValidationError(
                f"ParticleEmitter.max_particles: expected an integer >= 1 or None, "
                f"got {max_particles!r}"
            )
        self._max_particles = None if max_particles is None else int(max_particles)
        self.velocity = velocity
        self.spread = spread
        self.speed_spread = speed_spread
        self.gravity = gravity
        self.emit_radius = emit_radius
        self.size = size
        self.size_end = size_end
        self.color = color
        self.color_end = color_end
        self.opacity_end = opacity_end
        self._set_style(size_space, shape, sprite, opacity, blending, sort, soft)
        live_drawables.register(self)
        self._init_object_id(object_id)
        self._poses = _PoseMemo()
        self._time = 0.0

    @property
    def time(self) -> float:
        """The scene time of the last evaluated frame (0 before any): what is drawn."""
        return self._time

    def evaluate_animation(self, time: float) -> None:
        super().evaluate_animation(time)
        self._time = float(time)

    # -- read-only definition ------------------------------------------------------------------
    rate = property(lambda self: self._rate, doc="Particles per second (read-only).")
    lifetime = property(lambda self: self._lifetime, doc="Seconds per particle (read-only).")
    seed = property(lambda self: self._seed, doc="Seed of the draws (read-only).")
    start = property(lambda self: self._start, doc="Birth time of particle 0 (read-only).")
    max_particles = property(lambda self: self._max_particles,
                             doc="Cap on live particles, or None (read-only).")  # fmt: skip

    @property
    def capacity(self) -> int:
        """The most particles alive at once: ``min(max_particles, floor(rate lifetime) + 1)``."""
        most = int(np.floor(self._rate * self._lifetime)) + 1
        return most if self._max_particles is None else min(most, self._max_particles)

    def translucent(self) -> bool:
        ends = self.opacity_end is not None and self.opacity_end < 1.0
        return super().translucent() or ends

    # -- the closed form -----------------------------------------------------------------------
    def frame_at(self, time: float) -> EmitterFrame:
        """The particles alive at ``time`` (seconds, the scene time), oldest first."""
        time = float(time)
        first, stop = alive_range(time, self._rate, self._lifetime, self._start,
                                  self._max_particles)  # fmt: skip
        k = np.arange(first, stop, dtype=np.int64)
        births = self._start + k / self._rate
        ages = np.maximum(time - births, 0.0)
        poses = self._birth_poses(k, births)
        seed = self._seed
        speed = float(np.linalg.norm(self._velocity))
        if speed > 0:
            directions = cone_directions(self._velocity / speed, self.spread,
                                         uniforms(seed, k, 0), uniforms(seed, k, 1))  # fmt: skip
            speeds = speed * (1.0 + self.speed_spread * (2.0 * uniforms(seed, k, 2) - 1.0))
            local_v = directions * speeds[:, None]
            if poses.ndim == 2:  # a still emitter: one rotation for all
                rot = poses[:3, :3] / np.linalg.norm(poses[:3, :3], axis=0)
                v = local_v @ rot.T
            else:
                rot = poses[:, :3, :3]
                rot = rot / np.linalg.norm(rot, axis=1, keepdims=True)  # columns: no scale
                v = np.einsum("kij,kj->ki", rot, local_v)
        else:
            v = np.zeros((len(k), 3))
        p0 = np.broadcast_to(poses[..., :3, 3], (len(k), 3)).copy()
        if self.emit_radius > 0:
            p0 += ball_offsets(self.emit_radius, uniforms(seed, k, 3), uniforms(seed, k, 4),
                               uniforms(seed, k, 5))  # fmt: skip
        a = ages[:, None]
        positions = p0 + v * a + 0.5 * self._gravity * a * a
        life = ages / self._lifetime
        sizes = _lerp(self.size, self.size_end, life)
        rgb = _lerp(self._color, self._color_end, life[:, None])
        alpha = _lerp(self.opacity, self.opacity_end, life)
        rgb = np.broadcast_to(rgb, (len(k), 3))
        colors = np.concatenate([rgb, np.broadcast_to(alpha, (len(k),))[:, None]], axis=1)
        return EmitterFrame(k, ages, positions, np.broadcast_to(sizes, (len(k),)).copy(),
                            colors)  # fmt: skip

    def _birth_poses(self, k: np.ndarray, births: np.ndarray) -> np.ndarray:
        """(M, 4, 4) world matrices of the emitter at each birth time (memoized per k), or
        its one (4, 4) world matrix when no transform of its chain is animated."""
        chain = []
        node = self
        while node is not None:
            chain.append(node)
            node = node.parent
        tracks = [[n.track(name) for name in _TRS] for n in chain]
        if not any(t is not None for row in tracks for t in row):
            return self.world_matrix
        key = tuple((id(t), len(t), t.interpolation, t.loop) if t is not None else None
                    for row in tracks for t in row)  # fmt: skip
        memo = self._poses
        if key != memo.key:
            memo.poses, memo.key = {}, key
        poses = np.empty((len(k), 4, 4))
        for row, (index, birth) in enumerate(zip(k.tolist(), births.tolist(), strict=True)):
            pose = memo.poses.get(index)
            if pose is None:
                pose = np.eye(4)
                for n, node_tracks in zip(chain, tracks, strict=True):
                    pose = _local_matrix_at(n, node_tracks, birth) @ pose
                memo.poses[index] = pose
            poses[row] = pose
        if len(memo.poses) > 4 * max(len(k), 1024):  # keep the memo near the live set
            first = int(k[0]) if len(k) else 0
            memo.poses = {i: p for i, p in memo.poses.items() if i >= first}
        return poses


class _PoseMemo:
    """Birth poses by particle number (an object, so the animation walk does not enter it)."""

    def __init__(self):
        self.poses: dict[int, np.ndarray] = {}
        self.key = None


def _local_matrix_at(node, tracks, time: float) -> np.ndarray:
    if all(t is None for t in tracks):
        return node.transform.matrix
    values = [
        t.value_at(time) if t is not None else getattr(node.transform, name)
        for t, name in zip(tracks, _TRS, strict=True)
    ]
    return compose_trs(*values)


def _lerp(start, end, u):
    if end is None:
        return start
    return start + (np.asarray(end) - start) * u
