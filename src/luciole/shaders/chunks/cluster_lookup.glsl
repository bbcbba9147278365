// The fragment's cluster: its screen tile (from gl_FragCoord) times its depth slice, and the
// cluster's list of ranged lights (luciole.gl.clusters builds the lists every frame).
// u_clustered is false when the lists would not be shorter than looping over every light:
// a uniform, so switching never recompiles. No grid size or list length is compiled in.
uniform bool u_clustered;
uniform int u_global_point_count;      // with clusters: the first point and spot lights of each
uniform int u_global_spot_count;       // kind reach every fragment; the rest come from its list
uniform usampler2D u_cluster_cells;    // RGBA32UI: first list index, point count, spot count
uniform usampler2D u_cluster_indices;  // R32UI: light record indices, u_cluster_index_width a row
uniform int u_cluster_index_width;
uniform int u_cluster_tile_size;       // pixels
uniform ivec3 u_cluster_dims;          // tiles across, tiles up, depth slices
uniform vec4 u_cluster_depth_plane;    // view depth = dot(xyz, world position) + w
uniform vec2 u_cluster_depth_map;      // slice = floor(f(depth) * x + y)
uniform bool u_cluster_log_depth;      // f = log (perspective), else the identity

struct Cluster {
    int first;  // the cluster's first entry in the index list: its points, then its spots
    int point_count;
    int spot_count;
};

Cluster find_cluster(vec3 surfel_position) {
    float depth = dot(u_cluster_depth_plane.xyz, surfel_position) + u_cluster_depth_plane.w;
    float mapped = u_cluster_log_depth ? log(max(depth, 1e-30)) : depth;
    int slice = int(floor(mapped * u_cluster_depth_map.x + u_cluster_depth_map.y));
    if (slice < 0 || slice >= u_cluster_dims.z) {
        return Cluster(0, 0, 0);  // nearer or farther than any clustered light reaches
    }
    ivec2 tile = min(ivec2(gl_FragCoord.xy) / u_cluster_tile_size, u_cluster_dims.xy - 1);
    uvec4 cell = texelFetch(u_cluster_cells, ivec2(tile.x, tile.y + slice * u_cluster_dims.y), 0);
    return Cluster(int(cell.x), int(cell.y), int(cell.z));
}

int cluster_light(int entry) {
    ivec2 texel = ivec2(entry % u_cluster_index_width, entry / u_cluster_index_width);
    return int(texelFetch(u_cluster_indices, texel, 0).r);
}
