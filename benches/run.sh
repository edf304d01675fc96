#!/usr/bin/env bash
# The benchmark harness behind `make bench` (which builds web/pkg and calib first).
#
#   bash benches/run.sh            the whole table (several minutes, SciPy dominates)
#   BENCH_SMOKE=1 bash benches/run.sh   a seconds-long run on 1000 samples, to check the harness
#
# Environment: BENCH_SIZES ("1000 10000 100000 1000000"), BENCH_REPEATS (3), BENCH_OUT
# (target/bench), BENCH_READ_MB (100), BENCH_PAGE_REPEATS (7 drops of each course file;
# the large log for the page is the largest size, dropped BENCH_REPEATS times), CHROMIUM,
# BENCH_PARTS (all of "fit memory read ulog size first-visit page teach magfit"; e.g. BENCH_PARTS=page
# reruns only the page when the machine is quiet). Every measurement is repeated and its median kept;
# the machine and its load are recorded with the results, since other work on the machine
# moves absolute times; the ratios come from the same run. BENCH_NO_BUILD=1 skips the cargo
# build (CALIB=path and BENCH=path then name the binaries to time). BENCH_MAGFIT_REPEATS (5):
# the runs of each page on each flight log in the magfit part (benches/magfit.mjs, which
# also says where MAGFit's sources come from).
#
# Results: $BENCH_OUT/results.jsonl (one JSON object per measurement) and
# $BENCH_OUT/results.md (the table, as in BENCHMARKS.md).
set -euo pipefail
cd "$(dirname "$0")/.."

OUT=${BENCH_OUT:-target/bench}
SIZES=${BENCH_SIZES:-"1000 10000 100000 1000000"}
REPEATS=${BENCH_REPEATS:-3}
READ_MB=${BENCH_READ_MB:-100}
if [ -n "${BENCH_SMOKE:-}" ]; then SIZES=1000; REPEATS=1; READ_MB=1; fi
PARTS=${BENCH_PARTS:-"fit memory read ulog size first-visit page teach magfit"}
part() { [[ " $PARTS " == *" $1 "* ]]; }
MODELS="sym diag"
CAL_OFF=0.064,0.014,-0.053 # the course's CAL_MAG0_*OFF, applied by the simulated autopilot
PKG=web/pkg
CALIB=${CALIB:-target/release/calib}
BENCH=${BENCH:-target/release/examples/bench}
RESULTS=$OUT/results.jsonl

command -v /usr/bin/time >/dev/null || {
  echo "benches/run.sh needs GNU time (/usr/bin/time) for peak memory: apt-get install time" >&2
  exit 1
}
python3 -c 'import scipy, numpy' 2>/dev/null || {
  echo "benches/run.sh needs SciPy and NumPy for python3 (the reference fit): pip install scipy numpy" >&2
  exit 1
}
[ -f $PKG/imucal_wasm_bg.wasm ] || { echo "no $PKG: run 'make wasm' (make bench does)" >&2; exit 1; }
mkdir -p "$OUT"
: >"$RESULTS"

# The same profile as the shipped wasm and `make cli`, so native and wasm compare like for like.
[ -n "${BENCH_NO_BUILD:-}" ] || cargo build -q -p imucal-cli --release --bin calib --example bench

record() { echo "$1" >>"$RESULTS"; }
# The load average (1, 5, 15 min) when a part of the run starts: other work on the 2 cores
# moves absolute times, and this says which parts ran on a busy machine.
load_mark() { record "{\"kind\":\"load\",\"at\":\"$1\",\"load\":[$(cut -d' ' -f1-3 /proc/loadavg | tr ' ' ,)]}"; }

# Runs a command REPEATS times; prints {"wall_s": median, "peak_kb": max} and leaves the
# command's last stdout in $OUT/last.out.
timed() { python3 benches/timed.py "$REPEATS" "$OUT/last.out" "$@"; }

machine() {
  python3 - "$@" <<'EOF'
import json, os, platform, subprocess, sys
def sh(*c):
    try:
        return subprocess.run(c, capture_output=True, text=True).stdout.strip()
    except OSError:
        return None
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), None)
mem = next((int(l.split()[1]) // 1024 for l in open("/proc/meminfo") if l.startswith("MemTotal")), None)
import scipy, numpy
print(json.dumps({"kind": "machine", "when": sys.argv[1], "cpu": cpu, "cores": os.cpu_count(),
    "mem_mb": mem, "kernel": platform.release(), "load": os.getloadavg(),
    "rustc": sh("rustc", "--version"), "node": sh("node", "--version"),
    "python": platform.python_version(), "scipy": scipy.__version__, "numpy": numpy.__version__}))
EOF
}

record "$(machine start)"

part fit && for n in $SIZES; do
  log=$OUT/mag-$n.bin
  [ -f "$log" ] || $BENCH gen-mag "$n" 1 "$log" >/dev/null
  for model in $MODELS; do
    echo "fit $model, $n samples" >&2
    load_mark "fit $model $n"
    calib=$(timed $CALIB fit mag "$log" --cal-off $CAL_OFF --model "$model" --json)
    calib_cost=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["report"]["cost_after"])' "$OUT/last.out")
    core=$($BENCH fit "$log" "$model" "$REPEATS")
    core_cf=$($BENCH fit "$log" "$model" "$REPEATS" closed-form)
    # One core, as the wasm module runs (the core sums its chunks on every core it is given).
    core_one=$(taskset -c 0 $BENCH fit "$log" "$model" "$REPEATS")
    node=$(node benches/wasm_fit.mjs fit "$log" "$model" "$REPEATS")
    scipy_proc=$(timed python3 benches/scipy_fit.py "$log" "$model" 1)
    # SciPy's read and fit alone: the median of REPEATS in one process, like calib's median
    # of REPEATS processes (one fit's time moves by a third from run to run here).
    scipy=$(python3 benches/scipy_fit.py "$log" "$model" "$REPEATS")
    record "{\"kind\":\"fit\",\"n\":$n,\"model\":\"$model\",\"calib\":$calib,\"calib_cost\":$calib_cost,\"core\":$core,\"core_closed_form\":$core_cf,\"core_one_core\":$core_one,\"wasm\":$node,\"scipy_process\":$scipy_proc,\"scipy\":$scipy}"
  done
done

n_mem=${SIZES##* }
part memory && for model in $MODELS; do
  record "{\"kind\":\"memory\",\"fit\":$($BENCH fit-memory "$n_mem" "$model")}"
done

if part read; then
  echo "reading a ${READ_MB} MB log" >&2
  load_mark "reading"
  big=$OUT/mag-${READ_MB}MB.bin
  [ -f "$big" ] || $BENCH gen-mag $((READ_MB * 1000000 / 12)) 2 "$big" >/dev/null
  record "{\"kind\":\"read\",\"native_read\":$($BENCH read "$big" "$REPEATS"),\"native_inspect\":$($BENCH inspect "$big" "$REPEATS"),\"wasm_inspect\":$(node benches/wasm_fit.mjs inspect "$big" "$REPEATS")}"
fi

# Sizes: the module and its glue, raw and `gzip -9` (as a static server would precompress).
# A PX4 ULog of the largest size (1e6 sensor_accel samples at 200 Hz, written by the fixtures'
# generator; 20,000 in a smoke run, enough poses for a fit): calib reads and fits it, the
# whole process (goal ≤ 0.5 s), and the page below drops it in tab 1.
ULOG_N=${SIZES##* }
if [ -n "${BENCH_SMOKE:-}" ]; then ULOG_N=20000; fi
ULOG_FILE=$OUT/flight-$ULOG_N.ulg
if part ulog || part page; then
  [ -f "$ULOG_FILE" ] || python3 crates/imucal/tests/fixtures/gen_ulog.py --flight "$ULOG_FILE" "$ULOG_N"
fi
if part ulog; then
  echo "calib on a $ULOG_N-sample ULog" >&2
  load_mark "ulog"
  acc=$(timed $CALIB fit acc "$ULOG_FILE" --json)
  mag=$(timed $CALIB fit mag "$ULOG_FILE" --model sym --json)
  record "{\"kind\":\"ulog\",\"samples\":$ULOG_N,\"bytes\":$(stat -c %s "$ULOG_FILE"),\"calib_fit_acc\":$acc,\"calib_fit_mag_sym\":$mag}"
fi

part size && python3 - "$PKG" >>"$RESULTS" <<'EOF'
import glob, json, subprocess, sys
pkg = sys.argv[1]
def entry(path):
    raw = open(path, "rb").read()
    gz = subprocess.run(["gzip", "-9", "-c"], input=raw, capture_output=True, check=True).stdout
    return {"file": path, "raw": len(raw), "gzip": len(gz)}
files = [entry(p) for p in sorted(glob.glob(f"{pkg}/imucal_*.wasm") + glob.glob(f"{pkg}/imucal_*.js"))]
print(json.dumps({"kind": "size", "pkg": files}))
EOF

# The page in headless Chromium: a course file dropped → its numbers on screen, and the
# main thread's long tasks while a 1e6-sample log is read, fitted and drawn.
PAGE_REPEATS=${BENCH_PAGE_REPEATS:-7}
PAGE_BIG_REPEATS=$REPEATS
PAGE_BIG_N=${SIZES##* }
if [ -n "${BENCH_SMOKE:-}" ]; then PAGE_REPEATS=1; PAGE_BIG_N=100000; fi
if [ -x "${CHROMIUM:-/usr/bin/chromium}" ] && [ -d node_modules/playwright-core ]; then
  # What a first visit loads (a fresh profile; every file the server sends, gzip -9) and what
  # it moves over the network, request by request, from python3 -m http.server and a no-store server.
  if part first-visit; then
    echo "the first visit in headless Chromium" >&2
    load_mark "first visit"
    first=$(node benches/first_visit.mjs) ||
      first='{"kind":"first_visit","measured":false,"reason":"benches/first_visit.mjs failed (its messages are above)"}'
    record "$first"
  fi
  if part page; then
    echo "the page in headless Chromium" >&2
    load_mark "page"
    page=$(BIG_N=$PAGE_BIG_N ULOG="$ULOG_FILE" ULOG_N=$ULOG_N node benches/page.mjs "$PAGE_REPEATS" "$PAGE_BIG_REPEATS") ||
      page='{"kind":"page","measured":false,"reason":"benches/page.mjs failed (its messages are above)"}'
    record "$page"
  fi
  # The teacher's view grading a class of 1,000 (benches/teach.mjs; 100 in the smoke run).
  if part teach; then
    echo "the teacher's view in headless Chromium" >&2
    load_mark "teach"
    if [ -n "${BENCH_SMOKE:-}" ]; then class=(1 100); else class=(5 1000); fi
    teach=$(CALIB=$CALIB node benches/teach.mjs "${class[@]}") ||
      teach='{"kind":"teach","measured":false,"reason":"benches/teach.mjs failed (its messages are above)"}'
    record "$teach"
  fi
else
  no='"measured":false,"reason":"no Chromium (/usr/bin/chromium or $CHROMIUM) or no node_modules/playwright-core"'
  part first-visit && record "{\"kind\":\"first_visit\",$no}"
  part page && record "{\"kind\":\"page\",$no}"
  part teach && record "{\"kind\":\"teach\",$no}"
  part magfit && record "{\"kind\":\"magfit\",$no}"
fi

# The compass in flight against ArduPilot's MAGFit: DataFlash flights of 10 minutes (MAG
# 50 Hz, MAGFit's 30,000-sample example) and 30 minutes (MAG 100 Hz, 180,000 samples) from
# benches/gen_flight_dataflash.py; `calib fit flight` on each, whole process (goal ≤ 1 s on the
# long one), then both pages in headless Chromium (benches/magfit.mjs).
if part magfit; then
  MAGFIT_REPEATS=${BENCH_MAGFIT_REPEATS:-5}
  FLIGHTS="$OUT/flight-df-10min.bin:10:50:25 $OUT/flight-df-30min.bin:30:100:50"
  if [ -n "${BENCH_SMOKE:-}" ]; then MAGFIT_REPEATS=1; FLIGHTS="$OUT/flight-df-1min.bin:1:50:25"; fi
  logs=()
  for spec in $FLIGHTS; do
    IFS=: read -r log minutes mag_hz att_hz <<<"$spec"
    [ -f "$log" ] || python3 benches/gen_flight_dataflash.py "$log" "$minutes" "$mag_hz" "$att_hz"
    echo "calib fit flight on $log" >&2
    load_mark "calib fit flight $minutes min"
    t=$(timed $CALIB fit flight "$log" --json)
    verdict=$(python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print(json.dumps({"samples_used": d["samples_used"], "proposed": d["fits"][d["proposed"]]["variant"], "ardupilot_params": dict(d["ardupilot_params"])}))' "$OUT/last.out")
    record "{\"kind\":\"flight_calib\",\"log\":\"$(basename "$log")\",\"minutes\":$minutes,\"bytes\":$(stat -c %s "$log"),\"calib\":$t,\"result\":$verdict}"
    logs+=("$log")
  done
  if [ -x "${CHROMIUM:-/usr/bin/chromium}" ] && [ -d node_modules/playwright-core ]; then
    echo "the lab's tab 6 and MAGFit in headless Chromium" >&2
    load_mark "magfit"
    node benches/magfit.mjs "${logs[@]}" "$MAGFIT_REPEATS" >"$OUT/magfit.jsonl" ||
      echo '{"kind":"magfit","measured":false,"reason":"benches/magfit.mjs failed (its messages are above)"}' >>"$OUT/magfit.jsonl"
    cat "$OUT/magfit.jsonl" >>"$RESULTS"
  fi
fi

record "$(machine end)"
python3 benches/report.py "$RESULTS" >"$OUT/results.md"
cat "$OUT/results.md"
