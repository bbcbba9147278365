"""glTF cameras, and the camera and lights used when a file brings none.

A glTF camera looks along its node's -Z with +Y up, as luciole's do. ``yfov`` (radians)
becomes ``fov`` (degrees); an orthographic camera's ``ymag`` (half the height) becomes
``height = 2 * ymag``. The camera's aspect is left to the image (as three.js does); the file's
``aspectRatio`` (or ``xmag / ymag``) only chooses the default image size.
"""

from __future__ import annotations

import math

import numpy as np

from luciole.errors import ValidationError
from luciole.io.gltf.document import Document
from luciole.scene import Camera, OrthographicCamera, PerspectiveCamera
from luciole.scene.lights import DirectionalLight

#: A perspective camera without ``zfar`` (an infinite projection in glTF) gets this
#: multiple of its ``znear``: within the depth buffer's precision.
FAR_PER_NEAR = 1e5
#: The default camera of a file without one, as three.js's glTF viewer frames a model.
DEFAULT_FOV = 60.0
#: The viewer's default lights: ambient 0.3 and a directional 0.8 pi from the camera's
#: right-front, in three.js's units; divided by pi for Phong (see luciole.io.gltf.lights).
HEADLIGHT_FROM = (0.5, 0.0, 0.866)
HEADLIGHT_DIFFUSE = 0.8
HEADLIGHT_AMBIENT = 0.3 / math.pi


def build_camera(doc: Document, index: int, where: str) -> tuple[Camera, float | None]:
    """A new luciole camera for ``cameras[index]``, and the aspect ratio the file gives."""
    spec = doc.item("cameras", index, where)
    here = f"cameras[{index}]"
    name = spec.name
    try:
        if spec.type == "perspective" and spec.perspective is not None:
            p = spec.perspective
            yfov = _positive(doc, p.yfov, f"{here}.perspective.yfov")
            near = _positive(doc, p.znear, f"{here}.perspective.znear")
            far = near * FAR_PER_NEAR if p.zfar is None else _positive(doc, p.zfar, f"{here}.zfar")
            aspect = (
                None
                if p.aspectRatio is None
                else _positive(doc, p.aspectRatio, f"{here}.aspectRatio")
            )
            camera = PerspectiveCamera(
                math.degrees(yfov), position=(0, 0, 0), target=None, near=near, far=far, name=name
            )
            return camera, aspect
        if spec.type == "orthographic" and spec.orthographic is not None:
            o = spec.orthographic
            # negative magnifications mirror the view in three.js; luciole uses their size
            xmag = _positive(doc, _magnitude(o.xmag), f"{here}.orthographic.xmag")
            ymag = _positive(doc, _magnitude(o.ymag), f"{here}.orthographic.ymag")
            far = _positive(doc, o.zfar, f"{here}.orthographic.zfar")
            near = o.znear if isinstance(o.znear, (int, float)) else None
            if near is None or near < 0:
                raise doc.error(f"{here}.orthographic.znear", f"expected >= 0, got {o.znear!r}")
            near = max(float(near), far * 1e-7)  # luciole's near plane must be > 0
            camera = OrthographicCamera(
                2.0 * ymag, position=(0, 0, 0), target=None, near=near, far=far, name=name
            )
            return camera, xmag / ymag
    except ValidationError as exc:
        if str(exc).startswith(doc.name):
            raise
        raise doc.error(here, str(exc)) from None
    raise doc.error(
        f"{here}.type",
        f"expected perspective or orthographic (with its parameters), got {spec.type!r}",
    )


def framing_camera(center, size: float) -> PerspectiveCamera:
    """The camera three.js's glTF viewer places for a model: 60 degree field of view, at
    ``center + (size/2, size/5, size/2)`` looking at the centre, with ``center`` and ``size``
    the centre and the diagonal of the model's bounding box, near ``size/100``, far
    ``size*100``."""
    size = max(float(size), 1e-6)
    center = np.asarray(center, np.float64)
    eye = center + np.array([size / 2.0, size / 5.0, size / 2.0])
    return PerspectiveCamera(
        DEFAULT_FOV,
        position=eye,
        target=center,
        near=size / 100.0,
        far=size * 100.0,
        name="default camera",
    )


def headlight() -> DirectionalLight:
    """The default light of a file without lights (a child of the camera, so it follows it)."""
    direction = -np.asarray(HEADLIGHT_FROM)
    return DirectionalLight(
        direction=direction,
        ambient=HEADLIGHT_AMBIENT,
        diffuse=HEADLIGHT_DIFFUSE,
        specular=HEADLIGHT_DIFFUSE,
        name="default light",
    )


def _magnitude(value):
    number = isinstance(value, (int, float)) and not isinstance(value, bool)
    return abs(value) if number else value


def _positive(doc, value, where) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
        raise doc.error(where, f"expected a number > 0, got {value!r}")
    if not math.isfinite(value):
        raise doc.error(where, f"expected a finite number, got {value!r}")
    return float(value)
