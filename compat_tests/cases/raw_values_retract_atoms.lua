-- Case: what an effect axiom returns, Retract's list and has_fval's atom inside an axiom are
-- read raw (SPEC §15 rules 1, 2, 14, 21, 24, 30), whatever metatables they carry.
-- Why:
--  * Rule 1: values are read raw. An effect axiom returning a list whose __len claims 5 and
--    whose __index offers more tuples gives exactly its real tuples; a tuple whose __len
--    claims 3 is a tuple of its raw length (1); rule 2: string keys on the value and on a
--    tuple are ignored.
--  * Rule 21: a returned value is checked when met: a returned tuple that is a string, of the
--    wrong length, or holding NaN or a function is an error naming the fluent.
--  * Rule 14: a returned float keeps its subtype: 2.0 comes back as 2.0 (a float on 5.3+);
--    -0.0 matches 0 (3 == 3.0 and 0 == -0.0 in Lua).
--  * Rule 30 for Retract: a nil inside the list's length is an error naming its index
--    (Retract[2]), raised before anything is removed; a metatable on the list or on its
--    tuples changes nothing (raw length, raw reads, raw writes); NaN equals nothing; a
--    non-table v matches a one-element tuple holding it, not a longer one.
--  * Rule 24 inside a Poss (has_fval on the situation an axiom was handed): a non-nil
--    argument beyond k, an unknown fluent, an argument that is not a term and atom[2] that
--    is not a table are errors; extra string keys in atom[2] are ignored; an argument 3.0
--    matches the tuple {3}.
require "golog"

D_fluents = Set{"v", "w"}
D_act = Set{"lying", "tuple_len", "keyed", "float2", "bad_str", "bad_len", "bad_nan", "bad_fn",
  "probe_beyond", "probe_unknown", "probe_term", "probe_args", "probe_keys", "probe_float"}
D_proc = Set{}

v = {name = "v", arity = 1, initially = {{1}, {2}}}
function v.lying(prev)
  return setmetatable({{7}}, {__len = function() return 5 end, __index = function() return {9} end})
end
function v.tuple_len(prev)
  return {setmetatable({8}, {__len = function() return 3 end, __index = function() return 0 end})}
end
function v.keyed(prev)
  return {{4, extra = "x"}, note = "ignored"}
end
function v.float2(prev) return {{2.0}, {-0.0}} end
function v.bad_str(prev) return {{1}, "oops"} end
function v.bad_len(prev) return {{1}, {1, 2}} end
function v.bad_nan(prev) return {{0 / 0}} end
function v.bad_fn(prev) return {{print}} end

w = {name = "w", arity = 1, initially = {{3}, {5}}}

local rawlen = rawlen or function(t) return #t end -- Lua 5.1: # ignores __len on tables
local function yes() return true end
for name in pairs(D_act) do _G[name] = {name = name, Poss = yes} end
probe_beyond = {name = "probe_beyond", Poss = function(s) return has_fval({"w", {nil, 2}}, s) end}
probe_unknown = {name = "probe_unknown", Poss = function(s) return has_fval({"nosuch", {nil}}, s) end}
probe_term = {name = "probe_term", Poss = function(s) return has_fval({"w", {{}}}, s) end}
probe_args = {name = "probe_args", Poss = function(s) return has_fval({"w", "3"}, s) end}
probe_keys = {name = "probe_keys", Poss = function(s)
  local r = has_fval({"w", {nil, extra = 1}}, s)
  return r and #r == 2 and r[1][1] == 3 and r[2][1] == 5
end}
probe_float = {name = "probe_float", Poss = function(s) return has_fval({"w", {3.0}}, s) end}

return {
  {"do", program = {{"lying"}, {"?", {"v", {7}}}, {"?", {"not", {"v", {9}}}}}, trace = "lying", failure = false},
  {"has_fval", atom = {"v", {nil}}, s = {{"lying"}}, value = {{7}}},
  {"has_fval", atom = {"v", {nil}}, s = {{"tuple_len"}}, value = {{8}}},
  {"has_fval", atom = {"v", {nil}}, s = {{"keyed"}}, value = {{4}}},
  {"lua", run = function(g)
    local r = g.has_fval({"v", {nil}}, {{"float2"}})
    return {#r, r[1][1], g.has_fval({"v", {0}}, {{"float2"}})}
  end, value = {2, 2.0, true}},
  {"has_fval", atom = {"v", {nil}}, s = {{"bad_str"}}, error = {"fluent v"}},
  {"has_fval", atom = {"v", {nil}}, s = {{"bad_len"}}, error = {"fluent v"}},
  {"has_fval", atom = {"v", {nil}}, s = {{"bad_nan"}}, error = {"fluent v"}},
  {"has_fval", atom = {"v", {nil}}, s = {{"bad_fn"}}, error = {"fluent v"}},
  {"holds", formula = {"w", {3}}, s = {{"bad_fn"}}, value = true},
  {"lua", run = function(g)
    -- The raw length of {3, nil, 3} is 3 or 1 (both are borders; LuaJIT takes 1): with 3,
    -- the nil at 2 is an error and nothing is removed; with 1, only l[1] is the list.
    local l = {3, nil, 3}
    local n = #l
    local ok, msg = pcall(g.Retract, 3, l)
    local named = type(msg) == "string" and string.find(msg, "Retract[2]", 1, true) ~= nil
    return {ok == (n < 2), named == (n == 3), l[1] == (n == 3 and 3 or nil), l[3]}
  end, value = {true, true, true, 3}},
  {"lua", run = function(g)
    local l = setmetatable({1, 2, 1, {1}, {1, 1}},
      {__len = function() return 2 end, __index = function() return 1 end,
       __newindex = function() error("written through a metatable") end})
    local r = g.Retract(1, l)
    return {r == l, rawlen(r), rawget(r, 1), rawlen(rawget(r, 2)), rawget(r, 3)}
  end, value = {true, 2, 2, 2, nil}},
  {"lua", run = function(g)
    local lying = setmetatable({1}, {__len = function() return 3 end})
    local r = g.Retract(1, {lying, {2}})
    return {#r, r[1][1]}
  end, value = {1, 2}},
  {"lua", run = function(g)
    local nan = 0 / 0
    local r = g.Retract(nan, {nan, {nan}, 1})
    return #r
  end, value = 3},
  {"lua", run = function(g) return g.Retract({"x"}, {"x", {"x"}, {"x", "x"}, "y"}) end,
    value = {{"x", "x"}, "y"}},
  {"do", program = {{"probe_beyond"}}, error = {"probe_beyond.Poss", "arity 1"}},
  {"do", program = {{"probe_unknown"}}, error = {"probe_unknown.Poss", "nosuch"}},
  {"do", program = {{"probe_term"}}, error = {"probe_term.Poss", "not a term"}},
  {"do", program = {{"probe_args"}}, error = {"probe_args.Poss", "atom[2]"}},
  {"do", program = {{"probe_keys"}}, trace = "probe_keys", failure = false},
  {"do", program = {{"probe_float"}}, trace = "probe_float", failure = false},
}
