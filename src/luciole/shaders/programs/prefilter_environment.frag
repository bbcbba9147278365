#version 330 core
// One level of a prefiltered environment cube, drawn into one GL face: the GGX-weighted
// mean of the source around each texel's direction (Karis 2013, N = V = R), estimated from
// Hammersley-distributed half vectors; each sample reads the source's mipmap whose texel
// covers the sample's share of the lobe (filtered importance sampling, Krivanek and Colbert
// 2008), so few samples give a smooth result. Reference:
// luciole.reference.environment.prefiltered_radiance.
#include "standard_brdf"

uniform samplerCube u_source;    // with mipmaps
uniform int u_face;              // GL slot: +X, -X, +Y, -Y, +Z, -Z
uniform float u_size;            // this level's edge, texels
uniform float u_source_size;     // the source's level-0 edge, texels
uniform float u_roughness;       // this level's roughness (0: the source itself)
uniform float u_base_lod;        // source level read at roughness 0
uniform int u_sample_count;

out vec4 f_color;

// The GL direction through window position st in [-1, 1]^2 of a cube face (the GL
// specification's face table, inverted).
vec3 cube_slot_direction(int face, vec2 st) {
    float s = st.x;
    float t = st.y;
    if (face == 0) return vec3(1.0, -t, -s);
    if (face == 1) return vec3(-1.0, -t, s);
    if (face == 2) return vec3(s, 1.0, t);
    if (face == 3) return vec3(s, -1.0, -t);
    if (face == 4) return vec3(s, -t, 1.0);
    return vec3(-s, -t, -1.0);
}

float radical_inverse(uint bits) {
    bits = (bits << 16u) | (bits >> 16u);
    bits = ((bits & 0x55555555u) << 1u) | ((bits & 0xAAAAAAAAu) >> 1u);
    bits = ((bits & 0x33333333u) << 2u) | ((bits & 0xCCCCCCCCu) >> 2u);
    bits = ((bits & 0x0F0F0F0Fu) << 4u) | ((bits & 0xF0F0F0F0u) >> 4u);
    bits = ((bits & 0x00FF00FFu) << 8u) | ((bits & 0xFF00FF00u) >> 8u);
    return float(bits) * 2.3283064365386963e-10;
}

// luciole's world direction <-> the GL lookup direction (x flipped, cube_sampling.glsl)
vec3 flip_x(vec3 d) {
    return vec3(-d.x, d.yz);
}

void main() {
    vec3 slot_direction = cube_slot_direction(u_face, gl_FragCoord.xy / u_size * 2.0 - 1.0);
    if (u_roughness <= 0.0) {
        f_color = vec4(textureLod(u_source, slot_direction, u_base_lod).rgb, 1.0);
        return;
    }
    vec3 n = normalize(flip_x(slot_direction));  // world space, N = V = R
    float r = max(u_roughness, 0.03);
    float alpha = r * r;
    vec3 up = abs(n.z) < 0.999 ? vec3(0.0, 0.0, 1.0) : vec3(1.0, 0.0, 0.0);
    vec3 tangent_x = normalize(cross(up, n));
    vec3 tangent_y = cross(n, tangent_x);
    float texel_solid_angle = 4.0 * PI / (6.0 * u_source_size * u_source_size);
    vec3 sum = vec3(0.0);
    float weight = 0.0;
    for (int i = 0; i < u_sample_count; ++i) {
        float u = float(i) / float(u_sample_count);
        float v = radical_inverse(uint(i));
        float phi = 2.0 * PI * u;
        float cos_theta = sqrt((1.0 - v) / (1.0 + (alpha * alpha - 1.0) * v));
        float sin_theta = sqrt(1.0 - cos_theta * cos_theta);
        vec3 h = tangent_x * (sin_theta * cos(phi)) + tangent_y * (sin_theta * sin(phi))
                 + n * cos_theta;
        vec3 l = 2.0 * dot(n, h) * h - n;
        float n_dot_l = dot(n, l);
        if (n_dot_l > 0.0) {
            float pdf = distribution_ggx(cos_theta, alpha) * 0.25;  // D N.H / (4 V.H), V = N
            float sample_solid_angle = 1.0 / (float(u_sample_count) * pdf + 1e-4);
            float lod = max(0.5 * log2(sample_solid_angle / texel_solid_angle) + 1.0, 0.0);
            sum += textureLod(u_source, flip_x(l), lod).rgb * n_dot_l;
            weight += n_dot_l;
        }
    }
    f_color = vec4(sum / max(weight, 1e-8), 1.0);
}
