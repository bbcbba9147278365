#version 330 core
// The skybox: the scene's background CubeTexture along each pixel's view ray (world space).
#include "cube_sampling"

uniform samplerCube u_skybox;
uniform mat4 u_inverse_view_projection;  // clip -> world
uniform vec2 u_viewport;                  // pixels

out vec4 f_color;

void main() {
    vec2 ndc = gl_FragCoord.xy / u_viewport * 2.0 - 1.0;
    // The ray through the pixel from the near to the far plane: the view direction for
    // perspective and orthographic cameras alike.
    vec4 near_point = u_inverse_view_projection * vec4(ndc, -1.0, 1.0);
    vec4 far_point = u_inverse_view_projection * vec4(ndc, 1.0, 1.0);
    vec3 direction = far_point.xyz / far_point.w - near_point.xyz / near_point.w;
    f_color = vec4(sample_cube(u_skybox, direction).rgb, 1.0);
}
