# stock-hosts.sh: sourced by run-stock.sh and run-random.sh, which loop over the stock
# interpreters in the same way.
#
# STOCK_HOSTS: the interpreters tried, in order (set it to try fewer, or another build:
# `STOCK_HOSTS=luajit compat_tests/run-random.sh`). `host_present LUA` is true when LUA is
# installed. Otherwise it prints `== LUA: SKIPPED (not installed)` (never a pass), or, with
# GOLOG_REQUIRE_ALL_HOSTS=1, `== LUA: MISSING (GOLOG_REQUIRE_ALL_HOSTS=1)` and sets `status`
# to 1; either way it sets `absent` to SKIPPED or MISSING for the caller's summary.
STOCK_HOSTS="${STOCK_HOSTS:-lua5.1 lua5.4 luajit}"

host_present() {
  command -v "$1" >/dev/null 2>&1 && return 0
  if [ "${GOLOG_REQUIRE_ALL_HOSTS:-0}" = "1" ]; then
    echo "== $1: MISSING (GOLOG_REQUIRE_ALL_HOSTS=1)"
    absent=MISSING
    status=1
  else
    echo "== $1: SKIPPED (not installed)"
    absent=SKIPPED
  fi
  return 1
}
