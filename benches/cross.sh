#!/usr/bin/env bash
# cross.sh: runs every bench case on SWI-Prolog, on the Lua reference and on the native
# backend, side by side in one run, and prints one table. See benches/README.md.
#
#   bash benches/cross.sh [REGEX]        # only the cases whose name matches REGEX
#
# Environment: RUNS (3) runs per cell, the median is printed; TIMEOUT (60) seconds per run,
# a run past it is reported as "timeout" (and the cell's other runs are skipped);
# HOSTS ("lua5.4 luajit") the Lua interpreters. Every run's result is checked: a wrong
# result prints FAIL in its cell and makes the script exit 1.
#
# The last two columns are for the native backend on the first of HOSTS: its peak resident
# memory (MiB, the whole process doing one run, median of RUNS processes, /usr/bin/time %M)
# and the Poss and effect-axiom calls of one search (one more process,
# benches/lua/runner.lua --count, untimed). The functions cell, median, host_dir are in
# benches/lib.sh. After the table: the table read against the measurement issue's goals
# (benches/goals.sh).
set -u
cd "$(dirname "$0")/.." || exit 2
# shellcheck source=benches/lib.sh
. benches/lib.sh

RUNS=${RUNS:-3}
TIMEOUT=${TIMEOUT:-60}
HOSTS=${HOSTS:-"lua5.4 luajit"}
FILTER=${1:-.}

# The cases: WORKLOAD MODE SIZE. Names are stable: a case's meaning never changes; a new
# size is a new case.
CASES=(
  "paper_elevator first 1000"
  "elevator first 10"
  "elevator first 50"
  "elevator first 100"
  "elevator first 400"
  "elevator first 1000"
  "elevator first 10000"
  "queens first 8"
  "queens first 20"
  "queens all 8"
  "queens all 10"
  "queens_scan first 8"
  "queens_scan first 20"
  "queens_scan all 10"
  "maze first 6"
  "maze first 8"
)

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
status=0

# count_cell HOST WORKLOAD SIZE MODE: one untimed native run with --count; sets COUNTS to
# "POSS / EFFECTS" (the calls of one search), or timeout/FAIL/error.
count_cell() {
  local host=$1 out rc
  shift
  out=$(timeout "$TIMEOUT" "$host" benches/lua/runner.lua --impl native --count "$@" 2>"$tmp/err")
  rc=$?
  case "$rc:$out" in
    124:*) COUNTS="timeout" ;;
    *result=ok*poss=*)
      COUNTS="$(sed -n 's/.* poss=\([0-9.]*\).*/\1/p' <<<"$out") / $(sed -n 's/.* effects=\([0-9.]*\).*/\1/p' <<<"$out")" ;;
    *result=FAIL*) COUNTS="FAIL"; status=1; echo "$host --count $* -> $out" >>"$tmp/failures" ;;
    *) COUNTS="error"; status=1; { echo "$host --count $* -> rc=$rc $out"; head -5 "$tmp/err"; } >>"$tmp/failures" ;;
  esac
}

ratio() {  # ratio A B: A's time over B's (below 1x: A is faster), or "-" when either is not a time
  awk -v a="$1" -v b="$2" 'BEGIN {
    if (a !~ /^[0-9.]+$/ || b !~ /^[0-9.]+$/ || b + 0 == 0) { print "-"; exit }
    r = a / b; if (r >= 10) printf "%.0fx\n", r; else printf "%.2gx\n", r }'
}

header=("case" "swipl" "swipl cpu" "swipl proc")
for h in $HOSTS; do header+=("ref $h"); done
for h in $HOSTS; do header+=("native $h"); done          # <- the native backend's columns
first_host=${HOSTS%% *}
header+=("ref/swipl" "native/ref" "native/swipl" "native peak MiB" "Poss / effect calls")

load_before=$(cut -d' ' -f1-3 /proc/loadavg)
rows=()
for c in "${CASES[@]}"; do
  read -r workload mode size <<<"$c"
  name="$workload/$mode/$size"
  [[ "$name" =~ $FILTER ]] || continue
  row=("$name")

  cell "${SWIPL[@]}" -q -g main -t halt benches/prolog/run.pl -- "$workload" "$size" "$mode"
  swipl_time=$CPU   # ratios compare CPU time with CPU time (os.clock in the Lua runner)
  row+=("$CELL" "$CPU" "$PROC")

  declare -A ref=() nat=()
  nat_mem="-" nat_counts="-"
  for h in $HOSTS; do
    if ! command -v "$h" >/dev/null; then ref[$h]="n/a (no $h)"
    elif [ ! -f lua/golog.lua ]; then ref[$h]="n/a (no lua/golog.lua)"
    else cell "$h" benches/lua/runner.lua --impl reference "$workload" "$size" "$mode"; ref[$h]=$CELL
    fi
    row+=("${ref[$h]}")
  done
  # The native backend: target/modules/<host>/golog.so, built by scripts/build-module.sh HOST.
  for h in $HOSTS; do
    if ! command -v "$h" >/dev/null; then nat[$h]="n/a (no $h)"
    elif [ ! -f "target/modules/$(host_dir "$h")/golog.so" ]; then nat[$h]="n/a (not built)"
    else cell "$h" benches/lua/runner.lua --impl native "$workload" "$size" "$mode"; nat[$h]=$CELL
      if [ "$h" = "$first_host" ]; then
        nat_mem=$(mib "$MEM")
        if is_time "$CELL"; then count_cell "$h" "$workload" "$size" "$mode"; nat_counts=$COUNTS; fi
      fi
    fi
    row+=("${nat[$h]}")
  done
  row+=("$(ratio "${ref[$first_host]}" "$swipl_time")"
        "$(ratio "${nat[$first_host]}" "${ref[$first_host]}")"
        "$(ratio "${nat[$first_host]}" "$swipl_time")" "$nat_mem" "$nat_counts")
  unset ref nat
  rows+=("$(IFS='|'; echo "${row[*]}")")
  echo "done: $name" >&2
done

# The table (the header and rows, aligned by awk) and the lines under it, printed and kept
# for goals.sh below.
{
{
  (IFS='|'; echo "${header[*]}")
  printf '%s\n' "${rows[@]}"
} | awk -F'|' '
  { for (i = 1; i <= NF; i++) { cell[NR, i] = $i; if (length($i) > w[i]) w[i] = length($i) }
    if (NF > nf) nf = NF }
  END {
    for (r = 1; r <= NR; r++) {
      line = "|"
      for (i = 1; i <= nf; i++) line = line sprintf(" %-*s |", w[i], cell[r, i])
      print line
      if (r == 1) { line = "|"; for (i = 1; i <= nf; i++) { s = ""; for (k = 0; k < w[i] + 2; k++) s = s "-"; line = line s "|" }; print line }
    }
  }'
echo
echo "times in seconds: swipl = median wall time of the searches inside Prolog, swipl cpu = their"
echo "CPU time; swipl proc = a whole process doing one run (startup, loading, check); ref/native ="
echo "median os.clock() (CPU) time of the searches in benches/lua/runner.lua; ratios use swipl cpu and"
echo "the ${first_host} columns; a ratio A/B is A's time over B's, below 1x A is faster. native peak MiB ="
echo "peak resident memory of a whole ${first_host} process (interpreter, domain, golog) doing one native"
echo "run, median of RUNS; Poss / effect calls = the native backend's calls in one search (paper_elevator:"
echo "in one of its Do calls), from runner.lua --count (untimed). RUNS=$RUNS TIMEOUT=${TIMEOUT}s, $(nproc) cores,"
echo "load average $load_before before, $(cut -d' ' -f1-3 /proc/loadavg) after; $(swipl --version 2>/dev/null | head -1)."
} | tee "$tmp/table"
# The table against the measurement issue's goals (benches/goals.sh), with the modules' sizes.
modules=()
for h in $HOSTS; do modules+=("target/modules/$(host_dir "$h")/golog.so"); done
echo
bash benches/goals.sh "${modules[@]}" <"$tmp/table"
if [ -f "$tmp/failures" ]; then echo; echo "failures:"; cat "$tmp/failures"; fi
exit $status
