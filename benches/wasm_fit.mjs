// The wasm side of the benchmark: the page's own module (web/pkg, built by `make wasm`)
// run in Node, timed the way the native `bench` example times the same core calls.
//
//   node benches/wasm_fit.mjs fit FILE MODEL REPEATS [closed-form]
//   node benches/wasm_fit.mjs inspect FILE REPEATS
//
// `fit` calls fitMag, which is experiment::calibrate_mag plus the conversion of the
// outcome to JavaScript objects; `until_last_iteration_s` is when LM's last progress
// callback ran, so it excludes that conversion and compares with the native figure of
// the same name. `inspect` is what the page does when a file is dropped (input::load, the
// header panel, a thinned series). Prints one JSON object.

import { readFileSync } from "node:fs";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath, pathToFileURL } from "node:url";
import { performance } from "node:perf_hooks";

const root = join(dirname(fileURLToPath(import.meta.url)), "..");
const pkg = resolve(process.env.PKG ?? join(root, "web", "pkg"));
const wasm = await import(pathToFileURL(join(pkg, "imucal_wasm.js")).href);
wasm.initSync({ module: readFileSync(join(pkg, "imucal_wasm_bg.wasm")) });

const CAL_MAG0 = { CAL_MAG0_XOFF: 0.064, CAL_MAG0_YOFF: 0.014, CAL_MAG0_ZOFF: -0.053 };
for (const a of "XYZ") CAL_MAG0[`CAL_MAG0_${a}SCALE`] = 1;

const median = (v) => {
  const s = [...v].sort((a, b) => a - b);
  const n = s.length;
  return n % 2 ? s[(n - 1) / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
};

const [command, file, ...rest] = process.argv.slice(2);
const bytes = new Uint8Array(readFileSync(file));

if (command === "fit") {
  const [model, repeatsArg, start] = rest;
  const request = { model, cal: CAL_MAG0, start: start === "closed-form" ? "closed_form" : "given" };
  const lm = [];
  const total = [];
  // One untimed run first: V8 compiles wasm with its baseline tier and optimises hot
  // functions later, so the first run is the cold page, the median the warm one.
  const cold = performance.now();
  let result = wasm.fitMag(bytes, request, () => true);
  const coldSeconds = (performance.now() - cold) / 1e3;
  for (let i = 0; i < Math.max(1, Number(repeatsArg)); i++) {
    const t0 = performance.now();
    let last = t0;
    result = wasm.fitMag(bytes, request, () => {
      last = performance.now();
      return true;
    });
    total.push((performance.now() - t0) / 1e3);
    lm.push((last - t0) / 1e3);
  }
  const r = result.report;
  console.log(
    JSON.stringify({
      file,
      model,
      closed_form: start === "closed-form",
      points: r.points,
      until_last_iteration_s: median(lm),
      total_s: median(total),
      cold_total_s: coldSeconds,
      iterations: r.iterations,
      termination: r.termination,
      cost_after: r.cost_after,
      params: r.params,
    }),
  );
} else if (command === "inspect") {
  const times = [];
  let records = wasm.inspect(bytes, 4000).records; // warm-up, as for fit
  for (let i = 0; i < Math.max(1, Number(rest[0])); i++) {
    const t0 = performance.now();
    records = wasm.inspect(bytes, 4000).records;
    times.push((performance.now() - t0) / 1e3);
  }
  const seconds = median(times);
  const mb = bytes.length / 1e6;
  console.log(JSON.stringify({ file, mb, records, seconds, mb_per_s: mb / seconds }));
} else {
  console.error("usage: wasm_fit.mjs fit FILE MODEL REPEATS [closed-form] | inspect FILE REPEATS");
  process.exit(2);
}
