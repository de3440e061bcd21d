-- Random calls, mostly malformed, on one backend: one line per call with what it returned or
-- the error it raised. `run-random.sh` runs the same seed on both backends under each stock
-- host and compares the lines, so every message of the native backend is checked against
-- the reference's, byte for byte, on inputs no case file thought of.
--
--   lua compat_tests/random_calls.lua --impl reference|native [--in-coroutine] SEED COUNT
--
-- With --in-coroutine every call is made inside a coroutine, where the reference runs each
-- call as a coroutine of its own (COMPATIBILITY item 25): its messages must not change.
--
-- In: the backend (as run.lua loads it), a seed, the number of calls. Out: COUNT lines
-- `<i> <kind> <result>` on stdout, where kind is ok (Do: the situation and failure), sol (the
-- first executions of solutions), holds, fval (has_fval), Retract, Member, Set or err (the
-- message). Addresses
-- (`table: 0x...`, LuaJIT's `builtin#N`) are written as ADDR, since the two backends run in
-- two processes. With DUMP=<i> in the environment, call i's inputs go to stderr.
--
-- The inputs are drawn from one small domain (fluents f/1, g/2, p/0, actions a and b,
-- procedure proc_p), broken in one place about four times in five (an arity, an initially, a
-- Poss, a set key, an effect axiom, a procedure table, an axiom that gives junk), and a
-- program, formula or atom built from
-- the SPEC's statements and formulas with junk in any place: numbers at the edges of their
-- text (1e15, 2^53, -0.0, inf, NaN), strings that are not UTF-8, keywords, tables,
-- functions, booleans. The generator is its own (Park and Miller's), the same on every
-- host; every axiom's inputs are drawn when its domain is, not when it runs, since the two
-- backends may call axioms a different number of times (SPEC §12).

local impl, seed, count, in_coroutine
local i = 1
while arg[i] do
  if arg[i] == "--impl" then impl = arg[i + 1]; i = i + 2
  elseif arg[i] == "--in-coroutine" then in_coroutine = true; i = i + 1
  elseif not seed then seed = tonumber(arg[i]); i = i + 1
  else count = tonumber(arg[i]); i = i + 1 end
end
if (impl ~= "reference" and impl ~= "native") or not seed or not count then
  io.stderr:write("usage: lua compat_tests/random_calls.lua --impl reference|native [--in-coroutine] SEED COUNT\n")
  os.exit(2)
end

local script = arg[0]
local root = script:match("^(.*)[/\\]compat_tests[/\\][^/\\]*$") or "."
if script:match("^compat_tests[/\\]") then root = "." end
local host = rawget(_G, "jit") and "luajit" or (_VERSION == "Lua 5.1" and "lua51" or "lua54")
if impl == "native" then
  package.cpath = root .. "/target/modules/" .. host .. "/?.so;" .. package.cpath
else
  package.path = root .. "/lua/?.lua;" .. package.path
end
local golog = require "golog"
assert(golog.backend == impl, "random_calls.lua: require 'golog' gave the " .. tostring(golog.backend) .. " backend")

-- Park and Miller's generator: every product is below 2^53, so exact in a double, and the
-- sequence is the same on Lua 5.1 and LuaJIT (doubles) as on Lua 5.4 (integers).
local state = seed % 2147483646 + 1
local function rnd(k)
  state = state * 16807 % 2147483647
  return state % k + 1
end
local function pick(t) return t[rnd(#t)] end

local nan = 0 / 0
local atoms = {1, 2, 0, -1, 1.5, 1e15, 2 ^ 53, -0.0, 1 / 0, nan, true, false, "x", "y", "X",
  "a", "b", "f", "g", "p", "?", "if", "pi", "and", "\255", "", "proc_p", "1", "nil"}

-- Any value: mostly a term or keyword, sometimes a table of them, a function or {}.
local function junk(depth, no_nan)
  local r = rnd(10)
  if r <= 6 or depth > 2 then
    local v = pick(atoms)
    if no_nan and v ~= v then v = 1 end
    return v
  end
  if r == 7 then return {} end
  if r == 8 then return function() end end
  local t = {}
  for k = 1, rnd(3) do t[k] = junk(depth + 1) end
  if rnd(4) == 1 then t[pick{"x", 5, 1.5}] = junk(depth + 1) end
  return t
end

local function term(d)
  if rnd(3) == 1 then return junk(d) end
  return pick{"X", "Y", 1, 2, 3, "a"}
end

local function atom(d)
  local r = rnd(6)
  if r == 1 then return {"f", {term(d)}} end
  if r == 2 then return {"g", {term(d), term(d)}} end
  if r == 3 then return {"p"} end
  if r == 4 then return {"f", {term(d), term(d)}} end
  if r == 5 then return {pick{"f", "g", "zz", "\200"}, junk(d)} end
  return junk(d)
end

local function formula(d)
  if d > 3 then return atom(d) end
  local r = rnd(12)
  if r <= 4 then return atom(d) end
  if r == 5 then return {"and", formula(d + 1), formula(d + 1)} end
  if r == 6 then return {"or", formula(d + 1), formula(d + 1)} end
  if r == 7 then return {"not", formula(d + 1)} end
  if r == 8 then return {pick{"some", "all"}, {pick{"X", "Y", "Z"}}, formula(d + 1)} end
  if r == 9 then return {pick{"=", "<", ">=", "~="}, term(d), term(d)} end
  if r == 10 then return {"implies", formula(d + 1), formula(d + 1)} end
  if r == 11 then return pick{true, false} end
  return {"some", junk(d), formula(d + 1)}
end

local program
local function statement(d)
  local r = rnd(16)
  if r <= 3 then return {"a", {term(d)}} end
  if r == 4 then return {"b"} end
  if r == 5 then return {"?", formula(d)} end
  if r == 6 and d < 3 then return {"if", formula(d), program(d + 1), program(d + 1)} end
  if r == 7 and d < 3 then return {"while", formula(d), program(d + 1)} end
  if r == 8 and d < 3 then
    local v = pick{"X", "Y"}
    local body = program(d + 1)
    if rnd(3) > 1 and type(body) == "table" then
      table.insert(body, 1, {"?", pick{{"f", {v}}, {"g", {v, term(d)}}, formula(d)}})
    end
    return {"pi", {v}, body}
  end
  if r == 9 and d < 3 then return {"#", program(d + 1), program(d + 1)} end
  -- Conditions whose some-witnesses are bound in the branch or the loop's body (SPEC §8),
  -- and a pi over two variables.
  if r == 13 and d < 3 then
    local v = pick{"X", "Y"}
    local cond = {"some", {v}, pick{{"f", {v}}, {"g", {v, term(d)}}, formula(d)}}
    if rnd(2) == 1 then return {"if", cond, {{"a", {v}}}, program(d + 1)} end
    return {"while", cond, {{"a", {v}}}}
  end
  if r == 14 and d < 3 then
    return {"pi", {"X", "Y"}, {{"?", {"g", {"X", "Y"}}}, {"a", {pick{"X", "Y"}}}}}
  end
  if r == 10 and d < 3 then return {"star", program(d + 1)} end
  if r == 11 then return {"proc_p", {term(d)}} end
  if r == 12 then return {"proc_p"} end
  return junk(d)
end
-- Program tables are read raw (SPEC §15 rule 1): a metatable on one changes nothing.
local hostile = {
  __index = function() error("__index called", 0) end,
  __len = function() return 99 end,
  __newindex = function() error("__newindex called", 0) end,
}
-- The tables that get `hostile` once the program is built (table.insert on one, in the pi
-- case above, would call its metamethods on Lua 5.4).
local to_make_hostile = {}
function program(d)
  if rnd(10) == 1 then return junk(d) end
  local p = {}
  for k = 1, rnd(3) do p[k] = statement(d) end
  if rnd(12) == 1 then to_make_hostile[#to_make_hostile + 1] = p end
  return p
end

local function domain()
  local E = {
    D_fluents = {f = true, g = true, p = true},
    D_act = {a = true, b = true},
    D_proc = {proc_p = true},
    f = {arity = 1, initially = {{1}, {2}}},
    g = {arity = 2, initially = {{1, 2}}},
    p = {arity = 0, initially = true},
    a = {Poss = function(x, s) return golog.has_fval({"f", {x}}, s) or x == 3 end},
    b = {Poss = function() return true end},
    proc_p = {{"X"}, {{"a", {"X"}}}},
  }
  -- Effect axioms are called F.A(a1, ..., an, prev, s) (SPEC §4) and may modify only prev
  -- (§12); one that modified s would be outside the SPEC, where the backends may differ.
  E.f.a = function(x, prev) prev[#prev + 1] = {x}; return prev end
  local r = rnd(36)
  if r == 1 then E.f.arity = junk(0) end
  if r == 2 then E.f.initially = junk(0) end
  if r == 3 then E.g.initially = {junk(0)} end
  if r == 4 then E.a.Poss = junk(0) end
  -- One bad key at most: which of two a set reports first would depend on `next`'s order,
  -- which differs between processes.
  if r == 5 then E.D_act[junk(0, true)] = junk(0) end
  if r == 6 then E.proc_p = {junk(0), program(1)} end
  -- A procedure that calls itself (max_depth and max_steps end it).
  if r == 29 then E.proc_p = {{"X"}, {{"a", {"X"}}, {"#", {}, {{"proc_p", {"X"}}}}}} end
  if r == 7 then E.f.a = junk(0) end
  if r == 8 then local e = junk(0); E.a.Poss = function() error(e, 0) end end
  if r == 9 then local at = atom(0); E.a.Poss = function() return golog.has_fval(at, nil) end end
  if r == 10 then local fo = formula(0); E.a.Poss = function() return golog.holds(fo, nil) end end
  if r == 11 then E.p.initially = junk(0) end
  -- Axioms that give junk: values are checked when produced (SPEC §15 rule 21).
  if r == 12 then local v = junk(0); E.f.a = function() return v end end
  if r == 13 then local v = junk(0); E.f.initially = function() return v end end
  if r == 14 then
    local v = junk(1)
    E.g.a = function(x, prev) prev[#prev + 1] = {x, v}; return prev end
  end
  if r == 15 then local v = junk(0); E.a.Poss = function() return v end end
  if r == 16 then
    local v = junk(1)
    E.f.a = function(_, prev) return golog.Retract(v, prev) end
  end
  if r == 17 then E.D_fluents.q = true end
  if r == 18 then local v = junk(0); E.p.a = function() return v end end
  -- Names the junk's strings also use: keywords, "", "1", bytes that are not UTF-8.
  if r == 19 or r == 20 then
    local name = pick{"\255", "", "if", "1", "nil", "x", "?", "X"}
    E.D_fluents[name] = true
    E[name] = {arity = rnd(3) - 1, initially = pick{{}, {{1}}, {{1, 2}}, true, {{"x"}}}}
  end
  -- env is read with ordinary indexing (SPEC §15 rule 1): a metatable whose __index gives
  -- junk for every name env lacks, or raises.
  if r == 23 then
    local v = junk(0)
    setmetatable(E, {__index = function() return v end})
  end
  if r == 24 then setmetatable(E, {__index = function(_, k) error("no " .. tostring(k), 0) end}) end
  -- Do, solutions or an iterator called from inside an axiom (SPEC §15 rule 23); holds
  -- on the s an axiom was given, with a random formula.
  if r == 25 then E.a.Poss = function() return golog.Do({}, {}) end end
  if r == 26 then
    local it = golog.solutions({{"b"}}, {}, {env = E})
    E.a.Poss = function() return it() end
  end
  if r == 27 then local fo = formula(0); E.a.Poss = function(_, s) return golog.holds(fo, s) end end
  if r == 28 then local at = atom(0); E.b.Poss = function(s) return golog.has_fval(at, s) end end
  if r == 21 or r == 22 then
    local name = pick{"\255", "", "pi", "1", "nil", "x", "X", "proc_p"}
    E.D_act[name] = true
    E[name] = {Poss = function() return true end}
  end
  return E, r
end

local function situation()
  local r = rnd(6)
  if r == 1 then return nil end
  if r == 2 then return junk(0) end
  local s = {}
  for k = 1, rnd(3) - 1 do s[k] = pick{{"a", {term(0)}}, {"b"}, {"b", {}}, {"zz"}, junk(1)} end
  -- s is read raw too.
  if rnd(15) == 1 then setmetatable(s, hostile) end
  return s
end

-- A value as text: strings quoted (%q), tables as their list part.
local function show(v)
  if type(v) ~= "table" then return type(v) == "string" and ("%q"):format(v) or tostring(v) end
  local parts = {}
  for k = 1, #v do parts[k] = show(v[k]) end
  return "{" .. table.concat(parts, ",") .. "}"
end

local function without_addresses(text)
  return (text:gsub("0x%x+", "ADDR"):gsub("builtin#%d+", "ADDR"))
end

local dump = tonumber(os.getenv("DUMP") or "")
local function inputs(n, what, ...)
  if dump ~= n then return end
  local parts = {what}
  for k = 1, select("#", ...) do parts[#parts + 1] = show((select(k, ...))) end
  io.stderr:write(table.concat(parts, " "), "\n")
end

local function call(n)
  local E, broken = domain()
  local prog = program(0)
  for k = #to_make_hostile, 1, -1 do
    setmetatable(to_make_hostile[k], hostile)
    to_make_hostile[k] = nil
  end
  inputs(n, "domain broken by rule", broken <= 29 and broken or "none")
  -- A search that never ends (star of an action whose successor is never possible, a
  -- procedure that calls itself) is stopped by max_steps, unless that is the junk under test.
  local opts = {env = E, max_steps = 60}
  if rnd(15) == 1 then
    -- Junk, but a valid limit past 60 (1e15, inf) would let a search that never ends run on,
    -- and the reference regresses every query through the whole history.
    local v = junk(0)
    if type(v) == "number" and v > 60 then v = 60 end
    opts.max_steps = v
  end
  if rnd(15) == 1 then opts.max_depth = junk(0) end
  if rnd(12) == 1 then opts.max_depth = rnd(4) - 1 end
  -- Junk for opts itself, but not a table, which would leave max_steps out.
  if rnd(40) == 1 then
    local v = junk(0)
    if type(v) ~= "table" then opts = v end
  end
  local line
  local mode = rnd(6)
  if mode == 6 then
    -- The list helpers on junk (SPEC §10, §15 rule 30).
    local helper, v, list = pick{"Retract", "Member", "Set"}, junk(0), junk(0)
    inputs(n, helper, v, list)
    local ok, res
    if helper == "Set" then
      ok, res = pcall(golog.Set, type(list) == "table" and list or {v})
      if ok then
        local keys = {}
        -- Sorted as text without addresses, which differ between the processes.
        for k in next, res do keys[#keys + 1] = without_addresses(show(k)) end
        table.sort(keys)
        res = "{" .. table.concat(keys, ",") .. "}"
      end
    else
      ok, res = pcall(golog[helper], v, list)
      if ok then res = show(res) end
    end
    line = ok and (helper .. " " .. tostring(res)) or ("err " .. tostring(res))
  elseif mode == 1 then
    local s = situation()
    inputs(n, "solutions", prog, s, opts)
    local ok, res = pcall(function()
      local out = {}
      local change = rnd(4) == 1 and junk(0)
      for s2 in golog.solutions(prog, s, opts) do
        out[#out + 1] = show(s2)
        if #out > 20 then break end
        -- The iterator works on the snapshot taken by the call (SPEC §15 rule 28).
        if change ~= false then
          E.f.initially, E.a.Poss, E.D_act.b = change, change, nil
        end
      end
      return table.concat(out, " | ")
    end)
    line = ok and ("sol " .. res) or ("err " .. tostring(res))
  elseif mode == 2 then
    local f, s = formula(0), situation()
    inputs(n, "holds", f, s, opts)
    local ok, res = pcall(golog.holds, f, s, opts)
    line = ok and ("holds " .. tostring(res)) or ("err " .. tostring(res))
  elseif mode == 3 then
    local at, s = atom(0), situation()
    inputs(n, "has_fval", at, s, opts)
    local ok, res = pcall(golog.has_fval, at, s, opts)
    line = ok and ("fval " .. show(res)) or ("err " .. tostring(res))
  else
    local s = situation()
    inputs(n, "Do", prog, s, opts)
    local ok, res, failure = pcall(golog.Do, prog, s, opts)
    line = ok and ("ok " .. show(res) .. " " .. tostring(failure)) or ("err " .. tostring(res))
  end
  print(n .. " " .. without_addresses(line))
end

for n = 1, count do
  if in_coroutine then
    local co = coroutine.create(call)
    local ok, err = coroutine.resume(co, n)
    if not ok then error(err, 0) end
    if coroutine.status(co) ~= "dead" then error("call " .. n .. ": a yield escaped a golog call", 0) end
  else
    call(n)
  end
end
