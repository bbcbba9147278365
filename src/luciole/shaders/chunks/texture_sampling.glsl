// Sampling a luciole Texture through its mapping (uniform values from gl/texture_cache.py).
// st = R(uv_rotation) (uv * uv_scale) + uv_offset is the texture-space coordinate before
// wrapping (R turns counter-clockwise; without a rotation the sum is computed as it always
// was, so unrotated textures sample exactly the same texels).
// Wrap modes: repeat and clamp-to-edge are the GL texture's own; mirrored repeat is folded
// here (moderngl only exposes repeat / clamp-to-edge flags; the fold 1 - |mod(st, 2) - 1|
// with clamp-to-edge reads exactly what GL_MIRRORED_REPEAT reads); clamp-to-border textures
// are stored with a one-texel ring of the border colour, which texel_transform maps st into.
struct TextureMapping {
    vec4 uv_transform;     // xy: uv_scale, zw: uv_offset
    vec2 uv_rotation;      // cos and sin of the rotation
    vec4 texel_transform;  // xy: scale, zw: offset from st to the stored image's coordinates
    ivec2 mirror;          // per axis, 1: mirrored repeat
    int uv_set;            // 1: read at the second texture coordinates (where there are any)
};

// The surface's coordinates this texture reads: v_uv1 for uv set 1 when the program has
// them (USE_UV1: the geometry has a second set), else the ones given.
vec2 texture_uv(TextureMapping mapping, vec2 uv) {
#ifdef USE_UV1
    return mapping.uv_set == 1 ? v_uv1 : uv;
#else
    return uv;
#endif
}

vec2 texture_coordinates(TextureMapping mapping, vec2 st) {
    if (mapping.mirror.x != 0 || mapping.mirror.y != 0) {
        vec2 folded = 1.0 - abs(mod(st, 2.0) - 1.0);
        st = vec2(mapping.mirror.x != 0 ? folded.x : st.x, mapping.mirror.y != 0 ? folded.y : st.y);
    }
    return st * mapping.texel_transform.xy + mapping.texel_transform.zw;
}

vec2 texture_st(TextureMapping mapping, vec2 uv) {
    if (mapping.uv_rotation.y == 0.0 && mapping.uv_rotation.x == 1.0) {
        return uv * mapping.uv_transform.xy + mapping.uv_transform.zw;
    }
    vec2 scaled = uv * mapping.uv_transform.xy;
    vec2 c = mapping.uv_rotation;
    return vec2(c.x * scaled.x - c.y * scaled.y, c.y * scaled.x + c.x * scaled.y)
        + mapping.uv_transform.zw;
}

// Filtered sample, linear RGBA (sRGB textures are decoded by the GL before filtering).
// The mipmap level comes from the derivatives of the unfolded coordinates, so mirror folds
// do not select a wrong level. Call in uniform control flow, before any discard.
vec4 sample_texture(sampler2D image, TextureMapping mapping, vec2 uv) {
    vec2 st = texture_st(mapping, texture_uv(mapping, uv));
    vec2 scale = mapping.texel_transform.xy;
    return textureGrad(image, texture_coordinates(mapping, st), dFdx(st) * scale,
                       dFdy(st) * scale);
}

// The base level only, usable anywhere (no derivatives): for lookup tables such as ramps.
vec4 sample_texture_base_level(sampler2D image, TextureMapping mapping, vec2 uv) {
    vec2 st = texture_st(mapping, uv);
    return textureLod(image, texture_coordinates(mapping, st), 0.0);
}
