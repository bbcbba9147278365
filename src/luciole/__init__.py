"""luciole: real-time local illumination (Phong) and stylized 3D rendering.

Importing luciole never creates an OpenGL context; the first render does.

>>> import luciole as lc
>>> scene = lc.Scene(background=(0.8, 0.8, 0.8))
>>> scene.add(lc.Mesh(lc.geometry.sphere(radius=1.0), lc.materials.GOLD))  # doctest: +SKIP
>>> img = lc.render(scene, lc.PerspectiveCamera(position=(0, 0, 5)), 640, 480)  # doctest: +SKIP
"""

from luciole import animation, dynamics, geometry, materials, math, textures
from luciole.animation import Track, animation_duration, evaluate_scene
from luciole.cube_textures import CubeTexture
from luciole.effects import Fog, Outline, PostChain, UnderwaterFog
from luciole.errors import (
    AnimationError,
    ContextError,
    FarmError,
    LucioleError,
    ResourceError,
    SceneFileError,
    ShaderError,
    ValidationError,
)
from luciole.farm import RenderJob, render_batch  # importing imports no Dask
from luciole.gl.renderer import Renderer  # importing creates no GL context
from luciole.gl.shared_renderers import render
from luciole.io.gltf import GltfScene, load_gltf
from luciole.io.scene_file import LoadedScene, load_scene
from luciole.materials import Material, PhongMaterial
from luciole.materials_standard import StandardMaterial
from luciole.materials_stylized import CartoonTextureMaterial, ToonMaterial
from luciole.math.transforms import rotation, scaling, translation
from luciole.notebook import SceneView, show
from luciole.scene import (
    Camera,
    EmitterLights,
    InstancedMesh,
    Lines,
    Mesh,
    Node,
    OrthographicCamera,
    ParticleEmitter,
    PerspectiveCamera,
    Points,
    Scene,
    Skin,
    Sprite,
    Transform,
)
from luciole.scene.lights import DirectionalLight, Light, PointLight, SpotLight
from luciole.scene.shadow import Shadow
from luciole.textures import Texture
from luciole.viewer import view  # the window itself is imported on the first call
from luciole.web import export_html

#: The name the glTF issue gave :func:`load_scene` (TOML, Python scripts and glTF alike)
load_scene_file = load_scene

__version__ = "0.1.0"


__all__ = [
    "AnimationError",
    "Camera",
    "CartoonTextureMaterial",
    "ContextError",
    "CubeTexture",
    "DirectionalLight",
    "EmitterLights",
    "FarmError",
    "Fog",
    "GltfScene",
    "Light",
    "Lines",
    "LoadedScene",
    "LucioleError",
    "Material",
    "InstancedMesh",
    "Mesh",
    "Node",
    "OrthographicCamera",
    "Outline",
    "ParticleEmitter",
    "PerspectiveCamera",
    "PhongMaterial",
    "Points",
    "PointLight",
    "PostChain",
    "RenderJob",
    "Renderer",
    "ResourceError",
    "Scene",
    "Skin",
    "SceneView",
    "SceneFileError",
    "ShaderError",
    "Shadow",
    "SpotLight",
    "Sprite",
    "StandardMaterial",
    "Texture",
    "ToonMaterial",
    "Track",
    "Transform",
    "UnderwaterFog",
    "ValidationError",
    "animation",
    "animation_duration",
    "dynamics",
    "evaluate_scene",
    "export_html",
    "geometry",
    "load_gltf",
    "load_scene",
    "load_scene_file",
    "materials",
    "math",
    "render",
    "render_batch",
    "rotation",
    "scaling",
    "show",
    "textures",
    "translation",
    "view",
]
