// The fragment's output: opaque, or with BLENDED (opacity below 1) premultiplied by its
// alpha for "over" blending (GL blend function ONE, ONE_MINUS_SRC_ALPHA), so that
// out = alpha * colour + (1 - alpha) * behind.
#ifdef BLENDED
uniform float u_opacity;
#endif

// The lit colour as the target stores it: clamped to [0, 1], or with HDR_OUTPUT (a frame
// tone mapped afterwards) kept non-negative and within half-float range.
vec3 clamp_lit(vec3 color) {
#ifdef HDR_OUTPUT
    return clamp(color, 0.0, 65504.0);
#else
    return clamp(color, 0.0, 1.0);
#endif
}

vec4 surface_output(vec3 clamped_color, float alpha) {
#if defined(SHADOW_MASK_WRITE)
    // the mask pass (shadow_sampling): the factors, not a colour
#if SHADOW_MASK_TARGETS > 1
    f_shadow_mask1 = shadow_mask_out[1];
#endif
#if SHADOW_MASK_TARGETS > 2
    f_shadow_mask2 = shadow_mask_out[2];
#endif
#if SHADOW_MASK_TARGETS > 3
    f_shadow_mask3 = shadow_mask_out[3];
#endif
    return shadow_mask_out[0];
#elif defined(BLENDED)
    float a = alpha * u_opacity;
    return vec4(clamped_color * a, a);
#else
    return vec4(clamped_color, 1.0);
#endif
}
