-- Case: what axioms are given: Poss(args..., s), F.A(args..., prev, s), prev's form
-- (SPEC §4, §5, §9, rule 21, COMPATIBILITY item 10).
-- Why:
--  * §9: the situation given to Poss and effect axioms is laid out like s2: a list of
--    {name, {args}} ({} for no arguments), the given s's actions first. once.Poss allows
--    `once` only while s has fewer than 2 actions: {star once} has executions "", once,
--    once once; from s = {a} only one more. after_a.Poss requires the last action of s to be
--    `a` with no arguments ({} as its args table): possible after a, not first, not after
--    a2(1).
--  * §5 / item 10: Poss's result is truthy unless nil or false: 0 and "" allow the action.
--  * Rule 21: prev is a new list of new tuples with duplicates removed, {} when empty; for
--    arity 0 exactly true or false. L's effect of `a` appends {2} to prev: after a, L is
--    {{1}, {2}}; after a a the appended {2} is a duplicate (ignored): {{1}, {2}}; the
--    initially table itself is untouched ({{1}} in S0, after any number of uses). count's
--    effect returns the number of tuples prev holds: the initially value {{7}, {7}, {8}}
--    gives prev of 2 tuples. kind's effect returns the type of prev: "table" for an empty
--    (nil) value. z (arity 0, initially nil) raises unless prev is exactly false.
--  * The args given to the axioms are the terms performed (substituted), in order.
require "golog"

D_fluents = Set{"L", "count", "kind", "z", "argsseen"}
D_act = Set{"a", "a2", "once", "after_a", "zero", "empty_str"}
D_proc = Set{}

L = {name = "L", arity = 1, initially = {{1}}}
function L.a(prev, s) prev[#prev + 1] = {2}; return prev end
count = {name = "count", arity = 1, initially = {{7}, {7}, {8}}}
function count.a(prev, s) return {{#prev}} end
kind = {name = "kind", arity = 1, initially = function() return nil end}
function kind.a(prev, s) return {{type(prev)}} end
z = {name = "z", arity = 0, initially = function() return nil end}
function z.a(prev, s)
  if prev ~= false then error("prev is " .. tostring(prev)) end
  return true
end
argsseen = {name = "argsseen", arity = 2, initially = {}}
function argsseen.a2(x, prev, s) prev[#prev + 1] = {x, #s}; return prev end

local yes = function() return true end
a = {name = "a", Poss = yes}
a2 = {name = "a2", Poss = function(x, s) return x ~= nil and type(s) == "table" end}
once = {name = "once", Poss = function(s) return #s < 2 end}
after_a = {name = "after_a", Poss = function(s)
  local last = s[#s]
  return last ~= nil and last[1] == "a" and type(last[2]) == "table" and #last[2] == 0
end}
zero = {name = "zero", Poss = function() return 0 end}
empty_str = {name = "empty_str", Poss = function() return "" end}

return {
  {"solutions", program = {{"star", {"once"}}}, count = 3, traces = {"", "once", "once once"}},
  {"solutions", program = {{"star", {"once"}}}, s = {{"a"}}, count = 2, traces = {"a", "a once"}},
  {"do", program = {{"a"}, {"after_a"}}, trace = "a after_a", failure = false},
  {"do", program = {{"after_a"}}, trace = "", failure = true},
  {"do", program = {{"a2", {1}}, {"after_a"}}, trace = "a2(1)", failure = true},
  {"do", program = {{"after_a"}}, s = {{"a"}}, trace = "a after_a", failure = false},
  {"do", program = {{"zero"}, {"empty_str"}}, trace = "zero empty_str", failure = false},
  {"has_fval", atom = {"L", {nil}}, s = {{"a"}}, value = {{1}, {2}}},
  {"has_fval", atom = {"L", {nil}}, s = {{"a"}, {"a"}}, value = {{1}, {2}}},
  {"has_fval", atom = {"L", {nil}}, value = {{1}}},
  {"lua", run = function(g) return L.initially end, value = {{1}}},
  {"has_fval", atom = {"count", {nil}}, s = {{"a"}}, value = {{2}}},
  {"has_fval", atom = {"kind", {nil}}, s = {{"a"}}, value = {{"table"}}},
  {"holds", formula = {"z"}, s = {{"a"}}, value = true},
  {"has_fval", atom = {"argsseen", {nil, nil}}, s = {{"a"}, {"a2", {"p"}}, {"a2", {"q"}}}, value = {{"p", 1}, {"q", 2}}},
  {"do", program = {{"pi", {"X"}, {{"?", {"L", {"X"}}}, {"a2", {"X"}}}}, {"?", {"argsseen", {1, 0}}}},
    trace = "a2(1)", failure = false},
}
