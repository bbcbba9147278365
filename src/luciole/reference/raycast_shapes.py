"""Analytic shapes for the ray caster: spheres, planes (finite or infinite) and boxes.

Each shape is the exact surface that one of luciole's primitives tessellates (same size
parameters, same local frame: centred at the origin, the plane in XZ facing +Y), placed in
the world by a local-to-world matrix (translation, rotation, any non-zero scale), with a
luciole material and the ``cast_shadow`` / ``receive_shadow`` flags of a mesh.
:meth:`Shape.mesh` builds the matching :class:`~luciole.scene.mesh.Mesh`, so a test states
its scene once and draws it both ways.

Rays are ``origin + t * direction`` in world space with ``direction`` of any length; a local
ray is the world ray mapped by the inverse matrix *without* renormalizing, so ``t`` is the
same parameter in both spaces (affine maps keep it).
"""

from __future__ import annotations

import math

import numpy as np

from luciole.geometry.primitives import BOX_FACES
from luciole.math.quaternion import quat_normalize
from luciole.math.transforms import compose_trs
from luciole.math.vectors import as_finite_vector


def _dot(a, b):
    return np.sum(a * b, axis=-1)


def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


class Shape:
    """Base of the analytic shapes: material, placement and shadow flags.

    Parameters
    ----------
    material : luciole.Material, optional
        Any luciole surface material; ``None`` is a default :class:`~luciole.PhongMaterial`.
    translation, rotation, scale
        The placement, as on a node (``rotation`` a unit quaternion ``(x, y, z, w)``, ``scale``
        one number or three); ignored when ``matrix`` is given.
    matrix : (4, 4) array, optional
        The local-to-world matrix itself (affine, invertible).
    cast_shadow, receive_shadow : bool, default True
        Whether the shape blocks light for others (and itself), and whether shadows fall on it.
    """

    def __init__(
        self,
        material=None,
        *,
        translation=(0.0, 0.0, 0.0),
        rotation=(0.0, 0.0, 0.0, 1.0),
        scale=1.0,
        matrix=None,
        cast_shadow: bool = True,
        receive_shadow: bool = True,
    ):
        from luciole.materials import PhongMaterial

        self.material = PhongMaterial() if material is None else material
        if matrix is None:
            scale = (scale,) * 3 if np.ndim(scale) == 0 else scale
            matrix = compose_trs(
                as_finite_vector(translation, 3, "translation"),
                quat_normalize(as_finite_vector(rotation, 4, "rotation")),
                as_finite_vector(scale, 3, "scale"),
            )
        self.matrix = np.array(matrix, np.float64)
        if self.matrix.shape != (4, 4):
            raise ValueError(f"{type(self).__name__}.matrix: expected 4x4, got {self.matrix.shape}")
        self.inverse = np.linalg.inv(self.matrix)
        # Normals transform by the inverse transpose (non-uniform scale keeps them normal).
        self.normal_matrix = self.inverse[:3, :3].T
        self.cast_shadow = bool(cast_shadow)
        self.receive_shadow = bool(receive_shadow)

    # -- world <-> local ---------------------------------------------------------------------
    def _local_ray(self, origin, direction):
        m = self.inverse
        return origin @ m[:3, :3].T + m[:3, 3], direction @ m[:3, :3].T

    def _local_point(self, point):
        return point @ self.inverse[:3, :3].T + self.inverse[:3, 3]

    # -- what each shape defines -------------------------------------------------------------
    def intersect(self, origin, direction, t_min, t_max) -> np.ndarray:
        """The smallest ``t`` in ``(t_min, t_max)`` where each ray meets the surface (inf where
        none); ``origin`` and ``direction`` are world-space (..., 3), the bounds broadcast."""
        o, d = self._local_ray(np.asarray(origin, np.float64), np.asarray(direction, np.float64))
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            candidates = self._local_candidates(o, d)
        best = np.full(o.shape[:-1], np.inf)
        for t in candidates:
            ok = (t > t_min) & (t < t_max) & (t < best)
            best = np.where(ok, t, best)
        return best

    def _local_candidates(self, o, d) -> list[np.ndarray]:
        raise NotImplementedError

    def surface(self, point):
        """World unit normal (outward / the plane's +Y side) and texture coordinates of the
        primitive at world points on the surface, ((..., 3), (..., 2))."""
        local = self._local_point(np.asarray(point, np.float64))
        normal, uv = self._local_surface(local)
        return _unit(normal @ self.normal_matrix.T), uv

    def _local_surface(self, p):
        raise NotImplementedError

    def geometry(self, **tessellation):
        """The luciole primitive this shape is the exact surface of."""
        raise NotImplementedError

    def mesh(self, **tessellation):
        """A :class:`~luciole.scene.mesh.Mesh` of this shape: its primitive (``tessellation``
        passed on, e.g. ``segments=``), material, matrix and shadow flags."""
        from luciole.scene.mesh import Mesh

        mesh = Mesh(self.geometry(**tessellation), self.material)
        mesh.matrix = self.matrix
        for flag in ("cast_shadow", "receive_shadow"):
            if not getattr(self, flag):
                if not isinstance(getattr(Mesh, flag, None), property):
                    raise NotImplementedError(f"this luciole's Mesh has no {flag}")
                setattr(mesh, flag, False)
        return mesh


class Sphere(Shape):
    """A sphere of ``radius`` around the local origin (``luciole.geometry.sphere``)."""

    def __init__(self, radius: float = 1.0, material=None, **placement):
        super().__init__(material, **placement)
        self.radius = float(radius)

    def _local_candidates(self, o, d):
        a = _dot(d, d)
        b = _dot(o, d)
        c = _dot(o, o) - self.radius**2
        disc = b * b - a * c
        root = np.sqrt(np.where(disc >= 0.0, disc, np.nan))
        # The nearer root written without cancellation, the farther from the product a*t0*t1 = c.
        q = -(b + np.copysign(root, b))
        return [q / a, c / q]

    def _local_surface(self, p):
        n = p / self.radius
        theta = np.arccos(np.clip(n[..., 1], -1.0, 1.0))  # polar angle from +Y
        phi = np.arctan2(n[..., 0], n[..., 2])  # horizontal direction (sin phi, 0, cos phi)
        u = np.mod((phi - np.pi) / (2.0 * np.pi), 1.0)
        return n, np.stack([u, 1.0 - theta / np.pi], axis=-1)

    def geometry(self, segments: int = 128, rings: int = 64, **_):
        from luciole.geometry import sphere

        return sphere(self.radius, segments, rings)


class Plane(Shape):
    """A rectangle ``width`` x ``depth`` in the local XZ plane facing +Y
    (``luciole.geometry.plane``); ``math.inf`` for both makes the infinite plane ``y = 0``.
    It is two-sided like an open mesh: seen from below it is lit on its lower side."""

    def __init__(self, width: float = 1.0, depth: float = 1.0, material=None, **placement):
        super().__init__(material, **placement)
        self.width, self.depth = float(width), float(depth)

    @property
    def infinite(self) -> bool:
        return math.isinf(self.width) or math.isinf(self.depth)

    def _local_candidates(self, o, d):
        t = -o[..., 1] / d[..., 1]
        x, z = o[..., 0] + t * d[..., 0], o[..., 2] + t * d[..., 2]
        inside = (np.abs(x) <= self.width / 2) & (np.abs(z) <= self.depth / 2)
        return [np.where(inside, t, np.inf)]

    def _local_surface(self, p):
        normal = np.broadcast_to([0.0, 1.0, 0.0], p.shape)
        # An infinite plane repeats the unit square's mapping.
        w = 1.0 if math.isinf(self.width) else self.width
        d = 1.0 if math.isinf(self.depth) else self.depth
        return normal, np.stack([p[..., 0] / w + 0.5, 0.5 - p[..., 2] / d], axis=-1)

    def geometry(self, width_segments: int = 1, depth_segments: int = 1, **_):
        from luciole.geometry import plane

        if self.infinite:
            raise ValueError("an infinite Plane has no mesh: give it a finite width and depth")
        return plane(self.width, self.depth, width_segments, depth_segments)


#: The box's faces in the primitive's order: (outward normal, texture right, texture up).
_BOX_FACES = np.array(BOX_FACES, np.float64)


class Box(Shape):
    """A box ``width`` x ``height`` x ``depth`` centred at the local origin
    (``luciole.geometry.box``); rotate or scale it through the placement."""

    def __init__(
        self, width: float = 1.0, height: float = 1.0, depth: float = 1.0, material=None,
        **placement,
    ):  # fmt: skip
        super().__init__(material, **placement)
        self.half = np.array([width, height, depth], np.float64) / 2.0

    def _local_candidates(self, o, d):
        t1, t2 = (-self.half - o) / d, (self.half - o) / d
        # A ray parallel to a slab is inside it for every t, or for none.
        parallel = d == 0.0
        inside = np.abs(o) <= self.half
        low = np.where(parallel, np.where(inside, -np.inf, np.inf), np.minimum(t1, t2))
        high = np.where(parallel, np.where(inside, np.inf, -np.inf), np.maximum(t1, t2))
        t_near, t_far = low.max(axis=-1), high.min(axis=-1)
        meets = t_near <= t_far
        return [np.where(meets, t_near, np.inf), np.where(meets, t_far, np.inf)]

    def _local_surface(self, p):
        scaled = p / self.half
        axis = np.argmax(np.abs(scaled), axis=-1)
        positive = np.take_along_axis(scaled, axis[..., None], -1)[..., 0] > 0
        face = 2 * axis + np.where(positive, 0, 1)
        normal, right, up = (_BOX_FACES[face, k] for k in range(3))
        u = 0.5 + 0.5 * _dot(scaled, right)
        v = 0.5 + 0.5 * _dot(scaled, up)
        return normal, np.stack([u, v], axis=-1)

    def geometry(self, **_):
        from luciole.geometry import box

        return box(*(2.0 * self.half))
