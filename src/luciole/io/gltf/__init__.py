"""glTF 2.0 and GLB files as luciole scenes: node hierarchy, meshes and materials, cameras,
``KHR_lights_punctual`` lights and node animations (see ``docs/gltf.md`` for every mapping).

>>> import luciole as lc
>>> model = lc.load_gltf("model.glb")          # doctest: +SKIP
>>> image = lc.render(model.scene, model.camera, 640, 480, colorspace="srgb")  # doctest: +SKIP

The JSON, accessors (strides, normalized integers, sparse ones), buffers (GLB chunk, data
URIs, ``.bin`` files) and images are read here (see :mod:`luciole.io.gltf.document` for why
not through pygltflib, which writes the tests' files), each problem reported naming the file
and the JSON path.
"""

from luciole.io.gltf.animations import Animation
from luciole.io.gltf.document import SUPPORTED_EXTENSIONS, GltfWarning
from luciole.io.gltf.lights import build_light
from luciole.io.gltf.loader import GltfScene, load_gltf
from luciole.io.gltf.materials import PhongValues, phong_from_pbr

__all__ = [
    "SUPPORTED_EXTENSIONS",
    "Animation",
    "GltfScene",
    "GltfWarning",
    "PhongValues",
    "build_light",
    "load_gltf",
    "phong_from_pbr",
]
