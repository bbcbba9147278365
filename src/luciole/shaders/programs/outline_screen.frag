#version 330 core
// Screen outlines, last pass: paint every pixel within an outlined object's reach.
//   silhouette: p is not object a (nor its instance), is not clearly nearer than a pixel q of a
//               (z_q < z_p (1 + depth_threshold): contact lines count), |p - q| <= width(a);
//   inner edge: q of a is an edge pixel, |p - q| <= (width(a) - 1) / 2 and p is not in
//               front of q (z_p >= z_q (1 - depth_threshold)).
// The nearest such q gives the colour, and its depth (so fog treats the line like its object).
#include "outline_buffers"

uniform sampler2D u_color;        // the image so far
uniform sampler2D u_depth;        // window depth of the image so far
uniform sampler2D u_edges;        // r = 1 on inner-edge pixels
uniform int u_radius;             // ceil(largest width)
uniform float u_depth_threshold;

layout(location = 0) out vec4 f_color;
layout(location = 1) out vec4 f_depth;  // r = window depth, for the fog pass

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec4 s_p = texelFetch(u_surface_depth_id, p, 0);
    float z_p = linear_depth(s_p);
    float best_z = FAR_AWAY;
    vec3 best_color = vec3(0.0);
    float best_depth = 1.0;
    float reach = float(u_radius);
    for (int dy = -u_radius; dy <= u_radius; ++dy) {
        for (int dx = -u_radius; dx <= u_radius; ++dx) {
            float d2 = float(dx * dx + dy * dy);
            ivec2 q = p + ivec2(dx, dy);
            if (d2 > reach * reach || !inside_image(q)) {
                continue;
            }
            vec4 s_q = texelFetch(u_surface_depth_id, q, 0);
            int id_q = object_id(s_q);
            if (id_q == 0) {
                continue;
            }
            vec4 entry = outline_entry(id_q);
            float width = entry.a;
            float z_q = s_q.x;
            if (width <= 0.0 || z_q >= best_z) {
                continue;
            }
            bool hit = !same_surface(s_q, s_p) && z_q < z_p * (1.0 + u_depth_threshold)
                       && d2 <= width * width;
            float inner = 0.5 * (width - 1.0);
            if (!hit && inner >= 0.0 && d2 <= inner * inner
                && z_p >= z_q * (1.0 - u_depth_threshold)) {
                hit = texelFetch(u_edges, q, 0).r > 0.5;
            }
            if (hit) {
                best_z = z_q;
                best_color = entry.rgb;
                best_depth = s_q.z;
            }
        }
    }
    vec4 source = texelFetch(u_color, p, 0);
    if (best_z < FAR_AWAY) {
        f_color = vec4(clamp(best_color, 0.0, 1.0), 1.0);  // covers the pixel
        f_depth = vec4(best_depth, 0.0, 0.0, 1.0);
    } else {
        f_color = source;
        f_depth = vec4(texelFetch(u_depth, p, 0).r, 0.0, 0.0, 1.0);
    }
}
