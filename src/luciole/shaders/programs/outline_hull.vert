#version 330 core
// The inverted hull: the welded mesh, each vertex pushed out along its smoothed normal.
#include "outline_extrude"

in vec3 a_position;       // object space, one vertex per distinct position
in vec3 a_smooth_normal;  // mean of the distinct normals of the vertices at this position

uniform mat4 u_model;            // object -> world
uniform mat3 u_normal_matrix;    // inverse transpose of u_model's upper 3x3
uniform mat4 u_view_projection;  // world -> clip
uniform vec2 u_viewport;         // pixels
uniform float u_width;           // pixels

void main() {
    vec4 world_position = u_model * vec4(a_position, 1.0);
    vec3 world_normal = normalize(u_normal_matrix * a_smooth_normal);
    vec4 clip_position = u_view_projection * world_position;
    vec4 clip_normal = u_view_projection * vec4(world_normal, 0.0);
    gl_Position = extrude_clip_position(clip_position, clip_normal, u_width, u_viewport);
}
