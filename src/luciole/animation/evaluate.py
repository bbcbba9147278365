"""Scene-wide evaluation: one clock time drives every animatable object of a scene.

The scene time is a pure function of the requested time (``time mod scene.duration`` when the
scene loops), and each track's value is a pure function of that, so a frame at time ``t`` is the
same whatever was evaluated before: exported frames at ``k / fps`` are exact and independent.
"""

from __future__ import annotations

import numpy as np

from luciole.animation.animatable import Animatable
from luciole.errors import AnimationError


def animatables(root: Animatable) -> list[Animatable]:
    """Every :class:`Animatable` reachable from ``root``, each once, in a stable order.

    The walk follows the instance attributes of each animatable object, and the items of lists,
    tuples, sets and dicts held there: the node hierarchy, each mesh's material, ``scene.camera``
    (even when it is not in the hierarchy), ``scene.fog``, ``mesh.outline`` and any effect
    object that is an :class:`Animatable`. Attributes that hold other objects are not entered.
    """
    found: list[Animatable] = []
    seen: set[int] = set()
    stack = [root]
    while stack:
        obj = stack.pop()
        if id(obj) in seen:
            continue
        seen.add(id(obj))
        found.append(obj)
        reachable = [v for v in _attribute_values(obj) if isinstance(v, Animatable)]
        stack.extend(reversed(reachable))
    return found


def _attribute_values(obj):
    for value in getattr(obj, "__dict__", {}).values():
        if isinstance(value, (list, tuple, set, frozenset)):
            items = sorted(value, key=id) if isinstance(value, (set, frozenset)) else value
            yield from items
        elif isinstance(value, dict):
            yield from value.values()
        else:
            yield value


def scene_time(scene, time: float) -> float:
    """The time the tracks see: ``time mod scene.duration`` when the scene loops, else ``time``.

    Raises
    ------
    AnimationError
        If ``time`` is not a finite number.
    """
    try:
        value = float(time)
    except (TypeError, ValueError):
        raise AnimationError(f"animation time must be a number of seconds, got {time!r}") from None
    if not np.isfinite(value):
        raise AnimationError(f"animation time must be finite, got {value}")
    duration = getattr(scene, "duration", None)
    if duration:
        value = value % float(duration)
    return value


def evaluate_scene(scene: Animatable, time: float) -> float:
    """Set every animated property reachable from ``scene`` to its value at ``time`` seconds.

    Parameters
    ----------
    scene : Scene (or any Animatable root)
    time : float
        Seconds; wrapped into ``[0, scene.duration)`` when the scene has a loop duration (the
        report's scene loops every 4 s).

    Returns
    -------
    float
        The scene time the tracks were evaluated at.

    Raises
    ------
    AnimationError
        If ``time`` is not finite, or a property rejects an animated value.
    """
    local = scene_time(scene, time)
    for obj in animatables(scene):
        obj.evaluate_animation(local)
    return local


def evaluate_frame(scene: Animatable, camera, time: float) -> float:
    """:func:`evaluate_scene`, plus the camera a frame is rendered with when the scene does
    not reach it (a camera passed to ``render`` but not added to the scene)."""
    local = scene_time(scene, time)
    reached = list(animatables(scene))
    for obj in reached:
        obj.evaluate_animation(local)
    if camera is not None and not any(obj is camera for obj in reached):
        for node in _ancestry(camera):
            node.evaluate_animation(local)
    return local


def _ancestry(node):
    chain = []
    while node is not None:
        chain.append(node)
        node = getattr(node, "parent", None)
    return reversed(chain)


def animation_duration(scene: Animatable) -> float:
    """Seconds a video of ``scene`` should last by default.

    ``scene.duration`` when the scene loops; otherwise the last key time over all tracks
    reachable from the scene (0.0 when nothing is animated).
    """
    duration = getattr(scene, "duration", None)
    if duration:
        return float(duration)
    ends = [t.end for obj in animatables(scene) for t in obj.tracks if len(t)]
    return max(ends, default=0.0)
