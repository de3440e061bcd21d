-- runner.lua: runs one bench case on the Lua side and checks its result.
--
--   lua5.4 benches/lua/runner.lua [--impl reference|native|preloaded] WORKLOAD SIZE [first|all]
--
-- In: a workload file benches/workloads/WORKLOAD.lua, loaded with the global GOLOG_BENCH_F
-- set to SIZE (the convention of benches/README.md); it declares its domain as globals and
-- returns {program = ..., first = trace, count = n, calls = k}. Out: one line
--
--   case=WORKLOAD/MODE/SIZE impl=reference host=lua54 result=ok|FAIL actions=A [solutions=N] reps=R time=SECONDS
--
-- Mode first runs Do(program, {}) and compares the trace of the situation it returns with
-- `first`; mode all counts the executions of golog.solutions and compares the count with
-- `count`. A workload with `calls = k` is k such calls per run, each checked. time is the
-- median over R runs of a run's os.clock() time (CPU time) around the calls of Do or the
-- loops over golog.solutions, checks excluded. A run shorter than 0.1 s is repeated until
-- the runs add up to 0.3 s (at most 1000 runs; exactly one run when the environment has
-- GOLOG_BENCH_ONCE=1). Every run's result is checked; one wrong result makes the case
-- FAIL. Exit status: 0 ok, 1 FAIL, 2 error or bad use.
--
-- --impl reference puts lua/?.lua first on package.path; --impl native puts
-- target/modules/<host>/?.so first on package.cpath (<host> is lua51, lua54 or luajit);
-- --impl preloaded takes whatever require "golog" gives. The runner checks that
-- golog.backend is the one asked for.

-- The repository root, from this script's path (benches/lua/runner.lua under it).
local root
do
  local script = arg and arg[0] or ""
  local dir = script:match("^(.*)/[^/]*$") or "."
  root = dir .. "/../.."
end

local function host_name()
  if type(jit) == "table" then return "luajit" end
  local major, minor = _VERSION:match("Lua (%d+)%.(%d+)")
  return "lua" .. major .. minor
end

local function usage(msg)
  io.stderr:write("runner.lua: ", msg, "\n",
    "usage: runner.lua [--impl reference|native|preloaded] WORKLOAD SIZE [first|all]\n")
  os.exit(2)
end

local impl, positional = "reference", {}
do
  local i = 1
  while arg[i] do
    if arg[i] == "--impl" then impl = arg[i + 1]; i = i + 2
    else positional[#positional + 1] = arg[i]; i = i + 1 end
  end
end
local workload_name, size, mode = positional[1], tonumber(positional[2]), positional[3] or "first"
if not workload_name or not size then usage("need WORKLOAD and SIZE") end
if mode ~= "first" and mode ~= "all" then usage("mode must be first or all") end

local host = host_name()
if impl == "reference" then
  package.path = root .. "/lua/?.lua;" .. package.path
elseif impl == "native" then
  package.cpath = root .. "/target/modules/" .. host .. "/?.so;" .. package.cpath
elseif impl ~= "preloaded" then
  usage("unknown --impl " .. tostring(impl))
end

local loaded, golog = pcall(require, "golog")
if not loaded then
  io.stderr:write("runner.lua: require \"golog\" failed for --impl ", impl, ": ", tostring(golog), "\n")
  os.exit(2)
end
if impl ~= "preloaded" and golog.backend ~= impl then
  io.stderr:write("runner.lua: asked for ", impl, ", require \"golog\" gave ", tostring(golog.backend), "\n")
  os.exit(2)
end

GOLOG_BENCH_F = size
local workload = dofile(root .. "/benches/workloads/" .. workload_name .. ".lua")
local program, calls = workload.program, workload.calls or 1
local expected = (mode == "first") and workload.first or workload.count
if expected == nil then usage(workload_name .. "(" .. size .. ") has no expected result for mode " .. mode) end

-- The trace notation of COMPATIBILITY.md: name(a1,a2) or name, separated by spaces.
local function trace_of(s)
  local parts = {}
  for i = 1, #s do
    local action = s[i]
    local args = {}
    for j = 1, #(action[2] or {}) do args[j] = tostring(action[2][j]) end
    parts[i] = #args > 0 and (action[1] .. "(" .. table.concat(args, ",") .. ")") or action[1]
  end
  return table.concat(parts, " ")
end

-- One run: `calls` searches, each checked after its clock stops (the check is not timed).
-- Returns ok, actions, solutions, seconds.
local clock = os.clock
local function run_once()
  local ok, actions, solutions, seconds = true, 0, nil, 0
  for _ = 1, calls do
    if mode == "first" then
      local t0 = clock()
      local s2, failure = golog.Do(program, {})
      seconds = seconds + (clock() - t0)
      actions = #s2
      if failure ~= false or trace_of(s2) ~= expected then ok = false end
    else
      local count, total = 0, 0
      local t0 = clock()
      for s2 in golog.solutions(program, {}) do
        count = count + 1
        total = total + #s2
      end
      seconds = seconds + (clock() - t0)
      actions, solutions = total, count
      if count ~= expected then ok = false end
    end
  end
  return ok, actions, solutions, seconds
end

local once = os.getenv("GOLOG_BENCH_ONCE") == "1"
local times, all_ok, actions, solutions = {}, true, 0, nil
local spent = 0
repeat
  local success, ok, a, n, t = pcall(run_once)
  if not success then
    io.stderr:write("runner.lua: ", tostring(ok), "\n")
    print(string.format("case=%s/%s/%d impl=%s host=%s result=ERROR", workload_name, mode, size, impl, host))
    os.exit(2)
  end
  times[#times + 1] = t
  spent = spent + t
  all_ok = all_ok and ok
  actions, solutions = a, n
until times[1] >= 0.1 or spent >= 0.3 or #times >= 1000 or once

table.sort(times)
local median = times[math.floor((#times + 1) / 2)]
if #times % 2 == 0 then median = (times[#times / 2] + times[#times / 2 + 1]) / 2 end

print(string.format("case=%s/%s/%d impl=%s host=%s result=%s actions=%d%s reps=%d time=%.6f",
  workload_name, mode, size, impl, host, all_ok and "ok" or "FAIL", actions,
  solutions and (" solutions=" .. solutions) or "", #times, median))
os.exit(all_ok and 0 or 1)
