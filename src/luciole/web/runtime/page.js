// luciole page runtime: start-up, the orbit camera (drag to turn, wheel to zoom), play/pause
// and the time slider, and the ?time=T&still=1 mode: one frame at T, paused, then
// document.body.dataset.ready = "1" once that frame is on screen.
"use strict";

async function inflate(base64) {
  const bytes = Uint8Array.from(atob(base64), (c) => c.charCodeAt(0));
  const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("deflate"));
  return new Response(stream).arrayBuffer();
}

async function decodeBlobs(data) {
  const geometries = await Promise.all(data.geometries.map(async (g) => {
    const out = { attributes: {} };
    for (const [name, { data, size }] of Object.entries(g.attributes)) {
      out.attributes[name] = { array: new Float32Array(await inflate(data)), size };
    }
    out.indices = new Uint32Array(await inflate(g.indices));
    return out;
  }));
  const textures = await Promise.all(
    data.textures.map(async (t) => new Uint8Array(await inflate(t.pixels))));
  const cubes = await Promise.all(
    data.cubes.map(async (c) => new Uint8Array(await inflate(c.faces))));
  const points = {}; // node index -> a Points node's interleaved records
  await Promise.all(data.nodes.map(async (node, i) => {
    if (!node.points || node.points.kind !== "points") return;
    const [positions, colors, sizes] = await Promise.all(["positions", "colors", "sizes"].map(
      async (key) => new Float32Array(await inflate(node.points[key]))));
    points[i] = LPointsPass.interleave(positions, colors, sizes);
  }));
  await Promise.all(data.nodes.map(async (node) => {
    if (node.dynamics) node.dynamics.samples = new Float32Array(await inflate(node.dynamics.positions));
    if (node.lines) {
      node.lines.colorArray = new Float32Array(await inflate(node.lines.colors));
      if (node.lines.points) node.lines.pointArray = new Float32Array(await inflate(node.lines.points));
    }
  }));
  const morphs = await Promise.all(
    data.morphs.map(async (m) => new Float32Array(await inflate(m.data))));
  const halves = async (base64) => new Uint16Array(await inflate(base64));
  const environment_lights = await Promise.all(data.environment_lights.map((e) => halves(e.faces)));
  const brdf_lut = data.brdf_lut ? await halves(data.brdf_lut.data) : null;
  return { geometries, textures, cubes, points, morphs, environment_lights, brdf_lut };
}

// Turns about a pivot in front of the scene's camera; takes over from it on the first drag.
class LOrbit {
  constructor(distance) {
    this.active = false;
    this.distance = distance;
  }

  start(camera) {
    const v = camera.view; // rows 0..2: right, up, back in world space
    const back = [v[8], v[9], v[10]];
    this.pivot = [0, 1, 2].map((k) => camera.eye[k] - back[k] * this.distance);
    this.yaw = Math.atan2(back[0], back[2]);
    this.pitch = Math.asin(Math.max(-1, Math.min(1, back[1])));
    this.active = true;
  }

  eye() {
    const c = Math.cos(this.pitch);
    const back = [c * Math.sin(this.yaw), Math.sin(this.pitch), c * Math.cos(this.yaw)];
    return [0, 1, 2].map((k) => this.pivot[k] + back[k] * this.distance);
  }

  camera(base) {
    const eye = this.eye();
    return { ...base, eye, view: LMath.lookAtView(eye, this.pivot, [0, 1, 0]) };
  }
}

class LPage {
  constructor(data, blobs) {
    this.data = data;
    this.canvas = document.getElementById("luciole");
    this.renderer = new LRenderer(this.canvas, data, blobs);
    this.scene = new LScene(data);
    const params = new URLSearchParams(window.location.search);
    const requested = parseFloat(params.get("time"));
    this.time = Number.isFinite(requested) ? requested : 0.0;
    this.still = params.get("still") === "1";
    this.playing = !this.still && data.animation_end > 0;
    this.orbit = new LOrbit(data.pivot_distance);
    this.lastTick = null;
    this.dirty = true;
    this.controls();
    this.listen();
  }

  frame() {
    this.scene.evaluate(this.time);
    const frame = this.scene.frame(this.data.size[0] / this.data.size[1]);
    if (this.orbit.active) frame.camera = this.orbit.camera(frame.camera);
    this.lastCamera = frame.camera;
    this.renderer.render(this.scene, frame);
    this.showTime();
  }

  // -- user interface -----------------------------------------------------------------------
  controls() {
    this.play = document.getElementById("luciole-play");
    this.slider = document.getElementById("luciole-time");
    this.label = document.getElementById("luciole-time-label");
    if (!this.slider) return;
    this.slider.max = String(this.data.animation_end);
    this.play.addEventListener("click", () => {
      this.playing = !this.playing;
      this.lastTick = null;
      this.dirty = true;
    });
    this.slider.addEventListener("input", () => {
      this.time = parseFloat(this.slider.value);
      this.playing = false;
      this.dirty = true;
    });
  }

  showTime() {
    if (!this.slider) return;
    const end = this.data.animation_end;
    const shown = this.data.duration ? LAnimation.pyMod(this.time, end) : Math.min(this.time, end);
    this.slider.value = String(shown);
    this.label.textContent = `${shown.toFixed(2)} s`; // the loop's time, as the slider shows
    this.play.textContent = this.playing ? "Pause" : "Play";
  }

  listen() {
    const canvas = this.canvas;
    let last = null;
    canvas.addEventListener("pointerdown", (event) => {
      last = [event.clientX, event.clientY];
      canvas.setPointerCapture(event.pointerId);
      if (!this.orbit.active && this.lastCamera) this.orbit.start(this.lastCamera);
    });
    canvas.addEventListener("pointermove", (event) => {
      if (last === null) return;
      const dx = event.clientX - last[0], dy = event.clientY - last[1];
      last = [event.clientX, event.clientY];
      this.orbit.yaw -= dx * 0.01;
      this.orbit.pitch = Math.max(-1.5, Math.min(1.5, this.orbit.pitch + dy * 0.01));
      this.dirty = true;
    });
    const stop = () => { last = null; };
    canvas.addEventListener("pointerup", stop);
    canvas.addEventListener("pointercancel", stop);
    canvas.addEventListener("wheel", (event) => {
      event.preventDefault();
      if (!this.orbit.active && this.lastCamera) this.orbit.start(this.lastCamera);
      this.orbit.distance *= Math.exp(event.deltaY * 0.001);
      this.dirty = true;
    }, { passive: false });
  }

  tick(now) {
    if (this.renderer.sizeToScreen()) { // another pixel ratio (zoom, another screen)
      this.renderer.resize();
      this.dirty = true;
    }
    if (this.playing) {
      if (this.lastTick !== null) this.time += (now - this.lastTick) / 1000.0;
      this.lastTick = now;
      this.dirty = true;
    }
    if (this.dirty) {
      this.dirty = false;
      this.frame();
      this.frames += 1;
    }
    requestAnimationFrame((t) => this.tick(t));
  }

  // Draws the first frame; resolves once it has been on screen (two animation frames).
  async start() {
    this.frame();
    this.renderer.gl.finish();
    this.dirty = false;
    this.frames = 1;
    await new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve)));
    document.body.dataset.ready = "1";
    requestAnimationFrame((t) => this.tick(t)); // still pages are paused, not frozen

  }
}

function showWarnings(data) {
  for (const warning of data.warnings) console.warn(`luciole: ${warning}`);
}

function showError(error) {
  const box = document.getElementById("luciole-error");
  box.textContent = `luciole: ${error.message || error}`;
  box.hidden = false;
  document.body.dataset.error = String(error.message || error);
  console.error(error);
}

async function lucioleMain() {
  try {
    const data = JSON.parse(document.getElementById("luciole-data").textContent);
    showWarnings(data);
    const page = new LPage(data, await decodeBlobs(data));
    window.luciole = page;
    await page.start();
  } catch (error) {
    showError(error);
  }
}

lucioleMain();
