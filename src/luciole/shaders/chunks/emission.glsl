// Emitted light, added after lighting and before the clamp: emissive * E, with E the emissive
// map's linear RGB (USE_EMISSIVE_MAP) or 1. Needs: texture_sampling.
uniform vec3 u_emissive;  // linear RGB
#ifdef USE_EMISSIVE_MAP
uniform sampler2D u_emissive_map;
uniform TextureMapping u_emissive_mapping;
#endif

vec3 emitted_light(vec2 uv) {
#ifdef USE_EMISSIVE_MAP
    return u_emissive * sample_texture(u_emissive_map, u_emissive_mapping, uv).rgb;
#else
    return u_emissive;
#endif
}
