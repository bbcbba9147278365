#version 330 core
// The report's cartoon texture shader: Phong summed over every light (any number of each
// kind), times the texture colour scaled by its posterized brightness; texels whose alpha is
// below the cut-out threshold are discarded. out = clamp(cartoon(tex) * vec4(light, 1), 0, 1).
// With USE_VERTEX_COLORS the texel is multiplied by the geometry's vertex colour first.
#include "surface_varyings_fs"
#include "phong_material"
#include "light_record"
#include "attenuation"
#include "cone_factor"
#include "phong_terms"
#include "cluster_lookup"
#include "shadow_record"
#include "shadow_sampling"
#include "light_response"
#include "phong_response"
#include "light_loop"
#include "texture_sampling"
#include "diffuse_map"
#include "posterize"
#include "surface_output"

uniform vec3 u_camera_position;  // world space
uniform float u_steps;           // posterize levels, >= 1

layout(location = 0) out vec4 f_color;

void main() {
    vec4 texel = diffuse_map_texel(v_uv);
#ifdef USE_VERTEX_COLORS
    texel *= v_color;
#endif

    vec3 surfel_position = v_world_position;
    vec3 surfel_normal = surfel_normal_world();
    vec3 surfel_to_camera = normalize(u_camera_position - surfel_position);

    LightSums sums = gather_lights(u_material, surfel_position, surfel_normal, surfel_to_camera);
    vec3 light = phong_color(u_material, sums);
    vec4 color = cartoon_texture_color(texel, u_steps) * vec4(light, 1.0);
#ifdef USE_VERTEX_COLORS
    f_color = surface_output(clamp(color.rgb, 0.0, 1.0), v_color.a);
#else
    f_color = surface_output(clamp(color.rgb, 0.0, 1.0), 1.0);
#endif
}
