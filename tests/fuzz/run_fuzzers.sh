#!/bin/bash
# Runs every libFuzzer target for SECONDS on a copy of its seed corpus, JOBS
# targets at a time (default 1), and prints its executions; fails on any
# crash, leak or sanitizer report (the input that did it is left in
# BUILD/fuzz/crashes/).
# usage: run_fuzzers.sh BUILD_DIR SECONDS [JOBS]
set -uo pipefail
build=$1
seconds=$2
jobs=${3:-1}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$build/fuzz/crashes"

# One target: its verdict line, and the tail of its log if it failed.
fuzz() {
  local target=$1
  local work="$build/fuzz/corpus_$target"
  local log="$build/fuzz/$target.log"
  rm -rf "$work"
  cp -r "$here/corpus/$target" "$work"
  if "$build/fuzz/fuzz_$target" "$work" -max_total_time="$seconds" -print_final_stats=1 \
      -artifact_prefix="$build/fuzz/crashes/${target}-" -rss_limit_mb=2048 >"$log" 2>&1; then
    local runs
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
    echo "fuzz_$target: $runs executions in ${seconds} s, no crash"
  else
    echo "fuzz_$target: FAILED (see $log and $build/fuzz/crashes/)"
    tail -30 "$log"
    return 1
  fi
}

status=0
pids=()
for target in dzt scenario csv tum; do
  fuzz "$target" >"$build/fuzz/$target.verdict" &
  pids+=("$!:$target")
  # At most JOBS at once: wait for the oldest before starting another.
  if [[ ${#pids[@]} -ge $jobs ]]; then
    wait "${pids[0]%%:*}" || status=1
    cat "$build/fuzz/${pids[0]#*:}.verdict"
    pids=("${pids[@]:1}")
  fi
done
for entry in "${pids[@]}"; do
  wait "${entry%%:*}" || status=1
  cat "$build/fuzz/${entry#*:}.verdict"
done
exit $status
