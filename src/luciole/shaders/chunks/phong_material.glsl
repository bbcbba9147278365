// Phong material coefficients (linear RGB).
struct PhongMaterial {
    vec3 ambient;
    vec3 diffuse;
    vec3 specular;
    float shininess;  // already max(shininess, 1e-4) on the CPU: pow(0, 0) is undefined
};
uniform PhongMaterial u_material;

#ifdef MATERIAL_PER_INSTANCE
// The instance's own coefficients (surface_varyings_vs), the same values u_material holds
// when the material is drawn on its own.
flat in vec3 v_ambient;
flat in vec3 v_diffuse;
flat in vec4 v_specular_shininess;
#endif

// The coefficients of this fragment's material.
PhongMaterial surfel_material() {
#ifdef MATERIAL_PER_INSTANCE
    return PhongMaterial(v_ambient, v_diffuse, v_specular_shininess.xyz, v_specular_shininess.w);
#else
    return u_material;
#endif
}
