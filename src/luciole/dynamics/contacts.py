"""Candidate pairs of overlapping spheres, found with a uniform grid in NumPy.

Each sphere goes into the grid cell of side ``2 max(radius)`` holding its centre; two spheres
can touch only if their cells are neighbours, so each particle is compared with the particles
of its own cell (those after it) and of 13 of its 26 neighbours (each neighbouring pair of
cells once). The cost grows with N times the particles per cell, not N^2.
"""

from __future__ import annotations

import numpy as np

# Half of the 26 neighbour offsets: (a, b, c) > (0, 0, 0) lexicographically.
_HALF_NEIGHBOURS = np.array(
    [
        (a, b, c)
        for a in (-1, 0, 1)
        for b in (-1, 0, 1)
        for c in (-1, 0, 1)
        if (a, b, c) > (0, 0, 0)
    ],
    dtype=np.int64,
)
_HALF_NEIGHBOURS_AND_SELF = np.vstack([np.zeros((1, 3), dtype=np.int64), _HALF_NEIGHBOURS])


def overlapping_pairs(x: np.ndarray, radius: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Index arrays ``(i, j)``, ``i != j``, of every pair with ``|x_i - x_j| < r_i + r_j``.

    Each unordered pair appears once; the order of the pairs is deterministic (it depends only
    on ``x`` and ``radius``).
    """
    count = len(x)
    empty = np.zeros(0, dtype=np.int64)
    if count < 2:
        return empty, empty
    cell_size = 2.0 * float(radius.max())
    if cell_size <= 0:
        return empty, empty
    cells = np.floor(x / cell_size).astype(np.int64)
    cells -= cells.min(axis=0) - 1  # every neighbour index >= 0
    dims = cells.max(axis=0) + 2
    if float(dims[0]) * float(dims[1]) * float(dims[2]) > 2.0**62:  # sparse: one coarse cell row
        return _all_pairs(x, radius)
    key = (cells[:, 0] * dims[1] + cells[:, 1]) * dims[2] + cells[:, 2]
    order = np.argsort(key, kind="stable")
    sorted_keys = key[order]
    cell_keys, cell_start, cell_count = np.unique(sorted_keys, return_index=True,
                                                  return_counts=True)  # fmt: skip
    position = np.arange(count)  # in sorted order

    found_i, found_j = [], []
    for offset in _HALF_NEIGHBOURS_AND_SELF:
        # in sorted order the neighbour keys are the own keys plus a constant: sorted needles
        delta = (offset[0] * dims[1] + offset[1]) * dims[2] + offset[2]
        wanted = sorted_keys + delta
        slot = np.minimum(np.searchsorted(cell_keys, wanted), len(cell_keys) - 1)
        present = cell_keys[slot] == wanted
        start = np.where(present, cell_start[slot], 0)
        end = np.where(present, start + cell_count[slot], 0)
        if delta == 0:
            start = position + 1  # own cell: only the particles after this one
        counts = np.maximum(end - start, 0)
        total = int(counts.sum())
        if total == 0:
            continue
        i = np.repeat(position, counts)
        first = np.repeat(start - (np.cumsum(counts) - counts), counts)
        found_i.append(order[i])
        found_j.append(order[first + np.arange(total)])
    if not found_i:
        return empty, empty
    i = np.concatenate(found_i)
    j = np.concatenate(found_j)
    d = x[i] - x[j]
    reach = radius[i] + radius[j]
    touching = np.einsum("ij,ij->i", d, d) < reach * reach
    return i[touching], j[touching]


def _all_pairs(x, radius):
    i, j = np.triu_indices(len(x), 1)
    d = x[i] - x[j]
    reach = radius[i] + radius[j]
    touching = np.einsum("ij,ij->i", d, d) < reach * reach
    return i[touching], j[touching]
