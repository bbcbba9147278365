// A material's specular map: its linear RGB multiplies Ks. Needs: texture_sampling.
uniform sampler2D u_specular_map;
uniform TextureMapping u_specular_mapping;

vec3 specular_map_texel(vec2 uv) {
    return sample_texture(u_specular_map, u_specular_mapping, uv).rgb;
}
