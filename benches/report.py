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


def mb(kb):
    return f"{kb / 1024:.0f}"


def ratio(a, b):
    return f"{a / b:.1f}×" if b > 0 else "—"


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
    out.append("")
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
            f"| file drop: `input::load` + inspect + thinned series (wasm: `inspect`) | {ni['mb_per_s']:.0f} | "
            f"{wi['mb_per_s']:.0f} | **{ratio(ni['mb_per_s'], wi['mb_per_s'])}** |"
        )
        out.append("")
    for r in by.get("size", []):
        out.append("### Size")
        out.append("")
        out.append("| file | raw KB | gzip -9 KB |")
        out.append("|---|---:|---:|")
        for f in r["pkg"]:
            out.append(f"| `{f['file']}` | {f['raw'] / 1024:.1f} | {f['gzip'] / 1024:.1f} |")
        raw, gz = sum(f["raw"] for f in r["pkg"]), sum(f["gzip"] for f in r["pkg"])
        out.append(f"| **wasm + JS glue** | {raw / 1024:.1f} | **{gz / 1024:.1f}** |")
        raw, gz = sum(f["raw"] for f in r["page"]), sum(f["gzip"] for f in r["page"])
        names = ", ".join(f"`{f['file']}`" for f in r["page"])
        out.append(f"| whole page ({names}) | {raw / 1024:.1f} | {gz / 1024:.1f} |")
        out.append("")
    for r in by.get("page", []):
        if not r.get("measured"):
            out.append(f"### The page\n\nNot measured: {r['reason']}.")
            continue
        out.append(f"### The page (headless Chromium {r['chromium']})")
        out.append("")
        out.append(
            "| course file | KB | drop → numbers painted ms | read the File ms | inspect (worker) ms | "
            "fit (worker) ms | result → painted ms | figures painted ms | runs ms |"
        )
        out.append("|---|---:|---:|---:|---:|---:|---:|---:|---|")
        for c in r["course"]:
            if c.get("missing"):
                out.append(f"| `{c['file']}` | — | not found | | | | | | |")
                continue
            m = c["median"]
            out.append(
                f"| `{c['file']}` | {c['bytes'] / 1024:.0f} | **{m['total_ms']:.0f}** | {m.get('read_ms', 0):.0f} | "
                f"{m.get('inspect_ms', 0):.0f} | {m.get('fit_ms', 0):.0f} | {m.get('render_ms', 0):.0f} | "
                f"{m['figures_ms']:.0f} | {', '.join(f'{x:.0f}' for x in c['runs_ms'])} |"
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
    print("\n".join(out))


if __name__ == "__main__":
    main()
