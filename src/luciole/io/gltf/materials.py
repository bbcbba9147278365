"""glTF materials as Phong materials, and glTF textures as luciole textures.

The metallic-roughness model has no exact Phong equivalent; :func:`phong_from_pbr` is the
documented approximation (``docs/gltf.md``), chosen so that a single light gives the same
diffuse brightness as three.js's glTF viewer and a highlight of about the same width and
peak.
"""

from __future__ import annotations

import io
import math
from dataclasses import dataclass

import numpy as np

from luciole.errors import ResourceError, ValidationError
from luciole.io.gltf.document import Document
from luciole.materials import PhongMaterial
from luciole.textures import Texture

#: F0, the reflectance at normal incidence of dielectrics in the metallic-roughness model
DIELECTRIC_F0 = 0.04
#: Blinn-Phong exponents above this (perceptual roughness below about 0.15) are clamped
MAX_BLINN_EXPONENT = 4096.0

#: A BLEND material whose base alpha is 1 but whose texture has transparent texels gets
#: this opacity: luciole blends only materials whose opacity is below 1.
BLEND_TEXTURE_OPACITY = 0.999

_WRAPS = {10497: "repeat", 33648: "mirrored_repeat", 33071: "clamp_to_edge"}
_NEAREST, _LINEAR = 9728, 9729
_MIPMAP_FILTERS = (9984, 9985, 9986, 9987)


@dataclass(frozen=True)
class PhongValues:
    """The Phong coefficients :func:`phong_from_pbr` gives for a metallic-roughness surface."""

    ambient: tuple[float, float, float]
    diffuse: tuple[float, float, float]
    specular: tuple[float, float, float]
    shininess: float


def phong_from_pbr(base_color, metallic: float, roughness: float) -> PhongValues:
    """The Phong approximation of a glTF metallic-roughness material.

    With ``b`` the base colour (RGB, linear), ``m`` the metalness and ``r`` the perceptual
    roughness, both clamped to [0, 1]::

        Kd = Ka = b * (1 - m)                      metals have no diffuse term
        F0      = 0.04 * (1 - m) + b * m           reflectance at normal incidence
        a       = r^2                              the microfacet roughness
        n       = min(2 / a^2 - 2, 4096)           the Blinn-Phong exponent of that lobe
        s       = max(n / 4, 1)                    Phong's reflection lobe is twice as wide
        Ks      = F0 * (n + 8) / 8                 the normalization of a Blinn-Phong lobe

    ``n = 2 / a^2 - 2`` is Walter et al.'s (2007) Beckmann-to-Blinn-Phong equivalence; the
    angle between the reflected ray and the viewer is about twice the half-vector's, so the
    Phong exponent is a quarter of it; ``(n + 8) / 8`` makes the highlight's peak what an
    energy-normalized lobe gives (Ks above 1 for glossy surfaces: a small, saturated
    highlight). Lights are mapped with a factor ``1 / pi`` (see
    :mod:`luciole.io.gltf.lights`), so ``Kd`` gives three.js's Lambert term ``b / pi``.
    """
    base = np.clip(np.asarray(base_color, np.float64)[:3], 0.0, None)
    m = float(np.clip(metallic, 0.0, 1.0))
    r = float(np.clip(roughness, 0.0, 1.0))
    diffuse = base * (1.0 - m)
    f0 = DIELECTRIC_F0 * (1.0 - m) + base * m
    a = r * r
    blinn = MAX_BLINN_EXPONENT if a == 0 else min(2.0 / (a * a) - 2.0, MAX_BLINN_EXPONENT)
    shininess = max(blinn / 4.0, 1.0)
    specular = f0 * (blinn + 8.0) / 8.0
    as_tuple = lambda v: tuple(float(x) for x in v)  # noqa: E731
    return PhongValues(as_tuple(diffuse), as_tuple(diffuse), as_tuple(specular), shininess)


@dataclass
class MappedMaterial:
    """A glTF material as luciole sees it: the material, and whether meshes using it are
    drawn at all (``alphaMode: MASK`` with a base alpha below the cut-off hides them)."""

    material: object  # a StandardMaterial, or a PhongMaterial with materials="phong"
    visible: bool = True


#: what ``load_gltf(materials=...)`` accepts
MATERIAL_KINDS = ("standard", "phong")


class MaterialReader:
    """Builds each material and texture of a document once (meshes share them).

    ``kind``: ``"standard"`` (StandardMaterial, the model as the file states it, see
    :mod:`luciole.io.gltf.standard_materials`) or ``"phong"`` (:func:`phong_from_pbr`).
    """

    def __init__(self, doc: Document, kind: str = "standard"):
        if kind not in MATERIAL_KINDS:
            raise ValidationError(
                f"load_gltf: materials must be 'standard' or 'phong', got {kind!r}"
            )
        self.kind = kind
        self.doc = doc
        self._materials: dict = {}
        self._textures: dict = {}
        self._images: dict = {}

    def material(self, index: int | None, where: str) -> MappedMaterial:
        """The mapped ``materials[index]``, or the specification's default material (white,
        metallic 1, roughness 1) for ``None``."""
        if index not in self._materials:
            self._materials[index] = self._build(index, where)
        return self._materials[index]

    def _build(self, index, where) -> MappedMaterial:
        if self.kind == "standard":
            from luciole.io.gltf.standard_materials import build_standard

            return build_standard(self, index, where)
        return self.build_phong(index, where)

    def build_phong(self, index, where) -> MappedMaterial:
        """``materials[index]`` mapped to a PhongMaterial (:func:`phong_from_pbr`)."""
        doc = self.doc
        if index is None:
            return MappedMaterial(
                PhongMaterial(
                    **vars(phong_from_pbr((1, 1, 1), 1.0, 1.0)), side="front", name="glTF default"
                )
            )
        spec = doc.item("materials", index, f"{where}.material")
        here = f"materials[{index}]"
        pbr = spec.pbrMetallicRoughness
        base = _factor(doc, pbr.baseColorFactor if pbr else None, 4, (1, 1, 1, 1), here)
        metallic = _number(doc, pbr.metallicFactor if pbr else None, 1.0, f"{here}.metallic")
        roughness = _number(doc, pbr.roughnessFactor if pbr else None, 1.0, f"{here}.roughness")
        values = phong_from_pbr(base[:3], metallic, roughness)
        texture = None
        if pbr is not None and pbr.baseColorTexture is not None:
            texture = self.texture(
                pbr.baseColorTexture, "srgb", f"{here}.pbrMetallicRoughness.baseColorTexture"
            )
        if pbr is not None and pbr.metallicRoughnessTexture is not None:
            doc.warn(here, "metallicRoughnessTexture is ignored (its factors are used)")
        if spec.occlusionTexture is not None:
            doc.warn(here, "occlusionTexture is ignored")
        side = "both" if spec.doubleSided else "front"
        extensions = spec.extensions or {}
        if "KHR_materials_unlit" in extensions:  # no shading: the base colour as emission
            values = PhongValues((0.0,) * 3, (0.0,) * 3, (0.0,) * 3, 1.0)
        material = PhongMaterial(
            **vars(values), texture=texture, side=side, name=spec.name or f"material{index}"
        )
        if "KHR_materials_unlit" in extensions:
            material.emissive, material.emissive_map = base[:3], texture
        else:
            self._emission(material, spec, here)
        self._normal_map(material, spec, here)
        visible = self._alpha(material, spec, base[3], texture, here)
        return MappedMaterial(material, visible)

    def _emission(self, material, spec, here) -> None:
        emissive = _factor(self.doc, spec.emissiveFactor, 3, (0, 0, 0), f"{here}.emissiveFactor")
        ext = (spec.extensions or {}).get("KHR_materials_emissive_strength") or {}
        strength = _number(self.doc, ext.get("emissiveStrength"), 1.0,
                           f"{here}.extensions.KHR_materials_emissive_strength")  # fmt: skip
        material.emissive = np.clip(np.asarray(emissive) * strength, 0.0, None)
        if spec.emissiveTexture is not None:
            material.emissive_map = self.texture(spec.emissiveTexture, "srgb",
                                                 f"{here}.emissiveTexture")  # fmt: skip

    def _normal_map(self, material, spec, here) -> None:
        info = spec.normalTexture
        if info is None or info.index is None:
            return
        where = f"{here}.normalTexture"
        material.normal_map = self.texture(info, "linear", where)
        scale = _number(self.doc, info.scale, 1.0, f"{where}.scale")
        if scale < 0:
            self.doc.warn(where, f"a negative scale ({scale:g}) is used as {-scale:g}")
        material.normal_scale = abs(scale)

    def _alpha(self, material, spec, alpha, texture, here) -> bool:
        mode = spec.alphaMode or "OPAQUE"
        if mode == "OPAQUE":
            return True
        if mode == "MASK":
            cutoff = _number(self.doc, spec.alphaCutoff, 0.5, f"{here}.alphaCutoff")
            # glTF draws a fragment where base alpha * texture alpha >= cutoff; luciole's
            # alpha_cutoff discards where texture alpha < its value
            if texture is None:
                return alpha >= cutoff
            if alpha <= 0.0 or cutoff > alpha:  # not even an opaque texel reaches the cutoff
                return cutoff <= 0.0
            material.alpha_cutoff = max(cutoff / alpha, 0.0)
            return True
        if mode == "BLEND":
            # luciole blends a material whose opacity is below 1 (times the texture's alpha)
            transparent_texels = texture is not None and texture.has_transparency
            material.opacity = min(alpha, BLEND_TEXTURE_OPACITY) if transparent_texels else alpha
            return True
        raise self.doc.error(f"{here}.alphaMode", f"expected OPAQUE, MASK or BLEND, got {mode!r}")

    # -- textures ----------------------------------------------------------------------------
    def texture(self, info, colorspace: str, where: str) -> Texture:
        """The luciole texture of a ``textureInfo`` (its sampler, colour space and
        ``KHR_texture_transform``), shared by every material that uses it the same way."""
        doc = self.doc
        transform = _texture_transform(doc, info, where)
        uv_set = _uv_set(doc, info, where)
        key = (info.index, colorspace, transform, uv_set)
        if key in self._textures:
            return self._textures[key]
        spec = doc.item("textures", info.index, f"{where}.index")
        here = f"textures[{info.index}]"
        if spec.source is None:
            raise doc.error(here, "has no source image (or only one in an unsupported extension)")
        image = self._image(spec.source, f"{here}.source")
        wrap, filter_ = self._sampler(spec.sampler, here)
        scale, offset, rotation = transform
        # glTF's uv origin is the image's top-left corner and its v runs down, luciole's v
        # up from the bottom-left: st_g = o + R_g(r) (s * (u, 1 - v)), t = 1 - t_g, gives
        # luciole's st = R(r) (s * uv) + (o_x + sin(r) s_y, 1 - o_y - cos(r) s_y)
        c, s = math.cos(rotation), math.sin(rotation)
        texture = Texture(
            image,
            wrap,
            filter_,
            colorspace,
            uv_scale=scale,
            uv_offset=(offset[0] + s * scale[1], 1.0 - offset[1] - c * scale[1]),
            uv_rotation=rotation,
            uv_set=uv_set,
            name=spec.name or doc.gltf.images[spec.source].name or here,
        )
        self._textures[key] = texture
        return texture

    def _image(self, index, where) -> np.ndarray:
        if index in self._images:
            return self._images[index]
        doc = self.doc
        spec = doc.item("images", index, where)
        here = f"images[{index}]"
        if spec.bufferView is not None:
            view = doc.item("bufferViews", spec.bufferView, f"{here}.bufferView")
            buffer = doc.buffer(view.buffer, f"bufferViews[{spec.bufferView}].buffer")
            start = view.byteOffset or 0
            data = bytes(buffer[start : start + view.byteLength])
        elif spec.uri is not None:
            data = doc.uri_bytes(spec.uri, here, "image")
        else:
            raise doc.error(here, "needs a uri or a bufferView")
        from PIL import Image

        from luciole.io.textures import image_to_rgba

        try:
            with Image.open(io.BytesIO(data)) as opened:
                opened.load()
                pixels = image_to_rgba(opened, f"{doc.name}: {here}")
        except ResourceError:
            raise
        except (OSError, ValueError, ValidationError) as exc:
            raise ResourceError(f"{doc.name}: {here}: cannot decode the image ({exc})") from None
        self._images[index] = pixels
        return pixels

    def _sampler(self, index, where) -> tuple[tuple[str, str], str]:
        if index is None:
            return ("repeat", "repeat"), "mipmap"
        doc = self.doc
        spec = doc.item("samplers", index, f"{where}.sampler")
        here = f"samplers[{index}]"
        wraps = []
        for axis in ("wrapS", "wrapT"):
            value = getattr(spec, axis)
            value = 10497 if value is None else value
            if value not in _WRAPS:
                raise doc.error(f"{here}.{axis}", f"unknown wrap mode {value!r}")
            wraps.append(_WRAPS[value])
        if spec.magFilter == _NEAREST and spec.minFilter not in _MIPMAP_FILTERS:
            filter_ = "nearest"
        elif spec.minFilter in (_NEAREST, _LINEAR):
            filter_ = "linear"
        else:
            filter_ = "mipmap"
        return (wraps[0], wraps[1]), filter_


def _texture_transform(doc, info, where) -> tuple[tuple, tuple, float]:
    """``KHR_texture_transform``'s scale, offset and rotation (radians), or the identity."""
    ext = (getattr(info, "extensions", None) or {}).get("KHR_texture_transform")
    if not ext:
        return (1.0, 1.0), (0.0, 0.0), 0.0
    here = f"{where}.extensions.KHR_texture_transform"
    scale = _factor(doc, ext.get("scale"), 2, (1.0, 1.0), f"{here}.scale")
    offset = _factor(doc, ext.get("offset"), 2, (0.0, 0.0), f"{here}.offset")
    rotation = _number(doc, ext.get("rotation"), 0.0, f"{here}.rotation")
    return tuple(scale), tuple(offset), rotation


def _uv_set(doc, info, where) -> int:
    """The texture's ``texCoord`` (``KHR_texture_transform``'s overrides it): 0 or 1."""
    ext = (getattr(info, "extensions", None) or {}).get("KHR_texture_transform") or {}
    value = ext.get("texCoord", getattr(info, "texCoord", None))
    value = 0 if value is None else value
    if value not in (0, 1) or isinstance(value, bool):
        doc.warn(where, f"texCoord {value!r} is not supported (0 and 1 are); TEXCOORD_0 is used")
        return 0
    return int(value)


def _number(doc, value, default: float, where: str) -> float:
    if value is None:
        return default
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise doc.error(where, f"expected a number, got {value!r}")
    return float(value)


def _factor(doc, value, size: int, default, where: str) -> list[float]:
    if value is None:
        return [float(v) for v in default]
    if not isinstance(value, (list, tuple)) or len(value) != size:
        raise doc.error(where, f"expected {size} numbers, got {value!r}")
    return [_number(doc, v, 0.0, where) for v in value]
