-- Case: a large prev, changed in every way an axiom can change it, is read back exactly.
-- Why:
--  * SPEC §4: a value is an ordered set, "order is the order of the list, a tuple equal to an
--    earlier one is ignored"; §15 rule 21: each prev is a new list of new tuple tables, and a
--    value is a list of k-tuples (a tuple of another length is an error); rule 14: terms come
--    back as given (-0.0 stays -0.0). So whatever an axiom does to its prev, the value is what
--    the returned list holds when the axiom returns, read raw, element by element.
--  * The native backend reads a returned prev of at least 16 tuples on LuaJIT with a Lua loop
--    that takes the leading tuple tables still unchanged, and reads on from the first other
--    element with the C API (lua_host.rs, FAST_READ; raw_lua.rs, `fast_prefix`). The fluents
--    here hold 24 tuples, and each action changes prev where that loop must stop: a removed
--    tuple (`cut`, `drop`, the elevator's turnoff), a changed term (`bump`, `negzero`, and
--    `flip` on the 2-tuples of `pair`), two tuples swapped (`swap`), the list reversed
--    (`reverse`), a tuple twice (`dup`), a new tuple among them (`insert`, `renew`), a key
--    besides a tuple's terms (`tkey`, `tzero`: key 0, which LuaJIT keeps in a table's array
--    part), a metatable on a tuple (`tmeta`), a key besides the list's elements (`lkey`,
--    `lzero`). Extra keys on a tuple or on the list are not part of the value: it is read by
--    its elements 1..#prev and their terms 1..arity.
--  * `check(n)` raises unless its prev is a fresh list of n tuples (as in
--    prev_fresh_after_return.lua), so a chain that ends in check shows the next prev is right.
--  * The expected values are the initial list 0..23 with each action's change applied by hand.
require "golog"

D_fluents = Set{"big", "pair"}
D_act = Set{"drop", "cut", "bump", "negzero", "swap", "reverse", "dup", "insert", "renew",
  "tkey", "tzero", "tmeta", "lkey", "lzero", "check", "flip", "wide", "pcut", "pcheck"}
D_proc = Set{}

local N = 24

local function fresh(prev)
  if getmetatable(prev) ~= nil then error("golog-test: prev has a metatable") end
  local n = 0
  for k in next, prev do
    if type(k) ~= "number" then error("golog-test: prev has the key " .. tostring(k)) end
    n = n + 1
  end
  if n ~= #prev then error("golog-test: prev is not a list") end
  local seen = {}
  for i = 1, #prev do
    local t = prev[i]
    if getmetatable(t) ~= nil then error("golog-test: prev[" .. i .. "] has a metatable") end
    for k in next, t do
      if type(k) ~= "number" or k < 1 or k > #t then
        error("golog-test: prev[" .. i .. "] has the key " .. tostring(k))
      end
    end
    if seen[t] then error("golog-test: prev[" .. i .. "] is an earlier tuple again") end
    seen[t] = true
  end
end

big = {name = "big", arity = 1}
function big.initially()
  local value = {}
  for i = 1, N do value[i] = {i - 1} end
  return value
end
function big.drop(n, prev) return Retract({n}, prev) end
function big.cut(i, prev) table.remove(prev, i); return prev end
function big.bump(i, prev) prev[i][1] = prev[i][1] + 100; return prev end
-- -0.0 made when the axiom runs (Lua 5.1 folds the constant -0.0 to 0).
local function negative_zero()
  local zero = 0.0
  return -zero
end
function big.negzero(prev)
  for i = 1, #prev do if prev[i][1] == 0 then prev[i][1] = negative_zero() end end
  return prev
end
function big.swap(i, prev) prev[i], prev[i + 1] = prev[i + 1], prev[i]; return prev end
function big.reverse(prev)
  local n = #prev
  for i = 1, math.floor(n / 2) do prev[i], prev[n + 1 - i] = prev[n + 1 - i], prev[i] end
  return prev
end
function big.dup(i, prev) prev[#prev + 1] = prev[i]; return prev end
function big.insert(i, x, prev) table.insert(prev, i, {x}); return prev end
function big.renew(i, prev) prev[i] = {prev[i][1]}; return prev end
function big.tkey(i, prev) prev[i].x = true; return prev end
function big.tzero(i, prev) prev[i][0] = "z"; return prev end
function big.tmeta(i, prev) setmetatable(prev[i], {__index = function() return 7 end}); return prev end
function big.lkey(prev) prev.note = 1; return prev end
function big.lzero(prev) prev[0] = {99}; return prev end
function big.check(n, prev)
  fresh(prev)
  if #prev ~= n then error("golog-test: prev has " .. #prev .. " tuples, not " .. n) end
  return prev
end

pair = {name = "pair", arity = 2}
function pair.initially()
  local value = {}
  for i = 1, N do value[i] = {i - 1, "s" .. (i - 1)} end
  return value
end
function pair.flip(i, prev) prev[i][1], prev[i][2] = prev[i][2], prev[i][1]; return prev end
function pair.wide(i, prev) prev[i][3] = true; return prev end
function pair.pcut(i, prev) table.remove(prev, i); return prev end
function pair.pcheck(n, prev)
  fresh(prev)
  if #prev ~= n then error("golog-test: pair's prev has " .. #prev .. " tuples, not " .. n) end
  return prev
end

local function yes() return true end
for name in pairs(D_act) do _G[name] = {name = name, Poss = yes} end

-- The terms of a fluent's value in s, in order, joined (each tuple's terms by ",").
local function value_of(golog, fluent, arity, s)
  local atom = arity == 1 and {fluent, {nil}} or {fluent, {nil, nil}}
  local tuples = golog.has_fval(atom, s) or {}
  local parts = {}
  for i, t in ipairs(tuples) do
    local terms = {}
    for j = 1, arity do terms[j] = tostring(t[j]) end
    parts[i] = table.concat(terms, ",")
  end
  return table.concat(parts, " ")
end
-- The numbers from a to b (counting down when b < a), joined.
local function span(a, b)
  local parts = {}
  for i = a, b, (b < a) and -1 or 1 do parts[#parts + 1] = tostring(i) end
  return table.concat(parts, " ")
end
local function run(program, fluent, arity)
  return function(golog)
    local s = golog.Do(program)
    return value_of(golog, fluent or "big", arity or 1, s)
  end
end

return {
  -- The elevator's chain: each turnoff removes the first tuple; the kept list goes on.
  {"lua", run = run({{"drop", {0}}, {"drop", {1}}, {"drop", {2}}, {"check", {21}}}),
    value = span(3, 23)},
  -- Removed in the middle, twice, then at the end: positions passed over.
  {"lua", run = run({{"cut", {5}}, {"cut", {10}}, {"drop", {23}}, {"check", {21}}}),
    value = span(0, 3) .. " " .. span(5, 9) .. " " .. span(11, 22)},
  {"lua", run = run({{"bump", {7}}, {"drop", {0}}, {"check", {23}}}),
    value = span(1, 5) .. " 106 " .. span(7, 23)},
  {"lua", run = function(golog)
      local s = golog.Do({{"negzero"}, {"drop", {5}}, {"check", {23}}})
      local tuples = golog.has_fval({"big", {nil}}, s)
      return {#tuples, 1 / tuples[1][1], tuples[2][1]}
    end, value = {23, -math.huge, 1}},
  {"lua", run = run({{"swap", {3}}, {"drop", {9}}, {"check", {23}}}),
    value = "0 1 3 2 " .. span(4, 8) .. " " .. span(10, 23)},
  {"lua", run = run({{"reverse"}, {"drop", {12}}, {"check", {23}}}),
    value = span(23, 13) .. " " .. span(11, 0)},
  -- A tuple twice: the second is ignored (SPEC §4), and the next prev has it once.
  {"lua", run = run({{"dup", {4}}, {"check", {24}}, {"drop", {0}}}), value = span(1, 23)},
  {"lua", run = run({{"insert", {6, 50}}, {"check", {25}}, {"drop", {50}}, {"check", {24}}}),
    value = span(0, 23)},
  {"lua", run = run({{"insert", {3, 4}}, {"check", {24}}}), value = "0 1 4 2 3 " .. span(5, 23)},
  {"lua", run = run({{"renew", {2}}, {"drop", {3}}, {"check", {23}}}),
    value = "0 1 2 " .. span(4, 23)},
  {"lua", run = run({{"tkey", {8}}, {"check", {24}}, {"drop", {1}}, {"check", {23}}}),
    value = "0 " .. span(2, 23)},
  {"lua", run = run({{"tzero", {1}}, {"check", {24}}}), value = span(0, 23)},
  {"lua", run = run({{"tmeta", {20}}, {"check", {24}}, {"drop", {20}}}),
    value = span(0, 19) .. " " .. span(21, 23)},
  {"lua", run = run({{"lkey"}, {"check", {24}}, {"drop", {2}}, {"check", {23}}}),
    value = "0 1 " .. span(3, 23)},
  {"lua", run = run({{"lzero"}, {"check", {24}}}), value = span(0, 23)},
  -- Backtracking: the second branch of # starts from S0 again.
  {"lua", run = run({{"#", {{"drop", {1}}, {"?", {"big", {1}}}}, {{"drop", {2}}, {"check", {23}}}},
      {"?", {"big", {1}}}}),
    value = "0 1 " .. span(3, 23)},
  -- Tuples of two terms.
  {"lua", run = run({{"flip", {2}}, {"pcut", {1}}, {"pcheck", {23}}}, "pair", 2),
    value = (function()
      local parts = {"s1,1"}
      for i = 2, 23 do parts[#parts + 1] = i .. ",s" .. i end
      return table.concat(parts, " ")
    end)()},
  {"do", program = {{"wide", {4}}, {"?", {"pair", {0, "s0"}}}},
    error = {"pair.wide(4)", "[4]: tuple has 3 elements, arity is 2"}},
}
