// Classic Phong per light: max(N.L, 0) and pow(clamp(V.reflect(-L, N), 0, 1), s), or with
// BLINN_PHONG (shading = "blinn") Blinn-Phong's half-vector highlight.
// Needs: phong_material, phong_terms, light_response (and blinn_terms with BLINN_PHONG).
#ifdef BLINN_PHONG
#define PHONG_SPECULAR_FACTOR blinn_specular_factor
#else
#define PHONG_SPECULAR_FACTOR specular_factor
#endif

LightResponse light_response(PhongMaterial material, vec3 surfel_normal, vec3 surfel_to_light,
                             vec3 surfel_to_camera) {
    return LightResponse(vec3(diffuse_factor(surfel_normal, surfel_to_light)),
                         PHONG_SPECULAR_FACTOR(surfel_normal, surfel_to_light,
                                               surfel_to_camera, material.shininess));
}

// Ka * sum(La) + Kd * sum(Ld * diffuse) + Ks * sum(Ls * specular), each term attenuated.
vec3 phong_color(PhongMaterial material, LightSums sums) {
    return material.ambient * sums.ambient + material.diffuse * sums.diffuse
           + material.specular * sums.specular;
}
