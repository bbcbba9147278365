// Posterization: a value quantized down to multiples of 1 / steps.
float posterize(float value, float steps) {
    return floor(value * steps) / steps;
}

// The report's cartoon texture colour: the texel scaled by its posterized brightness,
// posterize(sqrt(length(texel)), steps), where length() is that of the RGBA vector (0..2).
vec4 cartoon_texture_color(vec4 texel, float steps) {
    return texel * posterize(sqrt(length(texel)), steps);
}
