// Classic Phong (not Blinn-Phong) diffuse and specular factors for one light.
// All vectors are unit length, world space.
float diffuse_factor(vec3 surfel_normal, vec3 surfel_to_light) {
    return max(dot(surfel_normal, surfel_to_light), 0.0);
}

float specular_factor(vec3 surfel_normal, vec3 surfel_to_light, vec3 surfel_to_camera,
                      float shininess) {
    vec3 reflect_direction = reflect(-surfel_to_light, surfel_normal);
    float specular_dot = clamp(dot(surfel_to_camera, reflect_direction), 0.0, 1.0);
    return pow(specular_dot, shininess);
}
