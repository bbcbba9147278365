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

the colour clamped to [0, 1] (luciole's Blinn-Phong, so the images agree). The light loops,
records, vertices and read-back are ``baseline_common.py``'s (shared with ``baseline_phong.py``).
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

_BLOCKS = """
layout(std140) uniform Lights {
    DirLight dir_lights[max(DIR_COUNT, 1)];
    PointLight point_lights[max(POINT_COUNT, 1)];
    SpotLight spot_lights[max(SPOT_COUNT, 1)];
};
"""

_BLINN = """
vec3 shade(vec3 n, vec3 l, vec3 v, vec3 la, vec3 ld, vec3 ls, float cone) {
    float nl = dot(n, l);
    float spec = float(nl > 0.0) * pow(clamp(dot(n, normalize(l + v)), 0.0, 1.0), u_shininess);
    return la * u_ka + cone * (max(nl, 0.0) * ld * u_kd + spec * ls * u_ks);
}
"""


class BlinnPass:
    """Draws a flat list of (geometry, 4x4 model, PhongMaterial) under a fixed list of lights,
    each object with its own draw call."""

    def __init__(self, ctx: moderngl.Context, width: int, height: int, lights, background=0.8):
        self.ctx, self.size = ctx, (width, height)
        self.background = background
        directional, point, spot = light_records(lights)
        counts = (("DIR", directional), ("POINT", point), ("SPOT", spot))
        prelude = "".join(f"#define {name}_COUNT {len(records)}\n" for name, records in counts)
        source = fragment_shader(_BLOCKS, _BLINN, ("DIR_COUNT", "POINT_COUNT", "SPOT_COUNT"),
                                 prelude)  # fmt: skip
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
                vbo, ibo = vertex_buffers(self.ctx, geometry)
                vao = self.ctx.vertex_array(self.program, [(vbo, "3f 3f", "a_position",
                                                            "a_normal")], ibo)  # fmt: skip
                self._arrays[id(geometry)] = vao
                self._buffers += [vbo, ibo]
            model = np.asarray(model, np.float64)
            normal = np.linalg.inv(model[:3, :3]).T
            low, high = geometry.bounds
            centre = model[:3, :3] @ ((low + high) / 2) + model[:3, 3]
            uniforms = (model.T.astype("f4").tobytes(), normal.T.astype("f4").tobytes(),
                        material)  # fmt: skip
            self.objects.append((centre, vao, geometry.closed, uniforms))

    def render(self, view_projection, camera_position) -> np.ndarray:
        p, ctx = self.program, self.ctx
        begin_frame(ctx, self.fbo, p, self.background, view_projection, camera_position)
        self.block.bind_to_uniform_block(0)
        eye = np.asarray(camera_position)
        order = sorted(self.objects, key=lambda o: float(np.linalg.norm(o[0] - eye)))
        for _, vao, closed, (model, normal, material) in order:
            cull_closed(ctx, closed)
            p["u_model"].write(model)
            p["u_normal_matrix"].write(normal)
            use_material(p, material)
            vao.render()
        return read_rgb(ctx, self.fbo, self.size)

    def release(self) -> None:
        for vao in self._arrays.values():
            vao.release()
        for buffer in [*self._buffers, self.block]:
            buffer.release()
        self.fbo.release()
        self.program.release()
