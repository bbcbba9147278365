// luciole page runtime: where in a shadow map its casters can have been drawn, as
// render/shadow_coverage.py bounds it on the desktop: the casters' world boxes projected by
// the view, widened by the filter's reach and the bilinear footprint (data.shadows'
// constants). The view record's caster_rect lets shadow_sampling.glsl skip every tap of a
// lookup outside it, where each would read the cleared far depth.
"use strict";

const LShadowCoverage = {
  // caster_rect: [low_u, low_v, high_u, high_v] in the map's [0, 1] coordinates, or null
  // where a box reaches behind a perspective view's eye (no gate); `boxes`: [{low, high}],
  // `reach`: the filter's reach in texels of a map of `side` texels.
  casterRect(view, boxes, reach, side, c) {
    if (!boxes.length) return c.empty_rect.slice();
    const m = view.viewProjection;
    const points = [];
    let largest = 0;
    for (const { low, high } of boxes) {
      for (const p of LShadowFit.boxCorners(low, high)) {
        const clip = [0, 1, 3].map((r) => m[r * 4] * p[0] + m[r * 4 + 1] * p[1]
          + m[r * 4 + 2] * p[2] + m[r * 4 + 3]);
        largest = Math.max(largest, Math.abs(clip[2]));
        points.push(clip);
      }
    }
    const floor = 1e-9 * Math.max(1.0, largest);
    if (!points.every((p) => p[2] > floor)) return null;
    const margin = (reach + c.bilinear_reach_texels) / side;
    const low = [Infinity, Infinity], high = [-Infinity, -Infinity];
    for (const [x, y, w] of points) {
      const local = [(x / w) * 0.5 + 0.5, (y / w) * 0.5 + 0.5];
      for (let a = 0; a < 2; a++) {
        low[a] = Math.min(low[a], local[a]);
        high[a] = Math.max(high[a], local[a]);
      }
    }
    for (let a = 0; a < 2; a++) {
      low[a] -= margin;
      high[a] += margin;
    }
    if (low.some((v) => v > 1.0) || high.some((v) => v < 0.0)) return c.empty_rect.slice();
    return [Math.max(low[0], -1.0), Math.max(low[1], -1.0), Math.min(high[0], 2.0),
      Math.min(high[1], 2.0)];
  },
};
