#!/usr/bin/env bash
# paired.sh: one bench case on SWI-Prolog and on the native backend, the two runs alternated,
# so that each ratio comes from two runs made one right after the other. On a shared machine
# whose speed drifts over minutes, cross.sh's columns (all SWI-Prolog runs, then all the
# reference's, then all the native backend's) can fall in different phases; a pair cannot
# drift apart by much. See benches/README.md ("Rules").
#
#   bash benches/paired.sh WORKLOAD SIZE MODE [PAIRS] [HOST]   # PAIRS default 5, HOST luajit
#   bash benches/paired.sh queens_scan 20 first 7 lua5.4
#
# Each pair is one process of benches/prolog/run.pl (its cpu= figure: the median CPU time of
# the searches inside Prolog) and then NATIVE_RUNS (default 3) processes of
# benches/lua/runner.lua on HOST with that module, whose median time= (each the median
# os.clock() time of its searches) is the pair's native time: a native search of a second or
# less is hit by a burst of the machine's noise far more than SWI-Prolog's of some seconds.
# Every run checks its result, and a wrong one stops the script (exit 1). Prints one line per pair, then the
# median of the pairs' ratios (SWI-Prolog's time over the native one's) and the range.
# Uses target/modules/<host>/golog.so (scripts/build-module.sh), or the golog.so in the
# folder MODULE_DIR when that is set (another build, to compare).
set -euo pipefail
cd "$(dirname "$0")/.."
source benches/lib.sh

workload=${1:?usage: paired.sh WORKLOAD SIZE MODE [PAIRS] [HOST]}
size=${2:?usage: paired.sh WORKLOAD SIZE MODE [PAIRS] [HOST]}
mode=${3:?usage: paired.sh WORKLOAD SIZE MODE [PAIRS] [HOST]}
pairs=${4:-5}
host=${5:-luajit}
module=${MODULE_DIR:-target/modules/$(host_dir "$host")}/golog.so
command -v swipl >/dev/null || { echo "paired.sh: swipl is not installed (scripts/install-deps.sh)" >&2; exit 2; }
command -v "$host" >/dev/null || { echo "paired.sh: $host is not installed" >&2; exit 2; }
[ -f "$module" ] || { echo "paired.sh: no $module (bash scripts/build-module.sh $(host_dir "$host"))" >&2; exit 2; }

# field NAME LINE: the value of NAME=... in a runner's line.
field() { sed -n "s/.* $1=\([0-9.]*\).*/\1/p" <<<"$2"; }

ratios=()
echo "case=$workload/$mode/$size host=$host pairs=$pairs load average $(cut -d' ' -f1-3 /proc/loadavg)"
for ((i = 1; i <= pairs; i++)); do
  swi=$("${SWIPL[@]}" -q -g main -t halt benches/prolog/run.pl -- "$workload" "$size" "$mode")
  [[ "$swi" == *result=ok* ]] || { echo "paired.sh: SWI-Prolog: $swi" >&2; exit 1; }
  times=()
  for ((j = 0; j < ${NATIVE_RUNS:-3}; j++)); do
    nat=$(LUA_CPATH="$(dirname "$module")/?.so;;" "$host" benches/lua/runner.lua --impl preloaded "$workload" "$size" "$mode")
    [[ "$nat" == *result=ok* ]] || { echo "paired.sh: native: $nat" >&2; exit 1; }
    times+=("$(field time "$nat")")
  done
  s=$(field cpu "$swi") n=$(printf '%s\n' "${times[@]}" | median)
  r=$(awk -v s="$s" -v n="$n" 'BEGIN { printf "%.1f", s / n }')
  ratios+=("$r")
  echo "pair $i: swipl cpu $s s, native $n s (median of ${times[*]}), ${r}x"
done
sorted=$(printf '%s\n' "${ratios[@]}" | sort -g)
echo "median ${sorted:+$(median <<<"$sorted")}x, range $(head -1 <<<"$sorted")x-$(tail -1 <<<"$sorted")x (SWI-Prolog's time over the native backend's)"
