#version 330 core
// Debug targets: the exact world position, normal and uv the lit programs shade, plus
// which draw item covers each pixel (float32 targets, read back to shade on the CPU).
#include "surface_varyings_fs"
#ifdef ALPHA_CUTOUT
#include "texture_sampling"
#include "diffuse_map"
#endif

layout(location = 0) out vec4 f_position;
layout(location = 1) out vec4 f_normal;
layout(location = 2) out vec4 f_uv;

void main() {
#ifdef ALPHA_CUTOUT
    diffuse_map_texel(v_uv);  // discards the texels the lit programs cut out
#endif
    f_position = vec4(v_world_position, v_item);
    f_normal = vec4(surfel_normal_world(), v_instance + 1.0);  // w: 0 off surfaces
    f_uv = vec4(v_uv, 0.0, 1.0);
}
