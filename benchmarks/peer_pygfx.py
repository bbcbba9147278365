"""The pygfx peer: a :class:`~peer_scene.PeerScene` rebuilt as a pygfx scene, rendered
offscreen through wgpu (Vulkan; on a server, Mesa's lavapipe) and read back every frame.

Mapping (what a pygfx user would write for the same scene):

- one ``gfx.Geometry`` per luciole geometry, shared by every ``gfx.Mesh`` that uses it;
  one ``gfx.MeshPhongMaterial`` per luciole material (``color`` = Kd, ``specular`` = Ks,
  ``shininess`` = 4 s since pygfx's Phong is Blinn-Phong); ``side="front"`` where luciole
  culls (closed geometry, ``side=None``), else luciole's ``side``;
- ``gfx.DirectionalLight``, ``gfx.PointLight(distance=range, decay=...)`` and
  ``gfx.SpotLight(angle=outer, penumbra=1 - inner / outer)``, colour = Ld, intensity
  matched to luciole's attenuation at the scene's centre (:func:`peer_scene.falloff_match`);
  the lights' ambient colours summed into one ``gfx.AmbientLight``;
- ``gfx.PerspectiveCamera`` with luciole's world matrix and clip planes, its ``fov``
  converted (pygfx applies it to the mean of width and height, luciole vertically);
- ``pixel_scale=1`` and ``ppaa="none"``: the same pixel count as luciole, no
  anti-aliasing (pygfx's defaults render 2x2 supersampled plus a post-process filter);
- shadows, where a light has ``cast_shadow``: pygfx's own shadow maps for that light
  (``light.cast_shadow = True``; every mesh ``cast_shadow`` / ``receive_shadow`` as in
  luciole). pygfx's maps are always 1024 x 1024 (a cube of six for a point light) and
  redrawn every frame; its PCF kernel and its defaults (``bias = 0``, front faces culled in
  the shadow pass) are kept, as a pygfx user gets them. The one thing a user must set, a
  directional light's shadow extent (pygfx's default is a fixed 1000 x 1000 box), is fitted
  to the scene's bounding sphere (:func:`fit_directional_shadow`).
"""

from __future__ import annotations

import math

import numpy as np
from peer_scene import (
    PeerScene,
    attenuation_at,
    colour_and_intensity,
    falloff_match,
    fit_shininess,
)
from peers import one_line


def vulkan_adapter() -> str | None:
    """The name of a wgpu adapter pygfx can use, or None (only a GL fallback or nothing)."""
    import wgpu

    for adapter in wgpu.gpu.enumerate_adapters_sync():
        if adapter.info.get("backend_type") in ("Vulkan", "Metal", "D3D12"):
            return f"{adapter.info.get('device')} ({adapter.info.get('backend_type')})"
    return None


def pygfx_fov(vertical_fov: float, aspect: float) -> float:
    """The pygfx ``fov`` (degrees) that shows ``vertical_fov`` vertically at ``aspect``.

    pygfx's reference size is ``2 near tan(fov / 2)`` and its height ``2 size / (1 +
    aspect)`` (see ``PerspectiveCamera._update_projection_matrix``).
    """
    half = math.tan(math.radians(vertical_fov) / 2) * (1 + aspect) / 2
    return math.degrees(2 * math.atan(half))


def fit_directional_shadow(shadow_camera, scene: PeerScene, light_position) -> None:
    """Make a directional light's orthographic shadow camera (pygfx: ``fov = 0``, placed at
    the light, looking at its target) cover the sphere around the scene's bounds."""
    low, high = scene.bounds
    middle = (low + high) / 2
    radius = max(float(np.linalg.norm(high - low)) / 2, 1e-3) * 1.01
    offset = float(np.linalg.norm(middle - np.asarray(light_position)))
    extent = 2 * (radius + offset)  # the sphere seen off-centre still fits
    shadow_camera.width = shadow_camera.height = extent
    shadow_camera.depth_range = (-(radius + offset), radius + offset)


class PygfxPeer:
    """pygfx on an offscreen ``rendercanvas`` canvas; :meth:`render` returns (H, W, 3) uint8."""

    name = "pygfx"

    def __init__(self, width: int, height: int, *, pixel_scale: float = 1, ppaa: str = "none"):
        import pygfx as gfx
        from rendercanvas.offscreen import RenderCanvas

        self.width, self.height = width, height
        self._gfx = gfx
        self._canvas = RenderCanvas(size=(width, height), pixel_ratio=1)
        self._renderer = gfx.WgpuRenderer(self._canvas, pixel_scale=pixel_scale, ppaa=ppaa)
        self._scene = self._camera = None
        self._failure: Exception | None = None
        self._light_note = ""
        self._canvas.request_draw(self._draw)

    def _draw(self) -> None:
        try:
            self._renderer.render(self._scene, self._camera)
        except Exception as error:  # rendercanvas logs it and returns no image
            self._failure = error
            raise

    def set_scene(self, items, lights, camera, background=0.8) -> None:
        """Build the pygfx scene once from luciole items, lights and camera."""
        from peer_scene import describe_scene

        self.load(describe_scene(items, lights, camera, self.width, self.height, background))

    def load(self, scene: PeerScene) -> None:
        gfx = self._gfx
        root = gfx.Scene()
        root.add(gfx.Background.from_color(tuple(scene.background)))
        geometries = [
            gfx.Geometry(positions=g.positions, normals=g.normals, indices=g.indices)
            for g in scene.geometries
        ]
        closed = {}  # material -> drawn on closed geometry only (luciole culls back faces then)
        for mesh in scene.meshes:
            closed[mesh.material] = closed.get(mesh.material, True) and bool(
                scene.geometries[mesh.geometry].closed
            )
        materials = []
        for index, m in enumerate(scene.materials):
            side = m.side or ("front" if closed.get(index) else "both")
            materials.append(
                gfx.MeshPhongMaterial(
                    color=gfx.Color.from_physical(*m.diffuse),
                    specular=gfx.Color.from_physical(*np.minimum(m.specular, 1.0)),
                    shininess=fit_shininess(m.shininess),
                    side=side,
                )
            )
        shadows = scene.shadows
        for mesh in scene.meshes:
            node = gfx.Mesh(geometries[mesh.geometry], materials[mesh.material])
            node.local.matrix = mesh.model
            node.cast_shadow = shadows and mesh.cast_shadow
            node.receive_shadow = shadows and mesh.receive_shadow
            root.add(node)
        self._add_lights(root, scene)
        camera = scene.camera
        if camera.height is None:
            self._camera = gfx.PerspectiveCamera(
                pygfx_fov(camera.fov, camera.aspect),
                camera.aspect,
                depth_range=(camera.near, camera.far),
            )
        else:
            self._camera = gfx.OrthographicCamera(
                camera.height * camera.aspect, camera.height, depth_range=(camera.near, camera.far)
            )
        self._camera.local.matrix = camera.pose
        self._scene = root
        points = sum(light.kind == "point" for light in scene.lights)
        spots = sum(light.kind == "spot" for light in scene.lights)
        self._light_note = (
            f" ({points} point and {spots} spot lights: pygfx allocates 24 MiB of shadow "
            f"cube per point light and 4 MiB per spot light even with shadows off, "
            f"{(points * 24 + spots * 4) / 1024:.1f} GiB here, and keeps each kind in one "
            f"64 KiB uniform buffer: at most {65536 // 560} point, {65536 // 272} spot lights)"
            if points + spots > 32
            else ""
        )

    def _add_lights(self, root, scene: PeerScene) -> None:
        gfx = self._gfx
        centre = scene.centre
        ambient = np.zeros(3)
        for light in scene.lights:
            if light.kind == "directional":
                colour, intensity = colour_and_intensity(light.diffuse)
                node = gfx.DirectionalLight(gfx.Color.from_physical(*colour), intensity)
                node.local.position = centre - light.direction
                node.target.local.position = centre
                if light.cast_shadow:
                    node.cast_shadow = True
                    fit_directional_shadow(node.shadow.camera, scene, centre - light.direction)
                ambient += light.ambient
                root.add(node)
                continue
            decay, scale = falloff_match(light, centre)
            colour, intensity = colour_and_intensity(light.diffuse, scale)
            colour = gfx.Color.from_physical(*colour)
            ambient += light.ambient * attenuation_at(light, centre)
            distance = light.range or 0.0
            if light.kind == "point":
                node = gfx.PointLight(colour, intensity, distance=distance, decay=decay)
            else:
                outer = math.radians(light.outer_angle)
                node = gfx.SpotLight(
                    colour,
                    intensity,
                    distance=distance,
                    decay=decay,
                    angle=outer,
                    penumbra=1.0 - light.inner_angle / light.outer_angle,
                )
                node.target.local.position = light.position + light.direction
            node.local.position = light.position
            node.cast_shadow = light.cast_shadow
            root.add(node)
        if ambient.any():
            colour, intensity = colour_and_intensity(ambient)
            root.add(gfx.AmbientLight(gfx.Color.from_physical(*colour), intensity))

    def set_camera_pose(self, pose) -> None:
        """Move the camera to the world matrix ``pose`` (view -> world), as a viewer would."""
        self._camera.local.matrix = np.asarray(pose, np.float64)

    def render(self) -> np.ndarray:
        """Render and read back: (H, W, 3) uint8, row 0 at the top (sRGB-encoded)."""
        image = np.asarray(self._canvas.draw())
        if self._failure is not None or image.ndim != 3:
            error, self._failure = self._failure, None
            raise RuntimeError(f"pygfx drew no image: {one_line(error)}{self._light_note}")
        return np.ascontiguousarray(image[:, :, :3])

    def release(self) -> None:
        self._scene = self._camera = None
        self._canvas.close()
