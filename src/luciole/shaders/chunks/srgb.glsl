// The sRGB transfer function (IEC 61966-2-1): linear [0, 1] -> encoded [0, 1].
vec3 linear_to_srgb(vec3 linear) {
    vec3 c = clamp(linear, 0.0, 1.0);
    vec3 curve = 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055;
    return mix(12.92 * c, curve, step(vec3(0.0031308), c));
}
