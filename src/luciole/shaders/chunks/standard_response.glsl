// One light's reflection by a StandardSurface, per unit of the light's diffuse colour Ld:
// pi max(N.L, 0) (f_diffuse + f_specular), as a colour in the diffuse weight (the specular
// weight is 0: the metallic-roughness model has no separate Ls). The loop scales it by the
// attenuation, cone and shadow exactly as for Phong.
// Needs: standard_material, standard_brdf, light_response.
LightResponse light_response(StandardSurface surface, vec3 surfel_normal, vec3 surfel_to_light,
                             vec3 surfel_to_camera) {
    vec3 half_vector = normalize(surfel_to_light + surfel_to_camera);
    float n_dot_l_raw = dot(surfel_normal, surfel_to_light);
    float n_dot_l = clamp(n_dot_l_raw, 1e-4, 1.0);
    float n_dot_v = clamp(dot(surfel_normal, surfel_to_camera), 1e-4, 1.0);
    float n_dot_h = clamp(dot(surfel_normal, half_vector), 0.0, 1.0);
    float v_dot_h = clamp(dot(surfel_to_camera, half_vector), 0.0, 1.0);
    vec3 f = fresnel_schlick(surface.specular_color, v_dot_h);
    float dv = distribution_ggx(n_dot_h, surface.alpha)
               * visibility_smith_ggx(n_dot_l, n_dot_v, surface.alpha);
    vec3 brdf = (1.0 - f) * surface.diffuse_color * (1.0 / PI) + f * dv;
    return LightResponse(PI * max(n_dot_l_raw, 0.0) * brdf, 0.0);
}

// The direct light plus La * c_diff * occlusion.
vec3 standard_color(StandardSurface surface, LightSums sums, float occlusion) {
    return sums.diffuse + surface.diffuse_color * occlusion * sums.ambient;
}
