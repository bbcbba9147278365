#version 330 core
// Screen outlines, second pass: mark the near-side pixels of inner edges of outlined objects
// (creases and depth ridges; silhouettes are found by the composite pass itself).
#include "outline_buffers"

uniform float u_depth_threshold;  // relative ridge of the inverse depth
uniform float u_crease_cos;       // cos(crease angle)

out vec4 f_edge;  // r = 1 on an edge

// One axis through q: creases with either neighbour, inverse-depth ridge across both.
bool edge_along(ivec2 q, ivec2 step_, vec4 s_q, vec3 n_q) {
    float z_q = s_q.x;
    ivec2 l = q - step_;
    ivec2 r = q + step_;
    bool l_in = inside_image(l);
    bool r_in = inside_image(r);
    vec4 s_l = l_in ? texelFetch(u_surface_depth_id, l, 0) : vec4(0.0);
    vec4 s_r = r_in ? texelFetch(u_surface_depth_id, r, 0) : vec4(0.0);
    bool same_l = l_in && same_surface(s_l, s_q);
    bool same_r = r_in && same_surface(s_r, s_q);
    if (same_l && z_q <= s_l.x
        && dot(n_q, texelFetch(u_surface_normal, l, 0).xyz) < u_crease_cos) {
        return true;
    }
    if (same_r && z_q <= s_r.x
        && dot(n_q, texelFetch(u_surface_normal, r, 0).xyz) < u_crease_cos) {
        return true;
    }
    if (same_l && same_r) {
        float w_q = 1.0 / z_q;
        float ridge = 2.0 * w_q - 1.0 / s_l.x - 1.0 / s_r.x;
        return ridge > u_depth_threshold * w_q;
    }
    return false;
}

void main() {
    ivec2 q = ivec2(gl_FragCoord.xy);
    vec4 s_q = texelFetch(u_surface_depth_id, q, 0);
    int id_q = object_id(s_q);
    bool edge = false;
    if (id_q > 0 && outline_entry(id_q).a > 0.0) {
        vec3 n_q = texelFetch(u_surface_normal, q, 0).xyz;
        edge = edge_along(q, ivec2(1, 0), s_q, n_q) || edge_along(q, ivec2(0, 1), s_q, n_q);
    }
    f_edge = vec4(edge ? 1.0 : 0.0, 0.0, 0.0, 1.0);
}
