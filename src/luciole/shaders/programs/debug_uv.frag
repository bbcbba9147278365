#version 330 core
// Debug target: the interpolated texture coordinates the textured programs sample at
// (float32 target, read back to sample textures on the CPU); alpha 1 marks covered pixels.
#include "surface_varyings_fs"

out vec4 f_uv;

void main() {
    f_uv = vec4(v_uv, 0.0, 1.0);
}
