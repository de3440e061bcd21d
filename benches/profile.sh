#!/usr/bin/env bash
# profile.sh: counts the instructions of one bench case on the native backend under stock
# lua5.4 with valgrind's callgrind (stable on a noisy machine, unlike timings), and prints
# the functions that take the most, inclusive. See benches/README.md, "Where the time goes".
#
#   bash benches/profile.sh WORKLOAD SIZE [first|all] [REPEAT]
#
# In: a workload of benches/workloads/ and the unstripped module that
# `scripts/build-module.sh lua54` leaves at target/modules/lua54/unstripped-golog.so. Out: the
# total instructions, per search (REPEAT searches are run, default 1, after one untimed
# warm-up search), and the top of callgrind_annotate's inclusive listing; the raw profile
# is left in target/profile/callgrind.WORKLOAD.SIZE.MODE for callgrind_annotate or kcachegrind.
set -euo pipefail
cd "$(dirname "$0")/.."

workload=${1:?usage: profile.sh WORKLOAD SIZE [first|all] [REPEAT]}
size=${2:?usage: profile.sh WORKLOAD SIZE [first|all] [REPEAT]}
mode=${3:-first}
repeat=${4:-1}
command -v valgrind >/dev/null || { echo "profile.sh: valgrind is not installed (apt-get install valgrind)" >&2; exit 2; }

lib=target/modules/lua54/unstripped-golog.so
[ -f "$lib" ] || bash scripts/build-module.sh lua54 >/dev/null
out=target/profile
mkdir -p "$out/cpath"
cp "$lib" "$out/cpath/golog.so"   # unstripped, so callgrind names golog's functions


file="$out/callgrind.$workload.$size.$mode"
valgrind --tool=callgrind --callgrind-out-file="$file" \
  lua5.4 benches/lua/repeat_search.lua "$workload" "$size" "$mode" "$repeat" "$out/cpath" 2>"$out/valgrind.log" ||
  { grep -v "^==" "$out/valgrind.log" >&2; exit 1; }
total=$(sed -n 's/^summary: //p' "$file")
echo "case=$workload/$mode/$size searches=$((repeat + 1)) instructions=$total per_search=$((total / (repeat + 1)))"
callgrind_annotate --inclusive=yes "$file" 2>/dev/null |
  grep -E 'golog::|mlua::function::Function::call |malloc\.c:(malloc|free) ' | head -30
