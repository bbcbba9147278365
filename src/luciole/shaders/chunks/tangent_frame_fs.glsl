// Fragment stage inputs of normal-mapped surfaces: the world-space tangent T = dP/du and
// bitangent B = dP/dv interpolated from the vertices (surface.vert with USE_NORMAL_MAP).
in vec3 v_world_tangent;
in vec3 v_world_bitangent;
