// The diameter in pixels of a point of size `size`. Screen sizes are pixels already; world
// sizes are projected: size * P[1][1] * (viewport height / 2) / clip.w, which is the
// perspective size at view depth clip.w and, for an orthographic camera (clip.w = 1),
// size * height / (top - bottom).
#ifdef WORLD_SIZE
uniform float u_world_to_pixels;  // P[1][1] * viewport height / 2
#endif

float point_diameter_px(float size, float clip_w) {
#ifdef WORLD_SIZE
    return size * u_world_to_pixels / clip_w;
#else
    return size;
#endif
}
