// Looking up a luciole CubeTexture by world direction. The faces are stored for a lookup
// with x flipped (gl/cube_texture_cache.py): GL cube maps are a left-handed set, and the
// flip makes each face appear upright and unmirrored along its axis in luciole's
// right-handed world (three.js flips x the same way). Reference: luciole.reference.cube.
vec4 sample_cube(samplerCube cube, vec3 direction) {
    return texture(cube, vec3(-direction.x, direction.yz));
}
