#version 330 core
// Output pass of HDR frames: the finished linear image (RGBA16F, unclamped) exposed, tone
// mapped, then encoded to sRGB (SRGB_OUTPUT) or kept linear, into an 8-bit image. The frame
// was cleared to alpha 0 and what is drawn covers it (alpha 1, or its blended coverage): the
// clear colour is laid under the uncovered part as it is, neither exposed nor tone mapped.
#include "tone_mapping"
#include "srgb"

uniform sampler2D u_color;
uniform float u_exposure_scale;  // 2^exposure
uniform vec3 u_background;       // the clear colour, linear, in [0, 1]

out vec4 f_color;

void main() {
    vec4 drawn = texelFetch(u_color, ivec2(gl_FragCoord.xy), 0);
    vec3 linear = exposed_tone_map(drawn.rgb, u_exposure_scale)
                  + (1.0 - clamp(drawn.a, 0.0, 1.0)) * u_background;
#ifdef SRGB_OUTPUT
    f_color = vec4(linear_to_srgb(linear), 1.0);
#else
    f_color = vec4(linear, 1.0);
#endif
}
