#version 330 core
// The depth of shadow casters as a light sees them (the shadow pass, one map at a time).
in vec3 a_position;
in vec3 a_normal;  // read only by morph targets (the vertex stage's shared chunk)
#ifdef INSTANCE_UNIFORMS
uniform mat4 i_model;  // a caster drawn apart (render.batching.heavy_and_few)
#else
in mat4 i_model;  // per instance: object -> world
#endif
#include "vertex_deformation"

uniform mat4 u_light_view_projection;  // world -> the map's clip space

out vec3 v_world_position;

void main() {
    vec3 position = a_position;
#ifdef USE_MORPH_TARGETS
    vec3 normal = a_normal;
    morph_vertex(position, normal);
#endif
#ifdef USE_SKINNING
    position = (skin_matrix() * vec4(position, 1.0)).xyz;
#endif
    vec4 world_position = i_model * vec4(position, 1.0);
    v_world_position = world_position.xyz;
    gl_Position = u_light_view_projection * world_position;
}
