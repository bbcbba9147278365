// luciole page runtime: the flat casters a shadow map leaves out, as render/caster_shapes.py
// decides on the desktop. A planar or closed convex caster shadows a receiver only through
// a face the light's rays leave it by, so only a receiver box reaching beyond such a face's
// plane; and a closed convex caster shadows itself only on its faces turned away from the
// light, which the camera sees from in front of their plane. The geometries' planes come
// from Python (data.geometries[g].caster_shape, web/shadow_data.py): one source for what a
// shape is; the tests on them here run in float64, in the desktop's order.
"use strict";

const LCasterShapes = {
  // world_planes: the shape's planes (n, d), n . x <= d inside, moved by `model` (row-major
  // 4x4): normals by the inverse of its 3x3 part (the inverse transpose), unit length.
  worldPlanes(planes, model) {
    const m = [0, 1, 2].map((r) => [model[r * 4], model[r * 4 + 1], model[r * 4 + 2]]);
    const inverse = LCasterShapes.invert3(m);
    const t = [model[3], model[7], model[11]];
    return planes.map((p) => {
      const n = [0, 1, 2].map((j) => p[0] * inverse[0][j] + p[1] * inverse[1][j]
        + p[2] * inverse[2][j]);
      const d = p[3] + LShadowFit.dot3(n, t);
      const length = Math.sqrt(LShadowFit.dot3(n, n));
      return [n[0] / length, n[1] / length, n[2] / length, d / length];
    });
  },

  invert3(m) {
    const det = LShadowFit.det3(m);
    const c = (r0, r1, c0, c1) => m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0];
    return [
      [c(1, 2, 1, 2) / det, -c(0, 2, 1, 2) / det, c(0, 1, 1, 2) / det],
      [-c(1, 2, 0, 2) / det, c(0, 2, 0, 2) / det, -c(0, 1, 0, 2) / det],
      [c(1, 2, 0, 1) / det, -c(0, 2, 0, 1) / det, c(0, 1, 0, 1) / det],
    ];
  },

  // light_sides: each plane's signed distance to a point light, or for a directional light
  // travelling along `direction` the sign of its side (positive: the light is outside).
  lightSides(planes, position, direction) {
    if (position) return planes.map((p) => LShadowFit.dot3(p, position) - p[3]);
    return planes.map((p) => -LShadowFit.dot3(p, direction));
  },

  // shadows_others: whether one receiver box reaches beyond a plane the light's rays leave
  // the shape through (or, for a plane the light lies in, touches it).
  shadowsBox(planes, sides, low, high, tolerance, sideTolerance = tolerance) {
    return planes.some((p, k) => {
      let middle = -p[3], spread = 0;
      for (let a = 0; a < 3; a++) {
        middle += ((low[a] + high[a]) / 2.0) * p[a];
        spread += ((high[a] - low[a]) / 2.0) * Math.abs(p[a]);
      }
      const nearest = middle - spread, farthest = middle + spread;
      const front = sides[k] > sideTolerance, back = sides[k] < -sideTolerance;
      if (back) return farthest > tolerance;
      return !front && nearest <= tolerance && farthest >= -tolerance;
    });
  },

  // shadows_itself: whether the camera may see a surfel of the closed convex caster in its
  // own shadow (`camera`: {eye, nearReach, forward: an orthographic camera's or null}).
  shadowsItself(shape, planes, sides, camera) {
    if (shape.planar) return false;
    const heights = planes.map((p) => LShadowFit.dot3(p, camera.eye) - p[3]);
    if (!heights.some((h) => h > camera.nearReach)) return true; // the eye may be inside
    return planes.some((p, k) => {
      if (!(sides[k] <= 0.0)) return false;
      if (camera.forward) return -LShadowFit.dot3(p, camera.forward) >= 0.0;
      return heights[k] > -camera.nearReach;
    });
  },

  // camera_placement: the eye, the farthest corner of the near rectangle from it, and an
  // orthographic camera's view direction.
  placement(view, projection) {
    const world = LMath.invert(view);
    const eye = [world[3], world[7], world[11]];
    const inverse = LMath.invert(LMath.multiply(projection, view));
    let nearReach = 0;
    for (const x of [-1, 1]) {
      for (const y of [-1, 1]) {
        const c = [x, y, -1, 1];
        const w = [0, 1, 2, 3].map((r) => inverse[r * 4] * c[0] + inverse[r * 4 + 1] * c[1]
          + inverse[r * 4 + 2] * c[2] + inverse[r * 4 + 3] * c[3]);
        nearReach = Math.max(nearReach, LMath.norm([0, 1, 2].map((k) => w[k] / w[3] - eye[k])));
      }
    }
    const orthographic = Math.abs(projection[15] - 1.0) < 1e-12;
    return { eye, nearReach, forward: orthographic ? [-world[2], -world[6], -world[10]] : null };
  },

  // needless_casters: the indices of the casters among `members` (row indices into `rows`,
  // each {low, high, model, shape (or null), receive}) that shadow nothing in the map:
  // no receiver of `volume` (the rows in its volume) beyond their planes, and none of their
  // own faces in their shadow where the camera sees them. The `maxExamined` boxes of the
  // largest surface are examined (a stable sort, as Python's), the others kept.
  needless(members, volume, rows, light, camera, maxExamined, angleTolerance) {
    const candidates = [];
    for (const index of members) {
      const row = rows[index];
      if (!row.shape) continue;
      const e = [0, 1, 2].map((a) => row.high[a] - row.low[a]);
      // ranked by the box's area, as caster_shapes.py does (a plane's box has no volume)
      candidates.push([e[0] * e[1] + e[1] * e[2] + e[2] * e[0], index]);
    }
    candidates.sort((a, b) => b[0] - a[0]);
    const needless = new Set();
    for (const [, index] of candidates.slice(0, maxExamined)) {
      const row = rows[index];
      const planes = LCasterShapes.worldPlanes(row.shape.planes, row.model);
      const sides = LCasterShapes.lightSides(planes, light.position, light.direction);
      const extent = Math.max(...[0, 1, 2].map((a) => row.high[a] - row.low[a]));
      const tolerance = 1e-6 * Math.max(extent, 1.0);
      const others = volume.filter((k) => k !== index && rows[k].receive);
      // sides are lengths for a point light, cosines for a directional one
      const sideTolerance = light.position ? tolerance : angleTolerance;
      if (others.some((k) => LCasterShapes.shadowsBox(planes, sides, rows[k].low, rows[k].high,
        tolerance, sideTolerance))) continue;
      if (row.receive && LCasterShapes.shadowsItself(row.shape, planes, sides, camera)) continue;
      needless.add(index);
    }
    return needless;
  },
};
