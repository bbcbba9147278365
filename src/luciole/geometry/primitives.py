"""Procedural primitives: plane, box, sphere, cylinder, cone and torus.

Every primitive is centred at the origin, has unit outward normals, counter-clockwise front
faces (seen from outside) and texture coordinates with ``v = 0`` at the bottom of the image,
as in OpenGL. Texture space is never mirrored: on every triangle ``u`` grows to the right and
``v`` upward when the front face is seen from outside.

Curved surfaces are built as parametric grids ``P(u, v)`` where ``dP/du x dP/dv`` points
outward, so the quad ``(i, j), (i+1, j), (i+1, j+1), (i, j+1)`` is counter-clockwise. Around
the Y axis the angle ``phi = 2 pi u + pi`` runs from the back (``-Z``, the texture seam) through
``+X`` to the front (``+Z``, ``u = 0.5``), with horizontal direction ``(sin phi, 0, cos phi)``.
"""

from __future__ import annotations

import functools
import numbers

import numpy as np

from luciole.errors import ValidationError
from luciole.geometry.geometry import Geometry
from luciole.math.vectors import as_finite_scalar

__all__ = ["MAX_VERTICES", "box", "cone", "cylinder", "plane", "sphere", "torus"]

#: The most vertices a primitive may have (2**24, a 4096 x 4096 grid: about 0.5 GB on the GPU
#: and 2 GB while it is built); more segments are refused before any memory is taken.
MAX_VERTICES = 2**24


def plane(
    width: float = 1.0, depth: float = 1.0, width_segments: int = 1, depth_segments: int = 1
) -> Geometry:
    """A flat rectangle in the XZ plane, facing ``+Y``.

    Parameters
    ----------
    width, depth : float, > 0, default 1.0
        Extent along X and along Z (scene units).
    width_segments, depth_segments : int, >= 1, default 1
        Number of grid cells along X and along Z.

    Returns
    -------
    Geometry
        ``(width_segments + 1) * (depth_segments + 1)`` vertices. ``u = 0`` at ``x = -width/2``;
        ``v = 0`` at the near edge ``z = +depth/2`` (seen from above with ``-Z`` up, as a floor).
    """
    width, depth = _size(width, "width"), _size(depth, "depth")
    nu, nv = (
        _count(width_segments, "width_segments", 1),
        _count(depth_segments, "depth_segments", 1),
    )
    _check_grid(nu, nv, "width_segments", "depth_segments")
    u, v = _grid_uv(nu, nv)
    x, z = (u - 0.5) * width, (0.5 - v) * depth
    positions = np.stack([x, np.zeros_like(x), z], axis=-1)
    normals = np.broadcast_to([0.0, 1.0, 0.0], positions.shape)
    return _geometry(positions, normals, u, v, _grid_indices(nu, nv), "plane", closed=False)


def box(width: float = 1.0, height: float = 1.0, depth: float = 1.0) -> Geometry:
    """An axis-aligned box with flat (per-face) normals.

    Parameters
    ----------
    width, height, depth : float, > 0, default 1.0
        Extent along X, Y and Z (scene units).

    Returns
    -------
    Geometry
        24 vertices (4 per face, so each face keeps its own normal) and 12 triangles. Each
        face maps the whole texture, ``u`` and ``v`` in [0, 1], upright when seen from outside
        (side faces with ``+Y`` up; the top with ``-Z`` up; the bottom with ``+Z`` up).
    """
    half = np.array([_size(width, "width"), _size(height, "height"), _size(depth, "depth")]) / 2
    corners, normals, uvs, indices = _unit_box()
    return Geometry(corners * half, normals, uvs, indices, name="box", closed=True)


#: The box's faces, +X, -X, +Y, -Y, +Z, -Z: (outward normal, texture right, texture up) with
#: right x up = normal, so counter-clockwise from outside.
BOX_FACES = (
    ((1, 0, 0), (0, 0, -1), (0, 1, 0)),
    ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
    ((0, 1, 0), (1, 0, 0), (0, 0, -1)),
    ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
    ((0, 0, 1), (1, 0, 0), (0, 1, 0)),
    ((0, 0, -1), (-1, 0, 0), (0, 1, 0)),
)


@functools.cache
def _unit_box() -> tuple[np.ndarray, ...]:
    """Corners (in [-1, 1]), normals, uvs and indices of the box, computed once."""
    faces = BOX_FACES
    corners_uv = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    positions, normals, uvs, indices = [], [], [], []
    for k, (n, right, up) in enumerate(faces):
        n, right, up = (np.array(a, dtype=np.float64) for a in (n, right, up))
        for s, t in corners_uv:
            positions.append(n + (2 * s - 1) * right + (2 * t - 1) * up)
            normals.append(n)
        uvs.append(corners_uv)
        base = 4 * k
        indices += [[base, base + 1, base + 2], [base, base + 2, base + 3]]
    arrays = (np.array(positions), np.array(normals), np.concatenate(uvs), np.array(indices))
    for array in arrays:
        array.setflags(write=False)
    return arrays


def sphere(radius: float = 1.0, segments: int = 64, rings: int = 32) -> Geometry:
    """A UV sphere.

    Parameters
    ----------
    radius : float, > 0, default 1.0
        Radius (scene units).
    segments : int, >= 3, default 64
        Number of slices around the Y axis (longitude).
    rings : int, >= 2, default 32
        Number of stacks from the south pole to the north pole (latitude).

    Returns
    -------
    Geometry
        ``(segments + 1) * (rings - 1) + 2 * segments`` vertices (the seam and the poles are
        duplicated so every vertex has one uv) and ``2 * segments * (rings - 1)`` triangles.
        ``u`` follows longitude, ``v`` latitude: ``v = 0`` at the south pole ``(0, -radius, 0)``.
        Normals are ``position / radius``.
    """
    radius = _size(radius, "radius")
    nu, nv = _count(segments, "segments", 3), _count(rings, "rings", 2)
    _check_grid(nu, nv, "segments", "rings")
    u, v = _grid_uv(nu, nv)
    theta = np.pi * (1.0 - v)  # polar angle from +Y
    normals = np.stack(
        [np.sin(theta) * _sin_phi(u), np.cos(theta), np.sin(theta) * _cos_phi(u)], axis=-1
    )
    normals[0] = [0.0, -1.0, 0.0]  # exact poles
    normals[-1] = [0.0, 1.0, 0.0]
    u = _centre_pole_u(u, nu)
    indices = _grid_indices(nu, nv, pole_bottom=True, pole_top=True)
    return _geometry(normals * radius, normals, u, v, indices, "sphere", closed=True)


def cylinder(
    radius: float = 1.0, height: float = 1.0, segments: int = 32, caps: bool = True
) -> Geometry:
    """A cylinder around the Y axis, from ``y = -height/2`` to ``y = +height/2``.

    Parameters
    ----------
    radius, height : float, > 0, default 1.0
        Radius and height (scene units).
    segments : int, >= 3, default 32
        Number of facets around the axis.
    caps : bool, default True
        Close both ends with flat discs; their vertices are separate from the side so the
        discs keep the normals ``(0, +-1, 0)`` and the edges stay sharp.

    Returns
    -------
    Geometry
        Side: ``u`` around (seam at ``-Z``), ``v`` from bottom (0) to top (1), normals
        ``(sin phi, 0, cos phi)``. Caps: planar uvs, the disc inscribed in the unit square.
    """
    radius, height = _size(radius, "radius"), _size(height, "height")
    n = _count(segments, "segments", 3)
    _check_grid(n, 3, "segments", None)
    u, v = _grid_uv(n, 1)
    normals = np.stack([_sin_phi(u), np.zeros_like(u), _cos_phi(u)], axis=-1)
    positions = normals * radius
    positions[..., 1] = (v - 0.5) * height
    parts = [(positions, normals, np.stack([u, v], axis=-1), _grid_indices(n, 1))]
    if _flag(caps, "caps"):
        parts += [_cap(radius, height / 2, n, up=True), _cap(radius, -height / 2, n, up=False)]
    return _merge(parts, "cylinder", closed=len(parts) == 3)


def cone(
    radius: float = 1.0, height: float = 1.0, segments: int = 32, cap: bool = True
) -> Geometry:
    """A cone around the Y axis: base disc at ``y = -height/2``, apex at ``y = +height/2``.

    Parameters
    ----------
    radius, height : float, > 0, default 1.0
        Base radius and height (scene units).
    segments : int, >= 3, default 32
        Number of facets around the axis.
    cap : bool, default True
        Close the base with a flat disc facing ``-Y``.

    Returns
    -------
    Geometry
        The side normals are perpendicular to the slanted surface::

            N = (height * sin phi, radius, height * cos phi) / sqrt(height^2 + radius^2)

        The apex is one vertex per facet, with the normal and ``u`` of the facet's middle.
        ``2 * segments + 1`` side vertices and ``segments`` side triangles.
    """
    radius, height = _size(radius, "radius"), _size(height, "height")
    n = _count(segments, "segments", 3)
    _check_grid(n, 3, "segments", None)
    u, v = _grid_uv(n, 1)
    slant = np.hypot(height, radius)
    phi_u = _centre_pole_u(u, n, bottom=False)  # the apex row takes the facet-middle angle
    normals = (
        np.stack(
            [height * _sin_phi(phi_u), np.full_like(u, radius), height * _cos_phi(phi_u)], axis=-1
        )
        / slant
    )
    ring = (1.0 - v) * radius  # the radius shrinks linearly to 0 at the apex
    positions = np.stack([ring * _sin_phi(u), (v - 0.5) * height, ring * _cos_phi(u)], axis=-1)
    side_uv = np.stack([phi_u, v], axis=-1)
    parts = [_drop_unused(positions, normals, side_uv, _grid_indices(n, 1, pole_top=True))]
    if _flag(cap, "cap"):
        parts.append(_cap(radius, -height / 2, n, up=False))
    return _merge(parts, "cone", closed=len(parts) == 2)


def torus(
    major_radius: float = 1.0,
    minor_radius: float = 0.25,
    major_segments: int = 48,
    minor_segments: int = 24,
) -> Geometry:
    """A ring torus lying in the XZ plane, around the Y axis.

    Parameters
    ----------
    major_radius : float, > minor_radius, default 1.0
        Distance from the centre to the middle of the tube (scene units).
    minor_radius : float, > 0, default 0.25
        Radius of the tube (scene units).
    major_segments : int, >= 3, default 48
        Number of tube sections around the Y axis.
    minor_segments : int, >= 3, default 24
        Number of facets around the tube.

    Returns
    -------
    Geometry
        With ``phi = 2 pi u + pi`` around Y and ``beta = 2 pi v + pi`` around the tube (``v = 0``
        on the inner equator, 0.5 on the outer one)::

            N = cos(beta) * (sin phi, 0, cos phi) + sin(beta) * (0, 1, 0)
            P = major_radius * (sin phi, 0, cos phi) + minor_radius * N
    """
    major = _size(major_radius, "major_radius")
    minor = _size(minor_radius, "minor_radius")
    if minor >= major:
        raise ValidationError(
            f"minor_radius: expected less than major_radius ({major}), got {minor} "
            "(the tube would cross the axis)"
        )
    nu = _count(major_segments, "major_segments", 3)
    nv = _count(minor_segments, "minor_segments", 3)
    _check_grid(nu, nv, "major_segments", "minor_segments")
    u, v = _grid_uv(nu, nv)
    beta = 2.0 * np.pi * v + np.pi
    around = np.stack([_sin_phi(u), np.zeros_like(u), _cos_phi(u)], axis=-1)
    normals = np.cos(beta)[..., None] * around
    normals[..., 1] = np.sin(beta)
    positions = major * around + minor * normals
    return _geometry(positions, normals, u, v, _grid_indices(nu, nv), "torus", closed=True)


# -- helpers ------------------------------------------------------------------------------------


def _size(value, name: str) -> float:
    if isinstance(value, bool):
        raise ValidationError(f"{name}: expected a positive number, got {value!r}")
    number = as_finite_scalar(value, name)
    if number <= 0.0:
        raise ValidationError(f"{name}: expected a positive number, got {value!r}")
    return number


def _count(value, name: str, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ValidationError(f"{name}: expected an integer >= {minimum}, got {value!r}")
    if value < minimum:
        raise ValidationError(f"{name}: expected an integer >= {minimum}, got {value}")
    return int(value)


def _check_grid(nu: int, nv: int, u_name: str, v_name: str | None) -> None:
    """Refuse a grid of more than :data:`MAX_VERTICES` vertices, naming its segment counts."""
    count = (nu + 1) * (nv + 1)
    if count > MAX_VERTICES:
        given = f"{u_name} = {nu}" + (f" and {v_name} = {nv}" if v_name else "")
        raise ValidationError(
            f"{u_name}: {given} make {count:,} vertices, more than a primitive may have "
            f"({MAX_VERTICES:,}, e.g. 4096 x 4096 segments); use fewer segments"
        )


def _flag(value, name: str) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise ValidationError(f"{name}: expected True or False, got {value!r}")
    return bool(value)


def _grid_uv(nu: int, nv: int) -> tuple[np.ndarray, np.ndarray]:
    """``u, v`` of an ``(nv + 1) x (nu + 1)`` grid, row ``j`` (v) major, column ``i`` (u) minor."""
    u, v = np.meshgrid(np.linspace(0.0, 1.0, nu + 1), np.linspace(0.0, 1.0, nv + 1))
    return u, v


def _sin_phi(u: np.ndarray) -> np.ndarray:
    return np.sin(2.0 * np.pi * u + np.pi)


def _cos_phi(u: np.ndarray) -> np.ndarray:
    return np.cos(2.0 * np.pi * u + np.pi)


def _centre_pole_u(u: np.ndarray, nu: int, bottom: bool = True, top: bool = True) -> np.ndarray:
    """Give each pole vertex the ``u`` of the middle of the one cell it serves.

    All vertices of a pole row coincide; column ``i`` serves cell ``i`` on the bottom row and
    cell ``i - 1`` on the top row (see :func:`_grid_indices`); the unused one is dropped later.
    """
    u = u.copy()
    column = np.arange(nu + 1)
    if bottom:
        u[0] = np.minimum((column + 0.5) / nu, 1.0)
    if top:
        u[-1] = np.maximum((column - 0.5) / nu, 0.0)
    return u


def _grid_indices(nu: int, nv: int, pole_bottom: bool = False, pole_top: bool = False):
    """Two CCW triangles per grid cell; degenerate triangles touching a pole row are dropped."""
    i, j = np.meshgrid(np.arange(nu), np.arange(nv))
    a = j * (nu + 1) + i
    b, c, d = a + 1, a + nu + 2, a + nu + 1
    lower = np.stack([a, b, c], axis=-1)  # degenerate on the bottom pole row (a == b)
    upper = np.stack([a, c, d], axis=-1)  # degenerate on the top pole row (c == d)
    keep_lower = np.ones((nv, nu), bool)
    keep_upper = np.ones((nv, nu), bool)
    if pole_bottom:
        keep_lower[0] = False
    if pole_top:
        keep_upper[-1] = False
    return np.concatenate([lower[keep_lower], upper[keep_upper]])


def _cap(radius: float, y: float, n: int, up: bool):
    """A flat disc at height ``y``: a centre vertex and a ring, facing +Y or -Y."""
    phi = 2.0 * np.pi * np.linspace(0.0, 1.0, n + 1) + np.pi
    x, z = np.sin(phi), np.cos(phi)
    positions = np.zeros((n + 2, 3))
    positions[1:, 0], positions[1:, 1], positions[1:, 2] = x * radius, y, z * radius
    positions[0, 1] = y
    sign = 1.0 if up else -1.0
    normals = np.broadcast_to([0.0, sign, 0.0], positions.shape)
    # Seen from outside the top has -Z up (v grows toward -Z), the bottom has +Z up.
    uvs = 0.5 + 0.5 * np.stack([positions[:, 0], -sign * positions[:, 2]], axis=-1) / radius
    k = np.arange(1, n + 1)
    centre = np.zeros(n, np.int64)
    tris = np.stack([centre, k, k + 1] if up else [centre, k + 1, k], axis=-1)
    return positions, normals, uvs, tris


def _merge(parts, name: str, closed: bool) -> Geometry:
    positions, normals, uvs, indices, offset = [], [], [], [], 0
    for p, n, uv, tris in parts:
        p, n, uv = (np.reshape(a, (-1, a.shape[-1])) for a in (p, n, uv))
        positions.append(p)
        normals.append(n)
        uvs.append(uv)
        indices.append(np.asarray(tris) + offset)
        offset += len(p)
    return Geometry(
        np.concatenate(positions),
        np.concatenate(normals),
        np.concatenate(uvs),
        np.concatenate(indices),
        name=name,
        closed=closed,
    )


def _geometry(positions, normals, u, v, indices, name: str, closed: bool) -> Geometry:
    uvs = np.stack([u, v], axis=-1)
    return _merge([_drop_unused(positions, normals, uvs, indices)], name, closed)


def _drop_unused(positions, normals, uvs, indices):
    """Remove the grid vertices no triangle uses (the last one of each pole row)."""
    flat = [np.reshape(a, (-1, a.shape[-1])) for a in (positions, normals, uvs)]
    used = np.zeros(len(flat[0]), bool)
    used[indices.reshape(-1)] = True
    remap = np.cumsum(used) - 1
    return (*(a[used] for a in flat), remap[indices])
