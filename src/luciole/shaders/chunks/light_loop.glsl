// Light reaching a surfel from every light of the scene, summed per Phong term; the
// material's coefficients multiply the sums afterwards (Ka*sum + Kd*sum + Ks*sum is the
// per-light formula factored, and saves nine multiplications per light and pixel).
// Records are sorted by kind (light_packing) and each kind has its own loop doing only its
// own work; the counts are uniforms, or compiled in for a few lights (LIGHT_COUNTS, below).
// A point or spot light adds nothing from its range on (distance >= range).
//
// The two storages loop differently, each the fastest way for the frames that use it:
// * uniform block (a few hundred lights, not clustered): every fragment loops over every
//   light, with the range test folded into the attenuation (no branch);
// * data texture (more lights, or cluster lists this frame): a fragment's lights of a kind
//   are the kind's global ones, then its cluster's list (cluster_lookup), and each loop first
//   skips, in a tight inner loop, the lights out of range. A SIMD driver such as llvmpipe runs
//   both sides of every branch but leaves a loop as soon as no fragment of the batch needs
//   another pass: out-of-range lights then cost a range test, not a shading.
// LIGHT_MATERIAL names the material struct, light_response() its per-light weights, so one
// loop serves every lit material. With SHADOWS (a frame with shadow maps) a light's
// diffuse and specular terms are scaled by its shadow factor (shadow_sampling), never its
// ambient term; without it the loop is exactly the unshadowed one. Only the kinds with a
// shadowed light this frame (SHADOWED_DIRECTIONAL_LIGHTS, _POINT_, _SPOT_) look shadows up:
// a CPU driver such as llvmpipe runs both sides of a branch, so a per-light test would make
// every light pay for the lookup.
// The web page writes the loops marked `@unroll` out for its light counts (web/unroll.py):
// SwiftShader, unlike llvmpipe, does not unroll even a loop of constant bounds.
// Needs: light_record, attenuation, cone_factor, cluster_lookup, shadow_record,
// shadow_sampling, light_response and a light_response().
#ifndef LIGHT_MATERIAL
#define LIGHT_MATERIAL PhongMaterial
#endif

// With LIGHT_COUNTS (a few lights in the uniform block: luciole.gl.light_store) the counts
// are compiled in, so the compiler unrolls the loops, reads the records at constant offsets
// and drops the loop of a kind with no light: llvmpipe runs one masked pass of every loop,
// even an empty one, and gathers records read at a loop index.
#ifdef LIGHT_COUNTS
#define DIRECTIONAL_LOOP_COUNT LIGHT_DIRECTIONAL_COUNT
#define POINT_LOOP_COUNT LIGHT_POINT_COUNT
#define SPOT_LOOP_COUNT LIGHT_SPOT_COUNT
#else
#define DIRECTIONAL_LOOP_COUNT u_directional_count
#define POINT_LOOP_COUNT u_point_count
#define SPOT_LOOP_COUNT u_spot_count
#endif
// Whether record i casts a shadow: with compiled counts the CPU passes the set of shadowed
// records (bit i: record i), so after unrolling only those look their shadow up; otherwise
// every light of a shadowed kind does (and finds shadow_first < 0 if it casts none).
#ifdef SHADOWED_LIGHT_MASK
#define LIGHT_CASTS(i) (((SHADOWED_LIGHT_MASK >> (i)) & 1) != 0)
#else
#define LIGHT_CASTS(i) true
#endif
// The screen-space shadow mask's channel of record i (shadow_sampling), -1: none: a masked
// light's factor is read, never looked up (a fallback lookup in a branch or a 0-or-1 loop
// would cost the lookup anyway: llvmpipe runs both sides of a branch, and a loop's body
// once even for no iteration).
// SHADOW_MASK_RECORDS: the records of channels 0-15 (-1: unused), compared as integers so
// that the channel folds to a constant once the loops are unrolled.
#ifdef SHADOW_MASK_RECORDS
const int SHADOW_MASK_RECORD[16] = int[](SHADOW_MASK_RECORDS);
#define SHADOW_CHANNEL_OF4(i, c) ((i) == SHADOW_MASK_RECORD[c] ? (c) \
    : (i) == SHADOW_MASK_RECORD[(c) + 1] ? (c) + 1 : (i) == SHADOW_MASK_RECORD[(c) + 2] ? (c) + 2 \
    : (i) == SHADOW_MASK_RECORD[(c) + 3] ? (c) + 3 : -1)
#define SHADOW_CHANNEL(i) (SHADOW_CHANNEL_OF4(i, 0) >= 0 ? SHADOW_CHANNEL_OF4(i, 0) \
    : SHADOW_CHANNEL_OF4(i, 4) >= 0 ? SHADOW_CHANNEL_OF4(i, 4) \
    : SHADOW_CHANNEL_OF4(i, 8) >= 0 ? SHADOW_CHANNEL_OF4(i, 8) : SHADOW_CHANNEL_OF4(i, 12))
#else
#define SHADOW_CHANNEL(i) -1
#endif

// `shadow` (1 without SHADOWS) is the light's shadow factor; a material defining
// SHADOWED_RESPONSE takes it into its response (toon bands of the shadowed light), the others
// have their diffuse and specular weights scaled by it.
void add_light(inout LightSums sums, Light light, LIGHT_MATERIAL material, vec3 surfel_normal,
               vec3 surfel_to_light, vec3 surfel_to_camera, float falloff, float lit,
               float shadow) {
#if defined(SHADOWS) && defined(SHADOWED_RESPONSE)
    LightResponse response = shadowed_light_response(material, surfel_normal, surfel_to_light,
                                                     surfel_to_camera, shadow);
#else
    LightResponse response = light_response(material, surfel_normal, surfel_to_light,
                                            surfel_to_camera);
#ifdef SHADOWS
    lit *= shadow;
#endif
#endif
    sums.ambient += falloff * light.ambient;
    sums.diffuse += lit * response.diffuse * light.diffuse;
    sums.specular += (lit * response.specular) * light.specular;
}

// A point light `offset` (surfel to light, world space) away; `in_range` 0 or 1.
void add_point_light(inout LightSums sums, Light light, LIGHT_MATERIAL material,
                     vec3 surfel_normal, vec3 surfel_to_camera, vec3 offset,
                     float distance_squared, float in_range, bool casts, int channel) {
    float distance_to_light = sqrt(distance_squared);
    float falloff = in_range * attenuation(distance_to_light, light.constant, light.linear,
                                           light.quadratic);
    vec3 surfel_to_light = offset / distance_to_light;
    float shadow = 1.0;
#ifdef SHADOWED_POINT_LIGHTS
    if (casts && shadow_from_mask(channel)) {
        shadow = shadow_mask_value(channel);
    } else if (casts) {
        shadow = shadow_to_mask(channel, point_shadow(light, light.position - offset,
                                                      surfel_normal, surfel_to_light));
    }
#endif
    add_light(sums, light, material, surfel_normal, surfel_to_light, surfel_to_camera, falloff,
              falloff, shadow);
}

void add_spot_light(inout LightSums sums, Light light, LIGHT_MATERIAL material,
                    vec3 surfel_normal, vec3 surfel_to_camera, vec3 offset,
                    float distance_squared, float in_range, bool casts, int channel) {
    float distance_to_light = sqrt(distance_squared);
    vec3 surfel_to_light = offset / distance_to_light;
    float falloff = in_range * attenuation(distance_to_light, light.constant, light.linear,
                                           light.quadratic);
    float lit = falloff * cone_factor(dot(surfel_to_light, light.spot_axis), light.cone_scale,
                                      light.cone_bias);
    float shadow = 1.0;
#ifdef SHADOWED_SPOT_LIGHTS
    if (casts && shadow_from_mask(channel)) {
        shadow = shadow_mask_value(channel);
    } else if (casts) {
        shadow = shadow_to_mask(channel, point_shadow(light, light.position - offset,
                                                      surfel_normal, surfel_to_light));
    }
#endif
    add_light(sums, light, material, surfel_normal, surfel_to_light, surfel_to_camera, falloff,
              lit, shadow);
}

void add_directional_lights(inout LightSums sums, LIGHT_MATERIAL material,
                            vec3 surfel_position, vec3 surfel_normal, vec3 surfel_to_camera) {
    // @unroll DIRECTIONAL_LOOP_COUNT
    for (int i = 0; i < DIRECTIONAL_LOOP_COUNT; ++i) {
        Light light = fetch_light(i);  // position.xyz is the unit vector to the light
        float shadow = 1.0;
#ifdef SHADOWED_DIRECTIONAL_LIGHTS
        if (LIGHT_CASTS(i) && shadow_from_mask(SHADOW_CHANNEL(i))) {
            shadow = shadow_mask_value(SHADOW_CHANNEL(i));
        } else if (LIGHT_CASTS(i)) {
            shadow = shadow_to_mask(SHADOW_CHANNEL(i),
                                    directional_shadow(light, surfel_position, surfel_normal,
                                                       light.position.xyz));
        }
#endif
        add_light(sums, light, material, surfel_normal, light.position.xyz, surfel_to_camera,
                  1.0, 1.0, shadow);
    }
}

#ifdef LIGHTS_IN_TEXTURE
// Advances k to the next of the fragment's `total` lights of a kind whose range holds the
// surfel and returns true, or false past the last; `offset` is surfel to light.
bool next_in_range(inout int k, int total, int first_global, int global_count,
                   int first_listed, vec3 surfel_position, out int slot,
                   out vec4 position_range, out vec3 offset, out float distance_squared) {
    slot = 0;
    position_range = vec4(0.0);
    offset = vec3(0.0);
    distance_squared = 0.0;
    while (k < total) {
        slot = light_slot(k, first_global, global_count, first_listed);
        ++k;
        position_range = light_position_range(slot);
        offset = position_range.xyz - surfel_position;
        distance_squared = dot(offset, offset);
        if (distance_squared < position_range.w * position_range.w) {
            return true;
        }
    }
    return false;
}

LightSums gather_lights(LIGHT_MATERIAL material, vec3 surfel_position, vec3 surfel_normal,
                        vec3 surfel_to_camera) {
    LightSums sums = LightSums(vec3(0.0), vec3(0.0), vec3(0.0));
#ifdef SHADOWS
    shadow_fragment_setup(surfel_position);
#endif
    add_directional_lights(sums, material, surfel_position, surfel_normal, surfel_to_camera);
    int first_point = u_directional_count;
    int first_spot = first_point + u_point_count;
    Cluster cluster = find_cluster(surfel_position);
    int slot;
    vec4 position_range;
    vec3 offset;
    float distance_squared;
    int k = 0;
    int point_total = u_global_point_count + cluster.point_count;
    while (next_in_range(k, point_total, first_point, u_global_point_count, cluster.first,
                         surfel_position, slot, position_range, offset, distance_squared)) {
        Light light = fetch_light_rest(slot, position_range);
        add_point_light(sums, light, material, surfel_normal, surfel_to_camera,
                        offset, distance_squared, 1.0, true, -1);
    }
    k = 0;
    int spot_total = u_global_spot_count + cluster.spot_count;
    int first_listed_spot = cluster.first + cluster.point_count;
    while (next_in_range(k, spot_total, first_spot, u_global_spot_count, first_listed_spot,
                         surfel_position, slot, position_range, offset, distance_squared)) {
        Light light = fetch_light_rest(slot, position_range);
        add_spot_light(sums, light, material, surfel_normal, surfel_to_camera,
                       offset, distance_squared, 1.0, true, -1);
    }
    return sums;
}
#else
LightSums gather_lights(LIGHT_MATERIAL material, vec3 surfel_position, vec3 surfel_normal,
                        vec3 surfel_to_camera) {
    LightSums sums = LightSums(vec3(0.0), vec3(0.0), vec3(0.0));
#ifdef SHADOWS
    shadow_fragment_setup(surfel_position);
#endif
    add_directional_lights(sums, material, surfel_position, surfel_normal, surfel_to_camera);
    int first_point = DIRECTIONAL_LOOP_COUNT;
    int first_spot = first_point + POINT_LOOP_COUNT;
    // @unroll POINT_LOOP_COUNT
    for (int i = first_point; i < first_spot; ++i) {
        Light light = fetch_light(i);
        vec3 offset = light.position - surfel_position;
        float distance_squared = dot(offset, offset);
        float in_range = float(distance_squared < light.range * light.range);
        add_point_light(sums, light, material, surfel_normal, surfel_to_camera, offset,
                        distance_squared, in_range, LIGHT_CASTS(i), SHADOW_CHANNEL(i));
    }
    // @unroll SPOT_LOOP_COUNT
    for (int i = first_spot; i < first_spot + SPOT_LOOP_COUNT; ++i) {
        Light light = fetch_light(i);
        vec3 offset = light.position - surfel_position;
        float distance_squared = dot(offset, offset);
        float in_range = float(distance_squared < light.range * light.range);
        add_spot_light(sums, light, material, surfel_normal, surfel_to_camera, offset,
                       distance_squared, in_range, LIGHT_CASTS(i), SHADOW_CHANNEL(i));
    }
    return sums;
}
#endif
