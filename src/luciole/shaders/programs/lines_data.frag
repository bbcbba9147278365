#version 330 core
// Lines in the data targets (debug_surface.frag's layout): world position and draw item,
// the camera-facing normal, the segment's index.

uniform float u_item;          // draw-item index of this node (after the meshes')
uniform vec3 u_toward_camera;  // world-space unit vector back along the view axis

in vec4 v_color;
in vec3 v_world_position;
flat in float v_index;

layout(location = 0) out vec4 f_position;
layout(location = 1) out vec4 f_normal;
layout(location = 2) out vec4 f_uv;

void main() {
    f_position = vec4(v_world_position, u_item);
    f_normal = vec4(u_toward_camera, v_index + 1.0);  // w: 0 off surfaces
    f_uv = vec4(0.0, 0.0, 0.0, 1.0);
}
