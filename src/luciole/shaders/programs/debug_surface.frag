#version 330 core
// Debug targets: the exact world position and normal the lit programs shade, plus which
// draw item covers each pixel (float32 targets, read back to shade on the CPU).
#include "surface_varyings_fs"

uniform float u_item_index;

layout(location = 0) out vec4 f_position;
layout(location = 1) out vec4 f_normal;

void main() {
    f_position = vec4(v_world_position, u_item_index);
    f_normal = vec4(surfel_normal_world(), 1.0);
}
