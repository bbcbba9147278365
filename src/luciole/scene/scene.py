"""The root of a scene: background, environment, effects and the node hierarchy."""

from __future__ import annotations

from luciole.cube_textures import CubeTexture, as_cube_texture
from luciole.math.vectors import as_colour
from luciole.scene.camera import Camera
from luciole.scene.lights import Light
from luciole.scene.mesh import Mesh
from luciole.scene.node import Node
from luciole.validated import scalar_property, validated_property


def _as_background(value, where: str):
    if isinstance(value, CubeTexture):
        return value
    return as_colour(value, where, non_negative=False)


class Scene(Node):
    """The root node of everything rendered together.

    Parameters
    ----------
    background : RGB triple (linear, default grey 0.8 like the report's scene) or CubeTexture
        A colour fills the pixels no surface covers; a :class:`luciole.CubeTexture` is
        drawn there as a skybox (infinitely far: it turns with the camera, never moves).
    duration : float or None
        Scene-wide loop length in seconds (the report loops every 4 s); None = no loop.
    environment : CubeTexture or None
        The reflected environment of every :class:`~luciole.PhongMaterial` whose own
        ``environment`` is None (weighted by the material's ``reflectivity``), and the
        image-based light of every :class:`~luciole.StandardMaterial` whose own is None.
    environment_intensity : float >= 0, default 1
        Scales the image-based light of StandardMaterials (not the Phong reflections, not
        the skybox). Animatable.
    """

    #: properties that exist but cannot be animated, with the reason (luciole.animation)
    animation_excluded = {"duration": "the scene's loop length cannot itself be animated"}
    _is_root = True

    def __init__(self, background=(0.8, 0.8, 0.8), *, duration: float | None = None, name=None,
                 environment: CubeTexture | None = None,
                 environment_intensity: float = 1.0):  # fmt: skip
        super().__init__(name=name)
        self.background = background
        self.environment = environment
        self.environment_intensity = environment_intensity
        self.duration = duration
        self.fog = None
        self.camera: Camera | None = None

    @property
    def background(self):
        """Background: a colour (linear RGB, a copy; any finite values, clamped to [0, 1]
        when drawn; animatable) or a :class:`luciole.CubeTexture` drawn as a skybox."""
        value = self._background
        return value if isinstance(value, CubeTexture) else value.copy()

    @background.setter
    def background(self, value) -> None:
        self._background = _as_background(value, f"{type(self).__name__}.background")

    environment = validated_property(
        "environment",
        as_cube_texture,
        "Default reflected environment (:class:`luciole.CubeTexture`) of the Phong materials "
        "that leave theirs None; ``None`` (default): none.",
    )
    environment_intensity = scalar_property(
        "environment_intensity",
        "Scale of the StandardMaterials' image-based light (>= 0, default 1).",
        minimum=0,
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
