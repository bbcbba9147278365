#version 330 core
// lc.StandardMaterial: the glTF 2.0 metallic-roughness model over every light of the scene,
// through the light loop Phong uses (attenuation, cone, ranges, clusters, shadows). Defines
// from gl/standard_programs.py, each compiled in only when the material uses it:
//   USE_DIFFUSE_MAP             the base colour map (RGB x base, alpha x opacity)
//   USE_METALLIC_ROUGHNESS_MAP  green x roughness, blue x metallic
//   USE_NORMAL_MAP              a tangent-space normal map gives the shading normal
//   USE_OCCLUSION_MAP           red: ambient occlusion
//   USE_EMISSIVE (_MAP)         emissive light added after lighting
//   USE_ALPHA_CUTOFF            alpha below the cut-out threshold is discarded
//   USE_ENVIRONMENT             image-based light from the material's or the scene's cube
//   BLENDED                     opacity below 1: premultiplied output for "over" blending
#define LIGHT_MATERIAL StandardSurface
#include "surface_varyings_fs"
#include "standard_material"
#include "light_record"
#include "attenuation"
#include "cone_factor"
#include "cluster_lookup"
#include "shadow_record"
#include "shadow_sampling"
#include "light_response"
#include "standard_brdf"
#include "standard_response"
#include "light_loop"
#include "texture_sampling"
#include "standard_maps"
#ifdef USE_DIFFUSE_MAP
#include "diffuse_map"
#endif
#ifdef USE_NORMAL_MAP
#include "tangent_frame_fs"
#include "normal_map"
#endif
#ifdef USE_EMISSIVE
#include "emission"
#endif
#ifdef USE_ENVIRONMENT
#include "image_based_light"
#endif
#include "surface_output"

uniform vec3 u_camera_position;  // world space
#ifdef USE_ALPHA_CUTOFF
uniform float u_standard_alpha_cutoff;
#endif

layout(location = 0) out vec4 f_color;

void main() {
    // Every texture is sampled before the cut-out may discard (derivatives need all four
    // fragments of a quad).
    vec3 surfel_position = v_world_position;
#ifdef USE_NORMAL_MAP
    vec3 surfel_normal = normal_mapped_normal_world(v_uv);
#else
    vec3 surfel_normal = surfel_normal_world();
#endif
    vec3 surfel_to_camera = normalize(u_camera_position - surfel_position);
    vec3 base_color = u_material.base_color;
    float alpha = 1.0;
#ifdef USE_DIFFUSE_MAP
    vec4 texel = diffuse_map_texel(v_uv);  // u_alpha_cutoff is -1: it never discards
    base_color *= texel.rgb;
    alpha = texel.a;
#endif
#ifdef USE_VERTEX_COLORS
    base_color *= v_color.rgb;  // the geometry's vertex colour (Geometry.colors)
    alpha *= v_color.a;
#endif
    vec2 metal_rough = metallic_roughness(v_uv);
    float occlusion = ambient_occlusion(v_uv);
#ifdef USE_EMISSIVE
    vec3 emitted = emitted_light(v_uv);
#endif
#ifdef USE_ALPHA_CUTOFF
#ifdef BLENDED
    float coverage = alpha * u_opacity;
#else
    float coverage = alpha;  // opacity is 1
#endif
    if (coverage < u_standard_alpha_cutoff) {
        discard;
    }
#endif
    StandardSurface surface = standard_surface(base_color, metal_rough.x, metal_rough.y);
    LightSums sums = gather_lights(surface, surfel_position, surfel_normal, surfel_to_camera);
    vec3 color = standard_color(surface, sums, occlusion);
#ifdef USE_ENVIRONMENT
    color += image_based_light(surface, clamp(metal_rough.y, 0.0, 1.0), surfel_normal,
                               surfel_to_camera, occlusion);
#endif
#ifdef USE_EMISSIVE
    color += emitted;
#endif
    f_color = surface_output(clamp_lit(color), alpha);
}
