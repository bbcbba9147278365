// Fragment stage inputs matching surface_varyings_vs.
in vec3 v_world_position;
in vec3 v_world_normal;
in vec2 v_uv;
flat in float v_item;  // index of the draw item (debug targets, screen outlines)
flat in float v_instance;  // index of the instance within its batch
#ifdef USE_UV1
in vec2 v_uv1;  // the second texture coordinates, read by textures whose uv_set is 1
#endif
#ifdef USE_VERTEX_COLORS
in vec4 v_color;  // the interpolated vertex colour, linear RGBA: multiplies the base colour
#endif

// The interpolated normal, renormalized; back faces see the flipped normal so open
// surfaces (a plane seen from below) are lit on the side the camera sees.
vec3 surfel_normal_world() {
    vec3 n = normalize(v_world_normal);
    return gl_FrontFacing ? n : -n;
}
