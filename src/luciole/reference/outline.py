"""NumPy reference of the outline shaders (``outline_extrude.glsl``, ``outline_edges.frag``,
``outline_screen.frag``), same names and equations, float32 like the GPU.

Images here are in GL order (row 0 at the bottom), as textures are read back.
"""

from __future__ import annotations

import numpy as np

FAR_AWAY = np.float32(1e30)


def extrude_clip_position(clip_position, clip_normal, width_px: float, viewport) -> np.ndarray:
    """Move clip-space positions (..., 4) by ``width_px`` pixels along their projected normal.

    ``d = (n.xy w - clip.xy n.w) * viewport`` is the screen direction of the normal (the
    derivative of the projected position along it, times ``w^2``); the NDC offset
    ``normalize(d) * width * 2 / viewport`` is multiplied by ``w`` to stay in clip space.
    """
    c = np.asarray(clip_position, np.float64)
    n = np.asarray(clip_normal, np.float64)
    viewport = np.asarray(viewport, np.float64)
    direction = (n[..., :2] * c[..., 3:4] - c[..., :2] * n[..., 3:4]) * viewport
    length = np.linalg.norm(direction, axis=-1, keepdims=True)
    unit = np.where(length > 0, direction / np.where(length > 0, length, 1.0), 0.0)
    out = c.copy()
    out[..., :2] += unit * width_px * 2.0 / viewport * c[..., 3:4]
    return out


def _shift(array: np.ndarray, dy: int, dx: int, fill) -> tuple[np.ndarray, np.ndarray]:
    """``out[y, x] = array[y + dy, x + dx]`` and whether that pixel is inside the image."""
    height, width = array.shape[:2]
    out = np.full_like(array, fill)
    inside = np.zeros((height, width), bool)
    ys = slice(max(0, -dy), min(height, height - dy))
    xs = slice(max(0, -dx), min(width, width - dx))
    ys_src = slice(max(0, dy), min(height, height + dy))
    xs_src = slice(max(0, dx), min(width, width + dx))
    out[ys, xs] = array[ys_src, xs_src]
    inside[ys, xs] = True
    return out, inside


def edge_pixels(z, ids, normals, widths, depth_threshold: float, crease_cos: float) -> np.ndarray:
    """Inner-edge pixels of outlined objects (``outline_edges.frag``).

    Parameters
    ----------
    z : (H, W) linear view depth (ignored on the background)
    ids : (H, W) int, object ids, 0 = background
    normals : (H, W, 3) view-space unit normals
    widths : (n_ids,) outline width per id (0 = not outlined); ``widths[0]`` is the background
    depth_threshold, crease_cos : the chain's thresholds

    Returns
    -------
    (H, W) bool: a 4-neighbour of the same object turns by more than the crease angle while
    this pixel is not farther, or ``2/z_q - 1/z_l - 1/z_r > depth_threshold / z_q`` along x
    or y with both neighbours on the object.
    """
    z = np.asarray(z, np.float32)
    ids = np.asarray(ids, np.int64)
    normals = np.asarray(normals, np.float32)
    widths = np.asarray(widths, np.float32)
    outlined = (ids > 0) & (widths[ids] > 0)
    edge = np.zeros(ids.shape, bool)
    threshold = np.float32(depth_threshold)
    for dy, dx in ((0, 1), (1, 0)):
        sides = []
        for sign in (-1, 1):
            z_n, inside = _shift(z, sign * dy, sign * dx, np.float32(0))
            id_n, _ = _shift(ids, sign * dy, sign * dx, 0)
            n_n, _ = _shift(normals, sign * dy, sign * dx, np.float32(0))
            same = inside & (id_n == ids)
            turn = np.sum(normals * n_n, axis=-1, dtype=np.float32) < np.float32(crease_cos)
            edge |= same & (z <= z_n) & turn
            sides.append((same, z_n))
        (same_l, z_l), (same_r, z_r) = sides
        both = same_l & same_r
        with np.errstate(divide="ignore", invalid="ignore"):
            w_q = np.float32(1) / z
            ridge = np.float32(2) * w_q - np.float32(1) / z_l - np.float32(1) / z_r
            edge |= both & (ridge > threshold * w_q)
    return edge & outlined


def screen_outline(colour, depth, z, ids, window_depth, edges, table, depth_threshold: float):
    """The composite of ``outline_screen.frag``.

    Parameters
    ----------
    colour : (H, W, C) image before outlines; depth : (H, W) its window depth
    z, ids, window_depth : (H, W) surface buffers (linear depth, object id, window depth)
    edges : (H, W) bool, from :func:`edge_pixels`
    table : (n_ids, 4) colour rgb and width per id (row 0 the background, width 0)

    Returns
    -------
    colour_out, depth_out, mask
        ``mask`` is True where a line was drawn.
    """
    z = np.asarray(z, np.float32)
    ids = np.asarray(ids, np.int64)
    table = np.asarray(table, np.float32)
    threshold = np.float32(depth_threshold)
    z_p = np.where(ids > 0, z, FAR_AWAY)
    widths = table[:, 3]
    radius = int(np.ceil(widths.max())) if len(widths) else 0
    best_z = np.full(ids.shape, FAR_AWAY, np.float32)
    best_id = np.zeros(ids.shape, np.int64)
    best_depth = np.ones(ids.shape, np.float32)
    for dy in range(-radius, radius + 1):
        for dx in range(-radius, radius + 1):
            d2 = np.float32(dx * dx + dy * dy)
            if d2 > radius * radius:
                continue
            z_q, inside = _shift(z, dy, dx, np.float32(0))
            id_q, _ = _shift(ids, dy, dx, 0)
            wd_q, _ = _shift(np.asarray(window_depth, np.float32), dy, dx, np.float32(1))
            edge_q, _ = _shift(np.asarray(edges, bool), dy, dx, False)
            width = widths[id_q]
            valid = inside & (id_q > 0) & (width > 0) & (z_q < best_z)
            hit = (id_q != ids) & (z_q < z_p * (1 + threshold)) & (d2 <= width * width)
            inner = np.float32(0.5) * (width - np.float32(1))
            hit |= (inner >= 0) & (d2 <= inner * inner) & (z_p >= z_q * (1 - threshold)) & edge_q
            hit &= valid
            best_z = np.where(hit, z_q, best_z)
            best_id = np.where(hit, id_q, best_id)
            best_depth = np.where(hit, wd_q, best_depth)
    mask = best_z < FAR_AWAY
    out = np.array(colour, dtype=np.float64, copy=True)
    out[mask, :3] = np.clip(table[best_id[mask], :3], 0.0, 1.0)
    depth_out = np.where(mask, best_depth, np.asarray(depth, np.float32))
    return out, depth_out, mask
