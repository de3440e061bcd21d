#!/usr/bin/env bash
# The whole test suite: the Rust tests (which run the compat corpus under the embedded Lua 5.4)
# and the compat corpus on the reference under each stock interpreter (lua5.1, lua5.4, luajit).
# With GOLOG_REQUIRE_ALL_HOSTS=1 a missing stock interpreter is a failure, not a skip.
set -euo pipefail
cd "$(dirname "$0")/.."

# The stock interpreters and module headers; skipped hosts are reported if this cannot install.
bash scripts/install-deps.sh || echo "test-all: continuing without the missing packages"

echo "== cargo test"
cargo test

echo "== compat corpus: reference on stock interpreters"
bash compat_tests/run-stock.sh reference
