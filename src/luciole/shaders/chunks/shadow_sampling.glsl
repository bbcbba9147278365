// Shadow-map lookups: how much of one light reaches a surfel, in [0, 1] (1: fully lit).
// The maps live in one depth atlas (luciole.gl.passes.shadow_maps); each light's record
// names its first view and view count (spot 1, point 6 cube faces, directional 1-4
// cascades), and each view record (shadow_record) its matrix, atlas rect, scales and biases.
// Biases are in texels: one texel is `texel_scale` world units (times the distance to the
// light for spot and point maps), so they mean the same at every scene scale.
// The filter: up to 16 Poisson taps (the Shadow's `samples`) rotated per pixel (interleaved gradient noise, a function of
// the pixel only, so frames are deterministic), each a bilinear 2x2 comparison; with
// SHADOW_PCSS, lights whose view has a light_size get a blocker search first and a radius
// from the blocker distance (Fernando 2005). Where the whole kernel falls inside a quarter
// of the pixel (the map's texels much smaller than the pixel: a distant receiver, a big
// map) the taps would only average within the pixel, so one bilinear comparison at the
// centre is taken instead: the tap count follows the texel footprint on screen
// (shadow_fragment_setup()).
// Needs: light_record, shadow_record. Empty unless SHADOWS is defined.
#ifdef SHADOWS
uniform sampler2DShadow u_shadow_atlas;   // comparison sampler: reference <= stored
uniform sampler2D u_shadow_atlas_depth;   // the same atlas, raw depth (PCSS blocker search)
uniform bool u_receive_shadow;            // the mesh's receive_shadow
uniform vec4 u_camera_depth_row;          // view depth = -(dot(row.xyz, p) + row.w)

const int SHADOW_TAPS = 16;

// The world size of the fragment's pixel on the surface (the shorter of its two sides),
// set by shadow_fragment_setup() once per fragment, where the control flow is uniform.
float shadow_pixel_world = 0.0;

// The screen-space shadow mask (luciole.gl.passes.shadow_mask): the shadow factors of up to
// sixteen still lights, one per channel, kept while the lights, the receivers and the camera
// are still. SHADOW_MASK_RECORDS lists the light record of each channel (-1: none;
// light_loop's SHADOW_CHANNEL(i) is a record's channel). With SHADOW_MASK_WRITE the program looks the
// masked lights up and outputs their factors (surface_output) instead of a colour; with
// SHADOW_MASK_READ it reads them from the mask (one fetch per fragment) and looks up only
// the other lights. With MSAA a pixel's samples may hold several surfaces' factors, each
// shaded at the pixel centre by its own fragment as this one is: the write pass stores,
// per sample, who wrote it (its triangle's number in the frame: the batch's first, plus
// the instance times the geometry's triangles, plus the triangle's index in the draw), and
// a fragment reads the first sample it wrote (sample 0 inside a surface, another at an
// edge). A fragment that wrote none is hidden at every sample: what it reads is never seen.
// Either way the factors it uses are its own lookups', bit for bit.
// SHADOW_MASK_SAMPLER: the multisample sampler type with MSAA, else the plain one, and
// SHADOW_MASK_PRIMITIVE the index of the triangle in the draw: defines from the CPU, as the
// web page's GLSL ES 3.00 has neither, nor these variants.
#if defined(SHADOW_MASK_READ) || defined(SHADOW_MASK_WRITE)
uniform uint u_shadow_mask_first;      // the batch's first triangle number in the frame
uniform uint u_shadow_mask_triangles;  // its geometry's triangles
// Who wrote a sample: its triangle's number, kept as the bits of a float (numbers start at
// 2^23, so that none is a denormal a driver could flush; the CPU keeps them below NaNs).
uint shadow_fragment_identity() {
    return u_shadow_mask_first + uint(v_instance) * u_shadow_mask_triangles
           + uint(SHADOW_MASK_PRIMITIVE);
}
#endif
// SHADOW_MASK_TARGETS float RGBA targets hold four lights each (channel c: target c / 4,
// component c % 4).
#ifdef SHADOW_MASK_READ
uniform SHADOW_MASK_SAMPLER u_shadow_mask;     // per sample: the factors of the surface there
#if SHADOW_MASK_TARGETS > 1
uniform SHADOW_MASK_SAMPLER u_shadow_mask1;
#endif
#if SHADOW_MASK_TARGETS > 2
uniform SHADOW_MASK_SAMPLER u_shadow_mask2;
#endif
#if SHADOW_MASK_TARGETS > 3
uniform SHADOW_MASK_SAMPLER u_shadow_mask3;
#endif
#if SHADOW_MASK_SAMPLES > 0
uniform SHADOW_MASK_SAMPLER u_shadow_mask_id;  // and who wrote them (one channel; MSAA only)
#endif
vec4 shadow_mask_texel[4] = vec4[](vec4(1.0), vec4(1.0), vec4(1.0), vec4(1.0));
#endif
#ifdef SHADOW_MASK_WRITE
vec4 shadow_mask_out[4] = vec4[](vec4(1.0), vec4(1.0), vec4(1.0), vec4(1.0));
#if SHADOW_MASK_TARGETS > 1
layout(location = 1) out vec4 f_shadow_mask1;
#endif
#if SHADOW_MASK_TARGETS > 2
layout(location = 2) out vec4 f_shadow_mask2;
#endif
#if SHADOW_MASK_TARGETS > 3
layout(location = 3) out vec4 f_shadow_mask3;
#endif
#if SHADOW_MASK_SAMPLES > 0
layout(location = SHADOW_MASK_TARGETS) out vec4 f_shadow_mask_id;
#endif
#endif

void shadow_fragment_setup(vec3 surfel_position) {
    shadow_pixel_world = min(length(dFdx(surfel_position)), length(dFdy(surfel_position)));
#ifdef SHADOW_MASK_READ
    ivec2 pixel = ivec2(gl_FragCoord.xy);
#if SHADOW_MASK_SAMPLES > 0
    // The first sample this fragment wrote (0 if none: it is hidden at every one). Every
    // sample's identity is read, without a loop: on a CPU driver a loop costs its
    // bookkeeping for every fragment, and an edge's fragments need the later samples.
    uint identity = shadow_fragment_identity();
    int chosen = 0;
    for (int s = SHADOW_MASK_SAMPLES - 1; s > 0; --s) {  // unrolled: a constant count
        chosen = floatBitsToUint(texelFetch(u_shadow_mask_id, pixel, s).r) == identity ? s
                                                                                   : chosen;
    }
    chosen = floatBitsToUint(texelFetch(u_shadow_mask_id, pixel, 0).r) == identity ? 0 : chosen;
#else
    int chosen = 0;
#endif
    shadow_mask_texel[0] = texelFetch(u_shadow_mask, pixel, chosen);
#if SHADOW_MASK_TARGETS > 1
    shadow_mask_texel[1] = texelFetch(u_shadow_mask1, pixel, chosen);
#endif
#if SHADOW_MASK_TARGETS > 2
    shadow_mask_texel[2] = texelFetch(u_shadow_mask2, pixel, chosen);
#endif
#if SHADOW_MASK_TARGETS > 3
    shadow_mask_texel[3] = texelFetch(u_shadow_mask3, pixel, chosen);
#endif
#endif
#if defined(SHADOW_MASK_WRITE) && SHADOW_MASK_SAMPLES > 0
    f_shadow_mask_id = vec4(uintBitsToFloat(shadow_fragment_identity()));
#endif
}

// Whether light record `channel`'s factor comes from the mask (a constant once unrolled).
bool shadow_from_mask(int channel) {
#ifdef SHADOW_MASK_READ
    return channel >= 0;
#else
    return false;
#endif
}

float shadow_mask_value(int channel) {
#ifdef SHADOW_MASK_READ
    return shadow_mask_texel[channel / 4][channel % 4];
#else
    return 1.0;
#endif
}

// The looked-up factor of a light, kept for the mask where it has a channel.
float shadow_to_mask(int channel, float shadow) {
#ifdef SHADOW_MASK_WRITE
    if (channel >= 0) {
        shadow_mask_out[channel / 4][channel % 4] = shadow;
    }
#endif
    return shadow;
}
// Any prefix of the disk is spread out: the first four taps are the outermost, one per
// quadrant (a shadow with fewer `samples` takes the first ones).
const vec2 POISSON_DISK[16] = vec2[](
    vec2(-0.94201624, -0.39906216), vec2(0.94558609, -0.76890725),
    vec2(0.97484398, 0.75648379), vec2(-0.81409955, 0.91437590),
    vec2(-0.09418410, -0.92938870), vec2(0.34495938, 0.29387760),
    vec2(-0.91588581, 0.45771432), vec2(-0.81544232, -0.87912464),
    vec2(-0.38277543, 0.27676845), vec2(-0.24188840, 0.99706507),
    vec2(0.44323325, -0.97511554), vec2(0.53742981, -0.47373420),
    vec2(-0.26496911, -0.41893023), vec2(0.79197514, 0.19090188),
    vec2(0.19984126, 0.78641367), vec2(0.14383161, -0.14100790));

// A pseudo-random number in [0, 1) per pixel (Jimenez's interleaved gradient noise).
float shadow_noise() {
    return fract(52.9829189 * fract(dot(gl_FragCoord.xy, vec2(0.06711056, 0.00583715))));
}

// A rotation by a pseudo-random angle in (-90, 90) degrees, from the rational parametrization
// of the circle (no sin or cos: they cost as much as several taps on a CPU driver); half a
// turn is enough, as the kernel rotated by 180 degrees serves as well.
mat2 shadow_kernel_rotation() {
    float u = 2.0 * shadow_noise() - 1.0;
    float q = 1.0 / (1.0 + u * u);
    float c = (1.0 - u * u) * q;
    float s = 2.0 * u * q;
    return mat2(c, s, -s, c);
}

// One texel of the view, in atlas uv (the atlas may be twice as wide as high).
vec2 shadow_texel(ShadowView view) {
    return vec2(view.texel_uv, view.texel_uv * view.rect.w / view.rect.z);
}

// The fraction of the view's `samples` taps (at most SHADOW_TAPS) within `radius` texels of
// `local` (the map's [0, 1] coordinates) whose stored depth is at least `reference`; taps
// stay inside the view's rect. Not `covered` (no caster texel within reach): 1, no tap. With `early_out`, pixels whose four outermost taps agree stop
// there (PCSS does not: its wide penumbrae would lose their inner gradient). `single`: one
// tap at the centre (a hard edge, or a kernel inside the pixel). The tap count is the loop's
// bound rather than a branch: a CPU driver runs both sides of a branch, but leaves a loop
// once no fragment of its batch needs another pass.
float shadow_pcf(ShadowView view, vec2 local, float reference, float radius, bool early_out,
                 bool single, bool covered) {
    vec2 texel = shadow_texel(view);
    vec2 low = view.rect.xy + 0.5 * texel;
    vec2 high = view.rect.xy + view.rect.zw - 0.5 * texel;
    vec2 centre = view.rect.xy + local * view.rect.zw;
    mat2 rotation = shadow_kernel_rotation();
    single = single || radius <= 0.0;  // a hard edge: every tap would read the same texel
    vec2 reach = single ? vec2(0.0) : radius * texel;
    int taps = !covered ? 0 : single ? 1 : int(view.samples);
    float lit = 0.0;
    for (int i = 0; i < taps; ++i) {
        vec2 uv = clamp(centre + rotation * POISSON_DISK[i] * reach, low, high);
        lit += texture(u_shadow_atlas, vec3(uv, reference));
        // The first four taps are the outermost, one per quadrant: when they agree, the
        // pixel is far from any edge (wholly lit or wholly shadowed), and the rest would
        // agree too. Most pixels stop here, which matters most on CPU drivers.
        if (early_out && i == 3 && taps > 4 && (lit == 0.0 || lit == 4.0)) {
            return lit * 0.25;
        }
    }
    return taps == 0 ? 1.0 : lit / float(taps);
}

#ifdef SHADOW_PCSS
// The filter radius in texels from the mean depth of the blockers found within `search`
// texels: w = light_size * (receiver - blocker) / blocker (perspective maps, world units)
// or (receiver - blocker) * light_size (directional: light_size is tan(angular size)).
// Returns -1 when no blocker is found.
float pcss_radius(ShadowView view, vec2 local, float reference, float receiver,
                  float texel_world, bool perspective, bool covered) {
    vec2 texel = shadow_texel(view);
    vec2 low = view.rect.xy + 0.5 * texel;
    vec2 high = view.rect.xy + view.rect.zw - 0.5 * texel;
    vec2 centre = view.rect.xy + local * view.rect.zw;
    float search = clamp(view.light_size / texel_world, view.radius, SHADOW_MAX_RADIUS);
    if (!perspective) {
        search = clamp(receiver * view.light_size / texel_world, view.radius,
                       SHADOW_MAX_RADIUS);
    }
    mat2 rotation = shadow_kernel_rotation();
    float blockers = 0.0;
    float depth_sum = 0.0;
    for (int i = 0; i < (covered ? SHADOW_TAPS : 0); ++i) {
        vec2 uv = clamp(centre + rotation * POISSON_DISK[i] * search * texel, low, high);
        float stored = texture(u_shadow_atlas_depth, uv).r;
        float blocking = float(stored < reference);
        blockers += blocking;
        depth_sum += blocking * stored;
    }
    if (blockers < 0.5) {
        return -1.0;
    }
    float blocker = depth_sum / blockers * view.depth_scale;  // world units
    float width = perspective ? view.light_size * (receiver - blocker) / max(blocker, 1e-6)
                              : (receiver - blocker) * view.light_size;
    return clamp(0.5 * width / texel_world, view.radius, SHADOW_MAX_RADIUS);
}
#endif

// The filtered lookup; 1 outside the map (nothing there was rendered into it) and outside
// the rect of its casters' texels widened by the filter's reach (shadow_coverage.py): there
// every tap would read the cleared far depth. The taps are skipped by a loop bound, not a
// branch: a CPU driver runs both sides of a branch, but leaves a loop once no fragment of
// its batch needs another pass.
float filtered_shadow(ShadowView view, vec2 local, float reference, float receiver,
                      float texel_world, bool perspective) {
    bool covered = all(greaterThanEqual(local, vec2(0.0))) && all(lessThanEqual(local, vec2(1.0)))
                   && reference < 1.0
                   && (view.caster_gate < 0.5
                       || (all(greaterThanEqual(local, view.caster_rect.xy))
                           && all(lessThanEqual(local, view.caster_rect.zw))));
    float radius = view.radius;
    bool early_out = true;
#ifdef SHADOW_PCSS
    if (view.light_size > 0.0) {
        radius = pcss_radius(view, local, reference, receiver, texel_world, perspective,
                             covered);
        early_out = false;
    }
    if (radius < 0.0) {
        return 1.0;
    }
#endif
    if (!covered) {
        return 1.0;
    }
    // The kernel's diameter in world units against the pixel's: within a quarter of it, the
    // taps' average and the centre's comparison differ only on a sliver of edge pixels.
    bool single = 8.0 * radius * texel_world <= shadow_pixel_world;
    return shadow_pcf(view, local, reference, radius, early_out, single, covered);
}

// sin and the capped tan of the angle between the normal and the direction to the light.
vec2 shadow_slope(vec3 surfel_normal, vec3 surfel_to_light) {
    float cos_theta = clamp(dot(surfel_normal, surfel_to_light), -1.0, 1.0);
    float sin_theta = sqrt(max(1.0 - cos_theta * cos_theta, 0.0));
    return vec2(sin_theta, min(sin_theta / max(abs(cos_theta), 0.1), 9.0));
}

// The depth bias in texels: the surface's depth changes by tan(theta) texels per texel, and
// the filter reaches radius + 1 texels (the bilinear footprint) from the centre (the form
// shadow-ref's ray-cast comparison settled on).
float shadow_bias(ShadowView view, vec2 slope) {
    return view.bias * (1.0 + slope.y) + (view.radius + 1.0) * slope.y;
}

// A spot map or one cube face: distance-to-light depth.
float perspective_shadow(int index, vec3 light_position, vec3 surfel_position,
                         vec3 surfel_normal, vec3 surfel_to_light) {
    ShadowView view = fetch_shadow_view(index);
    float texel_world = view.texel_scale * length(light_position - surfel_position);
    vec2 slope = shadow_slope(surfel_normal, surfel_to_light);
    vec3 lookup = surfel_position + surfel_normal * (view.normal_bias * texel_world * slope.x);
    vec4 clip = view.matrix * vec4(lookup, 1.0);
    vec2 local = clip.xy / clip.w * 0.5 + 0.5;
    float receiver = length(lookup - light_position);
    float reference = (receiver - shadow_bias(view, slope) * texel_world) / view.depth_scale;
    float in_front = float(clip.w > 0.0);
    return mix(1.0, filtered_shadow(view, local, reference, receiver, texel_world, true),
               in_front);
}

// The cube face whose axis is the major axis of `offset` (light to surfel): +X -X +Y -Y +Z -Z.
int cube_face(vec3 offset) {
    vec3 size = abs(offset);
    if (size.x >= size.y && size.x >= size.z) {
        return offset.x > 0.0 ? 0 : 1;
    }
    if (size.y >= size.z) {
        return offset.y > 0.0 ? 2 : 3;
    }
    return offset.z > 0.0 ? 4 : 5;
}

float point_shadow(Light light, vec3 surfel_position, vec3 surfel_normal,
                   vec3 surfel_to_light) {
    if (light.shadow_first < 0.0 || !u_receive_shadow) {
        return 1.0;
    }
    int first = int(light.shadow_first);
    int face = light.shadow_count > 1.5 ? cube_face(surfel_position - light.position) : 0;
    return perspective_shadow(first + face, light.position, surfel_position, surfel_normal,
                              surfel_to_light);
}

// One directional cascade: orthographic depth, constant texel size.
float cascade_shadow(ShadowView view, vec3 surfel_position, vec3 surfel_normal,
                     vec3 surfel_to_light) {
    float texel_world = view.texel_scale;
    vec2 slope = shadow_slope(surfel_normal, surfel_to_light);
    vec3 lookup = surfel_position + surfel_normal * (view.normal_bias * texel_world * slope.x);
    vec3 clip = (view.matrix * vec4(lookup, 1.0)).xyz;
    vec2 local = clip.xy * 0.5 + 0.5;
    float depth = clip.z * 0.5 + 0.5;
    float receiver = depth * view.depth_scale;
    float reference = depth - shadow_bias(view, slope) * texel_world / view.depth_scale;
    return filtered_shadow(view, local, reference, receiver, texel_world, false);
}

// The cascade holding the surfel's view depth; in the last CASCADE_BLEND of a cascade the
// next one is chosen with a probability rising from 0 to 1 (a dithered blend, one lookup).
// The chosen record alone is read. Reading every cascade's at first + j and keeping the
// chosen one gathered them all on llvmpipe, which takes first + j for a per-fragment index
// (first is read from the light's record): 2.4-2.5x the unshadowed frame on 2 M triangles
// against 1.85-1.9x reading one (bench_shadows' high-poly directional row, cached).
float directional_shadow(Light light, vec3 surfel_position, vec3 surfel_normal,
                         vec3 surfel_to_light) {
    if (light.shadow_first < 0.0 || !u_receive_shadow) {
        return 1.0;
    }
    int first = int(light.shadow_first);
    int count = int(light.shadow_count);
    float depth = -(dot(u_camera_depth_row.xyz, surfel_position) + u_camera_depth_row.w);
    int chosen = 0;
    float previous = 0.0;
    float split = shadow_view_split(first);
    for (int j = 1; j < count; ++j) {
        float past = float(depth > split);
        chosen += int(past);
        float next = shadow_view_split(first + j);
        previous = mix(previous, split, past);
        split = mix(split, next, past);
    }
    float band = CASCADE_BLEND * (split - previous);
    chosen += int(chosen < count - 1 && shadow_noise() < (depth - (split - band)) / band);
    ShadowView view = fetch_shadow_view(first + chosen);
    float beyond = float(depth > shadow_view_split(first + count - 1));
    return mix(cascade_shadow(view, surfel_position, surfel_normal, surfel_to_light), 1.0,
               beyond);
}
#endif
