// Morph targets and skinning in the vertex stage (luciole.reference.skinning):
//   p = p0 + sum_t m_t dP_t,  n = n0 + sum_t m_t dN_t          (USE_MORPH_TARGETS)
//   S = sum_k w_k J_{j_k},    p' = S p,  n' = mat3(S) n         (USE_SKINNING)
// in the mesh's geometry space, before the model matrix. Joint matrices and morph deltas
// live in float data textures (gl/deformation.py lays them out), read with texelFetch.
#ifdef USE_MORPH_TARGETS
#define MAX_MORPH_TARGETS 32
uniform sampler2D u_morph_deltas;  // RGBA32F: target t's position deltas in rows
                                   // [2t R, (2t + 1) R), its normal deltas after them
uniform int u_morph_count;         // targets with a weight (the first ones)
uniform int u_morph_width;         // texels per row
uniform int u_morph_rows;          // R: rows per target and kind
uniform float u_morph_weights[MAX_MORPH_TARGETS];

vec3 morph_delta(int target, int kind, int vertex) {
    int row = (2 * target + kind) * u_morph_rows + vertex / u_morph_width;
    return texelFetch(u_morph_deltas, ivec2(vertex % u_morph_width, row), 0).xyz;
}

void morph_vertex(inout vec3 position, inout vec3 normal) {
    for (int t = 0; t < u_morph_count; ++t) {
        float weight = u_morph_weights[t];
        position += weight * morph_delta(t, 0, gl_VertexID);
        normal += weight * morph_delta(t, 1, gl_VertexID);
    }
}
#endif

#ifdef USE_SKINNING
in vec4 a_joints;   // joint indices (whole numbers stored as floats)
in vec4 a_weights;  // their weights

uniform sampler2D u_joint_matrices;  // RGBA32F: joint j's matrix columns at (0..3, j)

mat4 joint_matrix(float joint) {
    int row = int(joint + 0.5);
    return mat4(texelFetch(u_joint_matrices, ivec2(0, row), 0),
                texelFetch(u_joint_matrices, ivec2(1, row), 0),
                texelFetch(u_joint_matrices, ivec2(2, row), 0),
                texelFetch(u_joint_matrices, ivec2(3, row), 0));
}

mat4 skin_matrix() {
    return a_weights.x * joint_matrix(a_joints.x) + a_weights.y * joint_matrix(a_joints.y)
         + a_weights.z * joint_matrix(a_joints.z) + a_weights.w * joint_matrix(a_joints.w);
}
#endif
