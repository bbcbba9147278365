// Phong material coefficients (linear RGB).
struct PhongMaterial {
    vec3 ambient;
    vec3 diffuse;
    vec3 specular;
    float shininess;  // already max(shininess, 1e-4) on the CPU: pow(0, 0) is undefined
};
uniform PhongMaterial u_material;
