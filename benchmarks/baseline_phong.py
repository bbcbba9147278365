"""A hand-written moderngl Phong renderer: the baseline luciole is timed against.

Written the way the LearnOpenGL "multiple lights" chapter does it: one program, one pass,
one loop per light kind with run-time counts, the full classic Phong model per light
(ambient, diffuse and specular colours, constant-linear-quadratic attenuation, soft spot
cone), lights in std140 uniform blocks (one per kind), the same meshes, render size and
read-back as luciole. No scene graph, no caches, no validation, no generality beyond this.

And it does what the best simple code does on heavy scenes: meshes that share a geometry
and a material are drawn with one instanced call (model and normal matrices per instance),
back faces of closed meshes are culled, instances outside the view frustum are skipped
(bounding spheres against the six planes, in NumPy), and opaque draws go front to back
(instances sorted by distance every frame, groups by their nearest instance).
"""

from __future__ import annotations

import moderngl
import numpy as np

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

FRAGMENT = """
#version 330 core
in vec3 v_position; in vec3 v_normal;
struct DirLight { vec4 direction; vec4 ambient; vec4 diffuse; vec4 specular; };
struct PointLight { vec4 position_constant; vec4 ambient_linear; vec4 diffuse_quadratic;
                    vec4 specular; };
struct SpotLight { vec4 position_constant; vec4 direction_linear; vec4 ambient_quadratic;
                   vec4 diffuse_cos_inner; vec4 specular_cos_outer; };
layout(std140) uniform DirLights { DirLight dir_lights[@MAX_DIRECTIONAL@]; };
layout(std140) uniform PointLights { PointLight point_lights[@MAX_POINT@]; };
layout(std140) uniform SpotLights { SpotLight spot_lights[@MAX_SPOT@]; };
uniform int u_dir_count; uniform int u_point_count; uniform int u_spot_count;
uniform vec3 u_ka; uniform vec3 u_kd; uniform vec3 u_ks; uniform float u_shininess;
uniform vec3 u_camera;
out vec4 f_color;

vec3 phong(vec3 n, vec3 l, vec3 v, vec3 la, vec3 ld, vec3 ls, float spot) {
    float diff = max(dot(n, l), 0.0);
    float spec = pow(clamp(dot(v, reflect(-l, n)), 0.0, 1.0), u_shininess);
    return la * u_ka + spot * (diff * ld * u_kd + spec * ls * u_ks);
}

void main() {
    vec3 n = normalize(v_normal);
    if (!gl_FrontFacing) n = -n;
    vec3 v = normalize(u_camera - v_position);
    vec3 color = vec3(0.0);
    for (int i = 0; i < u_dir_count; ++i) {
        DirLight L = dir_lights[i];
        color += phong(n, -L.direction.xyz, v, L.ambient.rgb, L.diffuse.rgb, L.specular.rgb, 1.0);
    }
    for (int i = 0; i < u_point_count; ++i) {
        PointLight L = point_lights[i];
        vec3 o = L.position_constant.xyz - v_position;
        float d = length(o);
        float att = 1.0 / (L.position_constant.w + L.ambient_linear.w * d
                           + L.diffuse_quadratic.w * d * d);
        color += att * phong(n, o / d, v, L.ambient_linear.rgb, L.diffuse_quadratic.rgb,
                             L.specular.rgb, 1.0);
    }
    for (int i = 0; i < u_spot_count; ++i) {
        SpotLight L = spot_lights[i];
        vec3 o = L.position_constant.xyz - v_position;
        float d = length(o);
        vec3 l = o / d;
        float att = 1.0 / (L.position_constant.w + L.direction_linear.w * d
                           + L.ambient_quadratic.w * d * d);
        float cos_inner = L.diffuse_cos_inner.w, cos_outer = L.specular_cos_outer.w;
        float spot = clamp((dot(l, -L.direction_linear.xyz) - cos_outer)
                           / (cos_inner - cos_outer), 0.0, 1.0);
        color += att * phong(n, l, v, L.ambient_quadratic.rgb, L.diffuse_cos_inner.rgb,
                             L.specular_cos_outer.rgb, spot);
    }
    f_color = vec4(clamp(color, 0.0, 1.0), 1.0);
}
"""
for _name, _value in (("MAX_DIRECTIONAL", MAX_DIRECTIONAL), ("MAX_POINT", MAX_POINT),
                      ("MAX_SPOT", MAX_SPOT)):  # fmt: skip
    FRAGMENT = FRAGMENT.replace(f"@{_name}@", str(_value))


def light_records(lights):
    """Directional, point and spot records (lists of 4-float rows) of luciole lights."""
    import luciole as lc

    directional, point, spot = [], [], []
    for light in lights:
        la, ld, ls = light.ambient, light.diffuse, light.specular
        if isinstance(light, lc.SpotLight):
            cos_inner, cos_outer = np.cos(np.radians([light.inner_angle, light.outer_angle]))
            spot.append([[*light.world_position, light.constant],
                         [*light.world_direction, light.linear], [*la, light.quadratic],
                         [*ld, cos_inner], [*ls, cos_outer]])  # fmt: skip
        elif isinstance(light, lc.PointLight):
            point.append([[*light.world_position, light.constant], [*la, light.linear],
                          [*ld, light.quadratic], [*ls, 0.0]])  # fmt: skip
        else:
            directional.append([[*light.world_direction, 0.0], [*la, 0], [*ld, 0], [*ls, 0]])
    return directional, point, spot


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
            vbo = self.ctx.buffer(np.hstack([geometry.positions, geometry.normals]).astype("f4"))
            ibo = self.ctx.buffer(geometry.indices.astype("u4"))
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
        self.fbo.use()
        self.fbo.clear(0.8, 0.8, 0.8, 1.0)
        self.ctx.enable_only(moderngl.DEPTH_TEST)
        for binding, block in enumerate(self.blocks):
            block.bind_to_uniform_block(binding)
        p["u_view_projection"].write(view_projection.T.astype("f4").tobytes())
        p["u_camera"].value = tuple(camera_position)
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
            if closed:
                self.ctx.enable(moderngl.CULL_FACE)
            else:
                self.ctx.disable(moderngl.CULL_FACE)
            p["u_ka"].value = tuple(material.ambient)
            p["u_kd"].value = tuple(material.diffuse)
            p["u_ks"].value = tuple(material.specular)
            p["u_shininess"].value = max(material.shininess, 1e-4)
            vao.render(instances=count)
        self.ctx.disable(moderngl.CULL_FACE)
        data = self.fbo.read(components=3, alignment=1)
        return np.frombuffer(data, np.uint8).reshape(self.size[1], self.size[0], 3)[::-1]
