-- `luarocks make` from a checkout builds the native golog module with cargo for the Lua
-- that luarocks serves (Lua 5.1, 5.4 or LuaJIT) and installs it as `require "golog"`.
-- Needs cargo on PATH and the Lua headers (Debian: liblua5.1-0-dev, liblua5.4-dev or
-- libluajit-5.1-dev). The `command` build type works offline; no build rock is needed.
rockspec_format = "3.0"
package = "golog-rs"
version = "dev-1"
source = {
   url = "git+file:///golog-rs",
}
description = {
   summary = "A native Golog interpreter for Lua",
   detailed = [[
golog-rs runs the nested-table Golog programs of the golog.lua paper, searched natively
in Rust, with the same results as its pure-Lua reference.]],
   license = "MIT",
}
dependencies = {
   "lua >= 5.1",
}
build = {
   type = "command",
   build_command = [[bash scripts/luarocks-build.sh "$(LUA)"]],
   install = {
      lib = {
         golog = "target/modules/luarocks/golog.so",
      },
   },
}
