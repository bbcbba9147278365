#version 330 core
// Toon shading over every light: banded (or ramp-mapped) diffuse, an optional hard-edged
// highlight, and the course's optional rim darkening (rim colour where V.N <= threshold).
// An optional diffuse map multiplies the colour and ambient, with an alpha cut-out; so does
// the geometry's vertex colour with USE_VERTEX_COLORS.
#define LIGHT_MATERIAL ToonMaterial
#include "surface_varyings_fs"
#include "light_record"
#include "attenuation"
#include "cone_factor"
#include "phong_terms"
#include "texture_sampling"
#include "toon_material"
#include "cluster_lookup"
#include "shadow_record"
#include "shadow_sampling"
#include "light_response"
#include "toon_response"
#include "light_loop"
#include "diffuse_map"
#include "surface_output"

uniform vec3 u_camera_position;  // world space
uniform bool u_use_texture;
uniform bool u_rim;
uniform float u_rim_threshold;
uniform vec3 u_rim_color;

layout(location = 0) out vec4 f_color;

void main() {
    vec4 texel = u_use_texture ? diffuse_map_texel(v_uv) : vec4(1.0);
#ifdef USE_VERTEX_COLORS
    texel *= v_color;
#endif

    vec3 surfel_position = v_world_position;
    vec3 surfel_normal = surfel_normal_world();
    vec3 surfel_to_camera = normalize(u_camera_position - surfel_position);

    ToonMaterial material = u_toon;
    material.color *= texel.rgb;
    material.ambient *= texel.rgb;
    LightSums sums = gather_lights(material, surfel_position, surfel_normal, surfel_to_camera);
    vec3 color = toon_color(material, sums);
    if (u_rim && dot(surfel_to_camera, surfel_normal) <= u_rim_threshold) {
        color = u_rim_color;
    }
#ifdef USE_VERTEX_COLORS
    f_color = surface_output(clamp(color, 0.0, 1.0), v_color.a);
#else
    f_color = surface_output(clamp(color, 0.0, 1.0), 1.0);
#endif
}
