// The lab's figures, drawn straight on a 2D canvas: line charts, the residual markers, the
// index plot's log scale and bars, and a rotatable point cloud. Sizes are CSS pixels × the
// device pixel ratio, so figures stay crisp on high-DPI screens and projectors. Every canvas
// remembers what it shows, so it can be redrawn after a resize, a zoom or a language switch.
// The `draw*` functions take a context and a size only (no DOM), so Node tests run them on a
// recording context.

const drawn = new Map(); // canvas → () => void (draws it again at the current size)

function fit(canvas) {
  const dpr = window.devicePixelRatio || 1;
  const rect = canvas.getBoundingClientRect();
  const w = Math.max(1, Math.round((rect.width || canvas.clientWidth || 600) * dpr));
  const h = Math.max(1, Math.round((rect.height || canvas.clientHeight || 360) * dpr));
  if (canvas.width !== w) canvas.width = w;
  if (canvas.height !== h) canvas.height = h;
  return dpr;
}

function visible(canvas) {
  return canvas.offsetParent !== null && canvas.getBoundingClientRect().width > 0;
}

/**
 * Draws with `draw(ctx, size)` now (if the canvas is visible) and again whenever redraw() is
 * called. Errors from a plot are reported through `onError` and leave the canvas blank.
 */
function show(canvas, draw, onError) {
  const run = () => {
    if (!visible(canvas)) return false;
    const dpr = fit(canvas);
    try {
      draw(canvas.getContext('2d'), { w: canvas.width, h: canvas.height, dpr });
      canvas.dataset.drawn = '1';
      // Counts the draws, so a test can wait for a redraw instead of sleeping.
      canvas.dataset.draws = String((Number(canvas.dataset.draws) || 0) + 1);
    } catch (e) {
      canvas.dataset.drawn = '0';
      onError?.(e);
    }
    return true;
  };
  drawn.set(canvas, run);
  later(canvas);
}

// New figures are drawn one per task after the next frame, not in the task that renders the
// numbers: a fit's three figures and the result's tables in one task blocked the thread for
// 50-60 ms after a 1e6-sample fit. This way the numbers are painted first and each figure
// is a short task of its own. Redraws (resize, language, rotation) stay immediate.
const queue = new Set();
let pumping = false;

// <html data-drawing="1"> while figures wait in the queue (the end-to-end tests wait on it).
function setPumping(on) {
  pumping = on;
  document.documentElement.dataset.drawing = on ? '1' : '0';
}

function later(canvas) {
  queue.add(canvas);
  if (pumping) return;
  setPumping(true);
  requestAnimationFrame(() => setTimeout(pump, 0));
}

function pump() {
  const [canvas] = queue;
  if (!canvas) {
    setPumping(false);
    return;
  }
  queue.delete(canvas);
  drawn.get(canvas)?.();
  if (queue.size) requestAnimationFrame(() => setTimeout(pump, 0));
  else setPumping(false);
}

export function clear(canvas) {
  drawn.delete(canvas);
  queue.delete(canvas);
  const ctx = canvas.getContext('2d');
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  canvas.dataset.drawn = '0';
}

/** Draws every remembered canvas again (resize, language, tab switch). */
export function redrawAll(root = document) {
  for (const [canvas, run] of drawn) if (root.contains(canvas)) run();
}

/** Residual per point; `series` is [before, after] or [raw, PX4, after] (Float64Arrays). */
export function residuals(canvas, series, labels, onError) {
  show(canvas, (ctx, size) => drawResiduals(ctx, size, series, labels()), onError);
}

/** Cost per iteration (log scale) and a before/after bar. */
export function index(canvas, costs, labels, onError) {
  show(canvas, (ctx, size) => drawIndex(ctx, size, costs, labels()), onError);
}

/** Up to three rows of a time series over `idx`, with vertical rules at `marks`. */
export function series(canvas, rows, idx, marks, labels, onError) {
  show(canvas, (ctx, size) => drawLines(ctx, size, idx, rows, marks, labels()), onError);
}

/**
 * Pitch and roll curves (degrees) over the sample number: the first half of `curves` (one
 * calibration) wide, the second half dashed on top in a darker shade of the same colour, so
 * curves that coincide both stay visible.
 */
export function attitude(canvas, curves, labels, onError) {
  const half = curves.length / 2;
  const styles = curves.map((_, i) => (i < half ? { width: 3 } : { dash: true, colour: DARK[(i - half) % DARK.length] }));
  show(canvas, (ctx, size) => {
    const n = Math.max(0, ...curves.map((c) => c.length));
    drawLines(ctx, size, Float64Array.from({ length: n }, (_, k) => k), curves, [], labels(), styles);
  }, onError);
}

/**
 * A rotatable 3D view: drag with the mouse (or touch), or focus the canvas and use the
 * arrow keys. Redraws at most once per animation frame.
 */
export function sphere(canvas, before, after, labels, onError) {
  const view = canvas._view || (canvas._view = { yaw: 0.6, pitch: 0.35 });
  view.before = before;
  view.after = after;
  show(canvas, (ctx, size) => drawSphere(ctx, size, view.before, view.after, view, labels()), onError);
  if (canvas._rotatable) return;
  canvas._rotatable = true;
  let pending = false;
  const redraw = () => {
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => {
      pending = false;
      drawn.get(canvas)?.();
    });
  };
  const limit = (p) => Math.max(-1.55, Math.min(1.55, p));
  let drag = null;
  canvas.addEventListener('pointerdown', (e) => {
    drag = { x: e.clientX, y: e.clientY };
    canvas.setPointerCapture?.(e.pointerId);
  });
  canvas.addEventListener('pointermove', (e) => {
    if (!drag) return;
    view.yaw += (e.clientX - drag.x) * 0.01;
    view.pitch = limit(view.pitch + (e.clientY - drag.y) * 0.01);
    drag = { x: e.clientX, y: e.clientY };
    redraw();
  });
  const end = () => {
    drag = null;
  };
  canvas.addEventListener('pointerup', end);
  canvas.addEventListener('pointercancel', end);
  canvas.addEventListener('keydown', (e) => {
    const step = e.shiftKey ? 0.3 : 0.1;
    if (e.key === 'ArrowLeft') view.yaw -= step;
    else if (e.key === 'ArrowRight') view.yaw += step;
    else if (e.key === 'ArrowUp') view.pitch = limit(view.pitch - step);
    else if (e.key === 'ArrowDown') view.pitch = limit(view.pitch + step);
    else return;
    e.preventDefault();
    redraw();
  });
}

/** Saves the canvas as a PNG file (canvas.toBlob). */
export function savePng(canvas, name) {
  canvas.toBlob((blob) => {
    if (blob) download(blob, name);
  }, 'image/png');
}

export function download(blob, name) {
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10000);
}

// ---------------------------------------------------------------- drawing

/** Series colours, chosen to stay apart for colour-blind readers (Okabe–Ito). */
const PALETTE = ['#e69f00', '#0072b2', '#009e73', '#cc79a7', '#56b4e9', '#d55e00'];
const colour = (i) => PALETTE[i % PALETTE.length];
/** The first two colours, darker: a second calibration drawn over the first. */
const DARK = ['#8a5f00', '#003f63'];
const INK = '#333';
const GRID = '#e6e6e6';

/** The finite range of every value in `arrays`, widened by 5 %; a flat series gets a band of ±5 % of its value (or of 1), no values at all [-1, 1]. */
export function range(arrays) {
  let lo = Infinity;
  let hi = -Infinity;
  for (const a of arrays) {
    for (const v of a) {
      if (!Number.isFinite(v)) continue;
      if (v < lo) lo = v;
      if (v > hi) hi = v;
    }
  }
  if (lo === Infinity) return [-1, 1];
  const pad = hi > lo ? 0.05 * (hi - lo) : Math.max(Math.abs(lo), 1) * 0.05;
  return [lo - pad, hi + pad];
}

/** About `count` round tick values (1, 2 or 5 × 10ⁿ apart) inside [lo, hi], and their step. */
export function ticks(lo, hi, count = 6) {
  const raw = (hi - lo) / count;
  if (!(raw > 0 && Number.isFinite(raw))) return { values: [], step: 0 };
  const magnitude = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((m) => m * magnitude).find((s) => s >= raw * (1 - 1e-9));
  const values = [];
  for (let k = Math.ceil(lo / step - 1e-9); k * step <= hi + step * 1e-9; k++) values.push(k * step + 0); // + 0 turns -0 into 0
  return { values, step };
}

/** Powers of ten inside [lo, hi] (lo > 0), with 2× and 5× between them when there are fewer than three. */
export function logTicks(lo, hi) {
  const values = [];
  for (let k = Math.ceil(Math.log10(lo) - 1e-9); 10 ** k <= hi * (1 + 1e-9); k++) values.push(10 ** k);
  if (values.length >= 3) return values;
  const more = [];
  for (let k = Math.floor(Math.log10(lo)); 10 ** k <= hi; k++) {
    for (const m of [1, 2, 5]) if (m * 10 ** k >= lo && m * 10 ** k <= hi) more.push(m * 10 ** k);
  }
  return more;
}

/** A tick's text: as many decimals as the step needs, exponents for very large or very small values. */
export function tickText(v, step) {
  if (Math.abs(v) < step * 1e-6) return '0';
  const size = Math.max(Math.abs(v), step);
  if (size >= 1e5 || size < 1e-3) return v.toExponential(1).replace('.0e', 'e').replace('e+', 'e');
  return v.toFixed(Math.max(0, Math.min(6, -Math.floor(Math.log10(step) + 1e-9))));
}

function logText(v) {
  const k = Math.log10(v);
  return Math.abs(k - Math.round(k)) < 1e-9 ? `1e${Math.round(k)}` : v.toExponential(0).replace('e+', 'e');
}

function font(ctx, s, cssPx) {
  ctx.font = `${Math.round(cssPx * s)}px sans-serif`;
}

function scaleOf(dpr) {
  return Math.min(4, Math.max(0.5, dpr || 1));
}

function clearTo(ctx, { w, h }) {
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, w, h);
}

function title(ctx, text, s, [bx, by, bw]) {
  if (!text) return;
  font(ctx, s, 15);
  ctx.fillStyle = INK;
  ctx.textAlign = 'center';
  ctx.textBaseline = 'top';
  ctx.fillText(text, bx + bw / 2, by + 8 * s);
}

/**
 * The frame of a 2D figure inside `box` ([x, y, w, h] in canvas pixels): title, grid, axes,
 * tick labels and axis names. Returns the plot area and the maps from data to pixels, or
 * null when the box is too small to hold a plot.
 */
function frame(ctx, s, box, [x0, x1], [y0, y1], labels, { log = false, wholeX = false } = {}) {
  const [bx, by, bw, bh] = box;
  const area = { l: bx + 64 * s, t: by + (labels.title ? 32 : 10) * s, r: bx + bw - 12 * s, b: by + bh - 40 * s };
  if (area.r - area.l < 8 || area.b - area.t < 8) return null;
  const ly = log ? Math.log10 : (v) => v;
  const X = (v) => area.l + ((v - x0) / (x1 - x0)) * (area.r - area.l);
  const Y = (v) => area.b - ((ly(v) - ly(y0)) / (ly(y1) - ly(y0))) * (area.b - area.t);
  title(ctx, labels.title, s, box);

  const xt = ticks(x0, x1, Math.max(2, Math.round((area.r - area.l) / (90 * s))));
  const xs = wholeX ? xt.values.filter((v) => Math.abs(v - Math.round(v)) < 1e-9) : xt.values;
  const linear = log ? null : ticks(y0, y1, Math.max(2, Math.round((area.b - area.t) / (50 * s))));
  const yt = log ? logTicks(y0, y1) : linear.values;

  ctx.lineWidth = Math.max(1, s);
  ctx.strokeStyle = GRID;
  ctx.beginPath();
  for (const v of xs) {
    ctx.moveTo(Math.round(X(v)) + 0.5, area.t);
    ctx.lineTo(Math.round(X(v)) + 0.5, area.b);
  }
  for (const v of yt) {
    ctx.moveTo(area.l, Math.round(Y(v)) + 0.5);
    ctx.lineTo(area.r, Math.round(Y(v)) + 0.5);
  }
  ctx.stroke();
  ctx.strokeStyle = INK;
  ctx.strokeRect(area.l, area.t, area.r - area.l, area.b - area.t);

  font(ctx, s, 11);
  ctx.fillStyle = INK;
  ctx.textAlign = 'center';
  ctx.textBaseline = 'top';
  for (const v of xs) ctx.fillText(tickText(v, wholeX ? Math.max(1, xt.step) : xt.step), X(v), area.b + 5 * s);
  ctx.textAlign = 'right';
  ctx.textBaseline = 'middle';
  for (const v of yt) ctx.fillText(log ? logText(v) : tickText(v, linear.step), area.l - 5 * s, Y(v));

  font(ctx, s, 12);
  ctx.textAlign = 'center';
  ctx.textBaseline = 'bottom';
  if (labels.x) ctx.fillText(labels.x, (area.l + area.r) / 2, by + bh - 4 * s);
  if (labels.y) {
    ctx.save();
    ctx.translate(bx + 14 * s, (area.t + area.b) / 2);
    ctx.rotate(-Math.PI / 2);
    ctx.textBaseline = 'middle';
    ctx.fillText(labels.y, 0, 0);
    ctx.restore();
  }
  return { area, X, Y };
}

/** Runs `draw` with drawing limited to the plot area. */
function clipped(ctx, { l, t, r, b }, draw) {
  ctx.save();
  ctx.beginPath();
  ctx.rect(l, t, r - l, b - t);
  ctx.clip();
  draw();
  ctx.restore();
}

// A long line is stroked in runs of at most this many points. Without a GPU, Chromium
// rasterises a stroke on this thread, at the end of the task that drew it, and one path
// through 1500 samples that jump across the plot at every point (a noisy magnetometer log)
// took it 100-250 ms per figure; in runs of 64 points the same figure takes about 20 ms.
const RUN = 64;

/**
 * A stroked line through the finite points; a gap where a value is missing. Each run of a
 * long line starts one segment back, so every corner keeps its join, and with the dash
 * pattern's phase where the run before left it.
 */
function polyline(ctx, xs, ys, X, Y) {
  const n = Math.min(xs.length, ys.length);
  let run = []; // [x, y] of the points of the run being built
  let along = 0; // length of the line before the run's first point
  const stroke = () => {
    if (run.length < 2) return;
    ctx.beginPath();
    ctx.lineDashOffset = along;
    run.forEach(([x, y], i) => (i ? ctx.lineTo(x, y) : ctx.moveTo(x, y)));
    ctx.stroke();
  };
  for (let k = 0; k < n; k++) {
    if (!Number.isFinite(xs[k]) || !Number.isFinite(ys[k])) {
      stroke();
      run = [];
      along = 0;
      continue;
    }
    if (run.length === RUN) {
      stroke();
      for (let i = 1; i < RUN - 1; i++) along += Math.hypot(run[i][0] - run[i - 1][0], run[i][1] - run[i - 1][1]);
      run = run.slice(-2);
    }
    run.push([X(xs[k]), Y(ys[k])]);
  }
  stroke();
  ctx.lineDashOffset = 0;
}

/** Filled dots, all in one path (one path per dot is what made large figures slow). */
function dots(ctx, points, radius) {
  ctx.beginPath();
  for (const [x, y] of points) {
    ctx.moveTo(x + radius, y);
    ctx.arc(x, y, radius, 0, 2 * Math.PI);
  }
  ctx.fill();
}

/** The legend in the upper right of `area`: `entries` of { name, colour, dot, dash }, unnamed ones left out. */
function legend(ctx, s, area, entries) {
  const shown = entries.filter((e) => e.name);
  if (!shown.length) return;
  font(ctx, s, 11);
  const row = 17 * s;
  const text = Math.max(...shown.map((e) => ctx.measureText(e.name).width));
  const w = text + 36 * s;
  const h = row * shown.length + 8 * s;
  const x = area.r - w - 6 * s;
  const y = area.t + 6 * s;
  ctx.fillStyle = 'rgba(255, 255, 255, 0.85)';
  ctx.fillRect(x, y, w, h);
  ctx.strokeStyle = 'rgba(0, 0, 0, 0.3)';
  ctx.lineWidth = Math.max(1, s);
  ctx.strokeRect(x, y, w, h);
  ctx.textAlign = 'left';
  ctx.textBaseline = 'middle';
  shown.forEach((e, i) => {
    const cy = y + 4 * s + row * (i + 0.5);
    ctx.fillStyle = e.colour;
    ctx.strokeStyle = e.colour;
    if (e.dot) dots(ctx, [[x + 14 * s, cy]], 3.5 * s);
    else {
      ctx.lineWidth = 2 * s;
      ctx.setLineDash(e.dash ? [4 * s, 3 * s] : []);
      ctx.beginPath();
      ctx.moveTo(x + 6 * s, cy);
      ctx.lineTo(x + 22 * s, cy);
      ctx.stroke();
      ctx.setLineDash([]);
    }
    ctx.fillStyle = INK;
    ctx.fillText(e.name, x + 28 * s, cy);
  });
}

/**
 * Line series over a common x axis, with vertical rules at `marks` and a legend;
 * `styles[i]` may give a series a `width` (CSS px, default 1.5), a `colour`, or make it `dash`ed.
 */
export function drawLines(ctx, size, xs, series, marks, labels, styles = []) {
  const s = scaleOf(size.dpr);
  clearTo(ctx, size);
  const yr = range(series);
  const f = frame(ctx, s, [0, 0, size.w, size.h], range([xs]), yr, labels, { wholeX: true });
  if (!f) return;
  clipped(ctx, f.area, () => {
    ctx.strokeStyle = 'rgba(0, 0, 0, 0.25)';
    ctx.lineWidth = s;
    ctx.beginPath();
    for (const m of marks) {
      if (!Number.isFinite(m)) continue;
      ctx.moveTo(f.X(m), f.area.t);
      ctx.lineTo(f.X(m), f.area.b);
    }
    ctx.stroke();
    ctx.lineJoin = 'round';
    series.forEach((ys, i) => {
      ctx.strokeStyle = styles[i]?.colour ?? colour(i);
      ctx.lineWidth = (styles[i]?.width ?? 1.5) * s;
      ctx.setLineDash(styles[i]?.dash ? [6 * s, 4 * s] : []);
      polyline(ctx, xs, ys, f.X, f.Y);
    });
    ctx.setLineDash([]);
  });
  legend(ctx, s, f.area, series.map((_, i) => ({ name: labels.series?.[i], colour: styles[i]?.colour ?? colour(i), dash: styles[i]?.dash })));
}

/** The course's residual figure: ‖h‖ − g per point for each series (before/after, or raw/PX4/after). */
export function drawResiduals(ctx, size, series, labels) {
  const s = scaleOf(size.dpr);
  clearTo(ctx, size);
  const n = Math.max(0, ...series.map((r) => r.length));
  const f = frame(ctx, s, [0, 0, size.w, size.h], [0.5, n + 0.5], range([...series, [0]]), labels, { wholeX: true });
  if (!f) return;
  const radius = (n > 400 ? 1.5 : 3) * s;
  clipped(ctx, f.area, () => {
    ctx.strokeStyle = 'rgba(0, 0, 0, 0.4)';
    ctx.lineWidth = s;
    ctx.beginPath();
    ctx.moveTo(f.area.l, f.Y(0));
    ctx.lineTo(f.area.r, f.Y(0));
    ctx.stroke();
    series.forEach((r, i) => {
      const points = [];
      for (let k = 0; k < r.length; k++) if (Number.isFinite(r[k])) points.push([f.X(k + 1), f.Y(r[k])]);
      if (n <= 60) {
        ctx.globalAlpha = 0.6;
        ctx.strokeStyle = colour(i);
        ctx.lineWidth = s;
        polyline(ctx, Float64Array.from(r, (_, k) => k + 1), r, f.X, f.Y);
        ctx.globalAlpha = 1;
      }
      ctx.fillStyle = colour(i);
      dots(ctx, points, radius);
    });
  });
  legend(ctx, s, f.area, series.map((_, i) => ({ name: labels.series?.[i], colour: colour(i), dot: true })));
}

/**
 * The index plot: the cost per LM iteration on a log scale (iteration 0 is the start) and,
 * beside it on the same scale, bars of the cost before and after.
 */
export function drawIndex(ctx, size, costs, labels) {
  const s = scaleOf(size.dpr);
  clearTo(ctx, size);
  const positive = Array.from(costs).filter((c) => Number.isFinite(c) && c > 0);
  const [lo, hi] = positive.length ? [Math.min(...positive) / 2, Math.max(...positive) * 2] : [1e-6, 1];
  const n = Math.max(costs.length, 2) - 1;
  const split = Math.round(size.w * 0.72);
  const f = frame(ctx, s, [0, 0, split, size.h], [0, n], [lo, hi], labels, { log: true, wholeX: true });
  if (!f) return;
  const points = [];
  for (let k = 0; k < costs.length; k++) if (Number.isFinite(costs[k]) && costs[k] > 0) points.push([f.X(k), f.Y(costs[k])]);
  clipped(ctx, f.area, () => {
    ctx.strokeStyle = colour(1);
    ctx.fillStyle = colour(1);
    ctx.lineWidth = 2 * s;
    ctx.beginPath();
    points.forEach(([x, y], k) => (k ? ctx.lineTo(x, y) : ctx.moveTo(x, y)));
    ctx.stroke();
    dots(ctx, points, 3 * s);
  });

  // Before and after as bars, each with its value above and its name below.
  const values = [positive[0] ?? lo, positive[positive.length - 1] ?? lo];
  const slot = (size.w - split - 12 * s) / 2;
  if (slot < 4) return;
  ctx.textAlign = 'center';
  values.forEach((v, i) => {
    const x = split + slot * i + slot * 0.15;
    const top = f.Y(v);
    ctx.fillStyle = colour(i * 2);
    ctx.fillRect(x, top, slot * 0.7, f.area.b - top);
    font(ctx, s, 11);
    ctx.fillStyle = INK;
    ctx.textBaseline = 'bottom';
    ctx.fillText(v.toExponential(2).replace('e+', 'e'), x + slot * 0.35, top - 3 * s);
    ctx.textBaseline = 'top';
    ctx.fillText(labels.series?.[i] ?? '', x + slot * 0.35, f.area.b + 5 * s);
  });
  ctx.strokeStyle = INK;
  ctx.lineWidth = Math.max(1, s);
  ctx.beginPath();
  ctx.moveTo(split, f.area.b);
  ctx.lineTo(size.w - 12 * s, f.area.b);
  ctx.stroke();
}

/**
 * Samples before and after calibration in 3D (flat x, y, z triples), seen from `view.yaw`
 * and `view.pitch` (radians), with the unit sphere's three great circles and the axes.
 */
export function drawSphere(ctx, size, before, after, view, labels) {
  const s = scaleOf(size.dpr);
  clearTo(ctx, size);
  title(ctx, labels.title, s, [0, 0, size.w, size.h]);
  let extent = 1;
  for (const p of [before, after]) {
    for (let k = 0; k + 2 < p.length; k += 3) {
      const r = Math.hypot(p[k], p[k + 1], p[k + 2]);
      if (Number.isFinite(r) && r > extent) extent = r;
    }
  }
  extent *= 1.1;
  const top = (labels.title ? 32 : 10) * s;
  const cx = size.w / 2;
  const cy = (top + size.h) / 2;
  const k = Math.max(0, Math.min(size.w, size.h - top) / 2 - 8 * s) / extent;
  const [cyaw, syaw, cpitch, spitch] = [Math.cos(view.yaw), Math.sin(view.yaw), Math.cos(view.pitch), Math.sin(view.pitch)];
  // Turn about z by the yaw, then tilt the view down by the pitch; z points up on screen.
  const project = (x, y, z) => {
    const u = x * cyaw - y * syaw;
    const v = x * syaw + y * cyaw;
    return [cx + u * k, cy - (z * cpitch - v * spitch) * k];
  };

  ctx.lineWidth = s;
  ctx.strokeStyle = 'rgba(0, 0, 0, 0.25)';
  for (let axis = 0; axis < 3; axis++) {
    ctx.beginPath();
    for (let i = 0; i <= 72; i++) {
      const t = (i / 72) * 2 * Math.PI;
      const [a, b] = [Math.cos(t), Math.sin(t)];
      const [x, y] = project(...(axis === 0 ? [0, a, b] : axis === 1 ? [a, 0, b] : [a, b, 0]));
      if (i) ctx.lineTo(x, y);
      else ctx.moveTo(x, y);
    }
    ctx.stroke();
  }
  ctx.strokeStyle = 'rgba(0, 0, 0, 0.5)';
  ctx.fillStyle = INK;
  font(ctx, s, 12);
  ctx.textAlign = 'center';
  ctx.textBaseline = 'middle';
  ['x', 'y', 'z'].forEach((name, axis) => {
    const end = [0, 0, 0];
    end[axis] = extent;
    const [x0, y0] = project(...end.map((v) => -v));
    const [x1, y1] = project(...end);
    ctx.beginPath();
    ctx.moveTo(x0, y0);
    ctx.lineTo(x1, y1);
    ctx.stroke();
    const [xl, yl] = project(...end.map((v) => v * 1.06));
    ctx.fillText(name, xl, yl);
  });

  [before, after].forEach((p, i) => {
    const points = [];
    for (let j = 0; j + 2 < p.length; j += 3) {
      if (Number.isFinite(p[j]) && Number.isFinite(p[j + 1]) && Number.isFinite(p[j + 2])) points.push(project(p[j], p[j + 1], p[j + 2]));
    }
    ctx.fillStyle = colour(i * 2 + 1);
    dots(ctx, points, 2.5 * s);
  });
  const area = { l: 0, t: top, r: size.w, b: size.h };
  legend(ctx, s, area, [0, 1].map((i) => ({ name: labels.series?.[i], colour: colour(i * 2 + 1), dot: true })));
}
