"""Small glTF / GLB files for the tests, written with pygltflib (an independent writer).

``GltfBuilder`` packs NumPy arrays into one binary buffer with accessors, and saves the
document as GLB, as .gltf with an external .bin, or as .gltf with a data URI.
"""

from __future__ import annotations

import base64
import io
from pathlib import Path

import numpy as np
import pygltflib as g
from PIL import Image

FLOAT, UBYTE, USHORT, UINT, SHORT, BYTE = 5126, 5121, 5123, 5125, 5122, 5120
_DTYPES = {FLOAT: "<f4", UBYTE: "<u1", USHORT: "<u2", UINT: "<u4", SHORT: "<i2", BYTE: "<i1"}
_TYPES = {1: "SCALAR", 2: "VEC2", 3: "VEC3", 4: "VEC4", 16: "MAT4"}


class GltfBuilder:
    def __init__(self):
        self.gltf = g.GLTF2(asset=g.Asset(version="2.0"), scenes=[g.Scene(nodes=[])], scene=0)
        self.blob = bytearray()

    # -- data --------------------------------------------------------------------------------
    def view(self, data: bytes, stride: int | None = None) -> int:
        while len(self.blob) % 4:
            self.blob.append(0)
        self.gltf.bufferViews.append(
            g.BufferView(
                buffer=0, byteOffset=len(self.blob), byteLength=len(data), byteStride=stride
            )
        )
        self.blob += data
        return len(self.gltf.bufferViews) - 1

    def accessor(self, array, component=FLOAT, normalized=False, sparse=None) -> int:
        array = np.asarray(array)
        columns = 1 if array.ndim == 1 else array.shape[1]
        data = np.ascontiguousarray(array, _DTYPES[component]).reshape(len(array), columns)
        accessor = g.Accessor(
            bufferView=self.view(data.tobytes()),
            componentType=component,
            normalized=normalized,
            count=len(array),
            type=_TYPES[columns],
        )
        if component == FLOAT and columns == 3:
            accessor.min, accessor.max = data.min(0).tolist(), data.max(0).tolist()
        self.gltf.accessors.append(accessor)
        return len(self.gltf.accessors) - 1

    def sparse_accessor(self, base, indices, values) -> int:
        """An accessor equal to ``base`` with rows ``indices`` replaced by ``values``."""
        index = self.accessor(base)
        values = np.asarray(values, "<f4")
        self.gltf.accessors[index].sparse = g.Sparse(
            count=len(indices),
            indices=g.AccessorSparseIndices(
                bufferView=self.view(np.asarray(indices, "<u2").tobytes()), componentType=USHORT
            ),
            values=g.AccessorSparseValues(bufferView=self.view(values.tobytes())),
        )
        return index

    # -- content -----------------------------------------------------------------------------
    def mesh(
        self,
        positions,
        indices=None,
        normals=None,
        uvs=None,
        tangents=None,
        material=None,
        name=None,
        colors=None,
        joints=None,
        weights=None,
        targets=None,
        weights_default=None,
    ) -> int:
        """A mesh of one primitive; ``joints`` are written as unsigned shorts, ``targets``
        is a list of ``{"POSITION": deltas, "NORMAL": deltas}`` (either may be left out)."""
        attributes = g.Attributes(POSITION=self.accessor(positions))
        if normals is not None:
            attributes.NORMAL = self.accessor(normals)
        if uvs is not None:
            attributes.TEXCOORD_0 = self.accessor(uvs)
        if tangents is not None:
            attributes.TANGENT = self.accessor(tangents)
        if colors is not None:
            attributes.COLOR_0 = self.accessor(colors)
        if joints is not None:
            attributes.JOINTS_0 = self.accessor(joints, USHORT)
        if weights is not None:
            attributes.WEIGHTS_0 = self.accessor(weights)
        primitive = g.Primitive(attributes=attributes, material=material)
        if indices is not None:
            primitive.indices = self.accessor(np.asarray(indices).reshape(-1), USHORT)
        if targets:
            primitive.targets = [
                {key: self.accessor(np.asarray(value, np.float32)) for key, value in t.items()}
                for t in targets
            ]
        self.gltf.meshes.append(g.Mesh(primitives=[primitive], name=name,
                                       weights=weights_default))  # fmt: skip
        return len(self.gltf.meshes) - 1

    def node(self, root=True, **fields) -> int:
        self.gltf.nodes.append(g.Node(**fields))
        index = len(self.gltf.nodes) - 1
        if root:
            self.gltf.scenes[0].nodes.append(index)
        return index

    def skin(self, joints, inverse_bind_matrices=None, name=None) -> int:
        """A skin of the ``joints`` node indices; matrices (J, 4, 4) row-major here, stored
        column by column as glTF asks."""
        skin = g.Skin(joints=list(joints), name=name)
        if inverse_bind_matrices is not None:
            columns = np.asarray(inverse_bind_matrices, np.float32).transpose(0, 2, 1)
            skin.inverseBindMatrices = self.accessor(columns.reshape(-1, 16))
        self.gltf.skins.append(skin)
        return len(self.gltf.skins) - 1

    def image(self, pixels) -> int:
        """A PNG image stored in the buffer."""
        out = io.BytesIO()
        Image.fromarray(np.asarray(pixels, np.uint8)).save(out, format="PNG")
        self.gltf.images.append(g.Image(bufferView=self.view(out.getvalue()), mimeType="image/png"))
        return len(self.gltf.images) - 1

    def texture(self, pixels, sampler=None) -> int:
        if sampler is not None:
            self.gltf.samplers.append(g.Sampler(**sampler))
            sampler = len(self.gltf.samplers) - 1
        self.gltf.textures.append(g.Texture(source=self.image(pixels), sampler=sampler))
        return len(self.gltf.textures) - 1

    def material(self, **fields) -> int:
        self.gltf.materials.append(g.Material(**fields))
        return len(self.gltf.materials) - 1

    def lights(self, *lights) -> None:
        self.gltf.extensions["KHR_lights_punctual"] = {"lights": list(lights)}
        self.gltf.extensionsUsed.append("KHR_lights_punctual")

    def animation(self, channels, name=None) -> int:
        """``channels``: (node, path, times, values, interpolation) tuples."""
        animation = g.Animation(name=name)
        for node, path, times, values, interpolation in channels:
            animation.samplers.append(
                g.AnimationSampler(
                    input=self.accessor(np.asarray(times, np.float32)),
                    output=self.accessor(np.asarray(values, np.float32)),
                    interpolation=interpolation,
                )
            )
            animation.channels.append(
                g.AnimationChannel(
                    sampler=len(animation.samplers) - 1,
                    target=g.AnimationChannelTarget(node=node, path=path),
                )
            )
        self.gltf.animations.append(animation)
        return len(self.gltf.animations) - 1

    # -- files -------------------------------------------------------------------------------
    def save_glb(self, path: Path) -> Path:
        self.gltf.buffers = [g.Buffer(byteLength=len(self.blob))]
        self.gltf.set_binary_blob(bytes(self.blob))
        self.gltf.save_binary(str(path))
        return path

    def save_gltf(self, path: Path, embed: bool = False) -> Path:
        """A .gltf with its buffer in ``NAME.bin`` beside it, or in a data URI."""
        blob = bytes(self.blob)
        if embed:
            uri = "data:application/octet-stream;base64," + base64.b64encode(blob).decode()
        else:
            uri = Path(path).with_suffix(".bin").name
            Path(path).with_suffix(".bin").write_bytes(blob)
        self.gltf.buffers = [g.Buffer(uri=uri, byteLength=len(blob))]
        Path(path).write_text(self.gltf.gltf_to_json())
        return path


def quad(size=1.0):
    """A unit square in the XY plane facing +Z: positions, normals, uvs (glTF's v down),
    tangents (+X, handedness +1), indices."""
    h = size / 2.0
    positions = np.array([[-h, -h, 0], [h, -h, 0], [h, h, 0], [-h, h, 0]], np.float32)
    normals = np.tile([0, 0, 1], (4, 1)).astype(np.float32)
    uvs = np.array([[0, 1], [1, 1], [1, 0], [0, 0]], np.float32)
    tangents = np.tile([1, 0, 0, 1], (4, 1)).astype(np.float32)
    return positions, normals, uvs, tangents, np.array([0, 1, 2, 0, 2, 3])


def cube(size=1.0):
    """An axis-aligned cube with flat faces (24 vertices): positions, normals, indices."""
    h = size / 2.0
    positions, normals, indices = [], [], []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            n = np.zeros(3)
            n[axis] = sign
            u = np.roll(np.array([0.0, 1.0, 0.0]), axis)
            v = np.cross(n, u)
            base = len(positions)
            for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                positions.append(h * (n + a * u + b * v))
                normals.append(n)
            indices += [base, base + 1, base + 2, base, base + 2, base + 3]
    return np.array(positions, np.float32), np.array(normals, np.float32), np.array(indices)
