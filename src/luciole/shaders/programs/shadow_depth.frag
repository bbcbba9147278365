#version 330 core
// Spot and point maps (DISTANCE_DEPTH) store the distance to the light over the map's far
// distance, so a bias in world units means the same at every distance; directional maps
// keep the orthographic depth, which is already linear.
in vec3 v_world_position;

#ifdef DISTANCE_DEPTH
uniform vec3 u_light_position;  // world space
uniform float u_depth_scale;    // the far distance: a stored 1.0
#endif

void main() {
#ifdef DISTANCE_DEPTH
    gl_FragDepth = length(v_world_position - u_light_position) / u_depth_scale;
#else
    gl_FragDepth = gl_FragCoord.z;
#endif
}
