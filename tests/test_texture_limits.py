"""Oversized texture images (decompression bombs included) are refused from their header."""

from __future__ import annotations

import struct
import zlib

import pytest

import luciole as lc
from luciole.errors import ResourceError, SceneFileError
from luciole.io.scene_file import loads_scene


def png_header_only(path, width: int, height: int) -> None:
    """A PNG announcing ``width`` x ``height`` grey pixels (its data never decodes)."""

    def chunk(kind: bytes, data: bytes) -> bytes:
        crc = zlib.crc32(data, zlib.crc32(kind))
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", crc)

    header = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    idat = zlib.compress(b"\x00" * 64)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", idat)
                     + chunk(b"IEND", b""))  # fmt: skip


@pytest.mark.parametrize(
    ("width", "height", "size"),
    [
        (20000, 20000, "400 M pixels"),  # Pillow's DecompressionBombError, caught
        (10000, 10000, "10000 x 10000 pixels"),  # Pillow would only warn
        (17000, 64, "17000 x 64 pixels"),  # too long a side for the GPU
    ],
)
def test_oversized_images_are_refused_before_decoding(tmp_path, width, height, size):
    path = tmp_path / "huge.png"
    png_header_only(path, width, height)
    with pytest.raises(ResourceError, match=rf"huge.png' is {size}: larger than luciole reads"):
        lc.Texture(path)


def test_scene_file_names_the_texture_key(tmp_path):
    png_header_only(tmp_path / "huge.png", 20000, 20000)
    text = """
        [[node]]
        type = "mesh"
        geometry = { primitive = "box" }
        material = { type = "phong", texture = "huge.png" }
    """.replace("\n        ", "\n")
    with pytest.raises(SceneFileError, match=r"s.toml: node\[0\].material.texture.*400 M pixels"):
        loads_scene(text, path=tmp_path / "s.toml")
