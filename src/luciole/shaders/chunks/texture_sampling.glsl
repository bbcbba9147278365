// Sampling a luciole Texture through its mapping (uniform values from gl/texture_cache.py).
// st = uv * uv_scale + uv_offset is the texture-space coordinate before wrapping.
// Wrap modes: repeat and clamp-to-edge are the GL texture's own; mirrored repeat is folded
// here (moderngl only exposes repeat / clamp-to-edge flags; the fold 1 - |mod(st, 2) - 1|
// with clamp-to-edge reads exactly what GL_MIRRORED_REPEAT reads); clamp-to-border textures
// are stored with a one-texel ring of the border colour, which texel_transform maps st into.
struct TextureMapping {
    vec4 uv_transform;     // xy: uv_scale, zw: uv_offset
    vec4 texel_transform;  // xy: scale, zw: offset from st to the stored image's coordinates
    int mirror;            // 1: mirrored repeat
};

vec2 texture_coordinates(TextureMapping mapping, vec2 st) {
    if (mapping.mirror != 0) {
        st = 1.0 - abs(mod(st, 2.0) - 1.0);
    }
    return st * mapping.texel_transform.xy + mapping.texel_transform.zw;
}

// Filtered sample, linear RGBA (sRGB textures are decoded by the GL before filtering).
// The mipmap level comes from the derivatives of the unfolded coordinates, so mirror folds
// do not select a wrong level. Call in uniform control flow, before any discard.
vec4 sample_texture(sampler2D image, TextureMapping mapping, vec2 uv) {
    vec2 st = uv * mapping.uv_transform.xy + mapping.uv_transform.zw;
    vec2 scale = mapping.texel_transform.xy;
    return textureGrad(image, texture_coordinates(mapping, st), dFdx(st) * scale,
                       dFdy(st) * scale);
}

// The base level only, usable anywhere (no derivatives): for lookup tables such as ramps.
vec4 sample_texture_base_level(sampler2D image, TextureMapping mapping, vec2 uv) {
    vec2 st = uv * mapping.uv_transform.xy + mapping.uv_transform.zw;
    return textureLod(image, texture_coordinates(mapping, st), 0.0);
}
