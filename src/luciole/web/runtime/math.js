// luciole page runtime: 4x4 and 3x3 matrices in float64, row-major like NumPy, with the
// same formulas as luciole.math (compose_trs, quat_to_matrix, perspective, orthographic),
// so the page's matrices equal the desktop renderer's before both round them to float32.
"use strict";

const LMath = {
  identity() {
    return [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
  },

  multiply(a, b) {
    const out = new Array(16);
    for (let i = 0; i < 4; i++) {
      for (let j = 0; j < 4; j++) {
        let sum = 0;
        for (let k = 0; k < 4; k++) sum += a[i * 4 + k] * b[k * 4 + j];
        out[i * 4 + j] = sum;
      }
    }
    return out;
  },

  norm(v) {
    let sum = 0;
    for (const x of v) sum += x * x;
    return Math.sqrt(sum);
  },

  normalize(v) {
    const n = LMath.norm(v);
    return v.map((x) => x / n);
  },

  // 3x3 rotation of the unit quaternion (x, y, z, w), normalized first (quat_to_matrix).
  quatToMatrix(q) {
    const [x, y, z, w] = LMath.normalize(q);
    return [
      [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
      [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
      [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ];
  },

  // T @ R @ S (compose_trs).
  composeTRS(t, r, s) {
    const m = LMath.quatToMatrix(r);
    return [
      m[0][0] * s[0], m[0][1] * s[1], m[0][2] * s[2], t[0],
      m[1][0] * s[0], m[1][1] * s[1], m[1][2] * s[2], t[1],
      m[2][0] * s[0], m[2][1] * s[1], m[2][2] * s[2], t[2],
      0, 0, 0, 1,
    ];
  },

  isIdentity(m) {
    const id = LMath.identity();
    return m.every((v, i) => v === id[i]);
  },

  invert(m) {
    // Gauss-Jordan with partial pivoting, like LAPACK's LU inversion used by NumPy.
    const a = [];
    for (let i = 0; i < 4; i++) {
      a.push([...m.slice(i * 4, i * 4 + 4), ...[0, 0, 0, 0].map((_, j) => (i === j ? 1 : 0))]);
    }
    for (let c = 0; c < 4; c++) {
      let p = c;
      for (let r = c + 1; r < 4; r++) if (Math.abs(a[r][c]) > Math.abs(a[p][c])) p = r;
      [a[c], a[p]] = [a[p], a[c]];
      const pivot = a[c][c];
      for (let j = 0; j < 8; j++) a[c][j] /= pivot;
      for (let r = 0; r < 4; r++) {
        if (r === c) continue;
        const f = a[r][c];
        if (f !== 0) for (let j = 0; j < 8; j++) a[r][j] -= f * a[c][j];
      }
    }
    const out = new Array(16);
    for (let i = 0; i < 4; i++) for (let j = 0; j < 4; j++) out[i * 4 + j] = a[i][j + 4];
    return out;
  },

  // Inverse transpose of the upper 3x3 (the normal matrix), row-major 3x3.
  normalMatrix(m) {
    const a = m[0], b = m[1], c = m[2];
    const d = m[4], e = m[5], f = m[6];
    const g = m[8], h = m[9], i = m[10];
    const A = e * i - f * h, B = -(d * i - f * g), C = d * h - e * g;
    const det = a * A + b * B + c * C;
    const inv = [
      A / det, -(b * i - c * h) / det, (b * f - c * e) / det,
      B / det, (a * i - c * g) / det, -(a * f - c * d) / det,
      C / det, -(a * h - b * g) / det, (a * e - b * d) / det,
    ];
    return [inv[0], inv[3], inv[6], inv[1], inv[4], inv[7], inv[2], inv[5], inv[8]];
  },

  determinant3(m) {
    return (
      m[0] * (m[5] * m[10] - m[6] * m[9]) -
      m[1] * (m[4] * m[10] - m[6] * m[8]) +
      m[2] * (m[4] * m[9] - m[5] * m[8])
    );
  },

  // World-to-view: the inverse of the world matrix with the scale removed (view_matrix).
  viewFromWorld(world) {
    const rigid = world.slice();
    for (let c = 0; c < 3; c++) {
      const n = Math.sqrt(world[c] ** 2 + world[4 + c] ** 2 + world[8 + c] ** 2);
      for (let r = 0; r < 3; r++) rigid[r * 4 + c] = world[r * 4 + c] / n;
    }
    rigid[12] = rigid[13] = rigid[14] = 0;
    rigid[15] = 1;
    return LMath.invert(rigid);
  },

  lookAtView(eye, target, up) {
    const forward = LMath.normalize([0, 1, 2].map((k) => target[k] - eye[k]));
    let right = LMath.cross(forward, up);
    if (LMath.norm(right) < 1e-9) right = LMath.cross(forward, [1, 0, 0]);
    right = LMath.normalize(right);
    const trueUp = LMath.cross(right, forward);
    const world = [
      right[0], trueUp[0], -forward[0], eye[0],
      right[1], trueUp[1], -forward[1], eye[1],
      right[2], trueUp[2], -forward[2], eye[2],
      0, 0, 0, 1,
    ];
    return LMath.invert(world);
  },

  cross(a, b) {
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  },

  perspective(fovDeg, aspect, near, far) {
    const f = 1.0 / Math.tan((fovDeg * (Math.PI / 180)) / 2.0);
    const m = new Array(16).fill(0);
    m[0] = f / aspect;
    m[5] = f;
    m[10] = (far + near) / (near - far);
    m[11] = (2.0 * far * near) / (near - far);
    m[14] = -1.0;
    return m;
  },

  orthographic(left, right, bottom, top, near, far) {
    const m = LMath.identity();
    m[0] = 2.0 / (right - left);
    m[5] = 2.0 / (top - bottom);
    m[10] = -2.0 / (far - near);
    m[3] = -(right + left) / (right - left);
    m[7] = -(top + bottom) / (top - bottom);
    m[11] = -(far + near) / (far - near);
    return m;
  },

  // The largest singular value of the upper 3x3: the square root of the largest eigenvalue
  // of M^T M (symmetric; the trigonometric solution of its characteristic cubic).
  largestStretch(m) {
    const a = [0, 1, 2].map((i) => [0, 1, 2].map((j) =>
      m[i] * m[j] + m[4 + i] * m[4 + j] + m[8 + i] * m[8 + j]));
    const p1 = a[0][1] ** 2 + a[0][2] ** 2 + a[1][2] ** 2;
    const q = (a[0][0] + a[1][1] + a[2][2]) / 3;
    if (p1 === 0) return Math.sqrt(Math.max(a[0][0], a[1][1], a[2][2]));
    const p2 = (a[0][0] - q) ** 2 + (a[1][1] - q) ** 2 + (a[2][2] - q) ** 2 + 2 * p1;
    const p = Math.sqrt(p2 / 6);
    const b = a.map((row, i) => row.map((v, j) => (v - (i === j ? q : 0)) / p));
    const det = b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1])
      - b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0])
      + b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0]);
    const phi = Math.acos(Math.max(-1, Math.min(1, det / 2))) / 3;
    return Math.sqrt(q + 2 * p * Math.cos(phi));
  },

  // The largest distance from `eye` to a corner of the near clipping rectangle
  // (visibility.near_reach).
  nearReach(viewProjection, eye) {
    const inverse = LMath.invert(viewProjection);
    let reach = 0;
    for (const x of [-1, 1]) {
      for (const y of [-1, 1]) {
        const c = [x, y, -1, 1];
        const w = [0, 1, 2, 3].map((r) => [0, 1, 2, 3].reduce(
          (sum, k) => sum + inverse[r * 4 + k] * c[k], 0));
        reach = Math.max(reach, LMath.norm([0, 1, 2].map((k) => w[k] / w[3] - eye[k])));
      }
    }
    return reach;
  },

  // Column-major float32 for uniformMatrix4fv (matrix_bytes).
  glMat4(m) {
    const out = new Float32Array(16);
    for (let r = 0; r < 4; r++) for (let c = 0; c < 4; c++) out[c * 4 + r] = m[r * 4 + c];
    return out;
  },
};
