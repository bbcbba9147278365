// Vertex stage of every lit program: world-space position and normal, uv.
in vec3 a_position;
in vec3 a_normal;
in vec2 a_uv;

uniform mat4 u_model;            // object -> world
uniform mat3 u_normal_matrix;    // inverse transpose of u_model's upper 3x3
uniform mat4 u_view_projection;  // world -> clip

out vec3 v_world_position;
out vec3 v_world_normal;
out vec2 v_uv;
