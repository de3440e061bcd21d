#!/usr/bin/env bash
# smoke.sh: every workload at a small size, once, on SWI-Prolog and on every Lua host and
# backend that is present, and one batch of the phase probe (lua/do_batches.lua) on each host with
# the native module; checks each result (a few seconds; no timing). Exits 1 on a
# wrong result or an error. See benches/README.md.
set -u
cd "$(dirname "$0")/.." || exit 2
HOSTS=${HOSTS:-"lua5.1 lua5.4 luajit"}
status=0
check() {
  local out rc
  out=$(GOLOG_BENCH_ONCE=1 timeout 60 "$@" 2>&1); rc=$?
  case "$out" in *result=ok*) echo "ok    $*" ;; *) echo "FAIL  $* (rc=$rc): $out"; status=1 ;; esac
}
host_dir() { case "$1" in lua5.1) echo lua51 ;; lua5.4) echo lua54 ;; *) echo "$1" ;; esac; }
# What is not installed or not built is reported as SKIPPED, never as passed.
command -v swipl >/dev/null || echo "SKIPPED swipl (not installed)"
for h in $HOSTS; do
  command -v "$h" >/dev/null || echo "SKIPPED $h (not installed)"
  [ -f "target/modules/$(host_dir "$h")/golog.so" ] ||
    echo "SKIPPED native on $h (target/modules/$(host_dir "$h")/golog.so not built)"
done
for c in "paper_elevator first 3" "paper_elevator all 3" "elevator first 1" "elevator first 3" \
         "elevator first 12" "queens first 8" "queens all 8" "queens_scan first 8" "queens_scan all 8" \
         "maze first 3"; do
  read -r workload mode size <<<"$c"
  command -v swipl >/dev/null &&
    check swipl -q -g main -t halt benches/prolog/run.pl -- "$workload" "$size" "$mode"
  for h in $HOSTS; do
    command -v "$h" >/dev/null || continue
    [ -f lua/golog.lua ] && check "$h" benches/lua/runner.lua --impl reference "$workload" "$size" "$mode"
    [ -f "target/modules/$(host_dir "$h")/golog.so" ] &&
      check "$h" benches/lua/runner.lua --impl native "$workload" "$size" "$mode"
  done
done
# The phase probe (benches/README.md, Figures): one batch, its check, on each host; then the
# varying programs.
for h in $HOSTS; do
  command -v "$h" >/dev/null && [ -f "target/modules/$(host_dir "$h")/golog.so" ] || continue
  check "$h" benches/lua/do_batches.lua 1
  # Eight programs in turn, each lowered on the kept domain lowering: every floor's trace checked.
  check "$h" benches/lua/do_batches.lua 8 "" varying
done
exit $status
