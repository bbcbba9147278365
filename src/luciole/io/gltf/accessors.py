"""glTF accessors read into NumPy arrays: strides, normalized integers, sparse substitution.

An accessor is a typed view of a buffer view (``componentType``, ``type``, ``count``,
``byteOffset``, the view's ``byteStride``); a sparse accessor replaces some of its elements
(or of zeros, without a buffer view) by the values its ``sparse`` block lists. Every byte
range is checked against the view and the buffer, so a malformed file gives a message naming
the accessor instead of garbage or a NumPy error.
"""

from __future__ import annotations

import numpy as np

from luciole.io.gltf.document import Document

#: componentType -> NumPy dtype (little-endian, as glTF stores everything)
COMPONENT_TYPES = {
    5120: np.dtype("<i1"),
    5121: np.dtype("<u1"),
    5122: np.dtype("<i2"),
    5123: np.dtype("<u2"),
    5125: np.dtype("<u4"),
    5126: np.dtype("<f4"),
}
#: accessor type -> number of components
TYPE_SIZES = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
_INDEX_TYPES = (5121, 5123, 5125)


def read_accessor(doc: Document, index, where: str, *, types=None) -> np.ndarray:
    """The elements of ``accessors[index]`` as a ``(count, components)`` array.

    Float and normalized integer components come back as float64 (normalized per the
    specification: ``max(c / 127, -1)`` for signed bytes, ``c / 255`` for unsigned ones, and
    likewise for shorts); other integers as int64.

    Parameters
    ----------
    where : str
        The JSON path that refers to the accessor, for messages (``meshes[0].primitives[1]
        .attributes.POSITION``).
    types : tuple of str, optional
        The accessor types the caller accepts (``("VEC3",)``); another one is an error.

    Raises
    ------
    ValidationError
        Naming the file, ``where`` and the accessor: an unknown component type or type, a
        type the caller does not accept, byte ranges past the buffer view or the buffer, a
        sparse index out of range.
    ResourceError
        When the buffer's file is missing or unreadable.
    """
    accessor = doc.item("accessors", index, where)
    here = f"accessors[{index}] (from {where})"
    dtype = COMPONENT_TYPES.get(accessor.componentType)
    if dtype is None:
        raise doc.error(here, f"unknown componentType {accessor.componentType!r}")
    size = TYPE_SIZES.get(accessor.type)
    if size is None:
        raise doc.error(here, f"unknown type {accessor.type!r}")
    if types is not None and accessor.type not in types:
        raise doc.error(here, f"type {accessor.type} where {' or '.join(types)} is expected")
    count = accessor.count
    if isinstance(count, bool) or not isinstance(count, int) or count < 0:
        raise doc.error(here, f"count must be a non-negative integer, got {count!r}")
    offset = _non_negative(doc, accessor.byteOffset or 0, f"{here}.byteOffset")
    if accessor.bufferView is None:
        data = np.zeros((count, size), dtype)
    else:
        data = _strided(doc, accessor.bufferView, offset, count, size, dtype, here)
    if accessor.sparse is not None:
        data = _apply_sparse(doc, accessor.sparse, data, size, dtype, here)
    return _converted(data, dtype, bool(accessor.normalized))


def _non_negative(doc: Document, value, where: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise doc.error(where, f"expected a non-negative integer, got {value!r}")
    return value


def _view_bytes(doc: Document, view_index, where: str):
    """The bytes of ``bufferViews[view_index]`` and its byteStride (None if unset)."""
    view = doc.item("bufferViews", view_index, f"{where}.bufferView")
    here = f"bufferViews[{view_index}]"
    buffer = doc.buffer(view.buffer, f"{here}.buffer")
    start = _non_negative(doc, view.byteOffset or 0, f"{here}.byteOffset")
    length = _non_negative(doc, view.byteLength, f"{here}.byteLength")
    if start + length > len(buffer):
        raise doc.error(
            here,
            f"bytes {start}..{start + length} lie past the end of buffers[{view.buffer}] "
            f"({len(buffer)} bytes)",
        )
    stride = view.byteStride
    if stride is not None and (not isinstance(stride, int) or not 4 <= stride <= 252):
        raise doc.error(f"{here}.byteStride", f"expected 4 to 252, got {stride!r}")
    return buffer[start : start + length], stride


def _strided(doc, view_index, offset, count, size, dtype, where) -> np.ndarray:
    data, stride = _view_bytes(doc, view_index, where)
    element = size * dtype.itemsize
    stride = stride or element
    if stride < element:
        raise doc.error(where, f"byteStride {stride} is smaller than one element ({element} B)")
    needed = offset + stride * (count - 1) + element if count else 0
    if needed > len(data):
        raise doc.error(
            where,
            f"{count} elements of {element} bytes (stride {stride}) from byte {offset} need "
            f"{needed} bytes; bufferViews[{view_index}] has {len(data)}",
        )
    if count == 0:
        return np.zeros((0, size), dtype)
    view = np.ndarray(
        (count, size), dtype, buffer=data, offset=offset, strides=(stride, dtype.itemsize)
    )
    return view.copy()


def _apply_sparse(doc, sparse, data, size, dtype, where) -> np.ndarray:
    here = f"{where}.sparse"
    count = _non_negative(doc, sparse.count, f"{here}.count")
    indices_spec, values_spec = sparse.indices, sparse.values
    if indices_spec is None or values_spec is None:
        raise doc.error(here, "needs both 'indices' and 'values'")
    index_type = indices_spec.componentType
    if index_type not in _INDEX_TYPES:
        raise doc.error(
            f"{here}.indices.componentType",
            f"expected 5121, 5123 or 5125 (unsigned), got {index_type!r}",
        )
    indices = _strided(
        doc,
        indices_spec.bufferView,
        _non_negative(doc, indices_spec.byteOffset or 0, f"{here}.indices"),
        count,
        1,
        COMPONENT_TYPES[index_type],
        f"{here}.indices",
    )[:, 0]
    values = _strided(
        doc,
        values_spec.bufferView,
        _non_negative(doc, values_spec.byteOffset or 0, f"{here}.values"),
        count,
        size,
        dtype,
        f"{here}.values",
    )
    if count and int(indices.max()) >= len(data):
        bad = int(indices.max())
        raise doc.error(f"{here}.indices", f"index {bad} is past the {len(data)} elements")
    data = data.copy()
    data[indices.astype(np.int64)] = values
    return data


def _converted(data: np.ndarray, dtype: np.dtype, normalized: bool) -> np.ndarray:
    if dtype.kind == "f":
        return data.astype(np.float64)
    if not normalized:
        return data.astype(np.int64)
    largest = float(np.iinfo(dtype).max)
    values = data.astype(np.float64) / largest
    return np.maximum(values, -1.0) if dtype.kind == "i" else values
