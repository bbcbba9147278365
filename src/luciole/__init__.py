"""luciole: real-time local illumination (Phong) and stylized 3D rendering.

Importing luciole never creates an OpenGL context; the first render does.

>>> import luciole as lc
>>> scene = lc.Scene(background=(0.8, 0.8, 0.8))
>>> scene.add(lc.Mesh(lc.geometry.sphere(radius=1.0), lc.materials.GOLD))  # doctest: +SKIP
>>> img = lc.render(scene, lc.PerspectiveCamera(position=(0, 0, 5)), 640, 480)  # doctest: +SKIP
"""

from luciole import geometry, materials
from luciole.errors import (
    AnimationError,
    ContextError,
    LucioleError,
    ResourceError,
    SceneFileError,
    ShaderError,
    ValidationError,
)
from luciole.lights import DirectionalLight, Light, PointLight, SpotLight
from luciole.materials import Material, PhongMaterial
from luciole.math.transforms import rotation, scaling, translation
from luciole.scene import (
    Camera,
    Mesh,
    Node,
    OrthographicCamera,
    PerspectiveCamera,
    Scene,
    Transform,
)

__version__ = "0.1.0"


def __getattr__(name: str):
    # The GL-facing API is imported on first use so `import luciole` stays light.
    if name in ("Renderer", "render"):
        from luciole.render import renderer

        return getattr(renderer, name)
    raise AttributeError(f"module 'luciole' has no attribute {name!r}")


__all__ = [
    "AnimationError",
    "Camera",
    "ContextError",
    "DirectionalLight",
    "Light",
    "LucioleError",
    "Material",
    "Mesh",
    "Node",
    "OrthographicCamera",
    "PerspectiveCamera",
    "PhongMaterial",
    "PointLight",
    "Renderer",
    "ResourceError",
    "Scene",
    "SceneFileError",
    "ShaderError",
    "SpotLight",
    "Transform",
    "ValidationError",
    "geometry",
    "materials",
    "render",
    "rotation",
    "scaling",
    "translation",
]
