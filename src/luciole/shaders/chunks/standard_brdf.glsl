// The glTF 2.0 metallic-roughness BRDF terms (Appendix B): GGX distribution, height-
// correlated Smith visibility, Schlick's Fresnel. Reference: luciole.reference.standard.
const float PI = 3.14159265358979;

float distribution_ggx(float n_dot_h, float alpha) {
    float a2 = alpha * alpha;
    float denominator = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
    return a2 / (PI * denominator * denominator);
}

// 0.5 / (N.L sqrt((N.V)^2 (1 - a^2) + a^2) + N.V sqrt((N.L)^2 (1 - a^2) + a^2)), with N.L
// and N.V already clamped to [1e-4, 1].
float visibility_smith_ggx(float n_dot_l, float n_dot_v, float alpha) {
    float a2 = alpha * alpha;
    float ggx_v = n_dot_l * sqrt(n_dot_v * n_dot_v * (1.0 - a2) + a2);
    float ggx_l = n_dot_v * sqrt(n_dot_l * n_dot_l * (1.0 - a2) + a2);
    return 0.5 / (ggx_v + ggx_l);
}

vec3 fresnel_schlick(vec3 f0, float v_dot_h) {
    float w = 1.0 - v_dot_h;
    float w2 = w * w;
    return f0 + (1.0 - f0) * (w2 * w2 * w);
}
