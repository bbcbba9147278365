// Contribution of one light of each kind to a toon surface (linear RGB, not clamped): the
// same signatures as phong_lights, so light_loop serves both (LIGHT_MATERIAL ToonMaterial).
// Attenuation scales all three terms, the spot factor diffuse and specular, as in Phong.
// Needs: light_record, toon_material, phong_terms, attenuation, spot_factor, texture_sampling.

// The diffuse level of one light: first band whose threshold N.L exceeds, or the ramp.
vec3 toon_diffuse_level(ToonMaterial material, float n_dot_l) {
    if (material.use_ramp) {
        return sample_texture_base_level(u_toon_ramp, u_toon_ramp_mapping,
                                         vec2(n_dot_l, 0.5)).rgb;
    }
    for (int i = 0; i < material.band_count; ++i) {
        if (n_dot_l > material.thresholds[i]) {
            return vec3(material.levels[i]);
        }
    }
    return vec3(material.shadow_level);
}

// 1 inside the hard-edged highlight, 0 elsewhere.
float toon_specular_level(ToonMaterial material, vec3 surfel_normal, vec3 surfel_to_light,
                          vec3 surfel_to_camera) {
    float phong = specular_factor(surfel_normal, surfel_to_light, surfel_to_camera,
                                  material.shininess);
    return phong > material.specular_threshold ? 1.0 : 0.0;
}

vec3 toon_contribution(Light light, ToonMaterial material, vec3 surfel_normal,
                       vec3 surfel_to_light, vec3 surfel_to_camera, float spot) {
    vec3 ambient = light.ambient * material.ambient;
    vec3 diffuse = toon_diffuse_level(material, diffuse_factor(surfel_normal, surfel_to_light))
                   * light.diffuse * material.color;
    vec3 specular = toon_specular_level(material, surfel_normal, surfel_to_light,
                                        surfel_to_camera)
                    * light.specular * material.specular;
    return ambient + spot * (diffuse + specular);
}

vec3 shade_directional_light(Light light, ToonMaterial material, vec3 surfel_position,
                             vec3 surfel_normal, vec3 surfel_to_camera) {
    return toon_contribution(light, material, surfel_normal, -light.direction,
                             surfel_to_camera, 1.0);
}

vec3 shade_point_light(Light light, ToonMaterial material, vec3 surfel_position,
                       vec3 surfel_normal, vec3 surfel_to_camera) {
    vec3 offset = light.position - surfel_position;
    float distance_to_light = length(offset);
    float falloff = attenuation(distance_to_light, light.constant, light.linear,
                                light.quadratic);
    return falloff * toon_contribution(light, material, surfel_normal,
                                       offset / distance_to_light, surfel_to_camera, 1.0);
}

vec3 shade_spot_light(Light light, ToonMaterial material, vec3 surfel_position,
                      vec3 surfel_normal, vec3 surfel_to_camera) {
    vec3 offset = light.position - surfel_position;
    float distance_to_light = length(offset);
    vec3 surfel_to_light = offset / distance_to_light;
    float falloff = attenuation(distance_to_light, light.constant, light.linear,
                                light.quadratic);
    float spot = spot_factor(dot(surfel_to_light, -light.direction), light.cos_inner,
                             light.cos_outer);
    return falloff * toon_contribution(light, material, surfel_normal, surfel_to_light,
                                       surfel_to_camera, spot);
}
