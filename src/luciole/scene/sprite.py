"""Sprite: one camera-facing textured quad of a size in world units (three.js's Sprite)."""

from __future__ import annotations

import numpy as np

from luciole.errors import ValidationError
from luciole.math.vectors import as_colour, as_finite_vector
from luciole.scene import live_drawables
from luciole.scene.node import Node
from luciole.scene.object_ids import ObjectIdentified
from luciole.scene.point_style import PointStyle
from luciole.textures import as_texture
from luciole.validated import colour_property, validated_property


def _size(value, where: str) -> np.ndarray:
    size = as_finite_vector(value, 2, where)
    if np.any(size <= 0):
        raise ValidationError(f"{where}: expected a width and a height > 0, got {size.tolist()}")
    return size


class Sprite(ObjectIdentified, Node, PointStyle):
    """A quad facing the camera at the node's world position, ``size = (w, h)`` world units.

    Its projected width and height are ``w P[0][0] W / 2 / clip_w`` and
    ``h P[1][1] H / 2 / clip_w`` pixels (``W x H`` the image), as a world-size point's; it
    stays upright on the screen whatever the camera's roll. The texture (row 0 at the top of
    the quad) is multiplied by ``color`` and unlit; texels with alpha below 1 blend ("over",
    sorted with the other translucent points) unless ``blending="additive"``.

    Parameters
    ----------
    texture : Texture
    size : (w, h) > 0, default (1, 1)
    color : linear RGB tint, default white
    opacity : float in [0, 1]
    blending : "normal" or "additive"
    """

    animation_excluded = {"object_id": "an object id is a label, not a quantity"}

    size = validated_property("size", _size, "(width, height) in world units.", copy=True)
    color = colour_property("color", "Tint (linear RGB).")

    def __init__(self, texture, size=(1.0, 1.0), *, color=(1.0, 1.0, 1.0), opacity=1.0,
                 blending="normal", object_id: int | None = None, **node_kwargs):  # fmt: skip
        super().__init__(**node_kwargs)
        texture = as_texture(texture, "Sprite.texture")
        if texture is None:
            raise ValidationError("Sprite.texture: expected a Texture, got None")
        self.size = size
        self.color = as_colour(color, "Sprite.color")
        self._set_style("world", "square", texture, opacity, blending, None, 0.0)
        live_drawables.register(self)
        self._init_object_id(object_id)

    @property
    def texture(self):
        return self.sprite
