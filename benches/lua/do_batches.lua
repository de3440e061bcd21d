-- do_batches.lua: the paper's elevator (benches/workloads/paper_elevator.lua) solved by
-- BATCHES batches of 1000 Do calls in one process, on the native module in MODULE_DIR, with
-- each batch's time printed: how much one process's speed moves while nothing in it changes
-- (benches/README.md, Figures, "the machine's phases").
--
--   lua5.4 benches/lua/do_batches.lua [BATCHES [MODULE_DIR [fresh|varying]]]   # defaults: 40, target/modules/<host> (also for "")
--
-- With `fresh`, each call writes its program anew, `Do({{"proc_control"}}, {})`, as a control
-- loop often does, instead of passing the workload's one program table. With `varying`, each
-- call writes another program, `Do({{"proc_goFloor", {k}}, {"proc_control"}}, {})` for k = 0..7
-- in turn: more programs than the lowering cache keeps, so each call lowers its program (on
-- the domain lowering the first call kept).
-- Out: one line per run, `host=H batches=B ms=T1,T2,...` (each batch's os.clock() time, CPU
-- time, in milliseconds: one batch is 1000 calls, so its milliseconds are the microseconds of
-- one call), then `result=ok fastest=... median=... slowest=...`. One call's trace per batch is
-- checked against the paper's, outside the clock; a wrong one exits 1 (benches/smoke.sh runs
-- one batch on each host).
local batches = tonumber(arg[1] or "40")
assert(batches and batches >= 1, "usage: do_batches.lua [BATCHES [MODULE_DIR [fresh|varying]]]")
local mode = arg[3] or "same"
assert(mode == "same" or mode == "fresh" or mode == "varying",
  "do_batches.lua: the third argument is `fresh`, `varying` or nothing")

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

-- The trace of `{{"proc_goFloor", {k}}, {"proc_control"}}` from the paper's start (floor 4,
-- buttons on at 3 and 5): to floor k, then serve 3 and 5 as the paper's trace does, and park.
function varying_trace(k)
  local function go(from, to)
    if from == to then return {} end
    return { (from < to and "up(" or "down(") .. to .. ")" }
  end
  local steps = go(4, k)
  for _, step in ipairs(go(k, 3)) do steps[#steps + 1] = step end
  steps[#steps + 1] = "turnoff(3) open close up(5) turnoff(5) open close down(0) open"
  return table.concat(steps, " ")
end

local program, times = w.program, {}
assert(#program == 1 and program[1][1] == "proc_control" and #program[1] == 1,
  "do_batches.lua: the workload's program is not {{\"proc_control\"}}")
for b = 1, batches do
  local start = os.clock()
  if mode == "fresh" then
    for _ = 1, 1000 do Do({{"proc_control"}}, {}) end
  elseif mode == "varying" then
    for i = 1, 1000 do Do({{"proc_goFloor", {tostring(i % 8)}}, {"proc_control"}}, {}) end
  else
    for _ = 1, 1000 do Do(program, {}) end
  end
  times[b] = (os.clock() - start) * 1000
  local s, failed = Do(program, {})
  if failed or trace(s) ~= w.first then
    io.stderr:write("do_batches.lua: wrong result in batch ", b, ": ", trace(s), "\n")
    os.exit(1)
  end
  if mode == "varying" then
    local k = b % 8
    local got = trace((Do({{"proc_goFloor", {tostring(k)}}, {"proc_control"}}, {})))
    if got ~= varying_trace(k) then
      io.stderr:write("do_batches.lua: wrong result for floor ", k, " in batch ", b, ": ", got, "\n")
      os.exit(1)
    end
  end
end

local shown = {}
for b = 1, batches do shown[b] = string.format("%.1f", times[b]) end
print(string.format("host=%s batches=%d program=%s ms=%s", host, batches,
  mode, table.concat(shown, ",")))
table.sort(times)
print(string.format("result=ok fastest=%.1f median=%.1f slowest=%.1f", times[1],
  times[math.floor((batches + 1) / 2)], times[batches]))
