// A material's diffuse map and its alpha cut-out. Needs: texture_sampling.
uniform sampler2D u_diffuse_map;          // linear RGBA
uniform TextureMapping u_diffuse_mapping;
uniform float u_alpha_cutoff;             // texels with alpha below it are discarded; -1: none

// The diffuse map's texel at uv; discards the fragment below the cut-out threshold.
vec4 diffuse_map_texel(vec2 uv) {
    vec4 texel = sample_texture(u_diffuse_map, u_diffuse_mapping, uv);
    if (texel.a < u_alpha_cutoff) {
        discard;
    }
    return texel;
}
