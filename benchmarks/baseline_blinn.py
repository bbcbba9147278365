"""A hand-written moderngl Blinn-Phong pass: the baseline of ``bench_unshadowed.py``.

The simplest fast code for a scene of a few dozen heavy meshes and a handful of lights, as
issue 20 describes it: one program whose light counts are compiled in (``#define``), every
light in one std140 uniform block, one draw per object (its model and normal matrices and
material as uniforms), 24-byte vertices (position, normal), back faces of closed meshes
culled, objects drawn front to back (by the distance of their bounding-sphere centre).
No range cut, no clusters, no shadows, no generality beyond this.

Per light (world space, unit vectors; ``n`` flipped on back faces)::

    colour += att * (La*Ka + cone * (max(n.l, 0)*Ld*Kd + [n.l > 0] (n.h)^s * Ls*Ks))
    att = 1 / (c + l*d + q*d^2)    (1 for directional lights)

the colour clamped to [0, 1] (luciole's Blinn-Phong, so the images agree).
"""

from __future__ import annotations

import moderngl
import numpy as np
from baseline_phong import light_records

VERTEX = """
#version 330 core
in vec3 a_position; in vec3 a_normal;
uniform mat4 u_view_projection; uniform mat4 u_model; uniform mat3 u_normal_matrix;
out vec3 v_position; out vec3 v_normal;
void main() {
    vec4 w = u_model * vec4(a_position, 1.0);
    v_position = w.xyz; v_normal = u_normal_matrix * a_normal;
    gl_Position = u_view_projection * w;
}
"""

FRAGMENT = """
#version 330 core
#define DIR_COUNT @DIR@
#define POINT_COUNT @POINT@
#define SPOT_COUNT @SPOT@
in vec3 v_position; in vec3 v_normal;
struct DirLight { vec4 direction; vec4 ambient; vec4 diffuse; vec4 specular; };
struct PointLight { vec4 position_constant; vec4 ambient_linear; vec4 diffuse_quadratic;
                    vec4 specular; };
struct SpotLight { vec4 position_constant; vec4 direction_linear; vec4 ambient_quadratic;
                   vec4 diffuse_cos_inner; vec4 specular_cos_outer; };
layout(std140) uniform Lights {
    DirLight dir_lights[max(DIR_COUNT, 1)];
    PointLight point_lights[max(POINT_COUNT, 1)];
    SpotLight spot_lights[max(SPOT_COUNT, 1)];
};
uniform vec3 u_ka; uniform vec3 u_kd; uniform vec3 u_ks; uniform float u_shininess;
uniform vec3 u_camera;
out vec4 f_color;

vec3 blinn(vec3 n, vec3 l, vec3 v, vec3 la, vec3 ld, vec3 ls, float cone) {
    float nl = dot(n, l);
    float spec = float(nl > 0.0) * pow(clamp(dot(n, normalize(l + v)), 0.0, 1.0), u_shininess);
    return la * u_ka + cone * (max(nl, 0.0) * ld * u_kd + spec * ls * u_ks);
}

void main() {
    vec3 n = normalize(v_normal);
    if (!gl_FrontFacing) n = -n;
    vec3 v = normalize(u_camera - v_position);
    vec3 color = vec3(0.0);
    for (int i = 0; i < DIR_COUNT; ++i) {
        DirLight L = dir_lights[i];
        color += blinn(n, -L.direction.xyz, v, L.ambient.rgb, L.diffuse.rgb, L.specular.rgb, 1.0);
    }
    for (int i = 0; i < POINT_COUNT; ++i) {
        PointLight L = point_lights[i];
        vec3 o = L.position_constant.xyz - v_position;
        float d = length(o);
        float att = 1.0 / (L.position_constant.w + L.ambient_linear.w * d
                           + L.diffuse_quadratic.w * d * d);
        color += att * blinn(n, o / d, v, L.ambient_linear.rgb, L.diffuse_quadratic.rgb,
                             L.specular.rgb, 1.0);
    }
    for (int i = 0; i < SPOT_COUNT; ++i) {
        SpotLight L = spot_lights[i];
        vec3 o = L.position_constant.xyz - v_position;
        float d = length(o);
        vec3 l = o / d;
        float att = 1.0 / (L.position_constant.w + L.direction_linear.w * d
                           + L.ambient_quadratic.w * d * d);
        float cos_inner = L.diffuse_cos_inner.w, cos_outer = L.specular_cos_outer.w;
        float cone = clamp((dot(l, -L.direction_linear.xyz) - cos_outer)
                           / (cos_inner - cos_outer), 0.0, 1.0);
        color += att * blinn(n, l, v, L.ambient_quadratic.rgb, L.diffuse_cos_inner.rgb,
                             L.specular_cos_outer.rgb, cone);
    }
    f_color = vec4(clamp(color, 0.0, 1.0), 1.0);
}
"""


class BlinnPass:
    """Draws a flat list of (geometry, 4x4 model, PhongMaterial) under a fixed list of lights,
    each object with its own draw call."""

    def __init__(self, ctx: moderngl.Context, width: int, height: int, lights, background=0.8):
        self.ctx, self.size = ctx, (width, height)
        self.background = background
        directional, point, spot = light_records(lights)
        source = FRAGMENT
        for name, records in (("DIR", directional), ("POINT", point), ("SPOT", spot)):
            source = source.replace(f"@{name}@", str(len(records)))
        self.program = ctx.program(vertex_shader=VERTEX, fragment_shader=source)
        rows = [np.asarray(r or np.zeros((1, n, 4)), "f4").reshape(-1, 4)
                for r, n in ((directional, 4), (point, 4), (spot, 5))]  # fmt: skip
        self.block = ctx.buffer(np.concatenate(rows).tobytes())
        self.program["Lights"].binding = 0
        self.fbo = ctx.simple_framebuffer((width, height))
        self.objects, self._buffers, self._arrays = [], [], {}

    def set_meshes(self, items) -> None:
        """``items``: (Geometry, 4x4 model, PhongMaterial); a geometry is uploaded once."""
        for geometry, model, material in items:
            vao = self._arrays.get(id(geometry))
            if vao is None:
                vbo = self.ctx.buffer(np.hstack([geometry.positions, geometry.normals])
                                      .astype("f4"))  # fmt: skip
                ibo = self.ctx.buffer(geometry.indices.astype("u4"))
                vao = self.ctx.vertex_array(self.program, [(vbo, "3f 3f", "a_position",
                                                            "a_normal")], ibo)  # fmt: skip
                self._arrays[id(geometry)] = vao
                self._buffers += [vbo, ibo]
            model = np.asarray(model, np.float64)
            normal = np.linalg.inv(model[:3, :3]).T
            low, high = geometry.bounds
            centre = model[:3, :3] @ ((low + high) / 2) + model[:3, 3]
            uniforms = (model.T.astype("f4").tobytes(), normal.T.astype("f4").tobytes(),
                        tuple(material.ambient), tuple(material.diffuse),
                        tuple(material.specular), max(material.shininess, 1e-4))  # fmt: skip
            self.objects.append((centre, vao, geometry.closed, uniforms))

    def render(self, view_projection, camera_position) -> np.ndarray:
        p, ctx = self.program, self.ctx
        self.fbo.use()
        self.fbo.clear(*(3 * (self.background,)), 1.0)
        ctx.enable_only(moderngl.DEPTH_TEST)
        self.block.bind_to_uniform_block(0)
        p["u_view_projection"].write(np.asarray(view_projection).T.astype("f4").tobytes())
        p["u_camera"].value = tuple(camera_position)
        eye = np.asarray(camera_position)
        order = sorted(self.objects, key=lambda o: float(np.linalg.norm(o[0] - eye)))
        for _, vao, closed, (model, normal, ka, kd, ks, shininess) in order:
            if closed:
                ctx.enable(moderngl.CULL_FACE)
            else:
                ctx.disable(moderngl.CULL_FACE)
            p["u_model"].write(model)
            p["u_normal_matrix"].write(normal)
            p["u_ka"].value, p["u_kd"].value, p["u_ks"].value = ka, kd, ks
            p["u_shininess"].value = shininess
            vao.render()
        ctx.disable(moderngl.CULL_FACE)
        data = self.fbo.read(components=3, alignment=1)
        return np.frombuffer(data, np.uint8).reshape(self.size[1], self.size[0], 3)[::-1]

    def release(self) -> None:
        for vao in self._arrays.values():
            vao.release()
        for buffer in [*self._buffers, self.block]:
            buffer.release()
        self.fbo.release()
        self.program.release()
