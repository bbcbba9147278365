#version 330 core
// Post pass: distance fog or the underwater look on the image, from the depth buffer.
#include "linear_depth"
#include "fog_equations"

uniform sampler2D u_color;  // the image so far (RGBA8)
uniform sampler2D u_depth;  // window depth in [0, 1]; 1 = background
uniform vec2 u_viewport;    // pixels

uniform int u_mode;         // FOG_LINEAR, FOG_EXP, FOG_EXP2 or FOG_UNDERWATER
uniform vec3 u_fog_color;
uniform float u_fog_near;
uniform float u_fog_far;
uniform float u_density;
uniform bool u_fog_background;
uniform vec3 u_absorption;
uniform vec3 u_scatter_color;

uniform float u_camera_near;
uniform float u_camera_far;
uniform bool u_perspective;
uniform vec2 u_inverse_focal;

out vec4 f_color;

void main() {
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    vec4 source = texelFetch(u_color, pixel, 0);
    float depth = texelFetch(u_depth, pixel, 0).r;
    bool background = depth >= 1.0;
    float z = linearize_depth(depth, u_camera_near, u_camera_far, u_perspective);
    vec3 color;
    if (u_mode == FOG_UNDERWATER) {
        vec2 ndc = gl_FragCoord.xy / u_viewport * 2.0 - 1.0;
        float distance = z * view_ray_scale(ndc, u_inverse_focal, u_perspective);
        color = background ? u_scatter_color
                           : underwater_color(source.rgb, distance, u_absorption,
                                              u_scatter_color, u_density);
    } else if (background) {
        color = u_fog_background ? u_fog_color : source.rgb;
    } else {
        float kept = fog_factor(z, u_mode, u_fog_near, u_fog_far, u_density);
        color = mix(u_fog_color, source.rgb, kept);
    }
#ifdef HDR_OUTPUT
    // tone mapped afterwards; a fogged background covers the clear colour laid under it
    bool covered = background && (u_fog_background || u_mode == FOG_UNDERWATER);
    f_color = vec4(max(color, 0.0), covered ? 1.0 : source.a);
#else
    f_color = vec4(clamp(color, 0.0, 1.0), source.a);
#endif
}
