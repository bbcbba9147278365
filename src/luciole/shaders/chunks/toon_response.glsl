// Toon shading per light: the diffuse band (or ramp colour) of max(N.L, 0) and a hard-edged
// highlight; the loop applies attenuation and the spot cone as for Phong.
// Needs: toon_material, phong_terms, texture_sampling, light_response.

// The diffuse level of one light: the first band whose threshold N.L exceeds, or the ramp.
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

LightResponse light_response(ToonMaterial material, vec3 surfel_normal, vec3 surfel_to_light,
                             vec3 surfel_to_camera) {
    return LightResponse(
        toon_diffuse_level(material, diffuse_factor(surfel_normal, surfel_to_light)),
        toon_specular_level(material, surfel_normal, surfel_to_light, surfel_to_camera));
}

vec3 toon_color(ToonMaterial material, LightSums sums) {
    return material.ambient * sums.ambient + material.color * sums.diffuse
           + material.specular * sums.specular;
}

// With shadows, the band is chosen from the shadowed light, N.L times the shadow factor (a
// shadow falls into the shadow band, not to black), and the hard highlight needs a lit surfel.
#define SHADOWED_RESPONSE
LightResponse shadowed_light_response(ToonMaterial material, vec3 surfel_normal,
                                      vec3 surfel_to_light, vec3 surfel_to_camera,
                                      float shadow) {
    float n_dot_l = diffuse_factor(surfel_normal, surfel_to_light) * shadow;
    float highlight = toon_specular_level(material, surfel_normal, surfel_to_light,
                                          surfel_to_camera);
    return LightResponse(toon_diffuse_level(material, n_dot_l),
                         highlight * step(0.5, shadow));
}
