// Exposure and tone mapping of linear HDR colour to linear [0, 1], before the sRGB encode.
// One operator is compiled in (TONE_MAPPING_ACES, _AGX or _NEUTRAL); none: a clamp.
// Reference: luciole.reference.tone_mapping (the matrices are its, column by column).
#ifdef TONE_MAPPING_ACES
// ACES fitted (Hill's fit of the RRT + ODT, with three.js's 1 / 0.6 brightening).
const mat3 ACES_INPUT = mat3(vec3(0.59719, 0.076, 0.0284),
                             vec3(0.35458, 0.90834, 0.13383),
                             vec3(0.04823, 0.01566, 0.83777));
const mat3 ACES_OUTPUT = mat3(vec3(1.60475, -0.10208, -0.00327),
                              vec3(-0.53108, 1.10813, -0.07276),
                              vec3(-0.07367, -0.00605, 1.07602));

vec3 rrt_and_odt_fit(vec3 v) {
    vec3 a = v * (v + 0.0245786) - 0.000090537;
    vec3 b = v * (0.983729 * v + 0.4329510) + 0.238081;
    return a / b;
}

vec3 tone_map(vec3 color) {
    vec3 c = ACES_INPUT * (color / 0.6);
    return clamp(ACES_OUTPUT * rrt_and_odt_fit(c), 0.0, 1.0);
}
#elif defined(TONE_MAPPING_AGX)
// AgX (Blender 4 / Filament): Rec. 2020 primaries, log2 between -12.47393 and 4.026069 EV,
// a polynomial sigmoid, no look.
const mat3 SRGB_TO_REC2020 = mat3(vec3(0.62740944, 0.069124839, 0.016423358),
                                  vec3(0.329260252, 0.919548614, 0.0880478476),
                                  vec3(0.0432718936, 0.0113207668, 0.895616714));
const mat3 REC2020_TO_SRGB = mat3(vec3(1.6605, -0.1246, -0.0182),
                                  vec3(-0.5876, 1.1329, -0.1006),
                                  vec3(-0.0728, -0.0083, 1.1187));
const mat3 AGX_INSET = mat3(vec3(0.856627153, 0.137318973, 0.111898213),
                            vec3(0.0951212405, 0.761241991, 0.0767994186),
                            vec3(0.0482516061, 0.101439036, 0.811302368));
const mat3 AGX_OUTSET = mat3(vec3(1.12710058, -0.141329763, -0.141329763),
                             vec3(-0.110606643, 1.1578237, -0.110606643),
                             vec3(-0.0164939387, -0.0164939387, 1.25193641));
const float AGX_MIN_EV = -12.47393;
const float AGX_MAX_EV = 4.026069;

vec3 agx_contrast(vec3 x) {
    vec3 x2 = x * x;
    vec3 x4 = x2 * x2;
    return 15.5 * x4 * x2 - 40.14 * x4 * x + 31.96 * x4 - 6.868 * x2 * x + 0.4298 * x2
           + 0.1191 * x - 0.00232;
}

vec3 tone_map(vec3 color) {
    vec3 v = max(SRGB_TO_REC2020 * color, 0.0);
    v = AGX_INSET * v;
    v = log2(max(v, 1e-10));
    v = clamp((v - AGX_MIN_EV) / (AGX_MAX_EV - AGX_MIN_EV), 0.0, 1.0);
    v = AGX_OUTSET * agx_contrast(v);
    v = pow(max(v, 0.0), vec3(2.2));
    return clamp(REC2020_TO_SRGB * v, 0.0, 1.0);
}
#elif defined(TONE_MAPPING_NEUTRAL)
// Khronos PBR Neutral: unchanged below a peak of 0.76 (but for the dark-colour offset),
// compressed toward 1 and slightly desaturated above.
vec3 tone_map(vec3 color) {
    const float start_compression = 0.8 - 0.04;
    const float desaturation = 0.15;
    float x = min(color.r, min(color.g, color.b));
    float offset = x < 0.08 ? x - 6.25 * x * x : 0.04;
    color -= offset;
    float peak = max(color.r, max(color.g, color.b));
    if (peak < start_compression) {
        return color;
    }
    const float d = 1.0 - start_compression;
    float new_peak = 1.0 - d * d / (peak + d - start_compression);
    color *= new_peak / peak;
    float g = 1.0 - 1.0 / (desaturation * (peak - new_peak) + 1.0);
    return clamp(mix(color, vec3(new_peak), g), 0.0, 1.0);
}
#else
vec3 tone_map(vec3 color) {
    return clamp(color, 0.0, 1.0);
}
#endif

// operator(max(c, 0) * 2^exposure): `exposure_scale` is 2^exposure, computed on the CPU.
vec3 exposed_tone_map(vec3 linear, float exposure_scale) {
    return tone_map(max(linear, 0.0) * exposure_scale);
}
