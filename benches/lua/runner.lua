-- runner.lua: runs one bench case on the Lua side and checks its result.
--
--   lua5.4 benches/lua/runner.lua [--impl reference|native|preloaded] [--count] WORKLOAD SIZE [first|all]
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
-- loops over golog.solutions, checks excluded. A run shorter than 1 s is repeated until
-- there are at least 3 runs and they add up to 0.3 s (at most 1000 runs; exactly one run
-- when the environment has GOLOG_BENCH_ONCE=1): a process's first run can be slower than the
-- next ones (native elevator(1000) on Lua 5.4, 2026-12-25: 0.081 s and 0.090 s, then
-- 0.064-0.071 s), and the median of three is not. Every run's result is checked; one wrong
-- result makes the case FAIL. Exit status: 0 ok, 1 FAIL, 2 error or bad use.
--
-- --impl reference puts lua/?.lua first on package.path; --impl native puts
-- target/modules/<host>/?.so first on package.cpath (<host> is lua51, lua54 or luajit);
-- --impl preloaded takes whatever require "golog" gives. The runner checks that
-- golog.backend is the one asked for.
--
-- --count: after loading the workload and before running, wraps the Poss function of every
-- action in D_act and every effect axiom of every fluent in D_fluents (each function-valued
-- field of the fluent's table other than `initially`) in a counting closure, then does
-- exactly one run, untimed (time=-) and still checked, and adds to the line
--
--   poss=N effects=M searches=K
--
-- N and M are the calls that ONE search makes: the run's totals divided by K, the searches
-- per run (`calls`; 1 except paper_elevator). A search is one Do call in mode first and
-- the whole loop over golog.solutions in mode all. Counting runs are separate processes,
-- so the wrapping never touches a timed run.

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
    "usage: runner.lua [--impl reference|native|preloaded] [--count] WORKLOAD SIZE [first|all]\n")
  os.exit(2)
end

local impl, positional, counting = "reference", {}, false
do
  local i = 1
  while arg[i] do
    if arg[i] == "--impl" then impl = arg[i + 1]; i = i + 2
    elseif arg[i] == "--count" then counting = true; i = i + 1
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

-- --count: wrap Poss and the effect axioms in counting closures (see the header). The
-- domain's names are the keys of the sets D_act and D_fluents (Set{...}: name -> true);
-- the tables are the globals of those names.
local n_poss, n_effects = 0, 0
if counting then
  local function names(set)
    local list = {}
    for name in pairs(type(set) == "table" and set or {}) do list[#list + 1] = name end
    table.sort(list, function(a, b) return tostring(a) < tostring(b) end)
    return list
  end
  local seen = {}  -- a table named twice is wrapped once
  for _, name in ipairs(names(D_act)) do
    local action = _G[name]
    if type(action) == "table" and not seen[action] and type(action.Poss) == "function" then
      seen[action] = true
      local poss = action.Poss
      action.Poss = function(...) n_poss = n_poss + 1; return poss(...) end
    end
  end
  for _, name in ipairs(names(D_fluents)) do
    local fluent = _G[name]
    if type(fluent) == "table" and not seen[fluent] then
      seen[fluent] = true
      local wrapped = {}
      for key, value in pairs(fluent) do
        if key ~= "initially" and type(value) == "function" then
          wrapped[key] = function(...) n_effects = n_effects + 1; return value(...) end
        end
      end
      for key, f in pairs(wrapped) do fluent[key] = f end
    end
  end
end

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

local once = os.getenv("GOLOG_BENCH_ONCE") == "1" or counting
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
until times[1] >= 1 or (#times >= 3 and spent >= 0.3) or #times >= 1000 or once

table.sort(times)
local median = times[math.floor((#times + 1) / 2)]
if #times % 2 == 0 then median = (times[#times / 2] + times[#times / 2 + 1]) / 2 end

local counts = ""
if counting then
  local function per_search(n)
    return (n % calls == 0) and string.format("%d", math.floor(n / calls)) or string.format("%.1f", n / calls)
  end
  counts = string.format(" poss=%s effects=%s searches=%d", per_search(n_poss), per_search(n_effects), calls)
end

print(string.format("case=%s/%s/%d impl=%s host=%s result=%s actions=%d%s reps=%d time=%s%s",
  workload_name, mode, size, impl, host, all_ok and "ok" or "FAIL", actions,
  solutions and (" solutions=" .. solutions) or "", #times,
  counting and "-" or string.format("%.6f", median), counts))  -- a counting run is untimed
os.exit(all_ok and 0 or 1)
