-- Case: SPEC §8 tests: {"?", f}, the list form {"?", {f1, ...}}, {"?", {}}, and "a test
-- succeeds at most once".
-- Why:
--  * §8 ? row: a boolean or a table whose first element is a string is one formula; any
--    other table is a list of formulas, all of which must hold ({} is the empty conjunction,
--    COMPATIBILITY item 8; {true, false} is a list whose second formula fails).
--  * A test performs no action: success leaves s (trace ""), failure gives s (§9).
--  * A test after an action sees the new situation (cnt is 1 after inc).
--  * §8 / §13.10 / rule 17: a plain test succeeds at most once however many witnesses its
--    formula has: solutions of {?(some X. c(X)); a} and of {?(true or true); a} count 1.
require "golog"

D_fluents = Set{"p", "q", "cnt", "log", "c"}
D_act = Set{"a", "b", "act", "pair", "inc", "never", "tick_a", "tick_b", "bad"}
p = {name = "p", arity = 0, initially = true}
q = {name = "q", arity = 0, initially = false}
-- cnt: a counter, {{0}} in S0; inc, tick_a and tick_b add one.
cnt = {name = "cnt", arity = 1, initially = {{0}}}
local function bump(prev) return {{prev[1][1] + 1}} end
cnt.inc = function(prev, s) return bump(prev) end
cnt.tick_a = function(prev, s) return bump(prev) end
cnt.tick_b = function(prev, s) return bump(prev) end
-- log: the names (a, b) and arguments (act) performed, in order (an ordered set).
log = {name = "log", arity = 1, initially = {}}
function log.a(prev, s) prev[#prev + 1] = {"a"}; return prev end
function log.b(prev, s) prev[#prev + 1] = {"b"}; return prev end
function log.act(x, prev, s) prev[#prev + 1] = {x}; return prev end
c = {name = "c", arity = 1, initially = {{"x"}, {"y"}, {"z"}}}

local function yes() return true end
a = {name = "a", Poss = yes}
b = {name = "b", Poss = yes}
act = {name = "act", Poss = yes}
pair = {name = "pair", Poss = yes}
inc = {name = "inc", Poss = yes}
never = {name = "never", Poss = function() return false end}
local function below2(s) return has_fval({"cnt", {nil}}, s)[1][1] < 2 end
tick_a = {name = "tick_a", Poss = below2}
tick_b = {name = "tick_b", Poss = below2}
bad = {name = "bad", Poss = function(x, s) return x ~= "x" end}

return {
  {"do", program = {{"?", {"p"}}}, trace = "", failure = false},
  {"do", program = {{"?", {"q"}}}, trace = "", failure = true},
  {"do", program = {{"?", true}}, trace = "", failure = false},
  {"do", program = {{"?", false}}, trace = "", failure = true},
  {"do", program = {{"?", {{"p"}, {"cnt", {0}}}}}, trace = "", failure = false},
  {"do", program = {{"?", {{"p"}, {"q"}}}}, trace = "", failure = true},
  {"do", program = {{"?", {}}}, trace = "", failure = false},
  {"do", program = {{"?", {true, false}}}, trace = "", failure = true},
  {"do", program = {{"?", {true}}}, trace = "", failure = false},
  {"do", program = {{"inc"}, {"?", {"cnt", {1}}}}, trace = "inc", failure = false},
  {"do", program = {{"inc"}, {"?", {"cnt", {0}}}}, trace = "inc", failure = true},
  {"solutions", program = {{"?", {"some", {"X"}, {"c", {"X"}}}}, {"a"}}, count = 1, traces = {"a"}},
  {"solutions", program = {{"?", {"or", true, true}}, {"a"}}, count = 1, traces = {"a"}},
  {"solutions", program = {{"?", {{"c", {"x"}}, {"or", {"c", {"y"}}, {"c", {"z"}}}}}, {"b"}}, count = 1},
}
