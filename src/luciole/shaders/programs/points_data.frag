#version 330 core
// Points in the data targets (debug_surface.frag's layout): world position and draw item,
// the camera-facing normal, the point's index. Fragments outside the shape, or whose alpha
// (colour, sprite, opacity) is 0, are not there.
#include "point_shape"

uniform float u_opacity;
uniform float u_item;             // draw-item index of this draw (after the meshes')
uniform vec3 u_toward_camera;     // world-space unit vector back along the view axis
#ifdef SPRITE
uniform sampler2D u_sprite;
#endif

in vec4 v_color;
in vec2 v_point_coord;
in vec3 v_world_position;
flat in float v_index;

layout(location = 0) out vec4 f_position;
layout(location = 1) out vec4 f_normal;
layout(location = 2) out vec4 f_uv;

void main() {
    if (!inside_point_shape(v_point_coord)) {
        discard;
    }
    float alpha = v_color.a * u_opacity;
#ifdef SPRITE
    alpha *= texture(u_sprite, vec2(v_point_coord.x, 1.0 - v_point_coord.y)).a;
#endif
    if (alpha <= 0.0) {
        discard;
    }
    f_position = vec4(v_world_position, u_item);
    f_normal = vec4(u_toward_camera, v_index + 1.0);  // w: 0 off surfaces
    f_uv = vec4(v_point_coord.x, 1.0 - v_point_coord.y, 0.0, 1.0);
}
