#version 330 core
#include "surface_varyings_vs"

void main() {
    vec4 world_position = i_model * vec4(a_position, 1.0);
    v_world_position = world_position.xyz;
    v_world_normal = i_normal_matrix * a_normal;
    v_uv = a_uv;
    v_item = i_item;
    gl_Position = u_view_projection * world_position;
}
