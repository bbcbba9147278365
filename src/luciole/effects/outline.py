"""Per-object outlines: an inverted hull drawn in the scene pass, or a screen-space edge pass.

>>> import luciole as lc
>>> mesh = lc.Mesh(lc.geometry.box())
>>> mesh.outline = lc.Outline(color=(0, 0, 0), width=2.0, method="hull")
>>> track = mesh.outline.animate("width", [0.0, 1.0], [1.0, 4.0])
"""

from __future__ import annotations

from functools import partial

from luciole.animation.animatable import Animatable
from luciole.validated import as_choice, as_non_negative, as_rgb, flag_property, validated_property

OUTLINE_METHODS = ("hull", "screen")

#: Widest outline in pixels. The screen-space pass searches a disc of this radius at most.
MAX_OUTLINE_WIDTH = 32.0


class Outline(Animatable):
    """A line of constant width in pixels around one mesh.

    Parameters
    ----------
    color : RGB triple or one grey value, linear, >= 0, default black
        Colour of the line (written as is, clamped to [0, 1] by the 8-bit target).
    width : float in [0, 32], default 2.0
        Width of the line in pixels of the rendered image; 0 draws nothing.
    method : {"hull", "screen"}, default "hull"
        ``"hull"``: the inverted hull. The mesh is drawn a second time in the scene pass,
        after the opaque geometry, with front faces culled and every vertex moved in clip
        space along its *smoothed* normal (the mean of the distinct normals of all vertices
        that share its position), by::

            d      = (n_clip.xy * clip.w - clip.xy * n_clip.w) * viewport   (pixels)
            clip' = clip + (normalize(d) * width * 2 / viewport * clip.w, 0, 0)

        i.e. exactly ``width`` pixels on screen in the direction the normal projects to.
        Coincident vertices move together, so hard-edged meshes (a box, with one normal per
        face) get closed outlines; the hull is depth-tested, so nearer objects hide it (and
        the floor an object stands on hides the line along the contact). It needs closed
        meshes (a lone plane has no back to show).

        ``"screen"``: a post pass over buffers of view-space normals, linear depth and object
        ids drawn for this frame. It draws the silhouette (outside the object, ``width``
        pixels, also along the contact with a surface it stands on) and the inner edges
        where the depth has a ridge or the normal turns by more than the chain's
        ``crease_angle`` (a line about ``width`` pixels wide, centred on the edge); see
        :mod:`luciole.gl.passes.screen_outline`. Works on open surfaces too.
    enabled : bool, default True

    Notes
    -----
    Both methods run in headless rendering, so they appear in images and videos alike.
    ``color`` and ``width`` can be keyframed (``outline.animate("width", ...)``).
    """

    def __init__(
        self,
        color=(0.0, 0.0, 0.0),
        width: float = 2.0,
        method: str = "hull",
        *,
        enabled: bool = True,
        name: str | None = None,
    ):
        self.name = name
        self.color = color
        self.width = width
        self.method = method
        self.enabled = enabled

    def __repr__(self) -> str:
        return (
            f"Outline(color={tuple(self._color.tolist())}, width={self._width}, "
            f"method={self._method!r})"
        )

    color = validated_property("color", as_rgb, "Line colour (linear RGB).", copy=True)
    width = validated_property(
        "width",
        partial(as_non_negative, upper=MAX_OUTLINE_WIDTH),
        "Line width in pixels, in [0, 32].",
    )
    method = validated_property(
        "method", partial(as_choice, options=OUTLINE_METHODS), '``"hull"`` or ``"screen"``.'
    )
    enabled = flag_property("enabled", "Whether the outline is drawn.")

    @property
    def visible(self) -> bool:
        """Whether this outline draws anything (enabled and wider than 0 px)."""
        return self._enabled and self._width > 0.0
