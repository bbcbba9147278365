// luciole page runtime: how large each shadow map must be and which maps no visible pixel
// reads, as render/shadow_resolution.py decides on the desktop (its constants come as
// data.shadows): the receivers the camera sees, cut to its frustum, that meet a map's volume
// give a region; its extent on screen over the fraction of the map it spans, times the
// texels wanted per pixel, is the map's side (a power of two, with hysteresis); a map whose
// region is empty is not drawn.
"use strict";

const LShadowResolution = {
  powerOfTwo(wanted, low, high) {
    const side = 2 ** Math.max(0, Math.ceil(Math.log2(Math.max(wanted, 1.0)) - 1e-9));
    return Math.min(Math.max(side, low), high);
  },

  // SizeMemory.choose: a function of the frame alone, as luciole render; with hysteresis
  // (an interactive session's option) grow at once, shrink only below 1 / shrink_margin of
  // the next size down (`memory`: this light's sides by view).
  choose(memory, name, wanted, low, high, c) {
    let side = LShadowResolution.powerOfTwo(wanted, low, high);
    if (!c.hysteresis) return side;
    const previous = memory.get(name);
    if (previous !== undefined && low <= previous && previous <= high && side < previous) {
      side = Math.max(side, Math.min(previous,
        LShadowResolution.powerOfTwo(wanted * c.shrink_margin, low, high)));
    }
    memory.set(name, side);
    return side;
  },

  // The six inward planes (n, d) of a clip matrix, unit n (visibility.frustum_planes).
  frustumPlanes(clip) {
    return LShadowFit.planes(clip).map((p) => {
      const n = Math.max(Math.sqrt(LShadowFit.dot3(p, p)), 1e-300);
      return p.map((v) => v / n);
    });
  },

  frustumCorners(clip) {
    const inverse = LMath.invert(clip);
    const out = [];
    for (const x of [-1, 1]) {
      for (const y of [-1, 1]) {
        for (const z of [-1, 1]) {
          const c = [x, y, z, 1];
          const w = [0, 1, 2, 3].map((r) => inverse[r * 4] * c[0] + inverse[r * 4 + 1] * c[1]
            + inverse[r * 4 + 2] * c[2] + inverse[r * 4 + 3] * c[3]);
          out.push([w[0] / w[3], w[1] / w[3], w[2] / w[3]]);
        }
      }
    }
    return out;
  },

  // visibility.boxes_in_frustum for one box.
  boxInFrustum(planes, corners, low, high) {
    for (const p of planes) {
      const far = [0, 1, 2].map((k) => (p[k] >= 0 ? high[k] : low[k]));
      if (LShadowFit.dot3(far, p) + p[3] < -1e-9 * (1.0 + Math.abs(p[3]))) return false;
    }
    const scale = 1e-9 * (1.0 + Math.max(...corners.map((c) => Math.max(...c.map(Math.abs)))));
    for (let k = 0; k < 3; k++) {
      if (corners.every((c) => c[k] < low[k] - scale)) return false;
      if (corners.every((c) => c[k] > high[k] + scale)) return false;
    }
    return true;
  },

  // shadow_planning.view_members: by sphere, the light's range, then by box.
  members(view, boxes, reach) {
    const planes = LShadowResolution.frustumPlanes(view.viewProjection);
    let corners = null;
    return boxes.map(({ centre, radius, low, high }) => {
      if (!planes.every((p) => LShadowFit.dot3(centre, p) + p[3] >= -radius)) return false;
      if (reach) {
        const d = LMath.norm([0, 1, 2].map((k) => centre[k] - reach.position[k]));
        if (!(d - radius <= reach.range)) return false;
      }
      corners = corners || LShadowResolution.frustumCorners(view.viewProjection);
      return LShadowResolution.boxInFrustum(planes, corners, low, high);
    });
  },

  // The vertices of the box cut by the half-spaces n . p + d >= 0 (convex_vertices): every
  // triple of the box's six planes and the cutting ones solved, the points inside all kept.
  convexVertices(low, high, planes) {
    const corners = LShadowFit.boxCorners(low, high);
    const cutting = [];
    for (const plane of planes) {
      const d = corners.map((p) => LShadowFit.dot3(p, plane) + plane[3]);
      if (d.every((v) => v < 0)) return [];
      if (!d.every((v) => v >= 0)) cutting.push(plane);
    }
    if (!cutting.length) return corners;
    const all = [[1, 0, 0, -low[0]], [0, 1, 0, -low[1]], [0, 0, 1, -low[2]],
      [-1, 0, 0, high[0]], [0, -1, 0, high[1]], [0, 0, -1, high[2]], ...cutting].map((p) => {
      const n = Math.max(Math.sqrt(LShadowFit.dot3(p, p)), 1e-300);
      return p.map((v) => v / n);
    });
    const size = 1.0 + Math.max(...low.map(Math.abs), ...high.map(Math.abs));
    const out = [];
    const n = all.length;
    for (let i = 0; i < n; i++) {
      for (let j = i + 1; j < n; j++) {
        for (let k = j + 1; k < n; k++) {
          const m = [all[i], all[j], all[k]].map((p) => [p[0], p[1], p[2]]);
          if (!(Math.abs(LShadowFit.det3(m)) > 1e-9)) continue;
          const p = LShadowFit.solve3(m, [-all[i][3], -all[j][3], -all[k][3]]);
          if (all.every((q) => LShadowFit.dot3(p, q) + q[3] >= -1e-7 * size)) out.push(p);
        }
      }
    }
    return out;
  },

  // Each row's world box (SceneMeshes.boxes): its sphere's box, cut to its geometry's box
  // moved by its matrix where that holds every vertex (not instanced, skinned or morphed).
  box(row, geometries) {
    const low = row.centre.map((v) => v - row.radius);
    const high = row.centre.map((v) => v + row.radius);
    const g = row.mesh && geometries[row.mesh.geometry];
    if (!row.rigid || !g || !g.box) return { low, high };
    const m = row.model;
    const [lo, hi] = g.box;
    for (let r = 0; r < 3; r++) {
      let moved = m[r * 4 + 3], reach = 0;
      for (let k = 0; k < 3; k++) {
        moved += m[r * 4 + k] * ((lo[k] + hi[k]) / 2.0);
        reach += Math.abs(m[r * 4 + k]) * ((hi[k] - lo[k]) / 2.0);
      }
      low[r] = Math.max(low[r], moved - reach);
      high[r] = Math.min(high[r], moved + reach);
    }
    return { low, high };
  },

  // The receivers' boxes, each cut to the camera frustum (_receivers_in_view).
  receiversInView(rows, geometries, cameraPlanes) {
    const out = [];
    for (const row of rows) {
      if (!row.receiver) continue;
      let { low, high } = LShadowResolution.box(row, geometries);
      const corners = LShadowFit.boxCorners(low, high);
      const whole = corners.every((p) => cameraPlanes.every((q) => LShadowFit.dot3(p, q) + q[3] >= 0));
      if (!whole) {
        const points = LShadowResolution.convexVertices(low, high, cameraPlanes);
        if (!points.length) continue;
        low = [0, 1, 2].map((k) => Math.min(...points.map((p) => p[k])));
        high = [0, 1, 2].map((k) => Math.max(...points.map((p) => p[k])));
      }
      out.push({ low, high });
    }
    return out.map(({ low, high }) => ({
      low, high, centre: low.map((v, k) => (v + high[k]) / 2.0),
      radius: LMath.norm(low.map((v, k) => high[k] - v)) / 2.0,
    }));
  },

  region(view, views, k, plan, receivers, cameraPlanes, cameraView, reach) {
    if (!receivers.length) return null;
    const inside = LShadowResolution.members(view, receivers, reach);
    const chosen = receivers.filter((_, i) => inside[i]);
    if (!chosen.length) return null;
    const low = [0, 1, 2].map((a) => Math.min(...chosen.map((b) => b.low[a])));
    const high = [0, 1, 2].map((a) => Math.max(...chosen.map((b) => b.high[a])));
    let planes = cameraPlanes.concat(LShadowResolution.frustumPlanes(view.viewProjection));
    if (plan.kind === 0) planes = planes.concat(LShadowResolution.cascadeSlab(views, k, plan.range, cameraView));
    const points = LShadowResolution.convexVertices(low, high, planes);
    return points.length ? points : null;
  },

  cascadeSlab(views, k, range, view, blend = LShadowResolution.c.cascade_blend) {
    const split = views[k].split;
    let start = range[0];
    if (k > 0) {
      const before = k === 1 ? range[0] : views[k - 2].split;
      start = views[k - 1].split - blend * (views[k - 1].split - before);
    }
    const f = LShadowFit.row(view, 2);
    return [[-f[0], -f[1], -f[2], -f[3] - start], [f[0], f[1], f[2], f[3] + split]];
  },

  clipXY(points, m) {
    return points.map((p) => {
      const x = m[0] * p[0] + m[1] * p[1] + m[2] * p[2] + m[3];
      const y = m[4] * p[0] + m[5] * p[1] + m[6] * p[2] + m[7];
      const w = Math.max(m[12] * p[0] + m[13] * p[1] + m[14] * p[2] + m[15], 1e-12);
      return [Math.min(Math.max(x / w, -1), 1), Math.min(Math.max(y / w, -1), 1)];
    });
  },

  // Screen pixels across the map's width where its region is seen, or the steepest slope
  // of the least-squares affine map from map to screen coordinates, where larger.
  texelsWanted(points, camera, view, [width, height]) {
    const screen = LShadowResolution.clipXY(points, camera).map(([x, y]) => [x * (width / 2.0),
      y * (height / 2.0)]);
    const local = LShadowResolution.clipXY(points, view.viewProjection);
    const ptp = (list, a) => Math.max(...list.map((p) => p[a])) - Math.min(...list.map((p) => p[a]));
    const pixels = Math.max(ptp(screen, 0), ptp(screen, 1));
    const fraction = Math.max(ptp(local, 0), ptp(local, 1)) / 2.0;
    let wanted = pixels / Math.max(fraction, 1.0 / 8192.0);
    const n = points.length;
    const mean = (list) => [0, 1].map((a) => list.reduce((s, p) => s + p[a], 0) / n);
    const lm = mean(local), sm = mean(screen);
    const spread = local.map((p) => [p[0] - lm[0], p[1] - lm[1]]);
    const target = screen.map((p) => [p[0] - sm[0], p[1] - sm[1]]);
    // spread^T spread: its eigenvalues are the squared singular values of spread
    let a = 0, b = 0, d = 0;
    for (const [u, v] of spread) { a += u * u; b += u * v; d += v * v; }
    const half = (a + d) / 2, gap = Math.sqrt(((a - d) / 2) ** 2 + b * b);
    const smallest = Math.sqrt(Math.max(half - gap, 0));
    if (n >= 3 && smallest > 1e-6) {
      const det = a * d - b * b;
      const inv = [[d / det, -b / det], [-b / det, a / det]];
      const st = [[0, 0], [0, 0]]; // spread^T target
      spread.forEach(([u, v], i) => {
        for (let j = 0; j < 2; j++) { st[0][j] += u * target[i][j]; st[1][j] += v * target[i][j]; }
      });
      const s = [0, 1].map((r) => [0, 1].map((j) => inv[r][0] * st[0][j] + inv[r][1] * st[1][j]));
      // the largest singular value of the 2x2 slope
      const p = s[0][0] ** 2 + s[0][1] ** 2 + s[1][0] ** 2 + s[1][1] ** 2;
      const q = s[0][0] * s[1][1] - s[0][1] * s[1][0];
      const largest = Math.sqrt((p + Math.sqrt(Math.max(p * p - 4 * q * q, 0))) / 2);
      wanted = Math.max(wanted, 2.0 * largest);
    }
    return wanted;
  },

  // screen_plan: each plan's sides (plan.sizes) and its unseen views (plan.skipped); the
  // plans that still draw a map.
  // `memories`: per light record (its node's), a Map of the sides last chosen by view.
  screenPlan(plans, fit, rows, geometries, camera, viewport, memories, c) {
    LShadowResolution.c = c;
    const clip = LMath.multiply(camera.projection, camera.view);
    const cameraPlanes = LShadowResolution.frustumPlanes(clip);
    const receivers = LShadowResolution.receiversInView(rows, geometries, cameraPlanes);
    const kept = [];
    for (const plan of plans) {
      const views = fit(plan, plan.sizes);
      const reach = plan.kind === 0 ? null : plan.reach;
      const sizes = [], skipped = [];
      const pcss = plan.light.shadow.filter === "pcss";
      if (!memories.has(plan.light)) memories.set(plan.light, new Map());
      const memory = memories.get(plan.light);
      views.forEach((view, k) => {
        const name = `${plan.kind}|${views.length}|${k}`;
        const region = LShadowResolution.region(view, views, k, plan, receivers, cameraPlanes,
          camera.view, reach);
        const high = plan.sizes[k];
        const low = Math.min(c.min_view_side, high);
        if (region === null) {
          skipped.push(true);
          sizes.push((c.hysteresis ? memory.get(name) : undefined) ?? low);
          return;
        }
        skipped.push(false);
        if (pcss) {
          sizes.push(high);
          return;
        }
        const wanted = c.texels_per_pixel
          * LShadowResolution.texelsWanted(region, clip, view, viewport);
        sizes.push(LShadowResolution.choose(memory, name, wanted, low, high, c));
      });
      if (skipped.every((s) => s)) continue;
      plan.sizes = sizes;
      plan.skipped = skipped;
      kept.push(plan);
    }
    return kept;
  },
};
