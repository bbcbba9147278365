"""Scene graph: nodes, meshes, lights, cameras and the scene root (pure data, no GL)."""

from luciole.scene.camera import Camera, OrthographicCamera, PerspectiveCamera
from luciole.scene.emitter import ParticleEmitter
from luciole.scene.emitter_lights import EmitterLights
from luciole.scene.instanced_mesh import InstancedMesh
from luciole.scene.lights import DirectionalLight, Light, PointLight, SpotLight
from luciole.scene.lines import Lines
from luciole.scene.mesh import Mesh
from luciole.scene.node import Node
from luciole.scene.points import Points
from luciole.scene.scene import Scene
from luciole.scene.skin import Skin
from luciole.scene.sprite import Sprite
from luciole.scene.transform import Transform

__all__ = [
    "Camera",
    "DirectionalLight",
    "EmitterLights",
    "Lines",
    "InstancedMesh",
    "Light",
    "Mesh",
    "Node",
    "OrthographicCamera",
    "ParticleEmitter",
    "PerspectiveCamera",
    "PointLight",
    "Points",
    "Scene",
    "Skin",
    "SpotLight",
    "Sprite",
    "Transform",
]
