// Blinn-Phong's specular factor (three.js's MeshPhongMaterial): the half vector between the
// directions to the light and to the camera, pow(clamp(N.H, 0, 1), s), and nothing where the
// light is behind the surface (N.L <= 0). All vectors unit length, world space.
float blinn_specular_factor(vec3 surfel_normal, vec3 surfel_to_light, vec3 surfel_to_camera,
                            float shininess) {
    vec3 half_vector = normalize(surfel_to_light + surfel_to_camera);
    float lit = float(dot(surfel_normal, surfel_to_light) > 0.0);
    return lit * pow(clamp(dot(surfel_normal, half_vector), 0.0, 1.0), shininess);
}
