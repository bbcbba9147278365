"""The image-based light of an environment cube as data, for those who ship it elsewhere (the
web page): the prefiltered cube's levels, the SH irradiance coefficients and the split-sum
BRDF table, as the renderer that computed them stores them.

The GL executor computes them on the GPU and registers itself as the provider
(:func:`register_environment_light_provider`, from ``luciole.gl.environment_export``), so
the page takes the renderer's very numbers without importing it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from luciole.errors import ContextError


@dataclass(frozen=True)
class EnvironmentLightData:
    """``levels[k]``: (6, edge_k, edge_k, 4) float16, the faces of level ``k`` in GL slot
    order (+X, -X, +Y, -Y, +Z, -Z, row 0 first, as uploaded); ``sh``: (9, 3) float32;
    ``lut``: (size, size, 2) float32 (rows roughness, columns N.V)."""

    levels: tuple
    sh: np.ndarray
    lut: np.ndarray

    @property
    def max_lod(self) -> float:
        return float(len(self.levels) - 1)


Provider = Callable[[object, str], EnvironmentLightData]
_providers: list[Provider] = []


def register_environment_light_provider(provider: Provider) -> None:
    """``provider(cube, colorspace) -> EnvironmentLightData``; the last registered wins."""
    _providers.append(provider)


def environment_light_data(cube, colorspace: str = "linear") -> EnvironmentLightData:
    """The image-based light of ``cube`` in a frame of output ``colorspace``.

    Raises
    ------
    ContextError
        Where no provider is registered (``luciole.gl`` not imported) or it has no context.
    """
    if not _providers:
        raise ContextError(
            "image-based light: no renderer computes prefiltered environments here "
            "(import luciole.gl)"
        )
    return _providers[-1](cube, colorspace)
