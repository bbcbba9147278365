// luciole page runtime: keyframe tracks evaluated exactly as luciole.animation does
// (interpolation.py: loop_time, find_segment, sample_vectors, sample_rotations). The
// exporter sends the quantities derived once from the keys (Catmull-Rom tangents, aligned
// quaternions, squad controls), so only the per-time evaluation is written here.
"use strict";

const LAnimation = {
  // Python's float modulo: the result has the sign of the divisor.
  pyMod(a, b) {
    const r = a % b;
    return r !== 0 && r < 0 !== b < 0 ? r + b : r;
  },

  // time mod scene.duration when the scene loops (evaluate.scene_time).
  sceneTime(duration, time) {
    return duration ? LAnimation.pyMod(time, duration) : time;
  },

  loopTime(times, time, loop) {
    const first = times[0], last = times[times.length - 1];
    if (time <= last || loop === "hold" || last === first) return time;
    const span = last - first;
    if (loop === "repeat") return first + LAnimation.pyMod(time - first, span);
    const phase = LAnimation.pyMod(time - first, 2.0 * span);
    return first + (phase <= span ? phase : 2.0 * span - phase);
  },

  // [i, u] with times[i] <= time < times[i + 1], or null at or outside the ends.
  findSegment(times, time) {
    if (time <= times[0] || time >= times[times.length - 1]) return null;
    let lo = 0, hi = times.length; // searchsorted(side="right") - 1
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (times[mid] <= time) lo = mid + 1;
      else hi = mid;
    }
    const i = lo - 1;
    return [i, (time - times[i]) / (times[i + 1] - times[i])];
  },

  endKey(times, time) {
    return time <= times[0] ? 0 : times.length - 1;
  },

  hermite(p0, p1, m0, m1, dt, u) {
    const u2 = u * u, u3 = u * u * u;
    const h00 = 2.0 * u3 - 3.0 * u2 + 1.0;
    const h10 = u3 - 2.0 * u2 + u;
    const h01 = -2.0 * u3 + 3.0 * u2;
    const h11 = u3 - u2;
    return p0.map((_, k) => h00 * p0[k] + h10 * dt * m0[k] + h01 * p1[k] + h11 * dt * m1[k]);
  },

  sampleVectors(track, time) {
    const { times, values } = track;
    const segment = LAnimation.findSegment(times, time);
    if (segment === null) return values[LAnimation.endKey(times, time)].slice();
    const [i, u] = segment;
    if (u === 0.0 || track.interpolation === "step") return values[i].slice();
    if (track.interpolation === "linear") {
      return values[i].map((v, k) => v + u * (values[i + 1][k] - v));
    }
    const dt = times[i + 1] - times[i];
    const m = track.tangents;
    return LAnimation.hermite(values[i], values[i + 1], m[i], m[i + 1], dt, u);
  },

  slerpArc(a, b, u) {
    const diff = LMath.norm(a.map((v, k) => v - b[k]));
    const sum = LMath.norm(a.map((v, k) => v + b[k]));
    const theta = 2.0 * Math.atan2(diff, sum);
    const sinTheta = Math.sin(theta);
    if (sinTheta < 1e-12) return a.slice();
    const wa = Math.sin((1.0 - u) * theta), wb = Math.sin(u * theta);
    const q = a.map((v, k) => (wa * v + wb * b[k]) / sinTheta);
    return LMath.normalize(q);
  },

  sampleRotations(track, time) {
    const { times, values } = track;
    const segment = LAnimation.findSegment(times, time);
    if (segment === null) return values[LAnimation.endKey(times, time)].slice();
    const [i, u] = segment;
    if (u === 0.0 || track.interpolation === "step") return values[i].slice();
    if (track.interpolation === "linear") return LAnimation.slerpArc(values[i], values[i + 1], u);
    const c = track.controls;
    const outer = LAnimation.slerpArc(values[i], values[i + 1], u);
    const inner = LAnimation.slerpArc(c[i], c[i + 1], u);
    return LAnimation.slerpArc(outer, inner, 2.0 * u * (1.0 - u));
  },

  // glTF's CUBICSPLINE (interpolation.py: sample_spline): Hermite with the keys' own
  // tangents, quaternions divided by their length.
  sampleSpline(track, time) {
    const { times, values } = track;
    const unit = track.kind === "rotation";
    const segment = LAnimation.findSegment(times, time);
    let value;
    if (segment === null) {
      value = values[LAnimation.endKey(times, time)].slice();
    } else {
      const [i, u] = segment;
      const dt = times[i + 1] - times[i];
      value = LAnimation.hermite(values[i], values[i + 1], track.out_tangents[i],
                                 track.in_tangents[i + 1], dt, u);
    }
    if (unit) {
      const length = LMath.norm(value);
      value = length > 1e-300 ? value.map((v) => v / length)
                              : values[segment === null ? 0 : segment[0]].slice();
    }
    return value;
  },

  // The track's value at scene time `time`: a number or an array.
  value(track, time) {
    const local = LAnimation.loopTime(track.times, time, track.loop);
    if (track.interpolation === "cubicspline") {
      const value = LAnimation.sampleSpline(track, local);
      return track.kind === "scalar" ? value[0] : value;
    }
    if (track.kind === "rotation") return LAnimation.sampleRotations(track, local);
    const value = LAnimation.sampleVectors(track, local);
    return track.kind === "scalar" ? value[0] : value;
  },
};
