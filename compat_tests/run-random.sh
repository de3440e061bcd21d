#!/bin/sh
# The random differential of messages: compat_tests/random_calls.lua with the same seeds on
# both backends under every stock interpreter found among lua5.1, lua5.4 and luajit, each
# pair of outputs compared line by line.
#
#   compat_tests/run-random.sh [SEEDS [COUNT]]    # default: seeds 1 to 20, 4000 calls each
#
# SEEDS is a list of numbers ("1 2 3") and COUNT the calls per seed. Each odd seed's calls
# are made inside a coroutine (random_calls.lua --in-coroutine), where the reference runs
# each call as a coroutine of its own. The native backend is
# target/modules/<host>/golog.so (scripts/build-module.sh). Prints, per host, the calls made
# and how many ended in each way (so that a generator that only made errors would show);
# on a difference, the first differing lines of both backends and the command that prints
# that call's inputs. A missing interpreter is SKIPPED (with GOLOG_REQUIRE_ALL_HOSTS=1, an
# error); STOCK_HOSTS="luajit" tries fewer (compat_tests/stock-hosts.sh). Exits non-zero
# when the outputs differ, or a run did not print its COUNT lines (a crash or a hang,
# stopped after 300 s).
set -u
seeds="${1:-$(seq 1 20)}"
count="${2:-4000}"
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
status=0
cd "$root" || exit 2
. "$here/stock-hosts.sh"
for lua in $STOCK_HOSTS; do
  host_present "$lua" || continue
  calls=0
  : >"$out/all"
  for seed in $seeds; do
    where=""
    [ $((seed % 2)) -eq 1 ] && where="--in-coroutine"
    for impl in reference native; do
      # shellcheck disable=SC2086 # $where is one word or none
      timeout 300 "$lua" compat_tests/random_calls.lua --impl "$impl" $where "$seed" "$count" \
        >"$out/$impl" 2>"$out/$impl.err"
      lines=$(wc -l <"$out/$impl")
      if [ "$lines" -ne "$count" ]; then
        echo "== $lua: FAILED: $impl printed $lines of $count lines for seed $seed:"
        tail -n 5 "$out/$impl.err" "$out/$impl"
        status=1
        continue 3
      fi
    done
    if ! cmp -s "$out/reference" "$out/native"; then
      first=$(diff "$out/reference" "$out/native" | sed -n 's/^\([0-9]*\).*/\1/p' | head -n 1)
      echo "== $lua: FAILED: seed $seed, call $first differs (reference <, native >):"
      diff "$out/reference" "$out/native" | head -n 6 | cut -c 1-400
      echo "   its inputs: DUMP=$first $lua compat_tests/random_calls.lua --impl reference $where $seed $first >/dev/null"
      status=1
      continue 2
    fi
    calls=$((calls + count))
    cat "$out/native" >>"$out/all"
  done
  kinds=$(cut -d' ' -f2 "$out/all" | sort | uniq -c | awk '{printf "%s%s %s", sep, $1, $2; sep = ", "}')
  echo "== $lua: $calls calls, the same on both backends ($kinds)"
done
exit $status
