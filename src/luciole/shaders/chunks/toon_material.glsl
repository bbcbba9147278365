// Toon material (luciole.ToonMaterial), linear RGB. MAX_TOON_BANDS is defined by the program
// spec from luciole.materials_stylized.MAX_TOON_BANDS. Needs: texture_sampling.
struct ToonMaterial {
    vec3 color;                         // Kd: lit colour, times the diffuse band level
    vec3 ambient;                       // Ka
    vec3 specular;                      // Ks of the banded highlight (black: none)
    float shininess;                    // already max(shininess, 1e-4)
    float specular_threshold;           // highlight where pow(R.V, s) > threshold
    int band_count;
    float thresholds[MAX_TOON_BANDS];   // strictly decreasing, in [0, 1]
    float levels[MAX_TOON_BANDS];       // diffuse level where N.L > thresholds[i]
    float shadow_level;                 // level where N.L is at or below every threshold
    bool use_ramp;                      // the ramp texture replaces the bands
};
uniform ToonMaterial u_toon;
uniform sampler2D u_toon_ramp;          // row lookup: u = max(N.L, 0), v = 0.5
uniform TextureMapping u_toon_ramp_mapping;
