// Fog and underwater equations (linear RGB); reference: luciole.reference.fog.
const int FOG_LINEAR = 1;
const int FOG_EXP = 2;
const int FOG_EXP2 = 3;
const int FOG_UNDERWATER = 4;

// Fraction of the surface colour kept at view depth z.
float fog_factor(float z, int mode, float near, float far, float density) {
    if (mode == FOG_LINEAR) {
        return clamp((far - z) / (far - near), 0.0, 1.0);
    }
    if (mode == FOG_EXP) {
        return exp(-density * z);
    }
    float dz = density * z;
    return exp(-dz * dz);
}

// Beer-Lambert absorption per channel, then in-scattering toward scatter_color; distance
// along the view ray (metres).
vec3 underwater_color(vec3 color, float distance, vec3 absorption, vec3 scatter_color,
                      float density) {
    vec3 transmittance = exp(-absorption * distance);
    float kept = exp(-density * distance);
    return kept * transmittance * color + (1.0 - kept) * scatter_color;
}
