"""One node drawing a geometry many times, placed by NumPy arrays (three.js's InstancedMesh)."""

from __future__ import annotations

import numpy as np

from luciole.changes import CHANGES
from luciole.errors import ValidationError
from luciole.geometry.geometry import Geometry
from luciole.materials import Material
from luciole.math.vectors import require_finite
from luciole.scene.mesh import Mesh


def compose_trs_arrays(positions: np.ndarray, rotations: np.ndarray,
                       scales: np.ndarray) -> np.ndarray:  # fmt: skip
    """(N, 4, 4) matrices ``T @ R @ S`` of N translations, unit quaternions ``(x, y, z, w)``
    and scales, with :func:`luciole.math.transforms.compose_trs`'s arithmetic per row."""
    n = len(positions)
    q = rotations / np.sqrt(np.sum(rotations * rotations, axis=1))[:, None]
    x, y, z, w = q.T
    m = np.zeros((n, 4, 4))
    rotation = np.empty((n, 3, 3))
    rotation[:, 0, 0] = 1 - 2 * (y * y + z * z)
    rotation[:, 0, 1] = 2 * (x * y - z * w)
    rotation[:, 0, 2] = 2 * (x * z + y * w)
    rotation[:, 1, 0] = 2 * (x * y + z * w)
    rotation[:, 1, 1] = 1 - 2 * (x * x + z * z)
    rotation[:, 1, 2] = 2 * (y * z - x * w)
    rotation[:, 2, 0] = 2 * (x * z - y * w)
    rotation[:, 2, 1] = 2 * (y * z + x * w)
    rotation[:, 2, 2] = 1 - 2 * (x * x + y * y)
    m[:, :3, :3] = rotation * scales[:, None, :]
    m[:, :3, 3] = positions
    m[:, 3, 3] = 1.0
    return m


#: instances a culling block holds (:meth:`InstancedMesh.block_boxes`)
BLOCK = 1024


class InstancedMesh(Mesh):
    """``count`` instances of ``geometry`` with ``material``, one node, one draw.

    Parameters
    ----------
    geometry : Geometry
    material : Material, optional
        Default: a ``PhongMaterial()``.
    matrices : (N, 4, 4) array, optional
        Each instance's matrix in the node's space: instance ``i`` is drawn with
        ``world_matrix @ matrices[i] @ geometry_matrix`` (a parent moves them all).
    positions, rotations, scales : arrays, optional
        Instead of ``matrices``: ``positions`` (N, 3), ``rotations`` (N, 4) quaternions
        ``(x, y, z, w)`` (normalized; default identity), ``scales`` (N, 3) or (N,) (non-zero;
        default 1); ``matrices[i] = T(p_i) @ R(q_i) @ S(s_i)``.
    colors : (N, 3) array, optional
        Linear RGB (>= 0) per instance, multiplying the material's ambient and diffuse
        colours (three.js's ``instanceColor``): ``Ka_i = Ka * c_i``, ``Kd_i = Kd * c_i``.
        Needs a plain Phong material (no maps, emission, environment or blending).
    count : int, optional
        Draw the first ``count`` instances only (default all N): room to grow without
        reallocating.

    Notes
    -----
    Assigning an array (``inst.matrices = m``, ``inst.positions = p``, ``inst.colors = c``)
    validates its shape and values and uploads it again. The getters return the stored arrays
    themselves: write into them in place, then call :meth:`changed` with the rows written.
    The renderer culls by blocks of 1024 consecutive instances (a box each,
    :meth:`block_boxes`): the visible blocks are drawn as a few runs. Assigning
    ``positions`` (or ``matrices`` whose rotations and scales are unchanged) uploads the
    translations only, 12 bytes an instance. Every instance writes the node's
    ``object_id``.
    """

    animation_excluded = {
        **Mesh.animation_excluded,
        "count": "a number of instances, not a quantity",
    }

    def __init__(self, geometry: Geometry, material: Material | None = None, matrices=None, *,
                 positions=None, rotations=None, scales=None, colors=None,
                 count: int | None = None, **node_kwargs):  # fmt: skip
        super().__init__(geometry, material, **node_kwargs)
        self._positions = self._rotations = self._scales = None
        self._colors = None
        self._count = None
        #: grows when the matrices or the count changed (the instances moved)
        self.instance_version = 0
        #: grows when the matrices' 3x3 parts (rotation and scale) may have changed
        self.linear_version = 0
        #: grows when the colours changed
        self.colors_version = 0
        self._dirty_rows: tuple[int, int] | None = None  # rows moved since last read; None: all
        self._blocks = None  # (instance_version, linear_version, count, centres, radii)
        trs = positions is not None or rotations is not None or scales is not None
        if matrices is not None:
            if trs:
                raise ValidationError(
                    "InstancedMesh: give matrices or positions/rotations/scales, not both"
                )
            self.matrices = matrices
        elif positions is not None:
            self._set_trs(positions, rotations, scales)
        else:
            raise ValidationError("InstancedMesh: expected matrices (N, 4, 4) or positions (N, 3)")
        if colors is not None:
            self.colors = colors
        self.count = count

    def _label(self) -> str:
        return f"InstancedMesh {self.name!r}" if self.name else "InstancedMesh"

    # -- arrays ------------------------------------------------------------------------------
    @property
    def instance_total(self) -> int:
        """N, the number of instances the arrays hold (``count`` of them are drawn)."""
        return len(self._matrices)

    @property
    def matrices(self) -> np.ndarray:
        """(N, 4, 4) float64 instance matrices in the node's space (the stored array; with
        positions/rotations/scales it is derived from them: write those instead)."""
        return self._matrices

    @matrices.setter
    def matrices(self, value) -> None:
        m = _array(value, (4, 4), f"{self._label()}.matrices")
        if not np.allclose(m[:, 3], (0, 0, 0, 1)):
            raise ValidationError(
                f"{self._label()}.matrices: expected affine matrices (last row 0, 0, 0, 1)"
            )
        if np.any(np.abs(np.linalg.det(m[:, :3, :3])) < 1e-300):
            raise ValidationError(f"{self._label()}.matrices: a matrix is singular")
        old = self.__dict__.get("_matrices")
        # Matrices assigned again with the same rotations and scales (only moved): the
        # normal matrices derived from them are kept.
        same = old is not None and old.shape == m.shape and np.array_equal(
            old[:, :3, :3], m[:, :3, :3])  # fmt: skip
        self._matrices = m
        self._positions = self._rotations = self._scales = None
        self._check_colors(len(m))
        self._changed(linear=not same)

    @property
    def positions(self) -> np.ndarray:
        """(N, 3) float64 instance translations (the stored array)."""
        self._need_trs("positions")
        return self._positions

    @positions.setter
    def positions(self, value) -> None:
        if self._positions is None:
            self._set_trs(value, None, None)
            return
        p = _array(value, (3,), f"{self._label()}.positions")
        if len(p) != len(self._positions):  # a new count: rotations and scales must follow
            self._set_trs(p, self._rotations, self._scales)
            return
        # Only the translations move: the rotation-scale part (and the normal matrices
        # derived from it) stays as it is.
        self._positions = p
        self._matrices[:, :3, 3] = p
        self._changed(linear=False)

    @property
    def rotations(self) -> np.ndarray:
        """(N, 4) float64 unit quaternions ``(x, y, z, w)`` (the stored array)."""
        self._need_trs("rotations")
        return self._rotations

    @rotations.setter
    def rotations(self, value) -> None:
        self._need_trs("rotations")
        self._set_trs(self._positions, value, self._scales)

    @property
    def scales(self) -> np.ndarray:
        """(N, 3) float64 instance scales (the stored array)."""
        self._need_trs("scales")
        return self._scales

    @scales.setter
    def scales(self, value) -> None:
        self._need_trs("scales")
        self._set_trs(self._positions, self._rotations, value)

    @property
    def colors(self) -> np.ndarray | None:
        """(N, 3) float64 linear RGB per instance, or None (the stored array)."""
        return self._colors

    @colors.setter
    def colors(self, value) -> None:
        if value is None:
            self._colors = None
        else:
            where = f"{self._label()}.colors"
            c = _array(value, (3,), where, wrong_shape=_colour_hint)
            if np.any(c < 0):
                raise ValidationError(f"{where}: expected non-negative RGB values")
            if len(c) != self.instance_total:
                raise ValidationError(
                    f"{where}: expected {self.instance_total} rows (one per instance), got {len(c)}"
                )
            self._colors = c
        self.colors_version += 1
        CHANGES.moved(self)  # the planner recomputes this node's instances

    @property
    def count(self) -> int:
        """How many instances are drawn: the first ``count`` (default: all)."""
        return self.instance_total if self._count is None else min(self._count,
                                                                   self.instance_total)  # fmt: skip

    @count.setter
    def count(self, value) -> None:
        if value is not None:
            if isinstance(value, bool) or not isinstance(value, int | np.integer):
                raise ValidationError(f"{self._label()}.count: expected an integer, got {value!r}")
            if not 0 <= int(value) <= self.instance_total:
                raise ValidationError(
                    f"{self._label()}.count: expected 0 to {self.instance_total} (the "
                    f"instances the arrays hold), got {value}"
                )
            value = int(value)
        self._count = value
        self._changed()

    def changed(self, start: int = 0, stop: int | None = None) -> None:
        """Say that rows ``start:stop`` of the arrays were written in place (checked, and
        with positions/rotations/scales the matrices of those rows composed again)."""
        total = self.instance_total
        stop = total if stop is None else stop
        if not (0 <= start <= stop <= total):
            raise ValidationError(
                f"{self._label()}.changed: expected 0 <= start <= stop <= {total}, "
                f"got {start}, {stop}"
            )
        rows = slice(start, stop)
        where = self._label()
        for name in ("_matrices", "_positions", "_rotations", "_scales", "_colors"):
            array = getattr(self, name)
            if array is not None and not np.all(np.isfinite(array[rows])):
                raise ValidationError(f"{where}.{name[1:]}[{start}:{stop}]: not all finite")
        if self._positions is not None:
            norms = np.linalg.norm(self._rotations[rows], axis=1)
            if np.any(norms < 1e-12) or np.any(np.abs(self._scales[rows]) < 1e-12):
                raise ValidationError(f"{where}: a zero rotation or scale in rows {start}:{stop}")
            self._rotations[rows] /= norms[:, None]
            self._matrices[rows] = compose_trs_arrays(
                self._positions[rows], self._rotations[rows], self._scales[rows]
            )
        self._changed(rows=(start, stop))  # colours written in place too: those rows' again

    def bounding_sphere(self) -> tuple[np.ndarray, float]:
        """``(centre, radius)`` in the node's space of a sphere holding every drawn instance
        (it holds the boxes of :meth:`block_boxes`)."""
        centres, halves = self.block_boxes()
        if not len(centres):
            return np.zeros(3), 0.0
        low, high = (centres - halves).min(axis=0), (centres + halves).max(axis=0)
        middle = (low + high) / 2
        return middle, float(np.max(np.linalg.norm(np.abs(centres - middle) + halves, axis=1)))

    def block_boxes(self) -> tuple[np.ndarray, np.ndarray]:
        """``(centres (B, 3), half_extents (B, 3))`` in the node's space: an axis-aligned
        box per block of :data:`BLOCK` consecutive drawn
        instances, holding the geometry's bounding sphere moved by each instance and the
        geometry transform (what frames cull by). Kept until the instances change."""
        n = self.count
        key = (self.instance_version, self.geometry.version, n,
               self.geometry_transform.composed().tobytes())  # fmt: skip
        if self._blocks is not None and self._blocks[0] == key:
            return self._blocks[1]
        if n == 0:
            blocks = (np.zeros((0, 3)), np.zeros((0, 3)))
        else:
            centre, radius = self.geometry.bounding_sphere
            shape = self.geometry_transform.composed()
            centre = shape[:3, :3] @ centre + shape[:3, 3]
            radius = radius * float(np.linalg.norm(shape[:3, :3], 2))
            m = self._matrices[:n]
            if centre.any():
                centres = np.einsum("nij,j->ni", m[:, :3, :3], centre) + m[:, :3, 3]
            elif self._positions is not None:  # centred on its origin: the translations
                centres = self._positions[:n]
            else:
                centres = np.ascontiguousarray(m[:, :3, 3])
            starts = np.arange(0, n, BLOCK)
            low = np.minimum.reduceat(centres, starts, axis=0)
            high = np.maximum.reduceat(centres, starts, axis=0)
            reach = radius * np.maximum.reduceat(self._stretch(n), starts)
            blocks = ((low + high) / 2, (high - low) / 2 + reach[:, None])
        self._blocks = (key, blocks)
        return blocks

    def _stretch(self, n: int) -> np.ndarray:
        """(n,) bounds of the instances' largest singular values: max |s| for T R S (the
        rotation keeps lengths), the Frobenius norm for any other matrix (kept while the
        rotations and scales stay)."""
        kept = self.__dict__.get("_stretch_cache")
        if kept is not None and kept[0] == (self.linear_version, n):
            return kept[1]
        if self._positions is not None:
            a = np.abs(self._scales[:n])
            stretch = np.maximum(np.maximum(a[:, 0], a[:, 1]), a[:, 2])
        else:
            m = self._matrices[:n, :3, :3]
            stretch = np.sqrt(np.einsum("nij,nij->n", m, m))
        self._stretch_cache = ((self.linear_version, n), stretch)
        return stretch

    def _take_dirty_rows(self) -> tuple[int, int] | None:
        """The rows moved since the last call (None: all), and forget them (the planner's)."""
        rows = self._dirty_rows
        self._dirty_rows = (0, 0)
        return rows

    # -- internals ---------------------------------------------------------------------------
    def _need_trs(self, name: str) -> None:
        if self._positions is None:
            raise ValidationError(
                f"{self._label()}.{name}: this InstancedMesh was given matrices; assign "
                "matrices (or positions, which start a new set of positions, rotations, scales)"
            )

    def _set_trs(self, positions, rotations, scales) -> None:
        where = self._label()
        p = _array(positions, (3,), f"{where}.positions")
        n = len(p)
        if rotations is None:
            r = np.tile([0.0, 0.0, 0.0, 1.0], (n, 1))
        else:
            r = _array(rotations, (4,), f"{where}.rotations")
            norms = np.linalg.norm(r, axis=1)
            if np.any(norms < 1e-12):
                raise ValidationError(f"{where}.rotations: expected non-zero quaternions")
            r = r / norms[:, None]
        if scales is None:
            s = np.ones((n, 3))
        else:
            s = np.asarray(scales, np.float64)
            if s.ndim == 1:
                s = np.repeat(s[:, None], 3, axis=1)
            s = _array(s, (3,), f"{where}.scales")
            if np.any(np.abs(s) < 1e-12):
                raise ValidationError(f"{where}.scales: expected non-zero factors")
        for name, array in (("rotations", r), ("scales", s)):
            if len(array) != n:
                raise ValidationError(
                    f"{where}.{name}: expected {n} rows (as positions), got {len(array)}"
                )
        self._positions, self._rotations, self._scales = p, r, s
        self._matrices = compose_trs_arrays(p, r, s)
        self._check_colors(n)
        self._changed()

    def _check_colors(self, n: int) -> None:
        if self._colors is not None and len(self._colors) != n:
            raise ValidationError(
                f"{self._label()}.colors: holds {len(self._colors)} rows, the new arrays "
                f"{n}: assign colors of {n} rows first (or colors = None)"
            )

    def _changed(self, linear: bool = True, rows: tuple[int, int] | None = None) -> None:
        """The instances moved: ``rows`` (start, stop) of them (None: all); ``linear``: their
        rotations or scales may have changed too."""
        self.instance_version += 1
        if linear:
            self.linear_version += 1
        dirty = self.__dict__.get("_dirty_rows")
        if rows is None or dirty is None:
            self._dirty_rows = None
        elif dirty[0] >= dirty[1]:
            self._dirty_rows = rows
        else:
            self._dirty_rows = (min(dirty[0], rows[0]), max(dirty[1], rows[1]))
        CHANGES.moved(self)  # the planner recomputes this node's row and instances


def _colour_hint(shape) -> str:
    if len(shape) == 2 and shape[1] == 4:
        return " (an alpha per instance is not supported: give (N, 3))"
    return ""


def _array(value, row_shape: tuple, where: str, *, wrong_shape=None) -> np.ndarray:
    try:
        array = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValidationError(f"{where}: expected an array of numbers") from None
    if array.ndim != 1 + len(row_shape) or array.shape[1:] != row_shape:
        hint = wrong_shape(array.shape) if wrong_shape else ""
        raise ValidationError(
            f"{where}: expected shape (N, {', '.join(map(str, row_shape))}), "
            f"got {array.shape}{hint}"
        )
    return require_finite(array, where, float32=True)
