// Soft spot cone: 1 inside the inner cone, 0 outside the outer one, linear in cosine between.
// Equal cones (cos_inner == cos_outer) give the hard cut-off: 1 inside, 0 outside.
float spot_factor(float cos_theta, float cos_inner, float cos_outer) {
    float width = cos_inner - cos_outer;
    if (width <= 0.0) {
        return cos_theta >= cos_outer ? 1.0 : 0.0;
    }
    return clamp((cos_theta - cos_outer) / width, 0.0, 1.0);
}
