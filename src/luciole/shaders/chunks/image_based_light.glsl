// Image-based light of a StandardSurface (the split sum, Karis 2013): diffuse from the
// environment's irradiance in 9 spherical harmonics, specular from the prefiltered cube
// (a mipmap per roughness) times F0 * A + B from the BRDF table. Reference:
// luciole.reference.environment.environment_light. Needs: standard_material.
uniform samplerCube u_prefiltered_environment;  // linear, stored for the x-flipped lookup
uniform float u_prefiltered_max_lod;             // its last level: roughness 1
uniform sampler2D u_brdf_lut;                    // x: N.V, y: roughness -> (A, B)
uniform vec3 u_irradiance_sh[9];                 // times A_l / pi: irradiance over pi
uniform float u_environment_intensity;

vec3 sh_irradiance(vec3 n) {
    return u_irradiance_sh[0] * 0.282095
           + u_irradiance_sh[1] * (0.488603 * n.y) + u_irradiance_sh[2] * (0.488603 * n.z)
           + u_irradiance_sh[3] * (0.488603 * n.x)
           + u_irradiance_sh[4] * (1.092548 * n.x * n.y)
           + u_irradiance_sh[5] * (1.092548 * n.y * n.z)
           + u_irradiance_sh[6] * (0.315392 * (3.0 * n.z * n.z - 1.0))
           + u_irradiance_sh[7] * (1.092548 * n.x * n.z)
           + u_irradiance_sh[8] * (0.546274 * (n.x * n.x - n.y * n.y));
}

vec3 image_based_light(StandardSurface surface, float roughness, vec3 surfel_normal,
                       vec3 surfel_to_camera, float occlusion) {
    float n_dot_v = clamp(dot(surfel_normal, surfel_to_camera), 1e-4, 1.0);
    vec3 r = reflect(-surfel_to_camera, surfel_normal);
    vec3 prefiltered = textureLod(u_prefiltered_environment, vec3(-r.x, r.yz),
                                  roughness * u_prefiltered_max_lod).rgb;
    vec2 scale_bias = texture(u_brdf_lut, vec2(n_dot_v, roughness)).rg;
    vec3 specular = prefiltered * (surface.specular_color * scale_bias.x + scale_bias.y);
    vec3 diffuse = surface.diffuse_color * max(sh_irradiance(surfel_normal), 0.0);
    return (diffuse + specular) * (occlusion * u_environment_intensity);
}
