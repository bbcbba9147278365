// The fragment's cluster: its screen tile (from gl_FragCoord) times its depth slice, and where
// the cluster's ranged lights are (luciole.render.clusters builds the lists every frame).
// u_clustered is false when the lists would not be shorter than looping over every light:
// a uniform, so switching never recompiles. No grid size or list length is compiled in.
// A cluster's lists are copies of its lights' records, stored after the records themselves
// in the data texture, so reading a listed light costs no more than reading any light.
// Clusters need the data texture: with the uniform block, light_loop loops over everything.
#ifdef LIGHTS_IN_TEXTURE
uniform bool u_clustered;
uniform int u_global_point_count;      // the first lights of each kind reach every fragment
uniform int u_global_spot_count;       // (all of them without clusters)
uniform usampler2D u_cluster_cells;    // RGBA32UI: first record slot, point count, spot count
uniform float u_cluster_tile_scale;    // 1 / tile size in pixels
uniform ivec3 u_cluster_dims;          // tiles across, tiles up, depth slices
uniform vec4 u_cluster_depth_plane;    // view depth = dot(xyz, world position) + w
uniform vec2 u_cluster_depth_map;      // slice = floor(f(depth) * x + y)
uniform bool u_cluster_log_depth;      // f = log (perspective), else the identity

struct Cluster {
    int first;  // record slot of the cluster's first listed light: its points, then spots
    int point_count;
    int spot_count;
};

Cluster find_cluster(vec3 surfel_position) {
    if (!u_clustered) {
        return Cluster(0, 0, 0);
    }
    float depth = dot(u_cluster_depth_plane.xyz, surfel_position) + u_cluster_depth_plane.w;
    float mapped = u_cluster_log_depth ? log(max(depth, 1e-30)) : depth;
    int slice = int(floor(mapped * u_cluster_depth_map.x + u_cluster_depth_map.y));
    if (slice < 0 || slice >= u_cluster_dims.z) {
        return Cluster(0, 0, 0);  // nearer or farther than any clustered light reaches
    }
    // gl_FragCoord is a pixel centre (k + 0.5): never within rounding of a tile boundary.
    ivec2 tile = min(ivec2(gl_FragCoord.xy * u_cluster_tile_scale), u_cluster_dims.xy - 1);
    uvec4 cell = texelFetch(u_cluster_cells, ivec2(tile.x, tile.y + slice * u_cluster_dims.y), 0);
    return Cluster(int(cell.x), int(cell.y), int(cell.z));
}

// The record slot of a fragment's k-th light of a kind: the kind's global lights first
// (records from first_global on), then its cluster's (copies from first_listed on).
int light_slot(int k, int first_global, int global_count, int first_listed) {
    return k < global_count ? first_global + k : first_listed + (k - global_count);
}
#endif
