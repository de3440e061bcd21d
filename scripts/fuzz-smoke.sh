#!/usr/bin/env bash
# A short run of the lowering fuzz target (fuzz/fuzz_targets/lower.rs): builds it with
# cargo-fuzz and fuzzes for FUZZ_TIME seconds (default 60). Exits non-zero when the target
# crashes, panics, overflows its stack or times out on an input (the input is kept in
# fuzz/artifacts/lower/). When cargo-fuzz cannot build here (no cargo-fuzz, or a toolchain
# that refuses the sanitizer flags), prints `fuzz: SKIPPED (<reason>)` and exits 0: a skip is
# reported as a skip, never as a pass.
#
# cargo-fuzz passes nightly-only flags (-Zsanitizer=address); on a stable toolchain
# RUSTC_BOOTSTRAP=1 makes rustc accept them, so it is set unless FUZZ_TOOLCHAIN names a
# toolchain (e.g. FUZZ_TOOLCHAIN=nightly runs `cargo +nightly fuzz`).
# Leak detection is off by default (FUZZ_DETECT_LEAKS=1 turns it on): LeakSanitizer reports a
# 16-byte "direct leak" of mlua's shared reference counter (an Rc<()> kept as the raw pointer
# Rc::into_raw gives, which points just past its 16-byte block, so LSan cannot see it), while
# the heap stays flat over thousands of calls; Rust-heap leaks are measured by
# tests/hostile.rs (rust_heap_bounded) instead.
set -uo pipefail
cd "$(dirname "$0")/../fuzz" || exit 1

TIME="${FUZZ_TIME:-60}"
DETECT_LEAKS="${FUZZ_DETECT_LEAKS:-0}"
CORPUS="${FUZZ_CORPUS:-corpus/lower}"

skip() {
  echo "fuzz: SKIPPED ($1)"
  exit 0
}

command -v cargo >/dev/null 2>&1 || skip "cargo not found"
cargo fuzz --version >/dev/null 2>&1 || skip "cargo-fuzz is not installed; cargo install cargo-fuzz"

CARGO=(cargo)
if [ -n "${FUZZ_TOOLCHAIN:-}" ]; then
  CARGO=(cargo "+$FUZZ_TOOLCHAIN")
else
  export RUSTC_BOOTSTRAP=1
fi

log="$(mktemp)"
trap 'rm -f "$log"' EXIT
echo "fuzz: building the lower target (${CARGO[*]} fuzz build lower)"
if ! "${CARGO[@]}" fuzz build lower >"$log" 2>&1; then
  # A toolchain that cannot build fuzz targets at all is a skip; any other build error (the
  # target or golog does not compile) is a failure.
  if grep -qE "only accepted on the nightly compiler|-Z.*(unstable|nightly)|unknown unstable option|sanitizer.*not supported|toolchain '.*' is not installed" "$log"; then
    skip "cargo fuzz build: $(grep -m1 -E '^error' "$log" || tail -n 1 "$log")"
  fi
  cat "$log"
  echo "fuzz: FAILED (the fuzz target does not build)"
  exit 1
fi

mkdir -p "$CORPUS"
echo "fuzz: running lower for ${TIME}s (corpus $CORPUS)"
"${CARGO[@]}" fuzz run lower "$CORPUS" -- \
  -max_total_time="$TIME" -timeout=10 -rss_limit_mb=2048 -detect_leaks="$DETECT_LEAKS" \
  -print_final_stats=1 >"$log" 2>&1
rc=$?
runs="$(grep -m1 -oE 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -oE '[0-9]+$')"
if [ "$rc" -ne 0 ]; then
  grep -vE '^#[0-9]+' "$log" | tail -n 60
  echo "fuzz: FAILED (exit $rc; the crashing input is in fuzz/artifacts/lower/)"
  exit 1
fi
echo "fuzz: PASSED (${runs:-?} inputs in ${TIME}s, no crash)"
