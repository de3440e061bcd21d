-- repeat_search.lua: one bench case on the native module in MODULE_DIR, searched 1 + REPEATS
-- times (a warm-up search that lowers the program, then REPEATS that reuse it), unchecked
-- and untimed: what profile.sh and instructions.sh run under valgrind.
--   lua5.4 benches/lua/repeat_search.lua WORKLOAD SIZE first|all REPEATS MODULE_DIR
local workload, size, mode, repeats, cpath = arg[1], tonumber(arg[2]), arg[3], tonumber(arg[4]), arg[5]
assert(workload and size and repeats and cpath,
  "usage: repeat_search.lua WORKLOAD SIZE first|all REPEATS MODULE_DIR")
package.cpath = cpath .. "/?.so;" .. package.cpath
GOLOG_BENCH_F = size
local w = dofile("benches/workloads/" .. workload .. ".lua")
local golog = require "golog"
assert(golog.backend == "native", "repeat_search.lua: golog.so did not load from " .. cpath)
local function search()
  if mode == "all" then for _ in golog.solutions(w.program, {}) do end
  else Do(w.program, {}) end
end
search() -- warm-up: the first call lowers; later calls of the same program reuse it
for _ = 1, repeats do search() end
