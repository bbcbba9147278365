"""Where each shadow map lives in the one shadow atlas (pure Python, no GL).

Every map is a square whose side is a power of two, so the maps pack without waste into a
quadtree: sorted largest first, each takes the smallest free square that holds it, split in
four as often as needed (each split leaves three free squares of the next size down). The
atlas is one or two such root squares side by side (``W = H`` or ``W = 2 H``), the smallest
area that holds every map; when that would exceed ``max_side``, all maps are halved (as many
times as needed) and the allocation says by how much (``scale``).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class AtlasAllocation:
    """The atlas size and, per requested map (in request order), its ``(x, y, side)``."""

    width: int
    height: int
    rects: tuple[tuple[int, int, int], ...]
    scale: int = 1  # every map was divided by this to fit (1: as requested)

    @property
    def texels(self) -> int:
        return self.width * self.height


def allocate_atlas(sizes, max_side: int = 8192, min_size: int = 16) -> AtlasAllocation:
    """Pack squares of the given power-of-two ``sizes`` into the smallest atlas.

    Parameters
    ----------
    sizes : sequence of int
        Sides of the maps in texels, each a power of two.
    max_side : int
        The largest width the atlas may have (a power of two; the driver's texture limit).
    min_size : int
        Maps are never halved below this side.

    Returns
    -------
    AtlasAllocation
        Rects in request order; an empty request gives a 1 x 1 atlas with no rects.
    """
    sizes = [int(s) for s in sizes]
    for size in sizes:
        if size <= 0 or size & (size - 1):
            raise ValueError(f"shadow map sides must be powers of two, got {size}")
    if not sizes:
        return AtlasAllocation(1, 1, ())
    scale = 1
    while True:
        scaled = [max(min_size, s // scale) for s in sizes]
        allocation = _smallest_fit(scaled, max_side)
        if allocation is not None:
            return AtlasAllocation(*allocation, scale=scale)
        if all(s <= min_size for s in scaled):
            raise ValueError(f"{len(sizes)} shadow maps do not fit a {max_side} atlas")
        scale *= 2


def _smallest_fit(sizes: list[int], max_side: int):
    area = sum(s * s for s in sizes)
    height = max(max(sizes) // 2, 1)
    while height <= max_side:
        for width in (height, 2 * height):
            if width <= max_side and width * height >= area and max(sizes) <= height:
                rects = _pack(sizes, width, height)
                if rects is not None:
                    return width, height, rects
        height *= 2
    return None


def _pack(sizes: list[int], width: int, height: int):
    free: list[tuple[int, int, int]] = [(x, 0, height) for x in range(0, width, height)]
    order = sorted(range(len(sizes)), key=lambda k: -sizes[k])  # stable: request order
    rects: list = [None] * len(sizes)
    for k in order:
        size = sizes[k]
        fitting = [square for square in free if square[2] >= size]
        if not fitting:
            return None
        square = min(fitting, key=lambda sq: (sq[2], sq[1], sq[0]))
        free.remove(square)
        x, y, side = square
        while side > size:  # split: keep the lower-left quarter, free the other three
            side //= 2
            free += [(x + side, y, side), (x, y + side, side), (x + side, y + side, side)]
        rects[k] = (x, y, size)
    return tuple(rects)
