-- Case: SPEC §8 nondeterministic choice {"#", d1, ..., dn} with 0, 1, 2 and 3 branches.
-- Why:
--  * §8 # row and rule 6: n >= 0 branches tried left to right; {"#"} has none and fails
--    (0 executions); a failing branch (Poss false, a false test) passes to the next.
--  * §8: a branch may be a program ({{"a"}, {"b"}}) or the empty program {} (a table whose
--    first element is a table, or an empty table).
--  * §9: the search backtracks into the choice when the rest fails: {# a b}; ?log(b) gives
--    "b"; two choices then ?log(b): executions in depth-first order a b, b a, b b.
--  * solutions counts one execution per branch that succeeds (duplicates included).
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
  {"do", program = {{"#"}}, trace = "", failure = true},
  {"solutions", program = {{"#"}}, count = 0},
  {"do", program = {{"#", {"a"}}}, trace = "a", failure = false},
  {"solutions", program = {{"#", {"a"}}}, count = 1, traces = {"a"}},
  {"do", program = {{"#", {"never"}, {"?", false}, {"b"}}}, trace = "b", failure = false},
  {"solutions", program = {{"#", {"never"}, {"?", false}, {"b"}}}, count = 1, traces = {"b"}},
  {"solutions", program = {{"#", {"a"}, {"b"}, {"act", {3}}}}, count = 3, traces = {"a", "b", "act(3)"}},
  {"solutions", program = {{"#", {"a"}, {"a"}}}, count = 2, traces = {"a", "a"}},
  {"solutions", program = {{"#", {{"a"}, {"b"}}, {}}}, count = 2, traces = {"a b", ""}},
  {"do", program = {{"#", {"a"}, {"b"}}, {"?", {"log", {"b"}}}}, trace = "b", failure = false},
  {"solutions", program = {{"#", {"a"}, {"b"}}, {"#", {"a"}, {"b"}}, {"?", {"log", {"b"}}}},
    count = 3, traces = {"a b", "b a", "b b"}},
  {"do", program = {{"#", {"#", {"?", false}, {"never"}}, {"a"}}}, trace = "a", failure = false},
  {"do", program = {{"#", {"never"}, {"never"}}}, trace = "", failure = true},
}
