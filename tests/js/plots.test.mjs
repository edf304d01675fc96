// The figures' drawing code on a recording 2D context: what is drawn, and that no
// coordinate handed to the canvas is ever NaN or infinite, whatever the data.
// Run with `node --test tests/js/`.

import test from 'node:test';
import assert from 'node:assert/strict';
import { drawIndex, drawLines, drawResiduals, drawSphere, logTicks, range, ticks, tickText } from '../../web/plots.js';

/** A stand-in CanvasRenderingContext2D that records every call and property write. */
function recorder() {
  const calls = [];
  const ctx = new Proxy(
    {},
    {
      get(_, name) {
        if (name === 'calls') return calls;
        if (name === 'measureText') return (text) => ({ width: 6 * String(text).length });
        return (...args) => calls.push({ name, args });
      },
      set(_, name, value) {
        calls.push({ name: `=${String(name)}`, args: [value] });
        return true;
      },
    },
  );
  return ctx;
}

const size = { w: 640, h: 400, dpr: 1 };
const count = (ctx, name) => ctx.calls.filter((c) => c.name === name).length;
const texts = (ctx) => ctx.calls.filter((c) => c.name === 'fillText').map((c) => c.args[0]);

function assertFinite(ctx) {
  for (const c of ctx.calls) {
    for (const a of c.args) if (typeof a === 'number') assert.ok(Number.isFinite(a), `${c.name}(${c.args.join(', ')})`);
  }
}

test('ticks are round numbers inside the range', () => {
  assert.deepEqual(ticks(0, 1, 5).values.map((v) => tickText(v, 0.2)), ['0', '0.2', '0.4', '0.6', '0.8', '1.0']);
  const t = ticks(-0.35, 0.35, 7);
  assert.equal(t.step, 0.1);
  assert.deepEqual(t.values.map((v) => tickText(v, t.step)), ['-0.3', '-0.2', '-0.1', '0', '0.1', '0.2', '0.3']);
  assert.deepEqual(ticks(0, 18353, 6).values, [0, 5000, 10000, 15000]);
  assert.deepEqual(ticks(1, 1, 6).values, []);
  assert.equal(tickText(2e-5, 1e-5), '2e-5');
  assert.equal(tickText(250000, 50000), '2.5e5');
});

test('log ticks are powers of ten, with 2 and 5 between them on a short range', () => {
  assert.deepEqual(logTicks(5e-4, 0.7), [1e-3, 1e-2, 1e-1]);
  assert.deepEqual(logTicks(0.2, 6), [0.2, 0.5, 1, 2, 5]);
});

test('a range ignores NaN and gives flat or empty data some height', () => {
  assert.deepEqual(range([[1, NaN, 3]]), [0.9, 3.1]);
  assert.deepEqual(range([[9.8, 9.8]]), [9.8 - 0.49, 9.8 + 0.49]);
  assert.deepEqual(range([[], [NaN]]), [-1, 1]);
});

test('the residual plot draws one marker per finite point and series, and names them', () => {
  const ctx = recorder();
  const before = Float64Array.of(0.1, -0.2, 0.3, NaN);
  const after = Float64Array.of(0.01, -0.02, 0, 0.005);
  drawResiduals(ctx, size, [before, after], { title: 'Residual per point', x: 'point', y: '‖h‖ − g', series: ['before', 'after'] });
  // 3 + 4 markers, and the legend's two.
  assert.equal(count(ctx, 'arc'), 9);
  for (const t of ['Residual per point', 'point', '‖h‖ − g', 'before', 'after']) assert.ok(texts(ctx).includes(t), t);
  assertFinite(ctx);
});

test('the index plot survives zero, NaN and no costs, and labels the bars with their values', () => {
  const ctx = recorder();
  drawIndex(ctx, size, Float64Array.of(0.3376, 0.01, 0, NaN, 0.001049), { title: 'Cost', x: 'iteration', y: 'cost', series: ['before', 'after'] });
  assert.ok(texts(ctx).includes('3.38e-1') && texts(ctx).includes('1.05e-3'), texts(ctx).join(' | '));
  assertFinite(ctx);
  for (const costs of [[], [NaN], [0, 0]]) {
    const empty = recorder();
    drawIndex(empty, size, Float64Array.from(costs), {});
    assertFinite(empty);
  }
});

test('line series leave gaps at missing values and draw a rule per mark', () => {
  const ctx = recorder();
  const x = Float64Array.of(0, 1, 2, 3);
  drawLines(ctx, size, x, [Float64Array.of(9.8, 9.8, NaN, 9.8), Float64Array.of()], Float64Array.of(1, NaN), { series: ['a_x'] });
  /** The path calls from the first stroke colour `colour` was set to up to its stroke. */
  const path = (colour) => {
    const from = ctx.calls.findIndex((c) => c.name === '=strokeStyle' && c.args[0] === colour);
    const to = ctx.calls.findIndex((c, k) => k > from && c.name === 'stroke');
    return ctx.calls.slice(from, to).map((c) => c.name).filter((n) => ['moveTo', 'lineTo'].includes(n));
  };
  // The two points before the gap are a line; the one after it alone draws nothing.
  assert.deepEqual(path('#e69f00'), ['moveTo', 'lineTo']);
  assert.deepEqual(path('rgba(0, 0, 0, 0.25)'), ['moveTo', 'lineTo']);
  assert.ok(texts(ctx).includes('a_x'));
  assertFinite(ctx);
});

test('a long line is stroked in runs that overlap by one segment and carry the dash phase on', () => {
  const ctx = recorder();
  const n = 200;
  const x = Float64Array.from({ length: n }, (_, k) => k);
  const y = Float64Array.from({ length: n }, (_, k) => (k % 2 ? 1 : -1));
  drawLines(ctx, size, x, [y], [], {}, [{ dash: true }]);
  const from = ctx.calls.findIndex((c) => c.name === '=strokeStyle' && c.args[0] === '#e69f00');
  const runs = [];
  for (const c of ctx.calls.slice(from)) {
    if (c.name === 'beginPath') runs.push({ points: [], offset: null });
    else if (c.name === '=lineDashOffset' && runs.at(-1)?.points.length === 0) runs.at(-1).offset = c.args[0];
    else if (c.name === 'moveTo' || c.name === 'lineTo') runs.at(-1).points.push(c.args);
    else if (c.name === 'restore') break;
  }
  assert.ok(runs.length > 1 && runs.every((r) => r.points.length <= 64), runs.map((r) => r.points.length).join(' '));
  let along = 0;
  for (let i = 1; i < runs.length; i++) {
    const [prev, run] = [runs[i - 1].points, runs[i].points];
    assert.deepEqual(run.slice(0, 2), prev.slice(-2)); // the join at the run's first corner is drawn
    for (let k = 1; k < prev.length - 1; k++) along += Math.hypot(prev[k][0] - prev[k - 1][0], prev[k][1] - prev[k - 1][1]);
    assert.ok(Math.abs(runs[i].offset - along) < 1e-6, `run ${i}: dash offset ${runs[i].offset}, line before it ${along}`);
  }
  // Every point is drawn, once in a run's inside or at its ends.
  assert.equal(runs.reduce((a, r) => a + r.points.length, 0) - 2 * (runs.length - 1), n);
  assertFinite(ctx);
});

test('a dashed series is drawn dashed, and so is its legend entry', () => {
  const ctx = recorder();
  const x = Float64Array.of(0, 1, 2);
  const y = Float64Array.of(1, 2, 3);
  drawLines(ctx, size, x, [y, y], [], { series: ['pitch, g = 9.8', 'pitch, g = 1'] }, [{ width: 3 }, { dash: true }]);
  const dashes = ctx.calls.filter((c) => c.name === 'setLineDash' && c.args[0].length).length;
  assert.equal(dashes, 2);
  assert.ok(ctx.calls.some((c) => c.name === '=lineWidth' && c.args[0] === 3));
});

test('the sphere plots every finite sample and turns with the view', () => {
  const before = Float64Array.of(1, 0, 0, 0, 1.1, 0, NaN, 0, 0);
  const after = Float64Array.of(0, 0, 1);
  const a = recorder();
  drawSphere(a, size, before, after, { yaw: 0.5, pitch: 0.3 }, { title: 'Samples', series: ['raw', 'calibrated'] });
  // 3 plotted samples plus the legend's two markers.
  assert.equal(count(a, 'arc'), 5);
  assertFinite(a);
  const b = recorder();
  drawSphere(b, size, before, after, { yaw: 1.5, pitch: 0.3 }, { title: 'Samples', series: ['raw', 'calibrated'] });
  const arcs = (ctx) => ctx.calls.filter((c) => c.name === 'arc').map((c) => c.args.slice(0, 2).join());
  assert.notDeepEqual(arcs(a), arcs(b));
});

test('a canvas too small for a plot gets its background and no plot', () => {
  for (const draw of [
    (ctx) => drawResiduals(ctx, { w: 20, h: 10, dpr: 2 }, [Float64Array.of(1)], { series: ['a'] }),
    (ctx) => drawIndex(ctx, { w: 1, h: 1, dpr: 1 }, Float64Array.of(1, 0.1), { series: ['a', 'b'] }),
    (ctx) => drawLines(ctx, { w: 50, h: 30, dpr: 1 }, Float64Array.of(0, 1), [Float64Array.of(1, 2)], [], {}),
  ]) {
    const ctx = recorder();
    draw(ctx);
    assert.deepEqual(ctx.calls.map((c) => c.name), ['=fillStyle', 'fillRect']);
  }
  const sphere = recorder();
  drawSphere(sphere, { w: 1, h: 1, dpr: 1 }, Float64Array.of(1, 0, 0), Float64Array.of(), { yaw: 0, pitch: 0 }, {});
  assertFinite(sphere);
});
