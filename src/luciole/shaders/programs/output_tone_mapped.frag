#version 330 core
// Output pass of HDR frames: the finished linear image (RGBA16F, unclamped) exposed, tone
// mapped, then encoded to sRGB (SRGB_OUTPUT) or kept linear, into an 8-bit image.
#include "tone_mapping"
#include "srgb"

uniform sampler2D u_color;
uniform float u_exposure_scale;  // 2^exposure

out vec4 f_color;

void main() {
    vec3 linear = exposed_tone_map(texelFetch(u_color, ivec2(gl_FragCoord.xy), 0).rgb,
                                   u_exposure_scale);
#ifdef SRGB_OUTPUT
    f_color = vec4(linear_to_srgb(linear), 1.0);
#else
    f_color = vec4(linear, 1.0);
#endif
}
