// Sum of every light of the scene on one surfel. Counts are uniforms read at run time: no
// light count is compiled in, so adding or removing a light never recompiles.
// Records are ordered: directional lights, then point lights, then spot lights.
// LIGHT_MATERIAL names the material struct (default PhongMaterial); the per-light functions
// shade_directional_light / shade_point_light / shade_spot_light are overloaded for it
// (phong_lights.glsl, toon_lights.glsl), so this one loop serves every lit material.
#ifndef LIGHT_MATERIAL
#define LIGHT_MATERIAL PhongMaterial
#endif
uniform int u_directional_count;
uniform int u_point_count;
uniform int u_spot_count;

vec3 shade_all_lights(LIGHT_MATERIAL material, vec3 surfel_position, vec3 surfel_normal,
                      vec3 surfel_to_camera) {
    vec3 color = vec3(0.0);
    int first_point = u_directional_count;
    int first_spot = first_point + u_point_count;
    for (int i = 0; i < u_directional_count; ++i) {
        color += shade_directional_light(fetch_light(i), material, surfel_position,
                                         surfel_normal, surfel_to_camera);
    }
    for (int i = first_point; i < first_spot; ++i) {
        color += shade_point_light(fetch_light(i), material, surfel_position,
                                   surfel_normal, surfel_to_camera);
    }
    for (int i = first_spot; i < first_spot + u_spot_count; ++i) {
        color += shade_spot_light(fetch_light(i), material, surfel_position,
                                  surfel_normal, surfel_to_camera);
    }
    return color;
}
