// Reflected environment, three.js's MixOperation: colour = mix(lit, env(reflect(-V, N)), r).
// Reference: luciole.reference.cube.mirror_direction and environment_mix.
// Needs: cube_sampling.
uniform samplerCube u_environment;
uniform float u_reflectivity;  // in [0, 1]

// What a mirror at the surfel shows (linear RGB); N and V unit, world space.
vec3 reflected_environment(vec3 surfel_normal, vec3 surfel_to_camera) {
    return sample_cube(u_environment, reflect(-surfel_to_camera, surfel_normal)).rgb;
}

vec3 mix_environment(vec3 lit, vec3 environment) {
    return mix(lit, environment, u_reflectivity);
}
