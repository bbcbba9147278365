"""glTF materials as :class:`~luciole.StandardMaterial`: the metallic-roughness model as the
file states it (``lc.load_gltf``'s default; ``materials="phong"`` keeps the approximation of
:mod:`luciole.io.gltf.materials`).

Every texture of the core specification becomes its map, with its sampler, ``texCoord`` and
``KHR_texture_transform``: ``baseColorTexture`` (sRGB) times ``baseColorFactor``,
``metallicRoughnessTexture`` (linear: green scales roughness, blue metalness) times the
factors, ``normalTexture`` and its ``scale``, ``occlusionTexture`` and its ``strength``,
``emissiveTexture`` (sRGB) times ``emissiveFactor`` and ``KHR_materials_emissive_strength``.
``KHR_materials_unlit`` materials stay the unlit Phong mapping (no light reaches them).
"""

from __future__ import annotations

import numpy as np

from luciole.materials_standard import StandardMaterial


def build_standard(reader, index, where):
    """The mapped ``materials[index]`` (``None``: the specification's default material,
    white, metallic 1, roughness 1)."""
    from luciole.io.gltf.materials import MappedMaterial, _factor, _number

    doc = reader.doc
    if index is None:
        default = StandardMaterial((1, 1, 1), 1.0, 1.0, side="front", name="glTF default")
        return MappedMaterial(default)
    spec = doc.item("materials", index, f"{where}.material")
    if "KHR_materials_unlit" in (spec.extensions or {}):
        return reader.build_phong(index, where)
    here = f"materials[{index}]"
    pbr = spec.pbrMetallicRoughness
    base = _factor(doc, pbr.baseColorFactor if pbr else None, 4, (1, 1, 1, 1), here)
    metallic = _number(doc, pbr.metallicFactor if pbr else None, 1.0, f"{here}.metallic")
    roughness = _number(doc, pbr.roughnessFactor if pbr else None, 1.0, f"{here}.roughness")
    material = StandardMaterial(
        np.clip(base[:3], 0.0, None),
        float(np.clip(metallic, 0.0, 1.0)),
        float(np.clip(roughness, 0.0, 1.0)),
        side="both" if spec.doubleSided else "front",
        name=spec.name or f"material{index}",
    )
    texture = None
    if pbr is not None and pbr.baseColorTexture is not None:
        where_map = f"{here}.pbrMetallicRoughness.baseColorTexture"
        texture = material.base_color_map = reader.texture(pbr.baseColorTexture, "srgb", where_map)
    if pbr is not None and pbr.metallicRoughnessTexture is not None:
        where_map = f"{here}.pbrMetallicRoughness.metallicRoughnessTexture"
        material.metallic_roughness_map = reader.texture(
            pbr.metallicRoughnessTexture, "linear", where_map
        )
    occlusion = spec.occlusionTexture
    if occlusion is not None and occlusion.index is not None:
        material.occlusion_map = reader.texture(occlusion, "linear", f"{here}.occlusionTexture")
        strength = _number(doc, occlusion.strength, 1.0, f"{here}.occlusionTexture.strength")
        material.occlusion_strength = float(np.clip(strength, 0.0, 1.0))
    reader._emission(material, spec, here)
    reader._normal_map(material, spec, here)
    visible = reader._alpha(material, spec, base[3], texture, here)
    return MappedMaterial(material, visible)
