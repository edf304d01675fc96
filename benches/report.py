#!/usr/bin/env python3
"""Turns benches/run.sh's results.jsonl into the Markdown tables of BENCHMARKS.md.

    python3 benches/report.py target/bench/results.jsonl > target/bench/results.md
"""

import json
import sys


def load(path):
    rows = [json.loads(line) for line in open(path) if line.strip()]
    by = {}
    for r in rows:
        by.setdefault(r["kind"], []).append(r)
    return by


def s(v):
    return f"{v:.3f}" if v >= 0.01 else f"{v * 1e3:.2f} ms"


def secs(v):
    return f"{v:.3f} s" if v >= 0.01 else f"{v * 1e3:.2f} ms"


def mb(kb):
    return f"{kb / 1024:.0f}"


def ratio(a, b):
    return f"{a / b:.1f}×" if b > 0 else "—"


def met(ok):
    return "met" if ok else "**not met**"


def targets(by):
    """The targets of issues 11 and 14, each with its value from this run and met / not met."""
    rows = []
    fits = by.get("fit", [])
    n = max((r["n"] for r in fits), default=0)
    for r in fits:
        if r["n"] != n or r["model"] != "sym":
            continue
        core, sc = r["core"], r["scipy"]
        k = (sc["read_s"] + sc["fit_s"]) / core["total_s"]
        k_proc = r["scipy_process"]["wall_s"] / r["calib"]["wall_s"]
        rows.append((
            f"{n:,}-sample `sym` fit ≥ 10× faster than SciPy `least_squares(method='lm')`",
            f"{k:.1f}× reading + fitting ({secs(core['total_s'])} against {secs(sc['read_s'] + sc['fit_s'])}); "
            f"whole processes {k_proc:.1f}×",
            met(k >= 10),
        ))
        whole = sc["fit_s"] / r["calib"]["wall_s"]
        rows.append((
            f"the whole `calib fit mag --model sym --json` process on {n:,} samples ≥ 15× faster than SciPy's fit alone",
            f"{whole:.1f}× ({secs(r['calib']['wall_s'])} against {secs(sc['fit_s'])})",
            met(whole >= 15),
        ))
    for r in fits:
        if r["n"] != n:
            continue
        one, w = r.get("core_one_core", r["core"]), r["wasm"]
        k = w["until_last_iteration_s"] / one["until_last_iteration_s"]
        k_call = w["total_s"] / one["total_s"]
        rows.append((
            f"wasm ≤ 1.5× native ({n:,} samples, `{r['model']}`)",
            f"{k:.2f}× to the last LM iteration (native on one core); the whole `fitMag` call {k_call:.2f}×",
            met(k <= 1.5),
        ))
    for r in by.get("first_visit", []):
        if r.get("measured") is False:
            rows.append(("first visit ≤ 350 KB gzip -9", f"not measured: {r['reason']}", "**not measured**"))
            continue
        kb = r["total"]["gzip"] / 1024
        rows.append((
            "everything the first visit loads ≤ 350 KB gzip -9",
            f"{kb:.1f} KB in {len(r['files'])} files ({r['total']['gzip']:,} bytes)",
            met(kb <= 350),
        ))
        w = r.get("wire", {}).get("python")
        if w:
            rows.append((
                "a first visit moves each file once (`python3 -m http.server`)",
                f"{w['requests']} requests, {w['gzip'] / 1024:.1f} KB with each body gzip -9 ({w['bytes'] / 1024:.1f} KB raw); "
                f"{len(w['twice'])} files more than once",
                met(not w["twice"] and w["gzip"] <= r["total"]["gzip"]),
            ))
    for r in by.get("page", []):
        if not r.get("measured"):
            rows.append(("course file → numbers and figures ≤ 100 ms", f"not measured: {r['reason']}", "**not measured**"))
            continue
        for c in r["course"]:
            if c.get("missing"):
                rows.append((f"`{c['file']}` → numbers and figures ≤ 100 ms", "the file is missing", "**not measured**"))
                continue
            m = c["median"]
            worst_n = max(c["runs_ms"])
            worst_f = max(c.get("figures_runs_ms", [m["figures_ms"]]))
            rows.append((
                f"`{c['file']}` dropped → numbers on screen ≤ 100 ms",
                f"{m['total_ms']:.0f} ms (median of {c['repeats']}; slowest {worst_n:.0f} ms)",
                met(m["total_ms"] <= 100),
            ))
            rows.append((
                f"`{c['file']}` dropped → figures drawn by plotters on screen ≤ 100 ms",
                f"{m['figures_ms']:.0f} ms (median of {c['repeats']}; slowest {worst_f:.0f} ms)",
                met(m["figures_ms"] <= 100),
            ))
        b = r["big"]
        rows.append((
            f"no main-thread task > 50 ms during a {b['samples']:,}-sample fit (Long Tasks API)",
            f"longest {b['longest_max_ms']:.0f} ms over {b['repeats']} drops (median {b['longest_ms']:.0f} ms; "
            f"{sum(x.get('over_50ms', 0) for x in b['runs'])} tasks over 50 ms in all)",
            met(b["longest_max_ms"] <= 50),
        ))
    for r in by.get("magfit", []):
        if r.get("measured") is False:
            rows.append(("the lab's tab 6 ≥ 10× faster than MAGFit", f"not measured: {r['reason']}", "**not measured**"))
            continue
        lab, mf = r.get("lab"), r.get("magfit")
        what = f"{r['minutes']:g}-minute DataFlash flight ({r['mag_samples']:,} MAG samples)"
        if lab and mf:
            rows.append((
                f"the lab's tab 6 ≥ 10× faster than MAGFit, file → parameters, {what}",
                f"{r['ratio']:.1f}× ({lab['params_ms'] / 1e3:.2f} s against {mf['params_ms'] / 1e3:.2f} s, medians of {r['repeats']})",
                met(r["ratio"] >= 10),
            ))
        if lab and r["mag_samples"] >= 180_000:
            rows.append((
                f"the lab's page ≤ 2 s from file to parameters, {what}",
                f"{lab['params_ms'] / 1e3:.2f} s, median of {r['repeats']} (slowest {lab['slowest_params_ms'] / 1e3:.2f} s; figures {lab['figures_ms'] / 1e3:.2f} s)",
                met(lab["params_ms"] <= 2000),
            ))
        if lab:
            rows.append((
                f"no main-thread task > 50 ms on the lab's page, {what}",
                f"longest {lab['longest_task_ms']:.0f} ms; long tasks per run {', '.join(str(x) for x in lab['longtasks'])}",
                met(lab["longest_task_ms"] <= 50),
            ))
    for r in by.get("flight_calib", []):
        if r["minutes"] >= 30:
            rows.append((
                f"`calib fit flight` ≤ 1 s, whole process, {r['minutes']:g}-minute DataFlash flight",
                f"{r['calib']['wall_s']:.3f} s (peak {r['calib']['peak_kb'] / 1024:.0f} MB)",
                met(r["calib"]["wall_s"] <= 1.0),
            ))
    out = ["### Against the targets", "", "| target | this run | |", "|---|---|---|"]
    out += [f"| {t} | {v} | {ok} |" for t, v, ok in rows]
    out.append("")
    return out


def main():
    by = load(sys.argv[1])
    out = []
    start, end = by["machine"][0], by["machine"][-1]
    out.append(
        f"Machine: {start['cpu']}, {start['cores']} cores, {start['mem_mb']} MB, Linux {start['kernel']}; "
        f"{start['rustc']}, Node {start['node']}, Python {start['python']}, SciPy {start['scipy']}, "
        f"NumPy {start['numpy']}. Load average (1, 5, 15 min) at the start "
        f"{', '.join(f'{x:.1f}' for x in start['load'])}, at the end {', '.join(f'{x:.1f}' for x in end['load'])}."
    )
    marks = by.get("load", [])
    if marks:
        out.append("")
        out.append(
            "Load average (1 min) as each part started: "
            + "; ".join(f"{m['at']} {m['load'][0]:.2f}" for m in marks)
            + "."
        )
    out.append("")
    out += targets(by)
    if by.get("fit"):
        out.append("### `calib fit mag` against SciPy `least_squares(method='lm')`, whole processes")
        out.append("")
        out.append(
            "| samples | model | calib s | calib peak MB | SciPy s | SciPy peak MB | SciPy ÷ calib | "
            "core fit s | SciPy fit s | SciPy ÷ core | iterations (LM / SciPy nfev) | same optimum |"
        )
        out.append("|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---|")
        for r in by.get("fit", []):
            c, sp, core, sc = r["calib"], r["scipy_process"], r["core"], r["scipy"]
            rel = abs(r["calib_cost"] - sc["cost_after"]) / max(sc["cost_after"], 1e-300)
            same = "yes" if rel < 1e-6 else f"Δcost {rel:.1e}"
            out.append(
                f"| {r['n']:,} | {r['model']} | {s(c['wall_s'])} | {mb(c['peak_kb'])} | {s(sp['wall_s'])} | "
                f"{mb(sp['peak_kb'])} | **{ratio(sp['wall_s'], c['wall_s'])}** | {s(core['total_s'])} | "
                f"{s(sc['fit_s'])} | **{ratio(sc['read_s'] + sc['fit_s'], core['total_s'])}** | "
                f"{core['iterations']} / {sc['nfev']} | {same} |"
            )
        out.append("")
        out.append("### The same fit in wasm (Node, the page's module) against native")
        out.append("")
        out.append(
            "| samples | model | native, one core, to last LM iteration s | wasm s | wasm ÷ native | "
            "native, one core, whole call s | wasm fitMag s (incl. conversion to JS) | wasm ÷ native | "
            "native, all cores, to last LM iteration s | wasm cold s | closed-form start: iterations, s |"
        )
        out.append("|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---|")
        for r in by.get("fit", []):
            core, w, cf = r.get("core_one_core", r["core"]), r["wasm"], r["core_closed_form"]
            out.append(
                f"| {r['n']:,} | {r['model']} | {s(core['until_last_iteration_s'])} | {s(w['until_last_iteration_s'])} | "
                f"**{ratio(w['until_last_iteration_s'], core['until_last_iteration_s'])}** | {s(core['total_s'])} | "
                f"{s(w['total_s'])} | {ratio(w['total_s'], core['total_s'])} | {s(r['core']['until_last_iteration_s'])} | "
                f"{s(w['cold_total_s'])} | {cf['iterations']}, {s(cf['total_s'])} |"
            )
        out.append("")
    if by.get("memory"):
        out.append("### Memory of the fit itself (`fit::fit` over points already in memory)")
        out.append("")
        out.append("| points | model | points MB | extra peak MB during the fit | extra ÷ points | of which the report's two residual vectors MB |")
        out.append("|---:|---|---:|---:|---:|---:|")
        for r in by.get("memory", []):
            f = r["fit"]
            out.append(
                f"| {f['points']:,} | {f['model']} | {f['points_bytes'] / 1e6:.0f} | {f['fit_extra_peak_bytes'] / 1e6:.1f} | "
                f"**{f['extra_over_points']:.2f}** | {f['report_residuals_bytes'] / 1e6:.0f} |"
            )
        out.append("")
    for r in by.get("read", []):
        nr, ni, wi = r["native_read"], r["native_inspect"], r["wasm_inspect"]
        out.append(f"### Reading a {nr['mb']:.0f} MB `.bin` ({nr['records']:,} records, float32)")
        out.append("")
        out.append("| what | native MB/s | wasm MB/s | native ÷ wasm |")
        out.append("|---|---:|---:|---:|")
        out.append(f"| `mwlog::read` | {nr['mb_per_s']:.0f} | — | — |")
        out.append(
            f"| file drop: `io::input::load` + inspect + thinned series (wasm: `inspect`) | {ni['mb_per_s']:.0f} | "
            f"{wi['mb_per_s']:.0f} | **{ratio(ni['mb_per_s'], wi['mb_per_s'])}** |"
        )
        out.append("")
    for r in by.get("ulog", []):
        a, m = r["calib_fit_acc"], r["calib_fit_mag_sym"]
        out.append(f"### A PX4 ULog: {r['samples']:,} sensor_accel samples ({r['bytes'] / 1e6:.0f} MB), `calib` whole process")
        out.append("")
        out.append("| command | wall s | peak MB |")
        out.append("|---|---:|---:|")
        out.append(f"| `calib fit acc FILE.ulg --json` (goal ≤ 0.5 s) | {a['wall_s']:.3f} | {a['peak_kb'] / 1024:.0f} |")
        out.append(f"| `calib fit mag FILE.ulg --model sym --json` | {m['wall_s']:.3f} | {m['peak_kb'] / 1024:.0f} |")
        out.append("")
    for p in by.get("page", []):
        u = p.get("ulog")
        if u:
            out.append(f"### The ULog dropped on the page (tab 1, {u['samples']:,} samples)")
            out.append("")
            out.append("| drop → numbers s (goal ≤ 1.5) | figures s | long tasks | longest ms (goal ≤ 50) |")
            out.append("|---:|---:|---:|---:|")
            out.append(f"| {u['total_s']:.2f} | {u['figures_s']:.2f} | {u['longtasks']} | {u['longest_max_ms']} |")
            out.append("")
    for r in by.get("size", []):
        out.append("### The module (`make wasm`: wasm-pack, then npm's `wasm-opt -O3`)")
        out.append("")
        out.append("| file | raw KB | gzip -9 KB |")
        out.append("|---|---:|---:|")
        for f in r["pkg"]:
            out.append(f"| `{f['file']}` | {f['raw'] / 1024:.1f} | {f['gzip'] / 1024:.1f} |")
        raw, gz = sum(f["raw"] for f in r["pkg"]), sum(f["gzip"] for f in r["pkg"])
        out.append(f"| **wasm + JS glue** | {raw / 1024:.1f} | **{gz / 1024:.1f}** |")
        out.append("")
    for r in by.get("first_visit", []):
        if r.get("measured") is False:
            out.append(f"### The first visit\n\nNot measured: {r['reason']}.\n")
            continue
        t = r["total"]
        sw = r.get("service_worker", {})
        out.append(f"### The first visit (a fresh profile in headless Chromium {r['chromium']})")
        out.append("")
        out.append(
            f"Every file the server sent from the opening of the page until it was ready, its samples fitted "
            f"and drawn, and its service worker {'active' if sw.get('active') else 'NOT active'} "
            f"(`python3 -m http.server`; {t['requests']} requests; a file fetched twice counts once)."
        )
        out.append("")
        out.append("| file | requests (by) | raw KB | gzip -9 KB |")
        out.append("|---|---|---:|---:|")
        for f in r["files"]:
            out.append(f"| `{f['file']}` | {f['requests']} ({', '.join(f['by']) or '?'}) | {f['raw'] / 1024:.1f} | {f['gzip'] / 1024:.1f} |")
        out.append(f"| **{len(r['files'])} files** | {t['requests']} | {t['raw'] / 1024:.1f} | **{t['gzip'] / 1024:.1f}** |")
        out.append("")
        out.append(
            "Over the network, request by request (every request the server answered, for the page, the module worker "
            "and the service worker: its body raw and gzip -9, as a compressing server would send it; beside it CDP's "
            "`encodedDataLength` summed over the three, which counts only headers for the scripts Chromium fetches for a worker):"
        )
        out.append("")
        out.append("| server | requests | bodies KB | gzip -9 KB | CDP KB | ready ms | more than once |")
        out.append("|---|---:|---:|---:|---:|---:|---|")
        names = {"python": "`python3 -m http.server` (Last-Modified)", "no_store": "`tests/e2e/server.mjs` (`no-store`)"}
        for name, w in r.get("wire", {}).items():
            twice = ", ".join(f"`{x.split(' (')[0]}`" for x in w["twice"]) or "none"
            out.append(
                f"| {names.get(name, name)} | {w['requests']} | {w['bytes'] / 1024:.1f} | {w['gzip'] / 1024:.1f} | "
                f"{w['cdp_bytes'] / 1024:.1f} | {w['ready_ms']} | {twice} |"
            )
        out.append("")
        if r.get("not_found"):
            out.append("")
            out.append(f"Not found (404): {', '.join(f'`{p}`' for p in r['not_found'])}.")
        out.append("")
    for r in by.get("page", []):
        if not r.get("measured"):
            out.append(f"### The page\n\nNot measured: {r['reason']}.")
            continue
        out.append(f"### The page (headless Chromium {r['chromium']})")
        out.append("")
        out.append(
            "| course file | KB | drop → numbers painted ms | drop → figures painted ms | read the File ms | "
            "inspect (worker) ms | fit (worker) ms | result → painted ms | numbers, per drop ms | figures, per drop ms | draws per figure per drop |"
        )
        out.append("|---|---:|---:|---:|---:|---:|---:|---:|---|---|---|")
        for c in r["course"]:
            if c.get("missing"):
                out.append(f"| `{c['file']}` | — | not found | | | | | | | | |")
                continue
            m = c["median"]
            draws = ", ".join(f"{k.replace('plot-', '')} {v}" for k, v in c.get("draws_per_drop", {}).items())
            out.append(
                f"| `{c['file']}` | {c['bytes'] / 1024:.0f} | **{m['total_ms']:.0f}** | **{m['figures_ms']:.0f}** | "
                f"{m.get('read_ms', 0):.0f} | {m.get('inspect_ms', 0):.0f} | {m.get('fit_ms', 0):.0f} | "
                f"{m.get('render_ms', 0):.0f} | {', '.join(f'{x:.0f}' for x in c['runs_ms'])} | "
                f"{', '.join(f'{x:.0f}' for x in c.get('figures_runs_ms', []))} | {draws} |"
            )
        b = r["big"]
        out.append("")
        out.append(
            "| large log | drop → numbers s | of which fitMag in the worker s | → figures s | long tasks (median) | longest long task ms (median) | "
            "longest of all runs ms | longest frame gap ms (median) | per run: longest ms, count |"
        )
        out.append("|---|---:|---:|---:|---:|---:|---:|---:|---|")
        fit_s = sorted(x.get("fit_ms", 0) for x in b["runs"])[len(b["runs"]) // 2] / 1e3
        runs = "; ".join(f"{x['longest_ms']:.0f}, {x['longtasks']}" for x in b["runs"])
        out.append(
            f"| {b['samples']:,} samples, {b['bytes'] / 1e6:.0f} MB | {b['total_s']:.2f} | {fit_s:.2f} | {b['figures_s']:.2f} | "
            f"{b['longtasks']:g} | **{b['longest_ms']:.0f}** | {b['longest_max_ms']:.0f} | {b.get('frame_gap_ms', 0):.0f} | {runs} |"
        )
        out.append("")
    for r in by.get("teach", []):
        if r.get("measured") is False:
            out.append(f"The teacher's view: not measured ({r.get('reason')}).")
            continue
        out.append("| the teacher's view | students | cores | load | graded s (median) | of which the worker s | long tasks | longest ms | frames over 50 ms | longest frame ms |")
        out.append("|---|---:|---:|---|---:|---:|---:|---:|---:|---:|")
        at = ", ".join(f"{x:g}" for x in r["load"])
        out.append(
            f"| {r['exercise']} | {r['students']:,} | {r['cores']} | {at} | **{r['s']:.2f}** | {r.get('worker_s', float('nan')):.2f} | {r['longtasks']} | {r['longest_ms']} | {r.get('long_frames', '?')} | {r.get('longest_frame_ms', '?')} |"
        )
        out.append("")
    if by.get("magfit") or by.get("flight_calib"):
        out += magfit_tables(by)
    print("\n".join(out))


def magfit_tables(by):
    """The compass in flight: calib, the lab's tab 6 and MAGFit on the same DataFlash logs."""
    out = []
    if by.get("flight_calib"):
        out.append("### `calib fit flight` on the DataFlash flights, whole process")
        out.append("")
        out.append("| log | minutes | MB | wall s | peak MB | samples used | proposed fit |")
        out.append("|---|---:|---:|---:|---:|---:|---|")
        for r in by["flight_calib"]:
            v = r["result"]["proposed"]
            fit = v["stage"].replace("_", " ") + (" + interference" if v.get("interference") else "")
            out.append(
                f"| `{r['log']}` | {r['minutes']:g} | {r['bytes'] / 1e6:.1f} | {r['calib']['wall_s']:.3f} | "
                f"{r['calib']['peak_kb'] / 1024:.0f} | {r['result']['samples_used']:,} | {fit} |"
            )
        out.append("")
    rows = [r for r in by.get("magfit", []) if r.get("measured") is not False]
    if not rows:
        return out
    r0 = rows[0]
    t = r0.get("magfit_tree") or {}
    out.append(f"### The lab's tab 6 and MAGFit, the same log in headless Chromium {r0['chromium']}")
    out.append("")
    if t:
        out.append(
            f"MAGFit: ArduPilot/WebTools {t['webtools'][:10]}, JsDataflashParser {t['parser'][:10]}, "
            + ", ".join(f"{k} {v}" for k, v in t["npm"].items()) + "."
        )
        out.append("")
    out.append(
        "| log | MAG samples | MB | MAGFit → fits s | MAGFit → parameters s | lab → parameters s | lab → figures s | "
        "MAGFit ÷ lab | lab: worker's calibrateFlight s | lab: long tasks per run | lab: longest ms | MAGFit: longest task s | load (1 min) |"
    )
    out.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---|")
    for r in rows:
        lab, mf = r.get("lab") or {}, r.get("magfit") or {}
        calls = lab.get("worker_calls") or []
        worker = next((c[2] - c[1] for c in calls if c[0] == "calibrateFlight"), None)
        f = lambda x: f"{x / 1e3:.2f}" if x is not None else "—"
        out.append(
            f"| `{r['log']}` | {r['mag_samples']:,} | {r['bytes'] / 1e6:.1f} | {f(mf.get('fits_ms'))} | **{f(mf.get('params_ms'))}** | "
            f"**{f(lab.get('params_ms'))}** | {f(lab.get('figures_ms'))} | **{r['ratio']:.1f}×** | {f(worker)} | "
            f"{', '.join(str(x) for x in lab.get('longtasks', []))} | {lab.get('longest_task_ms', 0):.0f} | "
            f"{f(mf.get('longest_task_ms'))} | {', '.join(f'{x:.1f}' for x in r['load'])} |"
        )
    out.append("")
    out.append("The same file chosen again on the same page (the lab's flight-log module already loaded):")
    out.append("")
    out.append("| log | MAGFit → parameters s | lab → parameters s | lab → figures s | MAGFit ÷ lab | lab: long tasks per run | lab: longest ms |")
    out.append("|---|---:|---:|---:|---:|---|---:|")
    for r in rows:
        a = r.get("again") or {}
        lab, mf = a.get("lab") or {}, a.get("magfit") or {}
        if not lab or not mf:
            continue
        out.append(
            f"| `{r['log']}` | {mf['params_ms'] / 1e3:.2f} | {lab['params_ms'] / 1e3:.2f} | {lab['figures_ms'] / 1e3:.2f} | "
            f"**{a['ratio']:.1f}×** | {', '.join(str(x) for x in lab['longtasks'])} | {lab['longest_task_ms']:.0f} |"
        )
    out.append("")
    out.append("| log | parameter | truth | lab | MAGFit |")
    out.append("|---|---|---:|---:|---:|")
    for r in rows:
        truth, lab, mf = r.get("truth") or {}, (r.get("lab") or {}).get("values", {}), (r.get("magfit") or {}).get("values", {})
        def num(d, k):
            try:
                return float(d[k])
            except (KeyError, TypeError, ValueError):
                return None

        def cell(x):
            return "—" if x is None else f"{x:.3f}"

        # Both tools split the soft iron's diagonal into COMPASS_SCALE × COMPASS_DIA_*; the
        # truth is the product (its COMPASS_SCALE is 1).
        for k in ("COMPASS_OFS_X", "COMPASS_OFS_Y", "COMPASS_OFS_Z", "COMPASS_DIA_X", "COMPASS_DIA_Y", "COMPASS_DIA_Z",
                  "COMPASS_ODI_X", "COMPASS_ODI_Y", "COMPASS_ODI_Z", "COMPASS_MOT_X", "COMPASS_MOT_Y", "COMPASS_MOT_Z"):
            vals = [num(lab, k), num(mf, k)]
            name = k
            if k.startswith("COMPASS_DIA"):
                vals = [v * num(d, "COMPASS_SCALE") if v is not None and num(d, "COMPASS_SCALE") else v for v, d in zip(vals, (lab, mf))]
                name = f"{k} × COMPASS_SCALE"
            out.append(f"| `{r['log']}` | {name} | {cell(truth.get(k))} | {cell(vals[0])} | {cell(vals[1])} |")
    out.append("")
    return out


if __name__ == "__main__":
    main()
