#!/usr/bin/env bash
# instructions.sh: instruction counts (valgrind's callgrind) of bench cases on the native
# backend, for the working tree against an earlier commit, side by side, on each stock host.
# Instruction counts do not depend on the machine's load, so the two columns of one run
# compare two builds where timings on a shared machine could not. See benches/README.md.
#
#   bash benches/instructions.sh BASE_REV [HOSTS]     # HOSTS: default "lua54 luajit"
#   CASES_MATCHING=paper bash benches/instructions.sh BASE_REV   # only the cases matching a regex
#
# Builds golog.so for BASE_REV in a temporary git worktree (scripts/build-module.sh) and
# for the working tree, then for each host and case runs benches/workloads/<case> under
# callgrind twice per build: with R1 and with R2 searches after one warm-up search. The
# figure is (count(R2) - count(R1)) / (R2 - R1): the instructions of one search, without
# start-up and loading (R1 is large enough for LuaJIT to have compiled its traces before
# it: searches before the JIT settles cost more). Prints one line per host and case: base,
# head, head/base.
set -euo pipefail
cd "$(dirname "$0")/.."

base=${1:?usage: instructions.sh BASE_REV [HOSTS]}
hosts=${2:-"lua54 luajit"}
command -v valgrind >/dev/null || { echo "instructions.sh: valgrind is not installed" >&2; exit 2; }

# WORKLOAD SIZE MODE R1 R2
CASES=(
  "paper_elevator 1 first 300 900"
  "elevator 200 first 1 2"
  "queens 8 first 2 4"
  "queens 8 all 1 2"
  "maze 5 first 1 2"
  "queens_scan 8 all 1 2"
)

tmp=$(mktemp -d)
cleanup() { git worktree remove --force "$tmp/base" >/dev/null 2>&1 || true; rm -rf "$tmp"; }
trap cleanup EXIT
git worktree add --detach "$tmp/base" "$base" >/dev/null 2>&1

interp() { case $1 in lua51) echo lua5.1 ;; lua54) echo lua5.4 ;; luajit) echo luajit ;; esac; }

for h in $hosts; do
  # The worktree builds in its own target directory: the two builds cannot mix.
  (cd "$tmp/base" && bash scripts/build-module.sh "$h" >"$tmp/build.log" 2>&1) ||
    { cat "$tmp/build.log" >&2; exit 1; }
  bash scripts/build-module.sh "$h" >"$tmp/build.log" 2>&1 || { cat "$tmp/build.log" >&2; exit 1; }
  mkdir -p "$tmp/$h/base" "$tmp/$h/head"
  cp "$tmp/base/target/modules/$h/golog.so" "$tmp/$h/base/golog.so"
  cp "target/modules/$h/golog.so" "$tmp/$h/head/golog.so"
done


count() { # count HOST_BIN CPATH WORKLOAD SIZE MODE REPEATS -> instructions
  local out="$tmp/cg.out"
  valgrind --tool=callgrind --callgrind-out-file="$out" "$1" benches/lua/repeat_search.lua "$3" "$4" "$5" "$6" "$2" \
    >/dev/null 2>"$tmp/valgrind.log" || { grep -v '^==' "$tmp/valgrind.log" >&2; exit 1; }
  sed -n 's/^summary: //p' "$out"
}

per_search() { # per_search HOST_BIN CPATH WORKLOAD SIZE MODE R1 R2
  local a b
  a=$(count "$1" "$2" "$3" "$4" "$5" "$6")
  b=$(count "$1" "$2" "$3" "$4" "$5" "$7")
  echo $(((b - a) / ($7 - $6)))
}

printf '%-8s %-28s %14s %14s %9s\n' host case "base $base" head head/base
for h in $hosts; do
  bin=$(interp "$h")
  for c in "${CASES[@]}"; do
    read -r workload size mode r1 r2 <<<"$c"
    [[ "$workload/$mode/$size" =~ ${CASES_MATCHING:-.} ]] || continue
    old=$(per_search "$bin" "$tmp/$h/base" "$workload" "$size" "$mode" "$r1" "$r2")
    new=$(per_search "$bin" "$tmp/$h/head" "$workload" "$size" "$mode" "$r1" "$r2")
    ratio=$(awk -v a="$new" -v b="$old" 'BEGIN { printf "%.2f", a / b }')
    printf '%-8s %-28s %14s %14s %9s\n' "$h" "$workload/$mode/$size" "$old" "$new" "$ratio"
  done
done
