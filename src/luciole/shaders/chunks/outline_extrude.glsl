// Inverted-hull extrusion in clip space by a constant width in pixels.
// The screen-space direction of the normal at a vertex is the derivative of the projected
// position along it, d/dt [(clip.xy + t n.xy) / (clip.w + t n.w)] at t = 0, scaled by w^2:
// (n.xy w - clip.xy n.w), measured in pixels (times viewport / 2). The vertex moves by
// width pixels that way; multiplying the NDC offset by w undoes the perspective division.
// Reference: luciole.reference.outline.extrude_clip_position.
vec4 extrude_clip_position(vec4 clip_position, vec4 clip_normal, float width_px,
                           vec2 viewport) {
    vec2 direction = (clip_normal.xy * clip_position.w - clip_position.xy * clip_normal.w)
                     * viewport;
    float length_px = length(direction);
    if (length_px <= 0.0) {
        return clip_position;  // the normal points straight at the camera: an inner vertex
    }
    vec2 offset_ndc = direction / length_px * width_px * 2.0 / viewport;
    return vec4(clip_position.xy + offset_ndc * clip_position.w, clip_position.zw);
}
