#version 330 core
// Points are unlit: the colour (times the sprite) as it is, clamped as surfaces are, then
// written opaque, premultiplied for "over" (BLENDED) or premultiplied and added (ADDITIVE:
// blend ONE, ONE; alpha 0 leaves the target's alpha alone).
#include "point_shape"
#ifdef SOFT
#include "linear_depth"
uniform sampler2D u_scene_depth;  // a copy of the depth of what was drawn before
uniform float u_soft;             // fade distance, scene units (> 0)
uniform float u_camera_near;
uniform float u_camera_far;
uniform bool u_perspective;
uniform vec2 u_viewport;
#endif

uniform float u_opacity;
#ifdef SPRITE
uniform sampler2D u_sprite;  // row 0 of the image at v = 1: sampled at (x, 1 - y)
#endif

in vec4 v_color;
#ifdef POINT_QUADS
in vec2 v_point_coord;
#endif

out vec4 f_color;

void main() {
#ifdef POINT_QUADS
    vec2 coord = v_point_coord;
#else
    vec2 coord = gl_PointCoord;
#endif
    if (!inside_point_shape(coord)) {
        discard;
    }
    vec4 color = v_color;
#ifdef SPRITE
    color *= texture(u_sprite, vec2(coord.x, 1.0 - coord.y));
#endif
    vec3 rgb = clamp(color.rgb, 0.0, 1.0);
    float alpha = color.a * u_opacity;
#ifdef SOFT
    // soft particles: fade with the view-depth gap to the surface behind the fragment
    float behind = texture(u_scene_depth, gl_FragCoord.xy / u_viewport).r;
    float gap = linearize_depth(behind, u_camera_near, u_camera_far, u_perspective)
              - linearize_depth(gl_FragCoord.z, u_camera_near, u_camera_far, u_perspective);
    alpha *= clamp(gap / u_soft, 0.0, 1.0);
#endif
#if defined(ADDITIVE)
    f_color = vec4(rgb * alpha, 0.0);
#elif defined(BLENDED)
    f_color = vec4(rgb * alpha, alpha);
#else
    f_color = vec4(rgb, 1.0);
#endif
}
