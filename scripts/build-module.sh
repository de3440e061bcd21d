#!/usr/bin/env bash
# Builds the loadable module golog.so for one stock Lua host and checks that it loads.
#
# In: HOST, one of lua51, lua54, luajit. Out: target/modules/HOST/golog.so (stripped) and
# target/modules/HOST/unstripped-golog.so (the same, with symbols, for profiling), built
# with `--no-default-features --features HOST,module` in target/module-build, which the three
# hosts share: Cargo keeps each feature set's artifacts apart, and the crates that do not
# depend on the host are built once.
set -euo pipefail

host="${1:-}"
case "$host" in
  lua51) interpreter=lua5.1 ;;
  lua54) interpreter=lua5.4 ;;
  luajit) interpreter=luajit ;;
  *) echo "usage: $0 lua51|lua54|luajit" >&2; exit 2 ;;
esac

cd "$(dirname "$0")/.."
target_dir="target/module-build"
cargo build --release --lib --no-default-features --features "$host,module" --target-dir "$target_dir"

out="target/modules/$host"
mkdir -p "$out"
cp "$target_dir/release/libgolog.so" "$out/golog.so"
# The next host's build overwrites libgolog.so: keep this one unstripped for benches/profile.sh.
cp "$target_dir/release/libgolog.so" "$out/unstripped-golog.so"
strip "$out/golog.so"
echo "$out/golog.so: $(stat -c %s "$out/golog.so") bytes, stripped (the measurement issue asks for under 1 MiB, 1048576)"

if command -v "$interpreter" >/dev/null; then
  backend=$("$interpreter" -e "package.cpath='$out/?.so;'..package.cpath; local g = require 'golog'; io.write(g.backend)")
  if [ "$backend" != "native" ]; then
    echo "$interpreter loaded golog.so but backend is '$backend'" >&2
    exit 1
  fi
  echo "$out/golog.so: $interpreter loads it (backend native)"
else
  echo "$out/golog.so built ($interpreter not installed, load not checked)"
fi
