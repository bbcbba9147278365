// Vertex stage of every surface program (lit, debug targets, screen outlines): world-space
// position and normal, uv, and the draw item. Meshes are drawn instanced: the model and
// normal matrices and the item index are per-instance attributes (luciole.render.batching).
// INSTANCE_UNIFORMS: a batch drawn one instance a draw (render.batching.drawn_apart), its
// instance record in uniforms: a CPU driver such as llvmpipe fetches a per-instance
// attribute again for every vertex, a uniform once a draw.
in vec3 a_position;
in vec3 a_normal;
in vec2 a_uv;

#ifdef INSTANCE_UNIFORMS
uniform mat4 i_model;
uniform mat3 i_normal_matrix;
uniform float i_item;
#else
in mat4 i_model;          // per instance: object -> world
in mat3 i_normal_matrix;  // per instance: inverse transpose of i_model's upper 3x3
in float i_item;          // per instance: index of the draw item in the frame
#endif

#if defined(MATERIAL_PER_INSTANCE) && defined(INSTANCE_UNIFORMS)
#error "MATERIAL_PER_INSTANCE and INSTANCE_UNIFORMS: a batch drawn apart sets u_material"
#endif
#ifdef MATERIAL_PER_INSTANCE
// Per instance: the Phong coefficients of the instance's material (batches across materials
// and InstancedMesh colours; luciole.render.batching.material_row), passed on unchanged.
in vec3 i_ambient;
in vec3 i_diffuse;
in vec4 i_specular_shininess;
flat out vec3 v_ambient;
flat out vec3 v_diffuse;
flat out vec4 v_specular_shininess;
#endif

uniform mat4 u_view_projection;  // world -> clip
uniform float u_instance_base;  // the first instance of the run drawn (an InstancedMesh's blocks)

out vec3 v_world_position;
out vec3 v_world_normal;
out vec2 v_uv;
flat out float v_item;
flat out float v_instance;  // the instance of an InstancedMesh ("instance" output)

#ifdef USE_UV1
in vec2 a_uv1;  // the second texture coordinates (Geometry.uvs1)

out vec2 v_uv1;
#endif

#ifdef USE_VERTEX_COLORS
in vec4 a_color;  // linear RGBA vertex colour (Geometry.colors)

out vec4 v_color;
#endif

#ifdef USE_NORMAL_MAP
in vec4 a_tangent;  // T = dP/du and the handedness w: B = w * cross(N, T) (Geometry.tangents)

out vec3 v_world_tangent;
out vec3 v_world_bitangent;
#endif
