# shellcheck shell=bash
# lib.sh: shell functions shared by benches/cross.sh and benches/elevator_scaling.sh; source
# it, do not run it. See benches/README.md ("Rules" and "Conventions").
#
# The caller sets RUNS (runs per cell) and TIMEOUT (seconds per run), makes a scratch
# folder "$tmp" and initialises status=0; cell sets status=1 on a wrong result or an error
# and appends what went wrong to "$tmp/failures".
# shellcheck disable=SC2034,SC2154  # the variables set here are read, and tmp is set, by the caller

# SWI-Prolog, with a stack limit (SWIPL_STACK_LIMIT, default 8g) above its default 1 GiB:
# Vanilla Golog's elevator(10000) grows its stacks by about 15 MiB/s and passed 1 GiB at
# about 60 s on the development machine, so with the default a run could end in a
# stack-limit error just before TIMEOUT instead of a timeout. The limit does not change
# the speed of the runs that fit in 1 GiB.
SWIPL=(swipl "--stack-limit=${SWIPL_STACK_LIMIT:-8g}")

host_dir() {  # the folder name scripts/build-module.sh HOST uses for an interpreter
  case "$1" in
    lua5.1) echo lua51 ;; lua5.4) echo lua54 ;; luajit) echo luajit ;; *) echo "$1" ;;
  esac
}

median() { sort -g | awk '{ v[NR] = $1 } END { if (NR) print v[int((NR + 1) / 2)] }'; }

# cell CMD...: runs CMD up to RUNS times; sets CELL (median inner time, or timeout/FAIL/
# error, or "out of stack" when SWI-Prolog stopped at its stack limit), CPU (median inner CPU time when the runner prints cpu=, else CELL), PROC (median
# whole-process wall time of a process that does one run, from /usr/bin/time: when the
# runner repeated a short run, one more process is started with GOLOG_BENCH_ONCE=1 to
# measure it) and MEM (median peak resident memory, KiB, of those same one-run processes:
# /usr/bin/time's %M, the whole process).
cell() {
  local inner=() cpu=() proc=() mem=() i out rc
  CELL="" CPU="" PROC="" MEM=""
  for ((i = 0; i < RUNS; i++)); do
    out=$(/usr/bin/time -f '%e %M' -o "$tmp/time" timeout "$TIMEOUT" "$@" 2>"$tmp/err")
    rc=$?
    if [ $rc -eq 124 ]; then CELL="timeout"; CPU="timeout"; PROC="timeout"; MEM="timeout"; return; fi
    if [ $rc -eq 0 ] && [[ "$out" != *" reps=1 "* ]]; then
      GOLOG_BENCH_ONCE=1 /usr/bin/time -f '%e %M' -o "$tmp/time" timeout "$TIMEOUT" "$@" >/dev/null 2>&1
    fi
    case "$out" in
      *result=ok*) ;;
      *result=FAIL*) CELL="FAIL"; CPU="FAIL"; PROC="FAIL"; MEM="FAIL"; status=1; echo "$* -> $out" >>"$tmp/failures"; return ;;
      *) if grep -q "Stack limit .* exceeded" "$tmp/err"; then  # SWI-Prolog out of stack: a limit, like a timeout
           CELL="out of stack"; CPU=$CELL; PROC=$CELL; MEM=$CELL; return
         fi
         CELL="error"; CPU="error"; PROC="error"; MEM="error"; status=1
         { echo "$* -> rc=$rc $out"; head -5 "$tmp/err"; } >>"$tmp/failures"; return ;;
    esac
    inner+=("$(sed -n 's/.* time=\([0-9.]*\).*/\1/p' <<<"$out")")
    cpu+=("$(sed -n 's/.* cpu=\([0-9.]*\).*/\1/p' <<<"$out")")
    proc+=("$(tail -1 "$tmp/time" | cut -d' ' -f1)")
    mem+=("$(tail -1 "$tmp/time" | cut -d' ' -f2)")
  done
  CELL=$(printf '%s\n' "${inner[@]}" | median)
  CPU=$(printf '%s\n' "${cpu[@]}" | grep . | median)
  [ -n "$CPU" ] || CPU=$CELL
  PROC=$(printf '%s\n' "${proc[@]}" | median)
  MEM=$(printf '%s\n' "${mem[@]}" | median)
}

is_time() { [[ "$1" =~ ^[0-9.]+$ ]]; }  # is_time CELL: true when CELL is a number, not timeout/FAIL/error/n/a

mib() {  # mib KIB: KiB as MiB with one decimal, or KIB itself when it is not a number
  if is_time "$1"; then awk -v k="$1" 'BEGIN { printf "%.1f\n", k / 1024 }'; else echo "$1"; fi
}
