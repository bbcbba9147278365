// luciole page runtime: the volumes shadow maps cover and where they lie in the atlas, the
// same formulas as render/shadow_fitting.py and render/shadow_atlas.py in float64 (the
// constants come from those modules, as data.shadows): spot maps around the cone, six cube
// faces for point lights, directional cascades fitted to the camera frustum clipped by the
// scene's box and quantized (side on a geometric series, centre on a grid), so a page frame
// fits the maps luciole render fits for the same camera and time.
"use strict";

const LShadowFit = {
  // Rows of a 4x4 row-major matrix, as arrays.
  row(m, r) {
    return [m[r * 4], m[r * 4 + 1], m[r * 4 + 2], m[r * 4 + 3]];
  },

  dot3(a, b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  },

  // World-to-view of an eye at `position` looking along `forward` (basis_view).
  basisView(position, forward, up) {
    const f = LMath.normalize(forward);
    let right = LMath.cross(f, up);
    if (LMath.norm(right) < 1e-6) {
      right = LMath.cross(f, Math.abs(f[0]) < 0.9 ? [1, 0, 0] : [0, 0, 1]);
    }
    right = LMath.normalize(right);
    const trueUp = LMath.cross(right, f);
    const rows = [right, trueUp, f.map((v) => -v)];
    const view = LMath.identity();
    for (let r = 0; r < 3; r++) {
      for (let c = 0; c < 3; c++) view[r * 4 + c] = rows[r][c];
      view[r * 4 + 3] = -LShadowFit.dot3(rows[r], position);
    }
    return view;
  },

  // The box's corners, corner i taking high where bit k of i is set (x: bit 0).
  boxCorners(low, high) {
    const corners = [];
    for (let i = 0; i < 8; i++) corners.push([0, 1, 2].map((k) => ((i >> k) & 1 ? high[k] : low[k])));
    return corners;
  },

  // The six clip planes (n, d) of a clip matrix, not normalized (_planes).
  planes(clip) {
    const r = [0, 1, 2, 3].map((i) => LShadowFit.row(clip, i));
    const add = (a, b, s) => a.map((v, k) => v + s * b[k]);
    return [add(r[3], r[0], 1), add(r[3], r[0], -1), add(r[3], r[1], 1), add(r[3], r[1], -1),
      add(r[3], r[2], 1), add(r[3], r[2], -1)];
  },

  lightFar(position, range, low, high) {
    let farthest = 0;
    for (const c of LShadowFit.boxCorners(low, high)) {
      farthest = Math.max(farthest, LMath.norm([0, 1, 2].map((k) => c[k] - position[k])));
    }
    return Math.max(Math.min(range, farthest * 1.01), 1e-3);
  },

  spotView(position, axis, outerAngle, far, size, c) {
    const half = Math.min(outerAngle + 1.0, c.cube_spot_angle + 1.0);
    const view = LShadowFit.basisView(position, axis, [0, 1, 0]);
    const projection = LMath.perspective(2.0 * half, 1.0, far * 1e-4, far);
    const tanHalf = Math.tan(half * (Math.PI / 180));
    return { viewProjection: LMath.multiply(projection, view), depthScale: far,
      texelScale: (2.0 * tanHalf) / size, perspective: true, position, split: 0.0 };
  },

  // The six faces in CUBE_FACES order; `sizes`: each face's side.
  cubeViews(position, far, sizes, c) {
    return c.cube_faces.map(([forward, up], k) => {
      const tanHalf = 1.0 + (2.0 * c.face_margin_texels) / sizes[k];
      const fov = 2.0 * (Math.atan(tanHalf) * (180.0 / Math.PI));
      const projection = LMath.perspective(fov, 1.0, far * 1e-4, far);
      return { viewProjection: LMath.multiply(projection, LShadowFit.basisView(position, forward, up)),
        depthScale: far, texelScale: (2.0 * tanHalf) / sizes[k], perspective: true, position,
        split: 0.0 };
    });
  },

  cascadeCount(near, far) {
    if (far <= near || near <= 0) return 1;
    const count = Math.ceil(Math.log(far / near) / Math.log(8.0) - 1e-9);
    return Math.min(Math.max(count, 1), 4);
  },

  cascadeSplits(near, far, count, c) {
    const splits = [];
    for (let k = 0; k <= count; k++) {
      const i = k / count;
      const logarithmic = near * (far / near) ** i;
      const uniform = near + (far - near) * i;
      splits.push(c.cascade_lambda * logarithmic + (1.0 - c.cascade_lambda) * uniform);
    }
    return splits;
  },

  // (near, far) view depths of the part of the scene's box the camera sees, or null.
  shadowedDepthRange(view, projection, low, high, maxDistance) {
    const points = LShadowFit.clipBox(low, high,
      LShadowFit.planes(LMath.multiply(projection, view)));
    if (!points.length) return null;
    const row = LShadowFit.row(view, 2);
    let lo = Infinity, hi = -Infinity;
    for (const p of points) {
      const depth = -(LShadowFit.dot3(row, p) + row[3]);
      lo = Math.min(lo, depth);
      hi = Math.max(hi, depth);
    }
    const near = Math.max(lo, 1e-6);
    const far = maxDistance === null ? hi : Math.min(hi, maxDistance);
    return far <= near ? null : [near, far];
  },

  directionalViews(direction, view, projection, low, high, sizes, depthRange, c) {
    const count = sizes.length;
    const [near, far] = depthRange;
    const splits = LShadowFit.cascadeSplits(near, far, count, c);
    const light = LShadowFit.basisView([0, 0, 0], direction, [0, 1, 0]);
    const rotation = [0, 1, 2].map((r) => [light[r * 4], light[r * 4 + 1], light[r * 4 + 2]]);
    const local = (p) => rotation.map((r) => LShadowFit.dot3(r, p));
    let zMin = Infinity, zMax = -Infinity;
    for (const corner of LShadowFit.boxCorners(low, high)) {
      const z = local(corner)[2];
      zMin = Math.min(zMin, z);
      zMax = Math.max(zMax, z);
    }
    let depthNear = -zMax, depthFar = -zMin; // along the direction of travel
    const pad = Math.max(1e-3, 1e-3 * (depthFar - depthNear));
    depthNear -= pad;
    depthFar += pad;
    const frustum = LShadowFit.planes(LMath.multiply(projection, view));
    const f = LShadowFit.row(view, 2);
    const views = [];
    for (let k = 0; k < count; k++) {
      let start = splits[k];
      if (k > 0) start -= c.cascade_blend * (splits[k] - splits[k - 1]);
      const slab = [[-f[0], -f[1], -f[2], -f[3] - start], [f[0], f[1], f[2], f[3] + splits[k + 1]]];
      let points = LShadowFit.clipBox(low, high, frustum.concat(slab));
      if (!points.length) points = LShadowFit.boxCorners(low, high);
      const lo = [Infinity, Infinity], hi = [-Infinity, -Infinity];
      for (const p of points) {
        const q = local(p);
        for (let a = 0; a < 2; a++) {
          lo[a] = Math.min(lo[a], q[a]);
          hi[a] = Math.max(hi[a], q[a]);
        }
      }
      const [side, centre] = LShadowFit.quantizedSquare(lo, hi, c);
      const half = side / 2.0;
      const ortho = LMath.orthographic(centre[0] - half, centre[0] + half, centre[1] - half,
        centre[1] + half, depthNear, depthFar);
      views.push({ viewProjection: LMath.multiply(ortho, light), depthScale: depthFar - depthNear,
        texelScale: side / sizes[k], perspective: false, position: [0, 0, 0],
        split: splits[k + 1] });
    }
    return views;
  },

  // NumPy's round: halves to even.
  roundHalfEven(x) {
    const r = Math.round(x);
    return r - x === 0.5 && r % 2 !== 0 ? r - 1 : r;
  },

  quantizedSquare(low, high, c) {
    const extent = Math.max(high[0] - low[0], high[1] - low[1]) * (1.0 + 2.0 / c.centre_grid)
      + 1e-9;
    const side = 2.0 ** (Math.ceil(Math.log2(extent) * c.size_steps) / c.size_steps);
    const grid = side / c.centre_grid;
    const centre = [0, 1].map((a) => LShadowFit.roundHalfEven((low[a] + high[a]) / 2.0 / grid)
      * grid);
    return [side, centre];
  },

  // The vertices of the box cut by the half-spaces n . p + d >= 0 (clip_box): each face
  // clipped by the cutting planes, and the points where three planes meet inside all.
  clipBox(low, high, planes) {
    const corners = LShadowFit.boxCorners(low, high);
    const distance = (p, plane) => LShadowFit.dot3(p, plane) + plane[3];
    const cutting = [];
    for (const plane of planes) {
      const d = corners.map((p) => distance(p, plane));
      if (d.every((v) => v < 0)) return []; // wholly outside one plane
      if (!d.every((v) => v >= 0)) cutting.push(plane);
    }
    if (!cutting.length) return corners;
    const kept = [];
    for (const face of LShadowFit.BOX_FACES) {
      let polygon = face.map((i) => corners[i]);
      for (const plane of cutting) {
        polygon = LShadowFit.clipPolygon(polygon, plane);
        if (!polygon.length) break;
      }
      kept.push(...polygon);
    }
    return kept.concat(LShadowFit.planeCornersInside(planes, low, high));
  },

  BOX_FACES: [[0, 2, 6, 4], [1, 5, 7, 3], [0, 4, 5, 1], [2, 3, 7, 6], [0, 1, 3, 2], [4, 6, 7, 5]],

  clipPolygon(polygon, plane) {
    const d = polygon.map((p) => LShadowFit.dot3(p, plane) + plane[3]);
    if (d.every((v) => v >= 0)) return polygon;
    if (d.every((v) => v < 0)) return [];
    const out = [];
    const n = polygon.length;
    for (let i = 0; i < n; i++) {
      const a = polygon[i], b = polygon[(i + 1) % n];
      const da = d[i], db = d[(i + 1) % n];
      if (da >= 0) out.push(a);
      if ((da >= 0) !== (db >= 0)) {
        const t = da / (da - db);
        out.push([0, 1, 2].map((k) => a[k] + (b[k] - a[k]) * t));
      }
    }
    return out;
  },

  det3(m) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
      - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
      + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  },

  // Gaussian elimination with partial pivoting (LAPACK's gesv, which NumPy's solve calls).
  solve3(m, b) {
    const a = m.map((row, i) => [...row, b[i]]);
    for (let c = 0; c < 3; c++) {
      let p = c;
      for (let r = c + 1; r < 3; r++) if (Math.abs(a[r][c]) > Math.abs(a[p][c])) p = r;
      [a[c], a[p]] = [a[p], a[c]];
      for (let r = c + 1; r < 3; r++) {
        const f = a[r][c] / a[c][c];
        for (let j = c; j < 4; j++) a[r][j] -= f * a[c][j];
      }
    }
    const x = [0, 0, 0];
    for (let r = 2; r >= 0; r--) {
      let s = a[r][3];
      for (let j = r + 1; j < 3; j++) s -= a[r][j] * x[j];
      x[r] = s / a[r][r];
    }
    return x;
  },

  planeCornersInside(planes, low, high) {
    const out = [];
    const lengths = planes.map((p) => Math.sqrt(LShadowFit.dot3(p, p)));
    const n = planes.length;
    for (let i = 0; i < n; i++) {
      for (let j = i + 1; j < n; j++) {
        for (let k = j + 1; k < n; k++) {
          const m = [planes[i], planes[j], planes[k]].map((p) => [p[0], p[1], p[2]]);
          if (!(Math.abs(LShadowFit.det3(m)) > 1e-12)) continue;
          const p = LShadowFit.solve3(m, [-planes[i][3], -planes[j][3], -planes[k][3]]);
          const size = 1.0 + Math.max(Math.abs(p[0]), Math.abs(p[1]), Math.abs(p[2]));
          const inside = planes.every((plane, q) =>
            LShadowFit.dot3(p, plane) + plane[3] >= -1e-9 * (lengths[q] * size))
            && [0, 1, 2].every((a) => p[a] >= low[a] - 1e-9 && p[a] <= high[a] + 1e-9);
          if (inside) out.push(p);
        }
      }
    }
    return out;
  },

  // Squares of power-of-two sides packed into the smallest one- or two-square atlas
  // (allocate_atlas): {width, height, rects: [x, y, side] in request order, scale}.
  allocateAtlas(sizes, maxSide, minSize) {
    if (!sizes.length) return { width: 1, height: 1, rects: [], scale: 1 };
    for (let scale = 1; ; scale *= 2) {
      const scaled = sizes.map((s) => Math.max(minSize, Math.floor(s / scale)));
      const fit = LShadowFit.smallestFit(scaled, maxSide);
      if (fit) return { ...fit, scale };
      if (scaled.every((s) => s <= minSize)) {
        throw new Error(`${sizes.length} shadow maps do not fit a ${maxSide} atlas`);
      }
    }
  },

  smallestFit(sizes, maxSide) {
    const area = sizes.reduce((sum, s) => sum + s * s, 0);
    const largest = Math.max(...sizes);
    for (let height = Math.max(Math.floor(largest / 2), 1); height <= maxSide; height *= 2) {
      for (const width of [height, 2 * height]) {
        if (width <= maxSide && width * height >= area && largest <= height) {
          const rects = LShadowFit.pack(sizes, width, height);
          if (rects) return { width, height, rects };
        }
      }
    }
    return null;
  },

  pack(sizes, width, height) {
    const free = [];
    for (let x = 0; x < width; x += height) free.push([x, 0, height]);
    const order = sizes.map((_, k) => k).sort((a, b) => sizes[b] - sizes[a] || a - b);
    const rects = new Array(sizes.length);
    for (const k of order) {
      const size = sizes[k];
      let best = -1;
      for (let i = 0; i < free.length; i++) {
        const sq = free[i];
        if (sq[2] < size) continue;
        const b = free[best];
        if (best < 0 || sq[2] < b[2] || (sq[2] === b[2] && (sq[1] < b[1]
          || (sq[1] === b[1] && sq[0] < b[0])))) best = i;
      }
      if (best < 0) return null;
      let [x, y, side] = free.splice(best, 1)[0];
      while (side > size) { // keep the lower-left quarter, free the other three
        side /= 2;
        free.push([x + side, y, side], [x, y + side, side], [x + side, y + side, side]);
      }
      rects[k] = [x, y, size];
    }
    return rects;
  },
};
