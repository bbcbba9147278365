// The metallic-roughness material (lc.StandardMaterial): its uniform, and the per-fragment
// surface the light loop reads (maps applied, colours derived once, not once per light).
struct StandardMaterial {
    vec3 base_color;          // linear RGB
    float metallic;           // [0, 1]
    float roughness;          // [0, 1], perceptual
    float occlusion_strength; // [0, 1]
};
uniform StandardMaterial u_material;

// What every light's response needs (reference: luciole.reference.standard).
struct StandardSurface {
    vec3 diffuse_color;   // c_diff = mix(base, 0, metallic)
    vec3 specular_color;  // F0 = mix(0.04, base, metallic)
    float alpha;          // max(roughness, 0.03)^2
};

StandardSurface standard_surface(vec3 base_color, float metallic, float roughness) {
    float r = max(roughness, 0.03);
    return StandardSurface(base_color * (1.0 - metallic), mix(vec3(0.04), base_color, metallic),
                           r * r);
}
