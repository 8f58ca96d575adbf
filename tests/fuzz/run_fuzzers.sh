#!/bin/bash
# Runs every libFuzzer target for SECONDS on a copy of its seed corpus and
# prints its executions; fails on the first crash, leak or sanitizer report
# (the input that did it is left in BUILD/fuzz/crashes/).
# usage: run_fuzzers.sh BUILD_DIR SECONDS
set -uo pipefail
build=$1
seconds=$2
here=$(cd "$(dirname "$0")" && pwd)
status=0
mkdir -p "$build/fuzz/crashes"
for target in dzt scenario csv tum; do
  work="$build/fuzz/corpus_$target"
  rm -rf "$work"
  cp -r "$here/corpus/$target" "$work"
  log="$build/fuzz/$target.log"
  if "$build/fuzz/fuzz_$target" "$work" -max_total_time="$seconds" -print_final_stats=1 \
      -artifact_prefix="$build/fuzz/crashes/${target}-" -rss_limit_mb=2048 >"$log" 2>&1; then
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
    echo "fuzz_$target: $runs executions in ${seconds} s, no crash"
  else
    echo "fuzz_$target: FAILED (see $log and $build/fuzz/crashes/)"
    tail -30 "$log"
    status=1
  fi
done
exit $status
