"""Light gizmos as plain arrays (pure NumPy; the window draws them).

Each enabled light gets a marker point in its colour; spot and directional lights also get a
line showing where they shine. Directional lights have no position: their marker sits
``size * 4`` before the scene centre, up-stream of the light's direction, with the line
pointing at the centre.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from luciole.scene.lights import DirectionalLight, PointLight, SpotLight


@dataclass(frozen=True)
class Gizmos:
    """World-space marker points and line segments, float32, with linear RGB colours.

    ``points`` (N, 3) and ``point_colours`` (N, 3); ``lines`` (2M, 3) as consecutive pairs of
    end points and ``line_colours`` (2M, 3).
    """

    points: np.ndarray
    point_colours: np.ndarray
    lines: np.ndarray
    line_colours: np.ndarray


def _display_colour(light) -> np.ndarray:
    # Diffuse colour normalised to its brightest channel, so dim and over-bright lights
    # both show their hue; a black light shows grey.
    c = np.asarray(light.diffuse, dtype=np.float64)
    peak = float(c.max())
    return c / peak if peak > 1e-6 else np.full(3, 0.5)


def light_gizmos(scene, size: float = 1.0, centre=(0.0, 0.0, 0.0)) -> Gizmos:
    """Markers for every enabled light of ``scene``.

    Parameters
    ----------
    size : float
        Length of the direction lines in world units (a fraction of the scene's size).
    centre : 3 floats
        Where directional lights' lines point (the scene centre).
    """
    centre = np.asarray(centre, dtype=np.float64)
    points, point_colours, lines, line_colours = [], [], [], []
    for light in scene.lights():
        colour = _display_colour(light)
        if isinstance(light, DirectionalLight):
            start = centre - light.world_direction * size * 4.0
            points.append(start)
            lines += [start, start + light.world_direction * size * 3.0]
        elif isinstance(light, PointLight):
            position = light.world_position
            points.append(position)
            if isinstance(light, SpotLight):
                lines += [position, position + light.world_direction * size]
        else:
            continue
        point_colours.append(colour)
        line_colours += [colour] * (len(lines) - len(line_colours))

    def pack(rows) -> np.ndarray:
        return np.asarray(rows, dtype=np.float32).reshape(-1, 3)

    return Gizmos(pack(points), pack(point_colours), pack(lines), pack(line_colours))
