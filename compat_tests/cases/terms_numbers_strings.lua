-- Case: numbers, strings and booleans as terms (SPEC §3, rule 14).
-- Why:
--  * §3: terms are equal by Lua's == without metamethods: "3" ~= 3, 3 == 3.0; booleans are
--    terms ("true" ~= true).
--  * Rule 14: every term that comes back is the very value given, with its Lua 5.4 subtype:
--    3.0 from a fluent value, a program argument or a witness stays a float in s2 and in
--    has_fval results (checked with math.type where it exists; the driver's deep comparison
--    also tells 3.0 from 3 on Lua 5.3+). On Lua 5.1/LuaJIT there is one number type and the
--    lua checks return the expected string unconditionally.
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
}
