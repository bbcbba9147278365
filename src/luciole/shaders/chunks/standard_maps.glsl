// The data maps of a StandardMaterial (linear): metallic-roughness (glTF packing: green
// scales roughness, blue scales metallic) and occlusion (red; 1 + strength (ao - 1)).
// Needs: texture_sampling, standard_material.
#ifdef USE_METALLIC_ROUGHNESS_MAP
uniform sampler2D u_metallic_roughness_map;
uniform TextureMapping u_metallic_roughness_mapping;
#endif
#ifdef USE_OCCLUSION_MAP
uniform sampler2D u_occlusion_map;
uniform TextureMapping u_occlusion_mapping;
#endif

// (metallic, roughness) at uv.
vec2 metallic_roughness(vec2 uv) {
    vec2 values = vec2(u_material.metallic, u_material.roughness);
#ifdef USE_METALLIC_ROUGHNESS_MAP
    values *= sample_texture(u_metallic_roughness_map, u_metallic_roughness_mapping, uv).bg;
#endif
    return values;
}

float ambient_occlusion(vec2 uv) {
#ifdef USE_OCCLUSION_MAP
    float ao = sample_texture(u_occlusion_map, u_occlusion_mapping, uv).r;
    return 1.0 + u_material.occlusion_strength * (ao - 1.0);
#else
    return 1.0;
#endif
}
