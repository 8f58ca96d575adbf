#!/bin/bash
# The CI accuracy gate: a few trials of straight_line and paper_bridge at
# their shipped settings, gated by the `gates:` blocks of those scenarios.
# usage: accuracy_gate.sh TRISENSE SOURCE_DIR OUT_DIR
# Leaves OUT_DIR/<scenario>/ (study, summary.md, gate.md, gate-junit.xml);
# fails when a trial or a bound fails.
set -uo pipefail
trisense=$1
source_dir=$2
out=$3
status=0
gate() {
  local name=$1 trials=$2
  local dir="$out/$name"
  rm -rf "$dir"
  "$trisense" montecarlo "$source_dir/scenarios/$name.yaml" --trials "$trials" --seed 2027 \
    --threads 2 --out "$dir" >/dev/null || status=1
  "$trisense" gate "$dir" || status=1
}
gate straight_line 6
gate paper_bridge 3
exit $status
