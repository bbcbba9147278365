"""The geometry of cube faces, and equirectangular panoramas resampled onto them (NumPy).

:data:`FACE_FRAMES` is the table of :mod:`luciole.cube_textures`: per face, the direction
looked along and the world directions of the picture's right and top.
"""

from __future__ import annotations

import numpy as np

#: per face (+X, -X, +Y, -Y, +Z, -Z): (forward, right, up), world space
FACE_FRAMES = np.array(
    [
        [[1, 0, 0], [0, 0, 1], [0, 1, 0]],
        [[-1, 0, 0], [0, 0, -1], [0, 1, 0]],
        [[0, 1, 0], [1, 0, 0], [0, 0, 1]],
        [[0, -1, 0], [1, 0, 0], [0, 0, -1]],
        [[0, 0, 1], [-1, 0, 0], [0, 1, 0]],
        [[0, 0, -1], [1, 0, 0], [0, 1, 0]],
    ],
    dtype=np.float64,
)


def face_directions(face: int, size: int) -> np.ndarray:
    """(size, size, 3) unit directions through the texel centres of ``face``, row 0 on top."""
    forward, right, up = FACE_FRAMES[face]
    centres = (np.arange(size) + 0.5) / size * 2.0 - 1.0
    a = centres[None, :, None]  # towards the picture's right
    b = -centres[:, None, None]  # towards its top
    d = forward + a * right + b * up
    return d / np.linalg.norm(d, axis=-1, keepdims=True)


def equirect_to_faces(panorama: np.ndarray, size: int) -> list[np.ndarray]:
    """Six (size, size, 4) faces sampled from an (H, 2H, 4) uint8 or float32 panorama.

    Longitude from -Z toward +X across the columns (centre column: -Z), latitude from +90
    degrees (row 0) to -90; bilinear between the stored values, wrapping in longitude.
    """
    height, width = panorama.shape[:2]
    source = panorama.astype(np.float64)
    faces = []
    for face in range(6):
        d = face_directions(face, size)
        longitude = np.arctan2(d[..., 0], -d[..., 2])
        latitude = np.arcsin(np.clip(d[..., 1], -1.0, 1.0))
        x = (longitude / (2.0 * np.pi) + 0.5) * width - 0.5
        y = (0.5 - latitude / np.pi) * height - 0.5
        x0 = np.floor(x).astype(np.int64)
        y0 = np.floor(y).astype(np.int64)
        fx, fy = (x - x0)[..., None], (y - y0)[..., None]
        xa, xb = x0 % width, (x0 + 1) % width
        ya, yb = np.clip(y0, 0, height - 1), np.clip(y0 + 1, 0, height - 1)
        top = source[ya, xa] * (1 - fx) + source[ya, xb] * fx
        bottom = source[yb, xa] * (1 - fx) + source[yb, xb] * fx
        value = top * (1 - fy) + bottom * fy
        if panorama.dtype == np.float32:  # linear radiance: kept as it is
            faces.append(value.astype(np.float32))
        else:
            faces.append(np.clip(np.round(value), 0, 255).astype(np.uint8))
    return faces


def sky_faces(size: int, zenith, horizon, ground, sun_direction, sun_color, sun_size: float,
              ground_squares: float | None = None):  # fmt: skip
    """Six (size, size, 3) float linear-RGB faces of a gradient sky with an optional sun.

    Above the horizon the colour goes from ``horizon`` (elevation 0) to ``zenith`` (straight
    up) as ``sqrt(sin(elevation))``; below, ``ground``, darkening slightly toward the nadir,
    optionally a checkerboard on the plane one unit below the viewer with squares of
    ``1 / ground_squares`` units, fading into the horizon colour far away. The sun is a disc
    of angular radius ``sun_size`` degrees with a soft edge and a glow.
    """
    zenith, horizon, ground = (np.asarray(c, np.float64) for c in (zenith, horizon, ground))
    faces = []
    for face in range(6):
        d = face_directions(face, size)
        up = d[..., 1:2]
        sky = horizon + (zenith - horizon) * np.sqrt(np.clip(up, 0.0, 1.0))
        below = ground * (1.0 - 0.3 * np.clip(-up, 0.0, 1.0))
        if ground_squares:
            with np.errstate(divide="ignore", invalid="ignore"):
                hit = d / np.maximum(-up, 1e-9)  # on the plane y = -1
            cells = np.floor(hit[..., 0] * ground_squares) + np.floor(hit[..., 2] * ground_squares)
            dark = (np.mod(cells, 2.0) == 1.0)[..., None]
            checker = np.where(dark, below * 0.45, below)
            # far squares shrink below a texel: fade them into the horizon's haze
            fade = np.clip(-up * 4.0, 0.0, 1.0)
            below = checker * fade + horizon * 0.8 * (1.0 - fade)
        colour = np.where(up >= 0.0, sky, below)
        if sun_direction is not None:
            sun = np.asarray(sun_direction, np.float64)
            sun = sun / np.linalg.norm(sun)
            angle = np.degrees(np.arccos(np.clip(d @ sun, -1.0, 1.0)))[..., None]
            disc = np.clip((sun_size - angle) / (0.25 * sun_size) + 1.0, 0.0, 1.0)
            glow = 0.25 * np.exp(-angle / (4.0 * sun_size))
            colour = colour + (disc + glow) * np.asarray(sun_color, np.float64)
        faces.append(np.clip(colour, 0.0, 1.0))
    return faces
