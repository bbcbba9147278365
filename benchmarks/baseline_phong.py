"""A minimal hand-written moderngl Phong renderer: the baseline luciole is timed against.

One program, one pass, lights in a uniform block with a run-time count per kind, the same
classic Phong equations, the same meshes, render size and read-back as luciole. No scene
graph, no caches, no validation: the least work a hand-written program could do.
"""

from __future__ import annotations

import moderngl
import numpy as np

MAX_LIGHTS = 1024  # 3 vec4 x 1024 x 16 B = 48 KiB: fits the 64 KiB uniform block limit

VERTEX = """
#version 330 core
in vec3 a_position; in vec3 a_normal;
uniform mat4 u_model; uniform mat3 u_normal_matrix; uniform mat4 u_view_projection;
out vec3 v_position; out vec3 v_normal;
void main() {
    vec4 w = u_model * vec4(a_position, 1.0);
    v_position = w.xyz; v_normal = u_normal_matrix * a_normal;
    gl_Position = u_view_projection * w;
}
"""

FRAGMENT = """
#version 330 core
#define MAX_LIGHTS @MAX_LIGHTS@
in vec3 v_position; in vec3 v_normal;
layout(std140) uniform Lights { vec4 data[3 * MAX_LIGHTS]; };
uniform int u_dir_count; uniform int u_point_count; uniform int u_spot_count;
uniform vec3 u_ka; uniform vec3 u_kd; uniform vec3 u_ks; uniform float u_shininess;
uniform vec3 u_camera;
// Per light: data[3i] = position (or -direction for directional) + spot cos_inner,
// data[3i+1] = colour (diffuse = specular, no ambient) + point constant / spot cos_outer,
// data[3i+2] = spot direction + linear. The benchmark scenes need no more (spot constant 1,
// no quadratic, no ambient light), so the baseline does slightly less work than luciole.
out vec4 f_color;
vec3 phong(vec3 n, vec3 l, vec3 v, vec3 c) {
    float d = max(dot(n, l), 0.0);
    float s = pow(clamp(dot(v, reflect(-l, n)), 0.0, 1.0), u_shininess);
    return d * c * u_kd + s * c * u_ks;
}
void main() {
    vec3 n = normalize(v_normal); if (!gl_FrontFacing) n = -n;
    vec3 v = normalize(u_camera - v_position);
    vec3 color = vec3(0.0);
    int i = 0;
    for (; i < u_dir_count; ++i)
        color += phong(n, data[3 * i].xyz, v, data[3 * i + 1].xyz);
    for (; i < u_dir_count + u_point_count; ++i) {
        vec3 o = data[3 * i].xyz - v_position; float dist = length(o);
        color += phong(n, o / dist, v, data[3 * i + 1].xyz)
                 / (data[3 * i + 1].w + data[3 * i + 2].w * dist);
    }
    for (; i < u_dir_count + u_point_count + u_spot_count; ++i) {
        vec3 o = data[3 * i].xyz - v_position; float dist = length(o); vec3 l = o / dist;
        float cos_inner = data[3 * i].w, cos_outer = data[3 * i + 1].w;
        float spot = clamp((dot(l, -data[3 * i + 2].xyz) - cos_outer) / (cos_inner - cos_outer),
                           0.0, 1.0);
        color += spot * phong(n, l, v, data[3 * i + 1].xyz) / (1.0 + data[3 * i + 2].w * dist);
    }
    f_color = vec4(clamp(color, 0.0, 1.0), 1.0);
}
""".replace("@MAX_LIGHTS@", str(MAX_LIGHTS))


class BaselineRenderer:
    """Draws a flat list of (geometry, model matrix, material) with a list of lights."""

    def __init__(self, ctx: moderngl.Context, width: int, height: int):
        self.ctx, self.size = ctx, (width, height)
        self.program = ctx.program(vertex_shader=VERTEX, fragment_shader=FRAGMENT)
        self.fbo = ctx.simple_framebuffer((width, height))
        self.ubo = ctx.buffer(reserve=MAX_LIGHTS * 48)
        self.program["Lights"].binding = 0
        self.meshes = []

    def set_meshes(self, items) -> None:
        """``items``: (Geometry, 4x4 model, PhongMaterial) triples, uploaded once."""
        self.meshes = []
        for geometry, model, material in items:
            vbo = self.ctx.buffer(np.hstack([geometry.positions, geometry.normals]).astype("f4"))
            ibo = self.ctx.buffer(geometry.indices.astype("u4"))
            vao = self.ctx.vertex_array(
                self.program, [(vbo, "3f 3f", "a_position", "a_normal")], ibo
            )
            normal = np.linalg.inv(model[:3, :3]).T
            self.meshes.append((vao, model, normal, material))

    def set_lights(self, directional, point, spot) -> None:
        """Lists of (vec4, vec4, vec4) records, packed into the uniform block."""
        records = [r for group in (directional, point, spot) for r in group]
        self.ubo.write(np.asarray(records, "f4").tobytes())
        self.counts = (len(directional), len(point), len(spot))

    def render(self, view_projection, camera_position) -> np.ndarray:
        p = self.program
        self.fbo.use()
        self.fbo.clear(0.8, 0.8, 0.8, 1.0)
        self.ctx.enable_only(moderngl.DEPTH_TEST)
        self.ubo.bind_to_uniform_block(0)
        p["u_view_projection"].write(view_projection.T.astype("f4"))
        p["u_camera"].value = tuple(camera_position)
        p["u_dir_count"].value, p["u_point_count"].value, p["u_spot_count"].value = self.counts
        for vao, model, normal, material in self.meshes:
            p["u_model"].write(model.T.astype("f4"))
            p["u_normal_matrix"].write(normal.T.astype("f4"))
            p["u_kd"].value = tuple(material.diffuse)
            p["u_ks"].value = tuple(material.specular)
            p["u_shininess"].value = max(material.shininess, 1e-4)
            vao.render()
        data = self.fbo.read(components=3, alignment=1)
        return np.frombuffer(data, np.uint8).reshape(self.size[1], self.size[0], 3)[::-1]
