#!/usr/bin/env bash
# The whole test suite.
#
#  1. cargo test: unit and integration tests under the embedded Lua 5.4, among them the compat
#     corpus on both backends, the differential property tests and the hostile-input suite;
#     then the hostile-input suite again on the reference.
#  2. The hostile-input suite's deep-nesting tests again on an unoptimized build, and the
#     unit tests, the differential property tests, the out-of-memory tests and the
#     hostile-input suite (on both backends) again under embedded Lua 5.1 and LuaJIT builds (the memory-limit sweep
#     of random cases under Lua 5.1 only: it is reported as skipped under LuaJIT,
#     docs/luajit-memory-limit.md).
#  3. The loadable module built for each stock host (scripts/build-module.sh), its stripped
#     size checked against the measurement issue's 1 MiB, and the compat
#     corpus run on the reference and on native under stock lua5.1, lua5.4 and luajit (also
#     with every check inside a coroutine), and on native under luajit -joff; then 80 000
#     random calls, mostly malformed, on both backends under each stock host, whose outputs
#     must be the same line for line (compat_tests/run-random.sh).
#  4. examples/control_loop.lua on each stock host, on both backends, against its expected
#     output; the scripts of tests/stock/ (which need the debug library) likewise; `luarocks
#     make` into a scratch tree, and the installed module loaded from it.
#  5. The benchmarks' smoke run: every workload at a small size, results checked, no timing;
#     and benches/goals.sh, which reads a cross.sh table against the goals, on made-up tables.
#  6. A short run of the lowering fuzz target (scripts/fuzz-smoke.sh), when cargo-fuzz is there.
#
# A stock interpreter or tool that is missing is reported as SKIPPED, never as passed; with
# GOLOG_REQUIRE_ALL_HOSTS=1 (CI) it is a failure. PROPTEST_CASES sets the number of
# differential cases (see tests/differential.rs).
set -euo pipefail
cd "$(dirname "$0")/.."

# The stock interpreters and module headers; skipped hosts are reported if this cannot install.
bash scripts/install-deps.sh || echo "test-all: continuing without the missing packages"

# Each section's heading says how long the suite has run (CI has 30 minutes).
section() { echo "== $1 (at $((SECONDS / 60)) min $((SECONDS % 60)) s)"; }

require_all="${GOLOG_REQUIRE_ALL_HOSTS:-0}"
skipped=()
skip() {
  if [ "$require_all" = "1" ]; then
    echo "test-all: $1 is required (GOLOG_REQUIRE_ALL_HOSTS=1) but missing" >&2
    exit 1
  fi
  echo "== SKIPPED: $1"
  skipped+=("$1")
}

section "cargo test (embedded Lua 5.4)"
cargo test

section "hostile-input suite on the reference (lua/golog.lua)"
# The oracle must survive the same inputs: no internal error, no hang, inputs unmodified.
GOLOG_HOSTILE_BACKEND=reference cargo test --test hostile

section "hostile-input suite's deep-nesting and recursion tests on an unoptimized build (opt-level 0: the largest stack frames)"
# Same target dir as above: the dependencies keep their own opt-level (Cargo.toml's
# profile.dev.package."*"), so only golog itself is rebuilt. Only the tests whose depth
# depends on the size of golog's stack frames (27 of 55; the whole suite at opt-level 0
# takes a minute more).
# A filter that no longer matches (a test renamed) would pass with no test run: that fails.
unoptimized_log=$(mktemp)
CARGO_PROFILE_TEST_OPT_LEVEL=0 cargo test --test hostile -- \
  deep_nesting nesting_limit limits_ recursion do_inside long_continuation 2>&1 | tee "$unoptimized_log"
if ! grep -Eq "test result: ok\. [1-9][0-9]* passed" "$unoptimized_log"; then
  echo "test-all: the unoptimized pass's filter ran no hostile test" >&2
  exit 1
fi
rm -f "$unoptimized_log"

# The memory-limit sweep of random cases (tests/differential_memory.rs) runs under Lua 5.4 and
# 5.1, not under the embedded LuaJIT: that LuaJIT crashes under mlua's memory limit without
# golog (docs/luajit-memory-limit.md), so it is reported as skipped.
for host in lua51 luajit; do
  memory_sweep=(--test differential_memory)
  if [ "$host" = luajit ]; then memory_sweep=(); fi
  section "unit tests, differential property tests, running out of memory, the lowering cache and the hostile-input suite (embedded $host)"
  PROPTEST_CASES="${PROPTEST_CASES:-500}" GOLOG_MEMORY_CASES="${GOLOG_MEMORY_CASES:-200}" \
    cargo test --no-default-features \
    --features "$host,vendored" --lib --test differential "${memory_sweep[@]}" --test native_memory \
    --test native_lowering_cache --test hostile
  section "hostile-input suite on the reference (embedded $host)"
  GOLOG_HOSTILE_BACKEND=reference cargo test --no-default-features --features "$host,vendored" --test hostile
done
echo "== SKIPPED: tests/differential_memory.rs under embedded LuaJIT (docs/luajit-memory-limit.md)"
skipped+=("differential_memory under embedded LuaJIT (an upstream crash, docs/luajit-memory-limit.md)")
echo "== SKIPPED: native_memory's the_reference_stays_usable_wherever_memory_runs_out and batches_of_witnesses_with_memory_running_out_anywhere under embedded LuaJIT (ignored there, docs/luajit-memory-limit.md)"
skipped+=("native_memory's reference loop and batch sweep under embedded LuaJIT (the same crash)")

for host in lua51 lua54 luajit; do
  section "build the module for $host"
  bash scripts/build-module.sh "$host"
done

# The measurement issue's size goal: each stripped module under 1 MiB. The size depends on
# the code and the toolchain only, not on the machine's speed, so it is checked here, where
# the change that crosses the limit is made, and not left to a bench run.
section "module sizes (each stripped golog.so under 1 MiB, 1048576 bytes)"
for host in lua51 lua54 luajit; do
  size=$(stat -c %s "target/modules/$host/golog.so")
  if [ "$size" -ge 1048576 ]; then
    echo "test-all: target/modules/$host/golog.so is $size bytes, not under 1 MiB (1048576)" >&2
    exit 1
  fi
  echo "target/modules/$host/golog.so: $size bytes, $((1048576 - size)) under 1 MiB"
done

for impl in reference native; do
  section "compat corpus: $impl on stock interpreters"
  bash compat_tests/run-stock.sh "$impl"
  # Again with every check inside a coroutine, where the reference runs each call as a
  # coroutine of its own (COMPATIBILITY item 25).
  section "compat corpus: $impl on stock interpreters, inside a coroutine"
  bash compat_tests/run-stock.sh "$impl" --in-coroutine
done

# Random calls, mostly malformed, on both backends under each stock host: every message and
# result of native must be the reference's, byte for byte (compat_tests/README.md).
section "random calls: native against the reference on stock interpreters"
bash compat_tests/run-random.sh

# With LuaJIT's JIT off, native reads every value through the C API, as on Lua 5.1
# (api.lua's snapshot declines); with it on, large ones through a Lua loop.
if command -v luajit >/dev/null 2>&1; then
  section "compat corpus: native on stock luajit with its JIT off (luajit -joff)"
  luajit -joff compat_tests/run.lua --impl native compat_tests/cases/*.lua
else
  skip "luajit -joff (Debian package luajit)"
fi

# The `-e` chunk that makes `require "golog"` on stock interpreter $1 load backend $2: the
# module built for that host (native) or lua/golog.lua (reference).
golog_setup() {
  local dir
  case "$1" in lua5.1) dir=lua51 ;; lua5.4) dir=lua54 ;; luajit) dir=luajit ;; esac
  if [ "$2" = native ]; then echo "package.cpath = 'target/modules/$dir/?.so;' .. package.cpath"
  else echo "package.path = 'lua/?.lua;' .. package.path"; fi
}

# On each stock host, with the module and with the reference: the control-loop example (a
# robot's loop: plan, act, take in an event, plan again) against what it must print, and the
# scripts that need what only a stock interpreter has (tests/stock/, the debug library), each
# of which exits non-zero when a check fails.
section "examples/control_loop.lua and tests/stock/*.lua on stock interpreters"
for interp in lua5.1 lua5.4 luajit; do
  if ! command -v "$interp" >/dev/null 2>&1; then skip "$interp for examples/control_loop.lua and tests/stock"; continue; fi
  for impl in native reference; do
    setup=$(golog_setup "$interp" "$impl")
    if ! diff <("$interp" -e "$setup" examples/control_loop.lua 2>&1) examples/control_loop.expected; then
      echo "test-all: examples/control_loop.lua on $interp ($impl) printed the above, not examples/control_loop.expected" >&2
      exit 1
    fi
    echo "examples/control_loop.lua: $interp, $impl: as expected"
    for script in tests/stock/*.lua; do
      checks=$("$interp" -e "$setup" "$script" | grep -c "^ok ($impl)") ||
        { echo "test-all: $script failed on $interp ($impl)" >&2; exit 1; }
      echo "$script: $interp, $impl: $checks checks passed"
    done
  done
done

if command -v luarocks >/dev/null 2>&1; then
  section "luarocks make into a scratch tree"
  tree=$(mktemp -d)
  luarocks make --tree "$tree" golog-rs-dev-1.rockspec >/dev/null
  lua_of_luarocks=$(luarocks config variables.LUA)
  so=$(find "$tree" -name golog.so | head -n 1)
  backend=$("$lua_of_luarocks" -e "package.cpath='$(dirname "$so")/?.so;'..package.cpath; io.write(require('golog').backend)")
  rm -rf "$tree"
  if [ "$backend" != "native" ]; then
    echo "test-all: the module luarocks installed reports backend '$backend'" >&2
    exit 1
  fi
  echo "luarocks: installed and loaded by $lua_of_luarocks (backend native)"
else
  skip "luarocks (Debian package luarocks)"
fi

section "benchmarks smoke run"
bash benches/smoke.sh
bash benches/goals_test.sh

section "fuzz smoke run (the lowering target, ${FUZZ_TIME:-60} s)"
fuzz_log=$(mktemp)
bash scripts/fuzz-smoke.sh | tee "$fuzz_log"
if grep -q "^fuzz: SKIPPED" "$fuzz_log"; then skip "fuzz ($(grep -m1 '^fuzz: SKIPPED' "$fuzz_log"))"; fi
rm -f "$fuzz_log"

if [ "${#skipped[@]}" -gt 0 ]; then
  echo "test-all: done in $((SECONDS / 60)) min $((SECONDS % 60)) s, SKIPPED: ${skipped[*]}"
else
  echo "test-all: done in $((SECONDS / 60)) min $((SECONDS % 60)) s, nothing skipped"
fi
