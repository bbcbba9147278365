// Screen outlines: reading the per-frame surface buffers and the per-object outline table.
// Reference: luciole.reference.outline.

uniform sampler2D u_surface_normal;    // xyz: view-space unit normal
uniform sampler2D u_surface_depth_id;  // x: linear depth z, y: object id (0 background),
                                       // z: window depth, w: instance + 1
uniform sampler2D u_outline_table;     // object id -> (colour rgb, width px); 256 per row

const float FAR_AWAY = 1e30;           // the depth of the background

bool inside_image(ivec2 pixel) {
    ivec2 size = textureSize(u_surface_depth_id, 0);
    return all(greaterThanEqual(pixel, ivec2(0))) && all(lessThan(pixel, size));
}

int object_id(vec4 depth_id) {
    return int(depth_id.y + 0.5);
}

// Whether two pixels show the same surface: one object and, for an InstancedMesh, one
// instance (touching instances are outlined apart, like separate meshes).
bool same_surface(vec4 a, vec4 b) {
    return object_id(a) == object_id(b) && a.w == b.w;
}

float linear_depth(vec4 depth_id) {
    return object_id(depth_id) > 0 ? depth_id.x : FAR_AWAY;
}

vec4 outline_entry(int id) {
    return texelFetch(u_outline_table, ivec2(id % 256, id / 256), 0);
}
