// luciole page runtime: the scene at a time, as the desktop renderer derives it per frame
// (animation.evaluate_frame, gl/frame_state._walk, gl/light_packing.pack_lights,
// gl/passes/plan.active_fog): tracks written into the objects' values, world matrices,
// light records, the camera's matrices and the fog in use.
"use strict";

const HARD_EDGE = 1e-6;

class LScene {
  constructor(data) {
    this.data = data;
    this.nodes = data.nodes.map((n) => ({ ...n, light: n.light && { ...n.light,
      shadow: n.light.shadow && { ...n.light.shadow } } }));
    this.materials = data.materials.map((m) => ({ ...m, uniforms: { ...m.uniforms } }));
    this.fogs = data.fogs.map((f) => f && { ...f });
    this.outlines = data.outlines.map((o) => ({ ...o }));
    this.chain = { ...data.effects };
  }

  get background() {
    return this.nodes[0].background; // animatable like any property of the scene node
  }

  get environmentIntensity() {
    const value = this.nodes[0].environment_intensity;
    return value === undefined ? 1.0 : value;
  }

  // Every track's value at `time` seconds (wrapped by the scene's duration).
  evaluate(time) {
    const local = LAnimation.sceneTime(this.data.duration, time);
    for (const track of this.data.tracks) this.apply(track, LAnimation.value(track, local));
    this.time = local; // what emitters are drawn at
    return local;
  }

  // The world matrix of node `index` at any time, from its chain's transform tracks
  // (emitters place each particle where the emitter was at its birth); `world` when none
  // of the chain is animated.
  poseAt(index, world) {
    const chain = [];
    for (let i = index; i >= 0; i = this.data.nodes[i].parent) chain.push(i);
    const moving = this.data.tracks.filter((t) => t.target === "node" && chain.includes(t.index)
      && ["translation", "rotation", "scale"].includes(t.property));
    if (!moving.length) return () => world;
    return (time) => {
      let pose = LMath.identity();
      for (const i of chain) {
        const base = this.data.nodes[i];
        const trs = { translation: base.translation, rotation: base.rotation, scale: base.scale };
        for (const t of moving) {
          if (t.index !== i) continue;
          const value = LAnimation.value(t, time);
          trs[t.property] = t.property === "rotation" ? LMath.normalize(value) : value;
        }
        pose = LMath.multiply(LMath.composeTRS(trs.translation, trs.rotation, trs.scale), pose);
      }
      return pose;
    };
  }

  apply(track, value) {
    const name = track.property;
    if (track.target === "node") {
      const node = this.nodes[track.index];
      if (track.kind === "rotation") value = LMath.normalize(value);
      if (node.points && LPointsPass.ANIMATED.has(name)) {
        LPointsPass.animate(node.points, name, value);
      } else if (name in node) node[name] = value;
      else if (node.light && name in node.light) node.light[name] = value;
      else if (node.camera && name in node.camera) node.camera[name] = value;
    } else if (track.target === "material") {
      const material = this.materials[track.index];
      const [uniform, rule] = material.animated[name];
      if (rule === "max_1e-4") value = Math.max(value, 1e-4);
      else if (rule === "environment" && Object.keys(material.cubes).length === 0) value = 0.0;
      material.uniforms[uniform] = value;
      if (name === "opacity" && material.variants) { // batching.is_transparent, per frame
        material.transparent = value < 1.0;
        material.program = material.transparent ? material.variants.blended
          : material.variants.opaque;
      }
    } else if (track.target === "shadow") { // the record's light_size (web/shadow_data.py)
      const shadow = this.nodes[track.index].light.shadow;
      if (name === "light_size") {
        value = shadow.filter !== "pcss" ? 0.0
          : shadow.directional ? Math.tan(value * (Math.PI / 180)) : value;
      }
      shadow[name] = value;
    } else if (track.target === "fog") {
      this.fogs[track.index][name] = value;
    } else if (track.target === "outline") {
      this.outlines[track.index][name] = value;
    } else if (track.target === "chain") {
      this.chain[name] = value;
    }
  }

  // The world matrix of node `index` from the nodes' current values.
  worldOf(index) {
    let world = LMath.identity();
    for (let i = index; i >= 0; i = this.nodes[i].parent) {
      const n = this.nodes[i];
      world = LMath.multiply(LMath.composeTRS(n.translation, n.rotation, n.scale), world);
    }
    return world;
  }

  // EmitterLights (scene/emitter_lights.py): light s carries the live particle k with
  // k mod count == s, at its position, its terms times the particle's opacity.
  placeEmitterLights(index, groupWorld) {
    const spec = this.nodes[index].emitter_lights;
    if (spec.emitter === null) return;
    const record = this.nodes[spec.emitter].points;
    const data = LEmission.frame(record, this.time, this.poseAt(spec.emitter,
      this.worldOf(spec.emitter)));
    const toLocal = LMath.invert(groupWorld);
    const count = spec.lights.length;
    for (const i of spec.lights) this.nodes[i].light.enabled = false;
    const first = LEmission.aliveRange(this.time, record.rate, record.lifetime, record.start,
      record.max_particles)[0];
    for (let row = 0; row < data.length / POINT_FLOATS; row++) {
      const at = row * POINT_FLOATS;
      const node = this.nodes[spec.lights[(first + row) % count]];
      const p = [data[at], data[at + 1], data[at + 2]];
      node.translation = [0, 1, 2].map((k) => toLocal[k * 4] * p[0] + toLocal[k * 4 + 1] * p[1]
        + toLocal[k * 4 + 2] * p[2] + toLocal[k * 4 + 3]);
      const alpha = data[at + 6];
      node.light.enabled = true;
      node.light.ambient = spec.terms[0].map((v) => v * alpha);
      node.light.diffuse = spec.terms[1].map((v) => v * alpha);
      node.light.specular = spec.terms[2].map((v) => v * alpha);
    }
  }

  // A Lines node's points: its own, or (SpringLines) the baked particles at each end.
  linePoints(record) {
    if (record.follows === null) return record.pointArray;
    const d = this.data.nodes[record.follows].dynamics;
    const out = new Float32Array(record.particles.length * 3);
    if (!d) return out;
    const s = Math.min(Math.max(this.time * d.rate, 0), d.frames - 1);
    const n = Math.min(Math.floor(s), d.frames - 1), f = s - n, next = Math.min(n + 1, d.frames - 1);
    record.particles.forEach((p, row) => {
      for (let k = 0; k < 3; k++) {
        const a = d.samples[(n * d.count + p) * 3 + k], b = d.samples[(next * d.count + p) * 3 + k];
        out[row * 3 + k] = a + f * (b - a);
      }
    });
    return out;
  }

  // A baked DynamicSystem (web/dynamics_data.py): each particle a mesh of the system's
  // sphere at the positions blended between the two samples around the scene time.
  // The spheres are the system's InstancedMesh on the desktop (dynamics/spheres.py): they
  // cast and take shadows as its instances, and bound the scene by one sphere holding them
  // all (InstancedMesh.bounding_sphere), pushed to `bounds`.
  dynamicsMeshes(d, world, index, meshes, bounds) {
    const s = Math.min(Math.max(this.time * d.rate, 0), d.frames - 1);
    const n = Math.min(Math.floor(s), d.frames - 1), f = s - n, next = Math.min(n + 1, d.frames - 1);
    const stretch = LMath.largestStretch(world);
    const mesh = { geometry: d.geometry, material: d.material, cast_shadow: d.cast_shadow,
      receive_shadow: d.receive_shadow };
    const sphere = this.data.geometries[d.geometry].sphere;
    const centres = [], radii = [];
    for (let p = 0; p < d.count; p++) {
      const a = (n * d.count + p) * 3, b = (next * d.count + p) * 3;
      const x = [0, 1, 2].map((k) => d.samples[a + k] + f * (d.samples[b + k] - d.samples[a + k]));
      const r = d.radii[p];
      const local = [r, 0, 0, x[0], 0, r, 0, x[1], 0, 0, r, x[2], 0, 0, 0, 1];
      const model = LMath.multiply(world, local);
      const centre = [model[3], model[7], model[11]];
      meshes.push({ node: index, mesh, model, centre, radius: r * stretch, closed: true,
        instance: true, group: index });
      centres.push([0, 1, 2].map((k) => x[k] + r * sphere[k]));
      radii.push(sphere[3] * Math.abs(r));
    }
    if (!d.count) return;
    const middle = [0, 1, 2].map((k) => (Math.min(...centres.map((c) => c[k]))
      + Math.max(...centres.map((c) => c[k]))) / 2);
    const reach = Math.max(...centres.map((c, p) => LMath.norm(
      [0, 1, 2].map((k) => c[k] - middle[k])) + radii[p]));
    bounds.push({ centre: [0, 1, 2].map((k) => world[k * 4] * middle[0] + world[k * 4 + 1] * middle[1]
      + world[k * 4 + 2] * middle[2] + world[k * 4 + 3]), radius: reach * stretch,
    receive: d.receive_shadow !== false, cast: d.cast_shadow !== false, node: index });
  }

  // World matrices (parents come before children in the node list) and what is visible.
  frame(aspect) {
    const worlds = [], shown = [], meshes = [], lights = [], points = [], lines = [];
    const bounds = [], instanced = new Set(); // InstancedMeshes' spheres (shadows.js)
    this.nodes.forEach((node, i) => {
      const local = LMath.composeTRS(node.translation, node.rotation, node.scale);
      const parent = node.parent;
      let world = local;
      if (parent >= 0 && !LMath.isIdentity(local)) world = LMath.multiply(worlds[parent], local);
      else if (parent >= 0) world = worlds[parent];
      worlds.push(world);
      if (node.emitter_lights) this.placeEmitterLights(i, world); // before its lights
      shown.push(node.visible && (parent < 0 || shown[parent]));
      if (!shown[i]) return;
      if (node.instanced_sphere) { // an InstancedMesh: its instances are the nodes below
        const c = node.instanced_sphere;
        instanced.add(i);
        bounds.push({ centre: [0, 1, 2].map((k) => world[k * 4] * c[0] + world[k * 4 + 1] * c[1]
          + world[k * 4 + 2] * c[2] + world[k * 4 + 3]), radius: c[3] * LMath.largestStretch(world),
          receive: node.instanced_receive, cast: node.instanced_cast !== false, node: i });
      }
      if (node.mesh && this.data.geometries[node.mesh.geometry].count > 0) {
        let model = world;
        if (node.geometry_translation) {
          const shape = LMath.composeTRS(
            node.geometry_translation, node.geometry_rotation, node.geometry_scale);
          if (!LMath.isIdentity(shape)) model = LMath.multiply(world, shape);
        }
        const g = this.data.geometries[node.mesh.geometry];
        const c = g.sphere;
        const centre = [0, 1, 2].map(
          (k) => model[k * 4] * c[0] + model[k * 4 + 1] * c[1] + model[k * 4 + 2] * c[2]
            + model[k * 4 + 3]);
        const radius = c[3] * LMath.largestStretch(model);
        // a deformed mesh may reach past its stored sphere: never taken as outside it
        const deformed = node.mesh.skin || node.mesh.morph !== undefined;
        meshes.push({ node: i, mesh: node.mesh, model, centre, closed: g.closed,
                      radius: deformed ? Infinity : radius,
                      morphWeights: node.morph_weights, instance: instanced.has(parent),
                      group: instanced.has(parent) ? parent : undefined });
      } else if (node.light && node.light.enabled) {
        lights.push({ light: node.light, world });
      } else if (node.points) {
        points.push({ node: i, record: node.points, world });
      } else if (node.dynamics) {
        this.dynamicsMeshes(node.dynamics, world, i, meshes, bounds);
      } else if (node.lines) {
        lines.push({ node: i, record: node.lines, world, points: this.linePoints(node.lines) });
      }
    });
    // Joint matrices inverse(M_mesh) W_joint B (luciole.scene.skin), once every world is
    // known (joints are nodes anywhere in the list).
    for (const item of meshes) {
      const skin = item.mesh.skin;
      if (!skin) continue;
      const inverse = LMath.invert(item.model);
      item.joints = skin.joints.map((joint, j) => LMath.multiply(
        LMath.multiply(inverse, worlds[joint]), skin.inverse_bind.slice(16 * j, 16 * j + 16)));
    }
    const cameraNode = this.nodes[this.data.camera];
    const cameraWorld = worlds[this.data.camera];
    return {
      meshes,
      bounds,
      points,
      lines,
      lights: this.packLights(lights),
      camera: this.cameraMatrices(cameraNode.camera, cameraWorld, aspect),
    };
  }

  cameraMatrices(camera, world, aspect) {
    const a = camera.aspect || aspect;
    let projection;
    if (camera.type === "orthographic") {
      const halfH = camera.height / 2.0, halfW = halfH * a;
      projection = LMath.orthographic(-halfW, halfW, -halfH, halfH, camera.near, camera.far);
    } else {
      projection = LMath.perspective(camera.fov, a, camera.near, camera.far);
    }
    return {
      view: LMath.viewFromWorld(world),
      projection,
      eye: [world[3], world[7], world[11]],
      exposure: camera.exposure || 0.0,
      near: camera.near,
      far: camera.far,
    };
  }

  // Records sorted by kind (stable), laid out by light_packing.LIGHT_LAYOUT (sent as
  // `light_layout`: texels per record and each field's first float).
  packLights(lights) {
    const { texels, offsets: at } = this.data.light_layout;
    const size = texels * 4;
    const sorted = lights.slice().sort((a, b) => a.light.kind - b.light.kind);
    const records = new Float32Array(Math.max(1, sorted.length) * size);
    const counts = [0, 0, 0];
    const infinite = this.data.infinite_range;
    // The automatic ranges share half an 8-bit step (lights.automatic_ranges' count).
    const automatic = sorted.filter(({ light }) => light.kind !== 0 && light.range === null).length;
    sorted.forEach(({ light, world }, row) => {
      counts[light.kind] += 1;
      const r = new Array(size).fill(0);
      const put = (field, values) => r.splice(at[field], values.length, ...values);
      put("ambient", light.ambient);
      put("diffuse", light.diffuse);
      put("specular", light.specular);
      r[at.shadow_first] = -1.0; // until the shadow pass gives the light its views
      let towards = null;
      if (light.kind !== 1) {
        const d = light.direction;
        const axis = [0, 1, 2].map(
          (k) => world[k * 4] * d[0] + world[k * 4 + 1] * d[1] + world[k * 4 + 2] * d[2]);
        const n = LMath.norm(axis);
        towards = axis.map((v) => -(v / n));
      }
      if (light.kind === 0) {
        put("position", towards);
        r[at.range] = infinite;
      } else {
        put("position", [world[3], world[7], world[11]]);
        r[at.constant] = light.constant;
        r[at.linear] = light.linear;
        r[at.quadratic] = light.quadratic;
        const range = light.range === null ? this.automaticRange(light, automatic) : light.range;
        r[at.range] = Math.min(range, infinite);
      }
      if (light.kind === 2) {
        put("spot_axis", towards);
        const [scale, bias] = LScene.coneCoefficients(light.inner_angle, light.outer_angle);
        r[at.cone_scale] = scale;
        r[at.cone_bias] = bias;
      }
      records.set(r, row * size);
    });
    return { records, count: sorted.length, counts, texels, lights: sorted };
  }

  automaticRange(light, count) {
    const strongest = Math.max(...light.ambient, ...light.diffuse, ...light.specular);
    const c = light.constant, l = light.linear, q = light.quadratic;
    const excess = strongest / (this.data.range_threshold / Math.max(count, 1)) - c;
    if (excess <= 0.0) return 0.0;
    if (l === 0.0 && q === 0.0) return Infinity;
    return (2.0 * excess) / (l + Math.sqrt(l * l + 4.0 * q * Math.max(excess, 0.0)));
  }

  static coneCoefficients(inner, outer) {
    const cosInner = Math.cos(inner * (Math.PI / 180));
    const cosOuter = Math.cos(outer * (Math.PI / 180));
    const width = cosInner - cosOuter;
    if (width < HARD_EDGE) return [1.0 / HARD_EDGE, 1.0 - cosOuter / HARD_EDGE];
    return [1.0 / width, -cosOuter / width];
  }

  // The fog that applies for a camera at `eye` (an UnderwaterFog below its level).
  activeFog(eye) {
    if (this.data.fog === null || !this.chain.fog) return null;
    let fog = this.fogs[this.data.fog];
    if (fog && fog.underwater && !(eye[1] < fog.level)) {
      fog = fog.above === null ? null : this.fogs[fog.above];
    }
    return fog || null;
  }
}
