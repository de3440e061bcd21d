#!/usr/bin/env bash
# Called by `luarocks make` (golog-rs-dev-1.rockspec): builds golog.so for the Lua that
# luarocks serves and leaves it at target/modules/luarocks/golog.so, which the rockspec's
# install table copies into the rock tree's lib directory.
#
# In: the path of the Lua interpreter luarocks uses ($(LUA) in the rockspec).
set -euo pipefail
lua="${1:?usage: $0 LUA_INTERPRETER}"
cd "$(dirname "$0")/.."
host=$("$lua" -e 'if jit then io.write("luajit") elseif _VERSION == "Lua 5.1" then io.write("lua51") elseif _VERSION == "Lua 5.4" then io.write("lua54") else io.write(_VERSION) end')
case "$host" in
  lua51|lua54|luajit) ;;
  *) echo "golog-rs: unsupported Lua host '$host' (supported: Lua 5.1, Lua 5.4, LuaJIT)" >&2; exit 1 ;;
esac
bash scripts/build-module.sh "$host"
mkdir -p target/modules/luarocks
cp "target/modules/$host/golog.so" target/modules/luarocks/golog.so
