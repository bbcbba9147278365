"""The welded, smooth-normal copy of a mesh that the inverted-hull outline extrudes (NumPy).

A hard-edged mesh (a box) stores one vertex per face corner, each with its face's normal;
pushing those vertices along their own normals tears the hull open at every edge (the gaps
of three.js's OutlineEffect). Here coincident vertices are merged into one, whose normal is
the normalized sum of the *distinct* normals found at that position (so duplicated seam
vertices of a smooth mesh do not bias it): a box corner gets ``(±1, ±1, ±1) / sqrt(3)``, and
the hull stays closed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class HullMesh:
    """Welded vertices (float32), their smoothed unit normals, and remapped triangles."""

    positions: np.ndarray
    smooth_normals: np.ndarray
    indices: np.ndarray

    def interleaved(self) -> np.ndarray:
        """Per vertex ``position(3) smooth_normal(3)``, float32."""
        return np.hstack([self.positions, self.smooth_normals]).astype(np.float32)


def weld_for_outline(positions, normals, indices, tolerance: float = 1e-5) -> HullMesh:
    """Merge vertices closer than ``tolerance`` times the mesh's extent; smooth their normals.

    Parameters
    ----------
    positions, normals : (N, 3) arrays
    indices : (M, 3) integer array
    tolerance : float
        Relative to the largest side of the bounding box (positions are snapped to a grid of
        that pitch, so seams computed by different formulas still meet).

    Returns
    -------
    HullMesh
        Where the distinct normals at a position cancel out (the two sides of a sheet), the
        first vertex's own normal is used.
    """
    p = np.asarray(positions, dtype=np.float64).reshape(-1, 3)
    n = np.asarray(normals, dtype=np.float64).reshape(-1, 3)
    tri = np.asarray(indices, dtype=np.int64).reshape(-1, 3)
    if not len(p):
        empty = np.zeros((0, 3), np.float32)
        return HullMesh(empty, empty.copy(), np.zeros((0, 3), np.uint32))
    extent = float(np.max(np.ptp(p, axis=0)))
    pitch = tolerance * (extent if extent > 0 else 1.0)
    keys = np.round(p / pitch).astype(np.int64)
    _, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    inverse = inverse.reshape(-1)
    # One copy of each (position, normal) pair, normals compared to 1e-4.
    pairs = np.concatenate([inverse[:, None], np.round(n * 1e4).astype(np.int64)], axis=1)
    _, distinct = np.unique(pairs, axis=0, return_index=True)
    sums = np.zeros((len(first), 3))
    np.add.at(sums, inverse[distinct], n[distinct])
    length = np.linalg.norm(sums, axis=1, keepdims=True)
    own = n[first] / np.maximum(np.linalg.norm(n[first], axis=1, keepdims=True), 1e-20)
    smooth = np.where(length > 1e-6, sums / np.maximum(length, 1e-20), own)
    return HullMesh(
        p[first].astype(np.float32),
        smooth.astype(np.float32),
        inverse[tri].astype(np.uint32),
    )
