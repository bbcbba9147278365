#version 330 core
// Points: one vertex per point drawn as GL_POINTS, or with POINT_QUADS an instanced
// four-vertex triangle strip per point (world sizes, or sizes past the driver's point size
// limit) covering the same pixels: the square of the diameter centred on the projection.
// With DATA_OUTPUT (always quads) it also gives the world position of each corner on the
// camera-facing quad (the data outputs: luciole.render.surface_outputs).
#include "point_size"

uniform mat4 u_model_view_projection;  // local -> clip
uniform vec2 u_viewport;               // pixels
#ifdef POINT_QUADS
uniform float u_aspect;  // quad width / height: 1 for points, a Sprite's own
#endif

in vec3 a_position;  // local space
in vec4 a_color;     // linear RGBA
in float a_size;     // pixels or world units (WORLD_SIZE)

out vec4 v_color;
#ifdef POINT_QUADS
out vec2 v_point_coord;
#endif
#ifdef DATA_OUTPUT
uniform mat4 u_model;                    // local -> world
uniform mat4 u_inverse_view_projection;  // clip -> world (homogeneous)
out vec3 v_world_position;  // on the quad, which faces the camera (view-space z constant)
flat out float v_index;     // the point's index in the draw
#endif

void main() {
    vec4 clip = u_model_view_projection * vec4(a_position, 1.0);
    float diameter = point_diameter_px(a_size, clip.w);
    v_color = a_color;
#ifdef POINT_QUADS
    // strip order (0, 0), (1, 0), (0, 1), (1, 1); y up in the window, down in point coords
    vec2 corner = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1));
    v_point_coord = vec2(corner.x, 1.0 - corner.y);
    vec2 offset = (corner - 0.5) * vec2(diameter * u_aspect, diameter) * (2.0 / u_viewport) * clip.w;
    clip.xy += offset;
#ifdef DATA_OUTPUT
    // the offset is a direction (w = 0): no loss of precision along the view axis
    v_world_position = (u_model * vec4(a_position, 1.0)).xyz
                     + (u_inverse_view_projection * vec4(offset, 0.0, 0.0)).xyz;
    v_index = float(gl_InstanceID);
#endif
#else
    gl_PointSize = diameter;
#endif
    gl_Position = clip;
}
