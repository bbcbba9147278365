"""The drawables beyond meshes that exist (Points, emitters, sprites, lines, dynamic systems).

The renderer walks a scene for them only while one exists, so scenes without them pay
nothing per frame for the feature (a set of weak references, emptied as they are freed).
"""

from __future__ import annotations

import weakref

LIVE: weakref.WeakSet = weakref.WeakSet()


def register(node) -> None:
    """Note that ``node`` exists (called by each such class's constructor)."""
    LIVE.add(node)


def any_alive() -> bool:
    return len(LIVE) > 0
