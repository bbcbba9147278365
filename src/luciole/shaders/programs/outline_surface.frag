#version 330 core
// Screen outlines, first pass: what the edge search needs about the visible surface.
#include "surface_varyings_fs"

uniform mat4 u_view;         // world -> view (rigid)

layout(location = 0) out vec4 f_normal;    // view-space unit normal, the side seen
layout(location = 1) out vec4 f_depth_id;  // linear depth z, object id, window depth, instance + 1

void main() {
    vec3 view_normal = normalize(mat3(u_view) * surfel_normal_world());
    float z = -(u_view * vec4(v_world_position, 1.0)).z;
    f_normal = vec4(view_normal, 0.0);
    // object id (0 is the background); the instance tells touching instances apart
    f_depth_id = vec4(z, v_item + 1.0, gl_FragCoord.z, v_instance + 1.0);
}
