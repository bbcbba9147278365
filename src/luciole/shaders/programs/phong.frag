#version 330 core
// The report's Phong model over every light of the scene, linear colour clamped to [0, 1].
// Each optional part is compiled in only when the material uses it (the defines come from
// render/programs.py), so a plain material runs exactly the plain shader:
//   USE_DIFFUSE_MAP   the diffuse map's colour T multiplies Ka and Kd (not Ks); texels whose
//                     alpha is below the cut-out threshold are discarded
//   USE_NORMAL_MAP    a tangent-space normal map gives the shading normal
//   USE_SPECULAR_MAP  its colour multiplies Ks
//   BLINN_PHONG       Blinn-Phong's half-vector highlight instead of the reflected vector
//   USE_EMISSIVE      emissive light (times USE_EMISSIVE_MAP's colour) added after lighting
//   USE_ENVIRONMENT   mix(lit, env(reflect(-V, N)), reflectivity), before the clamp
//   BLENDED           opacity below 1: premultiplied output for "over" blending
//   MATERIAL_PER_INSTANCE  Ka, Kd, Ks and s come per instance (one draw, many materials)
//   USE_VERTEX_COLORS the geometry's vertex colour multiplies Ka, Kd and the alpha
#include "surface_varyings_fs"
#include "phong_material"
#include "light_record"
#include "attenuation"
#include "cone_factor"
#include "phong_terms"
#ifdef BLINN_PHONG
#include "blinn_terms"
#endif
#include "cluster_lookup"
#include "shadow_record"
#include "shadow_sampling"
#include "light_response"
#include "phong_response"
#include "light_loop"
#include "texture_sampling"
#ifdef USE_DIFFUSE_MAP
#include "diffuse_map"
#endif
#ifdef USE_NORMAL_MAP
#include "tangent_frame_fs"
#include "normal_map"
#endif
#ifdef USE_SPECULAR_MAP
#include "specular_map"
#endif
#ifdef USE_EMISSIVE
#include "emission"
#endif
#ifdef USE_ENVIRONMENT
#include "cube_sampling"
#include "environment_reflection"
#endif
#include "surface_output"

uniform vec3 u_camera_position;  // world space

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
    PhongMaterial material = surfel_material();
#ifdef USE_SPECULAR_MAP
    material.specular *= specular_map_texel(v_uv);
#endif
#ifdef USE_EMISSIVE
    vec3 emitted = emitted_light(v_uv);
#endif
#ifdef USE_ENVIRONMENT
    vec3 environment = reflected_environment(surfel_normal, surfel_to_camera);
#endif
    float alpha = 1.0;
#ifdef USE_DIFFUSE_MAP
    vec4 texel = diffuse_map_texel(v_uv);
    material.ambient *= texel.rgb;
    material.diffuse *= texel.rgb;
    alpha = texel.a;
#endif
#ifdef USE_VERTEX_COLORS
    material.ambient *= v_color.rgb;
    material.diffuse *= v_color.rgb;
    alpha *= v_color.a;
#endif

    LightSums sums = gather_lights(material, surfel_position, surfel_normal, surfel_to_camera);
    vec3 color = phong_color(material, sums);
#ifdef USE_EMISSIVE
    color += emitted;
#endif
#ifdef USE_ENVIRONMENT
    color = mix_environment(color, environment);
#endif
    f_color = surface_output(clamp_lit(color), alpha);
}
