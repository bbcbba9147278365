// Light reaching a surfel from every light of the scene, summed per Phong term; the
// material's coefficients multiply the sums afterwards (Ka*sum + Kd*sum + Ks*sum is the
// per-light formula factored, and saves nine multiplications per light and pixel).
// Records are sorted by kind (light_packing) and each kind has its own loop doing only its
// own work; counts are uniforms, so no light count is compiled in.
// LIGHT_MATERIAL names the material struct, light_response() its per-light weights, so one
// loop serves every lit material.
// Needs: light_record, attenuation, cone_factor, light_response and a light_response().
#ifndef LIGHT_MATERIAL
#define LIGHT_MATERIAL PhongMaterial
#endif

void add_light(inout LightSums sums, Light light, LIGHT_MATERIAL material, vec3 surfel_normal,
               vec3 surfel_to_light, vec3 surfel_to_camera, float falloff, float lit) {
    LightResponse response = light_response(material, surfel_normal, surfel_to_light,
                                            surfel_to_camera);
    sums.ambient += falloff * light.ambient;
    sums.diffuse += lit * response.diffuse * light.diffuse;
    sums.specular += (lit * response.specular) * light.specular;
}

LightSums gather_lights(LIGHT_MATERIAL material, vec3 surfel_position, vec3 surfel_normal,
                        vec3 surfel_to_camera) {
    LightSums sums = LightSums(vec3(0.0), vec3(0.0), vec3(0.0));
    int first_point = u_directional_count;
    int first_spot = first_point + u_point_count;
    int end = first_spot + u_spot_count;
    for (int i = 0; i < first_point; ++i) {
        Light light = fetch_light(i);  // position.xyz is the unit vector to the light
        add_light(sums, light, material, surfel_normal, light.position.xyz, surfel_to_camera,
                  1.0, 1.0);
    }
    for (int i = first_point; i < first_spot; ++i) {
        Light light = fetch_light(i);
        vec3 offset = light.position.xyz - surfel_position;
        float distance_to_light = length(offset);
        float falloff = attenuation(distance_to_light, light.constant, light.linear,
                                    light.quadratic);
        add_light(sums, light, material, surfel_normal, offset / distance_to_light,
                  surfel_to_camera, falloff, falloff);
    }
    for (int i = first_spot; i < end; ++i) {
        Light light = fetch_light(i);
        vec3 offset = light.position.xyz - surfel_position;
        float distance_to_light = length(offset);
        vec3 surfel_to_light = offset / distance_to_light;
        float falloff = attenuation(distance_to_light, light.constant, light.linear,
                                    light.quadratic);
        float lit = falloff * cone_factor(dot(surfel_to_light, light.spot_axis),
                                          light.cone_scale, light.cone_bias);
        add_light(sums, light, material, surfel_normal, surfel_to_light, surfel_to_camera,
                  falloff, lit);
    }
    return sums;
}
