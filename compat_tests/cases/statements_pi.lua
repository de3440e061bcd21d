-- Case: SPEC §8 pi: choices from the leading test's witnesses, the test nested inside
-- programs (rule 19), backtracking, scope.
-- Why:
--  * §8 pi row: the first statement of d is a test binding every pi variable; its witnesses
--    are the choices, in order (c = x, y, z): first execution act(x); solutions act(x),
--    act(y), act(z). With d a lone test, 3 executions that act nothing.
--  * Rule 19: the leading test is found by descending into first elements of nested
--    programs ({{{?..}}, ...} and deeper).
--  * Backtracking: bad(x) is impossible, so X = y; a later test ?log(z) forces X = z.
--  * Two variables: the conjunction enumerates X then Y, filtered by ~=: 6 pairs in order.
--  * The list form of the test is a conjunction (rule 19 "read as a conjunction").
--  * Statements after the test in d see X; after the pi, "X" is a constant again (§3 scope).
--  * A procedure parameter used in the leading test (A bound by the call).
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

D_proc = Set{"proc_pick"}
proc_pick = {name = "pick", {"A"},
  {{"pi", {"X"}, {{"?", {"and", {"c", {"X"}}, {"~=", "X", "A"}}}, {"act", {"X"}}}}}}

local pick = {"pi", {"X"}, {{"?", {"c", {"X"}}}, {"act", {"X"}}}}

return {
  {"do", program = {pick}, trace = "act(x)", failure = false},
  {"solutions", program = {pick}, count = 3, traces = {"act(x)", "act(y)", "act(z)"}},
  {"solutions", program = {{"pi", {"X"}, {"?", {"c", {"X"}}}}}, count = 3, traces = {"", "", ""}},
  {"do", program = {{"pi", {"X"}, {{{"?", {"c", {"X"}}}, {"act", {"X"}}}}}}, trace = "act(x)", failure = false},
  {"do", program = {{"pi", {"X"}, {{{{"?", {"c", {"X"}}}}}, {"act", {"X"}}}}}, trace = "act(x)", failure = false},
  {"do", program = {{"pi", {"X"}, {{"?", {"c", {"X"}}}, {"bad", {"X"}}}}}, trace = "bad(y)", failure = false},
  {"do", program = {pick, {"?", {"log", {"z"}}}}, trace = "act(z)", failure = false},
  {"solutions", program = {{"pi", {"X", "Y"}, {{"?", {"and", {"c", {"X"}}, {"c", {"Y"}}, {"~=", "X", "Y"}}},
    {"pair", {"X", "Y"}}}}}, count = 6,
    traces = {"pair(x,y)", "pair(x,z)", "pair(y,x)", "pair(y,z)", "pair(z,x)", "pair(z,y)"}},
  {"do", program = {{"pi", {"X"}, {{"?", {{"c", {"X"}}, {"~=", "X", "x"}}}, {"act", {"X"}}}}},
    trace = "act(y)", failure = false},
  {"do", program = {{"pi", {"X"}, {{"?", {"c", {"X"}}}, {"act", {"X"}}, {"act", {"X"}}}}},
    trace = "act(x) act(x)", failure = false},
  {"do", program = {pick, {"act", {"X"}}}, trace = "act(x) act(X)", failure = false},
  {"do", program = {{"proc_pick", {"x"}}}, trace = "act(y)", failure = false},
  {"solutions", program = {{"proc_pick", {"y"}}}, count = 2, traces = {"act(x)", "act(z)"}},
  {"do", program = {{"pi", {"X"}, {{"?", {"and", {"c", {"X"}}, {"=", "X", "w"}}}, {"act", {"X"}}}}},
    trace = "", failure = true},
}
