"""The pyrender peer: a :class:`~peer_scene.PeerScene` rebuilt as a pyrender scene, rendered
with ``pyrender.OffscreenRenderer`` on EGL (``PYOPENGL_PLATFORM=egl``) every frame.

Mapping (what a pyrender user would write for the same scene):

- one ``pyrender.Mesh`` per (geometry, material) pair, added once per instance as its own
  node with the luciole world matrix as pose (pyrender keeps the material in the mesh's
  primitive, so only meshes that share both share GPU buffers);
- ``MetallicRoughnessMaterial(baseColorFactor=Kd, metallicFactor=0, roughnessFactor=r)``,
  ``r`` from the shininess through the Blinn-Phong-to-Beckmann fit; pyrender has no
  Phong material (its ``SpecularGlossinessMaterial`` shades black) and no specular
  colour, so Ks only enters through ``r``; ``doubleSided`` where luciole draws both sides;
- ``DirectionalLight``, ``PointLight(range=)``, ``SpotLight(innerConeAngle,
  outerConeAngle)``, colour = Ld and intensity matched to luciole's attenuation at the
  scene's centre under pyrender's fixed inverse-square law; ambient colours summed into
  the scene's ``ambient_light``;
- ``PerspectiveCamera(yfov, znear, zfar, aspectRatio)`` with luciole's world matrix as pose.

pyrender always draws into a 4x multisampled framebuffer, reads back and linearizes depth
as well as colour, and binds every light's uniforms once per mesh: all part of its frame.
With more than 4 lights of a kind it shades each mesh with the nearest 4 only.

pyrender 0.1.45 pins PyOpenGL 3.1.0 (its EGL path works on Mesa) and still uses
``np.infty`` (gone in NumPy 2) in ``Mesh.bounds``, which only its viewer and shadow
passes ask for; neither is used here.
"""

from __future__ import annotations

import math
import os

import numpy as np
from peer_scene import PeerScene, attenuation_at, colour_and_intensity, falloff_match


def beckmann_roughness(phong_exponent: float) -> float:
    """pyrender ``roughnessFactor`` (squared in its shader) for a Phong exponent:
    Blinn-Phong exponent ``4 s``, Beckmann slope ``sqrt(2 / (4 s + 2))``."""
    alpha = math.sqrt(2.0 / (4.0 * max(phong_exponent, 0.0) + 2.0))
    return float(np.clip(math.sqrt(alpha), 0.05, 1.0))


class PyrenderPeer:
    """pyrender's ``OffscreenRenderer``; :meth:`render` returns (H, W, 3) uint8."""

    name = "pyrender"

    def __init__(self, width: int, height: int):
        # PyOpenGL picks its platform when first imported; EGL is the headless one.
        os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
        import pyrender

        self.width, self.height = width, height
        self._pr = pyrender
        self._renderer = pyrender.OffscreenRenderer(width, height)
        self._scene = None

    def set_scene(self, items, lights, camera, background=0.8) -> None:
        """Build the pyrender scene once from luciole items, lights and camera."""
        from peer_scene import describe_scene

        self.load(describe_scene(items, lights, camera, self.width, self.height, background))

    def load(self, scene: PeerScene) -> None:
        pr = self._pr
        centre = scene.centre
        ambient = np.zeros(3)
        for light in scene.lights:
            scale = 1.0 if light.kind == "directional" else attenuation_at(light, centre)
            ambient += light.ambient * scale
        target = pr.Scene(bg_color=[*scene.background, 1.0], ambient_light=np.minimum(ambient, 1.0))
        closed = {}  # luciole culls back faces of a material's meshes if all are closed
        for mesh in scene.meshes:
            closed[mesh.material] = closed.get(mesh.material, True) and bool(
                scene.geometries[mesh.geometry].closed
            )
        materials = [
            pr.MetallicRoughnessMaterial(
                baseColorFactor=[*np.minimum(m.diffuse, 1.0), 1.0],
                metallicFactor=0.0,
                roughnessFactor=beckmann_roughness(m.shininess),
                doubleSided=(m.side or ("front" if closed.get(i) else "both")) != "front",
            )
            for i, m in enumerate(scene.materials)
        ]
        meshes = {}
        for mesh in scene.meshes:
            key = (mesh.geometry, mesh.material)
            if key not in meshes:
                g = scene.geometries[mesh.geometry]
                primitive = pr.Primitive(
                    positions=g.positions,
                    normals=g.normals,
                    indices=g.indices,
                    material=materials[mesh.material],
                )
                meshes[key] = pr.Mesh([primitive])
            target.add(meshes[key], pose=mesh.model)
        for light in scene.lights:
            self._add_light(target, light, centre)
        camera = scene.camera
        if camera.height is None:
            node = pr.PerspectiveCamera(
                yfov=math.radians(camera.fov),
                znear=camera.near,
                zfar=camera.far,
                aspectRatio=camera.aspect,
            )
        else:
            node = pr.OrthographicCamera(
                xmag=camera.height * camera.aspect / 2,
                ymag=camera.height / 2,
                znear=camera.near,
                zfar=camera.far,
            )
        target.add(node, pose=camera.pose)
        self._scene = target

    def _add_light(self, target, light, centre) -> None:
        pr = self._pr
        pose = np.eye(4)
        if light.direction is not None:  # pyrender lights shine along their local -Z
            pose[:3, :3] = _frame_looking_along(light.direction)
        if light.kind == "directional":
            colour, intensity = colour_and_intensity(light.diffuse)
            target.add(pr.DirectionalLight(color=colour, intensity=intensity), pose=pose)
            return
        pose[:3, 3] = light.position
        _, scale = falloff_match(light, centre, decay=2.0)
        colour, intensity = colour_and_intensity(light.diffuse, scale)
        if light.kind == "point":
            node = pr.PointLight(color=colour, intensity=intensity, range=light.range)
        else:
            node = pr.SpotLight(
                color=colour,
                intensity=intensity,
                range=light.range,
                innerConeAngle=math.radians(light.inner_angle),
                outerConeAngle=math.radians(light.outer_angle),
            )
        target.add(node, pose=pose)

    def render(self) -> np.ndarray:
        """Render and read back: (H, W, 3) uint8, row 0 at the top (gamma 2.2-encoded)."""
        colour, _depth = self._renderer.render(self._scene)
        return colour

    def release(self) -> None:
        self._scene = None
        self._renderer.delete()


def _frame_looking_along(direction) -> np.ndarray:
    """A rotation whose local -Z is ``direction`` (world space)."""
    forward = -np.asarray(direction, dtype=np.float64)
    forward /= np.linalg.norm(forward)
    helper = np.array([0.0, 1.0, 0.0]) if abs(forward[1]) < 0.99 else np.array([1.0, 0.0, 0.0])
    right = np.cross(helper, forward)
    right /= np.linalg.norm(right)
    up = np.cross(forward, right)
    return np.column_stack([right, up, forward])
