// @ts-check
// The pose pictures of the capture guide: a small SVG of the board lying so that its
// accelerometer reading points along a pose's direction (the core's LiveCourse).

const SVG = 'http://www.w3.org/2000/svg';

/** The rotation (3×3, rows) taking unit vector `u` to `d`, the smallest such turn. */
function rotationTo(u, d) {
  const n = Math.hypot(...u);
  const a = u.map((x) => x / n);
  const c = a[0] * d[0] + a[1] * d[1] + a[2] * d[2];
  if (c < -0.9999) return [[1, 0, 0], [0, -1, 0], [0, 0, -1]]; // upside down: roll half a turn
  const v = [a[1] * d[2] - a[2] * d[1], a[2] * d[0] - a[0] * d[2], a[0] * d[1] - a[1] * d[0]];
  const K = [[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]];
  const K2 = K.map((r, i) => r.map((_, j) => K[i][0] * K[0][j] + K[i][1] * K[1][j] + K[i][2] * K[2][j]));
  const k = 1 / (1 + c);
  return K.map((r, i) => r.map((x, j) => (i === j ? 1 : 0) + x + K2[i][j] * k));
}

const mul = (R, p) => R.map((r) => r[0] * p[0] + r[1] * p[1] + r[2] * p[2]);
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const unit = (v) => v.map((x) => x / Math.hypot(...v));
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
/** An orthographic camera in the level frame (x forward, y right, z down). */
const VIEW = unit([-0.55, 0.45, -0.7]);
const SCREEN_X = unit(cross([0, 0, -1], VIEW));
const SCREEN_Y = cross(SCREEN_X, VIEW); // screen y grows downwards

/**
 * A small picture of the board lying so that its reading points along `u`: the board is
 * turned from level by the smallest rotation and seen from behind, right and above; its top
 * face is blue with an arrow to the nose, its nose face orange.
 */
export function poseIcon(u) {
  const R = rotationTo(u, [0, 0, -1]);
  const hx = 1;
  const hy = 0.65;
  const hz = 0.14;
  const view = VIEW; // towards the viewer: behind, to the right of and above the board
  const project = (p) => [dot(SCREEN_X, p), dot(SCREEN_Y, p)];
  const faces = [
    { n: [0, 0, -1], c: [[1, 1], [1, -1], [-1, -1], [-1, 1]].map(([x, y]) => [x * hx, y * hy, -hz]), cls: 'top' },
    { n: [0, 0, 1], c: [[1, 1], [-1, 1], [-1, -1], [1, -1]].map(([x, y]) => [x * hx, y * hy, hz]), cls: 'bottom' },
    { n: [1, 0, 0], c: [[1, 1], [-1, 1], [-1, -1], [1, -1]].map(([y, z]) => [hx, y * hy, z * hz]), cls: 'front' },
    { n: [-1, 0, 0], c: [[1, 1], [1, -1], [-1, -1], [-1, 1]].map(([y, z]) => [-hx, y * hy, z * hz]), cls: 'side' },
    { n: [0, 1, 0], c: [[1, 1], [1, -1], [-1, -1], [-1, 1]].map(([x, z]) => [x * hx, hy, z * hz]), cls: 'side' },
    { n: [0, -1, 0], c: [[1, 1], [-1, 1], [-1, -1], [1, -1]].map(([x, z]) => [x * hx, -hy, z * hz]), cls: 'side' },
  ];
  const svg = document.createElementNS(SVG, 'svg');
  svg.setAttribute('viewBox', '-1.5 -1.5 3 3');
  svg.setAttribute('class', 'pose-icon');
  svg.setAttribute('aria-hidden', 'true');
  let lowest = -Infinity;
  for (const f of faces) {
    const n = mul(R, f.n);
    const pts = f.c.map((p) => project(mul(R, p)));
    for (const [, y] of pts) lowest = Math.max(lowest, y);
    if (dot(n, view) <= 0.01) continue;
    const poly = document.createElementNS(SVG, 'polygon');
    poly.setAttribute('points', pts.map((p) => p.map((v) => v.toFixed(3)).join(',')).join(' '));
    poly.setAttribute('class', f.cls);
    svg.append(poly);
    if (f.cls === 'top' || f.cls === 'bottom') {
      // An arrow to the nose, on the top face or (seen through) on the bottom one.
      const z = f.cls === 'top' ? -hz : hz;
      const a = project(mul(R, [-0.55 * hx, 0, z]));
      const b = project(mul(R, [0.7 * hx, 0, z]));
      const l = project(mul(R, [0.35 * hx, -0.3 * hy, z]));
      const r = project(mul(R, [0.35 * hx, 0.3 * hy, z]));
      const arrow = document.createElementNS(SVG, 'polyline');
      arrow.setAttribute('points', [a, b, l, b, r].map((p) => p.map((v) => v.toFixed(3)).join(',')).join(' '));
      arrow.setAttribute('class', 'nose');
      svg.append(arrow);
    }
  }
  const ground = document.createElementNS(SVG, 'line');
  ground.setAttribute('x1', '-1.4');
  ground.setAttribute('x2', '1.4');
  ground.setAttribute('y1', String(lowest + 0.06));
  ground.setAttribute('y2', String(lowest + 0.06));
  ground.setAttribute('class', 'ground');
  svg.append(ground);
  return svg;
}
