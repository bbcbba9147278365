#version 330 core
// The depth of shadow casters as a light sees them (the shadow pass, one map at a time).
in vec3 a_position;
in mat4 i_model;  // per instance: object -> world

uniform mat4 u_light_view_projection;  // world -> the map's clip space

out vec3 v_world_position;

void main() {
    vec4 world_position = i_model * vec4(a_position, 1.0);
    v_world_position = world_position.xyz;
    gl_Position = u_light_view_projection * world_position;
}
