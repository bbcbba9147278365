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
from luciole.validated import as_non_negative, flag_property, scalar_property, validated_property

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

    outlines = flag_property("outlines", "Whether the outline stages (2 and 3) may run.")
    fog = flag_property("fog", "Whether the fog stage (4) may run.")
    depth_threshold = validated_property(
        "depth_threshold",
        as_non_negative,
        "Relative inverse-depth ridge that makes an inner edge (>= 0).",
    )
    crease_angle = scalar_property(
        "crease_angle",
        "Normal turn in degrees that makes a crease, in [0, 180].",
        minimum=0,
        maximum=180,
        expected="degrees in [0, 180]",
    )
