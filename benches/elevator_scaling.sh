#!/usr/bin/env bash
# elevator_scaling.sh: elevator(F), mode first, for growing F on SWI-Prolog, on the Lua
# reference and on the native backend; writes the times as a TSV and draws them log-log
# (benches/plot/loglog.py). See benches/README.md.
#
#   bash benches/elevator_scaling.sh
#   SIZES="10 30 100 300" TIMEOUT=10 bash benches/elevator_scaling.sh   # a quick one
#
# Environment: SIZES ("10 30 100 300 1000 3000 10000") the values of F, in increasing
# order; RUNS (3), TIMEOUT (60), the conventions of cross.sh (a cell is the median of RUNS
# processes, a run past TIMEOUT is "timeout" and ends that implementation: larger F are
# skipped for it); REF_HOST ("lua5.4") the interpreter for the reference; NATIVE_HOSTS
# ("lua5.4 luajit") the interpreters for the native backend; TSV
# (docs/elevator-scaling.tsv) and SVG (docs/elevator-scaling.svg) the outputs; NOTE the
# note printed under the plot (default: the date, the machine, RUNS and TIMEOUT; it goes
# into the TSV's header, where loglog.py reads it).
#
# For each F the implementations run one after the other (rule 5 of the README). Times are
# CPU seconds of the searches: `cpu=` of benches/prolog/run.pl for SWI-Prolog, os.clock()
# of benches/lua/runner.lua for Lua, the same clocks as cross.sh's ratios. Every result is
# checked; a wrong result or an error is written to the TSV and makes the script exit 1.
set -u
cd "$(dirname "$0")/.." || exit 2
# shellcheck source=benches/lib.sh
. benches/lib.sh

RUNS=${RUNS:-3}
TIMEOUT=${TIMEOUT:-60}
SIZES=${SIZES:-"10 30 100 300 1000 3000 10000"}
REF_HOST=${REF_HOST:-lua5.4}
NATIVE_HOSTS=${NATIVE_HOSTS:-"lua5.4 luajit"}
TSV=${TSV:-docs/elevator-scaling.tsv}
SVG=${SVG:-docs/elevator-scaling.svg}

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
status=0

# The implementations: a label (the TSV's impl) and the command without WORKLOAD SIZE MODE.
labels=() commands=()
add_impl() { labels+=("$1"); shift; commands+=("$*"); }
if command -v swipl >/dev/null; then
  add_impl "swipl" "${SWIPL[*]} -q -g main -t halt benches/prolog/run.pl --"
else echo "skipped swipl (not installed)" >&2; fi
if command -v "$REF_HOST" >/dev/null && [ -f lua/golog.lua ]; then
  add_impl "reference $REF_HOST" "$REF_HOST benches/lua/runner.lua --impl reference"
else echo "skipped the reference on $REF_HOST (no $REF_HOST or no lua/golog.lua)" >&2; fi
for h in $NATIVE_HOSTS; do
  if command -v "$h" >/dev/null && [ -f "target/modules/$(host_dir "$h")/golog.so" ]; then
    add_impl "native $h" "$h benches/lua/runner.lua --impl native"
  else echo "skipped native on $h (no $h or target/modules/$(host_dir "$h")/golog.so not built)" >&2; fi
done

mkdir -p "$(dirname "$TSV")" "$(dirname "$SVG")"
machine="$(nproc) cores, $(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1), load average $(cut -d' ' -f1-3 /proc/loadavg) at the start"
started=$(date -u '+%Y-%m-%d %H:%M UTC')
note=${NOTE:-"$started; $machine; RUNS=$RUNS, TIMEOUT=${TIMEOUT}s"}
{
  echo "# title: elevator(F), first execution: time against F"
  echo "# machine: $machine"
  echo "# date: $started"
  echo "# note: $note"
  echo "# timeout: $TIMEOUT s"
  echo "# runs: $RUNS; seconds = median CPU time of the searches (swipl: cpu=; Lua: os.clock())"
  echo "# versions: $(swipl --version 2>/dev/null | head -1); $($REF_HOST -v 2>&1 | head -1); $(luajit -v 2>/dev/null | head -1)"
  printf 'impl\tF\tseconds\n'
} >"$TSV"

declare -A stopped=()   # label -> why it stopped (timeout, out of stack, FAIL, error)
for f in $SIZES; do
  for i in "${!labels[@]}"; do
    label=${labels[$i]}
    if [ -n "${stopped[$label]:-}" ]; then continue; fi
    # shellcheck disable=SC2086  # the command is words on purpose
    cell ${commands[$i]} elevator "$f" first
    value=$CPU
    printf '%s\t%s\t%s\n' "$label" "$f" "$value" >>"$TSV"
    echo "elevator/first/$f $label: $value" >&2
    is_time "$value" || stopped[$label]=$value
  done
done
echo "# finished: $(date -u '+%Y-%m-%d %H:%M UTC'), load average $(cut -d' ' -f1-3 /proc/loadavg)" >>"$TSV"

python3 benches/plot/loglog.py "$TSV" "$SVG" || status=1   # the note is in the TSV's header
if [ -f "$tmp/failures" ]; then echo; echo "failures:"; cat "$tmp/failures"; fi
exit $status
