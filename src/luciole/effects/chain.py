"""The post-processing chain: a fixed order of stages and the settings shared by them.

Stages run in this order every frame (a stage with nothing to do is skipped, so a scene with
no effect renders exactly as the plain renderer)::

    1. scene            meshes lit by every light, into the scene target (MSAA resolved)
    2. hull_outlines    inverted hulls of meshes with Outline(method="hull"), drawn in the
                        scene pass after the opaque geometry (so they are multisampled and
                        depth-tested like it)
    3. screen_outlines  edge pass for meshes with Outline(method="screen"), from normals,
                        linear depth and object ids drawn for the frame
    4. fog              scene.fog: Fog, or UnderwaterFog while the camera is under the water
    5. custom           ``Renderer.post_passes``, user passes, in list order
    6. output           the image read() returns and render_to() copies

Outlines come before fog so distant outlines fade into the fog with their objects.

The settings live on ``scene.effects`` (a :class:`PostChain`, for settings that belong to a
scene and its file) or else on ``renderer.effects`` (the renderer's default).

>>> import luciole as lc
>>> chain = lc.PostChain(crease_angle=30.0)
>>> chain.STAGES[2]
'screen_outlines'
"""

from __future__ import annotations

from luciole.animation.animatable import Animatable
from luciole.effects._checks import flag, non_negative
from luciole.errors import ValidationError
from luciole.math.vectors import as_finite_scalar

STAGES = ("scene", "hull_outlines", "screen_outlines", "fog", "custom", "output")


class PostChain(Animatable):
    """Which effect stages may run, and the screen-space edge thresholds.

    Parameters
    ----------
    outlines : bool, default True
        Draw the outlines meshes ask for (False: skip stages 2 and 3, e.g. for fast previews).
    fog : bool, default True
        Apply ``scene.fog`` (False: skip stage 4).
    depth_threshold : float >= 0, default 0.05
        Screen outlines: a pixel ``q`` is on an inner depth edge when the inverse depth
        ``w = 1/z`` has a ridge there along x or y, ``2 w_q - w_left - w_right >
        depth_threshold * w_q`` (a relative jump; 0 in exact arithmetic on any plane, however
        steep, so flat faces never get lines).
    crease_angle : float in [0, 180] degrees, default 40.0
        Screen outlines: neighbouring pixels of one object whose normals differ by more than
        this angle are on a crease.

    Raises
    ------
    ValidationError
        Naming the parameter.
    """

    STAGES = STAGES

    def __init__(
        self,
        *,
        outlines: bool = True,
        fog: bool = True,
        depth_threshold: float = 0.05,
        crease_angle: float = 40.0,
        name: str | None = None,
    ):
        self.name = name
        self.outlines = outlines
        self.fog = fog
        self.depth_threshold = depth_threshold
        self.crease_angle = crease_angle

    def __repr__(self) -> str:
        return (
            f"PostChain(outlines={self._outlines}, fog={self._fog}, "
            f"depth_threshold={self._depth_threshold}, crease_angle={self._crease_angle})"
        )

    @property
    def outlines(self) -> bool:
        return self._outlines

    @outlines.setter
    def outlines(self, value: bool) -> None:
        self._outlines = flag(value, "PostChain.outlines")

    @property
    def fog(self) -> bool:
        return self._fog

    @fog.setter
    def fog(self, value: bool) -> None:
        self._fog = flag(value, "PostChain.fog")

    @property
    def depth_threshold(self) -> float:
        """Relative inverse-depth ridge that makes an inner edge (>= 0)."""
        return self._depth_threshold

    @depth_threshold.setter
    def depth_threshold(self, value: float) -> None:
        self._depth_threshold = non_negative(value, "PostChain.depth_threshold")

    @property
    def crease_angle(self) -> float:
        """Normal turn in degrees that makes a crease, in [0, 180]."""
        return self._crease_angle

    @crease_angle.setter
    def crease_angle(self, value: float) -> None:
        angle = as_finite_scalar(value, "PostChain.crease_angle")
        if not 0.0 <= angle <= 180.0:
            raise ValidationError(
                f"PostChain.crease_angle: expected degrees in [0, 180], got {angle}"
            )
        self._crease_angle = angle
