// View-space depth z (distance along the view axis, > 0, scene units) from window depth in
// [0, 1], for OpenGL projections (clip z in [-1, 1]); reference: luciole.reference.fog.
float linearize_depth(float depth, float near, float far, bool perspective) {
    if (perspective) {
        float z_ndc = 2.0 * depth - 1.0;
        return 2.0 * near * far / (far + near - z_ndc * (far - near));
    }
    return near + depth * (far - near);
}

// Ray length per unit of view depth through the pixel at ndc (symmetric frustum):
// inverse_focal = (1 / P[0][0], 1 / P[1][1]).
float view_ray_scale(vec2 ndc, vec2 inverse_focal, bool perspective) {
    if (!perspective) {
        return 1.0;
    }
    return length(vec3(ndc * inverse_focal, 1.0));
}
