#version 330 core
// Points are unlit: the colour (times the sprite) as it is, clamped as surfaces are, then
// written opaque, premultiplied for "over" (BLENDED) or premultiplied and added (ADDITIVE:
// blend ONE, ONE; alpha 0 leaves the target's alpha alone). With FOG (translucent and
// additive points, drawn after the fog pass fogged what is behind them) the fog of the
// point's own depth: "over" blends towards the fog colour, an added colour is attenuated.
#include "point_shape"
#if defined(SOFT) || defined(FOG)
#include "linear_depth"
uniform float u_camera_near;
uniform float u_camera_far;
uniform bool u_perspective;
uniform vec2 u_viewport;
#endif
#ifdef SOFT
uniform sampler2D u_scene_depth;  // a copy of the depth of what was drawn before
uniform float u_soft;             // fade distance, scene units (> 0)
#endif
#ifdef FOG
#include "fog_equations"
uniform int u_mode;  // FOG_LINEAR, FOG_EXP, FOG_EXP2 or FOG_UNDERWATER (fog.frag's)
uniform vec3 u_fog_color;
uniform float u_fog_near;
uniform float u_fog_far;
uniform float u_density;
uniform vec3 u_absorption;
uniform vec3 u_scatter_color;
uniform vec2 u_inverse_focal;

// The colour a point contributes through the fog between it and the camera.
vec3 fogged(vec3 rgb) {
    float z = linearize_depth(gl_FragCoord.z, u_camera_near, u_camera_far, u_perspective);
    if (u_mode == FOG_UNDERWATER) {
        vec2 ndc = gl_FragCoord.xy / u_viewport * 2.0 - 1.0;
        float distance = z * view_ray_scale(ndc, u_inverse_focal, u_perspective);
#ifdef ADDITIVE
        return underwater_color(rgb, distance, u_absorption, vec3(0.0), u_density);
#else
        return underwater_color(rgb, distance, u_absorption, u_scatter_color, u_density);
#endif
    }
    float kept = fog_factor(z, u_mode, u_fog_near, u_fog_far, u_density);
#ifdef ADDITIVE
    return rgb * kept;
#else
    return mix(u_fog_color, rgb, kept);
#endif
}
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
#ifdef FOG
    rgb = fogged(rgb);
#endif
#if defined(ADDITIVE)
    f_color = vec4(rgb * alpha, 0.0);
#elif defined(BLENDED)
    f_color = vec4(rgb * alpha, alpha);
#else
    f_color = vec4(rgb, 1.0);
#endif
}
