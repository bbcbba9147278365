// luciole page runtime: points, sprites and particle emitters (web/points_data.py), drawn
// with points.vert/frag as instanced quads in the desktop's phases (gl/passes/points.py):
// opaque ones with the opaque surfaces, "over" (back to front when sorted) and additive
// ones after the transparent surfaces. Emitters evaluate scene/emission.py's closed form.
"use strict";

const POINT_SPRITE_UNIT = 13;
const POINT_DEPTH_UNIT = 14; // soft points: the copy of the depth drawn before them
const POINT_FLOATS = 8; // position (3), colour (4), size (1)
const EMISSION_EPSILON = 1e-9;

const LEmission = {
  // Chris Wellons's lowbias32, in 32-bit unsigned arithmetic (emission.lowbias32).
  lowbias32(x) {
    x >>>= 0;
    x = (x ^ (x >>> 16)) >>> 0;
    x = Math.imul(x, 0x7feb352d) >>> 0;
    x = (x ^ (x >>> 15)) >>> 0;
    x = Math.imul(x, 0x846ca68b) >>> 0;
    return (x ^ (x >>> 16)) >>> 0;
  },

  // u_stream(k) in [0, 1): 24 bits of the hash of (seed, 8 k + stream) (emission.uniforms).
  uniform(seed, k, stream) {
    const mixed = LEmission.lowbias32(seed >>> 0);
    const index = ((k * 8 + stream) % 4294967296) >>> 0;
    return (LEmission.lowbias32((index ^ mixed) >>> 0) >>> 8) / 16777216;
  },

  aliveRange(time, rate, lifetime, start, maxParticles) {
    if (time < start) return [0, 0];
    const stop = Math.floor((time - start) * rate + EMISSION_EPSILON) + 1;
    let first = Math.max(0, Math.floor((time - lifetime - start) * rate + EMISSION_EPSILON) + 1);
    if (maxParticles !== null) first = Math.max(first, stop - maxParticles);
    return [first, Math.max(first, stop)];
  },

  lerp(a, b, u) {
    if (b === null) return a;
    if (Array.isArray(a)) return a.map((x, i) => x + (b[i] - x) * u);
    return a + (b - a) * u;
  },

  // The particles alive at `time`: world positions, colours and sizes (ParticleEmitter.frame_at);
  // poseAt(birth) is the emitter's world matrix (row-major) at a birth time.
  frame(e, time, poseAt) {
    const [first, stop] = LEmission.aliveRange(time, e.rate, e.lifetime, e.start,
      e.max_particles);
    const count = stop - first;
    const out = new Float32Array(count * POINT_FLOATS);
    const speed = LMath.norm(e.velocity);
    const axis = speed > 0 ? e.velocity.map((v) => v / speed) : [0, 1, 0];
    const helper = Math.abs(axis[1]) < 0.9 ? [0, 1, 0] : [1, 0, 0];
    const e1 = LMath.normalize(LMath.cross(axis, helper));
    const e2 = LMath.cross(axis, e1);
    const cosSpread = Math.cos(e.spread * (Math.PI / 180));
    for (let row = 0; row < count; row++) {
      const k = first + row;
      const birth = e.start + k / e.rate;
      const age = Math.max(time - birth, 0.0);
      const pose = poseAt(birth);
      let v = [0, 0, 0];
      if (speed > 0) {
        const cosT = 1.0 - LEmission.uniform(e.seed, k, 0) * (1.0 - cosSpread);
        const sinT = Math.sqrt(Math.max(0.0, 1.0 - cosT * cosT));
        const phi = 2.0 * Math.PI * LEmission.uniform(e.seed, k, 1);
        const s = speed * (1.0 + e.speed_spread * (2.0 * LEmission.uniform(e.seed, k, 2) - 1.0));
        const local = [0, 1, 2].map((i) => (cosT * axis[i] + sinT * Math.cos(phi) * e1[i]
          + sinT * Math.sin(phi) * e2[i]) * s);
        const lengths = [0, 1, 2].map((c) => Math.hypot(pose[c], pose[4 + c], pose[8 + c]));
        v = [0, 1, 2].map((i) => pose[i * 4] / lengths[0] * local[0]
          + pose[i * 4 + 1] / lengths[1] * local[1] + pose[i * 4 + 2] / lengths[2] * local[2]);
      }
      const p0 = [pose[3], pose[7], pose[11]];
      if (e.emit_radius > 0) {
        const r = e.emit_radius * Math.cbrt(LEmission.uniform(e.seed, k, 3));
        const z = 2.0 * LEmission.uniform(e.seed, k, 4) - 1.0;
        const s = Math.sqrt(Math.max(0.0, 1.0 - z * z));
        const phi = 2.0 * Math.PI * LEmission.uniform(e.seed, k, 5);
        p0[0] += r * s * Math.cos(phi);
        p0[1] += r * s * Math.sin(phi);
        p0[2] += r * z;
      }
      const life = age / e.lifetime;
      const rgb = LEmission.lerp(e.color, e.color_end, life);
      const at = row * POINT_FLOATS;
      for (let i = 0; i < 3; i++) {
        out[at + i] = p0[i] + v[i] * age + 0.5 * e.gravity[i] * age * age;
        out[at + 3 + i] = rgb[i];
      }
      out[at + 6] = LEmission.lerp(e.opacity, e.opacity_end, life);
      out[at + 7] = LEmission.lerp(e.size, e.size_end, life);
    }
    return out;
  },
};

class LPointsPass {
  constructor(renderer, arrays) {
    this.renderer = renderer;
    this.gl = renderer.gl;
    this.arrays = arrays; // node index -> Float32Array records of a Points node
    this.buffers = new Map();
    this.depthCopy = null; // { width, height, texture, fbo } for soft points
    this.fogging = null; // the fog uniforms while drawing after the fog (drawFogged)
  }

  // Translucent and additive points in a fogged frame (gl/passes/fogged_points.py): the
  // fogged `image` copied back into the scene target (every sample), the points drawn there
  // with the fog of their own depth, the target resolved again; returns the new image.
  drawFogged(scene, frame, viewProjection, image, fog) {
    const gl = this.gl, r = this.renderer;
    const copy = r.program("copy_color");
    gl.useProgram(copy.program);
    gl.activeTexture(gl.TEXTURE0 + POINT_SPRITE_UNIT);
    gl.bindTexture(gl.TEXTURE_2D, image.texture);
    r.set(copy, "u_color", POINT_SPRITE_UNIT);
    r.fullscreen(copy, r.draw);
    gl.enable(gl.DEPTH_TEST);
    gl.depthFunc(gl.LESS);
    this.fogging = r.fogValues(fog, frame.camera);
    this.draw(scene, frame, "blended", viewProjection);
    this.draw(scene, frame, "additive", viewProjection);
    this.fogging = null;
    gl.disable(gl.DEPTH_TEST);
    if (r.draw !== r.resolved) {
      gl.bindFramebuffer(gl.READ_FRAMEBUFFER, r.draw);
      gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, r.resolved);
      gl.blitFramebuffer(0, 0, r.width, r.height, 0, 0, r.width, r.height, gl.COLOR_BUFFER_BIT,
        gl.NEAREST);
    }
    return { texture: r.color, depth: r.depth, fbo: r.resolved };
  }

  // An animated property of a points record (web/points_data.POINT_PROPERTIES): the value
  // at the frame's time, applied to every live particle of an emitter as frame_at does.
  static animate(record, name, value) {
    if (record.kind === "sprite" && name === "color") record.color = [...value, 1.0];
    else if (record.kind === "sprite" && name === "size") {
      record.size = value[1];
      record.aspect = value[0] / value[1];
    } else record[name] = value;
  }

  // Copy the depth drawn so far (resolved from MSAA) for soft points to sample.
  copyDepth() {
    const gl = this.gl, r = this.renderer;
    let copy = this.depthCopy;
    if (!copy || copy.width !== r.width || copy.height !== r.height) {
      if (copy) {
        gl.deleteFramebuffer(copy.fbo);
        gl.deleteTexture(copy.texture);
      }
      const texture = r.texture2D(gl.DEPTH_COMPONENT24, gl.DEPTH_COMPONENT, gl.UNSIGNED_INT,
        gl.NEAREST);
      const fbo = gl.createFramebuffer();
      gl.bindFramebuffer(gl.FRAMEBUFFER, fbo);
      gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.TEXTURE_2D, texture, 0);
      copy = this.depthCopy = { width: r.width, height: r.height, texture, fbo };
    }
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, r.draw);
    gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, copy.fbo);
    gl.blitFramebuffer(0, 0, r.width, r.height, 0, 0, r.width, r.height, gl.DEPTH_BUFFER_BIT,
      gl.NEAREST);
    gl.bindFramebuffer(gl.FRAMEBUFFER, r.draw);
  }

  // Interleaved records of a Points node's arrays (positions, colours, sizes).
  static interleave(positions, colors, sizes) {
    const count = sizes.length;
    const out = new Float32Array(count * POINT_FLOATS);
    for (let i = 0; i < count; i++) {
      out.set(positions.subarray(i * 3, i * 3 + 3), i * POINT_FLOATS);
      out.set(colors.subarray(i * 4, i * 4 + 4), i * POINT_FLOATS + 3);
      out[i * POINT_FLOATS + 7] = sizes[i];
    }
    return out;
  }

  records(scene, item) {
    const record = item.record;
    if (record.kind === "points") return { data: this.arrays[item.node], model: item.world };
    if (record.kind === "sprite") {
      return { data: new Float32Array([0, 0, 0, ...record.color, record.size]), model: item.world };
    }
    const poseAt = scene.poseAt(item.node, item.world);
    return { data: LEmission.frame(record, scene.time, poseAt), model: LMath.identity() };
  }

  draw(scene, frame, phase, viewProjection) {
    const items = frame.points.filter((item) => item.record.phase === phase);
    if (!items.length) return;
    const gl = this.gl;
    gl.disable(gl.CULL_FACE);
    if (phase !== "opaque") {
      gl.enable(gl.BLEND);
      if (phase === "additive") gl.blendFunc(gl.ONE, gl.ONE);
      else gl.blendFunc(gl.ONE, gl.ONE_MINUS_SRC_ALPHA);
      gl.depthMask(false);
    }
    const camera = frame.camera;
    const worldToPixels = camera.projection[5] * this.renderer.height / 2.0;
    const soft = phase !== "opaque" && items.some((item) => item.record.soft > 0);
    if (soft) this.copyDepth();
    for (const item of items) {
      let { data, model } = this.records(scene, item);
      const count = data.length / POINT_FLOATS;
      if (count === 0) continue;
      if (item.record.sort && count > 1) data = LPointsPass.backToFront(data, camera.view, model);
      const fogged = this.fogging !== null;
      const program = this.renderer.program(fogged ? item.record.fog_program : item.record.program);
      gl.useProgram(program.program);
      const r = this.renderer;
      if (fogged) for (const [name, value] of Object.entries(this.fogging)) r.set(program, name, value);
      r.set(program, "u_model_view_projection", LMath.glMat4(LMath.multiply(viewProjection, model)));
      r.set(program, "u_viewport", [r.width, r.height]);
      r.set(program, "u_world_to_pixels", worldToPixels);
      r.set(program, "u_aspect", item.record.aspect);
      // an emitter's opacity is in its particles' colours (PointDraw's opacity is 1)
      r.set(program, "u_opacity", item.record.kind === "emitter" ? 1.0 : item.record.opacity);
      if (soft && item.record.soft > 0) {
        gl.activeTexture(gl.TEXTURE0 + POINT_DEPTH_UNIT);
        gl.bindTexture(gl.TEXTURE_2D, this.depthCopy.texture);
        r.set(program, "u_scene_depth", POINT_DEPTH_UNIT);
        r.set(program, "u_soft", item.record.soft);
        r.set(program, "u_camera_near", camera.near);
        r.set(program, "u_camera_far", camera.far);
        r.set(program, "u_perspective", camera.projection[15] === 0.0);
      }
      if (item.record.sprite !== null) {
        gl.activeTexture(gl.TEXTURE0 + POINT_SPRITE_UNIT);
        gl.bindTexture(gl.TEXTURE_2D, r.textures[item.record.sprite]);
        r.set(program, "u_sprite", POINT_SPRITE_UNIT);
      }
      gl.bindVertexArray(this.vertexArray(item, data));
      gl.drawArraysInstanced(gl.TRIANGLE_STRIP, 0, 4, count);
      gl.bindVertexArray(null);
    }
    gl.depthMask(true);
    gl.disable(gl.BLEND);
  }

  vertexArray(item, data) {
    const gl = this.gl;
    let entry = this.buffers.get(item.node);
    if (!entry) {
      const vao = gl.createVertexArray();
      const buffer = gl.createBuffer();
      gl.bindVertexArray(vao);
      gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
      const stride = POINT_FLOATS * 4;
      const layout = [["a_position", 3, 0], ["a_color", 4, 12], ["a_size", 1, 28]];
      for (const [name, size, offset] of layout) {
        const location = this.renderer.locations[name];
        gl.enableVertexAttribArray(location);
        gl.vertexAttribPointer(location, size, gl.FLOAT, false, stride, offset);
        gl.vertexAttribDivisor(location, 1);
      }
      gl.bindVertexArray(null);
      entry = { vao, buffer, data: null };
      this.buffers.set(item.node, entry);
    }
    if (entry.data !== data) { // a Points node's own arrays stay on the GPU
      gl.bindBuffer(gl.ARRAY_BUFFER, entry.buffer);
      gl.bufferData(gl.ARRAY_BUFFER, data, gl.DYNAMIC_DRAW);
      entry.data = data;
    }
    return entry.vao;
  }

  // The records ordered farthest first (view-space z ascending, stable: batching's order).
  static backToFront(data, view, model) {
    const count = data.length / POINT_FLOATS;
    const mv = LMath.multiply(view, model);
    const z = new Float64Array(count);
    for (let i = 0; i < count; i++) {
      const a = i * POINT_FLOATS;
      z[i] = mv[8] * data[a] + mv[9] * data[a + 1] + mv[10] * data[a + 2] + mv[11];
    }
    const order = Array.from({ length: count }, (_, i) => i).sort((a, b) => z[a] - z[b] || a - b);
    const out = new Float32Array(data.length);
    order.forEach((from, to) => out.set(data.subarray(from * POINT_FLOATS,
      (from + 1) * POINT_FLOATS), to * POINT_FLOATS));
    return out;
  }
}

// The record fields the page animates (web/points_data.POINT_PROPERTIES).
LPointsPass.ANIMATED = new Set(["opacity", "soft", "color", "size", "velocity", "gravity",
  "spread", "speed_spread", "emit_radius", "size_end", "color_end", "opacity_end"]);

// Lines (gl/passes/lines.py): each segment an instanced strip `width` pixels wide, opaque.
class LLinesPass {
  constructor(renderer) {
    this.renderer = renderer;
    this.gl = renderer.gl;
    this.buffers = new Map();
  }

  draw(frame, viewProjection) {
    if (!frame.lines.length) return;
    const gl = this.gl, r = this.renderer;
    gl.disable(gl.CULL_FACE);
    const program = r.program("lines");
    gl.useProgram(program.program);
    r.set(program, "u_viewport", [r.width, r.height]);
    for (const item of frame.lines) {
      const rec = item.record, p = item.points, c = rec.colorArray;
      const count = rec.starts.length;
      if (count === 0) continue;
      const data = new Float32Array(count * 14);
      for (let s = 0; s < count; s++) {
        const a = rec.starts[s], b = rec.ends[s], at = s * 14;
        data.set(p.subarray(a * 3, a * 3 + 3), at);
        data.set(p.subarray(b * 3, b * 3 + 3), at + 3);
        data.set(c.subarray(a * 4, a * 4 + 4), at + 6);
        data.set(c.subarray(b * 4, b * 4 + 4), at + 10);
      }
      r.set(program, "u_model_view_projection",
        LMath.glMat4(LMath.multiply(viewProjection, item.world)));
      r.set(program, "u_width", rec.width);
      gl.bindVertexArray(this.vertexArray(item.node, data));
      gl.drawArraysInstanced(gl.TRIANGLE_STRIP, 0, 4, count);
      gl.bindVertexArray(null);
    }
  }

  vertexArray(node, data) {
    const gl = this.gl;
    let entry = this.buffers.get(node);
    if (!entry) {
      const vao = gl.createVertexArray();
      const buffer = gl.createBuffer();
      gl.bindVertexArray(vao);
      gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
      const layout = [["a_start", 3, 0], ["a_end", 3, 12], ["a_start_color", 4, 24],
        ["a_end_color", 4, 40]];
      for (const [name, size, offset] of layout) {
        const location = this.renderer.locations[name];
        gl.enableVertexAttribArray(location);
        gl.vertexAttribPointer(location, size, gl.FLOAT, false, 56, offset);
        gl.vertexAttribDivisor(location, 1);
      }
      gl.bindVertexArray(null);
      entry = { vao, buffer };
      this.buffers.set(node, entry);
    }
    gl.bindBuffer(gl.ARRAY_BUFFER, entry.buffer);
    gl.bufferData(gl.ARRAY_BUFFER, data, gl.DYNAMIC_DRAW);
    return entry.vao;
  }
}
