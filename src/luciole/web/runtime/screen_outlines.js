// luciole page runtime: screen-space outlines, the three steps of gl/passes/screen_outline.py
// with its programs: surface buffers (view normal; linear depth, object id, window depth),
// inner-edge pixels, then the composite that paints the lines and writes their depth for
// the fog pass. Needs float colour targets (EXT_color_buffer_float).
"use strict";

const TABLE_COLUMNS = 256;

class LScreenOutlines {
  constructor(renderer) {
    const gl = renderer.gl;
    this.r = renderer;
    const size = [renderer.width, renderer.height];
    const tex = (internal, format, type) => renderer.texture2D(internal, format, type, gl.NEAREST);
    this.normal = tex(gl.RGBA16F, gl.RGBA, gl.HALF_FLOAT);
    this.depthId = tex(gl.RGBA32F, gl.RGBA, gl.FLOAT);
    this.surfaces = gl.createFramebuffer();
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.surfaces);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, this.normal, 0);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT1, gl.TEXTURE_2D, this.depthId, 0);
    const depth = gl.createRenderbuffer();
    gl.bindRenderbuffer(gl.RENDERBUFFER, depth);
    gl.renderbufferStorage(gl.RENDERBUFFER, gl.DEPTH_COMPONENT24, ...size);
    gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.RENDERBUFFER, depth);
    gl.drawBuffers([gl.COLOR_ATTACHMENT0, gl.COLOR_ATTACHMENT1]);
    this.edges = tex(gl.R8, gl.RED, gl.UNSIGNED_BYTE);
    this.edgeBuffer = renderer.framebuffer(this.edges, null);
    // The composite's outputs: the colour with the lines, and their depth for the fog pass.
    this.color = tex(...renderer.colorFormat);
    this.depth = tex(gl.R32F, gl.RED, gl.FLOAT);
    this.output = gl.createFramebuffer();
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.output);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, this.color, 0);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT1, gl.TEXTURE_2D, this.depth, 0);
    gl.drawBuffers([gl.COLOR_ATTACHMENT0, gl.COLOR_ATTACHMENT1]);
    this.table = gl.createTexture();
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  }

  // The frame's screen outlines: draw item index -> outline (enabled, wider than 0 px).
  static planned(scene, items) {
    const planned = new Map();
    if (!scene.chain.outlines) return planned;
    for (const item of items) {
      if (item.mesh.outline === undefined || item.mesh.hull !== undefined) continue;
      const outline = scene.outlines[item.mesh.outline];
      if (outline.enabled && outline.width > 0) planned.set(item.index, outline);
    }
    return planned;
  }

  apply(scene, items, outlines, camera, viewProjection, image) {
    const gl = this.r.gl;
    this.drawSurfaces(items, camera, viewProjection);
    this.uploadTable(items.length, outlines);
    const edges = this.r.program("outline_edges");
    gl.useProgram(edges.program);
    this.bindBuffers(edges);
    this.r.set(edges, "u_depth_threshold", scene.chain.depth_threshold);
    this.r.set(edges, "u_crease_cos", Math.cos(scene.chain.crease_angle * (Math.PI / 180)));
    this.r.fullscreen(edges, this.edgeBuffer);
    const composite = this.r.program("outline_screen");
    gl.useProgram(composite.program);
    this.bindBuffers(composite);
    this.bindTexture(0, image.texture);
    this.bindTexture(1, image.depth);
    this.bindTexture(5, this.edges);
    this.r.set(composite, "u_color", 0);
    this.r.set(composite, "u_depth", 1);
    this.r.set(composite, "u_edges", 5);
    const widest = Math.max(...[...outlines.values()].map((o) => o.width)) * this.r.pixelRatio;
    this.r.set(composite, "u_radius", Math.ceil(widest));
    this.r.set(composite, "u_depth_threshold", scene.chain.depth_threshold);
    this.r.fullscreen(composite, this.output);
    return { texture: this.color, depth: this.depth, fbo: this.output };
  }

  bindTexture(unit, texture) {
    const gl = this.r.gl;
    gl.activeTexture(gl.TEXTURE0 + unit);
    gl.bindTexture(gl.TEXTURE_2D, texture);
  }

  bindBuffers(program) {
    this.bindTexture(2, this.normal);
    this.bindTexture(3, this.depthId);
    this.bindTexture(4, this.table);
    this.r.set(program, "u_surface_normal", 2);
    this.r.set(program, "u_surface_depth_id", 3);
    this.r.set(program, "u_outline_table", 4);
  }

  // Every visible mesh (occluders count), with the lit pass's culled faces.
  drawSurfaces(items, camera, viewProjection) {
    const gl = this.r.gl;
    const program = this.r.program("outline_surface");
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.surfaces);
    gl.viewport(0, 0, this.r.width, this.r.height);
    gl.clearColor(0, 0, 0, 0);
    gl.clearDepth(1.0);
    gl.depthMask(true);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    gl.enable(gl.DEPTH_TEST);
    gl.depthFunc(gl.LESS);
    gl.useProgram(program.program);
    this.r.set(program, "u_view_projection", LMath.glMat4(viewProjection));
    this.r.set(program, "u_view", LMath.glMat4(camera.view));
    for (const item of items) this.r.drawSurface(item, item.cull);
    gl.disable(gl.CULL_FACE);
    gl.disable(gl.DEPTH_TEST);
  }

  // Texel id = (colour rgb, width px) of draw item id - 1 (screen_outline.outline_table).
  uploadTable(count, outlines) {
    const gl = this.r.gl;
    const rows = Math.floor((count + 1 + TABLE_COLUMNS - 1) / TABLE_COLUMNS);
    const table = new Float32Array(rows * TABLE_COLUMNS * 4);
    for (const [index, outline] of outlines) {
      table.set([...outline.color, outline.width * this.r.pixelRatio], (index + 1) * 4);
    }
    gl.activeTexture(gl.TEXTURE0 + 4);
    gl.bindTexture(gl.TEXTURE_2D, this.table);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, TABLE_COLUMNS, rows, 0, gl.RGBA, gl.FLOAT, table);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
  }
}
