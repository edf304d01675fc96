#!/usr/bin/env bash
# Runs the fuzz targets one after another, one process each (the machine is shared), and
# prints one summary line per target for FUZZING.md.
#
#   fuzz/run.sh [TARGET...]          all targets when none is named
#   RUNS=10000000 MAX_TIME=300 SEEDS=/path/to/seeds fuzz/run.sh mwlog
#
# SEEDS, if set, holds one read-only seed folder per target (e.g. small cuts of real logs);
# new inputs go to fuzz/corpus/TARGET, crashes to fuzz/artifacts/TARGET.
set -uo pipefail
cd "$(dirname "$0")/.."
RUNS=${RUNS:-10000000}
MAX_TIME=${MAX_TIME:-300}
ALL=(mwlog matfile csv params mavlink tlog input fit exercise ulog dataflash imu flight)
TARGETS=("$@")
[ ${#TARGETS[@]} -eq 0 ] && TARGETS=("${ALL[@]}")
mkdir -p fuzz/logs
for t in "${TARGETS[@]}"; do
  mkdir -p "fuzz/corpus/$t"
  seeds=()
  [ -n "${SEEDS:-}" ] && [ -d "$SEEDS/$t" ] && seeds=("$SEEDS/$t")
  log="fuzz/logs/$t.log"
  start=$(date +%s)
  # No sanitizer: the core forbids unsafe code, so ASan would find nothing the Rust checks
  # do not; debug assertions keep integer-overflow checks on. -malloc_limit_mb catches a
  # header that makes the reader allocate what it claims.
  cargo +nightly fuzz run -s none --debug-assertions "$t" "fuzz/corpus/$t" "${seeds[@]}" -- \
    -runs="$RUNS" -max_total_time="$MAX_TIME" -max_len=8192 -timeout=10 \
    -rss_limit_mb=2048 -malloc_limit_mb=512 -print_final_stats=1 >"$log" 2>&1
  rc=$?
  secs=$(( $(date +%s) - start ))
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  corpus=$(find "fuzz/corpus/$t" -type f | wc -l)
  crashes=$(find "fuzz/artifacts/$t" -type f 2>/dev/null | wc -l)
  echo "$t execs=${execs:-?} seconds=$secs corpus=$corpus crashes=$crashes exit=$rc"
done
