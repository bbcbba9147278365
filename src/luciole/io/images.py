"""Writing and checking PNG files atomically: a reader never sees a half-written image.

A PNG is first written to a temporary file in the destination's folder (``.NAME.XXXX.tmp``),
then moved over the destination with :func:`os.replace`, which is atomic on POSIX and Windows
when both paths are on the same file system. An interrupted write leaves at most a stale
temporary file, which :func:`remove_stale_temporaries` deletes.

PNGs are encoded by :func:`encode_png` (NumPy filtering + zlib), which holds Python's global
interpreter lock only briefly, so a writer thread can encode while another thread renders.
"""

from __future__ import annotations

import contextlib
import os
import struct
import tempfile
import zlib
from pathlib import Path

import numpy as np
from PIL import Image

from luciole.errors import ExportError, ValidationError

TEMP_SUFFIX = ".tmp"


def as_rgb8(image) -> np.ndarray:
    """``image`` as a C-contiguous (H, W, 3) uint8 array, or raise :class:`ValidationError`."""
    array = np.asarray(image)
    if array.ndim != 3 or array.shape[2] not in (3, 4) or array.dtype != np.uint8:
        raise ValidationError(
            f"image: expected an (H, W, 3) uint8 array, got shape {array.shape} {array.dtype}"
        )
    return np.ascontiguousarray(array[:, :, :3])


def encode_png(image, compress_level: int = 6) -> bytes:
    """An (H, W, 3) uint8 image as the bytes of an 8-bit RGB PNG file (row 0 at the top).

    Every row uses PNG's "Up" filter (the row above subtracted, modulo 256), which suits
    rendered images, then zlib deflates the rows. NumPy and zlib both release the global
    interpreter lock while they work; Pillow's encoder holds it for most of its time and is
    several times slower at the same size.

    Parameters
    ----------
    image : (H, W, 3) uint8 array
    compress_level : int, 0..9, default 6
        zlib level: 0 stores, 1 is fastest, 9 is smallest.

    Returns
    -------
    bytes
    """
    pixels = as_rgb8(image)
    height, width, _ = pixels.shape
    return _encode(pixels.reshape(height, 3 * width), width, 8, 2, compress_level)


def encode_png16(image, compress_level: int = 6) -> bytes:
    """An (H, W) uint16 array as the bytes of a 16-bit greyscale PNG file (row 0 at the top).

    Lossless: every value 0..65535 reads back as written (``read_png16``). Rows use the
    "Up" filter on the big-endian bytes, like :func:`encode_png`.
    """
    array = np.asarray(image)
    if array.ndim != 2 or array.dtype != np.uint16:
        raise ValidationError(
            f"image: expected an (H, W) uint16 array, got shape {array.shape} {array.dtype}"
        )
    height, width = array.shape
    big_endian = np.ascontiguousarray(array, ">u2").view(np.uint8).reshape(height, 2 * width)
    return _encode(big_endian, width, 16, 0, compress_level)


def _encode(flat: np.ndarray, width: int, bit_depth: int, colour_type: int,
            compress_level: int) -> bytes:  # fmt: skip
    """PNG bytes of rows of bytes ``flat`` (H, bytes per row), each filtered with "Up"."""
    if not isinstance(compress_level, int) or not 0 <= compress_level <= 9:
        raise ValidationError(f"compress_level: expected an integer 0..9, got {compress_level!r}")
    height, row_bytes = flat.shape
    rows = np.empty((height, 1 + row_bytes), np.uint8)
    rows[:, 0] = 2  # filter type Up
    rows[0, 1:] = flat[0]  # the row above the first one is zero
    np.subtract(flat[1:], flat[:-1], out=rows[1:, 1:])  # uint8: wraps modulo 256
    header = struct.pack(">IIBBBBB", width, height, bit_depth, colour_type, 0, 0, 0)
    return b"".join(
        (
            b"\x89PNG\r\n\x1a\n",
            _chunk(b"IHDR", header),
            _chunk(b"IDAT", zlib.compress(rows.data, compress_level)),
            _chunk(b"IEND", b""),
        )
    )


def _chunk(kind: bytes, data: bytes) -> bytes:
    crc = zlib.crc32(data, zlib.crc32(kind))
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", crc)


def temporary_prefix(path: Path) -> str:
    """The name prefix of the temporary files written for ``path``: ``.NAME.``."""
    return f".{path.name}."


def publish(temp: Path, path: Path) -> None:
    """Move a finished temporary file over ``path`` atomically, with ordinary permissions.

    :func:`tempfile.mkstemp` creates files readable by their owner only; the result gets the
    mode a plain ``open()`` would have given it (0666 less the umask).
    """
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(temp, 0o666 & ~umask)
    os.replace(temp, path)


def write_png_atomic(path, image, *, compress_level: int = 6) -> Path:
    """Write ``image`` to ``path`` as an 8-bit RGB PNG, atomically.

    Parameters
    ----------
    path : str or Path
        Destination; its folder must exist. An existing file is replaced.
    image : (H, W, 3) uint8 array
        Row 0 at the top (an alpha channel, if any, is dropped).
    compress_level : int, 0..9, default 6
        zlib level: 0 stores, 1 is fastest, 9 is smallest.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    ExportError
        If the file cannot be written (missing folder, permission, disk full); the message
        names the path and the system's reason. No partial file is left behind.
    """
    return write_bytes_atomic(path, encode_png(image, compress_level))


def write_bytes_atomic(path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (a temporary file beside it, then a rename).

    Raises :class:`ExportError` naming the path if it cannot be written; no partial file is
    left behind. Returns ``path``.
    """
    path = Path(path)
    fd = None
    temp = None
    try:
        fd, temp_name = tempfile.mkstemp(
            prefix=temporary_prefix(path), suffix=TEMP_SUFFIX, dir=path.parent
        )
        temp = Path(temp_name)
        with os.fdopen(fd, "wb") as stream:
            fd = None  # owned by the stream now
            stream.write(data)
        publish(temp, path)
        temp = None
    except OSError as exc:
        raise ExportError(f"cannot write {path}: {exc.strerror or exc}") from exc
    finally:
        if fd is not None:
            os.close(fd)
        if temp is not None:
            with contextlib.suppress(OSError):
                temp.unlink()
    return path


def png_size(path) -> tuple[int, int] | None:
    """``(width, height)`` of a complete, undamaged 8-bit RGB PNG at ``path``, else None.

    The whole file is checked: every chunk's CRC up to ``IEND`` (so a truncated file is
    rejected), and the image must decode. Missing files, other formats and other pixel modes
    give None.
    """
    try:
        with Image.open(path) as image:
            if image.format != "PNG" or image.mode != "RGB":
                return None
            size = image.size
            image.verify()
        with Image.open(path) as image:
            image.load()
    except (OSError, SyntaxError, ValueError, Image.DecompressionBombError):
        return None
    return size


def read_png(path) -> np.ndarray:
    """The PNG at ``path`` as an (H, W, 3) uint8 array, row 0 at the top."""
    with Image.open(path) as image:
        return np.asarray(image.convert("RGB"))


def read_png16(path) -> np.ndarray:
    """A 16-bit greyscale PNG (such as ``NAME_id.png``) as an (H, W) uint16 array."""
    with Image.open(path) as image:
        if image.mode not in ("I;16", "I;16B", "I"):
            raise ValidationError(f"{path}: not a 16-bit greyscale PNG (mode {image.mode})")
        return np.asarray(image).astype(np.uint16)


def remove_stale_temporaries(folder, name_glob: str = "*") -> list[Path]:
    """Delete the temporary files that interrupted :func:`write_png_atomic` calls left.

    Parameters
    ----------
    folder : str or Path
    name_glob : str, default "*"
        Glob of the destination names whose temporaries to remove (e.g. ``"frame_*.png"``).

    Returns
    -------
    list of Path
        The files removed.
    """
    removed = []
    for temp in Path(folder).glob(f".{name_glob}.*{TEMP_SUFFIX}"):
        with contextlib.suppress(OSError):
            temp.unlink()
            removed.append(temp)
    return removed
