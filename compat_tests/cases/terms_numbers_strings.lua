-- Case: numbers, strings and booleans as terms (SPEC §3, rule 14).
-- Why:
--  * §3: terms are equal by Lua's == without metamethods: "3" ~= 3, 3 == 3.0; booleans are
--    terms ("true" ~= true).
--  * Rule 14: every term that comes back is the very value given, with its Lua 5.4 subtype:
--    3.0 from a fluent value, a program argument or a witness stays a float in s2 and in
--    has_fval results (checked with math.type where it exists; the driver's deep comparison
--    also tells 3.0 from 3 on Lua 5.3+). On Lua 5.1/LuaJIT there is one number type and the
--    lua checks return the expected string unconditionally.
--  * Rule 14: exact comparison as the host does (2^53 + 1 vs 2^53: different on 5.4, equal
--    doubles on 5.1/LuaJIT; the expected value is the host's own comparison).
--  * Matching 3 against a stored 3.0 succeeds (equal values), and the value returned is
--    the stored one.
--  * Trace notation (item 15): numbers and booleans with tostring, strings as they are, so
--    act(3) and act("3") print alike; the situation check tells them apart.
require "golog"

D_fluents = Set{"num", "str", "flt", "bool", "mixed"}
D_act = Set{"act"}
D_proc = Set{}
num = {name = "num", arity = 1, initially = {{3}}}
str = {name = "str", arity = 1, initially = {{"3"}}}
flt = {name = "flt", arity = 1, initially = {{3.0}}}
bool = {name = "bool", arity = 1, initially = {{true}}}
mixed = {name = "mixed", arity = 2, initially = {{1, "1"}, {"1", 1}, {false, 0}}}
act = {name = "act", Poss = function() return true end}

-- Rule 14: "as the host Lua does": 2^53 + 1 and 2^53 are different numbers on Lua 5.4
-- (integer vs float, compared exactly) and the same double on Lua 5.1/LuaJIT. The expected
-- values are the host's own == and <.
local big_int = 9007199254740993
local big_float = 2 ^ 53
local host_equal = big_int == big_float
local host_less = big_float < big_int
D_fluents.big = true
big = {name = "big", arity = 1, initially = {{big_int}}}

local function subtype(x)
  if math.type then return math.type(x) end
  return "float"
end

return {
  {"holds", formula = {"num", {3}}, value = true},
  {"holds", formula = {"num", {"3"}}, value = false},
  {"holds", formula = {"num", {3.0}}, value = true},
  {"holds", formula = {"str", {"3"}}, value = true},
  {"holds", formula = {"str", {3}}, value = false},
  {"holds", formula = {"flt", {3}}, value = true},
  {"holds", formula = {"bool", {true}}, value = true},
  {"holds", formula = {"bool", {"true"}}, value = false},
  {"holds", formula = {"mixed", {"1", 1}}, value = true},
  {"holds", formula = {"mixed", {1, 1}}, value = false},
  {"holds", formula = {"mixed", {false, 0}}, value = true},
  {"has_fval", atom = {"mixed", {nil, 1}}, value = {{"1", 1}}},
  {"has_fval", atom = {"mixed", {1, nil}}, value = {{1, "1"}}},
  {"has_fval", atom = {"flt", {nil}}, value = {{3.0}}},
  {"do", program = {{"act", {3}}}, trace = "act(3)", failure = false, situation = {{"act", {3}}}},
  {"do", program = {{"act", {"3"}}}, trace = "act(3)", failure = false, situation = {{"act", {"3"}}}},
  {"do", program = {{"act", {3.0}}}, failure = false, situation = {{"act", {3.0}}}},
  {"do", program = {{"act", {true, false}}}, trace = "act(true,false)", failure = false},
  {"do", program = {{"act", {-1.5, 0}}}, failure = false, situation = {{"act", {-1.5, 0}}}},
  {"do", program = {{"pi", {"X"}, {{"?", {"flt", {"X"}}}, {"act", {"X"}}}}}, failure = false,
    situation = {{"act", {3.0}}}},
  {"do", program = {{"pi", {"X"}, {{"?", {"num", {"X"}}}, {"act", {"X"}}}}}, failure = false,
    situation = {{"act", {3}}}},
  {"lua", run = function(g)
    local s2 = g.Do({{"act", {3.0}}}, {})
    return subtype(s2[1][2][1])
  end, value = "float"},
  {"lua", run = function(g)
    local s2 = g.Do({{"pi", {"X"}, {{"?", {"flt", {"X"}}}, {"act", {"X"}}}}}, {})
    return subtype(s2[1][2][1])
  end, value = "float"},
  {"lua", run = function(g)
    local r = g.has_fval({"flt", {nil}}, {})
    return subtype(r[1][1])
  end, value = "float"},
  {"lua", run = function(g)
    local s2 = g.Do({}, {{"act", {3.0}}})
    return subtype(s2[1][2][1])
  end, value = "float"},
  {"lua", run = function(g)
    local s2 = g.Do({{"act", {3}}}, {})
    return math.type and math.type(s2[1][2][1]) or "integer"
  end, value = "integer"},
  {"do", program = {{"?", {"some", {"X"}, {"and", {"flt", {"X"}}, {"=", "X", 3}}}}}, trace = "", failure = false},
  {"holds", formula = {"=", big_int, big_float}, value = host_equal},
  {"holds", formula = {"big", {big_float}}, value = host_equal},
  {"holds", formula = {"big", {big_int}}, value = true},
  {"holds", formula = {"<", big_float, big_int}, value = host_less},
}
