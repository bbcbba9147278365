"""A hand-written moderngl Phong renderer: the baseline luciole is timed against.

Written the way the LearnOpenGL "multiple lights" chapter does it: one program, one pass,
one loop per light kind with run-time counts, the full classic Phong model per light
(ambient, diffuse and specular colours, constant-linear-quadratic attenuation, soft spot
cone), lights in std140 uniform blocks (one per kind), the same meshes, render size and
read-back as luciole. No scene graph, no caches, no validation, no generality beyond this.
The light loops and records are ``baseline_common.py``'s (shared with ``baseline_blinn.py``).

And it does what the best simple code does on heavy scenes: meshes that share a geometry
and a material are drawn with one instanced call (model and normal matrices per instance),
back faces of closed meshes are culled, instances outside the view frustum are skipped
(bounding spheres against the six planes, in NumPy), and opaque draws go front to back
(instances sorted by distance every frame, groups by their nearest instance).
"""

from __future__ import annotations

import moderngl
import numpy as np
from baseline_common import (
    begin_frame,
    cull_closed,
    fragment_shader,
    light_records,
    read_rgb,
    use_material,
    vertex_buffers,
)

MAX_DIRECTIONAL, MAX_POINT, MAX_SPOT = 16, 1024, 16  # the point block is 64 KiB, the limit

VERTEX = """
#version 330 core
in vec3 a_position; in vec3 a_normal;
in mat4 i_model; in mat3 i_normal_matrix;
uniform mat4 u_view_projection;
out vec3 v_position; out vec3 v_normal;
void main() {
    vec4 w = i_model * vec4(a_position, 1.0);
    v_position = w.xyz; v_normal = i_normal_matrix * a_normal;
    gl_Position = u_view_projection * w;
}
"""

_BLOCKS = f"""
layout(std140) uniform DirLights {{ DirLight dir_lights[{MAX_DIRECTIONAL}]; }};
layout(std140) uniform PointLights {{ PointLight point_lights[{MAX_POINT}]; }};
layout(std140) uniform SpotLights {{ SpotLight spot_lights[{MAX_SPOT}]; }};
uniform int u_dir_count; uniform int u_point_count; uniform int u_spot_count;
"""

_PHONG = """
vec3 shade(vec3 n, vec3 l, vec3 v, vec3 la, vec3 ld, vec3 ls, float cone) {
    float diff = max(dot(n, l), 0.0);
    float spec = pow(clamp(dot(v, reflect(-l, n)), 0.0, 1.0), u_shininess);
    return la * u_ka + cone * (diff * ld * u_kd + spec * ls * u_ks);
}
"""

FRAGMENT = fragment_shader(_BLOCKS, _PHONG, ("u_dir_count", "u_point_count", "u_spot_count"))


class BaselineRenderer:
    """Draws a flat list of (geometry, model matrix, material) with a list of lights."""

    def __init__(self, ctx: moderngl.Context, width: int, height: int):
        self.ctx, self.size = ctx, (width, height)
        self.program = ctx.program(vertex_shader=VERTEX, fragment_shader=FRAGMENT)
        self.fbo = ctx.simple_framebuffer((width, height))
        self.blocks = []
        for binding, (name, capacity, rows) in enumerate(
            (
                ("DirLights", MAX_DIRECTIONAL, 4),
                ("PointLights", MAX_POINT, 4),
                ("SpotLights", MAX_SPOT, 5),
            )  # fmt: skip
        ):
            self.program[name].binding = binding
            self.blocks.append(ctx.buffer(reserve=capacity * rows * 16))
        self.groups, self._buffers = [], []
        self.counts = (0, 0, 0)

    def set_meshes(self, items) -> None:
        """``items``: (Geometry, 4x4 model, PhongMaterial) triples, uploaded once, grouped by
        shared geometry and material into instanced draws."""
        self.release_meshes()
        groups: dict = {}
        for geometry, model, material in items:
            groups.setdefault((id(geometry), id(material)), (geometry, material, []))[2].append(
                model
            )
        for geometry, material, models in groups.values():
            vbo, ibo = vertex_buffers(self.ctx, geometry)
            models = np.array(models)
            normals = np.linalg.inv(models[:, :3, :3]).transpose(0, 2, 1)
            records = np.hstack(
                [
                    models.transpose(0, 2, 1).reshape(-1, 16),
                    normals.transpose(0, 2, 1).reshape(-1, 9),
                ]
            ).astype("f4")
            instances = self.ctx.buffer(reserve=records.nbytes)
            vao = self.ctx.vertex_array(
                self.program,
                [(vbo, "3f 3f", "a_position", "a_normal"),
                 (instances, "16f 9f/i", "i_model", "i_normal_matrix")],
                ibo,
            )  # fmt: skip
            closed = geometry.closed  # the baseline knows its meshes: cull where it is safe
            low, high = geometry.bounds
            centre = (low + high) / 2
            radius = np.linalg.norm(geometry.positions - centre, axis=1).max()
            scale = np.linalg.norm(models[:, :3, :3], axis=1).max(axis=1)  # TRS: column norms
            centres = models[:, :3, :3] @ centre + models[:, :3, 3]
            spheres = (centres, radius * scale)
            self.groups.append((vao, instances, records, spheres, closed, material))
            self._buffers += [vbo, ibo, instances]

    def release_meshes(self) -> None:
        for vao, *_ in self.groups:
            vao.release()
        for buffer in self._buffers:
            buffer.release()
        self.groups, self._buffers = [], []

    def set_lights(self, lights) -> None:
        groups = light_records(lights)
        for block, records in zip(self.blocks, groups, strict=True):
            if records:
                block.write(np.asarray(records, "f4").tobytes())
        self.counts = tuple(len(g) for g in groups)

    def render(self, view_projection, camera_position) -> np.ndarray:
        p = self.program
        begin_frame(self.ctx, self.fbo, p, 0.8, view_projection, camera_position)
        for binding, block in enumerate(self.blocks):
            block.bind_to_uniform_block(binding)
        p["u_dir_count"].value, p["u_point_count"].value, p["u_spot_count"].value = self.counts
        m = view_projection
        planes = np.stack([m[3] + m[0], m[3] - m[0], m[3] + m[1], m[3] - m[1], m[3] + m[2],
                           m[3] - m[2]])  # fmt: skip
        planes /= np.linalg.norm(planes[:, :3], axis=1, keepdims=True)
        draws = []
        for vao, instances, records, (centres, radii), closed, material in self.groups:
            inside = np.all(centres @ planes[:, :3].T + planes[:, 3] >= -radii[:, None], axis=1)
            visible = np.flatnonzero(inside)
            if not len(visible):
                continue
            distance = np.linalg.norm(centres[visible] - camera_position, axis=1)
            order = visible[np.argsort(distance)]
            instances.write(records[order].tobytes())
            draws.append((distance.min(), vao, len(order), closed, material))
        draws.sort(key=lambda d: d[0])
        for _, vao, count, closed, material in draws:
            cull_closed(self.ctx, closed)
            use_material(p, material)
            vao.render(instances=count)
        return read_rgb(self.ctx, self.fbo, self.size)
