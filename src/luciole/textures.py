"""Textures as plain data: an RGBA8 image plus how it is sampled (no GPU objects here).

A :class:`Texture` holds an (H, W, 4) uint8 image with row 0 at the *top* of the picture, as
image files and NumPy arrays store it. Texture coordinates follow OpenGL: ``(u, v) = (0, 0)``
is the bottom-left corner of the image and ``(1, 1)`` its top-right corner, so the renderer
flips the rows on upload. The renderer's texture cache uploads an image once and again only
when :attr:`Texture.version` changes.

>>> import numpy as np, luciole as lc
>>> tex = lc.Texture(np.zeros((4, 8, 3), np.uint8), wrap="mirrored_repeat", filter="nearest")
>>> tex.size
(8, 4)
"""

from __future__ import annotations

import itertools
from functools import partial
from pathlib import Path

import numpy as np

from luciole.animation.animatable import Animatable
from luciole.errors import ValidationError
from luciole.math.vectors import as_finite_vector, is_scalar
from luciole.validated import as_choice, validated_property

WRAP_MODES = ("repeat", "mirrored_repeat", "clamp_to_edge", "clamp_to_border")
FILTERS = ("nearest", "linear", "mipmap")
COLORSPACES = ("auto", "linear", "srgb")

_ids = itertools.count(1)


def effective_colorspace(colorspace: str, output: str = "linear", data: bool = False) -> str:
    """How an image's stored 8-bit values are read: ``"linear"`` (as they are) or ``"srgb"``.

    The one rule of :class:`Texture` and :class:`~luciole.CubeTexture`: ``"auto"`` (their
    default) shows the image as it was painted in the output the renderer writes, so its
    values come out as stored: read as they are for the default linear output, decoded from
    sRGB for ``output="srgb"`` (which encodes them again). ``data`` (a normal map) is always
    read as stored. ``"linear"`` and ``"srgb"`` are explicit choices and stay as given.
    """
    if colorspace != "auto":
        return colorspace
    return "srgb" if output == "srgb" and not data else "linear"


def _rgba_float(color, name: str) -> np.ndarray:
    """RGB or RGBA in [0, 1] as 4 floats (alpha 1 when omitted)."""
    try:
        c = np.asarray(color, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise ValidationError(f"{name}: expected 3 or 4 numbers in [0, 1], got {color!r}") from None
    if c.size == 3:
        c = np.append(c, 1.0)
    c = as_finite_vector(c, 4, name)
    if np.any((c < 0) | (c > 1)):
        raise ValidationError(f"{name}: expected values in [0, 1], got {tuple(c.tolist())}")
    return c


def _uv_pair(value, name: str) -> np.ndarray:
    """Two finite numbers (one number is used for both)."""
    if is_scalar(value):
        value = (value, value)
    return as_finite_vector(value, 2, name)


def _wrap_pair(value, name: str) -> tuple[str, str]:
    """One wrap mode for both axes, or ``(wrap_s, wrap_t)``; ``clamp_to_border`` on both or
    neither (the border ring frames the whole image)."""
    if isinstance(value, (tuple, list)) and len(value) == 2:
        pair = tuple(as_choice(v, name, WRAP_MODES, ignore_case=True) for v in value)
    else:
        mode = as_choice(value, name, WRAP_MODES, ignore_case=True)
        pair = (mode, mode)
    if ("clamp_to_border" in pair) and pair[0] != pair[1]:
        raise ValidationError(
            f"{name}: clamp_to_border applies to both axes or neither, got {pair!r}"
        )
    return pair


def _angle(value, name: str) -> float:
    """A finite number (radians)."""
    if isinstance(value, (bool, str)) or not is_scalar(value):
        raise ValidationError(f"{name}: expected a number (radians), got {value!r}")
    return float(as_finite_vector([value], 1, name)[0])


class Texture(Animatable):
    """An image sampled by materials, with its wrap mode, filter and colour space.

    Parameters
    ----------
    source : str, os.PathLike, (H, W, 3) or (H, W, 4) uint8 array, or PIL.Image.Image
        An image file (read now with Pillow, see :func:`luciole.io.textures.load_image`) or
        pixels with row 0 at the top. RGB images get alpha 255.
    wrap : {"repeat", "mirrored_repeat", "clamp_to_edge", "clamp_to_border"}, default "repeat"
        What texture coordinates outside [0, 1] read, in both directions: the image tiled,
        tiled with every other copy mirrored, the nearest edge texel, or ``border_color``.
        A pair ``(wrap_s, wrap_t)`` sets u and v apart (``clamp_to_border`` on both only).
    filter : {"nearest", "linear", "mipmap"}, default "linear"
        ``"nearest"``: the texel under the sample point. ``"linear"``: bilinear between the
        four nearest texel centres. ``"mipmap"``: trilinear (bilinear in the two nearest
        mipmap levels, blended); mipmaps are built on upload; magnified like ``"linear"``.
    colorspace : {"auto", "linear", "srgb"}, default "auto"
        How the stored 8-bit values are interpreted. ``"auto"``: the image shows as it was
        painted in the output the renderer writes: values as stored for the default linear
        output (the report's look: its shaders used the stored values directly), decoded
        from sRGB and encoded again for ``Renderer(colorspace="srgb")``
        (:func:`effective_colorspace`; a normal map is always read as stored). ``"srgb"``
        always decodes them to linear RGB with the sRGB transfer function (IEC 61966-2-1)
        before filtering and lighting: ``c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) **
        2.4``; alpha stays linear. ``"linear"`` always reads them as stored (data).
    border_color : 4 floats in [0, 1], default (0, 0, 0, 0)
        Linear RGBA read outside [0, 1] with ``wrap="clamp_to_border"``.
    uv_scale, uv_offset : 2 floats, default (1, 1) and (0, 0)
        Texture transform applied to the mesh's coordinates before wrapping:
        ``st = uv * uv_scale + uv_offset`` (``uv_scale = (4, 4)`` tiles the image 4 times).
        Animatable, like ``border_color`` (``texture.animate("uv_offset", ...)`` scrolls it).
    uv_rotation : float, default 0
        Radians, counter-clockwise about the uv origin (v up), applied after the scale:
        ``st = R(uv_rotation) (uv * uv_scale) + uv_offset`` (glTF's
        ``KHR_texture_transform``). Animatable.
    uv_set : {0, 1}, default 0
        Which texture coordinates it is read at: the geometry's ``uvs`` (0) or ``uvs1`` (1,
        glTF's ``texCoord: 1``); a geometry without ``uvs1`` reads ``uvs``.
    name : str, optional

    Raises
    ------
    ResourceError
        A file that is missing, unreadable or in an unsupported mode (the message names it).
    ValidationError
        An array of the wrong shape or dtype, or an unknown wrap, filter or colour space.
    """

    animation_excluded = {"uv_set": "which texture coordinates a texture reads is a choice"}

    def __init__(
        self,
        source,
        wrap: str = "repeat",
        filter: str = "linear",
        colorspace: str = "auto",
        *,
        border_color=(0.0, 0.0, 0.0, 0.0),
        uv_scale=(1.0, 1.0),
        uv_offset=(0.0, 0.0),
        uv_rotation: float = 0.0,
        uv_set: int = 0,
        name: str | None = None,
    ):
        self.id = next(_ids)
        self.version = 0
        self.path: Path | None = None
        self.name = name
        self.set_image(source)
        self.wrap = wrap
        self.filter = filter
        self.colorspace = colorspace
        self.border_color = border_color
        self.uv_scale = uv_scale
        self.uv_offset = uv_offset
        self.uv_rotation = uv_rotation
        self.uv_set = uv_set

    def effective_colorspace(self, output: str = "linear", data: bool = False) -> str:
        """``"linear"`` or ``"srgb"``: how a renderer writing ``output`` reads the stored
        values (:func:`effective_colorspace`)."""
        return effective_colorspace(self._colorspace, output, data)

    def __repr__(self) -> str:
        what = f"{str(self.path)!r}" if self.path is not None else f"{self.width}x{self.height}"
        return (
            f"Texture({what}, wrap={self.wrap!r}, filter={self._filter!r}, "
            f"colorspace={self._colorspace!r})"
        )

    # -- image -------------------------------------------------------------------------------
    def set_image(self, source) -> None:
        """Replace the pixels (a path, an array or a Pillow image); bumps :attr:`version`."""
        if isinstance(source, (str, Path)) or hasattr(source, "__fspath__"):
            from luciole.io.textures import load_image

            self._image = load_image(source)
            self.path = Path(source)
        elif hasattr(source, "mode") and hasattr(source, "getbands"):  # a PIL image
            from luciole.io.textures import image_to_rgba

            self._image = image_to_rgba(source, self.name or "PIL image")
            self.path = None
        else:
            self._image = _rgba8(source, self._label())
            self.path = None
        self._image.setflags(write=False)
        self.version += 1

    @property
    def image(self) -> np.ndarray:
        """The (H, W, 4) uint8 RGBA pixels, row 0 at the top (read-only view)."""
        return self._image

    @property
    def size(self) -> tuple[int, int]:
        """``(width, height)`` in texels."""
        return int(self._image.shape[1]), int(self._image.shape[0])

    @property
    def width(self) -> int:
        return int(self._image.shape[1])

    @property
    def height(self) -> int:
        return int(self._image.shape[0])

    @property
    def has_transparency(self) -> bool:
        """Whether any texel has alpha below 255."""
        return bool(np.any(self._image[..., 3] < 255))

    # -- sampling state ----------------------------------------------------------------------
    def _label(self) -> str:
        if self.name:
            return f"Texture {self.name!r}"
        if getattr(self, "path", None) is not None:
            return f"Texture {str(self.path)!r}"
        return "Texture"

    @property
    def wrap(self) -> str | tuple[str, str]:
        """What coordinates outside [0, 1] read: ``"repeat"``, ``"mirrored_repeat"``,
        ``"clamp_to_edge"`` or ``"clamp_to_border"``; a pair ``(wrap_s, wrap_t)`` sets the
        two axes apart (glTF's ``wrapS`` / ``wrapT``; ``clamp_to_border`` only on both).
        Reads back as one name when both axes agree, else as the pair."""
        s, t = self._wraps
        return s if s == t else (s, t)

    @wrap.setter
    def wrap(self, value) -> None:
        self._wraps = _wrap_pair(value, f"{self._label()}.wrap")

    @property
    def uv_set(self) -> int:
        """0: read at the geometry's ``uvs``; 1: at its ``uvs1`` (``uvs`` where it has none)."""
        return self._uv_set

    @uv_set.setter
    def uv_set(self, value) -> None:
        if isinstance(value, bool) or value not in (0, 1):
            raise ValidationError(f"{self._label()}.uv_set: expected 0 or 1, got {value!r}")
        self._uv_set = int(value)

    @property
    def wrap_s(self) -> str:
        """The wrap mode along u (the image's width)."""
        return self._wraps[0]

    @property
    def wrap_t(self) -> str:
        """The wrap mode along v (the image's height)."""
        return self._wraps[1]

    filter = validated_property(
        "filter",
        partial(as_choice, ignore_case=True, options=FILTERS),
        '``"nearest"``, ``"linear"`` (bilinear) or ``"mipmap"`` (trilinear).',
        label=_label,
    )
    colorspace = validated_property(
        "colorspace",
        partial(as_choice, ignore_case=True, options=COLORSPACES),
        '``"auto"`` (as painted, in the output written: :func:`effective_colorspace`), '
        '``"linear"`` (as stored) or ``"srgb"`` (decoded with the sRGB transfer function).',
        label=_label,
    )
    border_color = validated_property(
        "border_color",
        _rgba_float,
        'Linear RGBA in [0, 1] read outside [0, 1] with ``wrap="clamp_to_border"``.',
        copy=True,
        label=_label,
    )
    uv_scale = validated_property(
        "uv_scale",
        _uv_pair,
        "Scale of the texture transform ``st = uv * uv_scale + uv_offset`` (2 numbers).",
        copy=True,
        label=_label,
    )
    uv_offset = validated_property(
        "uv_offset",
        _uv_pair,
        "Offset of the texture transform ``st = uv * uv_scale + uv_offset`` (2 numbers).",
        copy=True,
        label=_label,
    )
    uv_rotation = validated_property(
        "uv_rotation",
        _angle,
        "Rotation (radians, counter-clockwise about the uv origin, v up) of the texture "
        "transform ``st = R(uv_rotation) (uv * uv_scale) + uv_offset`` (default 0).",
        label=_label,
    )


def as_texture(value, name: str) -> Texture | None:
    """``None``, a :class:`Texture`, or a path/array/Pillow image wrapped in a new Texture."""
    if value is None or isinstance(value, Texture):
        return value
    if isinstance(value, (str, Path, np.ndarray)) or hasattr(value, "__fspath__"):
        return Texture(value)
    if hasattr(value, "mode") and hasattr(value, "getbands"):
        return Texture(value)
    raise ValidationError(
        f"{name}: expected a luciole Texture, an image path or an (H, W, 3|4) uint8 array, "
        f"got {type(value).__name__}"
    )


def checker(
    squares: int = 8,
    size: int = 64,
    colors=((1.0, 1.0, 1.0), (0.1, 0.1, 0.1)),
    **texture_options,
) -> Texture:
    """A ``squares`` x ``squares`` checkerboard of ``size`` x ``size`` texels.

    The top-left square has ``colors[0]`` (linear RGB or RGBA in [0, 1]). Extra keyword
    arguments go to :class:`Texture` (``wrap``, ``filter``, ...).
    """
    if squares < 1 or size < squares:
        raise ValidationError(f"checker: need 1 <= squares <= size, got {squares} and {size}")
    a, b = (_rgba_unorm(c, "checker.colors") for c in colors)
    cell = (np.arange(size) * squares) // size
    odd = (cell[:, None] + cell[None, :]) % 2 == 1
    return Texture(np.where(odd[..., None], b, a).astype(np.uint8), **texture_options)


def ramp(colors, **texture_options) -> Texture:
    """A one-row toon ramp: texel ``i`` of ``n`` is lit by ``N.L`` in ``[i/n, (i+1)/n)``.

    ``colors`` are linear RGB (or RGBA) in [0, 1], darkest (``N.L = 0``) first; a number is a
    grey level. Defaults to ``wrap="clamp_to_edge", filter="nearest"`` (hard bands); pass
    ``filter="linear"`` for soft transitions.
    """
    rows = [_rgba_unorm(np.repeat(c, 3) if np.ndim(c) == 0 else c, "ramp.colors") for c in colors]
    if not rows:
        raise ValidationError("ramp: expected at least one colour")
    texture_options.setdefault("wrap", "clamp_to_edge")
    texture_options.setdefault("filter", "nearest")
    return Texture(np.stack(rows)[None, :, :], **texture_options)


def _rgba_unorm(color, name: str) -> np.ndarray:
    return np.round(_rgba_float(color, name) * 255.0).astype(np.uint8)


def _rgba8(source, label: str) -> np.ndarray:
    array = np.asarray(source) if not isinstance(source, np.ndarray) else source
    if array.dtype != np.uint8:
        raise ValidationError(
            f"{label}: expected a uint8 image array, got dtype {array.dtype}; convert floats in "
            "[0, 1] with (a * 255).round().astype(numpy.uint8)"
        )
    if array.ndim != 3 or array.shape[2] not in (3, 4) or array.shape[0] < 1 or array.shape[1] < 1:
        raise ValidationError(
            f"{label}: expected an (H, W, 3) or (H, W, 4) image array, got shape {array.shape}"
        )
    if array.shape[2] == 3:
        alpha = np.full(array.shape[:2] + (1,), 255, np.uint8)
        array = np.concatenate([array, alpha], axis=2)
    return np.array(array, dtype=np.uint8, order="C", copy=True)


def normal_map_from_heights(heights, scale: float = 1.0, **texture_options) -> Texture:
    """A tangent-space normal map (linear, OpenGL / glTF convention) of a height field.

    Parameters
    ----------
    heights : (H, W) floats
        Heights over the texture, row 0 at the top (``v = 1``), in units where the texture
        spans 1 x 1 in ``(u, v)``; the field is taken as tiling (periodic) for the slopes.
    scale : float, default 1
        Multiplies the heights (how deep the relief is).
    **texture_options
        Given to :class:`Texture` (``wrap``, ``filter``, ``uv_scale``...); the colour space is
        always linear.

    Notes
    -----
    The surface ``z = scale * h(u, v)`` has the normal
    ``normalize(-scale dh/du, -scale dh/dv, 1)`` in the tangent frame (T = u, B = v),
    stored as ``round((n + 1) / 2 * 255)``; the slopes are central differences.
    """
    h = np.asarray(heights, np.float64)
    if h.ndim != 2 or min(h.shape) < 1 or not np.all(np.isfinite(h)):
        raise ValidationError(
            f"normal_map_from_heights: expected an (H, W) array of finite heights, got shape "
            f"{h.shape}"
        )
    rows, columns = h.shape
    du = (np.roll(h, -1, axis=1) - np.roll(h, 1, axis=1)) * (columns / 2.0)
    dv = (np.roll(h, 1, axis=0) - np.roll(h, -1, axis=0)) * (rows / 2.0)  # v grows upward
    n = np.stack([-scale * du, -scale * dv, np.ones_like(h)], axis=-1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    texels = np.round((n + 1.0) / 2.0 * 255.0).astype(np.uint8)
    texture_options["colorspace"] = "linear"
    return Texture(texels, **texture_options)
