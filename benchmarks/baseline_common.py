"""What the two hand-written baselines share (``baseline_phong.py``, ``baseline_blinn.py``).

The fragment shader's light records, its three light loops and its output, written once:
the baselines differ in how the lights are stored (:func:`fragment_shader`'s ``blocks`` and
count names), in the per-light response (``shade``: Phong or Blinn-Phong) and in how they
draw (instanced and culled, or one draw per object), not in these. Also shared: the light
records of luciole lights, a geometry's 24-byte vertices, the material uniforms, face culling
and the read-back.
"""

from __future__ import annotations

import moderngl
import numpy as np

LIGHT_STRUCTS = """
struct DirLight { vec4 direction; vec4 ambient; vec4 diffuse; vec4 specular; };
struct PointLight { vec4 position_constant; vec4 ambient_linear; vec4 diffuse_quadratic;
                    vec4 specular; };
struct SpotLight { vec4 position_constant; vec4 direction_linear; vec4 ambient_quadratic;
                   vec4 diffuse_cos_inner; vec4 specular_cos_outer; };
"""

_UNIFORMS = """
uniform vec3 u_ka; uniform vec3 u_kd; uniform vec3 u_ks; uniform float u_shininess;
uniform vec3 u_camera;
out vec4 f_color;
"""

# shade(n, l, v, la, ld, ls, cone): one light's colour before attenuation.
_MAIN = """
void main() {
    vec3 n = normalize(v_normal);
    if (!gl_FrontFacing) n = -n;
    vec3 v = normalize(u_camera - v_position);
    vec3 color = vec3(0.0);
    for (int i = 0; i < @DIR@; ++i) {
        DirLight L = dir_lights[i];
        color += shade(n, -L.direction.xyz, v, L.ambient.rgb, L.diffuse.rgb, L.specular.rgb, 1.0);
    }
    for (int i = 0; i < @POINT@; ++i) {
        PointLight L = point_lights[i];
        vec3 o = L.position_constant.xyz - v_position;
        float d = length(o);
        float att = 1.0 / (L.position_constant.w + L.ambient_linear.w * d
                           + L.diffuse_quadratic.w * d * d);
        color += att * shade(n, o / d, v, L.ambient_linear.rgb, L.diffuse_quadratic.rgb,
                             L.specular.rgb, 1.0);
    }
    for (int i = 0; i < @SPOT@; ++i) {
        SpotLight L = spot_lights[i];
        vec3 o = L.position_constant.xyz - v_position;
        float d = length(o);
        vec3 l = o / d;
        float att = 1.0 / (L.position_constant.w + L.direction_linear.w * d
                           + L.ambient_quadratic.w * d * d);
        float cos_inner = L.diffuse_cos_inner.w, cos_outer = L.specular_cos_outer.w;
        float cone = clamp((dot(l, -L.direction_linear.xyz) - cos_outer)
                           / (cos_inner - cos_outer), 0.0, 1.0);
        color += att * shade(n, l, v, L.ambient_quadratic.rgb, L.diffuse_cos_inner.rgb,
                             L.specular_cos_outer.rgb, cone);
    }
    f_color = vec4(clamp(color, 0.0, 1.0), 1.0);
}
"""


def fragment_shader(blocks: str, shade: str, counts: tuple[str, str, str],
                    prelude: str = "") -> str:  # fmt: skip
    """The baseline fragment shader: ``prelude`` (defines), the light ``blocks`` (GLSL
    declaring ``dir_lights``, ``point_lights``, ``spot_lights``), the ``shade`` function and
    the loops bounded by ``counts`` (directional, point, spot: GLSL expressions)."""
    main = _MAIN
    for name, count in zip(("DIR", "POINT", "SPOT"), counts, strict=True):
        main = main.replace(f"@{name}@", count)
    return ("#version 330 core\n" + prelude + "in vec3 v_position; in vec3 v_normal;\n"
            + LIGHT_STRUCTS + blocks + _UNIFORMS + shade + main)  # fmt: skip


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


def vertex_buffers(ctx: moderngl.Context, geometry) -> tuple[moderngl.Buffer, moderngl.Buffer]:
    """A geometry's vertices (position, normal: 24 bytes) and its uint32 indices."""
    vbo = ctx.buffer(np.hstack([geometry.positions, geometry.normals]).astype("f4"))
    return vbo, ctx.buffer(geometry.indices.astype("u4"))


def use_material(program: moderngl.Program, material) -> None:
    program["u_ka"].value = tuple(material.ambient)
    program["u_kd"].value = tuple(material.diffuse)
    program["u_ks"].value = tuple(material.specular)
    program["u_shininess"].value = max(material.shininess, 1e-4)


def cull_closed(ctx: moderngl.Context, closed: bool) -> None:
    """Back faces culled where the geometry is closed (the baselines know their meshes)."""
    if closed:
        ctx.enable(moderngl.CULL_FACE)
    else:
        ctx.disable(moderngl.CULL_FACE)


def begin_frame(ctx, fbo, program, background, view_projection, camera_position) -> None:
    fbo.use()
    fbo.clear(*(3 * (background,)), 1.0)
    ctx.enable_only(moderngl.DEPTH_TEST)
    program["u_view_projection"].write(np.asarray(view_projection).T.astype("f4").tobytes())
    program["u_camera"].value = tuple(camera_position)


def read_rgb(ctx, fbo, size) -> np.ndarray:
    """End the frame: culling off, the (H, W, 3) uint8 image read back, top row first."""
    ctx.disable(moderngl.CULL_FACE)
    data = fbo.read(components=3, alignment=1)
    return np.frombuffer(data, np.uint8).reshape(size[1], size[0], 3)[::-1]
