"""Triangle geometry: positions, normals, texture coordinates and indices (pure data)."""

from __future__ import annotations

import itertools

import numpy as np

from luciole.changes import CHANGES
from luciole.errors import ValidationError
from luciole.math.vectors import FLOAT32_MAX

_ids = itertools.count(1)


class FrozenArray(np.ndarray):
    """A read-only NumPy array whose item assignment explains what to do instead.

    The arrays of a :class:`Geometry` are these: writing into one in place would bypass the
    validation (NaN, float32 range) and the GPU re-upload, so it raises
    :class:`~luciole.errors.ValidationError` naming the attribute. Arrays computed from them
    (``g.positions * 2``) are ordinary writable arrays.
    """

    _owner_name = "array"

    def __setitem__(self, key, value) -> None:
        if self.flags.writeable:
            super().__setitem__(key, value)
            return
        raise ValidationError(
            f"{self._owner_name} is read-only: assign a whole new array "
            f"({self._owner_name} = new) or call set_arrays(), which validate it and upload "
            "it again; write into a copy (.copy()) to compute one"
        )

    # ``g.positions += d`` computes a new array, which the attribute's setter then validates
    # (the in-place form of a read-only array would fail with NumPy's terse message).
    def __iadd__(self, other):
        return self + other if not self.flags.writeable else super().__iadd__(other)

    def __isub__(self, other):
        return self - other if not self.flags.writeable else super().__isub__(other)

    def __imul__(self, other):
        return self * other if not self.flags.writeable else super().__imul__(other)

    def __itruediv__(self, other):
        return self / other if not self.flags.writeable else super().__itruediv__(other)

    def __array_finalize__(self, obj) -> None:
        self._owner_name = getattr(obj, "_owner_name", "array")


def _frozen(array: np.ndarray, name: str) -> FrozenArray:
    frozen = array.view(FrozenArray)
    frozen._owner_name = f"Geometry.{name}"
    frozen.flags.writeable = False
    return frozen


class Geometry:
    """An indexed triangle mesh.

    Attributes
    ----------
    positions : (N, 3) float32
        Vertex positions in the mesh's local space.
    normals : (N, 3) float32
        Unit vertex normals.
    uvs : (N, 2) float32
        Texture coordinates, ``v = 0`` at the bottom of the image as in OpenGL (zeros when
        none were given: :attr:`has_uvs` is then False).
    indices : (M, 3) uint32
        Counter-clockwise triangles (front faces).
    tangents : (N, 4) float32
        Unit tangents ``T = dP/du`` and the handedness ``w = ±1`` of the frame
        ``(T, B = w * cross(N, T), N)`` that tangent-space normal maps are read in: given
        (glTF's ``TANGENT``), or computed on first use from positions, normals and uvs
        (:func:`luciole.geometry.tangents.vertex_tangents`, MikkTSpace on the usual meshes).
    colors : (N, 4) float32 or None
        Linear RGBA vertex colours (glTF's ``COLOR_0``, a PLY or OBJ file's vertex colours,
        or given as (N, 3) RGB with alpha 1), interpolated over each triangle. Every material
        multiplies its base colour by them: Phong's ``Ka`` and ``Kd`` (not ``Ks``), toon's
        colour and ambient, the cartoon texture's colour, ``C = C_material * c_vertex``, and
        the fragment's alpha by ``a_vertex`` (it matters where the material blends or cuts
        out). None (default): no colour attribute at all, the material's colour alone.
    uvs1 : (N, 2) float32 or None
        A second set of texture coordinates (glTF's ``TEXCOORD_1``, v up like :attr:`uvs`),
        read by textures whose ``uv_set`` is 1 (occlusion maps often use it).
    joints, weights : (N, 4) uint16 and float32, or None
        The skin joints each vertex follows and their weights (glTF's ``JOINTS_0`` /
        ``WEIGHTS_0``), used by a :class:`~luciole.scene.Mesh` with a
        :class:`~luciole.scene.skin.Skin`; given together.
    morph_positions, morph_normals : (K, N, 3) float32, or None
        Morph targets: per-target position and normal deltas, blended by the mesh's
        ``morph_weights`` (``morph_normals`` may be None: the normals stay).

    ``version`` grows whenever the arrays are replaced, so the renderer uploads a geometry
    again only after it changed. The arrays are read-only (:class:`FrozenArray`): assign a
    new one (``g.positions = p``, validated like the constructor's and uploaded again) or
    call :meth:`set_arrays`. Assigning ``positions`` or ``indices`` recomputes normals that
    were computed (not given); given normals and uvs are kept when the vertex count stays.

    ``closed`` says whether the surface is closed and consistently wound with its front faces
    outward (a solid): the renderer culls back faces of closed geometry by default. ``None``
    (default) detects it from the arrays on first use; primitives and loaded files set it.
    """

    def __init__(self, positions, normals=None, uvs=None, indices=None, *, name=None,
                 closed: bool | None = None, tangents=None, colors=None, joints=None,
                 weights=None, morph_positions=None, morph_normals=None,
                 uvs1=None):  # fmt: skip
        self.name = name
        self.id = next(_ids)
        self.version = 0
        self.set_arrays(positions, normals, uvs, indices, closed=closed, tangents=tangents,
                        colors=colors, joints=joints, weights=weights,
                        morph_positions=morph_positions, morph_normals=morph_normals,
                        uvs1=uvs1)  # fmt: skip

    def set_arrays(self, positions, normals=None, uvs=None, indices=None, *,
                   closed: bool | None = None, tangents=None, colors=None, joints=None,
                   weights=None, morph_positions=None, morph_normals=None,
                   uvs1=None) -> None:  # fmt: skip
        """Replace the arrays (validated); missing normals are computed, missing uvs are 0.

        ``closed`` as for the constructor (``None``: detected again from the new arrays).
        ``tangents``: (N, 4) ``(Tx, Ty, Tz, w)`` as a file stores them (glTF ``TANGENT``;
        ``w`` is taken as its sign, 0 as +1) or (N, 3) with ``w = 1``; ``None`` (default)
        computes them from the uvs on first use. ``colors``: (N, 3) or (N, 4) linear vertex
        colours, finite and >= 0 (see the class docstring); ``None`` (default): none.
        ``joints`` and ``weights`` (skinning, given together) and ``morph_positions`` /
        ``morph_normals`` (morph targets), ``uvs1`` (a second uv set): see the class
        docstring.
        """
        positions = _array(positions, np.float32, 3, "positions")
        n = len(positions)
        if indices is None:
            if n % 3:
                raise ValidationError(f"positions: {n} vertices is not a whole number of triangles")
            indices = np.arange(n, dtype=np.uint32).reshape(-1, 3)
        indices = np.asarray(indices)
        if indices.size and (indices.min() < 0 or indices.max() >= n):
            raise ValidationError(f"indices: expected values in [0, {n}), got {indices.max()}")
        indices = _array(indices, np.uint32, 3, "indices")
        normals_given = normals
        normals = vertex_normals(positions, indices) if normals is None else normals
        normals = _array(normals, np.float32, 3, "normals", rows=n)
        self._has_uvs = uvs is not None
        uvs = np.zeros((n, 2), np.float32) if uvs is None else uvs
        uvs = _array(uvs, np.float32, 2, "uvs", rows=n)
        if tangents is not None:
            tangents = _frozen(_tangent_array(tangents, n), "tangents")
        self._given_tangents = tangents
        self._colors = None if colors is None else _frozen(_color_array(colors, n), "colors")
        self._uvs1 = None
        if uvs1 is not None:
            self._uvs1 = _frozen(_array(uvs1, np.float32, 2, "uvs1", rows=n), "uvs1")
        self._set_deformation(n, joints, weights, morph_positions, morph_normals)
        self._computed_normals = normals_given is None
        self._positions, self._normals = (
            _frozen(positions, "positions"),
            _frozen(normals, "normals"),
        )
        self._uvs, self._indices = _frozen(uvs, "uvs"), _frozen(indices, "indices")
        self.version += 1
        self._closed = None if closed is None else bool(closed)
        self._derived: dict = {}  # values computed from the arrays, for this version

    # -- the arrays: read-only, replaced through set_arrays ---------------------------------
    @property
    def positions(self) -> FrozenArray:
        """(N, 3) float32 vertex positions (read-only; assign a new array to change them)."""
        return self._positions

    @positions.setter
    def positions(self, value) -> None:
        self._replace(positions=value)

    @property
    def normals(self) -> FrozenArray:
        """(N, 3) float32 unit vertex normals (read-only; assign a new array)."""
        return self._normals

    @normals.setter
    def normals(self, value) -> None:
        self._replace(normals=value)

    @property
    def uvs(self) -> FrozenArray:
        """(N, 2) float32 texture coordinates (read-only; assign a new array)."""
        return self._uvs

    @uvs.setter
    def uvs(self, value) -> None:
        self._replace(uvs=value)

    @property
    def has_uvs(self) -> bool:
        """Whether texture coordinates were given (not the zeros put in their place).

        Normal maps need them: a mesh without uvs and a normal-mapped material is refused.
        """
        return self._has_uvs

    @property
    def tangents(self) -> FrozenArray:
        """(N, 4) float32 unit tangents and handedness (see the class docstring; read-only).

        Given ones are returned as given (``w`` as ±1); otherwise computed once per version
        of the arrays from positions, normals and uvs.
        """
        if self._given_tangents is not None:
            return self._given_tangents
        tangents = self._derived.get("tangents")
        if tangents is None:
            from luciole.geometry.tangents import vertex_tangents

            computed = vertex_tangents(self._positions, self._normals, self._uvs, self._indices)
            tangents = self._derived["tangents"] = _frozen(computed, "tangents")
        return tangents

    @tangents.setter
    def tangents(self, value) -> None:
        self._replace(tangents=value)

    @property
    def tangents_given(self) -> bool:
        """Whether :attr:`tangents` came with the arrays (a file's) rather than computed."""
        return self._given_tangents is not None

    @property
    def uvs1(self) -> FrozenArray | None:
        """(N, 2) float32 second texture coordinates, or None (read-only; assign a new array,
        or None to remove them)."""
        return self._uvs1

    @uvs1.setter
    def uvs1(self, value) -> None:
        self._replace(uvs1=value)

    @property
    def colors(self) -> FrozenArray | None:
        """(N, 4) float32 linear RGBA vertex colours, or None (see the class docstring).

        Assign (N, 3) or (N, 4) values to set them (validated, uploaded again), None to
        remove them.
        """
        return self._colors

    @colors.setter
    def colors(self, value) -> None:
        self._replace(colors=value)

    @property
    def has_colors(self) -> bool:
        """Whether the geometry has vertex colours (the renderer then reads ``a_color``)."""
        return self._colors is not None

    def _set_deformation(self, n, joints, weights, morph_positions, morph_normals) -> None:
        from luciole.geometry import deformation as d

        if (joints is None) != (weights is None):
            raise ValidationError("joints and weights: give both (a skinned geometry) or neither")
        self._joints = None if joints is None else _frozen(d.joint_array(joints, n), "joints")
        self._weights = None if weights is None else _frozen(d.weight_array(weights, n), "weights")
        if morph_positions is None and morph_normals is not None:
            raise ValidationError("morph_normals: given without morph_positions")
        self._morph_positions = (
            None
            if morph_positions is None
            else _frozen(d.morph_array(morph_positions, n, "morph_positions"), "morph_positions")
        )
        self._morph_normals = None
        if morph_normals is not None:
            normals = d.morph_array(morph_normals, n, "morph_normals")
            if len(normals) != len(self._morph_positions):
                raise ValidationError(
                    f"morph_normals: {len(normals)} targets, morph_positions has "
                    f"{len(self._morph_positions)}"
                )
            self._morph_normals = _frozen(normals, "morph_normals")

    @property
    def joints(self) -> FrozenArray | None:
        """(N, 4) uint16 skin joint indices per vertex, or None (see the class docstring)."""
        return self._joints

    @property
    def weights(self) -> FrozenArray | None:
        """(N, 4) float32 skin weights per vertex, or None (see the class docstring)."""
        return self._weights

    def set_skin_weights(self, joints, weights) -> None:
        """Replace (or with ``None, None`` remove) the skin joints and weights together."""
        self._replace(joints=joints, weights=weights)

    @property
    def morph_positions(self) -> FrozenArray | None:
        """(K, N, 3) float32 morph-target position deltas, or None."""
        return self._morph_positions

    @property
    def morph_normals(self) -> FrozenArray | None:
        """(K, N, 3) float32 morph-target normal deltas, or None."""
        return self._morph_normals

    @property
    def morph_target_count(self) -> int:
        return 0 if self._morph_positions is None else len(self._morph_positions)

    def set_morph_targets(self, positions, normals=None) -> None:
        """Replace (or with ``None`` remove) the morph targets' deltas."""
        self._replace(morph_positions=positions, morph_normals=normals)

    @property
    def indices(self) -> FrozenArray:
        """(M, 3) uint32 counter-clockwise triangles (read-only; assign a new array)."""
        return self._indices

    @indices.setter
    def indices(self, value) -> None:
        self._replace(indices=value)

    def _replace(self, **new) -> None:
        """:meth:`set_arrays` with one array replaced and the others kept where they fit."""
        positions = new.get("positions", self._positions)
        count = len(np.asarray(positions).reshape(-1, 3)) if "positions" in new else None
        same_count = count is None or count == len(self._positions)
        keep_normals = not self._computed_normals and same_count
        keep_uvs = self._has_uvs and same_count
        geometry_changed = "positions" in new or "indices" in new
        self.set_arrays(
            positions,
            new.get("normals", self._normals if keep_normals else None),
            new.get("uvs", self._uvs if keep_uvs else None),
            new.get("indices", self._indices),
            closed=None if geometry_changed else self._closed,
            tangents=new.get("tangents", self._given_tangents if same_count else None),
            colors=new.get("colors", self._colors if same_count else None),
            **{
                key: new.get(key, getattr(self, "_" + key) if same_count else None)
                for key in ("joints", "weights", "morph_positions", "morph_normals", "uvs1")
            },
        )

    @property
    def closed(self) -> bool:
        """Closed, consistently wound, front faces outward (see the class docstring)."""
        if self._closed is None:
            self._closed = is_closed(self.positions, self.indices)
        return self._closed

    @closed.setter
    def closed(self, value: bool | None) -> None:
        self._closed = None if value is None else bool(value)
        CHANGES.changed_structure()  # which faces frames cull

    @property
    def bounding_sphere(self) -> tuple[np.ndarray, float]:
        """``(centre, radius)`` of a sphere holding every vertex (centre of the bounds)."""
        sphere = self._derived.get("sphere")
        if sphere is None:
            low, high = self.bounds.astype(np.float64)
            centre = (low + high) / 2.0
            offsets = self.positions.astype(np.float64) - centre
            radius = float(np.sqrt((offsets * offsets).sum(axis=1).max())) if len(offsets) else 0.0
            sphere = self._derived["sphere"] = (centre, radius)
        return sphere

    def __repr__(self) -> str:
        label = f" {self.name!r}" if self.name else ""
        return f"<Geometry{label}: {self.vertex_count} vertices, {self.triangle_count} triangles>"

    @property
    def vertex_count(self) -> int:
        return len(self.positions)

    @property
    def triangle_count(self) -> int:
        return len(self.indices)

    @property
    def bounds(self) -> np.ndarray:
        """``[[xmin, ymin, zmin], [xmax, ymax, zmax]]`` of the positions."""
        if not len(self.positions):
            return np.zeros((2, 3), np.float32)
        return np.stack([self.positions.min(axis=0), self.positions.max(axis=0)])

    def interleaved(self) -> np.ndarray:
        """Vertex data as one float32 array, per vertex ``position(3) normal(3) uv(2)``."""
        return np.hstack([self.positions, self.normals, self.uvs]).astype(np.float32)


def _array(value, dtype, columns: int, name: str, rows: int | None = None) -> np.ndarray:
    try:
        array = np.asarray(value, dtype=np.float64 if dtype == np.float32 else np.int64)
    except (TypeError, ValueError):
        raise ValidationError(f"{name}: expected a numeric array") from None
    if array.ndim == 1 and array.size % columns == 0:
        array = array.reshape(-1, columns)
    if array.ndim != 2 or array.shape[1] != columns:
        raise ValidationError(f"{name}: expected shape (N, {columns}), got {array.shape}")
    if rows is not None and len(array) != rows:
        raise ValidationError(f"{name}: expected {rows} rows (one per vertex), got {len(array)}")
    if dtype == np.float32 and not np.all(np.isfinite(array)):
        bad = int(np.flatnonzero(~np.isfinite(array).all(axis=1))[0])
        raise ValidationError(
            f"{name}: expected finite numbers, row {bad} is {tuple(array[bad].tolist())}"
        )
    if dtype == np.float32 and array.size and float(np.abs(array).max()) > FLOAT32_MAX:
        bad = int(np.flatnonzero((np.abs(array) > FLOAT32_MAX).any(axis=1))[0])
        raise ValidationError(
            f"{name}: row {bad} is {tuple(array[bad].tolist())}, beyond what the GPU can "
            f"represent (float32 holds magnitudes up to {FLOAT32_MAX:.3g})"
        )
    return np.ascontiguousarray(array, dtype=dtype)


def _tangent_array(value, rows: int) -> np.ndarray:
    """(rows, 4) float32 tangents: unit xyz (zero rows refused), w as its sign (0: +1)."""
    array = np.asarray(value, dtype=np.float64) if not isinstance(value, np.ndarray) else value
    columns = array.shape[-1] if array.ndim == 2 else 4
    array = _array(array, np.float32, columns if columns in (3, 4) else 4, "tangents", rows=rows)
    xyz = array[:, :3].astype(np.float64)
    length = np.linalg.norm(xyz, axis=1)
    if np.any(length < 1e-12):
        bad = int(np.flatnonzero(length < 1e-12)[0])
        raise ValidationError(f"tangents: row {bad} is a zero vector; expected a direction")
    w = array[:, 3] if array.shape[1] == 4 else np.ones(rows)
    return np.column_stack([xyz / length[:, None], np.where(w < 0, -1.0, 1.0)]).astype(np.float32)


def _color_array(value, rows: int) -> np.ndarray:
    """(rows, 4) float32 RGBA: RGB given alpha 1; negative values refused."""
    array = np.asarray(value, dtype=np.float64) if not isinstance(value, np.ndarray) else value
    columns = array.shape[-1] if array.ndim == 2 and array.shape[-1] in (3, 4) else 4
    array = _array(array, np.float32, columns, "colors", rows=rows)
    if array.size and float(array.min()) < 0.0:
        bad = int(np.flatnonzero((array < 0).any(axis=1))[0])
        raise ValidationError(
            f"colors: row {bad} is {tuple(array[bad].tolist())}; expected values >= 0 "
            "(linear RGB or RGBA)"
        )
    if columns == 3:
        array = np.column_stack([array, np.ones(rows, np.float32)])
    return np.ascontiguousarray(array, np.float32)


def vertex_normals(positions: np.ndarray, indices: np.ndarray) -> np.ndarray:
    """Area-weighted smooth vertex normals of an indexed triangle mesh."""
    p = np.asarray(positions, np.float64)
    tri = np.asarray(indices, np.int64).reshape(-1, 3)
    face = np.cross(p[tri[:, 1]] - p[tri[:, 0]], p[tri[:, 2]] - p[tri[:, 0]])
    normals = np.zeros_like(p)
    for k in range(3):
        np.add.at(normals, tri[:, k], face)
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    fallback = np.array([0.0, 1.0, 0.0])
    return np.where(length > 1e-20, normals / np.maximum(length, 1e-20), fallback)


def is_closed(positions: np.ndarray, indices: np.ndarray) -> bool:
    """Whether the triangles bound a solid with front (counter-clockwise) faces outward.

    Vertices at the same position (within 1e-6 of the extent) are welded, so uv seams and
    split normals do not open the surface; degenerate triangles (sphere poles) are ignored.
    Closed means every directed edge appears once and its reverse once (watertight and
    consistently wound), and the enclosed signed volume is positive (not inside out).
    """
    p = np.asarray(positions, np.float64)
    tri = np.asarray(indices, np.int64).reshape(-1, 3)
    if not len(tri):
        return False
    extent = float(np.ptp(p, axis=0).max()) or 1.0
    grid = np.round((p - p.min(axis=0)) / (extent * 1e-6)).astype(np.int64)  # < 2**20 each
    keys = (grid[:, 0] << 42) | (grid[:, 1] << 21) | grid[:, 2]  # one sortable integer per point
    _, weld = np.unique(keys, return_inverse=True)
    welded = weld.reshape(-1)[tri]
    a, b, c = welded.T
    welded = welded[(a != b) & (b != c) & (a != c)]
    if not len(welded):
        return False
    start = welded.reshape(-1)
    end = np.roll(welded, -1, axis=1).reshape(-1)
    n = int(weld.max()) + 1
    edges = np.sort(start * n + end)
    if np.any(edges[1:] == edges[:-1]):
        return False  # an edge used twice in the same direction: inconsistent or non-manifold
    # With no duplicate, every edge has its opposite exactly when both sets are equal.
    if not np.array_equal(edges, np.sort(end * n + start)):
        return False  # an edge with no opposite: a hole or a boundary
    v0, v1, v2 = (p[tri[:, k]] for k in range(3))
    cross = np.stack([v1[:, 1] * v2[:, 2] - v1[:, 2] * v2[:, 1],
                      v1[:, 2] * v2[:, 0] - v1[:, 0] * v2[:, 2],
                      v1[:, 0] * v2[:, 1] - v1[:, 1] * v2[:, 0]], axis=1)  # fmt: skip
    return float(np.einsum("ij,ij->", v0, cross)) > 0.0  # six times the signed volume


def welded_vertex_normals(positions: np.ndarray, indices: np.ndarray) -> np.ndarray:
    """Smooth normals across seams: area-weighted over all vertices at the same position.

    Unlike :func:`vertex_normals`, a mesh whose vertices are split (per-face normals, uv
    seams, STL files) still shades smoothly; the vertices themselves stay split.
    """
    welded, where = np.unique(np.asarray(positions), axis=0, return_inverse=True)
    where = where.reshape(-1)
    return vertex_normals(welded, where[np.asarray(indices)])[where]
