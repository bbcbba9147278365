#version 330 core
// Lines: each segment an instanced four-vertex strip, its two ends pushed apart across the
// projected segment by half the width in pixels (core profiles cap glLineWidth at 1).

uniform mat4 u_model_view_projection;  // local -> clip
uniform vec2 u_viewport;               // pixels
uniform float u_width;                 // pixels

in vec3 a_start;
in vec3 a_end;
in vec4 a_start_color;  // linear RGBA
in vec4 a_end_color;

out vec4 v_color;

void main() {
    vec4 clip_start = u_model_view_projection * vec4(a_start, 1.0);
    vec4 clip_end = u_model_view_projection * vec4(a_end, 1.0);
    vec2 window_start = clip_start.xy / clip_start.w * 0.5 * u_viewport;
    vec2 window_end = clip_end.xy / clip_end.w * 0.5 * u_viewport;
    vec2 along = window_end - window_start;
    along = length(along) > 0.0 ? normalize(along) : vec2(1.0, 0.0);
    vec2 across = vec2(-along.y, along.x);
    // strip order: (start, -), (start, +), (end, -), (end, +)
    bool at_end = (gl_VertexID & 2) != 0;
    float side = (gl_VertexID & 1) != 0 ? 1.0 : -1.0;
    vec4 clip = at_end ? clip_end : clip_start;
    clip.xy += across * side * (0.5 * u_width) * (2.0 / u_viewport) * clip.w;
    gl_Position = clip;
    v_color = at_end ? a_end_color : a_start_color;
}
