#version 330 core
// The report's Phong model over every light of the scene, linear colour clamped to [0, 1].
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

uniform vec3 u_camera_position;  // world space

out vec4 f_color;

void main() {
    vec3 surfel_position = v_world_position;
    vec3 surfel_normal = surfel_normal_world();
    vec3 surfel_to_camera = normalize(u_camera_position - surfel_position);

    LightSums sums = gather_lights(u_material, surfel_position, surfel_normal, surfel_to_camera);
    vec3 color = phong_color(u_material, sums);
    f_color = vec4(clamp(color, 0.0, 1.0), 1.0);
}
