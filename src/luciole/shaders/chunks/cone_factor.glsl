// Spot cone factor from coefficients the CPU derived from the half-angles (light_packing):
// clamp((cos_theta - cos_outer) / (cos_inner - cos_outer), 0, 1) as one multiply-add.
// Non-spot lights have scale 0 and bias 1.
float cone_factor(float cos_theta, float cone_scale, float cone_bias) {
    return clamp(cos_theta * cone_scale + cone_bias, 0.0, 1.0);
}
