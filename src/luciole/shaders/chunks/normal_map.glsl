// Tangent-space normal map, OpenGL / glTF convention: a texel c in [0, 1] holds the normal
// n = 2c - 1 with red along T = dP/du, green along B = dP/dv and blue along N; normal_scale
// scales x and y. Reference: luciole.reference.surface.perturbed_normal.
// Needs: surface_varyings_fs, tangent_frame_fs, texture_sampling.
uniform sampler2D u_normal_map;           // linear (sRGB normal maps are refused)
uniform TextureMapping u_normal_mapping;
uniform float u_normal_scale;

// The shading normal (world space, unit): the map's normal in the interpolated frame (the
// vectors are not renormalized first, as MikkTSpace prescribes), flipped on back faces.
vec3 normal_mapped_normal_world(vec2 uv) {
    vec3 n = sample_texture(u_normal_map, u_normal_mapping, uv).xyz * 2.0 - 1.0;
    n.xy *= u_normal_scale;
    vec3 mapped = normalize(n.x * v_world_tangent + n.y * v_world_bitangent
                            + n.z * v_world_normal);
    return gl_FrontFacing ? mapped : -mapped;
}
