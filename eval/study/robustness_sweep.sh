#!/bin/bash
# One-factor-at-a-time robustness sweep: one `trisense montecarlo` study per
# factor (every other key at the scenario's value), then one table of
# factor, value, success rate, median e_tri_pct and median e_wheel_pct; a
# value "fails" where the success rate is below 90 % or the median e_tri_pct
# is not below the wheel's (the breaking point lies before the first one).
#
# usage: robustness_sweep.sh TRISENSE SCENARIO TRIALS SEED OUT FACTOR=V1,V2,... [...]
#   e.g. eval/study/robustness_sweep.sh build/trisense scenarios/straight_line.yaml 6 4100 \
#          studies/robustness landmarks.wear=0,0.2,0.4 camera.fps=3,5,10
# Prints the table (markdown) and writes it to OUT/robustness.md. Needs python3.
set -euo pipefail
if [ $# -lt 6 ]; then
  echo "usage: $0 TRISENSE SCENARIO TRIALS SEED OUT FACTOR=V1,V2,... [...]" >&2
  exit 2
fi
trisense=$1 scenario=$2 trials=$3 seed=$4 out=$5
shift 5
mkdir -p "$out"
studies=()
for sweep in "$@"; do
  factor=${sweep%%=*}
  dir="$out/$factor"
  # A study already summarised is kept (the sweep resumes); failed trials
  # are results (exit 1), anything else stops the sweep.
  if [ ! -f "$dir/summary.json" ]; then
    rc=0
    "$trisense" montecarlo "$scenario" --trials "$trials" --seed "$seed" --sweep "$sweep" \
      --out "$dir" >&2 || rc=$?
    if [ "$rc" -gt 1 ]; then
      echo "$0: the study of $factor failed (exit $rc)" >&2
      exit "$rc"
    fi
  fi
  studies+=("$factor=$dir")
done
python3 - "${studies[@]}" > "$out/robustness.md" <<'PY'
import json, sys
print("| factor | value | success | median e_tri_pct | median e_wheel_pct | |")
print("|---|---|---|---|---|---|")
for arg in sys.argv[1:]:
    factor, path = arg.split("=", 1)
    summary = json.load(open(path + "/summary.json"))
    for cell in summary["cells"]:
        value = cell["label"].split("=", 1)[-1]
        m = cell["metrics"]
        # A median over failed trials is "inf" (JSON has no infinity).
        number = lambda v: None if v is None else float(v)
        tri = number(m.get("e_tri_pct", {}).get("median"))
        wheel = number(m.get("e_wheel_pct", {}).get("median"))
        fails = cell["success_rate"] < 0.9 or tri is None or (wheel is not None and tri >= wheel)
        mark = "fails" if fails else ""
        fmt = lambda v: "-" if v is None or v == float("inf") else f"{v:.3f}"
        print(f"| {factor} | {value} | {cell['ok']}/{cell['trials']} | {fmt(tri)} | {fmt(wheel)} | {mark} |")
PY
cat "$out/robustness.md"
