"""How points are drawn: the options :class:`~luciole.Points` and emitters share."""

from __future__ import annotations

from luciole.errors import ValidationError
from luciole.textures import Texture, as_texture
from luciole.validated import scalar_property, validated_property

SIZE_SPACES = ("screen", "world")
SHAPES = ("square", "circle")
BLENDINGS = ("normal", "additive")
SORTS = ("none", "back_to_front")


def _choice(options: tuple[str, ...]):
    def convert(value, where: str) -> str:
        if value not in options:
            raise ValidationError(
                f"{where}: expected one of {', '.join(repr(o) for o in options)}, got {value!r}"
            )
        return value

    return convert


class PointStyle:
    """The drawing options of a set of points (unlit: colours are added as they are).

    ``size_space``: ``"screen"`` (sizes are diameters in pixels) or ``"world"`` (diameters in
    world units: farther points are smaller, orthographic cameras included). ``shape``:
    ``"square"`` or ``"circle"`` (the disc inscribed in the square). ``sprite``: a
    :class:`~luciole.Texture` drawn on each point, multiplied by its colour. ``opacity`` in
    [0, 1] multiplies each point's alpha. ``blending``: ``"normal"`` (``src over``, depth
    written when opaque) or ``"additive"`` (``dst + alpha * src``, depth tested, never
    written: fire, sparks, glow). ``sort``: ``"back_to_front"``, ``"none"``, or ``None``
    (back to front for normal blending when a point can be translucent). ``soft`` >= 0
    (world units): translucent and additive points fade as
    ``clamp((z_surface - z_point) / soft, 0, 1)`` (view depths) near the surface behind
    them (0: off; the depth drawn before them is copied once per frame for it).
    """

    size_space = validated_property("size_space", _choice(SIZE_SPACES), "'screen' or 'world'.")
    shape = validated_property("shape", _choice(SHAPES), "'square' or 'circle'.")
    blending = validated_property("blending", _choice(BLENDINGS), "'normal' or 'additive'.")
    sort = validated_property(
        "sort", _choice(SORTS), "'back_to_front', 'none' or None (automatic).", optional=True
    )
    sprite = validated_property(
        "sprite", as_texture, "A Texture drawn on each point, or None.", optional=True
    )
    opacity = scalar_property("opacity", "Alpha multiplier in [0, 1].", minimum=0, maximum=1)
    soft = scalar_property("soft", "Soft-particle fade distance (world units, >= 0).", minimum=0)

    def _set_style(self, size_space, shape, sprite, opacity, blending, sort, soft) -> None:
        self.size_space = size_space
        self.shape = shape
        self.sprite = sprite
        self.opacity = opacity
        self.blending = blending
        self.sort = sort
        self.soft = soft

    def translucent(self) -> bool:
        """Whether a point can be drawn with alpha below 1 (opacity, colours or sprite)."""
        sprite = self.sprite
        return self.opacity < 1.0 or (isinstance(sprite, Texture) and sprite.has_transparency)

    @property
    def resolved_sort(self) -> str:
        """The order used: ``sort`` when set, else back to front for translucent normal points."""
        if self.sort is not None:
            return self.sort
        return "back_to_front" if self.blending == "normal" and self.translucent() else "none"
