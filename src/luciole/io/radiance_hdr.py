"""Radiance RGBE (``.hdr``) images: reading (flat and run-length encoded scanlines) and
writing (run-length encoded), as float32 linear RGB.

Each pixel is a shared exponent ``e`` and three 8-bit mantissas ``m``: the value is
``(m + 0.5) * 2^(e - 136)`` (Ward's ``colr_color``), 0 where ``e = 0``. Only the standard
``-Y H +X W`` orientation (row 0 at the top) is read; others are refused with the file name.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from luciole.errors import ResourceError

_MAGIC = (b"#?RADIANCE", b"#?RGBE")


def read_hdr(path) -> np.ndarray:
    """The (H, W, 3) float32 linear RGB of a Radiance ``.hdr`` file.

    Raises
    ------
    ResourceError
        A missing or unreadable file, or one that is not an RGBE image (naming the path
        and what was wrong).
    """
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise ResourceError(f"{path}: cannot read the HDR image ({exc.strerror})") from None
    try:
        return _decode(data)
    except (ValueError, IndexError) as exc:
        raise ResourceError(f"{path}: not a readable Radiance RGBE image: {exc}") from None


def _decode(data: bytes) -> np.ndarray:
    if not data.startswith(_MAGIC):
        raise ValueError("it does not start with #?RADIANCE")
    position = 0
    while True:  # header lines up to an empty one
        end = data.index(b"\n", position)
        line = data[position:end].strip()
        position = end + 1
        if line.startswith(b"FORMAT=") and line != b"FORMAT=32-bit_rle_rgbe":
            raise ValueError(
                f"unsupported {line.decode(errors='replace')} (expected 32-bit_rle_rgbe)"
            )
        if not line:
            break
    end = data.index(b"\n", position)
    size = data[position:end].split()
    position = end + 1
    if len(size) != 4 or size[0] != b"-Y" or size[2] != b"+X":
        raise ValueError(f"unsupported orientation {b' '.join(size).decode(errors='replace')!r}"
                         " (expected '-Y H +X W')")  # fmt: skip
    height, width = int(size[1]), int(size[3])
    buffer = np.frombuffer(data, np.uint8)
    rgbe = np.empty((height, width, 4), np.uint8)
    for row in range(height):
        position = _scanline(buffer, position, width, rgbe[row])
    return _to_float(rgbe)


def _scanline(buffer: np.ndarray, position: int, width: int, out: np.ndarray) -> int:
    head = buffer[position : position + 4]
    rle = 8 <= width < 32768 and head[0] == 2 and head[1] == 2 and not head[2] & 0x80
    if not rle:  # flat pixels
        out[:] = buffer[position : position + 4 * width].reshape(width, 4)
        return position + 4 * width
    if (int(head[2]) << 8 | int(head[3])) != width:
        raise ValueError("a scanline's length differs from the image width")
    position += 4
    for channel in range(4):
        x = 0
        while x < width:
            count = int(buffer[position])
            position += 1
            if count > 128:  # a run of one value
                count -= 128
                out[x : x + count, channel] = buffer[position]
                position += 1
            else:
                if count == 0:
                    raise ValueError("an empty run")
                out[x : x + count, channel] = buffer[position : position + count]
                position += count
            x += count
        if x != width:
            raise ValueError("a scanline's runs overflow the image width")
    return position


def _to_float(rgbe: np.ndarray) -> np.ndarray:
    exponent = rgbe[..., 3].astype(np.int32)
    scale = np.where(exponent > 0, np.ldexp(1.0, exponent - 136), 0.0)
    return ((rgbe[..., :3].astype(np.float64) + 0.5) * scale[..., None]).astype(np.float32)


def to_rgbe(rgb) -> np.ndarray:
    """Linear RGB (..., 3) >= 0 as RGBE bytes (..., 4) (Ward's ``setcolr``)."""
    rgb = np.maximum(np.asarray(rgb, np.float64), 0.0)
    peak = rgb.max(axis=-1)
    mantissa, exponent = np.frexp(peak)
    with np.errstate(divide="ignore", invalid="ignore"):
        scale = np.where(peak > 1e-32, mantissa * 256.0 / peak, 0.0)
    out = np.zeros(rgb.shape[:-1] + (4,), np.uint8)
    out[..., :3] = np.clip(np.floor(rgb * scale[..., None]), 0, 255)
    out[..., 3] = np.where(peak > 1e-32, np.clip(exponent + 128, 0, 255), 0)
    return out


def write_hdr(path, rgb) -> None:
    """Write (H, W, 3) linear RGB as a run-length encoded Radiance ``.hdr`` file."""
    rgbe = to_rgbe(rgb)
    height, width = rgbe.shape[:2]
    chunks = [b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n", f"-Y {height} +X {width}\n".encode()]
    for row in rgbe:
        if not 8 <= width < 32768:
            chunks.append(row.tobytes())
            continue
        chunks.append(bytes([2, 2, width >> 8, width & 0xFF]))
        for channel in range(4):
            chunks.append(_encode_runs(row[:, channel]))
    Path(path).write_bytes(b"".join(chunks))


def _encode_runs(values: np.ndarray) -> bytes:
    out = bytearray()
    literal = bytearray()
    x, n = 0, len(values)
    while x < n:
        run = 1
        while x + run < n and run < 127 and values[x + run] == values[x]:
            run += 1
        if run >= 4:
            _flush(out, literal)
            out += bytes([128 + run, int(values[x])])
            x += run
        else:
            literal.append(int(values[x]))
            x += 1
            if len(literal) == 128:
                _flush(out, literal)
    _flush(out, literal)
    return bytes(out)


def _flush(out: bytearray, literal: bytearray) -> None:
    if literal:
        out += bytes([len(literal)]) + literal
        literal.clear()
