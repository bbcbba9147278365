#version 330 core
// Textured Phong over every light: the diffuse map's linear colour T multiplies the ambient
// and diffuse coefficients (Ka*T, Kd*T); the specular highlight is untouched. Texels whose
// alpha is below the cut-out threshold are discarded. Linear colour clamped to [0, 1].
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

uniform vec3 u_camera_position;  // world space

out vec4 f_color;

void main() {
    vec4 texel = diffuse_map_texel(v_uv);

    vec3 surfel_position = v_world_position;
    vec3 surfel_normal = surfel_normal_world();
    vec3 surfel_to_camera = normalize(u_camera_position - surfel_position);

    PhongMaterial material = u_material;
    material.ambient *= texel.rgb;
    material.diffuse *= texel.rgb;
    LightSums sums = gather_lights(material, surfel_position, surfel_normal, surfel_to_camera);
    vec3 color = phong_color(material, sums);
    f_color = vec4(clamp(color, 0.0, 1.0), 1.0);
}
