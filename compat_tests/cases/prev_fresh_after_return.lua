-- Case: every effect axiom's prev is a new list of new tuple tables, even right after an
-- axiom returned its own prev, changed.
-- Why:
--  * SPEC §4 and §15 rule 21: prev is "a new list of new tuple tables, duplicates removed":
--    every call receives a value that nothing else holds. The native backend hands the
--    list an axiom returned on to the next effect call of the same fluent when that list is
--    still only the prev it was given (ARCHITECTURE.md, lua_host.rs); these chains are the
--    ways a returned list can stop being that: a key besides its elements (`tag`), a
--    metatable on it (`meta`) or on a tuple (`tuple_meta`), a key on a tuple (`tuple_key`),
--    a table of the domain's among its tuples (`share`: the global SHARED, which a later
--    axiom that changes its prev's tuples in place, `bump`, must never reach: SPEC §9, no
--    input is modified), a tuple twice (`dup`) or two tuples made equal (`equalize`), whose
--    duplicate the value drops (SPEC §4), and a tuple replaced by a new one (`renew`).
--  * A tuple table changed in place must be read again, term by term, as it now is (rule 14:
--    terms come back as given): `floaty` makes every number a float of the same value (on
--    Lua 5.3+ `1.0` is not `1`; the situation's value holds the floats), `rename` gives the
--    string fluent w's first tuple another string, so w("ab") no longer holds. `rekey` moves
--    a tuple's one term to another key: that tuple has raw length 0, not arity 1 (rule 21).
--  * `check(n)` raises unless its prev is such a fresh list of n tuples, and SHARED is still
--    {7}; it returns prev unchanged, so the program's tests see the value it was given.
--  * The chains of `drop` (Retract, the elevator's turnoff) include backtracking: after
--    `drop(1)` in the first branch of `#` (its value is needed by the test that fails),
--    `drop(2)` in the second runs from S0 again, so its prev is {1}, {2}, {3}.
require "golog"

D_fluents = Set{"q", "w"}
D_act = Set{"tag", "meta", "tuple_meta", "tuple_key", "share", "bump", "dup", "equalize",
  "renew", "drop", "check", "floaty", "rename", "rekey"}
D_proc = Set{}

SHARED = {7}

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
      if k ~= 1 then error("golog-test: prev[" .. i .. "] has the key " .. tostring(k)) end
    end
    if t == SHARED then error("golog-test: prev[" .. i .. "] is the domain's table SHARED") end
    if seen[t] then error("golog-test: prev[" .. i .. "] is an earlier tuple again") end
    seen[t] = true
  end
end

q = {name = "q", arity = 1, initially = {{1}, {2}, {3}}}
function q.tag(prev) prev.note = "x"; return prev end
function q.meta(prev) return setmetatable(prev, {__index = function() return {99} end}) end
function q.tuple_meta(prev) setmetatable(prev[1], {__len = function() return 1 end}); return prev end
function q.tuple_key(prev) prev[1].extra = true; return prev end
function q.share(prev) prev[#prev + 1] = SHARED; return prev end
function q.bump(prev)
  for i = 1, #prev do prev[i][1] = prev[i][1] + 100 end
  return prev
end
function q.dup(prev) prev[#prev + 1] = prev[1]; return prev end
function q.equalize(prev) prev[2][1] = prev[1][1]; return prev end
function q.renew(prev) prev[1] = {prev[1][1]}; return prev end
function q.drop(n, prev) return Retract({n}, prev) end
function q.rekey(prev)
  prev[2].x, prev[2][1] = prev[2][1], nil
  return prev
end
function q.floaty(prev)
  for i = 1, #prev do prev[i][1] = prev[i][1] + 0.0 end
  return prev
end

w = {name = "w", arity = 1, initially = {{"ab"}, {"cd"}}}
function w.rename(prev) prev[1][1] = "zz"; return prev end
function q.check(n, prev)
  fresh(prev)
  if #prev ~= n then error("golog-test: prev has " .. #prev .. " tuples, not " .. n) end
  if SHARED[1] ~= 7 or #SHARED ~= 1 then error("golog-test: SHARED was modified") end
  return prev
end

local function yes() return true end
for name in pairs(D_act) do _G[name] = {name = name, Poss = yes} end

local function holds_all(...) return {"?", {"and", ...}} end
-- Effects are computed when a formula needs the value (SPEC §15 rule 20): each program ends
-- with a test that reads q, so that every axiom of its chain runs.
local force = {"?", {"or", {"q", {0}}, true}}

return {
  {"do", program = {{"tag"}, {"check", {3}}, {"check", {3}}, force}, trace = "tag check(3) check(3)",
    failure = false},
  {"do", program = {{"meta"}, {"check", {3}}, {"check", {3}}, force}, trace = "meta check(3) check(3)",
    failure = false},
  {"do", program = {{"tuple_meta"}, {"check", {3}}, force}, trace = "tuple_meta check(3)", failure = false},
  {"do", program = {{"tuple_key"}, {"check", {3}}, force}, trace = "tuple_key check(3)", failure = false},
  {"do", program = {{"share"}, {"check", {4}}, {"bump"}, {"check", {4}},
      holds_all({"q", {101}}, {"q", {107}}, {"not", {"q", {7}}})},
    trace = "share check(4) bump check(4)", failure = false},
  {"lua", run = function() return SHARED[1] end, value = 7},
  {"do", program = {{"dup"}, {"check", {3}}, {"check", {3}}, force}, trace = "dup check(3) check(3)",
    failure = false},
  {"do", program = {{"equalize"}, {"check", {2}}, holds_all({"q", {1}}, {"q", {3}}, {"not", {"q", {2}}})},
    trace = "equalize check(2)", failure = false},
  {"do", program = {{"renew"}, {"check", {3}}, {"check", {3}}, force}, trace = "renew check(3) check(3)",
    failure = false},
  {"do", program = {{"drop", {1}}, {"check", {2}}, {"drop", {2}}, {"check", {1}}, {"drop", {3}},
      {"check", {0}}, {"?", {"not", {"some", {"x"}, {"q", {"x"}}}}}},
    trace = "drop(1) check(2) drop(2) check(1) drop(3) check(0)", failure = false},
  {"do", program = {{"#", {{"drop", {1}}, {"?", {"q", {5}}}}, {{"drop", {2}}, {"check", {2}}}},
      holds_all({"q", {1}}, {"q", {3}}, {"not", {"q", {2}}})},
    trace = "drop(2) check(2)", failure = false},
  {"lua", run = function(golog)
      local s = golog.Do({{"floaty"}, {"check", {3}}, force})
      return golog.has_fval({"q", {nil}}, s)
    end, value = {{1.0}, {2.0}, {3.0}}},
  {"do", program = {{"rekey"}, force}, error = {"q.rekey()", "[2]: tuple has 0 elements, arity is 1"}},
  {"do", program = {{"rename"}, {"rename"},
      holds_all({"w", {"zz"}}, {"w", {"cd"}}, {"not", {"w", {"ab"}}}, {"q", {1}})},
    trace = "rename rename", failure = false},
  {"solutions", program = {{"drop", {2}}, {"#", {{"drop", {1}}, {"check", {1}}}, {{"drop", {3}}, {"check", {1}}}},
      {"check", {1}}, force},
    count = 2, traces = {"drop(2) drop(1) check(1) check(1)", "drop(2) drop(3) check(1) check(1)"}},
}
