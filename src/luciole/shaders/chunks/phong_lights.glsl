// Contribution of one light of each kind to a Phong surface (linear RGB, not clamped).
// Needs: light_record, phong_material, phong_terms, attenuation, spot_factor.

vec3 phong_contribution(Light light, PhongMaterial material, vec3 surfel_normal,
                        vec3 surfel_to_light, vec3 surfel_to_camera, float spot) {
    vec3 ambient = light.ambient * material.ambient;
    vec3 diffuse = diffuse_factor(surfel_normal, surfel_to_light)
                   * light.diffuse * material.diffuse;
    vec3 specular = specular_factor(surfel_normal, surfel_to_light, surfel_to_camera,
                                    material.shininess)
                    * light.specular * material.specular;
    return ambient + spot * (diffuse + specular);
}

vec3 shade_directional_light(Light light, PhongMaterial material, vec3 surfel_position,
                             vec3 surfel_normal, vec3 surfel_to_camera) {
    vec3 surfel_to_light = -light.direction;
    return phong_contribution(light, material, surfel_normal, surfel_to_light,
                              surfel_to_camera, 1.0);
}

vec3 shade_point_light(Light light, PhongMaterial material, vec3 surfel_position,
                       vec3 surfel_normal, vec3 surfel_to_camera) {
    vec3 offset = light.position - surfel_position;
    float distance_to_light = length(offset);
    vec3 surfel_to_light = offset / distance_to_light;
    float falloff = attenuation(distance_to_light, light.constant, light.linear,
                                light.quadratic);
    return falloff * phong_contribution(light, material, surfel_normal, surfel_to_light,
                                        surfel_to_camera, 1.0);
}

vec3 shade_spot_light(Light light, PhongMaterial material, vec3 surfel_position,
                      vec3 surfel_normal, vec3 surfel_to_camera) {
    vec3 offset = light.position - surfel_position;
    float distance_to_light = length(offset);
    vec3 surfel_to_light = offset / distance_to_light;
    float falloff = attenuation(distance_to_light, light.constant, light.linear,
                                light.quadratic);
    float cos_theta = dot(surfel_to_light, -light.direction);
    float spot = spot_factor(cos_theta, light.cos_inner, light.cos_outer);
    return falloff * phong_contribution(light, material, surfel_normal, surfel_to_light,
                                        surfel_to_camera, spot);
}
