// What a material reflects of one light, before the light's colours: the diffuse weight
// (a colour, so a toon ramp can tint it) and the specular weight. Each lit material defines
// LightResponse light_response(LIGHT_MATERIAL material, vec3 surfel_normal,
//                              vec3 surfel_to_light, vec3 surfel_to_camera).
struct LightResponse {
    vec3 diffuse;
    float specular;
};

// The light reaching a surfel, summed per Phong term over every light (light_loop).
struct LightSums {
    vec3 ambient;   // sum of attenuation * La
    vec3 diffuse;   // sum of attenuation * cone * diffuse weight * Ld
    vec3 specular;  // sum of attenuation * cone * specular weight * Ls
};
