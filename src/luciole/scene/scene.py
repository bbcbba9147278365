"""The root of a scene: background colour, effects and the node hierarchy."""

from __future__ import annotations

from luciole.scene.camera import Camera
from luciole.scene.mesh import Mesh
from luciole.scene.node import Node
from luciole.validated import colour_property, scalar_property


class Scene(Node):
    """The root node of everything rendered together.

    Parameters
    ----------
    background : RGB triple, linear, default grey 0.8 like the report's scene
    duration : float or None
        Scene-wide loop length in seconds (the report loops every 4 s); None = no loop.
    """

    #: properties that exist but cannot be animated, with the reason (luciole.animation)
    animation_excluded = {"duration": "the scene's loop length cannot itself be animated"}

    def __init__(self, background=(0.8, 0.8, 0.8), *, duration: float | None = None, name=None):
        super().__init__(name=name)
        self.background = background
        self.duration = duration
        self.fog = None
        self.camera: Camera | None = None

    background = colour_property(
        "background", "Background colour (linear RGB; any finite values).", non_negative=False
    )
    duration = scalar_property(
        "duration",
        "Scene-wide loop length in seconds (> 0), or ``None`` for no loop.",
        minimum=0,
        exclusive_minimum=True,
        expected="> 0 seconds",
        optional=True,
    )

    def meshes(self) -> list[Mesh]:
        """Visible meshes (a hidden node hides its subtree)."""
        return [n for n in self._visible_nodes() if isinstance(n, Mesh)]

    def lights(self) -> list:
        """Enabled lights in visible subtrees."""
        from luciole.lights import Light  # lights.py imports the scene package

        return [n for n in self._visible_nodes() if isinstance(n, Light) and n.enabled]

    def cameras(self) -> list[Camera]:
        return [n for n in self.traverse() if isinstance(n, Camera)]

    def _visible_nodes(self):
        stack = [self]
        while stack:
            node = stack.pop()
            if not node.visible:
                continue
            yield node
            stack.extend(reversed(node.children))
