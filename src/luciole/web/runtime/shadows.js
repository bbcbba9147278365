// luciole page runtime: the shadow pass, as gl/passes/shadow_maps.py does it on the desktop.
// Per frame: the shadowed lights' maps (render/shadow_planning.shadow_requests), their
// places in one depth atlas (allocateAtlas), their volumes fitted to the lights, the scene's
// bounds and, for directional cascades, the camera (LShadowFit), each map redrawn only when
// what it shows changed (its volume, its casters and their matrices), and the view records
// (render/shadow_records.py's layout) written to a uniform block. The lit programs' shadowed
// variant samples the atlas through a comparison sampler (sampler2DShadow, a bilinear 2x2
// comparison per tap) and a plain one for the PCSS blocker search.
"use strict";

const SHADOW_BLOCK_BINDING = 1;
const SHADOW_COMPARE_UNIT = 13, SHADOW_DEPTH_UNIT = 14;
const SHADOW_EMPTY = "empty"; // the signature of a cleared map with no caster in reach

class LShadowPass {
  constructor(renderer) {
    const gl = renderer.gl;
    this.renderer = renderer;
    this.gl = gl;
    this.c = renderer.data.shadows;
    this.maxSide = Math.min(this.c.max_atlas_side, gl.getParameter(gl.MAX_TEXTURE_SIZE));
    this.size = this.c.record_texels * 4; // floats per view record
    this.block = gl.createBuffer();
    gl.bindBuffer(gl.UNIFORM_BUFFER, this.block);
    gl.bufferData(gl.UNIFORM_BUFFER, this.c.capacity * this.size * 4, gl.DYNAMIC_DRAW);
    this.blockData = "";
    const sampler = (filter, compare) => {
      const s = gl.createSampler();
      gl.samplerParameteri(s, gl.TEXTURE_MIN_FILTER, filter);
      gl.samplerParameteri(s, gl.TEXTURE_MAG_FILTER, filter);
      gl.samplerParameteri(s, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
      gl.samplerParameteri(s, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
      if (compare) {
        gl.samplerParameteri(s, gl.TEXTURE_COMPARE_MODE, gl.COMPARE_REF_TO_TEXTURE);
        gl.samplerParameteri(s, gl.TEXTURE_COMPARE_FUNC, gl.LEQUAL); // reference <= stored
      }
      return s;
    };
    this.compare = sampler(gl.LINEAR, true);
    this.raw = sampler(gl.NEAREST, false);
    this.requested = null;
    this.texture = null;
    this.signatures = [];
    this.active = false;
    this.redraws = 0; // maps drawn since the page opened (the tests read it)
    this.sides = new Map(); // light -> its views' last sides (the hysteresis)
    this.views = 0;
  }

  // Every drawable mesh of the frame with the sphere the desktop plans with (a deformed
  // mesh's from its joints and morph weights).
  // The scene's bounds are theirs, an InstancedMesh counting as one sphere (frame.bounds)
  // rather than as its instances (which cast).
  static sceneMeshes(renderer, frame) {
    const out = [];
    for (const item of frame.meshes) {
      if (item.radius !== Infinity) {
        out.push(item);
        continue;
      }
      const g = renderer.data.geometries[item.mesh.geometry];
      const [centre, radius] = LShadowPass.deformedSphere(item, g);
      const m = item.model;
      const world = [0, 1, 2].map((k) => m[k * 4] * centre[0] + m[k * 4 + 1] * centre[1]
        + m[k * 4 + 2] * centre[2] + m[k * 4 + 3]);
      out.push({ ...item, centre: world, radius: radius * LMath.largestStretch(m) });
    }
    return out;
  }

  // surface_variants.deformed_bounding_sphere, in geometry space.
  static deformedSphere(item, g) {
    const centre = g.sphere.slice(0, 3);
    let radius = g.sphere[3];
    if (g.morph_reach) {
      (item.morphWeights || []).forEach((w, t) => { radius += Math.abs(w) * (g.morph_reach[t] || 0); });
    }
    const skin = item.mesh.skin;
    if (!item.joints || !skin || !skin.used.length) return [centre, radius];
    const chosen = skin.used.map((j) => item.joints[j]);
    const centres = chosen.map((m) => [0, 1, 2].map((k) => m[k * 4] * centre[0]
      + m[k * 4 + 1] * centre[1] + m[k * 4 + 2] * centre[2] + m[k * 4 + 3]));
    const radii = chosen.map((m) => LMath.largestStretch(m) * radius);
    const middle = [0, 1, 2].map((k) => (Math.min(...centres.map((c, i) => c[k] - radii[i]))
      + Math.max(...centres.map((c, i) => c[k] + radii[i]))) / 2);
    const extent = Math.max(...centres.map((c, i) => LMath.norm(
      [0, 1, 2].map((k) => c[k] - middle[k])) + radii[i]));
    const [low, high] = skin.weight_range;
    const stretch = Math.max(Math.abs(high - 1.0), Math.abs(low - 1.0)) * LMath.norm(middle);
    return [middle, Math.max(high, 0.0) * extent + stretch];
  }

  // Plan, place, fit and redraw this frame's maps and fill the lights' shadow fields
  // (before the lights are uploaded). True when the frame has shadow maps.
  update(scene, frame, camera) {
    this.materials = scene.materials;
    const meshes = LShadowPass.sceneMeshes(this.renderer, frame);
    let plans = this.requests(frame.lights, meshes, frame.bounds, camera);
    for (const light of this.sides.keys()) {
      if (!plans.some((plan) => plan.light === light)) this.sides.delete(light);
    }
    const at = this.renderer.data.light_layout.offsets;
    for (const plan of plans) { // light_reach, and a directional light's travel
      const base = plan.row * frame.lights.texels * 4;
      const position = [0, 1, 2].map((k) => frame.lights.records[base + at.position + k]);
      plan.reach = { position, range: frame.lights.records[base + at.range] };
      plan.travel = position.map((v) => -v);
    }
    if (plans.length && this.c.texels_per_pixel !== null) {
      // sides from the screen, unseen views marked (shadow_resolution.js)
      const rows = this.rows(frame, meshes, camera);
      plans = LShadowResolution.screenPlan(plans, (plan, sizes) => this.fit(plan, frame.lights,
        meshes, camera, sizes), rows, this.renderer.data.geometries, camera,
      [this.renderer.width, this.renderer.height], this.sides, this.c);
    }
    this.active = plans.length > 0;
    this.views = 0; // views this frame (the tests compare it with the desktop's stats)
    if (!this.active) return false;
    const requested = plans.flatMap((plan) => plan.sizes);
    const key = requested.join(",");
    if (key !== this.requested) this.reallocate(requested, key);
    const { width, height, rects } = this.allocation;
    const records = new Float32Array(this.c.capacity * this.size);
    const lights = frame.lights;
    const lightSize = lights.texels * 4;
    let views = 0, square = 0;
    const rows = LShadowPass.casterRows(meshes, frame.bounds, this.renderer.data.geometries);
    const placement = LCasterShapes.placement(camera.view, camera.projection);
    this.casterNodes = []; // per view, its casters' nodes (the tests compare them)
    for (const plan of plans) {
      const sizes = plan.sizes.map((_, k) => rects[square + k][2]);
      const fitted = this.fit(plan, lights, meshes, camera, sizes);
      const first = views;
      let filterReach = plan.light.shadow.softness; // PCSS: its blocker search's, if wider
      if (plan.light.shadow.light_size > 0.0) {
        filterReach = Math.max(filterReach, this.c.max_radius_texels);
      }
      fitted.forEach((view, k) => {
        if (views >= this.c.capacity) {
          throw new Error(`shadows: more than ${this.c.capacity} shadow maps (point lights use `
            + "6, directional lights up to 4); turn cast_shadow off on some lights");
        }
        const [x, y, side] = rects[square];
        const chosen = this.casterRowsOf(view, plan, rows, placement);
        const casters = LShadowPass.casters(view, meshes, chosen.map((k) => rows[k]));
        this.casterNodes.push(chosen.map((k) => rows[k].node));
        const signature = casters.length ? LShadowPass.signature(view, casters) : SHADOW_EMPTY;
        if (plan.skipped && plan.skipped[k]) {
          // no pixel on screen reads it: left as it is (its signature says what it holds)
        } else if (this.signatures[square] !== signature) {
          this.draw(view, casters, [x, y, side]);
          this.signatures[square] = signature;
          if (casters.length) this.redraws += 1;
        }
        const gate = LShadowCoverage.casterRect(view, chosen.map((k) => rows[k]), filterReach,
          side, this.c);
        this.pack(records, views, view, [x / width, y / height, side / width, side / height],
          plan.light.shadow, 1.0 / width, gate);
        views += 1;
        square += 1;
      });
      lights.records[plan.row * lightSize + at.shadow_first] = first;
      lights.records[plan.row * lightSize + at.shadow_count] = fitted.length;
    }
    this.views = views;
    const gl = this.gl;
    const used = records.subarray(0, views * this.size);
    this.records = used; // this frame's view records (the tests compare them with the desktop's)
    const text = used.join(",");
    if (text !== this.blockData) {
      gl.bindBuffer(gl.UNIFORM_BUFFER, this.block);
      gl.bufferSubData(gl.UNIFORM_BUFFER, 0, used);
      this.blockData = text;
    }
    return true;
  }

  // The rows the desktop sizes maps with (SceneMeshes with receivers): every mesh but the
  // instances of an InstancedMesh, which is one row of its own sphere; a receiver is a mesh
  // the camera may see (its sphere in the frustum, or outlined) that takes shadows.
  rows(frame, meshes, camera) {
    const planes = LShadowResolution.frustumPlanes(LMath.multiply(camera.projection, camera.view));
    const seen = (item) => planes.every((p) => LShadowFit.dot3(item.centre, p) + p[3] >= -item.radius);
    const rows = meshes.filter((m) => !m.instance).map((item) => ({ ...item,
      rigid: !item.mesh.skin && item.mesh.morph === undefined,
      receiver: item.mesh.receive_shadow !== false && (item.mesh.outline !== undefined || seen(item)) }));
    for (const group of frame.bounds) {
      rows.push({ ...group, rigid: false, receiver: group.receive !== false && seen(group) });
    }
    return rows;
  }

  // The shadowed lights (in record order) and the map sides each needs.
  requests(lights, meshes, bounds, camera) {
    const plans = [];
    const spheres = meshes.filter((m) => !m.instance).concat(bounds);
    if (!spheres.length) return plans;
    const low = [0, 1, 2].map((k) => Math.min(...spheres.map((m) => m.centre[k] - m.radius)));
    const high = [0, 1, 2].map((k) => Math.max(...spheres.map((m) => m.centre[k] + m.radius)));
    this.bounds = [low, high];
    lights.lights.forEach(({ light }, row) => {
      const shadow = light.shadow;
      if (!shadow) return;
      const size = shadow.map_size;
      if (light.kind === 0) {
        const range = LShadowFit.shadowedDepthRange(camera.view, camera.projection, low, high,
          shadow.max_distance);
        if (range === null) return; // nothing of the scene in view: no map
        const count = shadow.cascades || LShadowFit.cascadeCount(...range);
        plans.push({ light, row, kind: 0, sizes: new Array(count).fill(size), range });
      } else if (light.kind === 2 && light.outer_angle <= this.c.cube_spot_angle) {
        plans.push({ light, row, kind: 2, sizes: [size] });
      } else {
        const face = Math.max(Math.floor(size / 2), this.c.min_map_size);
        plans.push({ light, row, kind: light.kind, sizes: new Array(6).fill(face), cube: true });
      }
    });
    return plans;
  }

  // The views of one plan for its allocated sides, from the light's float32 record (as the
  // desktop reads its record).
  fit(plan, lights, meshes, camera, sizes) {
    const at = this.renderer.data.light_layout.offsets;
    const base = plan.row * lights.texels * 4;
    const field = (name) => [0, 1, 2].map((k) => lights.records[base + at[name] + k]);
    const [low, high] = this.bounds;
    if (plan.kind === 0) {
      const direction = field("position").map((v) => -v);
      return LShadowFit.directionalViews(direction, camera.view, camera.projection, low, high,
        sizes, plan.range, this.c);
    }
    const position = field("position");
    const far = LShadowFit.lightFar(position, lights.records[base + at.range], low, high);
    if (plan.cube) return LShadowFit.cubeViews(position, far, sizes, this.c);
    const axis = field("spot_axis").map((v) => -v);
    return [LShadowFit.spotView(position, axis, plan.light.outer_angle, far, sizes[0], this.c)];
  }

  // The desktop's SceneMeshes rows: every mesh but an InstancedMesh's instances, then each
  // InstancedMesh (or dynamic system) as one row of its sphere; each with its world box
  // (shadow_resolution.js) and, if rigid, its geometry's planes (caster_shapes.js).
  static casterRows(meshes, bounds, geometries) {
    const rows = meshes.filter((m) => !m.instance).map((item) => {
      const rigid = !item.mesh.skin && item.mesh.morph === undefined;
      const shape = rigid ? geometries[item.mesh.geometry].caster_shape || null : null;
      const row = { ...item, item, rigid, shape, cast: item.mesh.cast_shadow !== false,
        receive: item.mesh.receive_shadow !== false };
      return { ...row, ...LShadowResolution.box(row, geometries) };
    });
    for (const group of bounds) {
      rows.push({ ...group, ...LShadowResolution.box(group, geometries), group: true,
        rigid: false, shape: null, cast: group.cast !== false, receive: group.receive !== false });
    }
    return rows;
  }

  // shadow_planning._planned: the rows casting into the view (in its volume and, for a
  // point or spot light, its range), less the flat casters that shadow nothing there (not
  // for PCSS, whose blocker search averages the floor's own depths too).
  casterRowsOf(view, plan, rows, placement) {
    const inside = LShadowResolution.members(view, rows, plan.kind === 0 ? null : plan.reach);
    const volume = rows.map((_, k) => k).filter((k) => inside[k]);
    const members = volume.filter((k) => rows[k].cast);
    if (!members.length || plan.light.shadow.filter === "pcss") return members;
    const light = plan.kind === 0 ? { direction: plan.travel } : { position: view.position };
    const needless = LCasterShapes.needless(members, volume, rows, light, placement,
      this.c.max_examined, this.c.angle_tolerance);
    return members.filter((k) => !needless.has(k));
  }

  // The meshes a map draws: its caster rows' meshes, and of its InstancedMeshes the
  // instances whose bounding sphere meets the view's volume.
  static casters(view, meshes, chosen) {
    const items = new Set(chosen.filter((row) => !row.group).map((row) => row.item));
    const groups = new Set(chosen.filter((row) => row.group).map((row) => row.node));
    const m = view.viewProjection;
    const rows = LShadowFit.planes(m).map((p) => {
      const n = Math.max(Math.sqrt(LShadowFit.dot3(p, p)), 1e-300);
      return p.map((v) => v / n);
    });
    return meshes.filter((item) => (item.instance ? groups.has(item.group)
      && item.mesh.cast_shadow !== false
      && rows.every((p) => LShadowFit.dot3(item.centre, p) + p[3] >= -item.radius)
      : items.has(item)));
  }

  // What a map's content depends on: its volume, its casters, their matrices and poses.
  static signature(view, casters) {
    const parts = [view.viewProjection.map(Math.fround).join(","), Math.fround(view.depthScale)];
    for (const item of casters) {
      parts.push(item.node, item.mesh.geometry, item.model.map(Math.fround).join(","));
      if (item.joints) parts.push(item.joints.flat().map(Math.fround).join(","));
      if (item.morphWeights) parts.push(item.morphWeights.join(","));
    }
    return parts.join("|");
  }

  reallocate(requested, key) {
    const gl = this.gl;
    this.allocation = LShadowFit.allocateAtlas(requested, this.maxSide, this.c.min_map_size);
    this.requested = key;
    this.signatures = new Array(requested.length).fill("");
    const { width, height } = this.allocation;
    if (this.texture && this.width === width && this.height === height) return;
    if (this.texture) {
      gl.deleteTexture(this.texture);
      gl.deleteFramebuffer(this.fbo);
    }
    this.width = width;
    this.height = height;
    this.texture = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, this.texture);
    gl.texStorage2D(gl.TEXTURE_2D, 1, gl.DEPTH_COMPONENT24, width, height);
    this.fbo = gl.createFramebuffer();
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.fbo);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.TEXTURE_2D, this.texture, 0);
    gl.drawBuffers([gl.NONE]);
    gl.readBuffer(gl.NONE);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  }

  // One map: its square cleared, then its casters' depth (closed geometry seen from outside
  // drawn with its back faces culled, mirrored matrices turning the winding over).
  draw(view, casters, [x, y, side]) {
    const gl = this.gl;
    const renderer = this.renderer;
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.fbo);
    gl.viewport(x, y, side, side);
    gl.enable(gl.SCISSOR_TEST);
    gl.scissor(x, y, side, side);
    gl.depthMask(true);
    gl.clearDepth(1.0);
    gl.clear(gl.DEPTH_BUFFER_BIT);
    gl.disable(gl.SCISSOR_TEST);
    if (!casters.length) return;
    gl.enable(gl.DEPTH_TEST);
    gl.depthFunc(gl.LESS);
    const prepared = new Set();
    for (const item of casters) {
      let name = view.perspective ? "shadow_depth_distance" : "shadow_depth";
      if (item.mesh.morph !== undefined) name += "+morph";
      if (item.joints) name += "+skin";
      const program = renderer.program(name);
      gl.useProgram(program.program);
      if (!prepared.has(program)) {
        prepared.add(program);
        renderer.set(program, "u_light_view_projection", LMath.glMat4(view.viewProjection));
        renderer.set(program, "u_light_position", view.position);
        renderer.set(program, "u_depth_scale", view.depthScale);
      }
      if (item.joints || item.mesh.morph !== undefined) renderer.bindDeformation(program, item);
      const side = this.materials[item.mesh.material].side;
      const closed = renderer.data.geometries[item.mesh.geometry].closed;
      const cull = (side === null || side === undefined || side === "front") && closed
        ? "back" : null;
      renderer.drawSurface({ ...item, index: 0 }, cull);
    }
    gl.disable(gl.CULL_FACE);
    gl.frontFace(gl.CCW);
  }

  // One view record (shadow_records.pack_shadow_view) at `index`; `casterRect` null: no
  // gate (shadow_coverage.js).
  pack(records, index, view, rect, shadow, texelUv, casterRect) {
    const at = this.c.offsets;
    const base = index * this.size;
    records.set(LMath.glMat4(view.viewProjection), base); // column-major, as GLSL reads it
    records.set(rect, base + at.rect);
    const values = {
      depth_scale: view.depthScale, texel_scale: view.texelScale, bias: shadow.bias,
      normal_bias: shadow.normal_bias, radius: shadow.softness, texel_uv: texelUv,
      light_size: shadow.light_size, split: view.split, samples: shadow.samples,
      caster_gate: casterRect === null ? 0.0 : 1.0,
    };
    for (const [name, value] of Object.entries(values)) records[base + at[name]] = value;
    records.set(casterRect === null ? [0, 0, 0, 0] : casterRect, base + at.caster_rect);
  }

  // Point a shadowed lit program at the atlas and the view records.
  bind(program, camera) {
    const gl = this.gl;
    const renderer = this.renderer;
    for (const [unit, sampler] of [[SHADOW_COMPARE_UNIT, this.compare],
      [SHADOW_DEPTH_UNIT, this.raw]]) {
      gl.activeTexture(gl.TEXTURE0 + unit);
      gl.bindTexture(gl.TEXTURE_2D, this.texture);
      gl.bindSampler(unit, sampler);
    }
    renderer.set(program, "u_shadow_atlas", SHADOW_COMPARE_UNIT);
    renderer.set(program, "u_shadow_atlas_depth", SHADOW_DEPTH_UNIT);
    const v = camera.view;
    renderer.set(program, "u_camera_depth_row", [v[8], v[9], v[10], v[11]]);
    gl.bindBufferBase(gl.UNIFORM_BUFFER, SHADOW_BLOCK_BINDING, this.block);
  }
}
