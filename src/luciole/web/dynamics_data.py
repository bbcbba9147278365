"""Dynamic systems in the page: the bake, sampled as tracks of positions (``scene.js``).

The page does not simulate: a system's positions are baked on the desktop (the same
``positions_at``) at :data:`SAMPLES_PER_SECOND` over the page's time range and sent as one
float32 array; the page blends linearly between samples and draws each particle as a mesh
of the system's sphere and material. Past :data:`MAX_SAMPLES` values the samples thin out.
"""

from __future__ import annotations

import math

import numpy as np

#: Position samples per second of scene time.
SAMPLES_PER_SECOND = 60
#: At most this many floats of positions per system (about 24 MB as float32).
MAX_SAMPLES = 6_000_000
#: The page's time range for systems in a scene without a duration or tracks (seconds).
DEFAULT_SECONDS = 10.0


def dynamics_record(exporter, system, blob, end: float) -> dict:
    """A DynamicSystem's sphere, material, radii and baked positions over ``[0, end]``."""
    material = exporter.material(system.material)
    program = exporter.programs[exporter.materials[material]["program"]]
    geometry = exporter.geometry(system.sphere_geometry, program["attributes"])
    count = system.particle_count
    rate = float(SAMPLES_PER_SECOND)
    if count * 3 * (end * rate + 1) > MAX_SAMPLES:
        rate = max((MAX_SAMPLES / (count * 3) - 1) / max(end, 1e-9), 1e-3)
        exporter.warn(f"{system.name or 'DynamicSystem'}: positions sent at {rate:.3g} samples "
                      "a second (the page's limit)")  # fmt: skip
    frames = max(1, math.floor(end * rate) + 1)
    times = np.arange(frames) / rate
    positions = np.stack([system.positions_at(t) for t in times]).astype(np.float32)
    return {
        "geometry": geometry,
        "material": material,
        "radii": [float(r) for r in system.radii],
        "rate": rate,
        "frames": frames,
        "count": count,
        "positions": blob(positions),
    }
