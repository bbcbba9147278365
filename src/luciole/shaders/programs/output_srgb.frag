#version 330 core
// Output pass: the finished linear image (RGBA16F) encoded to sRGB for an 8-bit image.
#include "srgb"

uniform sampler2D u_color;

out vec4 f_color;

void main() {
    vec3 linear = texelFetch(u_color, ivec2(gl_FragCoord.xy), 0).rgb;
    f_color = vec4(linear_to_srgb(linear), 1.0);
}
