#!/bin/bash
# A trisense Monte Carlo study sharded with GNU parallel over the local
# cores and other hosts that see the same folder: one shard per job slot
# (-j1 per host: each shard uses its host's cores), then merged into
# STUDY/all.
#
#   HOSTS=:,host1,host2 SHARDS=8 montecarlo_parallel.sh STUDY TRIALS [montecarlo options ...]
#
# HOSTS (parallel's --sshlogin; ":" is this machine, the default), SHARDS
# (default 8) and TRISENSE (the executable; default: trisense on the PATH)
# are optional. A shard that is run again resumes where it stopped.
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: montecarlo_parallel.sh STUDY TRIALS [montecarlo options ...]" >&2
  exit 2
fi
study=$1
trials=$2
shift 2
shards=${SHARDS:-8}
trisense=${TRISENSE:-trisense}
parallel -q --halt now,fail=1 -j1 --sshlogin "${HOSTS:-:}" \
  "$trisense" montecarlo "$@" --trials "$trials" --shard "{}/$shards" --out "$study/shard_{}" \
  ::: $(seq 0 $((shards - 1)))
"$trisense" merge "$study"/shard_* --out "$study/all"
