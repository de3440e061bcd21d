#!/bin/sh
# Run the compat corpus on one implementation under every stock interpreter found among
# lua5.1, lua5.4 and luajit.
#
#   compat_tests/run-stock.sh reference|native [-v] [--in-coroutine]
#
# Options after the implementation go to run.lua (--in-coroutine runs every check inside a
# coroutine).
# A missing interpreter is reported as SKIPPED (never as passed). With
# GOLOG_REQUIRE_ALL_HOSTS=1 a missing interpreter is an error. STOCK_HOSTS="lua5.4" tries
# fewer (compat_tests/stock-hosts.sh). Exits non-zero when any host failed (or was required
# but missing).
set -u
impl="${1:-}"
case "$impl" in
  reference|native|preloaded) ;;
  *) echo "usage: $0 reference|native [-v] [--in-coroutine]" >&2; exit 2 ;;
esac
shift
here=$(cd "$(dirname "$0")" && pwd)
status=0
summary=""
. "$here/stock-hosts.sh"
for lua in $STOCK_HOSTS; do
  if ! host_present "$lua"; then
    summary="$summary
$lua: $absent"
    continue
  fi
  echo "== $lua ($impl)"
  if "$lua" "$here/run.lua" --impl "$impl" "$@" "$here"/cases/*.lua; then
    summary="$summary
$lua: passed"
  else
    summary="$summary
$lua: FAILED"
    status=1
  fi
done
echo "== summary ($impl):$summary"
exit $status
