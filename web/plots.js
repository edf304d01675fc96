// Drawing: sizes each canvas to its CSS box × devicePixelRatio, then lets the calibration
// module's plot functions (plotters-canvas) draw the whole canvas. Every canvas remembers
// what it shows, so it can be redrawn after a resize, a zoom or a language switch.

const drawn = new Map(); // canvas → () => void (draws it again at the current size)
let lab = null;

export function setLab(module) {
  lab = module;
}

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
 * Draws with `draw(dpr)` now (if the canvas is visible) and again whenever redraw() is
 * called. Errors from a plot are reported through `onError` and leave the canvas blank.
 */
function show(canvas, draw, onError) {
  const run = () => {
    if (!lab || !visible(canvas)) return false;
    const dpr = fit(canvas);
    try {
      draw(dpr);
      canvas.dataset.drawn = '1';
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

function later(canvas) {
  queue.add(canvas);
  if (pumping) return;
  pumping = true;
  requestAnimationFrame(() => setTimeout(pump, 0));
}

function pump() {
  const [canvas] = queue;
  if (!canvas) {
    pumping = false;
    return;
  }
  queue.delete(canvas);
  drawn.get(canvas)?.();
  if (queue.size) requestAnimationFrame(() => setTimeout(pump, 0));
  else pumping = false;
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
  show(canvas, (dpr) => lab.plotResiduals(canvas, series, dpr, labels()), onError);
}

export function index(canvas, costs, labels, onError) {
  show(canvas, (dpr) => lab.plotIndex(canvas, costs, dpr, labels()), onError);
}

export function series(canvas, rows, idx, marks, labels, onError) {
  show(canvas, (dpr) => lab.plotSeries(canvas, rows, idx, marks, dpr, labels()), onError);
}

export function attitude(canvas, curves, labels, onError) {
  show(canvas, (dpr) => lab.plotAttitude(canvas, curves, dpr, labels()), onError);
}

/**
 * A rotatable 3D view: drag with the mouse (or touch), or focus the canvas and use the
 * arrow keys. Redraws at most once per animation frame.
 */
export function sphere(canvas, before, after, labels, onError) {
  const view = canvas._view || (canvas._view = { yaw: 0.6, pitch: 0.35 });
  view.before = before;
  view.after = after;
  show(canvas, (dpr) => lab.plotSphere(canvas, view.before, view.after, view.yaw, view.pitch, dpr, labels()), onError);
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
