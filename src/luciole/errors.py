"""Every error luciole raises on purpose, with a message a user can act on."""

from __future__ import annotations


class LucioleError(Exception):
    """Base class of all luciole errors."""


class ValidationError(LucioleError, ValueError):
    """A value given through the Python API is out of range, of the wrong shape, or NaN."""


class SceneFileError(LucioleError):
    """A scene file is unreadable or invalid; the message names the file and the key."""


class ResourceError(LucioleError):
    """A mesh, texture or other file is missing or cannot be read; the message names the path."""


class ShaderError(LucioleError):
    """A shader failed to compile or link; the message names the .glsl file and line."""


class ContextError(LucioleError):
    """No OpenGL 3.3 context could be created."""


class RendererReleasedError(LucioleError, RuntimeError):
    """A :class:`~luciole.Renderer` was used after ``release()`` (or after its ``with`` block)."""


class AnimationError(LucioleError, ValueError):
    """A keyframe track is invalid; the message names the track and the key."""


class ExportError(LucioleError):
    """Writing an image, video or frame sequence failed (disk full, encoder failure...).

    The message names the file; frames written before the failure are kept.
    """


class LucioleWarning(UserWarning):
    """Base class of luciole's warnings: a setting that works but loses part of the picture."""


class PrecisionWarning(LucioleWarning):
    """A value the GPU can hold, but with too little precision to draw what it describes
    (a perspective camera whose far / near ratio exceeds the depth buffer's resolution)."""


class ExportWarning(LucioleWarning):
    """An export replaced something it was not asked to: the partial file an earlier,
    unfinished export to the same name had left (``NAME.partial.mp4``)."""


class FarmError(LucioleError):
    """A render-farm run failed: a frame failed on a worker (the message names the frame,
    the worker and the worker's message), the cluster could not be reached, or Dask (the
    ``luciole[farm]`` extra) is not installed."""
