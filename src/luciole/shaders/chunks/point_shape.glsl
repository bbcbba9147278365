// A point's coverage inside its square: the square itself, or with CIRCLE the inscribed
// disc (fragment centres farther than half the diameter from the point's centre are cut).
// `coord` is gl_PointCoord's convention: (0, 0) the top-left corner, (1, 1) the bottom-right.
bool inside_point_shape(vec2 coord) {
#ifdef CIRCLE
    vec2 from_centre = coord - vec2(0.5);
    return dot(from_centre, from_centre) <= 0.25;
#else
    return true;
#endif
}
