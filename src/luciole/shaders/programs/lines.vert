#version 330 core
// Lines: each segment an instanced four-vertex strip, its two ends pushed apart across the
// projected segment by half the width in pixels (core profiles cap glLineWidth at 1). An end
// behind the near plane is first moved along the segment onto it (clip space, where the
// segment stays straight), so a segment crossing the plane draws its visible part only.
// With DATA_OUTPUT it also gives the world position of each corner (the data outputs).

uniform mat4 u_model_view_projection;  // local -> clip
uniform vec2 u_viewport;               // pixels
uniform float u_width;                 // pixels
#ifdef DATA_OUTPUT
uniform mat4 u_model;                    // local -> world
uniform mat4 u_inverse_view_projection;  // clip -> world (homogeneous)
out vec3 v_world_position;
flat out float v_index;  // the segment's index
#endif

in vec3 a_start;
in vec3 a_end;
in vec4 a_start_color;  // linear RGBA
in vec4 a_end_color;

out vec4 v_color;

void main() {
    vec4 clip_start = u_model_view_projection * vec4(a_start, 1.0);
    vec4 clip_end = u_model_view_projection * vec4(a_end, 1.0);
    vec4 start_color = a_start_color;
    vec4 end_color = a_end_color;
    vec3 start = a_start;
    vec3 end = a_end;
    // signed distances to the near plane (z = -w in clip space), >= 0 in front of it
    float start_near = clip_start.z + clip_start.w;
    float end_near = clip_end.z + clip_end.w;
    if (start_near < 0.0 && end_near < 0.0) {
        gl_Position = vec4(0.0, 0.0, 2.0, 1.0);  // wholly behind: outside the clip volume
        v_color = vec4(0.0);
#ifdef DATA_OUTPUT
        v_world_position = vec3(0.0);
        v_index = 0.0;
#endif
        return;
    }
    if (start_near < 0.0) {
        float t = start_near / (start_near - end_near);
        clip_start = mix(clip_start, clip_end, t);
        start_color = mix(start_color, end_color, t);
        start = mix(start, end, t);
    } else if (end_near < 0.0) {
        float t = end_near / (end_near - start_near);
        clip_end = mix(clip_end, clip_start, t);
        end_color = mix(end_color, start_color, t);
        end = mix(end, start, t);
    }
    vec2 window_start = clip_start.xy / clip_start.w * 0.5 * u_viewport;
    vec2 window_end = clip_end.xy / clip_end.w * 0.5 * u_viewport;
    vec2 along = window_end - window_start;
    along = length(along) > 0.0 ? normalize(along) : vec2(1.0, 0.0);
    vec2 across = vec2(-along.y, along.x);
    // strip order: (start, -), (start, +), (end, -), (end, +)
    bool at_end = (gl_VertexID & 2) != 0;
    float side = (gl_VertexID & 1) != 0 ? 1.0 : -1.0;
    vec4 clip = at_end ? clip_end : clip_start;
    vec2 offset = across * side * (0.5 * u_width) * (2.0 / u_viewport) * clip.w;
    clip.xy += offset;
    gl_Position = clip;
    v_color = at_end ? end_color : start_color;
#ifdef DATA_OUTPUT
    v_world_position = (u_model * vec4(at_end ? end : start, 1.0)).xyz
                     + (u_inverse_view_projection * vec4(offset, 0.0, 0.0)).xyz;
    v_index = float(gl_InstanceID);
#endif
}
