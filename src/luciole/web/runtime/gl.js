// luciole page runtime: the WebGL2 side, the same passes as gl/renderer.py in the same
// order: scene pass (multisampled), hull outlines in it, resolve, fog or underwater, sRGB
// output (opt-in), then the image copied to the canvas. Programs are luciole's own,
// translated to GLSL ES 3.00 at export time.
"use strict";

const LIGHT_BLOCK_BINDING = 0;
const LIGHT_UNIT = 0, CLUSTER_UNIT = 1, FIRST_MATERIAL_UNIT = 2, POST_UNIT = 0;
// Every samplerCube no material binds points here (an empty cube): samplers of two types on
// one unit would make WebGL refuse the draw.
const EMPTY_CUBE_UNIT = 15;

class LRenderer {
  constructor(canvas, data, blobs) {
    const gl = canvas.getContext("webgl2", {
      antialias: false, alpha: false, depth: false, preserveDrawingBuffer: false,
    });
    if (!gl) throw new Error("this browser has no WebGL2");
    this.gl = gl;
    this.data = data;
    // Bound before linking (the exporter's one table), so a vertex array serves every program.
    this.locations = data.attribute_locations;
    this.canvas = canvas;
    this.sizeToScreen();
    this.floatTargets = !!gl.getExtension("EXT_color_buffer_float");
    this.samples = Math.min(data.samples, gl.getParameter(gl.MAX_SAMPLES));
    this.programs = {}; // compiled on first use (a page compiles only what it draws)
    this.geometries = data.geometries.map((g, i) => this.uploadGeometry(g, blobs.geometries[i]));
    this.textures = data.textures.map((t, i) => this.uploadTexture(t, blobs.textures[i]));
    this.cubes = data.cubes.map((c, i) => this.uploadCube(c, blobs.cubes[i]));
    // StandardMaterial's image-based light: the desktop's prefiltered cubes and BRDF table
    // (web/environment_data.py), half floats
    this.environmentLights = data.environment_lights.map(
      (e, i) => this.uploadPrefiltered(e, blobs.environment_lights[i]));
    this.brdfLut = data.brdf_lut ? this.uploadBrdfLut(data.brdf_lut, blobs.brdf_lut) : null;
    this.pointsPass = new LPointsPass(this, blobs.points || {});
    this.morphs = data.morphs.map((m, i) => this.uploadFloats(m.width, m.height, blobs.morphs[i]));
    this.jointTexture = null; // rewritten for every skinned draw
    this.linesPass = new LLinesPass(this);
    gl.activeTexture(gl.TEXTURE0 + EMPTY_CUBE_UNIT);
    gl.bindTexture(gl.TEXTURE_CUBE_MAP, this.uploadCube(
      { size: 1, srgb: false, filter: "nearest" }, new Uint8Array(24)));
    this.lightTexture = gl.createTexture();
    this.lightBlock = gl.createBuffer();
    this.lightRows = 0;
    this.clusterCells = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, this.clusterCells);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32UI, 1, 1, 0, gl.RGBA_INTEGER, gl.UNSIGNED_INT,
      new Uint32Array(4));
    this.emptyVao = gl.createVertexArray();
    this.shadowPass = data.shadows ? new LShadowPass(this) : null; // shadows.js
    this.makeTargets();
  }

  // The drawing buffer: the canvas's CSS size (data.size) times the screen's pixel ratio, so
  // a HiDPI screen shows it sharp; outline widths, given in CSS pixels, scale with it. True
  // when the size changed (the page calls it every frame: a window moved to another screen).
  sizeToScreen() {
    const ratio = window.devicePixelRatio > 0 ? window.devicePixelRatio : 1;
    const width = Math.max(1, Math.round(this.data.size[0] * ratio));
    const height = Math.max(1, Math.round(this.data.size[1] * ratio));
    if (width === this.width && height === this.height) return false;
    this.width = width;
    this.height = height;
    this.pixelRatio = width / this.data.size[0];
    this.canvas.width = width;
    this.canvas.height = height;
    return true;
  }

  // Targets at the new size after sizeToScreen() changed it (the old ones deleted).
  resize() {
    const gl = this.gl;
    for (const texture of [this.color, this.depth, this.postColor]) gl.deleteTexture(texture);
    for (const fbo of new Set([this.resolved, this.post, this.draw])) gl.deleteFramebuffer(fbo);
    for (const rb of this.renderbuffers) gl.deleteRenderbuffer(rb);
    this.screenOutlines = null; // its buffers are made at the size of the first use
    this.makeTargets();
  }

  // -- resources --------------------------------------------------------------------------
  // `unrolled`: the variant with the light loops written out for the exported light counts
  // (web/unroll.py), where the program has one; SwiftShader runs it several times faster.
  program(name, unrolled = false) {
    const source = this.data.programs[name];
    const key = unrolled && source.unrolled ? `${name}|unrolled` : name;
    if (!(key in this.programs)) {
      const fragment = key === name ? source.fragment : source.unrolled;
      this.programs[key] = this.compile(key, source.vertex, fragment);
    }
    return this.programs[key];
  }

  compile(name, vertex, fragment) {
    const gl = this.gl;
    const stage = (type, text) => {
      const shader = gl.createShader(type);
      gl.shaderSource(shader, text);
      gl.compileShader(shader);
      if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) {
        throw new Error(`${name}: ${gl.getShaderInfoLog(shader)}`);
      }
      return shader;
    };
    const program = gl.createProgram();
    gl.attachShader(program, stage(gl.VERTEX_SHADER, vertex));
    gl.attachShader(program, stage(gl.FRAGMENT_SHADER, fragment));
    for (const [attribute, location] of Object.entries(this.locations)) {
      gl.bindAttribLocation(program, location, attribute);
    }
    gl.linkProgram(program);
    if (!gl.getProgramParameter(program, gl.LINK_STATUS)) {
      throw new Error(`${name}: ${gl.getProgramInfoLog(program)}`);
    }
    const block = gl.getUniformBlockIndex(program, "LightBlock");
    if (block !== gl.INVALID_INDEX) gl.uniformBlockBinding(program, block, LIGHT_BLOCK_BINDING);
    const shadowBlock = gl.getUniformBlockIndex(program, "ShadowBlock");
    if (shadowBlock !== gl.INVALID_INDEX) {
      gl.uniformBlockBinding(program, shadowBlock, SHADOW_BLOCK_BINDING);
    }
    const uniforms = {};
    const count = gl.getProgramParameter(program, gl.ACTIVE_UNIFORMS);
    for (let i = 0; i < count; i++) {
      const info = gl.getActiveUniform(program, i);
      const base = info.name.replace(/\[0\]$/, "");
      uniforms[base] = { location: gl.getUniformLocation(program, info.name), type: info.type };
      if (info.type === gl.SAMPLER_CUBE) {
        gl.useProgram(program);
        gl.uniform1i(uniforms[base].location, EMPTY_CUBE_UNIT);
      }
    }
    return { name, program, uniforms };
  }

  uploadGeometry(record, arrays) {
    const gl = this.gl;
    const vao = gl.createVertexArray();
    gl.bindVertexArray(vao);
    for (const [name, { array, size }] of Object.entries(arrays.attributes)) {
      const location = this.locations[name];
      const buffer = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
      gl.bufferData(gl.ARRAY_BUFFER, array, gl.STATIC_DRAW);
      gl.enableVertexAttribArray(location);
      gl.vertexAttribPointer(location, size, gl.FLOAT, false, 0, 0);
    }
    const indices = gl.createBuffer();
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, indices);
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, arrays.indices, gl.STATIC_DRAW);
    gl.bindVertexArray(null);
    return { vao, count: record.count };
  }

  // An RGBA32F data texture, read with texelFetch (morph deltas, joint matrices).
  uploadFloats(width, height, texels, texture = null) {
    const gl = this.gl;
    texture = texture || gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, texture);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, width, height, 0, gl.RGBA, gl.FLOAT, texels);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
    return texture;
  }

  // A skinned or morphed mesh's joint matrices and morph weights (vertex_deformation.glsl),
  // laid out as render/deformation_layout.py does for the desktop.
  bindDeformation(program, item) {
    const gl = this.gl;
    if (item.joints) {
      const texels = new Float32Array(16 * item.joints.length);
      item.joints.forEach((m, j) => {
        for (let c = 0; c < 4; c++) {
          for (let r = 0; r < 4; r++) texels[16 * j + 4 * c + r] = m[4 * r + c];
        }
      });
      gl.activeTexture(gl.TEXTURE0 + this.data.texture_units.joint_matrices);
      this.jointTexture = this.uploadFloats(4, item.joints.length, texels, this.jointTexture);
      this.set(program, "u_joint_matrices", this.data.texture_units.joint_matrices);
    }
    const morph = item.mesh.morph;
    if (morph !== undefined) {
      const record = this.data.morphs[morph];
      gl.activeTexture(gl.TEXTURE0 + this.data.texture_units.morph_deltas);
      gl.bindTexture(gl.TEXTURE_2D, this.morphs[morph]);
      const weights = new Float32Array(32);
      (item.morphWeights || []).forEach((w, t) => { weights[t] = w; });
      this.set(program, "u_morph_deltas", this.data.texture_units.morph_deltas);
      this.set(program, "u_morph_count", record.count);
      this.set(program, "u_morph_width", record.width);
      this.set(program, "u_morph_rows", record.rows);
      this.set(program, "u_morph_weights", weights);
    }
  }

  uploadTexture(record, pixels) {
    const gl = this.gl;
    const texture = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, texture);
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
    const internal = record.srgb ? gl.SRGB8_ALPHA8 : gl.RGBA8;
    gl.texImage2D(gl.TEXTURE_2D, 0, internal, record.width, record.height, 0, gl.RGBA,
      gl.UNSIGNED_BYTE, pixels);
    const filters = {
      nearest: [gl.NEAREST, gl.NEAREST],
      linear: [gl.LINEAR, gl.LINEAR],
      mipmap: [gl.LINEAR_MIPMAP_LINEAR, gl.LINEAR],
    }[record.filter];
    if (record.filter === "mipmap") gl.generateMipmap(gl.TEXTURE_2D);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, filters[0]);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, filters[1]);
    // per axis (u, v); mirrored repeat is folded in the shader, as on the desktop
    const wrap = record.repeat.map((repeat) => (repeat ? gl.REPEAT : gl.CLAMP_TO_EDGE));
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, wrap[0]);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, wrap[1]);
    return texture;
  }

  // Faces in GL slot order, as gl/cube_texture_cache.gl_face_data lays them out; a float
  // (HDR) cube's as half floats (RGBA16F, filtered by every WebGL2).
  uploadCube(record, faces) {
    const gl = this.gl;
    const texture = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_CUBE_MAP, texture);
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
    const n = record.size, faceValues = n * n * 4;
    let internal = record.srgb ? gl.SRGB8_ALPHA8 : gl.RGBA8, type = gl.UNSIGNED_BYTE;
    if (record.half) {
      internal = gl.RGBA16F;
      type = gl.HALF_FLOAT;
      faces = new Uint16Array(faces.buffer, faces.byteOffset, faces.byteLength / 2);
    }
    for (let i = 0; i < 6; i++) {
      gl.texImage2D(gl.TEXTURE_CUBE_MAP_POSITIVE_X + i, 0, internal, n, n, 0, gl.RGBA,
        type, faces.subarray(i * faceValues, (i + 1) * faceValues));
    }
    const filters = {
      nearest: [gl.NEAREST, gl.NEAREST],
      linear: [gl.LINEAR, gl.LINEAR],
      mipmap: [gl.LINEAR_MIPMAP_LINEAR, gl.LINEAR],
    }[record.filter];
    if (record.filter === "mipmap") gl.generateMipmap(gl.TEXTURE_CUBE_MAP);
    gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MIN_FILTER, filters[0]);
    gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MAG_FILTER, filters[1]);
    for (const wrap of [gl.TEXTURE_WRAP_S, gl.TEXTURE_WRAP_T, gl.TEXTURE_WRAP_R]) {
      gl.texParameteri(gl.TEXTURE_CUBE_MAP, wrap, gl.CLAMP_TO_EDGE);
    }
    return texture;
  }

  // A prefiltered environment (gl/environment_maps.py): every level of the six faces, as
  // the desktop drew them, sampled trilinearly by textureLod (image_based_light.glsl).
  uploadPrefiltered(record, halves) {
    const gl = this.gl;
    const texture = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_CUBE_MAP, texture);
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
    let at = 0;
    for (let level = 0; level < record.levels; level++) {
      const n = Math.max(record.size >> level, 1), faceValues = n * n * 4;
      for (let i = 0; i < 6; i++) {
        gl.texImage2D(gl.TEXTURE_CUBE_MAP_POSITIVE_X + i, level, gl.RGBA16F, n, n, 0, gl.RGBA,
          gl.HALF_FLOAT, halves.subarray(at, at + faceValues));
        at += faceValues;
      }
    }
    gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MAX_LEVEL, record.levels - 1);
    gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MIN_FILTER, gl.LINEAR_MIPMAP_LINEAR);
    gl.texParameteri(gl.TEXTURE_CUBE_MAP, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
    for (const wrap of [gl.TEXTURE_WRAP_S, gl.TEXTURE_WRAP_T, gl.TEXTURE_WRAP_R]) {
      gl.texParameteri(gl.TEXTURE_CUBE_MAP, wrap, gl.CLAMP_TO_EDGE);
    }
    return texture;
  }

  // The split-sum table (rows roughness, columns N.V), RG16F, linear, clamped.
  uploadBrdfLut(record, halves) {
    const gl = this.gl;
    const texture = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, texture);
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RG16F, record.size, record.size, 0, gl.RG,
      gl.HALF_FLOAT, halves);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
    return texture;
  }

  texture2D(internal, format, type, filter) {
    const gl = this.gl;
    const texture = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, texture);
    gl.texImage2D(gl.TEXTURE_2D, 0, internal, this.width, this.height, 0, format, type, null);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, filter);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, filter);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
    return texture;
  }

  framebuffer(color, depth) {
    const gl = this.gl;
    const fbo = gl.createFramebuffer();
    gl.bindFramebuffer(gl.FRAMEBUFFER, fbo);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, color, 0);
    if (depth) {
      gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.TEXTURE_2D, depth, 0);
    }
    return fbo;
  }

  // The scene target (colour and depth textures; a multisampled framebuffer drawn first and
  // resolved into them when samples > 0) and one more colour target for the post passes.
  makeTargets() {
    const gl = this.gl;
    // sRGB output and HDR frames (tone mapping, an exposure) keep linear light in half
    // floats until the output pass, as the desktop's target does
    const float = (this.data.colorspace === "srgb" || this.data.hdr) && this.floatTargets;
    if (this.data.hdr && !this.floatTargets && !this.warnedHdr) {
      this.warnedHdr = true;
      console.warn("luciole: this browser cannot render to float targets: light above 1 is "
        + "clamped before tone mapping");
    }
    this.colorFormat = float ? [gl.RGBA16F, gl.RGBA, gl.HALF_FLOAT] : [gl.RGBA8, gl.RGBA,
      gl.UNSIGNED_BYTE];
    const color = () => this.texture2D(...this.colorFormat, gl.NEAREST);
    this.color = color();
    this.depth = this.texture2D(gl.DEPTH_COMPONENT24, gl.DEPTH_COMPONENT, gl.UNSIGNED_INT,
      gl.NEAREST);
    this.resolved = this.framebuffer(this.color, this.depth);
    this.postColor = color();
    this.post = this.framebuffer(this.postColor, null);
    this.draw = this.resolved;
    this.renderbuffers = [];
    // Without a pass after the scene pass (no fog, no screen outline, linear output) the
    // multisampled colour is resolved straight onto the canvas: the same RGB8 format, one
    // full-screen copy fewer.
    const data = this.data;
    this.direct = this.samples > 0 && data.fog === null && data.colorspace === "linear"
      && !data.hdr && !data.outlines.some((outline) => outline.method === "screen");
    if (this.samples > 0) {
      this.draw = gl.createFramebuffer();
      gl.bindFramebuffer(gl.FRAMEBUFFER, this.draw);
      const buffer = (format, attachment) => {
        const rb = gl.createRenderbuffer();
        this.renderbuffers.push(rb);
        gl.bindRenderbuffer(gl.RENDERBUFFER, rb);
        gl.renderbufferStorageMultisample(gl.RENDERBUFFER, this.samples, format, this.width,
          this.height);
        gl.framebufferRenderbuffer(gl.FRAMEBUFFER, attachment, gl.RENDERBUFFER, rb);
      };
      buffer(this.direct ? gl.RGB8 : this.colorFormat[0], gl.COLOR_ATTACHMENT0);
      buffer(gl.DEPTH_COMPONENT24, gl.DEPTH_ATTACHMENT);
    }
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  }

  // -- uniforms ---------------------------------------------------------------------------
  set(program, name, value) {
    const u = program.uniforms[name];
    if (!u) return;
    const gl = this.gl;
    const v = typeof value === "boolean" ? Number(value) : value;
    const list = Array.isArray(v) || ArrayBuffer.isView(v) ? v : [v];
    switch (u.type) {
      case gl.FLOAT: gl.uniform1fv(u.location, list); break;
      case gl.FLOAT_VEC2: gl.uniform2fv(u.location, list); break;
      case gl.FLOAT_VEC3: gl.uniform3fv(u.location, list); break;
      case gl.FLOAT_VEC4: gl.uniform4fv(u.location, list); break;
      case gl.FLOAT_MAT3: gl.uniformMatrix3fv(u.location, false, list); break;
      case gl.FLOAT_MAT4: gl.uniformMatrix4fv(u.location, false, list); break;
      case gl.INT_VEC2: gl.uniform2iv(u.location, list); break;
      case gl.INT_VEC3: gl.uniform3iv(u.location, list); break;
      default: gl.uniform1iv(u.location, list.map((x) => Math.trunc(x)));
    }
  }

  // The records to the uniform block (sized for its whole capacity, as WebGL requires), or
  // past its capacity to the data texture.
  uploadLights(lights) {
    const gl = this.gl;
    if (!this.data.lights_in_texture) {
      gl.bindBuffer(gl.UNIFORM_BUFFER, this.lightBlock);
      if (!this.lightBlockSized) {
        this.lightBlockSized = true;
        gl.bufferData(gl.UNIFORM_BUFFER, this.data.light_block_capacity * lights.texels * 16,
          gl.DYNAMIC_DRAW);
      }
      gl.bufferSubData(gl.UNIFORM_BUFFER, 0, lights.records.subarray(0,
        lights.count * lights.texels * 4));
      gl.bindBufferBase(gl.UNIFORM_BUFFER, LIGHT_BLOCK_BINDING, this.lightBlock);
      return;
    }
    const perRow = this.data.lights_per_row;
    const texels = lights.texels;
    const rows = Math.max(1, Math.ceil(lights.count / perRow));
    const data = new Float32Array(rows * perRow * texels * 4);
    data.set(lights.records.subarray(0, lights.count * texels * 4));
    gl.activeTexture(gl.TEXTURE0 + LIGHT_UNIT);
    gl.bindTexture(gl.TEXTURE_2D, this.lightTexture);
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 4);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, perRow * texels, rows, 0, gl.RGBA,
      gl.FLOAT, data);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
    gl.activeTexture(gl.TEXTURE0 + CLUSTER_UNIT);
    gl.bindTexture(gl.TEXTURE_2D, this.clusterCells);
  }

  bindLights(program, lights) {
    const [directional, point, spot] = lights.counts;
    this.set(program, "u_lights", LIGHT_UNIT);
    this.set(program, "u_cluster_cells", CLUSTER_UNIT);
    this.set(program, "u_clustered", 0);
    this.set(program, "u_directional_count", directional);
    this.set(program, "u_point_count", point);
    this.set(program, "u_spot_count", spot);
    this.set(program, "u_global_point_count", point);
    this.set(program, "u_global_spot_count", spot);
  }

  bindMaterial(program, material) {
    const gl = this.gl;
    let unit = FIRST_MATERIAL_UNIT;
    for (const [name, value] of Object.entries(material.uniforms)) {
      if (material.samplers.includes(name)) {
        gl.activeTexture(gl.TEXTURE0 + unit);
        gl.bindTexture(gl.TEXTURE_2D, this.textures[value]);
        this.set(program, name, unit);
        unit += 1;
      } else {
        this.set(program, name, value);
      }
    }
    for (const [name, index] of Object.entries(material.cubes)) {
      gl.activeTexture(gl.TEXTURE0 + unit);
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, this.cubes[index]);
      this.set(program, name, unit);
      unit += 1;
    }
    if (material.environment_light !== undefined && program.uniforms.u_prefiltered_environment) {
      gl.activeTexture(gl.TEXTURE0 + unit);
      gl.bindTexture(gl.TEXTURE_CUBE_MAP, this.environmentLights[material.environment_light]);
      this.set(program, "u_prefiltered_environment", unit);
      gl.activeTexture(gl.TEXTURE0 + unit + 1);
      gl.bindTexture(gl.TEXTURE_2D, this.brdfLut);
      this.set(program, "u_brdf_lut", unit + 1);
      this.set(program, "u_environment_intensity", this.environmentIntensity);
    }
  }

  // -- the frame --------------------------------------------------------------------------
  // `frame`: LScene.frame() with `camera` possibly replaced by the orbit camera's.
  render(scene, frame) {
    const gl = this.gl;
    const camera = frame.camera;
    const viewProjection = LMath.multiply(camera.projection, camera.view);
    // the shadow maps first: they fill the lights' shadow fields (shadows.js)
    const shadowed = this.shadowPass !== null && this.shadowPass.update(scene, frame, camera);
    this.uploadLights(frame.lights);
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.draw);
    gl.viewport(0, 0, this.width, this.height);
    const bg = scene.background.map((c) => Math.min(Math.max(c, 0), 1));
    this.exposure = camera.exposure || 0.0; // stops, for the output pass
    this.environmentIntensity = scene.environmentIntensity; // for bindMaterial
    this.background = this.data.skybox !== null ? [0, 0, 0] : bg;
    // an HDR frame is cleared to alpha 0: the output pass lays the clear colour under what
    // covers each pixel, not tone mapped (gl/passes/present.tone_map)
    if (this.data.hdr) gl.clearColor(0.0, 0.0, 0.0, 0.0);
    else gl.clearColor(bg[0], bg[1], bg[2], 1.0);
    gl.clearDepth(1.0);
    gl.depthMask(true);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    gl.enable(gl.DEPTH_TEST);
    gl.depthFunc(gl.LESS);
    const prepared = new Set();
    const exported = this.data.unrolled_light_counts;
    const unrolled = exported !== null
      && frame.lights.counts.every((count, kind) => count === exported[kind]);
    const receiving = new Map(); // shadowed program -> the u_receive_shadow it holds
    const draw = (item, cull) => {
      const material = scene.materials[item.mesh.material];
      // a mesh whose geometry has vertex colours names its own variant of the program
      let name = item.mesh.program ?? material.program;
      // a frame with shadow maps: the variant sampling them (as the desktop's lit_program)
      if (shadowed) name = this.data.programs[name].shadowed ?? name;
      const program = this.program(name, unrolled);
      gl.useProgram(program.program);
      if (!prepared.has(program)) {
        prepared.add(program);
        this.bindLights(program, frame.lights);
        this.set(program, "u_view_projection", LMath.glMat4(viewProjection));
        this.set(program, "u_camera_position", camera.eye);
        if (shadowed) this.shadowPass.bind(program, camera);
      }
      if (shadowed) {
        const receive = item.mesh.receive_shadow !== false;
        if (receiving.get(program) !== receive) {
          receiving.set(program, receive);
          this.set(program, "u_receive_shadow", receive);
        }
      }
      this.bindMaterial(program, material);
      if (item.joints || item.mesh.morph !== undefined) this.bindDeformation(program, item);
      this.drawSurface(item, cull);
    };
    // Faces culled as visibility.cull_faces decides (the same picture either way for opaque
    // meshes; for transparent ones it decides between one pass and two).
    const reach = LMath.nearReach(viewProjection, camera.eye);
    const view = camera.view;
    const items = frame.meshes.map((item, index) => {
      const side = scene.materials[item.mesh.material].side;
      const distance = LMath.norm([0, 1, 2].map((k) => item.centre[k] - camera.eye[k]));
      const outside = distance > item.radius + reach;
      const cull = side === null || side === undefined
        ? (item.closed && outside ? "back" : null)
        : { front: "back", back: "front", both: null }[side];
      const depth = -(item.centre[0] * view[8] + item.centre[1] * view[9]
        + item.centre[2] * view[10] + view[11]);
      return { ...item, index, cull, depth };
    });
    const opaque = LRenderer.frontToBack(scene, items.filter(
      (item) => !scene.materials[item.mesh.material].transparent));
    for (const item of opaque) draw(item, item.cull);
    this.pointsPass.draw(scene, frame, "opaque", viewProjection);
    this.linesPass.draw(frame, viewProjection);
    if (this.data.skybox !== null) this.drawSkybox(viewProjection);
    // Transparent meshes: premultiplied "over", back to front, depth tested but not written,
    // a two-sided one back faces first (gl/renderer.py and batching.two_sided_passes).
    const transparent = items.filter((item) => scene.materials[item.mesh.material].transparent)
      .sort((a, b) => b.depth - a.depth);
    if (transparent.length) {
      gl.enable(gl.BLEND);
      gl.blendFunc(gl.ONE, gl.ONE_MINUS_SRC_ALPHA);
      gl.depthMask(false);
      for (const item of transparent) {
        if (item.cull === null) {
          draw(item, "front");
          draw(item, "back");
        } else {
          draw(item, item.cull);
        }
      }
      gl.depthMask(true);
      gl.disable(gl.BLEND);
    }
    // translucent and additive points in fog: drawn after it, fogged themselves (points.js)
    const lateFog = scene.activeFog(camera.eye);
    const late = lateFog ? frame.points.filter((p) => p.record.phase !== "opaque") : [];
    if (!late.length) {
      this.pointsPass.draw(scene, frame, "blended", viewProjection);
      this.pointsPass.draw(scene, frame, "additive", viewProjection);
    }
    if (scene.chain.outlines) this.drawHulls(scene, frame, viewProjection);
    gl.disable(gl.CULL_FACE);
    gl.disable(gl.DEPTH_TEST);
    const screen = LScreenOutlines.planned(scene, items);
    const fog = scene.activeFog(camera.eye);
    if (screen.size && !this.floatTargets && !this.warnedOutlines) {
      this.warnedOutlines = true; // the exporter cannot know the browser's formats
      console.warn("luciole: this browser cannot render to float targets: no screen outlines");
    }
    const outlined = screen.size && this.floatTargets;
    if (this.direct) {
      this.present({ fbo: this.draw });
      return;
    }
    if (this.draw !== this.resolved) {
      gl.bindFramebuffer(gl.READ_FRAMEBUFFER, this.draw);
      gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, this.resolved);
      gl.blitFramebuffer(0, 0, this.width, this.height, 0, 0, this.width, this.height,
        gl.COLOR_BUFFER_BIT, gl.NEAREST);
      if (fog || outlined) { // the passes after this one that read the scene's depth
        gl.blitFramebuffer(0, 0, this.width, this.height, 0, 0, this.width, this.height,
          gl.DEPTH_BUFFER_BIT, gl.NEAREST);
      }
    }
    let image = { texture: this.color, depth: this.depth, fbo: this.resolved };
    if (outlined) {
      this.screenOutlines = this.screenOutlines || new LScreenOutlines(this);
      image = this.screenOutlines.apply(scene, items, screen, camera, viewProjection, image);
    }
    if (fog) image = this.applyFog(fog, camera, image);
    if (late.length) image = this.pointsPass.drawFogged(scene, frame, viewProjection, image, fog);
    this.present(image);
  }

  // Opaque items in batching.py's order: grouped by program, then by material, front to back
  // within a group, the groups nearest first (the depth test then rejects hidden fragments
  // before they are shaded).
  static frontToBack(scene, opaque) {
    const nearest = (key) => {
      const found = new Map();
      for (const item of opaque) {
        const k = key(item);
        found.set(k, Math.min(found.has(k) ? found.get(k) : Infinity, item.depth));
      }
      return found;
    };
    const program = (item) => scene.materials[item.mesh.material].program;
    const material = (item) => item.mesh.material;
    const programs = nearest(program), materials = nearest(material);
    const order = (x, y) => (x < y ? -1 : x > y ? 1 : 0);
    return opaque.slice().sort((a, b) => programs.get(program(a)) - programs.get(program(b))
      || order(program(a), program(b)) || materials.get(material(a)) - materials.get(material(b))
      || material(a) - material(b) || a.depth - b.depth);
  }

  // The background cube behind every opaque surface: a far-plane triangle, depth test <=.
  drawSkybox(viewProjection) {
    const gl = this.gl;
    const program = this.program("skybox");
    gl.useProgram(program.program);
    gl.activeTexture(gl.TEXTURE0 + FIRST_MATERIAL_UNIT);
    gl.bindTexture(gl.TEXTURE_CUBE_MAP, this.cubes[this.data.skybox]);
    this.set(program, "u_skybox", FIRST_MATERIAL_UNIT);
    this.set(program, "u_inverse_view_projection", LMath.glMat4(LMath.invert(viewProjection)));
    this.set(program, "u_viewport", [this.width, this.height]);
    gl.disable(gl.CULL_FACE);
    gl.depthFunc(gl.LEQUAL);
    gl.bindVertexArray(this.emptyVao);
    gl.drawArrays(gl.TRIANGLES, 0, 3);
    gl.bindVertexArray(null);
    gl.depthFunc(gl.LESS);
  }

  drawSurface(item, cull) {
    const gl = this.gl;
    const m = item.model;
    const n = LMath.normalMatrix(m);
    for (let c = 0; c < 4; c++) {
      gl.vertexAttrib4f(this.locations.i_model + c, m[c], m[4 + c], m[8 + c], m[12 + c]);
    }
    for (let c = 0; c < 3; c++) {
      gl.vertexAttrib3f(this.locations.i_normal_matrix + c, n[c], n[3 + c], n[6 + c]);
    }
    gl.vertexAttrib1f(this.locations.i_item, item.index);
    gl.frontFace(LMath.determinant3(m) < 0 ? gl.CW : gl.CCW);
    if (cull) {
      gl.enable(gl.CULL_FACE);
      gl.cullFace(cull === "back" ? gl.BACK : gl.FRONT);
    } else {
      gl.disable(gl.CULL_FACE);
    }
    const geometry = this.geometries[item.mesh.geometry];
    gl.bindVertexArray(geometry.vao);
    gl.drawElements(gl.TRIANGLES, geometry.count, gl.UNSIGNED_INT, 0);
    gl.bindVertexArray(null);
  }

  drawHulls(scene, frame, viewProjection) {
    const gl = this.gl;
    const program = this.program("outline_hull");
    let started = false;
    for (const item of frame.meshes) {
      if (item.mesh.hull === undefined) continue;
      const outline = scene.outlines[item.mesh.outline];
      if (!outline.enabled || !(outline.width > 0)) continue;
      if (!started) {
        started = true;
        gl.useProgram(program.program);
        this.set(program, "u_view_projection", LMath.glMat4(viewProjection));
        this.set(program, "u_viewport", [this.width, this.height]);
        gl.enable(gl.CULL_FACE);
        gl.frontFace(gl.CCW);
      }
      const m = item.model;
      const n = LMath.normalMatrix(m);
      gl.cullFace(LMath.determinant3(m) < 0 ? gl.BACK : gl.FRONT);
      this.set(program, "u_model", LMath.glMat4(m));
      this.set(program, "u_normal_matrix", [n[0], n[3], n[6], n[1], n[4], n[7], n[2], n[5], n[8]]);
      this.set(program, "u_width", outline.width * this.pixelRatio);
      this.set(program, "u_outline_color", outline.color);
      const hull = this.geometries[item.mesh.hull];
      gl.bindVertexArray(hull.vao);
      gl.drawElements(gl.TRIANGLES, hull.count, gl.UNSIGNED_INT, 0);
      gl.bindVertexArray(null);
    }
    gl.cullFace(gl.BACK);
  }

  fullscreen(program, destination) {
    const gl = this.gl;
    gl.bindFramebuffer(gl.FRAMEBUFFER, destination);
    gl.viewport(0, 0, this.width, this.height);
    gl.bindVertexArray(this.emptyVao);
    gl.drawArrays(gl.TRIANGLES, 0, 3);
    gl.bindVertexArray(null);
  }

  applyFog(fog, camera, image) {
    const gl = this.gl;
    const program = this.program("fog");
    gl.useProgram(program.program);
    gl.activeTexture(gl.TEXTURE0 + POST_UNIT);
    gl.bindTexture(gl.TEXTURE_2D, image.texture);
    gl.activeTexture(gl.TEXTURE0 + POST_UNIT + 1);
    gl.bindTexture(gl.TEXTURE_2D, image.depth);
    const values = { u_color: POST_UNIT, u_depth: POST_UNIT + 1, ...this.fogValues(fog, camera) };
    for (const [name, value] of Object.entries(values)) this.set(program, name, value);
    this.fullscreen(program, this.post);
    return { texture: this.postColor, depth: image.depth, fbo: this.post };
  }

  // The uniforms of fog_equations for `fog` seen by `camera` (the fog pass's and the
  // fogged points', as gl/passes/fog_pass.fog_uniforms).
  fogValues(fog, camera) {
    const p = camera.projection;
    const values = {
      u_viewport: [this.width, this.height],
      u_camera_near: camera.near,
      u_camera_far: camera.far,
      u_perspective: p[15] === 0.0,
      u_inverse_focal: [1.0 / p[0], 1.0 / p[5]],
    };
    if (fog.underwater) {
      Object.assign(values, {
        u_mode: 4, u_absorption: fog.absorption, u_scatter_color: fog.scatter_color,
        u_density: fog.density,
      });
    } else {
      Object.assign(values, {
        u_mode: fog.mode, u_fog_color: fog.color, u_fog_near: fog.near, u_fog_far: fog.far,
        u_density: fog.density, u_fog_background: fog.fog_background,
      });
    }
    return values;
  }

  // The finished image onto the canvas: exposed and tone mapped in an HDR page
  // (gl/passes/present.tone_map), else sRGB-encoded first when asked for.
  present(image) {
    const gl = this.gl;
    if (this.data.hdr) {
      const program = this.program("output_tone_mapped");
      gl.useProgram(program.program);
      gl.activeTexture(gl.TEXTURE0 + POST_UNIT);
      gl.bindTexture(gl.TEXTURE_2D, image.texture);
      this.set(program, "u_color", POST_UNIT);
      this.set(program, "u_exposure_scale", Math.pow(2.0, this.exposure));
      this.set(program, "u_background", this.background);
      this.fullscreen(program, null);
      return;
    }
    if (this.data.colorspace === "srgb") {
      const program = this.program("output_srgb");
      gl.useProgram(program.program);
      gl.activeTexture(gl.TEXTURE0 + POST_UNIT);
      gl.bindTexture(gl.TEXTURE_2D, image.texture);
      this.set(program, "u_color", POST_UNIT);
      this.fullscreen(program, null);
      return;
    }
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, image.fbo);
    gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, null);
    gl.blitFramebuffer(0, 0, this.width, this.height, 0, 0, this.width, this.height,
      gl.COLOR_BUFFER_BIT, gl.NEAREST);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  }
}
