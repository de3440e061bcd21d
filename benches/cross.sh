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
set -u
cd "$(dirname "$0")/.." || exit 2

RUNS=${RUNS:-3}
TIMEOUT=${TIMEOUT:-60}
HOSTS=${HOSTS:-"lua5.4 luajit"}
FILTER=${1:-.}

# The cases: WORKLOAD MODE SIZE. Names are stable: a case's meaning never changes; a new
# size is a new case.
CASES=(
  "paper_elevator first 1000"
  "elevator first 50"
  "elevator first 100"
  "elevator first 400"
  "queens first 8"
  "queens first 20"
  "queens all 8"
  "queens all 10"
  "maze first 6"
  "maze first 8"
)

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
status=0

host_dir() {  # the folder name scripts/build-module.sh HOST uses for an interpreter
  case "$1" in
    lua5.1) echo lua51 ;; lua5.4) echo lua54 ;; luajit) echo luajit ;; *) echo "$1" ;;
  esac
}

median() { sort -g | awk '{ v[NR] = $1 } END { if (NR) print v[int((NR + 1) / 2)] }'; }

# cell CMD...: runs CMD up to RUNS times; sets CELL (median inner time, or timeout/FAIL/
# error), CPU (median inner CPU time when the runner prints cpu=, else CELL) and PROC
# (median whole-process wall time of a process that does one run, from /usr/bin/time: when
# the runner repeated a short run, one more process is started with GOLOG_BENCH_ONCE=1 to
# measure it).
cell() {
  local inner=() cpu=() proc=() i out rc
  CELL="" CPU="" PROC=""
  for ((i = 0; i < RUNS; i++)); do
    out=$(/usr/bin/time -f %e -o "$tmp/time" timeout "$TIMEOUT" "$@" 2>"$tmp/err")
    rc=$?
    if [ $rc -eq 124 ]; then CELL="timeout"; CPU="timeout"; PROC="timeout"; return; fi
    if [ $rc -eq 0 ] && [[ "$out" != *" reps=1 "* ]]; then
      GOLOG_BENCH_ONCE=1 /usr/bin/time -f %e -o "$tmp/time" timeout "$TIMEOUT" "$@" >/dev/null 2>&1
    fi
    case "$out" in
      *result=ok*) ;;
      *result=FAIL*) CELL="FAIL"; CPU="FAIL"; PROC="FAIL"; status=1; echo "$* -> $out" >>"$tmp/failures"; return ;;
      *) CELL="error"; CPU="error"; PROC="error"; status=1
         { echo "$* -> rc=$rc $out"; head -5 "$tmp/err"; } >>"$tmp/failures"; return ;;
    esac
    inner+=("$(sed -n 's/.* time=\([0-9.]*\).*/\1/p' <<<"$out")")
    cpu+=("$(sed -n 's/.* cpu=\([0-9.]*\).*/\1/p' <<<"$out")")
    proc+=("$(tail -1 "$tmp/time")")
  done
  CELL=$(printf '%s\n' "${inner[@]}" | median)
  CPU=$(printf '%s\n' "${cpu[@]}" | grep . | median)
  [ -n "$CPU" ] || CPU=$CELL
  PROC=$(printf '%s\n' "${proc[@]}" | median)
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
header+=("ref/swipl" "native/ref" "native/swipl")

load_before=$(cut -d' ' -f1-3 /proc/loadavg)
rows=()
for c in "${CASES[@]}"; do
  read -r workload mode size <<<"$c"
  name="$workload/$mode/$size"
  [[ "$name" =~ $FILTER ]] || continue
  row=("$name")

  cell swipl -q -g main -t halt benches/prolog/run.pl -- "$workload" "$size" "$mode"
  swipl_time=$CPU   # ratios compare CPU time with CPU time (os.clock in the Lua runner)
  row+=("$CELL" "$CPU" "$PROC")

  declare -A ref=() nat=()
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
    fi
    row+=("${nat[$h]}")
  done
  row+=("$(ratio "${ref[$first_host]}" "$swipl_time")"
        "$(ratio "${nat[$first_host]}" "${ref[$first_host]}")"
        "$(ratio "${nat[$first_host]}" "$swipl_time")")
  unset ref nat
  rows+=("$(IFS='|'; echo "${row[*]}")")
  echo "done: $name" >&2
done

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
echo "the ${first_host} columns; a ratio A/B is A's time over B's, below 1x A is faster. RUNS=$RUNS TIMEOUT=${TIMEOUT}s, $(nproc) cores,"
echo "load average $load_before before, $(cut -d' ' -f1-3 /proc/loadavg) after; $(swipl --version 2>/dev/null | head -1)."
if [ -f "$tmp/failures" ]; then echo; echo "failures:"; cat "$tmp/failures"; fi
exit $status
