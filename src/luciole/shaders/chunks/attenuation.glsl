// 1 / (constant + linear*d + quadratic*d^2); the CPU guarantees a positive denominator at d=0.
float attenuation(float distance_to_light, float constant, float linear, float quadratic) {
    return 1.0 / (constant + linear * distance_to_light
                  + quadratic * distance_to_light * distance_to_light);
}
