// Light reaching a surfel from every light of the scene, summed per Phong term; the
// material's coefficients multiply the sums afterwards (Ka*sum + Kd*sum + Ks*sum is the
// per-light formula factored, and saves nine multiplications per light and pixel).
// Records are sorted by kind (light_packing) and each kind has its own loop doing only its
// own work; counts are uniforms, so no light count is compiled in. A point or spot light adds
// nothing from its range on (distance >= range).
// With clusters (u_clustered), each kind's global lights (infinite range, or reaching the
// whole view) are looped over directly and the ranged ones come from the fragment's cluster
// list; otherwise every light of the kind is looped over. Both sum in record order.
// LIGHT_MATERIAL names the material struct, light_response() its per-light weights, so one
// loop serves every lit material.
// Needs: light_record, attenuation, cone_factor, cluster_lookup, light_response and a
// light_response().
#ifndef LIGHT_MATERIAL
#define LIGHT_MATERIAL PhongMaterial
#endif

void add_light(inout LightSums sums, Light light, LIGHT_MATERIAL material, vec3 surfel_normal,
               vec3 surfel_to_light, vec3 surfel_to_camera, float falloff, float lit) {
    LightResponse response = light_response(material, surfel_normal, surfel_to_light,
                                            surfel_to_camera);
    sums.ambient += falloff * light.ambient;
    sums.diffuse += lit * response.diffuse * light.diffuse;
    sums.specular += (lit * response.specular) * light.specular;
}

void add_point_light(inout LightSums sums, Light light, LIGHT_MATERIAL material,
                     vec3 surfel_position, vec3 surfel_normal, vec3 surfel_to_camera) {
    vec3 offset = light.position.xyz - surfel_position;
    float distance_to_light = length(offset);
    if (distance_to_light < light.range) {
        float falloff = attenuation(distance_to_light, light.constant, light.linear,
                                    light.quadratic);
        add_light(sums, light, material, surfel_normal, offset / distance_to_light,
                  surfel_to_camera, falloff, falloff);
    }
}

void add_spot_light(inout LightSums sums, Light light, LIGHT_MATERIAL material,
                    vec3 surfel_position, vec3 surfel_normal, vec3 surfel_to_camera) {
    vec3 offset = light.position.xyz - surfel_position;
    float distance_to_light = length(offset);
    if (distance_to_light < light.range) {
        vec3 surfel_to_light = offset / distance_to_light;
        float falloff = attenuation(distance_to_light, light.constant, light.linear,
                                    light.quadratic);
        float lit = falloff * cone_factor(dot(surfel_to_light, light.spot_axis),
                                          light.cone_scale, light.cone_bias);
        add_light(sums, light, material, surfel_normal, surfel_to_light, surfel_to_camera,
                  falloff, lit);
    }
}

LightSums gather_lights(LIGHT_MATERIAL material, vec3 surfel_position, vec3 surfel_normal,
                        vec3 surfel_to_camera) {
    LightSums sums = LightSums(vec3(0.0), vec3(0.0), vec3(0.0));
    int first_point = u_directional_count;
    int first_spot = first_point + u_point_count;
    for (int i = 0; i < first_point; ++i) {
        Light light = fetch_light(i);  // position.xyz is the unit vector to the light
        add_light(sums, light, material, surfel_normal, light.position.xyz, surfel_to_camera,
                  1.0, 1.0);
    }
    // Without clusters: every light of each kind, and an empty cluster.
    int point_end = first_spot;
    int spot_end = first_spot + u_spot_count;
    Cluster cluster = Cluster(0, 0, 0);
    if (u_clustered) {
        point_end = first_point + u_global_point_count;
        spot_end = first_spot + u_global_spot_count;
        cluster = find_cluster(surfel_position);
    }
    for (int i = first_point; i < point_end; ++i) {
        add_point_light(sums, fetch_light(i), material, surfel_position, surfel_normal,
                        surfel_to_camera);
    }
    for (int k = 0; k < cluster.point_count; ++k) {
        add_point_light(sums, fetch_light(cluster_light(cluster.first + k)), material,
                        surfel_position, surfel_normal, surfel_to_camera);
    }
    for (int i = first_spot; i < spot_end; ++i) {
        add_spot_light(sums, fetch_light(i), material, surfel_position, surfel_normal,
                       surfel_to_camera);
    }
    int first_listed_spot = cluster.first + cluster.point_count;
    for (int k = 0; k < cluster.spot_count; ++k) {
        add_spot_light(sums, fetch_light(cluster_light(first_listed_spot + k)), material,
                       surfel_position, surfel_normal, surfel_to_camera);
    }
    return sums;
}
