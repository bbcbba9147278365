#version 330 core
#include "surface_varyings_vs"
#include "vertex_deformation"

void main() {
    vec3 position = a_position;
    vec3 normal = a_normal;
#ifdef USE_MORPH_TARGETS
    morph_vertex(position, normal);
#endif
#ifdef USE_SKINNING
    mat4 skin = skin_matrix();
    position = (skin * vec4(position, 1.0)).xyz;
    normal = mat3(skin) * normal;
#endif
    vec4 world_position = i_model * vec4(position, 1.0);
    v_world_position = world_position.xyz;
    v_world_normal = i_normal_matrix * normal;
    v_uv = a_uv;
    v_item = i_item;
    v_instance = u_instance_base + float(gl_InstanceID);
#ifdef MATERIAL_PER_INSTANCE
    v_ambient = i_ambient;
    v_diffuse = i_diffuse;
    v_specular_shininess = i_specular_shininess;
#endif
#ifdef USE_UV1
    v_uv1 = a_uv1;
#endif
#ifdef USE_VERTEX_COLORS
    v_color = a_color;
#endif
#ifdef USE_NORMAL_MAP
    // T and B are directions along the surface: they move with the model matrix (not its
    // inverse transpose), so a mirroring matrix turns B over as it should.
    mat3 model = mat3(i_model);
    vec3 tangent = a_tangent.xyz;
#ifdef USE_SKINNING
    tangent = mat3(skin) * tangent;
#endif
    v_world_tangent = model * tangent;
    v_world_bitangent = model * (a_tangent.w * cross(normal, tangent));
#endif
    gl_Position = u_view_projection * world_position;
}
