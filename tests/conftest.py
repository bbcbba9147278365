"""Shared fixtures: one headless OpenGL context for the whole run (EGL, llvmpipe here)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

ARTIFACTS = Path(__file__).resolve().parent / "_artifacts"


@pytest.fixture(scope="session")
def gl_context():
    """A headless OpenGL 3.3 core context shared by every GPU test."""
    from luciole.gl.context import create_context

    ctx = create_context()
    yield ctx
    ctx.release()


@pytest.fixture
def make_renderer(gl_context):
    """Factory for renderers on the shared context; each is released after the test."""
    from luciole.gl.renderer import Renderer

    made = []

    def factory(width=96, height=72, **kwargs):
        renderer = Renderer(width, height, ctx=gl_context, **kwargs)
        made.append(renderer)
        return renderer

    yield factory
    for renderer in made:
        renderer.release()


def save_diff(name: str, actual: np.ndarray, expected: np.ndarray) -> Path:
    """Write actual | expected | amplified difference side by side, for failing image tests."""
    from PIL import Image

    ARTIFACTS.mkdir(exist_ok=True)
    diff = np.abs(actual.astype(np.int16) - expected.astype(np.int16))
    diff = np.clip(diff * 16, 0, 255).astype(np.uint8)
    path = ARTIFACTS / f"{name}.png"
    Image.fromarray(np.hstack([actual, expected, diff])).save(path)
    return path


def assert_images_close(name, actual, expected, *, tolerance=2, fraction=0.998, mean=0.25):
    """At least ``fraction`` of channel values within ``tolerance`` (of 255) and a small mean
    absolute difference; writes a diff image under tests/_artifacts on failure."""
    assert actual.shape == expected.shape, (actual.shape, expected.shape)
    diff = np.abs(actual.astype(np.int16) - expected.astype(np.int16))
    within = float(np.mean(diff <= tolerance))
    mean_diff = float(diff.mean())
    if within < fraction or mean_diff > mean:
        path = save_diff(name, actual, expected)
        raise AssertionError(
            f"{name}: {within:.4%} of values within {tolerance}/255 (need {fraction:.2%}), "
            f"mean |diff| {mean_diff:.3f} (max {diff.max()}); see {path}"
        )
