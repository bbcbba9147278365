"""Drawing one scene of analytic shapes twice: on the GL path and with the NumPy ray caster.

The bands left out of pixel comparisons are measured on the reference itself: pixels within
a few pixels of a change of shape index (silhouettes, where a tessellated sphere and the
exact one differ) or of a change of the exact shadow mask of a shadow-casting light
(shadow edges and the terminator, where a filtered shadow map is partly lit by design).
"""

from __future__ import annotations

import copy

import numpy as np

import luciole as lc
from luciole.reference.raycast import pixel_hits
from luciole.reference.raycast_shading import raycast_image, shadowed


def edge_band(labels, width: int) -> np.ndarray:
    """True within ``width`` pixels (8-neighbourhood steps) of a change of ``labels``."""
    band = np.zeros(labels.shape, bool)
    padded = np.pad(labels, width, mode="edge")
    rows, cols = labels.shape
    for dr in range(2 * width + 1):
        for dc in range(2 * width + 1):
            band |= padded[dr : dr + rows, dc : dc + cols] != labels
    return band


def scene_of(shapes, lights, background=0.0) -> lc.Scene:
    """A luciole scene of the shapes' meshes (fine spheres) and ``lights``."""
    scene = lc.Scene(background=background)
    for shape in shapes:
        scene.add(shape.mesh())
    for light in lights:
        scene.add(light)
    return scene


def without_direct_light(lights) -> list:
    """Copies of ``lights`` with their diffuse and specular colours set to 0: what a full
    shadow leaves (the ambient terms)."""
    dark = []
    for light in lights:
        twin = copy.copy(light)
        twin.diffuse, twin.specular = 0.0, 0.0
        dark.append(twin)
    return dark


class Comparison:
    """The GPU image, the ray-cast one and the bands, for one scene, camera and size."""

    def __init__(
        self, make_renderer, shapes, lights, camera, width, height, band=3, area_samples=64,
        **kw,
    ):  # fmt: skip
        """``kw`` goes to the renderer (``samples``, ``colorspace``: the reference encodes
        like it); ``area_samples``: rays per pixel for PCSS lights' extended emitters."""
        self.shapes, self.lights, self.camera = shapes, lights, camera
        self.colorspace = kw.get("colorspace", "linear")
        self.area_samples = area_samples
        self.renderer = make_renderer(width, height, **kw)
        self.gpu = self.renderer.render(scene_of(shapes, lights), camera).astype(np.int16)
        self.reference = raycast_image(
            shapes, lights, camera, width, height, colorspace=self.colorspace,
            area_samples=area_samples,
        ).astype(np.int16)  # fmt: skip
        self.hits = pixel_hits(shapes, camera, width, height)
        self.silhouettes = edge_band(self.hits.index, band)
        self.shadow_masks = [
            shadowed(shapes, light, self.hits) for light in lights if light.cast_shadow
        ]
        edges = np.zeros(self.silhouettes.shape, bool)
        for mask in self.shadow_masks:
            edges |= edge_band(mask, band)
        self.shadow_edges = edges
        self.away = ~(self.silhouettes | self.shadow_edges)

    def difference(self) -> np.ndarray:
        """Largest channel difference per pixel (of 255)."""
        return np.abs(self.gpu - self.reference).max(axis=-1)

    def reference_without_shadows(self) -> np.ndarray:
        width, height = self.hits.index.shape[::-1]
        return raycast_image(
            self.shapes, self.lights, self.camera, width, height, shadows=False,
            colorspace=self.colorspace,
        ).astype(np.int16)  # fmt: skip

    def reference_in_full_shadow(self) -> np.ndarray:
        width, height = self.hits.index.shape[::-1]
        dark = without_direct_light(self.lights)
        return raycast_image(
            self.shapes, dark, self.camera, width, height, shadows=False,
            colorspace=self.colorspace,
        ).astype(np.int16)  # fmt: skip
