-- do_batches.lua: the paper's elevator (benches/workloads/paper_elevator.lua) solved by
-- BATCHES batches of 1000 Do calls in one process, on the native module in MODULE_DIR, with
-- each batch's time printed: how much one process's speed moves while nothing in it changes
-- (benches/README.md, Figures, "the machine's phases").
--
--   lua5.4 benches/lua/do_batches.lua [BATCHES [MODULE_DIR [fresh]]]   # defaults: 40, target/modules/<host> (also for "")
--
-- With `fresh`, each call writes its program anew, `Do({{"proc_control"}}, {})`, as a control
-- loop often does, instead of passing the workload's one program table.
-- Out: one line per run, `host=H batches=B ms=T1,T2,...` (each batch's os.clock() time, CPU
-- time, in milliseconds: one batch is 1000 calls, so its milliseconds are the microseconds of
-- one call), then `result=ok fastest=... median=... slowest=...`. One call's trace per batch is
-- checked against the paper's, outside the clock; a wrong one exits 1 (benches/smoke.sh runs
-- one batch on each host).
local batches = tonumber(arg[1] or "40")
assert(batches and batches >= 1, "usage: do_batches.lua [BATCHES [MODULE_DIR [fresh]]]")
local fresh = arg[3] == "fresh"
assert(fresh or arg[3] == nil, "do_batches.lua: the third argument is `fresh` or nothing")

local host = type(jit) == "table" and "luajit" or ("lua" .. _VERSION:gsub("%D", ""))
local dir = (arg[2] and arg[2] ~= "") and arg[2] or ("target/modules/" .. host)
package.cpath = dir .. "/?.so;" .. package.cpath
GOLOG_BENCH_F = 1
local w = dofile("benches/workloads/paper_elevator.lua")
local golog = require "golog"
assert(golog.backend == "native", "do_batches.lua: golog.so did not load")

local function trace(s)
  local parts = {}
  for i = 1, #s do
    local args = {}
    for j = 1, #s[i][2] do args[j] = tostring(s[i][2][j]) end
    parts[i] = #args == 0 and s[i][1] or (s[i][1] .. "(" .. table.concat(args, ",") .. ")")
  end
  return table.concat(parts, " ")
end

local program, times = w.program, {}
assert(#program == 1 and program[1][1] == "proc_control" and #program[1] == 1,
  "do_batches.lua: the workload's program is not {{\"proc_control\"}}")
for b = 1, batches do
  local start = os.clock()
  if fresh then
    for _ = 1, 1000 do Do({{"proc_control"}}, {}) end
  else
    for _ = 1, 1000 do Do(program, {}) end
  end
  times[b] = (os.clock() - start) * 1000
  local s, failed = Do(program, {})
  if failed or trace(s) ~= w.first then
    io.stderr:write("do_batches.lua: wrong result in batch ", b, ": ", trace(s), "\n")
    os.exit(1)
  end
end

local shown = {}
for b = 1, batches do shown[b] = string.format("%.1f", times[b]) end
print(string.format("host=%s batches=%d program=%s ms=%s", host, batches,
  fresh and "fresh" or "same", table.concat(shown, ",")))
table.sort(times)
print(string.format("result=ok fastest=%.1f median=%.1f slowest=%.1f", times[1],
  times[math.floor((batches + 1) / 2)], times[batches]))
