// @ts-check
// The page's figures. Each is drawn by the calibration module (imucal-plot: plotters, in
// Rust, the same code that writes `calib fit --plot` SVG files) on a canvas sized to its
// CSS size × devicePixelRatio. This file only remembers what each canvas shows, so it can be
// drawn again after a resize, a language switch or a rotation, and turns the 3-D views.
//
// New figures are drawn one per task after the next frame, not in the task that renders the
// numbers, so the numbers are painted first and each figure is a short task of its own.
// Redraws (resize, language, rotation) are immediate.

import * as lab from './pkg/imucal_wasm.js';
import { lang } from './i18n.js';

/** @typedef {import('./pkg/imucal_wasm.js').Decimated} Decimated */
/** @typedef {Float64Array | number[]} Numbers */
/**
 * What a failed draw is reported to (a panel's message box).
 * @typedef {(e: unknown) => void} OnError
 */

const drawn = new Map(); // canvas → () => void (draws it again at the current size)
const queue = new Set();
let pumping = false;

function visible(canvas) {
  return canvas.offsetParent !== null && canvas.getBoundingClientRect().width > 0;
}

/** Remembers `draw(lang, pixelRatio)` for `canvas` and draws it soon; errors go to `onError`. */
function show(canvas, draw, onError) {
  const run = () => {
    if (!visible(canvas)) return;
    try {
      draw(lang(), window.devicePixelRatio || 1);
      canvas.dataset.drawn = '1';
      // Counts the draws, so a test can wait for a redraw instead of sleeping.
      canvas.dataset.draws = String((Number(canvas.dataset.draws) || 0) + 1);
    } catch (e) {
      canvas.dataset.drawn = '0';
      onError?.(e);
    }
  };
  drawn.set(canvas, run);
  queue.add(canvas);
  if (!pumping) {
    setPumping(true);
    requestAnimationFrame(() => setTimeout(pump, 0));
  }
}

// <html data-drawing="1"> while figures wait in the queue (the end-to-end tests wait on it).
function setPumping(on) {
  pumping = on;
  document.documentElement.dataset.drawing = on ? '1' : '0';
}

function pump() {
  const [canvas] = queue;
  if (!canvas) return setPumping(false);
  queue.delete(canvas);
  drawn.get(canvas)?.();
  if (queue.size) requestAnimationFrame(() => setTimeout(pump, 0));
  else setPumping(false);
}

// Tab 5's figures, drawn by its module.
export { show as draw };

export function clear(canvas) {
  drawn.delete(canvas);
  queue.delete(canvas);
  canvas.getContext('2d').clearRect(0, 0, canvas.width, canvas.height);
  canvas.dataset.drawn = '0';
}

/** Draws every remembered canvas under `root` again (resize, language, tab switch). */
export function redrawAll(root = document) {
  for (const [canvas, run] of drawn) if (root.contains(canvas)) run();
}

/**
 * Residual per point before and after the fit (and under PX4's own calibration). `unit`:
 * 'm/s2', 'g', 'normalised' or 'gauss'. The module thins long series (min and max per run).
 * @param {HTMLCanvasElement} canvas
 * @param {{before: Numbers, after: Numbers, px4?: Numbers | null, unit: string}} data
 * @param {OnError} [onError]
 */
export function residuals(canvas, { before, after, px4, unit }, onError) {
  show(canvas, (l, dpr) => lab.drawResiduals(canvas, before, after, px4, unit, l, dpr), onError);
}

/**
 * The index figure: cost per LM iteration (log scale) with the before/after bars.
 * @param {HTMLCanvasElement} canvas
 * @param {{costs: Numbers, before: number, after: number, px4?: number | null, unit: string}} data
 * @param {OnError} [onError]
 */
export function index(canvas, { costs, before, after, px4, unit }, onError) {
  show(canvas, (l, dpr) => lab.drawIndex(canvas, costs, before, after, px4, unit, l, dpr), onError);
}

/**
 * x, y, z over the record index, the feature points' records marked.
 * @param {HTMLCanvasElement} canvas
 * @param {Decimated & {unit: string}} data
 * @param {OnError} [onError]
 */
export function series(canvas, { rows, index: records, marks, unit }, onError) {
  show(canvas, (l, dpr) => lab.drawSeries(canvas, rows[0], rows[1], rows[2], records, marks, unit, l, dpr), onError);
  canvas.dataset.xMax = String(records.length ? records[records.length - 1] : 0);
}

/**
 * Pitch and roll (radians) over the record index: g = 9.8 solid, g = 1 dashed.
 * @param {HTMLCanvasElement} canvas
 * @param {{pitch: Numbers, roll: Numbers, pitchG1?: Numbers | null, rollG1?: Numbers | null, index: Float64Array}} data
 * @param {OnError} [onError]
 */
export function attitude(canvas, { pitch, roll, pitchG1, rollG1, index: records }, onError) {
  show(canvas, (l, dpr) => lab.drawAttitude(canvas, pitch, roll, pitchG1, rollG1, records, l, dpr), onError);
  canvas.dataset.xMax = String(records.length ? records[records.length - 1] : 0);
}

/**
 * Points before and after (flat x, y, z) on the unit sphere; turned by drag, touch or keys.
 * @param {HTMLCanvasElement} canvas
 * @param {Numbers} before
 * @param {Numbers} after
 * @param {OnError} [onError]
 */
export function sphere(canvas, before, after, onError) {
  const view = rotatable(canvas);
  show(canvas, (l, dpr) => lab.drawCloud(canvas, before, after, view.yaw, view.pitch, l, dpr), onError);
}

/**
 * The live capture's coverage: the captured accelerometer poses (flat x, y, z directions) on
 * the sphere, or the magnetometer's six face counts (+x −x +y −y +z −z) against `target`.
 * @param {HTMLCanvasElement} canvas
 * @param {{poses: Numbers, faces?: Uint32Array | null, target: number}} data
 * @param {OnError} [onError]
 */
export function coverage(canvas, { poses, faces, target }, onError) {
  const view = rotatable(canvas);
  show(canvas, (l, dpr) => lab.drawCoverage(canvas, poses, faces, target, view.yaw, view.pitch, l, dpr), onError);
}

/** The canvas's view {yaw, pitch}, turned by the mouse, touch or the arrow keys once focused. */
function rotatable(canvas) {
  if (canvas._view) return canvas._view;
  const view = (canvas._view = { yaw: 0.6, pitch: 0.35 });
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
  return view;
}
