"""Cube textures as plain data: six square RGBA8 faces (no GPU objects here).

A :class:`CubeTexture` holds what a camera at the centre of a cube sees looking along each
world axis. Face ``k`` of ``(+X, -X, +Y, -Y, +Z, -Z)`` (three.js's ``px, nx, py, ny, pz,
nz``) is the picture seen looking along that axis, upright and unmirrored, like a photo
taken in that direction with a 90 degree field of view (row 0 at the top):

=====  ==============  ==================  ====================
face   looking along   picture's right     picture's top
=====  ==============  ==================  ====================
+X     +X              +Z                  +Y
-X     -X              -Z                  +Y
+Y     +Y              +X                  +Z
-Y     -Y              +X                  -Z
+Z     +Z              -X                  +Y
-Z     -Z              +X                  +Y
=====  ==============  ==================  ====================

The side faces are upright (+Y at the top); +Y is what a camera looking along -Z (the
default) sees when it tilts up, -Y when it tilts down. :mod:`luciole.reference.cube` has the
same table as a direction -> (face, texel) lookup.

Cube maps made for OpenGL or three.js (a left-handed set: their faces appear mirrored in a
right-handed world unless the lookup is flipped, as three.js does) look right here with
their ``pz`` and ``nz`` exchanged and ``py``/``ny`` turned half a turn: you then see
three.js's view of them turned half a turn about +Y.
"""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np

from luciole.errors import ValidationError
from luciole.math.vectors import require_finite
from luciole.textures import COLORSPACES, FILTERS, _rgba8, effective_colorspace
from luciole.validated import as_choice

FACE_NAMES = ("+X", "-X", "+Y", "-Y", "+Z", "-Z")
#: three.js's names of the faces, in the same order
FACE_KEYS = ("px", "nx", "py", "ny", "pz", "nz")

_ids = itertools.count(1)


class CubeTexture:
    """Six square faces sampled by direction: skyboxes and reflected environments.

    Parameters
    ----------
    faces : sequence of 6 images, or a mapping with keys ``px, nx, py, ny, pz, nz``
        In the order +X, -X, +Y, -Y, +Z, -Z, each an image path, an (S, S, 3|4) uint8
        array (row 0 at the top) or a Pillow image, oriented as in the module's table. The
        :class:`luciole.Texture` rules apply: image modes are converted to RGBA or refused
        with a message naming the file; all faces must be square and of one size.
    colorspace : {"auto", "srgb", "linear"}, default "auto"
        How the 8-bit values are read, by the rule of :class:`luciole.Texture`:
        ``"auto"`` shows the faces as painted in the output the renderer writes (as stored
        for the default linear output, decoded and encoded again for sRGB output), so the
        same image shows the same colour as a texture and as a skybox; ``"srgb"`` always
        decodes them, ``"linear"`` never.
    filter : {"nearest", "linear", "mipmap"}, default "linear"
        As for :class:`luciole.Texture`; ``"mipmap"`` keeps reflections on small curved
        objects from sparkling. Filtering is seamless across the cube's edges.
    name : str, optional

    Raises
    ------
    ResourceError
        A missing or unreadable face file (the message names the path).
    ValidationError
        Not six faces, a face that is not square, faces of different sizes, a wrong
        colour space or filter.

    Notes
    -----
    Six float arrays (linear radiance: finite, >= 0, any magnitude) make an HDR cube
    (:attr:`is_hdr`, stored as float32 on the GPU, ``colorspace`` not applying), for
    image-based light; so do :meth:`from_equirect` of a ``.hdr`` file or a float array and
    :func:`room`.
    """

    def __init__(self, faces, *, colorspace: str = "auto", filter: str = "linear",
                 name: str | None = None):  # fmt: skip
        self.id = next(_ids)
        self.version = 0
        self.name = name
        self.paths: tuple[Path | None, ...] = (None,) * 6
        self.set_faces(faces)
        self.colorspace = colorspace
        self.filter = filter

    # -- faces -------------------------------------------------------------------------------
    def set_faces(self, faces) -> None:
        """Replace the six faces (validated as for the constructor); bumps :attr:`version`."""
        faces = _six(faces, self._label())
        images, paths = [], []
        for face_name, source in zip(FACE_NAMES, faces, strict=True):
            image, path = _face_image(source, f"{self._label()} face {face_name}")
            images.append(image)
            paths.append(path)
        _check_sizes(images, paths, self._label())
        kinds = {image.dtype == np.float32 for image in images}
        if len(kinds) > 1:
            raise ValidationError(
                f"{self._label()}: some faces are 8-bit and some float; give all six as uint8 "
                "images or all six as float arrays"
            )
        for image in images:
            image.setflags(write=False)
        self._faces = tuple(images)
        self.paths = tuple(paths)
        self.version += 1

    @property
    def faces(self) -> tuple[np.ndarray, ...]:
        """The six (S, S, 4) faces, +X, -X, +Y, -Y, +Z, -Z, row 0 at the top: uint8, or
        float32 linear radiance for an HDR cube (:attr:`is_hdr`)."""
        return self._faces

    @property
    def is_hdr(self) -> bool:
        """Whether the faces are float32 linear radiance (values above 1 allowed): given
        as float arrays (finite, >= 0), six of them, or read from a Radiance ``.hdr``
        panorama. ``colorspace`` applies to 8-bit faces only."""
        return self._faces[0].dtype == np.float32

    @property
    def size(self) -> int:
        """The edge of a face in texels."""
        return int(self._faces[0].shape[0])

    @property
    def colorspace(self) -> str:
        """``"auto"`` (default), ``"srgb"`` or ``"linear"``: how the stored values are read."""
        return self._colorspace

    @colorspace.setter
    def colorspace(self, value) -> None:
        self._colorspace = as_choice(
            value, f"{self._label()}.colorspace", COLORSPACES, ignore_case=True
        )

    def effective_colorspace(self, output: str = "linear") -> str:
        """``"linear"`` or ``"srgb"``: how a renderer writing ``output`` reads the faces."""
        return effective_colorspace(self._colorspace, output)

    @property
    def filter(self) -> str:
        """``"nearest"``, ``"linear"`` (default) or ``"mipmap"``."""
        return self._filter

    @filter.setter
    def filter(self, value) -> None:
        self._filter = as_choice(value, f"{self._label()}.filter", FILTERS, ignore_case=True)

    def _label(self) -> str:
        return f"CubeTexture {self.name!r}" if self.name else "CubeTexture"

    def __repr__(self) -> str:
        source = next((f"{str(p.parent)!r}, " for p in self.paths if p is not None), "")
        return (
            f"CubeTexture({source}{self.size}x{self.size} faces, "
            f"colorspace={self._colorspace!r}, filter={self._filter!r})"
        )

    # -- from a panorama ---------------------------------------------------------------------
    @classmethod
    def from_equirect(cls, image, size: int | None = None, *, colorspace: str = "auto",
                      filter: str = "linear", name: str | None = None) -> CubeTexture:  # fmt: skip
        """A cube texture from one equirectangular (latitude-longitude) panorama.

        Parameters
        ----------
        image : image path, (H, 2H, 3|4) uint8 or float array, or Pillow image
            A 2:1 panorama, row 0 at the top (a Radiance ``.hdr`` file or a float array
            gives an HDR cube, :attr:`is_hdr`): column ``x`` of ``W`` is the longitude
            ``phi = 2 pi ((x + 0.5) / W - 0.5)`` measured from -Z toward +X (the centre
            column is what the default camera, looking along -Z, sees; the right half is
            to its right), row ``y`` of ``H`` the latitude ``pi (0.5 - (y + 0.5) / H)``
            (the top row looks up). Direction ``(sin(phi) cos(lat), sin(lat),
            -cos(phi) cos(lat))``.
        size : int, optional
            The face edge in texels; default ``H / 2`` (the panorama's resolution at the
            centre of each face).
        colorspace, filter, name
            As for the constructor.

        Notes
        -----
        Each face texel takes the panorama at its centre's direction, interpolated
        bilinearly between the stored values (wrapping around in longitude).
        """
        from luciole.cube_panorama import equirect_to_faces

        pixels = _panorama(image, "CubeTexture.from_equirect", allow_hdr_file=True)
        height, width = pixels.shape[:2]
        if width != 2 * height:
            raise ValidationError(
                f"CubeTexture.from_equirect: expected a 2:1 panorama (width = 2 x height), "
                f"got {width} x {height}"
            )
        if size is None:
            size = max(1, height // 2)
        if not isinstance(size, (int, np.integer)) or isinstance(size, bool) or size < 1:
            raise ValidationError(
                f"CubeTexture.from_equirect: size: expected a positive integer, got {size!r}"
            )
        faces = equirect_to_faces(pixels, int(size))
        return cls(faces, colorspace=colorspace, filter=filter, name=name)


def sky(
    size: int = 128,
    zenith=(0.10, 0.25, 0.60),
    horizon=(0.70, 0.80, 0.90),
    ground=(0.25, 0.22, 0.20),
    sun_direction=(0.4, 0.5, -0.6),
    sun_color=(1.0, 0.9, 0.7),
    sun_size: float = 3.0,
    *,
    ground_squares: float | None = None,
    filter: str = "linear",
) -> CubeTexture:
    """A procedural sky: a gradient from the horizon to the zenith over a plain ground.

    Parameters
    ----------
    size : int, default 128
        Face edge in texels.
    zenith, horizon, ground : RGB, linear in [0, 1]
        The colour straight up, at the horizon (blended as the square root of the sine of
        the elevation), and below the horizon (a little darker toward the nadir).
    sun_direction : 3 numbers or None, default (0.4, 0.5, -0.6)
        Toward the sun (world space; need not be unit); None: no sun.
    sun_color : RGB, default (1, 0.9, 0.7)
        Added over the disc and, fading, around it.
    sun_size : float, default 3
        Angular radius of the disc, degrees.
    ground_squares : float, optional
        A checkerboard on the ground (the plane one unit below the viewer), this many
        squares per unit, fading into the haze far away; reflections show it well.
    filter : {"nearest", "linear", "mipmap"}, default "linear"

    Returns
    -------
    CubeTexture
        Stored sRGB-encoded (``colorspace="srgb"``), so the dark end keeps its precision.
    """
    from luciole.cube_panorama import sky_faces
    from luciole.math.vectors import as_colour, as_finite_vector

    if not isinstance(size, (int, np.integer)) or isinstance(size, bool) or size < 1:
        raise ValidationError(f"sky: size: expected a positive integer, got {size!r}")
    colours = [as_colour(c, f"sky: {n}") for n, c in (("zenith", zenith), ("horizon", horizon),
               ("ground", ground), ("sun_color", sun_color))]  # fmt: skip
    sun = None
    if sun_direction is not None:
        sun = as_finite_vector(sun_direction, 3, "sky: sun_direction")
        if not np.any(sun):
            raise ValidationError("sky: sun_direction: expected a non-zero direction")
    if not np.isfinite(sun_size) or sun_size <= 0:
        raise ValidationError(f"sky: sun_size: expected degrees > 0, got {sun_size!r}")
    if ground_squares is not None and not (np.isfinite(ground_squares) and ground_squares > 0):
        raise ValidationError(f"sky: ground_squares: expected > 0, got {ground_squares!r}")
    faces = sky_faces(int(size), *colours[:3], sun, colours[3], float(sun_size), ground_squares)
    encoded = [np.round(_encode_srgb(f) * 255.0).astype(np.uint8) for f in faces]
    return CubeTexture(encoded, colorspace="srgb", filter=filter, name="sky")


#: The room's light panels: (wall axis, wall sign, centre (u, v), half sizes (u, v),
#: radiance), in the wall's coordinates (the two other axes, in x, y, z order).
_ROOM_PANELS = (
    (1, 1.0, (0.0, 0.0), (0.45, 0.45), 2.5),  # ceiling
    (0, 1.0, (0.3, -0.1), (0.15, 0.5), 4.0),  # +X wall, a tall strip (y, z)
    (0, -1.0, (0.2, 0.2), (0.3, 0.35), 3.0),  # -X wall
    (2, -1.0, (0.0, 0.3), (0.6, 0.25), 4.0),  # -Z wall, wide (x, y)
    (2, 1.0, (-0.5, 0.1), (0.2, 0.2), 2.0),  # +Z wall, small
)


def room(size: int = 64, *, filter: str = "linear") -> CubeTexture:
    """A neutral studio, generated in code: an HDR cube (like three.js's RoomEnvironment).

    Seen from the centre of a room (the cube [-1, 1]^3): grey walls of radiance 0.5, a
    darker floor (0.25) and a lighter ceiling (0.6), lit by five rectangular light panels
    of radiance 2 to 4 (a large one on the ceiling, strips and squares on the walls). The
    irradiance over pi (what a white diffuse surface reflects) is about 1.2 facing up, 0.65
    to 1.05 facing the walls and 0.37 facing down. Meant as
    :attr:`luciole.Scene.environment` for :class:`luciole.StandardMaterial`, with tone
    mapping.

    Parameters
    ----------
    size : int, default 64
        Face edge in texels.
    filter : {"nearest", "linear", "mipmap"}, default "linear"

    Returns
    -------
    CubeTexture
        Float32 linear faces (:attr:`CubeTexture.is_hdr`), named ``"room"``.
    """
    from luciole.cube_panorama import face_directions

    if not isinstance(size, (int, np.integer)) or isinstance(size, bool) or size < 1:
        raise ValidationError(f"room: size: expected a positive integer, got {size!r}")
    faces = []
    for face in range(6):
        d = face_directions(face, int(size))
        axis = face // 2
        point = d / np.abs(d[..., axis : axis + 1])  # on the wall at +-1 along `axis`
        radiance = np.full(d.shape[:2], 0.5)
        if axis == 1:
            radiance[:] = 0.6 if face == 2 else 0.25
        others = [k for k in range(3) if k != axis]
        u, v = point[..., others[0]], point[..., others[1]]
        for wall_axis, sign, centre, half, value in _ROOM_PANELS:
            if wall_axis == axis and (sign > 0) == (face % 2 == 0):
                inside = (np.abs(u - centre[0]) < half[0]) & (np.abs(v - centre[1]) < half[1])
                radiance[inside] = value
        rgb = np.repeat(radiance[..., None], 3, axis=-1).astype(np.float32)
        faces.append(rgb)
    return CubeTexture(faces, filter=filter, name="room")


def _encode_srgb(c: np.ndarray) -> np.ndarray:
    return np.where(c <= 0.0031308, c * 12.92, 1.055 * np.power(c, 1 / 2.4) - 0.055)


def as_cube_texture(value, where: str) -> CubeTexture | None:
    """``None`` or a :class:`CubeTexture` (anything else is refused naming ``where``)."""
    if value is None or isinstance(value, CubeTexture):
        return value
    raise ValidationError(f"{where}: expected a luciole CubeTexture or None, got "
                          f"{type(value).__name__}")  # fmt: skip


def _six(faces, label: str) -> list:
    if isinstance(faces, dict):
        unknown = sorted(set(faces) - set(FACE_KEYS))
        missing = [k for k in FACE_KEYS if k not in faces]
        if unknown or missing:
            raise ValidationError(
                f"{label}: expected the keys {', '.join(FACE_KEYS)}"
                + (f"; missing {', '.join(missing)}" if missing else "")
                + (f"; unknown {', '.join(map(str, unknown))}" if unknown else "")
            )
        return [faces[k] for k in FACE_KEYS]
    if isinstance(faces, (str, Path, np.ndarray)) or not hasattr(faces, "__len__"):
        raise ValidationError(
            f"{label}: expected six faces (+X, -X, +Y, -Y, +Z, -Z: paths, arrays or images) "
            f"or a mapping px, nx, py, ny, pz, nz; got {type(faces).__name__}"
        )
    faces = list(faces)
    if len(faces) != 6:
        raise ValidationError(
            f"{label}: expected six faces (+X, -X, +Y, -Y, +Z, -Z), got {len(faces)}"
        )
    return faces


def _face_image(source, label: str, allow_hdr_file: bool = False) -> tuple[np.ndarray, Path | None]:
    if isinstance(source, (str, Path)) or hasattr(source, "__fspath__"):
        if allow_hdr_file and str(source).lower().endswith((".hdr", ".pic")):
            from luciole.io.radiance_hdr import read_hdr

            return _rgba_float(read_hdr(source), label), Path(source)
        from luciole.io.textures import load_image

        return load_image(source), Path(source)
    if isinstance(source, np.ndarray) and np.issubdtype(source.dtype, np.floating):
        return _rgba_float(source, label), None
    if hasattr(source, "mode") and hasattr(source, "getbands"):
        from luciole.io.textures import image_to_rgba

        return image_to_rgba(source, label), None
    return _rgba8(source, label), None


def _panorama(source, label: str, allow_hdr_file: bool = False) -> np.ndarray:
    return _face_image(source, label, allow_hdr_file)[0]


def _rgba_float(array: np.ndarray, label: str) -> np.ndarray:
    """An (H, W, 3|4) float array as float32 RGBA (alpha 1 when absent), checked."""
    if array.ndim != 3 or array.shape[2] not in (3, 4) or min(array.shape[:2]) < 1:
        raise ValidationError(
            f"{label}: expected an (H, W, 3) or (H, W, 4) float array, got shape {array.shape}"
        )
    require_finite(array, label, minimum=0, what="radiance values")
    rgba = np.ones(array.shape[:2] + (4,), np.float32)
    rgba[..., : array.shape[2]] = array
    return rgba


def _check_sizes(images, paths, label: str) -> None:
    def named(k: int) -> str:
        return FACE_NAMES[k] + (f" ({str(paths[k])!r})" if paths[k] is not None else "")

    for k, image in enumerate(images):
        height, width = image.shape[:2]
        if width != height:
            raise ValidationError(
                f"{label}: face {named(k)} is {width} x {height}; cube faces must be square"
            )
    first = images[0].shape[0]
    for k, image in enumerate(images[1:], start=1):
        if image.shape[0] != first:
            raise ValidationError(
                f"{label}: face {named(k)} is {image.shape[0]} x {image.shape[0]} but face "
                f"{named(0)} is {first} x {first}; all six faces must have one size"
            )
