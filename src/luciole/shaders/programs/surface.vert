#version 330 core
#include "surface_varyings_vs"

void main() {
    vec4 world_position = i_model * vec4(a_position, 1.0);
    v_world_position = world_position.xyz;
    v_world_normal = i_normal_matrix * a_normal;
    v_uv = a_uv;
    v_item = i_item;
    v_instance = float(gl_InstanceID);
#ifdef MATERIAL_PER_INSTANCE
    v_ambient = i_ambient;
    v_diffuse = i_diffuse;
    v_specular_shininess = i_specular_shininess;
#endif
#ifdef USE_NORMAL_MAP
    // T and B are directions along the surface: they move with the model matrix (not its
    // inverse transpose), so a mirroring matrix turns B over as it should.
    mat3 model = mat3(i_model);
    v_world_tangent = model * a_tangent.xyz;
    v_world_bitangent = model * (a_tangent.w * cross(a_normal, a_tangent.xyz));
#endif
    gl_Position = u_view_projection * world_position;
}
