"""A glTF 2.0 file read into memory: its JSON, its buffers and images.

The JSON is read with :mod:`json` and seen through :class:`JsonObject` (attribute access, a
missing key reads ``None``, so the specification's defaults are applied where values are
used). pygltflib was the first choice and writes the tests' files; as a reader its
dataclass decoding took about 1.5 ms per node (3 s for a file of 2000 nodes, against 10 ms
here), and it decodes only ``application/octet-stream`` data URIs.

Everything that can go wrong with the file itself is reported here, naming the file and the
place in its JSON (``nodes[3].mesh``): a missing or unreadable ``.bin`` or image file, a
malformed data URI, a GLB with a broken header or chunks, an extension the file requires
that luciole does not implement, an index past the end of its array.
"""

from __future__ import annotations

import base64
import binascii
import json
import os
import struct
import urllib.parse
import warnings
from pathlib import Path

from luciole.errors import LucioleWarning, ResourceError, ValidationError

#: Extensions luciole reads; a file that *requires* any other one is refused.
SUPPORTED_EXTENSIONS = (
    "KHR_lights_punctual",
    "KHR_materials_emissive_strength",
    "KHR_materials_unlit",
    "KHR_mesh_quantization",
    "KHR_texture_transform",
)

_GLB_MAGIC = b"glTF"
_CHUNK_JSON, _CHUNK_BIN = 0x4E4F534A, 0x004E4942


class GltfWarning(LucioleWarning):
    """Part of a glTF file that luciole reads only partly or not at all (skins, morph
    targets, vertex colours...): the scene still loads, without that part."""


class JsonObject:
    """A JSON object of the file with attribute access: ``node.mesh``, ``node.children``;
    a missing key reads ``None``. Nested objects (and arrays of them) are wrapped too, once;
    ``extensions`` and ``extras`` stay plain dicts."""

    __slots__ = ("_data", "_wrapped")

    def __init__(self, data: dict):
        self._data = data
        self._wrapped: dict = {}

    def __getattr__(self, key: str):
        if key.startswith("__"):
            raise AttributeError(key)
        wrapped = self._wrapped
        if key not in wrapped:
            value = self._data.get(key)
            wrapped[key] = value if key in ("extensions", "extras") else _wrap(value)
        return wrapped[key]

    def keys(self):
        """The keys the object has in the file."""
        return self._data.keys()

    def __repr__(self) -> str:
        return f"JsonObject({self._data!r:.80})"


def _wrap(value):
    if isinstance(value, dict):
        return JsonObject(value)
    if isinstance(value, list) and any(isinstance(v, dict) for v in value):
        return [_wrap(v) for v in value]
    return value


class Document:
    """The parsed file: ``gltf`` (the JSON as :class:`JsonObject`), ``raw`` (as dicts) and
    the bytes of its buffers, loaded on first use.

    Parameters
    ----------
    path : path-like
        A ``.gltf`` (JSON, buffers in ``.bin`` files next to it or in data URIs) or ``.glb``
        (binary container, buffer 0 in its BIN chunk) file.
    """

    def __init__(self, path):
        try:
            self.path = Path(os.fspath(path))
        except TypeError:
            raise ResourceError(f"glTF path: expected a file path, got {path!r}") from None
        self.name = os.fspath(path)
        self.folder = self.path.resolve().parent
        data = _read_bytes(self.path, "glTF file")
        self._blob: bytes | None = None
        self._warned: set[str] = set()
        text = self._split_glb(data) if data[:4] == _GLB_MAGIC else data
        try:
            self.raw = json.loads(text)
        except (UnicodeDecodeError, json.JSONDecodeError) as exc:
            kind = "GLB JSON chunk" if data[:4] == _GLB_MAGIC else "glTF file (not JSON"
            suffix = "" if data[:4] == _GLB_MAGIC else ")"
            raise ResourceError(f"{self.name}: cannot read the {kind}{suffix}: {exc}") from None
        if not isinstance(self.raw, dict):
            raise ResourceError(
                f"{self.name}: a glTF file holds a JSON object, not {type(self.raw).__name__}"
            )
        self._check_asset()
        self.gltf = JsonObject(self.raw)
        self._buffers: dict[int, memoryview] = {}
        self.check_required_extensions()

    # -- messages ----------------------------------------------------------------------------
    def error(self, where: str, message: str) -> ValidationError:
        """A :class:`ValidationError` ``FILE: where: message``."""
        return ValidationError(f"{self.name}: {where}: {message}")

    def warn(self, where: str, message: str) -> None:
        """A :class:`GltfWarning`; each message once per file (naming its first place)."""
        if message in self._warned:
            return
        self._warned.add(message)
        warnings.warn(f"{self.name}: {where}: {message}", GltfWarning, stacklevel=4)

    def item(self, kind: str, index, where: str):
        """``gltf.<kind>[index]``, checking that ``index`` is an integer inside the array."""
        items = getattr(self.gltf, kind) or []
        if isinstance(index, bool) or not isinstance(index, int):
            raise self.error(where, f"expected an index into '{kind}', got {index!r}")
        if not 0 <= index < len(items):
            have = f"has {len(items)}" if items else "has none"
            raise self.error(where, f"index {index} is out of range: the file {have} ({kind})")
        item = items[index]
        if not isinstance(item, JsonObject):
            raise self.error(f"{kind}[{index}]", f"expected an object, got {item!r:.60}")
        return item

    # -- structure ---------------------------------------------------------------------------
    def _check_asset(self) -> None:
        asset = self.raw.get("asset")
        if not isinstance(asset, dict) or "version" not in asset:
            raise ResourceError(f"{self.name}: not a glTF 2.0 file (no asset.version)")
        version = str(asset.get("minVersion") or asset["version"])
        if not version.startswith("2."):
            raise ResourceError(
                f"{self.name}: asset.version is {version!r}; luciole reads glTF 2.0 files "
                "(convert glTF 1.0 files with a tool such as gltf-pipeline)"
            )

    def check_required_extensions(self) -> None:
        required = self.raw.get("extensionsRequired") or []
        unsupported = [e for e in required if e not in SUPPORTED_EXTENSIONS]
        if unsupported:
            names = ", ".join(map(repr, unsupported))
            raise self.error(
                "extensionsRequired",
                f"the file requires {names}, which luciole does not support (it reads "
                f"{', '.join(SUPPORTED_EXTENSIONS)}); export the file without it (Draco "
                "compression, for instance, is an export option)",
            )

    def _split_glb(self, data: bytes) -> bytes:
        """The JSON chunk of a GLB container; keeps its BIN chunk as buffer 0's bytes."""
        name = self.name
        if len(data) < 20:
            raise ResourceError(f"{name}: truncated GLB file ({len(data)} bytes)")
        _magic, version, length = struct.unpack_from("<4sII", data, 0)
        if version != 2:
            raise ResourceError(f"{name}: GLB container version {version}; expected 2")
        if length > len(data):
            raise ResourceError(
                f"{name}: truncated GLB file: its header says {length} bytes, the file has "
                f"{len(data)}"
            )
        offset, chunks = 12, []
        while offset + 8 <= length:
            size, kind = struct.unpack_from("<II", data, offset)
            if offset + 8 + size > length:
                raise ResourceError(f"{name}: GLB chunk {len(chunks)} runs past the end")
            chunks.append((kind, data[offset + 8 : offset + 8 + size]))
            offset += 8 + size
        if not chunks or chunks[0][0] != _CHUNK_JSON:
            raise ResourceError(f"{name}: a GLB file starts with its JSON chunk")
        if len(chunks) > 1 and chunks[1][0] == _CHUNK_BIN:
            self._blob = chunks[1][1]
        return chunks[0][1]

    # -- bytes -------------------------------------------------------------------------------
    def buffer(self, index: int, where: str) -> memoryview:
        """The bytes of ``buffers[index]`` (a GLB's BIN chunk, a data URI or a file)."""
        if index in self._buffers:
            return self._buffers[index]
        buffer = self.item("buffers", index, where)
        here = f"buffers[{index}]"
        uri = buffer.uri
        if uri is None:
            if index != 0 or self._blob is None:
                raise self.error(here, "has no uri, and only buffer 0 of a GLB file may do so")
            data = self._blob
        else:
            data = self.uri_bytes(uri, here, "buffer")
        length = buffer.byteLength
        if isinstance(length, int) and len(data) < length:
            raise self.error(here, f"byteLength is {length} but its data has {len(data)} bytes")
        self._buffers[index] = memoryview(data)
        return self._buffers[index]

    def uri_bytes(self, uri, where: str, what: str) -> bytes:
        """The bytes a ``uri`` refers to: a base64 data URI or a file relative to this one."""
        if not isinstance(uri, str):
            raise self.error(f"{where}.uri", f"expected a string, got {uri!r}")
        if uri.startswith("data:"):
            header, comma, payload = uri.partition(",")
            if not comma or not header.endswith(";base64"):
                raise self.error(f"{where}.uri", "a data URI must be base64 ('data:...;base64,')")
            try:
                return base64.b64decode(payload, validate=True)
            except (binascii.Error, ValueError):
                raise self.error(f"{where}.uri", "the data URI is not valid base64") from None
        if "://" in uri:
            raise self.error(f"{where}.uri", f"{uri!r}: luciole reads local files only")
        target = self.folder / urllib.parse.unquote(uri)
        return _read_bytes(target, f"{what} file ({where}.uri of {self.name})")


def _read_bytes(path: Path, what: str) -> bytes:
    if not path.exists():
        raise ResourceError(f"{path}: {what} not found")
    if not path.is_file():
        raise ResourceError(f"{path}: {what} is not a file")
    try:
        return path.read_bytes()
    except OSError as exc:
        raise ResourceError(f"{path}: cannot read the {what} ({exc.strerror or exc})") from None
